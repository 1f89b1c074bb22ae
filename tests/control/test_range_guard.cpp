// The joint-range guard of the leg's position control (leg_position_control.hpp): a lead
// screw whose target runs to the end of its range (kept `target_clearance` inside, as the
// transfer's IK keeps it) stops at least half that clearance inside — short of the
// under-travel switch on the end — for drives as fast as their maps say and up to 1.3 ×
// faster, with motor lags up to the configured τ_m, whether its target descends smoothly
// or it is handed to position control while running toward the end; and it still arrives
// at the target.  Handed over at speed without the guard, it runs onto the switch (the
// case is real).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control_fixture.hpp"
#include "hexplorer/control/leg_position_control.hpp"

namespace hexplorer::control {
namespace {

using namespace detail_node;

constexpr double kLo = 0.059, kHi = 0.102;  // the shipped screws' range [m]
constexpr double kCounts = 1.1e-6;          // [m/count]

struct Outcome {
  double min_q = 1.0;     ///< the least screw length reached [m]
  double final_q = 0.0;   ///< after the hold [m]
};

/// One screw (L1) of a leg node under position control, its target descending from 75 mm
/// to kLo + clearance along a half cosine of peak speed `rate` (a transfer's smooth end)
/// and held there; the drive `speed_factor` × faster than
/// the map, with lag `tau`.  `guarded`: through position_step (the guard), else the bare
/// position PI.
Outcome descend(double speed_factor, double tau, double rate, bool guarded, double q0 = 0.075, double v0 = 0.0) {
  // A screw of the shipped robot's size (≈ 80 mm/s at full PWM), its loops set up as
  // make_leg_node_model sets them.
  test::JointPlant p = test::screw_plant();
  p.K_fwd = 0.090;
  p.K_rev = 0.088;
  LegNodeModel m;
  m.geometry.L1_min = m.geometry.L2_min = kLo;
  m.geometry.L1_max = m.geometry.L2_max = kHi;
  m.geometry.theta3_min = -0.5;
  m.geometry.theta3_max = 0.5;
  m.config.motor_tau = 0.05;
  for (PositionPiModel& pm : m.position) {
    pm.feedforward = p.true_map();
    pm.kp = 1.0 / (4.0 * m.config.motor_tau);
    pm.ki = 0.5 * pm.kp * pm.kp;
    pm.v_max = 0.9 * feedforward_max_speed(pm.feedforward);
    pm.a_max = 0.5;
    pm.motor_tau = m.config.motor_tau;
    pm.tolerance = 5e-5;
    pm.dt = 0.01;
  }
  p.K_fwd *= speed_factor;
  p.K_rev *= speed_factor;
  p.tau = tau;
  p.q = q0;
  p.v = v0;
  LegNodeState st;
  st.q = JointCoords{p.q, 0.08, 0.0};
  for (auto& pp : st.ppi) pp = PositionPiState{};
  const double end = kLo + m.config.target_clearance[0];
  Outcome out;
  const double start = p.q;
  const double T = 0.5 * M_PI * (start - end) / rate;  // the descent's duration [s]
  double counted_prev = std::floor(p.q / kCounts) * kCounts;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    const double target = t >= T ? end : end + 0.5 * (start - end) * (1.0 + std::cos(M_PI * t / T));
    const double counted = std::floor(p.q / kCounts) * kCounts;
    st.q.L1 = counted;
    st.v_meas[0] = k == 0 ? v0 : (counted - counted_prev) / 0.01;
    counted_prev = counted;
    double pwm = 0.0;
    if (guarded) {
      hal::LegCommands cmd;
      position_step(m, st, JointCoords{target, 0.08, 0.0}, cmd);
      pwm = cmd.pwm[0];
    } else {
      pwm = position_pi_step(m.position[0], st.ppi[0], target, counted).pwm;
    }
    for (int s = 0; s < 10; ++s) {
      p.step(pwm, 0.001);
      out.min_q = std::min(out.min_q, p.q);
    }
  }
  out.final_q = p.q;
  return out;
}

TEST(RangeGuard, AScrewChasingATargetToTheEndOfItsRangeStopsShortOfTheSwitchAndArrives) {
  const double end = kLo + LegNodeConfig{}.target_clearance[0];
  for (double f : {1.0, 1.15, 1.3})
    for (double tau : {0.02, 0.035, 0.05})
      for (double rate : {0.01, 0.03, 0.05}) {
        const Outcome o = descend(f, tau, rate, /*guarded=*/true);
        EXPECT_GT(o.min_q, kLo + 0.5 * LegNodeConfig{}.target_clearance[0]) << "drive " << f << " × its map, τ " << tau << " s, target at " << rate << " m/s";
        EXPECT_NEAR(o.final_q, end, 6e-5) << "drive " << f << " × its map, τ " << tau << " s";
      }
}

// A screw handed to position control while it runs toward the end of its range (a transfer
// that starts from velocity control, its loop at rest at the joint): the loop's braking
// envelope bounds the command only, and the drive coasts its lag past the target.
TEST(RangeGuard, AScrewHandedOverAtSpeedNearTheEndStopsShortOfTheSwitch) {
  for (double f : {1.0, 1.3})
    for (double tau : {0.02, 0.035, 0.05})
      for (double v0 : {-0.02, -0.04, -0.06}) {
        const Outcome o = descend(f, tau, 0.01, /*guarded=*/true, kLo + 0.003, v0);
        EXPECT_GT(o.min_q, kLo + 0.5 * LegNodeConfig{}.target_clearance[0]) << "drive " << f << " × its map, τ " << tau << " s, at " << v0 << " m/s";
      }
  EXPECT_LT(descend(1.0, 0.05, 0.01, /*guarded=*/false, kLo + 0.003, -0.06).min_q, kLo);
}

}  // namespace
}  // namespace hexplorer::control
