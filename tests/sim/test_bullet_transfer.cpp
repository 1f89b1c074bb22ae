// The physics defaults (BulletSimulationConfig: U_max = 5 cm/s, bullet::physics_gait_config's
// overlapped transfer with a 35 mm step; include/hexplorer/gait/transfer_trajectory.hpp):
//  (a) forward (0°) and at 60°, at 1.5 and 2 cm/s and at the gait's limit (U_max (1/β_min −
//      1) = 5 cm/s), 20 s: no fall, no halt, S_M > 0;
//  (b) the legs' support time fraction, from the telemetry, is eq. 3.12's β of the filtered
//      command at U_max = 5 cm/s within 5 %;
//  (c) the transfer feet clear the ground and the drives stay within the robot's speed limits.
// Speeds between (2.5–4 cm/s, β 0.56–0.67) halt on "foot contact lost in support" at 0° and
// 60°: a 5-leg phase unloads the foot opposite the transfer leg mid-support (docs/simulation.md,
// "The transfer at 5 cm/s"); not tested here.  Seed 1, from the home pose; wall time ≈ 3 s a walk.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bullet_fixture.hpp"
#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/gait/duty_factor.hpp"
#include "shipped_model.hpp"

namespace {

using hexplorer::kLegSlots;
using hexplorer::LegSlot;
using hexplorer::RobotModel;
using hexplorer::gait::BodyInputs;
using hexplorer::bullet::BulletSimulation;
using hexplorer::bullet::BulletSimulationConfig;
using hexplorer::sim::TelemetryRow;

const RobotModel& robot() { return hexplorer::test::shipped_robot(); }
constexpr double kPi = 3.14159265358979323846;
constexpr double kWalk = 20.0;  ///< [s]
constexpr double kFrom = 5.0;   ///< statistics from here on: the input filter has settled [s]

/// What one walk did, from the telemetry and the leg nodes' own state each control tick.
struct WalkStats {
  bool halted = false, fell = false;
  std::string why;
  double min_margin = 1.0;
  double unstable_run = 0.0, unstable_max = 0.0;  ///< S_M < 0: the current and the longest run [s]
  int transfers = 0;         ///< complete transfers after kFrom
  double sphere_min = 1e9;   ///< the foot sphere's highest point off the ground, least over the transfers [m]
  double sphere_sum = 0.0;
  double fk_sum = 0.0;       ///< the kinematic foot's (FK) highest point above the support height [m]
  double target_sum = 0.0;   ///< the commanded target's highest point above the support height [m]
  double target_speed = 0.0; ///< the commanded target's fastest speed [m/s]
  std::array<double, 3> joint_max{};  ///< fastest |q̇| in a transfer {L1, L2 [m/s], hip [rad/s]}
  std::array<long, 6> support_rows{};
  long rows = 0;
  double beta_312_sum = 0.0;  ///< eq. 3.12 of the filtered command, summed per row
  double sphere_mean() const { return transfers ? sphere_sum / transfers : 0.0; }
  double fk_mean() const { return transfers ? fk_sum / transfers : 0.0; }
  double target_mean() const { return transfers ? target_sum / transfers : 0.0; }
  double beta_312() const { return rows ? beta_312_sum / static_cast<double>(rows) : 0.0; }
  double support_fraction(std::size_t k) const {
    return rows ? static_cast<double>(support_rows[k]) / static_cast<double>(rows) : 0.0;
  }
};

WalkStats walk(double speed, double heading_deg) {
  const double h = heading_deg * kPi / 180.0;
  const BodyInputs cmd{speed * std::cos(h), speed * std::sin(h), 0.0, 0.0};
  BulletSimulation sim;
  EXPECT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home()));  // the physics defaults, seed 1
  const double u_max = sim.robot().u_max, r_max = sim.gait_models().r_max;
  WalkStats s;
  std::array<bool, 6> in_transfer{}, counted{}, had_target{};
  std::array<double, 6> sphere{}, fk{}, target{};
  std::array<hexplorer::Vec3<double>, 6> last_target{};
  const double dt = 0.01;
  while (sim.time() < kWalk - 1e-9 && !sim.halt().halted && !sim.fell()) {
    sim.gait_tick(cmd, [&](const TelemetryRow& r) {
      s.min_margin = std::min(s.min_margin, r.stability_margin);
      s.unstable_run = r.stability_margin < 0.0 ? s.unstable_run + dt : 0.0;
      s.unstable_max = std::max(s.unstable_max, s.unstable_run);
      const bool window = r.t >= kFrom;
      if (window) {
        ++s.rows;
        s.beta_312_sum += hexplorer::gait::duty_factor(r.cmd_vx, r.cmd_vz, r.cmd_wy, r_max, u_max);  // (3.12)
      }
      for (LegSlot i : kLegSlots) {
        const std::size_t k = i.index();
        const hexplorer::control::LegNodeState& st = sim.leg(i.number()).state();
        const double y_support = sim.gait_models().legs[k].y_support - st.gait.I.heave;
        const bool transfer = !r.legs[k].support;
        if (!transfer && window) ++s.support_rows[k];
        if (transfer && !in_transfer[k]) {  // lift-off
          sphere[k] = fk[k] = target[k] = -1.0;
          counted[k] = window;
          had_target[k] = false;
        }
        if (transfer) {
          if (st.transfer_target_valid) {
            target[k] = std::max(target[k], st.motion.p_target(1) - y_support);
            if (had_target[k])
              s.target_speed = std::max(s.target_speed, (st.motion.p_target - last_target[k]).norm() / dt);
            last_target[k] = st.motion.p_target;
          }
          had_target[k] = st.transfer_target_valid;
          fk[k] = std::max(fk[k], st.kin.p_LegFoot(1) - y_support);
          sphere[k] = std::max(sphere[k], r.legs[k].foot_W.y());
          for (std::size_t j = 0; j < 3; ++j) s.joint_max[j] = std::max(s.joint_max[j], std::abs(st.v_meas[j]));
        }
        if (!transfer && in_transfer[k] && counted[k]) {  // touch-down of a transfer begun after kFrom
          ++s.transfers;
          s.sphere_min = std::min(s.sphere_min, sphere[k]);
          s.sphere_sum += sphere[k];
          s.fk_sum += fk[k];
          s.target_sum += target[k];
        }
        in_transfer[k] = transfer;
      }
    });
  }
  s.halted = sim.halt().halted;
  s.fell = sim.fell();
  s.why = s.halted ? sim.halt().reason : sim.fall_reason();
  double f_min = 1.0, f_max = 0.0;
  for (std::size_t k = 0; k < 6; ++k) {
    f_min = std::min(f_min, s.support_fraction(k));
    f_max = std::max(f_max, s.support_fraction(k));
  }
  std::printf("%.3f m/s at %3.0f deg: %.1f s%s%s, min S_M %.3f; %d transfers, apex above the support height: "
              "target %.1f mm, FK %.1f mm (means), sphere off the ground %.1f mm mean, %.1f mm least; target "
              "≤ %.0f mm/s (%.1f U_max); joints ≤ %.1f / %.1f mm/s, %.3f rad/s; support fraction %.3f–%.3f, eq. "
              "3.12 %.3f\n",
              speed, heading_deg, sim.time(), s.halted || s.fell ? ": " : "", s.why.c_str(), s.min_margin,
              s.transfers, 1e3 * s.target_mean(), 1e3 * s.fk_mean(), 1e3 * s.sphere_mean(), 1e3 * s.sphere_min,
              1e3 * s.target_speed, s.target_speed / u_max, 1e3 * s.joint_max[0], 1e3 * s.joint_max[1],
              s.joint_max[2], f_min, f_max, s.beta_312());
  return s;
}

