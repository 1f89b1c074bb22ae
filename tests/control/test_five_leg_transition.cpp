// The five-leg transition of the node backends (control/leg_transition.hpp, the brain's
// DegradeStage in brain_node.hpp; docs/gait.md "Walking on five legs"), end to end on the
// plant rig (brain + six leg nodes, legs swimming): a dead hip encoder under walk-on pauses
// every leg with its foot down, steps the five others one at a time, parks the faulty leg
// with its screws alone and walks on five legs; under halt, or for a fault that leaves the
// leg unable to lift, the robot halts; a second fault on five legs halts naming both legs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hexplorer/control/leg_node.hpp"
#include "hexplorer/control/leg_transition.hpp"
#include "hexplorer/control/robot_runtime.hpp"
#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using ::testing::HasSubstr;
using test::Rig;

/// A rig walking crab-wise (the hip moves in every leg's support, so a dead hip encoder
/// shows within a stroke) under policy `p`.
bool walking_rig(Rig& rig, LegFaultPolicy p, std::string* why) {
  rig.brain_config.on_leg_fault = p;
  if (!rig.init({}, {}, why)) return false;
  rig.input = gait::BodyInputs{0.007, 0.007, 0.0, 0.0};
  brain_node_request_home(rig.brain);
  brain_node_request_walk(rig.brain);
  const bool ok = rig.run_until([&] { return rig.brain.mode == BrainMode::kWalking; }, 300.0);
  if (!ok) {
    if (why) *why = "the rig did not walk";
    return false;
  }
  for (int k = 0; k < 500; ++k) rig.step();  // 5 s into the walk
  return rig.brain.mode == BrainMode::kWalking;
}

void kill_hip_encoder(Rig& rig, LegNumber n) { rig.plant->inject_encoder_stuck(n.slot(), hal::Joint::kHip, true); }

TEST(FiveLegTransition, ADeadHipEncoderPausesStepsParksAndWalksOnFive) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(walking_rig(rig, LegFaultPolicy::kWalkOn, &why)) << why;
  const LegNumber g(5);
  kill_hip_encoder(rig, g);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 10.0));
  EXPECT_EQ(rig.brain.mode, BrainMode::kDegrading);
  EXPECT_EQ(rig.brain.parked_leg, 5);
  // Every leg pauses with its foot down (the faulty one lowered by its screws), then each
  // healthy leg steps in turn; the faulty leg's hip gets no duty from the fault on.
  ASSERT_TRUE(rig.run_until([&] { return rig.all_legs(LegMode::kPaused); }, 10.0));
  const double hip0 = rig.plant->truth(g.slot(), hal::Joint::kHip).position;
  int stepping_at_once = 0;
  ASSERT_TRUE(rig.run_until([&] {
    int n = 0;
    for (LegNumber k : kLegNumbers) n += rig.leg(k).state().mode == LegMode::kStepping;
    stepping_at_once = std::max(stepping_at_once, n);
    EXPECT_EQ(rig.plant->commands(g.slot()).pwm[2] == 0.0 || rig.plant->brake_engaged(g.slot()), true);
    return rig.leg(g).state().mode == LegMode::kParked;
  }, 60.0)) << to_string(rig.leg(g).state().mode);
  EXPECT_EQ(stepping_at_once, 1) << "one step at a time";
  // Parked: clear of the support height by most of the clearance, the hip where it was.
  const LegNodeState& p = rig.leg(g).state();
  const gait::LegGaitModel& gm = rig.leg_models[g.slot().index()].gait;
  EXPECT_GT(p.kin.p_LegFoot(1), gm.y_support + 0.8 * (gm.y_clear - gm.y_support));
  EXPECT_NEAR(rig.plant->truth(g.slot(), hal::Joint::kHip).position, hip0, 0.011);  // the backlash
  // Walking on five: the others on the five-leg gait of leg 5, the parked leg never in
  // support and sending no estimates.
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.five_legs; }, 5.0));
  const std::uint64_t estimates = p.estimates_sent;
  const double phi0 = rig.brain.gait.phi;
  ASSERT_FALSE(rig.run_until([&] {
    if (rig.brain.mode != BrainMode::kWalking) return true;
    return rig.leg(g).state().mode != LegMode::kParked;
  }, 30.0)) << describe_halt(rig.brain.halt);
  EXPECT_EQ(rig.leg(g).state().estimates_sent, estimates);
  EXPECT_GT(rig.brain.gait.phi - phi0, 1.0) << "at least a cycle of the five-leg gait in 30 s";
  EXPECT_GE(rig.brain.gait.beta, gait::kFiveLegDutyFactorFloor - 1e-9);
  for (LegNumber k : kLegNumbers)
    if (k != g) {
      EXPECT_EQ(rig.leg(k).state().mode, LegMode::kWalking) << "leg " << k.value();
      EXPECT_EQ(rig.leg(k).active_model().gait.parked_leg, 5) << "leg " << k.value();
    }
}

