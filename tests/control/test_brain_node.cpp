// The brain node with six leg nodes on the plant (body on a stand: the legs swim):
// homing one leg at a time, standing, walking, and the safe halt — the thesis's leg-5 hip
// encoder failure (§5.4) must halt the whole robot within 100 ms, never deadlock it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using test::Rig;

plant::PlantConfig stand_plant(std::uint64_t seed = 1) {
  plant::PlantConfig c;
  c.seed = seed;
  return c;  // random power-on pose
}

bool all_braked(const Rig& rig) {
  for (int i = 0; i < 6; ++i)
    if (!rig.plant->brake_engaged(i)) return false;
  return true;
}

TEST(BrainNode, HomesLegsOneAtATimeThenStandsAndWalks) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init(stand_plant(), {}, &why)) << why;
  rig.input = gait::BodyInputs{0.01, 0.0, 0.0, 0.0};
  brain_node_request_home(rig.brain);
  brain_node_request_walk(rig.brain);
  int max_homing = 0;
  const bool walking = rig.run_until(
      [&] {
        int homing = 0;
        for (const auto& l : rig.legs) homing += l->state().mode == LegMode::kHoming;
        max_homing = std::max(max_homing, homing);
        return rig.brain.mode == BrainMode::kWalking || rig.brain.mode == BrainMode::kHalted;
      },
      300.0);
  ASSERT_TRUE(walking) << to_string(rig.brain.mode);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking)
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason) << " joint "
      << fault_joint_name(rig.brain.halt.joint);
  EXPECT_EQ(max_homing, 1);
  double total = 0;
  for (int i = 1; i <= 6; ++i) {
    const HomeResultMsg& r = rig.brain.home_results[static_cast<std::size_t>(i - 1)];
    EXPECT_TRUE(r.ok);
    total += r.duration;
    std::printf("leg %d homed in %.2f s, hip span %.4f rad\n", i, r.duration, r.hip_span);
  }
  std::printf("walking after %.2f s (homing total %.2f s)\n", rig.now(), total);
  // Walk 4 s swimming: no fault, every round answered.  (Longer walks on the plant drift
  // into the phase run-away of §5.4 — short transfers from slow joints — see the report.)
  const double t0 = rig.now();
  const double phi0 = rig.brain.gait.phi;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 4.0);
  EXPECT_EQ(rig.brain.mode, BrainMode::kWalking)
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason) << " joint "
      << fault_joint_name(rig.brain.halt.joint) << " value " << rig.brain.halt.value << " after "
      << rig.now() - t0 << " s";
  EXPECT_EQ(rig.brain.estimates_missed, 0u);
  EXPECT_GT(rig.brain.gait.phi, phi0);
  std::printf("phi %.4f -> %.4f in %.1f s\n", phi0, rig.brain.gait.phi, rig.now() - t0);
}


/// Brings the rig up walking at v_x = 0.01 m/s on the stand.
void walking_rig(Rig& rig) {
  std::string why;
  ASSERT_TRUE(rig.init(stand_plant(), {}, &why)) << why;
  ASSERT_TRUE(test::bring_up_walking(rig, 0.01))
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason);
}

// §5.4: leg 5's hip encoder dies during support while the robot swims at v_x = 0.01 m/s.
TEST(BrainNode, LegFiveHipEncoderDiesInSupportSafeHaltWithin100ms) {
  Rig rig;
  walking_rig(rig);
  if (HasFatalFailure()) return;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 1.5);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  // Wait for leg 5 to be a support leg well inside its support phase.
  ASSERT_TRUE(rig.run_until(
      [&] {
        const LegNodeState& s = rig.leg(5).state();
        return s.gait.phase.support && s.motion.support && s.gait.phase.phi_S < 0.6;
      },
      10.0));
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  const double t_inject = rig.now();
  rig.plant->inject_encoder_stuck(4, hal::Joint::kHip, true);  // slot 4 = leg 5
  // Step until every leg's brake holds.
  double t_fault = -1, t_halt = -1, t_braked = -1;
  const bool done = rig.run_until(
      [&] {
        if (t_fault < 0 && rig.leg(5).state().mode == LegMode::kFaulted) t_fault = rig.now();
        if (t_halt < 0 && rig.brain.mode == BrainMode::kHalted) t_halt = rig.now();
        if (t_fault >= 0 && t_braked < 0 && all_braked(rig)) t_braked = rig.now();
        return t_braked >= 0;
      },
      5.0);
  ASSERT_TRUE(done) << "no safe halt within 5 s of the encoder failure";
  EXPECT_TRUE(rig.leg(5).state().gait.phase.support) << "leg 5 was expected to fail in support";
  const HaltReport& h = rig.brain.halt;
  EXPECT_TRUE(h.halted);
  EXPECT_EQ(h.leg, 5);
  EXPECT_EQ(h.reason, FaultReason::kEncoder);
  EXPECT_EQ(h.joint, 2);  // the hip
  EXPECT_STREQ(fault_joint_name(h.joint), "hip");
  // Every leg braked within 100 ms of leg 5's fault.
  EXPECT_LE(t_braked - t_fault, 0.100 + 1e-9);
  std::printf("encoder frozen at %.2f s; leg 5 faulted after %.0f ms (%s, figure %.4f); brain halted "
              "%.0f ms later; all 18 motors braked %.0f ms after the fault\n",
              t_inject, 1e3 * (t_fault - t_inject), to_string(h.reason), h.value, 1e3 * (t_halt - t_fault),
              1e3 * (t_braked - t_fault));
  // No deadlock: the nodes keep running, the legs stay braked, the other legs are halted
  // (not faulted, not waiting), and the support feet hold.
  std::array<double, 6> L1{};
  for (int i = 0; i < 6; ++i) L1[static_cast<std::size_t>(i)] = rig.plant->truth(i, hal::Joint::kL1).position;
  const std::uint64_t ticks = rig.brain.ticks;
  for (int k = 0; k < 200; ++k) rig.step();
  EXPECT_EQ(rig.brain.ticks, ticks + 200);
  EXPECT_TRUE(all_braked(rig));
  for (int i = 1; i <= 6; ++i) {
    if (i == 5) continue;
    EXPECT_EQ(rig.leg(i).state().mode, LegMode::kHalted) << "leg " << i;
    EXPECT_EQ(rig.plant->truth(i - 1, hal::Joint::kL1).position, L1[static_cast<std::size_t>(i - 1)]);
  }
  EXPECT_EQ(rig.leg(5).state().mode, LegMode::kFaulted);
}

