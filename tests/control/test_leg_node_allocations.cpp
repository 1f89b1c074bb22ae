// The leg node allocates nothing in any of its modes, counted by the allocation counter
// (every C and C++ allocation form): six leg nodes and the brain on the plant, from power-on
// through homing (each stage, the E-stop reset of a latch left from power-on among them), homed, standing (position control to the start pose), ready,
// walking — support (velocity control), transfer (position control), late touch-down — a
// fault (a foot that loses the ground in support), then faulted and halted, braked; each of
// these is asserted as visited inside the counted region.  And one walking leg alone, 10,000
// support ticks of leg_node_update.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "node_fixture.hpp"
#include "sensor_hook.hpp"

namespace hexplorer::control {
namespace {

using test::g_allocations;
using test::g_counting;
using test::Rig;

/// What a leg node did in a tick, as seen from its state after the tick.
enum Visit : int {
  kModeFirst = 0,  // + LegMode (8 of them)
  kHomingStageFirst = 8,  // + HomingStage (4 of them)
  kSupport = 12,        ///< walking, support, velocity control
  kTransfer,            ///< walking, transfer, position control on the three-stage target
  kLateTouchdown,       ///< walking, support begun with the foot in the air: position control
  kBraked,              ///< the node's commands brake every motor
  kNumVisits
};

const char* visit_name(int v) {
  static constexpr const char* kNames[kNumVisits] = {
      "unhomed", "homing", "homed", "standing", "ready", "walking", "halted", "faulted",
      "homing: E-stop reset", "homing: screws", "homing: hip retract", "homing: hip protract",
      "walking: support", "walking: transfer", "walking: late touch-down", "braked"};
  return kNames[v];
}

TEST(LegNodeAllocations, EveryModeFromPowerOnToAFaultHaltAllocatesNothing) {
  g_counting = false;
  Rig rig;
  // The emulated ground: the contact switch closes when the foot is at the support height
  // (within the gait's early-touch-down height), for every leg until leg 3's is taken away.
  bool ground_under_leg3 = true;
  rig.make_hardware = [&](plant::Plant& p, LegSlot slot) -> std::unique_ptr<hal::LegHardware> {
    return std::make_unique<test::SensorHook>(p, slot, [&](LegSlot k, hal::LegSensors& s) {
      const LegNodeState& st = rig.legs[k.index()]->state();
      const LegNodeModel& m = rig.leg_models[k.index()];
      const double ground = m.gait.y_support - st.gait.I.heave + m.gait.early_touchdown_height;
      s.foot_contact = st.mode == LegMode::kWalking && st.kin.p_LegFoot(1) <= ground &&
                       (ground_under_leg3 || k != LegNumber(3).slot());
    });
  };
  LegNodeConfig lc;
  lc.expect_ground_contact = true;
  std::string why;
  ASSERT_TRUE(rig.init({}, lc, &why)) << why;
  std::array<long, kNumVisits> visits{};
  const auto record = [&] {
    for (LegSlot k : kLegSlots) {
      const LegNodeState& st = rig.legs[k.index()]->state();
      ++visits[kModeFirst + static_cast<int>(st.mode)];
      if (st.mode == LegMode::kHoming) ++visits[kHomingStageFirst + static_cast<int>(st.stage)];
      if (st.mode == LegMode::kWalking) {
        // A support tick leaves velocity control on; the late touch-down's position control
        // (leg_walking.hpp) leaves it off.
        if (st.motion.support && st.velocity_controlled) ++visits[kSupport];
        if (st.motion.support && !st.velocity_controlled) ++visits[kLateTouchdown];
        if (!st.motion.support) ++visits[kTransfer];
      }
      if (st.commands.brake) ++visits[kBraked];
    }
  };
  rig.input = gait::BodyInputs{0.02, 0.0, 0.0, 0.0};
  g_allocations = 0;
  g_counting = true;
  // Leg 1's E-stop pressed at power-on and let go: the latch holds until its homing resets it.
  rig.plant->inject_estop_pressed(LegNumber(1).slot(), true);
  for (int k = 0; k < 5; ++k) {
    rig.step();
    record();
  }
  rig.plant->inject_estop_pressed(LegNumber(1).slot(), false);
  rig.step();
  record();
  brain_node_request_home(rig.brain);
  brain_node_request_walk(rig.brain);
  // Bring-up (≈ 128 s of homing and standing), then 30 s of walking.
  double t_walk = -1.0;
  for (int k = 0; k < 300 * 100 && (t_walk < 0.0 || rig.now() - t_walk < 30.0); ++k) {
    rig.step();
    record();
    if (t_walk < 0.0 && rig.brain.mode == BrainMode::kWalking) t_walk = rig.now();
    if (rig.brain.mode == BrainMode::kHalted) break;
  }
  const bool walked = t_walk >= 0.0 && rig.brain.mode == BrainMode::kWalking;
  // Leg 3's ground goes away: contact lost in support, the fault, the brain's halt; 1 s braked.
  ground_under_leg3 = false;
  for (int k = 0; k < 2000 && !rig.brain.halt.halted; ++k) {
    rig.step();
    record();
  }
  for (int k = 0; k < 100; ++k) {
    rig.step();
    record();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  ASSERT_TRUE(walked) << "halted in the bring-up or the walk: " << to_string(rig.brain.halt.reason) << ", leg "
                      << rig.brain.halt.leg;
  EXPECT_TRUE(rig.brain.halt.halted);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kContactLost) << to_string(rig.brain.halt.reason);
  EXPECT_EQ(rig.brain.halt.leg, 3);
  for (int v = 0; v < kNumVisits; ++v) {
    std::printf("%-26s %8ld leg ticks\n", visit_name(v), visits[static_cast<std::size_t>(v)]);
    EXPECT_GT(visits[static_cast<std::size_t>(v)], 0) << visit_name(v) << " was not visited";
  }
}

// One walking leg alone, fed its own sensors with a count jitter: 10,000 support ticks.
TEST(LegNodeAllocations, TenThousandSupportTicksOfOneLegAllocateNothing) {
  g_counting = false;
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  ASSERT_TRUE(test::bring_up_walking(rig, 0.01));
  const LegNumber leg(1);
  rig.run_until([&] { return rig.leg(leg).state().motion.support; }, 5.0);
  LegNodeState st = rig.leg(leg).state();
  hal::LegSensors s = rig.leg(leg).sensors();
  LegNodeModel m = rig.leg_models[leg.slot().index()];
  m.config.encoder_watch = false;
  m.config.brain_timeout = 1e9;
  long support_ticks = 0;
  g_allocations = 0;
  g_counting = true;
  hal::Time t = rig.t;
  for (int k = 0; k < 10000; ++k) {
    t += Rig::kPeriod;
    s.counts[0] += (k % 3) - 1;
    leg_node_update(m, st, s, t, *rig.tx);
    support_ticks += st.motion.support;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(st.mode, LegMode::kWalking);
  EXPECT_EQ(support_ticks, 10000);
}

}  // namespace
}  // namespace hexplorer::control
