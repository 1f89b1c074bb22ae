// Position PI (§5.2.2) on a first-order-plus-integrator joint with dead band and Coulomb
// friction: full-travel moves without overshoot, with a correct and with mis-calibrated
// feed-forward maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control_fixture.hpp"
#include "hexplorer/control/position_pi.hpp"

namespace hexplorer::control {
namespace {

struct Joint {
  const char* name;
  test::JointPlant plant;
  double resolution;  ///< encoder [unit/count]
  double lo, hi;      ///< travel [unit]
  PositionPiModel model;
  double settle_bound;  ///< asserted full-travel settling time [s]
};

PositionPiModel screw_model(const FeedforwardMap& map) {
  PositionPiModel m;
  m.feedforward = map;
  m.kp = 5.0;               // ≤ 1/(4 τ) = 6.25 /s for τ = 0.04 s
  m.ki = 20.0;
  m.integral_band = 0.001;  // 1 mm
  m.integral_limit = 0.003;
  m.v_max = 0.02;           // < 0.0209 m/s, the slowest map's full-PWM speed
  m.a_max = 0.1;
  m.motor_tau = 0.04;
  m.tolerance = 5e-5;       // 0.05 mm ≈ 45 counts
  m.dt = 0.01;
  return m;
}
PositionPiModel hip_model(const FeedforwardMap& map) {
  PositionPiModel m;
  m.feedforward = map;
  m.kp = 3.5;               // ≤ 1/(4 τ) = 4.2 /s for τ = 0.06 s
  m.ki = 10.0;
  m.integral_band = 0.05;
  m.integral_limit = 0.05;
  m.v_max = 0.24;           // < 0.245 rad/s, the slowest map's full-PWM speed
  m.a_max = 1.0;
  m.motor_tau = 0.06;
  m.tolerance = 1.5 * 0.0031;  // 1.5 counts
  m.dt = 0.01;
  return m;
}

struct MoveResult {
  double overshoot = 0;  ///< largest true excursion past the target, in the direction of travel [unit]
  double arrive = -1;    ///< time to the controller's `arrived` [s]
  double settle = -1;    ///< time after which |q_true − target| ≤ 2·tolerance for good [s]
  double final_error = 0;
  double max_pwm = 0;
};

// Runs one move from the plant's position to `target` for `duration` s: controller at
// 100 Hz on the quantized position (cell centre), plant integrated at 1 kHz.
MoveResult run_move(Joint& j, PositionPiState& st, double target, double duration) {
  MoveResult r;
  const double dir = target > j.plant.q ? 1.0 : -1.0;
  const double band = 2.0 * j.model.tolerance;
  for (int k = 0; k * j.model.dt < duration; ++k) {
    const double t = k * j.model.dt;
    const double q_meas = (std::floor(j.plant.q / j.resolution) + 0.5) * j.resolution;
    const PositionPiOutput o = position_pi_step(j.model, st, target, q_meas);
    r.max_pwm = std::max(r.max_pwm, std::fabs(o.pwm));
    if (o.arrived && r.arrive < 0) r.arrive = t;
    EXPECT_LE(std::fabs(o.pwm), 1.0);
    EXPECT_LE(dir * (o.r - target), 0.0) << "the shaped setpoint passed the target";
    for (int s = 0; s < 10; ++s) {
      j.plant.step(o.pwm, j.model.dt / 10.0);
      r.overshoot = std::max(r.overshoot, dir * (j.plant.q - target));
    }
    if (std::fabs(j.plant.q - target) > band) r.settle = -1;
    else if (r.settle < 0) r.settle = t + j.model.dt;
  }
  r.final_error = j.plant.q - target;
  return r;
}

void full_travel(const char* name, test::JointPlant plant, double resolution, double lo, double hi,
                 const FeedforwardMap& map, const PositionPiModel& model, double settle_bound,
                 const char* map_name) {
  Joint j{name, plant, resolution, lo, hi, model, settle_bound};
  std::string why;
  ASSERT_TRUE(is_valid_position_pi(j.model, &why)) << why;
  (void)map;
  j.plant.q = lo + 0.3 * resolution;
  PositionPiState st;
  position_pi_reset(st, j.plant.q);
  const double span = hi - lo;
  const double targets[] = {hi, lo, lo + 0.5 * span, lo + 0.52 * span, hi - 0.1 * span, lo};
  for (double target : targets) {
    const double from = j.plant.q;
    const double move = std::fabs(target - from);
    const double duration = move / model.v_max + 3.0;
    const MoveResult r = run_move(j, st, target, duration);
    std::printf("  %-6s %-22s %8.4f -> %8.4f: settle %.2f s (arrived %.2f s), overshoot %.2e, final error %+.2e, max |PWM| %.2f\n",
                name, map_name, from, target, r.settle, r.arrive, r.overshoot, r.final_error, r.max_pwm);
    // No overshoot beyond the arrival tolerance, on the TRUE position: the controller sees
    // the joint only through its tolerance (the hip: 1.5 counts) and the PWM is cut there,
    // so the coast after the cut (speed × τ_m) is what is left.  The E-stop switches sit
    // millimetres beyond the travel.
    EXPECT_LE(r.overshoot, model.tolerance) << name << " " << map_name << " to " << target;
    EXPECT_GT(r.arrive, 0.0) << name << " " << map_name << " never arrived at " << target;
    ASSERT_GT(r.settle, 0.0) << name << " " << map_name << " never settled at " << target;
    // Settling: the travel at v_max plus the braking and creeping time.
    if (move > 0.9 * span) {
      EXPECT_LT(r.settle, settle_bound) << name << " " << map_name;
    }
    EXPECT_LT(std::fabs(r.final_error), 2.0 * model.tolerance);
  }
}

struct MapCase {
  const char* name;
  double gain_error, dead_zone_error;
};
constexpr MapCase kMaps[] = {{"exact map", 0.0, 0.0},
                             {"map +15% speed -30% dz", 0.15, -0.30},
                             {"map -15% speed +30% dz", -0.15, 0.30}};

TEST(PositionPi, LeadScrewFullTravelNoOvershoot) {
  // L1: 0.059 .. 0.102 m, the full 43 mm stroke.  43 mm at 20 mm/s is 2.15 s; 3 s allows the
  // acceleration (0.2 s) and the creep into the 0.05 mm tolerance.
  for (const MapCase& c : kMaps) {
    const test::JointPlant p = test::screw_plant();
    const FeedforwardMap map = test::mis_calibrated(p, c.gain_error, c.dead_zone_error);
    full_travel("L1", p, 1.1e-6, 0.059, 0.102, map, screw_model(map), 3.0, c.name);
  }
}

TEST(PositionPi, HipFullTravelNoOvershoot) {
  // θ3: ±30°, the full 60°.  1.047 rad at 0.24 rad/s is 4.4 s; 5.5 s allows the rest.
  const double lo = -0.5235987756, hi = 0.5235987756;
  for (const MapCase& c : kMaps) {
    const test::JointPlant p = test::hip_plant();
    const FeedforwardMap map = test::mis_calibrated(p, c.gain_error, c.dead_zone_error);
    full_travel("theta3", p, 0.0031, lo, hi, map, hip_model(map), 5.5, c.name);
  }
}

TEST(PositionPi, HoldsAndReengages) {
  test::JointPlant p = test::screw_plant();
  const PositionPiModel m = screw_model(p.true_map());
  PositionPiState st;
  p.q = 0.08;
  position_pi_reset(st, p.q);
  // At the target: no output.
  PositionPiOutput o = position_pi_step(m, st, 0.08, 0.08);
  EXPECT_TRUE(o.arrived);
  EXPECT_EQ(o.pwm, 0.0);
  // Within tolerance of the target: still nothing.
  o = position_pi_step(m, st, 0.08 + 0.5 * m.tolerance, 0.08);
  EXPECT_EQ(o.pwm, 0.0);
  // Pushed off by more than 2·tolerance: drives back (positive error → positive PWM).
  o = position_pi_step(m, st, 0.08, 0.08 - 3.0 * m.tolerance);
  EXPECT_FALSE(o.arrived);
  EXPECT_GT(o.pwm, 0.0);
  // A non-finite measurement stops the joint.
  o = position_pi_step(m, st, 0.08, std::nan(""));
  EXPECT_EQ(o.pwm, 0.0);
}

// A target moving at 10 mm/s for 1.5 s, then still: the lag behind it once the setpoint has
// caught up (t ≥ 0.5 s), and the overshoot after it stops (its rate then 0).  Measured, exact
// map: fed the rate under 0.05 µm behind, without it 1.90 mm (v/k_p = 2 mm); past the
// stopped target 0.19 mm fed the rate (the coast: v τ_m = 0.4 mm at most), 0.012 mm without.
struct Tracking {
  double lag = 0.0, overshoot = 0.0;
};
Tracking track_ramp(bool feed_rate) {
  test::JointPlant p = test::screw_plant();
  const PositionPiModel m = screw_model(p.true_map());
  PositionPiState st;
  p.q = 0.07;
  position_pi_reset(st, p.q);
  const double v = 0.01;
  Tracking r;
  for (int k = 0; k < 300; ++k) {
    const double t = k * m.dt;
    const bool moving = t < 1.5;
    const double target = 0.07 + v * std::min(t, 1.5);
    const double q_meas = (std::floor(p.q / 1.1e-6) + 0.5) * 1.1e-6;
    const PositionPiOutput o = position_pi_step(m, st, target, q_meas, feed_rate && moving ? v : 0.0);
    EXPECT_LE(std::fabs(o.pwm), 1.0);
    for (int s = 0; s < 10; ++s) p.step(o.pwm, m.dt / 10.0);
    if (moving && t >= 0.5) r.lag = std::max(r.lag, target - p.q);
    if (!moving) r.overshoot = std::max(r.overshoot, p.q - (0.07 + 1.5 * v));
  }
  return r;
}

// The hip: its tolerance (1.5 counts, 4.7 mrad) is several periods of a slow target's motion
// (0.05 rad/s: 0.5 mrad a period).  Fed the rate it tracks from an arrived start; the quantized
// encoder (3.1 mrad a count) sets the floor of the lag.
double track_hip_ramp(bool feed_rate, double rate_fed) {
  test::JointPlant p = test::hip_plant();
  const PositionPiModel m = hip_model(p.true_map());
  PositionPiState st;
  p.q = 0.1;
  position_pi_reset(st, p.q);
  const double v = 0.05;
  double lag = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double t = k * m.dt;
    const double target = 0.1 + v * t;
    const double q_meas = (std::floor(p.q / 0.0031) + 0.5) * 0.0031;
    const PositionPiOutput o = position_pi_step(m, st, target, q_meas, feed_rate ? rate_fed : 0.0);
    for (int s = 0; s < 10; ++s) p.step(o.pwm, m.dt / 10.0);
    if (t >= 1.0) lag = std::max(lag, std::fabs(target - p.q));
  }
  return lag;
}

TEST(PositionPi, FedTheTargetsRateACoarseJointTracksATargetMovingLessThanItsToleranceAPeriod) {
  const double fed = track_hip_ramp(true, 0.05), plain = track_hip_ramp(false, 0.0);
  std::printf("hip target at 0.05 rad/s: lag %.2f mrad fed its rate, %.2f mrad without\n", 1e3 * fed, 1e3 * plain);
  EXPECT_LT(fed, 0.6e-3);  // twice the measured 0.28 mrad (18.97 without the rate)
  // A non-finite rate is a still target: the same as no rate.
  EXPECT_EQ(track_hip_ramp(true, std::nan("")), plain);
}

TEST(PositionPi, FedTheTargetsRateItTracksAMovingTargetInsteadOfTrailingIt) {
  const Tracking fed = track_ramp(true), plain = track_ramp(false);
  std::printf("moving target at 10 mm/s: lag %.4f mm fed its rate, %.4f mm without; past the stopped target "
              "%.4f / %.4f mm\n",
              1e3 * fed.lag, 1e3 * plain.lag, 1e3 * fed.overshoot, 1e3 * plain.overshoot);
  EXPECT_GT(plain.lag, 0.0015);  // v / k_p = 2 mm: the envelope's first-order lag
  EXPECT_LT(fed.lag, 0.01e-3);    // measured under 0.05 µm (10 µm: 9 counts)
  // Past the target once it stops: less than the joint's coast at the rate (v τ_m = 0.4 mm).
  EXPECT_LT(fed.overshoot, 0.3e-3);
}

TEST(PositionPi, ValidationNamesTheProblem) {
  const test::JointPlant p = test::screw_plant();
  PositionPiModel m = screw_model(p.true_map());
  std::string why;
  EXPECT_TRUE(is_valid_position_pi(m, &why)) << why;
  m.v_max = 0.03;  // beyond what the map reaches at full PWM
  EXPECT_FALSE(is_valid_position_pi(m, &why));
  EXPECT_NE(why.find("v_max"), std::string::npos);
  m = screw_model(p.true_map());
  m.feedforward.forward.speed[1] = 0.0;
  EXPECT_FALSE(is_valid_position_pi(m, &why));
  EXPECT_NE(why.find("feed-forward"), std::string::npos);
}

TEST(PositionPi, FloatInstantiation) {
  PositionPiModelTpl<float> m;
  m.feedforward = make_linear_feedforward_map(0.1f, 0.3f, 0.1f, 0.3f);
  m.v_max = 0.2f;
  m.tolerance = 0.005f;
  m.integral_band = 0.05f;
  m.integral_limit = 0.05f;
  PositionPiStateTpl<float> st;
  position_pi_reset(st, 0.0f);
  const PositionPiOutputTpl<float> o = position_pi_step(m, st, 0.5f, 0.0f);
  EXPECT_GT(o.pwm, 0.0f);
  EXPECT_TRUE(is_valid_position_pi(m));
}

}  // namespace
}  // namespace hexplorer::control
