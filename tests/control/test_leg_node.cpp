// The leg node on the plant backend (legs swimming): homing (§2.2.4) and its faults, the
// node's position controllers over the full travel of each joint, its velocity
// controllers' steady-state error.  (Its allocations: test_leg_node_allocations.cpp.)
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using test::Rig;

/// Homes leg `n` alone (no brain): the home command through the transport.
bool home_one(Rig& rig, LegNumber n, double seconds = 60.0) {
  rig.brain_enabled = false;
  HomeCommandMsg h{};
  h.leg = static_cast<std::uint8_t>(n.value());
  send_message(*rig.tx, kBrainEndpoint, leg_endpoint(n), h);
  return rig.run_until([&] { return rig.leg(n).state().mode != LegMode::kHoming &&
                                    rig.leg(n).state().mode != LegMode::kUnhomed; },
                       seconds);
}

TEST(LegNode, EveryLegHomesAndItsJointCoordinatesMatchTheTruth) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  for (LegNumber n : kLegNumbers) {
    const int i = n.value();
    ASSERT_TRUE(home_one(rig, n)) << "leg " << i;
    const LegNodeState& s = rig.leg(n).state();
    ASSERT_EQ(s.mode, LegMode::kHomed) << "leg " << i << ": " << to_string(s.fault);
    // Joint coordinates against the plant's truth (at rest on the switches).
    const double eL1 = s.q.L1 - rig.plant->truth(n.slot(), hal::Joint::kL1).position;
    const double eL2 = s.q.L2 - rig.plant->truth(n.slot(), hal::Joint::kL2).position;
    const double e3 = s.q.theta3 - rig.plant->truth(n.slot(), hal::Joint::kHip).position;
    EXPECT_LT(std::fabs(eL1), 30e-6) << "leg " << i;
    EXPECT_LT(std::fabs(eL2), 30e-6) << "leg " << i;
    EXPECT_LT(std::fabs(e3), 0.0062) << "leg " << i;  // two hip counts
    std::printf("leg %d homed in %.2f s: errors L1 %.1f um, L2 %.1f um, hip %.4f rad\n", i,
                s.homing_duration, 1e6 * eL1, 1e6 * eL2, e3);
  }
}

TEST(LegNode, StuckHipEncoderDuringHomingFaultsInsteadOfHanging) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  const LegNumber leg(3);
  rig.plant->inject_encoder_stuck(leg.slot(), hal::Joint::kHip, true);
  ASSERT_TRUE(home_one(rig, leg));
  const LegNodeState& s = rig.leg(leg).state();
  EXPECT_EQ(s.mode, LegMode::kFaulted);
  EXPECT_EQ(s.fault, FaultReason::kEncoder);
  EXPECT_EQ(s.fault_joint, 2);
  EXPECT_EQ(s.mode_at_fault, LegMode::kHoming);
  EXPECT_TRUE(rig.plant->brake_engaged(leg.slot()));
  HomeResultMsg r{};
  ASSERT_TRUE(receive_message(*rig.tx, kBrainEndpoint, r));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, FaultReason::kEncoder);
}

TEST(LegNode, HipSwitchThatNeverTriggersIsATimeout) {
  // A hip driven against a load it cannot overcome at the homing controller's duty, with
  // the encoder watch off: only the stage timeout can end the homing — and does.
  Rig rig;
  std::string why;
  LegNodeConfig lc;
  lc.encoder_watch = false;
  lc.hip_home_timeout = 3.0;
  ASSERT_TRUE(rig.init({}, lc, &why)) << why;
  const LegNumber leg(4);
  rig.plant->set_joint_load(leg.slot(), hal::Joint::kHip, 1e3);  // its hip pushed toward +
  ASSERT_TRUE(home_one(rig, leg));
  const LegNodeState& s = rig.leg(leg).state();
  EXPECT_EQ(s.mode, LegMode::kFaulted);
  EXPECT_EQ(s.fault, FaultReason::kHomingTimeout);
  EXPECT_EQ(s.fault_joint, 2);
  EXPECT_GE(s.fault_value, 3.0);
}

/// Runs the node's position controller of joint `j` on leg `leg` (homed) from where it
/// is to `target`; returns {overshoot beyond the target in the direction of motion,
/// settling time into ±band} in the node's encoder coordinates.
struct StepResult {
  double overshoot = 0.0, settle = -1.0, final_error = 0.0;
};
StepResult position_step(Rig& rig, LegNumber leg, std::size_t j, double target, double band, double seconds) {
  const std::size_t k = leg.slot().index();
  const LegNodeModel& m = rig.leg_models[k];
  LegNodeState& st = rig.leg(leg).state();
  hal::LegHardwareComponent& hw = *rig.hw[k];
  hal::LegSensors s;
  hw.read(rig.t, Rig::kPeriod, s);
  detail_node::joints_from_counts(m, st, s);
  const double q0[3] = {st.q.L1, st.q.L2, st.q.theta3};
  PositionPiState ps;
  position_pi_reset(ps, q0[j]);
  const double dir = target > q0[j] ? 1.0 : -1.0;
  StepResult r;
  double last_out = 0.0;
  const int n = static_cast<int>(seconds / 0.01);
  for (int i = 0; i < n; ++i) {
    rig.t += Rig::kPeriod;
    hw.read(rig.t, Rig::kPeriod, s);
    detail_node::joints_from_counts(m, st, s);
    const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
    hal::LegCommands c;
    c.brake = false;
    c.pwm[j] = position_pi_step(m.position[j], ps, target, q[j]).pwm;
    hw.write(rig.t, Rig::kPeriod, c);
    // The encoder's view (the homing offset's own error, < 30 µm, is the homing test's).
    hal::LegSensors after = rig.plant->sense(leg.slot());
    detail_node::joints_from_counts(m, st, after);
    const double qa[3] = {st.q.L1, st.q.L2, st.q.theta3};
    const double truth = qa[j];
    r.overshoot = std::max(r.overshoot, dir * (truth - target));
    if (std::fabs(truth - target) > band) last_out = (i + 1) * 0.01;
    r.final_error = truth - target;
  }
  r.settle = last_out;
  return r;
}