TEST(FiveLegTransition, UnderTheHaltPolicyADeadHipEncoderHalts) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(walking_rig(rig, LegFaultPolicy::kHalt, &why)) << why;
  kill_hip_encoder(rig, LegNumber(2));
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 10.0));
  EXPECT_EQ(rig.brain.mode, BrainMode::kHalted);
  EXPECT_EQ(rig.brain.halt.leg, 2);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kEncoder);
  EXPECT_EQ(rig.brain.halt.parked_leg, 0);
}

TEST(FiveLegTransition, AFaultThatLeavesTheLegUnableToLiftHalts) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(walking_rig(rig, LegFaultPolicy::kWalkOn, &why)) << why;
  rig.plant->inject_encoder_stuck(LegNumber(3).slot(), hal::Joint::kL1, true);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 20.0));
  EXPECT_EQ(rig.brain.mode, BrainMode::kHalted);
  EXPECT_EQ(rig.brain.halt.leg, 3);
  EXPECT_EQ(rig.brain.parked_leg, 0);
}

TEST(FiveLegTransition, ASecondFaultOnFiveLegsHaltsNamingBothLegs) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(walking_rig(rig, LegFaultPolicy::kWalkOn, &why)) << why;
  kill_hip_encoder(rig, LegNumber(5));
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.five_legs || rig.brain.mode == BrainMode::kHalted; }, 90.0));
  ASSERT_TRUE(rig.brain.five_legs) << describe_halt(rig.brain.halt);
  kill_hip_encoder(rig, LegNumber(2));
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode == BrainMode::kHalted; }, 30.0));
  EXPECT_EQ(rig.brain.halt.leg, 2);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kEncoder);
  EXPECT_EQ(rig.brain.halt.parked_leg, 5);
  const std::string words = describe_halt(rig.brain.halt);
  EXPECT_THAT(words, HasSubstr("leg 2: "));
  EXPECT_THAT(words, HasSubstr("leg 5 parked"));
  // Every motor held: the halted legs and the parked one.
  ASSERT_TRUE(rig.run_until([&] {
    for (LegSlot s : kLegSlots)
      if (!rig.plant->brake_engaged(s)) return false;
    return true;
  }, 1.0));
}

GaitBroadcastMsg broadcast_with_tick(std::uint32_t tick) {
  GaitBroadcastMsg b{};
  b.beta = 0.7;
  b.dt = 0.1;
  b.direction = 1;
  b.tick = tick;
  return b;
}

// A faulty leg pauses on the brain's order with a broadcast still queued from before the
// brain heard of its fault: that broadcast must not start it walking (a leg walking alone on
// the six-leg gait gets no broadcast while the others step, and halts on the brain's timeout).
TEST(FiveLegTransition, APausedFaultyLegIgnoresTheBroadcastsQueuedWhileItWasFaulted) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  const LegNodeModel& m = rig.leg_models[2];
  LegNodeState st;
  st.mode = LegMode::kFaulted;
  st.fault = FaultReason::kEncoder;
  st.fault_joint = 2;  // the hip: a fault that leaves the leg able to lift
  st.q = m.q_start;
  ASSERT_TRUE(forward_kinematics(m.geometry, st.q, st.kin, m.config.fk).converged());
  InProcessTransport tx;
  ASSERT_TRUE(send_message(tx, kBrainEndpoint, kAllLegs, broadcast_with_tick(42)));
  ModeChangeMsg pause{};
  pause.request = ModeRequest::kPause;
  pause.leg = 3;
  pause.tick = 43;
  ASSERT_TRUE(send_message(tx, kBrainEndpoint, kAllLegs, pause));
  detail_node::faulted_messages(m, st, tx);
  ASSERT_EQ(st.mode, LegMode::kPaused);
  hal::LegSensors s{};
  hal::LegCommands extra{};
  detail_node::handle_messages(m, st, s, tx, extra);
  EXPECT_EQ(st.mode, LegMode::kPaused);
  // one sent before the pause but read after it
  ASSERT_TRUE(send_message(tx, kBrainEndpoint, kAllLegs, broadcast_with_tick(42)));
  detail_node::handle_messages(m, st, s, tx, extra);
  EXPECT_EQ(st.mode, LegMode::kPaused);
}