TEST(BulletTransfer, WalksWithoutHaltOrLostSupportAtZeroAndSixtyDegreesUpToTheGaitsLimit) {
  for (double heading : {0.0, 60.0})
    for (double v : {0.015, 0.02, 0.05}) {
      const WalkStats s = walk(v, heading);
      EXPECT_FALSE(s.fell) << v << " m/s at " << heading << " deg: " << s.why;
      EXPECT_FALSE(s.halted) << v << " m/s at " << heading << " deg: " << s.why;
      // S_M over the closed switches: a foot taking over with its switch still open dips it
      // at a hand-over for a few rows (docs/simulation.md, "Commands walked"); the brain's
      // support watch halts past 0.1 s, the bound held here as in the scripted walk.
      EXPECT_LT(s.unstable_max, 0.1) << v << " m/s at " << heading << " deg";
      EXPECT_GT(s.min_margin, -0.04) << v << " m/s at " << heading << " deg";
    }
}

TEST(BulletTransfer, SupportFractionIsEquationThreeTwelveAtFiveCentimetresPerSecond) {
  // β = U_max / (|v| + U_max): 0.769 at 1.5 cm/s, 0.714 at 2 cm/s, 0.5 at 5 cm/s (eq. 3.12).
  // The six legs' mean support fraction against it; a single leg's spreads by up to ±12 % at
  // 1.5–2 cm/s (its strokes differ, as on ideal joints: docs/gait.md) and ±3 % at 5 cm/s.
  for (double v : {0.015, 0.02, 0.05}) {
    const WalkStats s = walk(v, 0.0);
    ASSERT_FALSE(s.halted || s.fell) << v << " m/s: " << s.why;
    const double beta = s.beta_312();
    EXPECT_NEAR(beta, 0.05 / (v + 0.05), 0.01) << v << " m/s";  // the filtered command is the command
    double mean = 0.0;
    for (std::size_t k = 0; k < 6; ++k) mean += s.support_fraction(k) / 6.0;
    std::printf("%.3f m/s: legs' mean support fraction %.4f, eq. 3.12 %.4f (%+.1f %%)\n", v, mean, beta,
                100.0 * (mean / beta - 1.0));
    EXPECT_NEAR(mean, beta, 0.05 * beta) << v << " m/s";
  }
}