TEST(LegNode, PositionStepsAcrossTheFullTravelDoNotOvershoot) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  const LegNumber leg(2);
  ASSERT_TRUE(home_one(rig, leg));
  ASSERT_EQ(rig.leg(leg).state().mode, LegMode::kHomed);
  const LegGeometry& g = rig.leg_models[leg.slot().index()].geometry;
  const LegNodeModel& m = rig.leg_models[leg.slot().index()];
  struct Case { std::size_t j; double lo, hi; };
  // Full travel, 1 mm / 0.02 rad inside the switches (a step onto a switch is a fault).
  const Case cases[3] = {{0, g.L1_min + 0.001, g.L1_max - 0.001},
                         {1, g.L2_min + 0.001, g.L2_max - 0.001},
                         {2, g.theta3_min + 0.02, g.theta3_max - 0.02}};
  for (const Case& c : cases) {
    const double res = m.resolution[c.j];
    const double band = m.position[c.j].tolerance + 2.0 * res + m.backlash[c.j];
    for (double target : {c.lo, c.hi, c.lo}) {
      const StepResult r = position_step(rig, leg, c.j, target, band, 8.0);
      std::printf("%s -> %.4f: overshoot %.2g, settled within %.2g in %.2f s, final error %.2g\n",
                  kJointNames[c.j], target, r.overshoot, band, r.settle, r.final_error);
      // No overshoot beyond the arrival band (tolerance + 2 counts + backlash): the joint
      // never passes the target by more than the coast after the controller has let go.
      EXPECT_LE(r.overshoot, band) << kJointNames[c.j];
      // Full travel (43 mm at ≤ 20 mm/s; 1 rad at ≤ 0.25 rad/s) settles within 6 s.
      EXPECT_GE(r.settle, 0.0);
      EXPECT_LE(r.settle, 6.0) << kJointNames[c.j];
      EXPECT_LE(std::fabs(r.final_error), band) << kJointNames[c.j];
    }
  }
}

TEST(LegNode, VelocityStepsReachTheirSpeedWithSmallSteadyStateError) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  const LegNumber leg(1);
  ASSERT_TRUE(home_one(rig, leg));
  const std::size_t k = leg.slot().index();
  const LegNodeModel& m = rig.leg_models[k];
  LegNodeState& st = rig.leg(leg).state();
  hal::LegHardwareComponent& hw = *rig.hw[k];
  struct Case { std::size_t j; double v; double start; };
  const LegGeometry& g = m.geometry;
  const Case cases[] = {{0, 0.002, g.L1_min + 0.005}, {0, 0.005, g.L1_min + 0.005}, {0, 0.010, g.L1_min + 0.005},
                        {0, -0.005, g.L1_max - 0.005},
                        {2, 0.05, g.theta3_min + 0.05}, {2, 0.10, g.theta3_min + 0.05}, {2, 0.20, g.theta3_min + 0.05},
                        {2, -0.10, g.theta3_max - 0.05}};
  for (const Case& c : cases) {
    const double start[3] = {c.j == 0 ? c.start : 0.5 * (g.L1_min + g.L1_max), 0.5 * (g.L2_min + g.L2_max),
                             c.j == 2 ? c.start : 0.0};
    for (std::size_t j = 0; j < 3; ++j) position_step(rig, leg, j, start[j], 1e9, 0.0);
    // Move to the start by the position controller of the joint under test.
    position_step(rig, leg, c.j, c.start, 1e9, 4.0);
    VelocityPiState vs;
    EdgeKalmanState es;
    hal::LegSensors s;
    const double T = 2.0;
    double q_a = 0, q_b = 0;
    for (int i = 0; i < static_cast<int>(T / 0.01); ++i) {
      rig.t += Rig::kPeriod;
      hw.read(rig.t, Rig::kPeriod, s);
      const double v = edge_kalman_step(m.estimator[c.j], es, hal::to_seconds(rig.t),
                                        static_cast<std::int64_t>(s.counts[c.j]));
      hal::LegCommands cmd;
      cmd.brake = false;
      cmd.pwm[c.j] = velocity_pi_step(m.velocity[c.j], vs, c.v, v).pwm;
      hw.write(rig.t, Rig::kPeriod, cmd);
      const double truth = rig.plant->truth(leg.slot(), static_cast<hal::Joint>(c.j)).position;
      if (i == 99) q_a = truth;  // steady state: the last second
      q_b = truth;
    }
    hal::LegCommands brake;
    hw.write(rig.t, Rig::kPeriod, brake);
    const double v_mean = (q_b - q_a) / 1.0;
    const double err = v_mean - c.v;
    const double bound = 0.05 * std::fabs(c.v) + (c.j == 2 ? 0.005 : 0.0001);
    std::printf("%s step to %+.3f: mean speed over the 2nd second %+.4f (error %+.2g, bound %.2g)\n",
                kJointNames[c.j], c.v, v_mean, err, bound);
    EXPECT_LE(std::fabs(err), bound) << kJointNames[c.j] << " " << c.v;
    (void)st;
  }
}

}  // namespace
}  // namespace hexplorer::control