// The fault report itself is lost: the faulted leg's silence still halts the robot.
bool drop_faults(const Message& m, Endpoint, void*) { return m.kind == MessageKind::kFault; }

TEST(BrainNode, LostFaultReportStillHaltsThroughSilence) {
  Rig rig;
  walking_rig(rig);
  if (HasFatalFailure()) return;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 1.0);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  rig.tx->set_drop_filter(drop_faults);
  rig.plant->inject_estop_pressed(1, true);  // leg 2's E-stop: it faults at once
  double t_fault = -1;
  ASSERT_TRUE(rig.run_until(
      [&] {
        if (t_fault < 0 && rig.leg(2).state().mode == LegMode::kFaulted) t_fault = rig.now();
        return rig.brain.mode == BrainMode::kHalted;
      },
      2.0));
  EXPECT_EQ(rig.leg(2).state().fault, FaultReason::kEStopLatched);
  EXPECT_EQ(rig.brain.halt.leg, 2);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kLegSilent);
  // Bound: 2 missed rounds + the deadline after its last estimate (250 ms), +1 tick.
  EXPECT_LE(rig.now() - t_fault, 0.27);
  rig.step();
  rig.step();
  EXPECT_TRUE(all_braked(rig));
  std::printf("fault report lost: halted on silence %.0f ms after the fault\n", 1e3 * (rig.now() - t_fault));
}

// A homing failure (a screw that cannot reach its switch in time) halts the robot, naming the leg.
TEST(BrainNode, HomingTimeoutHaltsTheRobotAndNamesTheLeg) {
  Rig rig;
  std::string why;
  plant::PlantConfig pc = stand_plant();
  pc.initial_pose = plant::InitialPose::kMiddle;
  LegNodeConfig lc;
  lc.screw_home_timeout = 4.0;
  ASSERT_TRUE(rig.init(pc, lc, &why)) << why;
  // Leg 1's L1 is held back by a load that leaves it creeping at ≈ 0.5 mm/s under the
  // feed-forward duty of the homing speed (a few mm/s once the PI has wound up): it moves
  // (so the encoder watch is quiet) but cannot cover the 21.5 mm to its switch within the
  // 4 s stage timeout configured here.
  const plant::JointParams& p = rig.plant->params(0, hal::Joint::kL1);
  const LegNodeModel& lm = rig.leg_models[0];
  const double v_creep = 0.0005;
  const double u = std::fabs(feedforward_pwm(lm.velocity[0].feedforward, -lm.config.screw_home_speed));
  const double ue = p.gain_reverse * (u - p.dead_band_reverse) / (1.0 - p.dead_band_reverse);
  const double load = p.max_force * ue - p.coulomb[0] - v_creep * (p.max_force / p.max_speed + p.viscous[0]);
  rig.plant->set_joint_load(0, hal::Joint::kL1, load);
  brain_node_request_home(rig.brain);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode == BrainMode::kHalted; }, 30.0));
  EXPECT_EQ(rig.brain.halt.leg, 1);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kHomingTimeout);
  EXPECT_EQ(rig.brain.halt.joint, 0);
  EXPECT_NEAR(rig.now(), 4.0, 0.1);
  EXPECT_GT(rig.plant->truth(0, hal::Joint::kL1).position, rig.robot.legs[0].geometry.L1_min + 0.002);
  for (int i = 2; i <= 6; ++i) EXPECT_EQ(rig.leg(i).state().mode, LegMode::kHalted);
  std::printf("homing timeout reported at %.2f s\n", rig.now());
}

}  // namespace
}  // namespace hexplorer::control
