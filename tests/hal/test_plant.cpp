// The plant backend (hexplorer::plant): drive curves, self-locking screws, backlash,
// encoder quantization, switches at the model's limits, the E-stop latch, fault injection,
// determinism, and the plant behind the HAL lifecycle (including homing).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hexplorer/hal/hal.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "shipped_model.hpp"

namespace hexplorer::plant {
namespace {

using namespace std::chrono_literals;
using hal::Joint;
using hal::LegCommands;
using hal::LegSensors;

const RobotModel& shipped() { return hexplorer::test::shipped_robot(); }

std::unique_ptr<Plant> make_plant(PlantConfig c = {}, const RobotModel& m = shipped()) {
  std::string why;
  auto p = Plant::create(m, c, &why);
  EXPECT_TRUE(p) << why;
  return p;
}

PlantConfig middle(std::uint64_t seed = 1) {
  PlantConfig c;
  c.seed = seed;
  c.initial_pose = InitialPose::kMiddle;
  return c;
}

LegCommands drive(double u1, double u2, double u3) {
  LegCommands c;
  c.brake = false;
  c.pwm = {u1, u2, u3};
  return c;
}

/// Runs leg `leg` of `p` for `seconds` (from its current time).
void run(Plant& p, LegSlot leg, double seconds) {
  p.advance(leg, p.time(leg) + hal::from_seconds(seconds));
}

LegCommands only(Joint j, double u) {
  LegCommands c = drive(0, 0, 0);
  c.pwm[hal::idx(j)] = u;
  return c;
}

double mid(const JointParams& jp) { return 0.5 * (jp.range_lo + jp.range_hi); }

// ------------------------------------------------------------------------ drives

TEST(PlantDrive, OpenLoopPwmVelocityCurveHasDeadZoneAndAsymmetry) {
  auto p = make_plant(middle());
  const LegSlot leg(1);
  for (Joint j : {Joint::kL1, Joint::kL2, Joint::kHip}) {
    const JointParams& jp = p->params(leg, j);
    std::vector<double> us, vs;
    for (int k = -100; k <= 100; ++k) {
      const double u = 0.01 * k;
      p->set_commands(leg, only(j, u >= 0 ? 0.5 : -0.5));  // take up the backlash toward u
      run(*p, leg, 0.1);
      // Start 2 mm / 0.04 rad inside the end behind the motion: 0.4 s at full speed (80 mm/s
      // screws) must not reach the far E-stop switch.
      const double margin = j == Joint::kHip ? 0.04 : 0.002;
      p->operator_move(leg, j, u >= 0 ? jp.range_lo + margin : jp.range_hi - margin);
      p->set_commands(leg, only(j, u));
      run(*p, leg, 0.3);  // ≥ 6 time constants (τ ≤ 50 ms): the average below within 0.1 %
      const double x0 = p->truth(leg, j).motor_position;
      run(*p, leg, 0.1);
      const double v = (p->truth(leg, j).motor_position - x0) / 0.1;  // average, as §5.2.1
      us.push_back(u);
      vs.push_back(v);
      EXPECT_NEAR(v, jp.steady_speed(u, false), 2e-3 * jp.max_speed) << hal::joint_name(j) << " u=" << u;
      EXPECT_LE(std::abs(v), jp.max_speed * (1 + 1e-12));
    }
    // Monotone, and exactly zero inside the dead zone on both sides.
    double first_fwd = 2, first_rev = -2;
    for (std::size_t k = 0; k < us.size(); ++k) {
      if (k > 0) { EXPECT_GE(vs[k], vs[k - 1] - 1e-9) << hal::joint_name(j); }
      if (vs[k] > 0 && us[k] < first_fwd) first_fwd = us[k];
      if (vs[k] < 0) first_rev = us[k];
    }
    const double bf = jp.breakaway_duty(+1, false), br = jp.breakaway_duty(-1, false);
    EXPECT_GT(bf, 0.05) << hal::joint_name(j);  // a real dead zone
    EXPECT_GT(br, 0.05);
    EXPECT_NEAR(first_fwd, bf, 0.0101) << hal::joint_name(j);
    EXPECT_NEAR(-first_rev, br, 0.0101) << hal::joint_name(j);
    for (std::size_t k = 0; k < us.size(); ++k)
      if (std::abs(us[k]) < std::min(bf, br) - 0.005) { EXPECT_EQ(vs[k], 0.0); }
    // Asymmetric: full duty forward is faster than full duty reverse.
    EXPECT_GT(vs.back() + vs.front(), 0.03 * jp.max_speed) << hal::joint_name(j);
    EXPECT_LT(vs.back(), jp.max_speed);
  }
}

TEST(PlantDrive, FirstOrderResponseIntegratedExactly) {
  // The response from rest is v(t) = v∞ (1 − e^{−t/τ_eff}), independent of the step size.
  PlantConfig fine = middle();
  fine.physics_step = 100us;
  auto a = make_plant(middle());
  auto b = make_plant(fine);
  const LegSlot leg(0);
  const JointParams& jp = a->params(leg, Joint::kL1);
  a->set_commands(leg, only(Joint::kL1, 0.7));
  b->set_commands(leg, only(Joint::kL1, 0.7));
  const double v_inf = jp.steady_speed(0.7, false);
  const double kk = (jp.max_force / jp.max_speed + jp.viscous[0]) / (jp.tau * jp.max_force / jp.max_speed);
  for (int ms = 1; ms <= 200; ++ms) {
    a->advance(leg, hal::Time(std::chrono::milliseconds(ms)));
    b->advance(leg, hal::Time(std::chrono::milliseconds(ms)));
    const double t = 1e-3 * ms;
    ASSERT_NEAR(a->truth(leg, Joint::kL1).velocity, v_inf * (1 - std::exp(-kk * t)), 1e-12);
    ASSERT_NEAR(a->truth(leg, Joint::kL1).motor_position, b->truth(leg, Joint::kL1).motor_position, 1e-12);
  }
  EXPECT_GE(jp.tau, 0.020);
  EXPECT_LE(jp.tau, 0.050);
}

TEST(PlantDrive, FrictionDiffersPerLegAndWithLoad) {
  auto p = make_plant(middle());
  for (LegSlot leg : kLegSlots)
    for (Joint j : {Joint::kL1, Joint::kL2, Joint::kHip}) {
      const JointParams& jp = p->params(leg, j);
      EXPECT_GE(jp.coulomb[1], jp.coulomb[0]);
      EXPECT_GE(jp.viscous[1], jp.viscous[0]);
      if (leg > LegSlot(0)) { EXPECT_NE(jp.coulomb[0], p->params(LegSlot(leg.value() - 1), j).coulomb[0]); }
      EXPECT_LT(jp.steady_speed(0.6, true), jp.steady_speed(0.6, false));
    }
  // Measured: the same duty on a loaded leg (support) is slower than on the stand.
  const LegSlot leg(3);
  const JointParams& hip = p->params(leg, Joint::kHip);
  p->set_commands(leg, only(Joint::kHip, 0.6));
  run(*p, leg, 0.4);
  const double v_air = p->truth(leg, Joint::kHip).velocity;
  p->set_loaded(leg, true);
  EXPECT_TRUE(p->sense(leg).foot_contact);
  run(*p, leg, 0.4);
  const double v_support = p->truth(leg, Joint::kHip).velocity;
  EXPECT_NEAR(v_air, hip.steady_speed(0.6, false), 1e-4);
  EXPECT_NEAR(v_support, hip.steady_speed(0.6, true), 1e-4);
  EXPECT_LT(v_support, 0.9 * v_air);
  p->set_on_stand();
  EXPECT_FALSE(p->sense(leg).foot_contact);
}

TEST(PlantDrive, SpeedIsLimitedByTheMotor) {
  auto p = make_plant(middle());
  for (LegSlot leg : kLegSlots) {
    p->set_commands(leg, drive(1, -1, 1));
    run(*p, leg, 0.3);
    for (Joint j : {Joint::kL1, Joint::kL2, Joint::kHip})
      EXPECT_LE(std::abs(p->truth(leg, j).velocity), p->params(leg, j).max_speed);
  }
  EXPECT_DOUBLE_EQ(p->params(LegSlot(0), Joint::kL1).max_speed, shipped().legs[0].screw1.max_speed);
  EXPECT_DOUBLE_EQ(p->params(LegSlot(0), Joint::kHip).max_speed, shipped().legs[0].hip.max_speed);
}

TEST(PlantDrive, NonBackDrivableScrewHoldsUnderLoad) {
  auto p = make_plant(middle());
  const LegSlot leg(2);
  ASSERT_FALSE(shipped().legs[leg.index()].screw1.back_drivable);
  for (double load : {300.0, -300.0}) {
    p->set_joint_load(leg, Joint::kL1, load);
    p->set_commands(leg, drive(0, 0, 0));  // motors unpowered, brake off
    const double q0 = p->truth(leg, Joint::kL1).position;
    run(*p, leg, 5.0);
    EXPECT_EQ(p->truth(leg, Joint::kL1).position, q0) << load;
    // Driven with the load it still needs the motor, and goes faster than against it.
    p->set_joint_load(leg, Joint::kL1, 0.5 * load);
    p->set_commands(leg, only(Joint::kL1, load > 0 ? 0.6 : -0.6));
    run(*p, leg, 0.3);
    const double v_with = std::abs(p->truth(leg, Joint::kL1).velocity);
    p->set_commands(leg, only(Joint::kL1, load > 0 ? -0.6 : 0.6));
    run(*p, leg, 0.3);
    const double v_against = std::abs(p->truth(leg, Joint::kL1).velocity);
    EXPECT_GT(v_with, v_against);
    EXPECT_GT(v_against, 0.0);
    p->operator_move(leg, Joint::kL1, mid(p->params(leg, Joint::kL1)));
  }
  // The same screw made back-drivable slides under the load; the brake holds it.
  RobotModel m = shipped();
  m.legs[leg.index()].screw1.back_drivable = true;
  auto bd = make_plant(middle(), m);
  bd->set_joint_load(leg, Joint::kL1, 300.0);
  bd->set_commands(leg, drive(0, 0, 0));
  const double q0 = bd->truth(leg, Joint::kL1).position;
  run(*bd, leg, 0.5);
  EXPECT_GT(bd->truth(leg, Joint::kL1).position, q0 + 1e-3);
  LegCommands braked;  // default: brake on
  bd->set_commands(leg, braked);
  const double q1 = bd->truth(leg, Joint::kL1).position;
  run(*bd, leg, 1.0);
  EXPECT_EQ(bd->truth(leg, Joint::kL1).position, q1);
}

TEST(PlantDrive, BrakeHoldsTheJoint) {
  auto p = make_plant(middle());
  LegCommands c = drive(1, 1, 1);
  c.brake = true;
  p->set_commands(LegSlot(0), c);
  const double q = p->truth(LegSlot(0), Joint::kHip).position;
  run(*p, LegSlot(0), 1.0);
  EXPECT_EQ(p->truth(LegSlot(0), Joint::kHip).position, q);
  EXPECT_TRUE(p->brake_engaged(LegSlot(0)));
}

TEST(PlantDrive, HipBacklashShowsAtTheEncoderOnReversal) {
  auto p = make_plant(middle());
  const LegSlot leg(4);
  const JointParams& jp = p->params(leg, Joint::kHip);
  ASSERT_DOUBLE_EQ(jp.backlash, shipped().legs[leg.index()].hip.backlash);
  ASSERT_GT(jp.backlash, 2.0 / jp.counts_per_unit);  // ≈ 3 counts on the shipped model
  p->set_commands(leg, only(Joint::kHip, 0.5));
  run(*p, leg, 0.5);  // forward, engaged
  p->set_commands(leg, only(Joint::kHip, -0.5));
  while (p->truth(leg, Joint::kHip).velocity > 0) run(*p, leg, 0.001);  // the turning point
  const double x0 = p->truth(leg, Joint::kHip).motor_position;
  const double q0 = p->truth(leg, Joint::kHip).position;
  const std::int32_t c0 = p->sense(leg).counts[2];
  double lost = -1;
  for (int ms = 0; ms < 1000 && lost < 0; ++ms) {
    run(*p, leg, 0.001);
    const JointTruth t = p->truth(leg, Joint::kHip);
    if (x0 - t.motor_position < jp.backlash - 1e-9) { EXPECT_EQ(t.position, q0); }  // axle still
    if (p->sense(leg).counts[2] != c0) lost = x0 - t.motor_position;
  }
  // The motor turned through the whole gap (plus at most a count) before the count moved.
  EXPECT_GE(lost, jp.backlash - 1e-9);
  EXPECT_LE(lost, jp.backlash + 1.0 / jp.counts_per_unit + jp.max_speed * 0.001);
  // The screws have none: their count follows the motor at once.
  const JointParams& sp = p->params(leg, Joint::kL1);
  EXPECT_EQ(sp.backlash, 0.0);
  p->set_commands(leg, only(Joint::kL1, 0.5));
  run(*p, leg, 0.3);
  p->set_commands(leg, only(Joint::kL1, -0.5));
  while (p->truth(leg, Joint::kL1).velocity > 0) run(*p, leg, 0.001);
  const double xs = p->truth(leg, Joint::kL1).motor_position;
  const std::int32_t cs = p->sense(leg).counts[0];
  while (p->sense(leg).counts[0] >= cs) run(*p, leg, 0.001);
  EXPECT_LE(xs - p->truth(leg, Joint::kL1).motor_position, 2.0 / sp.counts_per_unit + sp.max_speed * 0.001);
}

// ------------------------------------------------------------------------ encoders

TEST(PlantEncoder, QuantizedAtTheThesisResolutions) {
  auto p = make_plant(middle());
  const LegSlot leg(0);
  EXPECT_NEAR(1.0 / p->params(leg, Joint::kL1).counts_per_unit, 0.0011e-3, 1e-12);
  EXPECT_NEAR(1.0 / p->params(leg, Joint::kL2).counts_per_unit, 0.0011e-3, 1e-12);
  EXPECT_NEAR(1.0 / p->params(leg, Joint::kHip).counts_per_unit, 0.0031, 1e-12);
  for (Joint j : {Joint::kL1, Joint::kHip}) {
    const JointParams& jp = p->params(leg, j);
    const double res = 1.0 / jp.counts_per_unit;
    const double step = res / 20;
    const double start = jp.range_lo + 0.01 * (jp.range_hi - jp.range_lo);
    const int n_counts = std::min(300, static_cast<int>(0.8 * (jp.range_hi - jp.range_lo) * jp.counts_per_unit));
    p->operator_move(leg, j, start);
    std::int32_t prev = p->sense(leg).counts[hal::idx(j)];
    const std::int32_t first = prev;
    std::vector<double> edges;
    for (int k = 1; k <= 20 * n_counts; ++k) {
      const double q = start + k * step;
      p->operator_move(leg, j, q);
      const std::int32_t c = p->sense(leg).counts[hal::idx(j)];
      ASSERT_GE(c - prev, 0);
      ASSERT_LE(c - prev, 1);  // one count at a time
      if (c != prev) edges.push_back(q);
      prev = c;
    }
    EXPECT_NEAR(prev - first, n_counts, 1);
    ASSERT_GE(edges.size(), static_cast<std::size_t>(n_counts - 1));
    for (std::size_t k = 1; k < edges.size(); ++k) EXPECT_NEAR(edges[k] - edges[k - 1], res, step * 1.01);
  }
}

TEST(PlantEncoder, CountsStartAtZeroWhereverTheLegWas) {
  auto p = make_plant(PlantConfig{});  // random power-on pose
  for (LegSlot leg : kLegSlots) {
    const LegSensors s = p->sense(leg);
    EXPECT_EQ(s.counts, (std::array<std::int32_t, 3>{0, 0, 0}));
    if (leg > LegSlot(0)) { EXPECT_NE(p->truth(leg, Joint::kL1).position, p->truth(LegSlot(leg.value() - 1), Joint::kL1).position); }
  }
}

// ------------------------------------------------------------------------ switches

TEST(PlantSwitches, TriggerAtTheModelsLimits) {
  auto p = make_plant(middle());
  constexpr double e = 1e-7;
  for (LegSlot leg : kLegSlots) {
    const LegGeometry& g = shipped().legs[leg.index()].geometry;
    const double L_min[2] = {g.L1_min, g.L2_min};
    for (int k = 0; k < 2; ++k) {
      const Joint j = k == 0 ? Joint::kL1 : Joint::kL2;
      p->operator_move(leg, j, L_min[k] + e);
      EXPECT_FALSE(p->sense(leg).screw_under_travel[static_cast<std::size_t>(k)]);
      p->operator_move(leg, j, L_min[k]);
      EXPECT_TRUE(p->sense(leg).screw_under_travel[static_cast<std::size_t>(k)]);
      EXPECT_FALSE(p->estop_line(leg));
      p->operator_move(leg, j, L_min[k] - 0.001 + e);  // E-stop 1 mm beyond
      EXPECT_FALSE(p->estop_line(leg));
      p->operator_move(leg, j, L_min[k] - 0.001 - e);
      EXPECT_TRUE(p->estop_line(leg));
      p->operator_move(leg, j, 0.5 * (L_min[k] + (k == 0 ? g.L1_max : g.L2_max)));
    }
    const double deg2 = 2.0 * M_PI / 180.0;
    p->operator_move(leg, Joint::kHip, g.theta3_min + e);
    EXPECT_FALSE(p->sense(leg).hip_under_travel);
    p->operator_move(leg, Joint::kHip, g.theta3_min - e);
    EXPECT_TRUE(p->sense(leg).hip_under_travel);
    EXPECT_FALSE(p->sense(leg).hip_over_travel);
    p->operator_move(leg, Joint::kHip, g.theta3_max - e);
    EXPECT_FALSE(p->sense(leg).hip_over_travel);
    p->operator_move(leg, Joint::kHip, g.theta3_max + e);
    EXPECT_TRUE(p->sense(leg).hip_over_travel);
    EXPECT_FALSE(p->estop_line(leg));
    p->operator_move(leg, Joint::kHip, g.theta3_max + deg2 + e);  // E-stop 2° beyond
    EXPECT_TRUE(p->estop_line(leg));
    p->operator_move(leg, Joint::kHip, g.theta3_min - deg2 + e);
    EXPECT_FALSE(p->estop_line(leg));
    p->operator_move(leg, Joint::kHip, g.theta3_min - deg2 - e);
    EXPECT_TRUE(p->estop_line(leg));
  }
}

TEST(PlantSwitches, DrivenScrewMeetsItsSwitchAtLmin) {
  auto p = make_plant(middle());
  const LegSlot leg(5);
  const JointParams& jp = p->params(leg, Joint::kL2);
  p->set_commands(leg, only(Joint::kL2, -0.8));
  double at = std::nan("");
  for (int ms = 0; ms < 3000; ++ms) {
    run(*p, leg, 0.001);
    if (p->sense(leg).screw_under_travel[1]) {
      at = p->truth(leg, Joint::kL2).position;
      p->set_commands(leg, LegCommands{});  // stop (brake) at the switch
      break;
    }
  }
  EXPECT_LE(at, jp.range_lo);
  EXPECT_GE(at, jp.range_lo - jp.max_speed * 0.001);
  EXPECT_FALSE(p->estop_latched(leg));
}

// ------------------------------------------------------------------------ E-stop

TEST(PlantEstop, LatchesAndBrakesAllThreeMotors) {
  auto p = make_plant(middle());
  const LegSlot leg(2);
  const double theta3_max = shipped().legs[leg.index()].geometry.theta3_max;
  p->operator_move(leg, Joint::kHip, theta3_max - 0.1);
  p->set_commands(leg, drive(0.4, -0.4, 0.8));  // hip runs into over-travel, screws keep going
  bool saw_ir = false;
  double v1 = 0, v2 = 0;
  for (int ms = 0; ms < 5000 && !p->estop_latched(leg); ++ms) {
    v1 = p->truth(leg, Joint::kL1).velocity;
    v2 = p->truth(leg, Joint::kL2).velocity;
    run(*p, leg, 0.001);
    saw_ir = saw_ir || p->sense(leg).hip_over_travel;
  }
  ASSERT_TRUE(p->estop_latched(leg));
  EXPECT_GT(v1, 0.0);  // the screws were running when the hip hit the switch
  EXPECT_LT(v2, 0.0);
  EXPECT_GE(p->truth(leg, Joint::kHip).position, theta3_max + 2.0 * M_PI / 180.0);
  EXPECT_TRUE(saw_ir);  // the IR limit came first, and stopped nothing
  EXPECT_GT(p->truth(leg, Joint::kHip).position, theta3_max);
  std::array<double, 3> held{};
  for (Joint j : {Joint::kL1, Joint::kL2, Joint::kHip}) held[hal::idx(j)] = p->truth(leg, j).position;
  run(*p, leg, 1.0);  // still commanded
  for (Joint j : {Joint::kL1, Joint::kL2, Joint::kHip}) {
    EXPECT_EQ(p->truth(leg, j).position, held[hal::idx(j)]) << hal::joint_name(j);
    EXPECT_EQ(p->truth(leg, j).velocity, 0.0);
  }
  LegSensors s = p->sense(leg);
  EXPECT_TRUE(s.estop_line);
  EXPECT_TRUE(s.estop_latched);
  // Reset refused while the switch is pressed.
  LegCommands reset = drive(0, 0, -0.5);
  reset.estop_reset = true;
  p->set_commands(leg, reset);
  EXPECT_TRUE(p->estop_latched(leg));
  // Pushed off the switch by hand: the line clears, the latch holds until reset.
  p->operator_move(leg, Joint::kHip, theta3_max - 0.05);
  run(*p, leg, 0.1);
  EXPECT_FALSE(p->sense(leg).estop_line);
  EXPECT_TRUE(p->sense(leg).estop_latched);
  EXPECT_EQ(p->truth(leg, Joint::kHip).position, theta3_max - 0.05);
  p->set_commands(leg, reset);
  EXPECT_FALSE(p->estop_latched(leg));
  run(*p, leg, 0.3);
  EXPECT_LT(p->truth(leg, Joint::kHip).position, theta3_max - 0.06);  // moves again
  // The other legs never noticed.
  for (LegSlot other : kLegSlots)
    if (other != leg) { EXPECT_FALSE(p->estop_latched(other)); }
}

TEST(PlantEstop, PressedOrBrokenWireReadsActive) {
  auto p = make_plant(middle());
  p->inject_estop_pressed(LegSlot(1), true);
  p->inject_estop_wire_broken(LegSlot(3), true);
  for (LegSlot leg : {LegSlot(1), LegSlot(3)}) {
    const LegSensors s = p->sense(leg);
    EXPECT_TRUE(s.estop_line);
    EXPECT_TRUE(s.estop_latched);
    p->set_commands(leg, drive(1, 1, 1));
    const double q = p->truth(leg, Joint::kL1).position;
    run(*p, leg, 0.5);
    EXPECT_EQ(p->truth(leg, Joint::kL1).position, q);
  }
  EXPECT_FALSE(p->sense(LegSlot(0)).estop_line);
  p->clear_faults(LegSlot(1));
  EXPECT_FALSE(p->sense(LegSlot(1)).estop_line);
  EXPECT_TRUE(p->sense(LegSlot(1)).estop_latched);  // until reset
  LegCommands reset;
  reset.estop_reset = true;
  p->set_commands(LegSlot(1), reset);
  EXPECT_FALSE(p->sense(LegSlot(1)).estop_latched);
}

// ------------------------------------------------------------------------ faults

TEST(PlantFaults, StuckEncoderFreezesTheCountWhileTheJointMoves) {
  auto p = make_plant(middle());
  const LegSlot leg(0);
  for (Joint j : {Joint::kHip, Joint::kL1}) {
    const std::size_t k = hal::idx(j);
    p->operator_move(leg, j, mid(p->params(leg, j)) - 0.2 * (p->params(leg, j).range_hi - p->params(leg, j).range_lo));
    p->set_commands(leg, only(j, 0.7));
    run(*p, leg, 0.2);
    p->inject_encoder_stuck(leg, j, true);
    const std::int32_t frozen = p->sense(leg).counts[k];
    const double q0 = p->truth(leg, j).position;
    for (int c = 0; c < 50; ++c) {
      run(*p, leg, 0.01);
      ASSERT_EQ(p->sense(leg).counts[k], frozen);
    }
    const double moved = p->truth(leg, j).position - q0;
    EXPECT_GT(moved * p->params(leg, j).counts_per_unit, 20.0) << hal::joint_name(j);
    // Repaired: counting resumes from the frozen value (the motion in between is lost).
    p->inject_encoder_stuck(leg, j, false);
    EXPECT_NEAR(p->sense(leg).counts[k], frozen, 1);
    run(*p, leg, 0.2);
    EXPECT_GT(p->sense(leg).counts[k], frozen + 5) << hal::joint_name(j);
    p->set_commands(leg, LegCommands{});
  }
}

// ------------------------------------------------------------------------ determinism

std::vector<LegSensors> scripted_run(std::uint64_t seed, std::vector<double>* truth) {
  PlantConfig c;
  c.seed = seed;
  auto p = make_plant(c);
  std::vector<LegSensors> out;
  for (int cycle = 0; cycle < 300; ++cycle) {
    const hal::Time t(std::chrono::milliseconds(10 * cycle));
    for (LegSlot leg : kLegSlots) {
      p->advance(leg, t);
      out.push_back(p->sense(leg));
      const double s = std::sin(0.05 * cycle + leg.value());
      p->set_commands(leg, drive(0.6 * s, -0.5 * s, 0.4 * std::cos(0.03 * cycle)));
      p->set_loaded(leg, (cycle / 50 + leg.value()) % 2 == 0);
      for (Joint j : {Joint::kL1, Joint::kL2, Joint::kHip}) truth->push_back(p->truth(leg, j).motor_position);
    }
  }
  return out;
}

TEST(PlantDeterminism, SameSeedSameRun) {
  std::vector<double> ta, tb, tc;
  const auto a = scripted_run(7, &ta);
  const auto b = scripted_run(7, &tb);
  const auto c = scripted_run(8, &tc);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].counts, b[k].counts);
    ASSERT_EQ(a[k].stamp, b[k].stamp);
    ASSERT_EQ(a[k].screw_under_travel, b[k].screw_under_travel);
    ASSERT_EQ(a[k].estop_latched, b[k].estop_latched);
  }
  EXPECT_EQ(ta, tb);  // bit for bit
  EXPECT_NE(ta, tc);
  // The parameters themselves are a function of the seed.
  auto p7 = make_plant(middle(7)), p7b = make_plant(middle(7)), p8 = make_plant(middle(8));
  EXPECT_EQ(p7->params(LegSlot(3), Joint::kHip).coulomb, p7b->params(LegSlot(3), Joint::kHip).coulomb);
  EXPECT_NE(p7->params(LegSlot(3), Joint::kHip).coulomb, p8->params(LegSlot(3), Joint::kHip).coulomb);
}

