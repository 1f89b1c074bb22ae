// control::RobotRuntime (include/hexplorer/control/robot_runtime.hpp): the order of one
// step, the legs-only and split-transport configurations, a switched-off leg, the
// lifecycle's errors naming the leg, the halt in words, and the walk's bookkeeping on the
// plant.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "hexplorer/control/robot_runtime.hpp"
#include "node_fixture.hpp"
#include "probe_leg.hpp"

namespace hexplorer::control {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using test::ProbeLeg;
using test::ProbeLog;

/// A runtime on six probe legs (the shipped robot, its gait models).
struct ProbeRobot {
  ProbeLog log;
  gait::GaitModels gait;
  RobotRuntimeConfig config;
  RobotRuntime runtime;
  hal::Time t{};

  ProbeRobot() {
    config.hardware = [this](LegSlot slot) { return std::make_unique<ProbeLeg>(log, slot); };
    config.feedforward = [](LegSlot) {
      LegFeedforward ff;
      for (auto& j : ff.joint) j = make_linear_feedforward_map(0.1, 0.05, 0.1, 0.05);
      return ff;
    };
  }
  bool init(std::string* why) {
    RobotModel robot = test::shipped_robot();
    if (!gait::make_gait_models(robot, gait::GaitConfig{}, gait, why)) return false;
    log.brain = &runtime.brain();
    return runtime.init(robot, gait, config, why);
  }
  void step() { runtime.step(t += RobotRuntime::kPeriod, gait::BodyInputs{}); }
};

TEST(RobotRuntime, AStepRunsTheBeforeHookTheBrainLegsOneToSixThenTheAfterHook) {
  ProbeRobot r;
  int before = -1, after = -1;
  std::uint64_t brain_ticks_before = 99;
  r.config.before_legs = [&](hal::Time) {
    before = r.log.sequence++;
    brain_ticks_before = r.runtime.brain().ticks;
  };
  r.config.after_legs = [&](hal::Time) { after = r.log.sequence++; };
  std::string why;
  ASSERT_TRUE(r.init(&why)) << why;
  for (std::uint64_t n = 1; n <= 3; ++n) {
    r.step();
    EXPECT_EQ(brain_ticks_before, n - 1) << "the before hook runs ahead of the brain";
    EXPECT_LT(before, r.log.read_stamp[0]);
    for (LegSlot s : kLegSlots) {
      const std::size_t k = s.index();
      EXPECT_EQ(r.log.brain_ticks_at_read[k], n) << "leg " << s.number().value() << " reads after the brain's tick";
      if (k > 0) {
        EXPECT_LT(r.log.read_stamp[k - 1], r.log.read_stamp[k]) << "legs in order 1..6";
      }
      EXPECT_EQ(r.log.reads[k], static_cast<int>(n));
      EXPECT_EQ(r.log.writes[k], static_cast<int>(n));
    }
    EXPECT_LT(r.log.read_stamp[5], after);
  }
}

TEST(RobotRuntime, LegsOnlyNeverTicksTheBrainAndRunsOnTheCallersTransport) {
  ProbeRobot r;
  InProcessTransport tx;
  r.config.transport = &tx;
  r.config.brain_enabled = false;
  std::string why;
  ASSERT_TRUE(r.init(&why)) << why;
  EXPECT_EQ(&r.runtime.transport(), &tx);
  EXPECT_EQ(r.runtime.in_process_transport(), nullptr);
  brain_node_request_home(r.runtime.brain());
  for (int k = 0; k < 20; ++k) r.step();
  EXPECT_EQ(r.runtime.brain().ticks, 0u);
  EXPECT_EQ(r.runtime.brain().mode, BrainMode::kIdle);
  for (int n : r.log.reads) EXPECT_EQ(n, 20);
  r.runtime.set_brain_enabled(true);
  r.step();
  EXPECT_EQ(r.runtime.brain().ticks, 1u);
}

TEST(RobotRuntime, TheBrainTalksOnItsOwnTransportWhenGivenOne) {
  ProbeRobot r;
  InProcessTransport legs_tx, brain_tx;
  r.config.transport = &legs_tx;
  r.config.brain_transport = &brain_tx;
  std::string why;
  ASSERT_TRUE(r.init(&why)) << why;
  brain_node_request_home(r.runtime.brain());
  for (int k = 0; k < 5; ++k) r.step();
  EXPECT_GT(brain_tx.pending(leg_endpoint(1), MessageKind::kHomeCommand), 0) << "the brain homes leg 1";
  EXPECT_EQ(legs_tx.pending(leg_endpoint(1), MessageKind::kHomeCommand), 0);
}

TEST(RobotRuntime, ASwitchedOffLegIsNotTicked) {
  ProbeRobot r;
  std::string why;
  ASSERT_TRUE(r.init(&why)) << why;
  r.step();
  const std::size_t off = LegNumber(3).slot().index(), on = LegNumber(2).slot().index();
  r.runtime.set_leg_enabled(LegNumber(3), false);
  for (int k = 0; k < 4; ++k) r.step();
  EXPECT_EQ(r.log.reads[off], 1);
  EXPECT_EQ(r.log.writes[off], 1);
  EXPECT_EQ(r.log.reads[on], 5);
  r.runtime.set_leg_enabled(LegNumber(3), true);
  r.step();
  EXPECT_EQ(r.log.reads[off], 2);
}

TEST(RobotRuntime, ALifecycleFailureNamesTheLegAndLeavesTheRuntimeEmpty) {
  ProbeRobot r;
  r.log.fail_configure_slot = LegNumber(3).slot().value();
  std::string why;
  EXPECT_FALSE(r.init(&why));
  EXPECT_THAT(why, StartsWith("leg 3: "));
  EXPECT_THAT(why, HasSubstr("no bus"));
  EXPECT_FALSE(r.runtime.ready());
  r.step();  // nothing to run
  for (int n : r.log.reads) EXPECT_EQ(n, 0);
}

TEST(RobotRuntime, AMissingBackendNamesTheLeg) {
  ProbeRobot r;
  r.config.hardware = [&](LegSlot slot) -> std::unique_ptr<hal::LegHardware> {
    if (slot == LegNumber(4).slot()) return nullptr;
    return std::make_unique<ProbeLeg>(r.log, slot);
  };
  std::string why;
  EXPECT_FALSE(r.init(&why));
  EXPECT_EQ(why, "leg 4: no hardware backend");
}

TEST(RobotRuntime, TheHaltInWordsCarriesTheDetailTheJointAndTheFigure) {
  HaltReport h;
  h.halted = true;
  h.leg = 5;
  h.reason = FaultReason::kEncoder;
  h.joint = 2;
  h.value = 0.004071;
  EXPECT_EQ(describe_halt(h), "leg 5: encoder fault (count frozen while driven), joint hip (figure 0.00407)");
  h = HaltReport{};
  h.leg = 2;
  h.reason = FaultReason::kKinematics;
  h.detail = FaultDetail::kJacobianSingular;
  EXPECT_EQ(describe_halt(h), "leg 2: kinematics failure (Newton/Jacobian/IK): Jacobian singular");
  h.detail = FaultDetail::kNone;
  h.reason = FaultReason::kEStopLatched;
  EXPECT_EQ(describe_halt(h), "leg 2: E-stop latched");
}

TEST(RobotRuntime, TheWalksBookkeepingFindsTheFirstFaultAndTheBrakedRobot) {
  test::Rig rig;  // the runtime on the plant, `braked` from the nodes (no callback)
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  ASSERT_TRUE(test::bring_up_walking(rig, 0.01));
  RobotRuntime& robot = rig.runtime;
  robot.start_walk(rig.t);
  rig.run_until([] { return false; }, 1.0);
  EXPECT_TRUE(std::isnan(robot.first_fault_time()));
  EXPECT_TRUE(std::isnan(robot.all_braked_time())) << "walking: motors run";
  EXPECT_FALSE(robot.halted());
  rig.plant->inject_estop_pressed(LegNumber(2).slot(), true);
  ASSERT_TRUE(rig.run_until([&] { return robot.halted(); }, 2.0));
  rig.run_until([] { return false; }, 0.5);
  EXPECT_GE(robot.first_fault_time(), 1.0);
  EXPECT_LE(robot.first_fault_time(), robot.halt_time());
  EXPECT_GE(robot.all_braked_time(), robot.first_fault_time());
  EXPECT_EQ(robot.halt_report().leg, 2);
  EXPECT_EQ(robot.halt_reason(), "leg 2: E-stop latched");
  for (LegSlot s : kLegSlots) EXPECT_TRUE(rig.plant->brake_engaged(s)) << "slot " << s.value();
}

}  // namespace
}  // namespace hexplorer::control