// A broadcast sent just before the pause can be read after it (a bus orders frames per kind
// only; in one leg tick the mode changes are read first).  Walking on it would start the
// paused leg on the six-leg gait in the middle of the transition.
TEST(FiveLegTransition, APausedLegWalksOnNoBroadcastSentBeforeThePause) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(walking_rig(rig, LegFaultPolicy::kWalkOn, &why)) << why;
  const std::uint32_t next = rig.brain.gait.tick;  // the tick the brain broadcasts next
  for (LegNumber n : kLegNumbers) {
    SCOPED_TRACE(n.value());
    const LegNodeModel& m = rig.leg_models[n.slot().index()];
    LegNodeState st = rig.leg(n).state();
    ASSERT_EQ(st.mode, LegMode::kWalking);
    hal::LegSensors s{};
    hal::LegCommands extra{};
    InProcessTransport tx;
    // the pause and the broadcast before it, read in one tick
    ASSERT_TRUE(send_message(tx, kBrainEndpoint, kAllLegs, broadcast_with_tick(next - 1)));
    ASSERT_TRUE(send_message(tx, kBrainEndpoint, kAllLegs, ModeChangeMsg{ModeRequest::kPause, 5, FaultReason::kNone, next}));
    detail_node::handle_messages(m, st, s, tx, extra);
    EXPECT_EQ(st.mode, LegMode::kPaused);
    // an older one read a tick later
    ASSERT_TRUE(send_message(tx, kBrainEndpoint, kAllLegs, broadcast_with_tick(next - 3)));
    detail_node::handle_messages(m, st, s, tx, extra);
    EXPECT_EQ(st.mode, LegMode::kPaused);
    // the walk on five resumes with the next tick
    ASSERT_TRUE(send_message(tx, kBrainEndpoint, kAllLegs, broadcast_with_tick(next)));
    detail_node::handle_messages(m, st, s, tx, extra);
    EXPECT_EQ(st.mode, LegMode::kWalking);
  }
}

TEST(FiveLegTransition, ThePauseTicksCompareAcrossTheWrap) {
  LegNodeState st;
  st.mode = LegMode::kParked;
  st.pause_tick = 2;  // the brain's tick wrapped just before the pause
  EXPECT_TRUE(detail_node::stale_broadcast(st, broadcast_with_tick(0xFFFFFFFFu)));
  EXPECT_TRUE(detail_node::stale_broadcast(st, broadcast_with_tick(1)));
  EXPECT_FALSE(detail_node::stale_broadcast(st, broadcast_with_tick(2)));
  EXPECT_FALSE(detail_node::stale_broadcast(st, broadcast_with_tick(3)));
  st.mode = LegMode::kWalking;  // outside the transition no broadcast is stale
  EXPECT_FALSE(detail_node::stale_broadcast(st, broadcast_with_tick(1)));
}

TEST(FiveLegTransition, OnlyADeadHipEncoderLeavesTheLegAbleToLift) {
  constexpr FaultDetail none = FaultDetail::kNone;
  EXPECT_TRUE(liftable_fault(FaultReason::kEncoder, 2, none));
  EXPECT_FALSE(liftable_fault(FaultReason::kEncoder, 0, none));
  EXPECT_FALSE(liftable_fault(FaultReason::kEncoder, 1, none));
  EXPECT_FALSE(liftable_fault(FaultReason::kEStopLatched, kNoJoint, none));
  EXPECT_FALSE(liftable_fault(FaultReason::kLimitSwitch, 2, none));
  EXPECT_FALSE(liftable_fault(FaultReason::kLegSilent, kNoJoint, none));
  // a hip encoder told by the hip's limit switch: the hip is at its range's end
  EXPECT_FALSE(liftable_fault(FaultReason::kEncoder, 2, FaultDetail::kCountAwayFromSwitch));
}

}  // namespace
}  // namespace hexplorer::control