TEST(PlantDeterminism, BadConfigurationIsRejectedWithAReason) {
  PlantConfig c;
  c.physics_step = 0ms;
  std::string why;
  EXPECT_FALSE(Plant::create(shipped(), c, &why));
  EXPECT_NE(why.find("physics_step"), std::string::npos);
  c = PlantConfig{};
  c.tau = {0.05, 0.02};
  EXPECT_FALSE(Plant::create(shipped(), c, &why));
  EXPECT_NE(why.find("tau"), std::string::npos);
  RobotModel m = shipped();
  m.legs[LegNumber(5).slot().index()].hip.counts_per_unit = 0;
  EXPECT_FALSE(Plant::create(m, PlantConfig{}, &why));
  EXPECT_NE(why.find("leg 5 hip"), std::string::npos) << why;
}

// ------------------------------------------------------------------------ behind the HAL

TEST(PlantHal, LifecycleOverThePlant) {
  auto p = make_plant(middle());
  hal::LegHardwareComponent leg(std::make_unique<PlantLegHardware>(*p, LegSlot(1)));
  EXPECT_EQ(leg.configure(), hal::LifecycleState::kInactive);
  p->inject_estop_pressed(LegSlot(1), true);
  EXPECT_EQ(leg.activate(), hal::LifecycleState::kInactive);  // refuses to start
  EXPECT_NE(leg.last_error().find("E-stop"), std::string::npos) << leg.last_error();
  p->clear_faults(LegSlot(1));
  EXPECT_EQ(leg.activate(), hal::LifecycleState::kActive);
  // The first read after activation starts the clock: no physics for the idle gap.
  const hal::Time t0(std::chrono::hours(1000));
  LegSensors s;
  ASSERT_EQ(leg.read(t0, 10ms, s), hal::ReturnType::kOk);
  EXPECT_EQ(s.stamp, t0);
  EXPECT_TRUE(s.estop_latched);  // pressed earlier; the controller resets it
  LegCommands c = drive(0.8, 0, 0);
  c.estop_reset = true;
  ASSERT_EQ(leg.write(t0, 10ms, c), hal::ReturnType::kOk);
  const double q0 = p->truth(LegSlot(1), Joint::kL1).position;
  for (int k = 1; k <= 10; ++k) {
    const hal::Time t = t0 + k * 10ms;
    ASSERT_EQ(leg.read(t, 10ms, s), hal::ReturnType::kOk);
    c.estop_reset = false;
    ASSERT_EQ(leg.write(t, 10ms, c), hal::ReturnType::kOk);
    EXPECT_EQ(s.stamp, t);
  }
  EXPECT_GT(p->truth(LegSlot(1), Joint::kL1).position, q0 + 1e-3);
  EXPECT_EQ(leg.statistics().cycles, 11u);
  // A NaN duty is the controller's bug: ERROR → on_error brakes → UNCONFIGURED.
  c.pwm[2] = std::nan("");
  EXPECT_EQ(leg.write(t0 + 110ms, 10ms, c), hal::ReturnType::kError);
  EXPECT_EQ(leg.state(), hal::LifecycleState::kUnconfigured);
  EXPECT_NE(leg.last_error().find("non-finite PWM duty on hip"), std::string::npos);
  EXPECT_TRUE(p->brake_engaged(LegSlot(1)));
  // Deactivation brakes too.
  leg.configure();
  leg.activate();
  leg.read(t0 + 120ms, 10ms, s);
  leg.write(t0 + 120ms, 10ms, drive(0.5, 0.5, 0.5));
  EXPECT_FALSE(p->brake_engaged(LegSlot(1)));
  leg.deactivate();
  EXPECT_TRUE(p->brake_engaged(LegSlot(1)));
}