TEST(BulletTransfer, FeetClearTheGroundWithTheDrivesWithinTheirSpeedLimits) {
  const hexplorer::LegModel& leg = robot().legs[0];
  for (double heading : {0.0, 60.0})
    for (double v : {0.02, 0.05}) {
      const WalkStats s = walk(v, heading);
      ASSERT_FALSE(s.halted || s.fell) << v << " m/s at " << heading << " deg: " << s.why;
      ASSERT_GT(s.transfers, 20);
      // Every transfer's sphere leaves the ground by more than the 3 mm early-touch-down height
      // (measured: ≥ 7.5 mm; ≥ 13 mm on average), and the kinematic foot rises to at least
      // 60 % of its target's apex on average (measured 70–77 %: the screws' lag).
      EXPECT_GT(s.sphere_min, 0.005) << v << " m/s at " << heading << " deg";
      EXPECT_GT(s.sphere_mean(), 0.010) << v << " m/s at " << heading << " deg";
      EXPECT_GT(s.fk_mean(), 0.6 * s.target_mean()) << v << " m/s at " << heading << " deg";
      // The drives: within the actuators' no-load speeds (the position loops cap them at 0.9
      // of their maps' full-PWM speed).
      EXPECT_LE(s.joint_max[0], leg.screw1.max_speed) << v << " m/s at " << heading << " deg";
      EXPECT_LE(s.joint_max[1], leg.screw2.max_speed) << v << " m/s at " << heading << " deg";
      EXPECT_LE(s.joint_max[2], leg.hip.max_speed) << v << " m/s at " << heading << " deg";
    }
}

}  // namespace