/// The thesis's homing sequence (§2.2.4) run through the HAL on sensors alone.
TEST(PlantHal, HomingFindsTheSwitches) {
  auto p = make_plant(PlantConfig{});  // random power-on pose
  const LegSlot leg(3);
  hal::LegHardwareComponent hw(std::make_unique<PlantLegHardware>(*p, leg));
  ASSERT_EQ(hw.configure(), hal::LifecycleState::kInactive);
  ASSERT_EQ(hw.activate(), hal::LifecycleState::kActive);
  hal::Time t{};
  LegSensors s;
  auto cycle = [&](const LegCommands& c) {
    t += 10ms;
    EXPECT_EQ(hw.read(t, 10ms, s), hal::ReturnType::kOk);
    EXPECT_EQ(hw.write(t, 10ms, c), hal::ReturnType::kOk);
  };
  cycle(LegCommands{});
  // 1–2: both screws retract until their under-travel switches.
  for (int k = 0; k < 1000 && !(s.screw_under_travel[0] && s.screw_under_travel[1]); ++k)
    cycle(drive(s.screw_under_travel[0] ? 0 : -0.2, s.screw_under_travel[1] ? 0 : -0.2, 0));
  ASSERT_TRUE(s.screw_under_travel[0] && s.screw_under_travel[1]);
  // 3: the hip retracts to under-travel; 4: protracts to over-travel (= θ3_max).
  for (int k = 0; k < 1000 && !s.hip_under_travel; ++k) cycle(drive(0, 0, -0.3));
  ASSERT_TRUE(s.hip_under_travel);
  const std::int32_t c_under = s.counts[2];
  for (int k = 0; k < 1000 && !s.hip_over_travel; ++k) cycle(drive(0, 0, 0.3));
  ASSERT_TRUE(s.hip_over_travel);
  cycle(LegCommands{});
  EXPECT_FALSE(s.estop_latched);  // stopped before the E-stop (2° beyond)
  const std::int32_t span = s.counts[2] - c_under;
  const JointParams& hip = p->params(leg, Joint::kHip);
  // ≈ 60° / 0.0031 rad (the thesis's "approximately 350 counts"), plus the overshoot of
  // one 10 ms cycle at each end and the backlash.
  const double nominal = (hip.range_hi - hip.range_lo) * hip.counts_per_unit;
  EXPECT_GT(span, nominal - 2);
  EXPECT_LT(span, nominal + 2 * hip.max_speed * 0.01 * hip.counts_per_unit + 4);
  EXPECT_NEAR(p->truth(leg, Joint::kHip).position, hip.range_hi, hip.max_speed * 0.011);
  EXPECT_NEAR(p->truth(leg, Joint::kL1).position, p->params(leg, Joint::kL1).range_lo, 0.0003);
}

}  // namespace
}  // namespace hexplorer::plant
