// Variable duty factor β(t), eq. 3.12 (duty_factor.hpp).
#include "hexplorer/gait/duty_factor.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace {

using hexplorer::gait::duty_factor;
using hexplorer::gait::input_scale_for_duty_factor;
using hexplorer::gait::support_foot_speed_bound;

constexpr double kUmax = 0.05;  // 5 cm/s (§3.2)
constexpr double kRmax = 0.35;  // an example r_max [m]

TEST(DutyFactor, OneAtRest) { EXPECT_DOUBLE_EQ(duty_factor(0.0, 0.0, 0.0, kRmax, kUmax), 1.0); }

TEST(DutyFactor, HandComputedValues) {
  // |v| = U_max → β = ½ (tripod).
  EXPECT_DOUBLE_EQ(duty_factor(0.03, 0.04, 0.0, kRmax, kUmax), 0.5);
  // Pure yaw: |ω| r_max = U_max → ½, and the sign of ω does not matter.
  EXPECT_DOUBLE_EQ(duty_factor(0.0, 0.0, kUmax / kRmax, kRmax, kUmax), 0.5);
  EXPECT_DOUBLE_EQ(duty_factor(0.0, 0.0, -kUmax / kRmax, kRmax, kUmax), 0.5);
  // |v| = U_max/2 → β = 2/3.
  EXPECT_NEAR(duty_factor(0.025, 0.0, 0.0, kRmax, kUmax), 2.0 / 3.0, 1e-15);
  // Table 4.4 inputs: v = (−0.01, −0.01) m/s, ω = 0.05 rad/s.
  const double v_av = std::sqrt(2e-4) + 0.05 * kRmax;
  EXPECT_DOUBLE_EQ(support_foot_speed_bound(-0.01, -0.01, 0.05, kRmax), v_av);  // (3.11)
  EXPECT_NEAR(duty_factor(-0.01, -0.01, 0.05, kRmax, kUmax), kUmax / (v_av + kUmax), 1e-15);
}

TEST(DutyFactor, MonotoneAndBounded) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> v(-0.2, 0.2), w(-0.5, 0.5);
  for (int k = 0; k < 10000; ++k) {
    const double vx = v(rng), vz = v(rng), wy = w(rng);
    const double beta = duty_factor(vx, vz, wy, kRmax, kUmax);
    EXPECT_GT(beta, 0.0);
    EXPECT_LE(beta, 1.0);
    EXPECT_LE(duty_factor(1.1 * vx, 1.1 * vz, 1.1 * wy, kRmax, kUmax), beta);  // faster → lower β
  }
}

TEST(DutyFactor, InputScaleKeepsTheFloor) {
  EXPECT_DOUBLE_EQ(input_scale_for_duty_factor(0.01, 0.0, 0.0, kRmax, kUmax), 1.0);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> v(-0.3, 0.3), w(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double vx = v(rng), vz = v(rng), wy = w(rng);
    for (const double beta_min : {0.5, 0.6, 2.0 / 3.0}) {
      const double s = input_scale_for_duty_factor(vx, vz, wy, kRmax, kUmax, beta_min);
      EXPECT_GT(s, 0.0);
      EXPECT_LE(s, 1.0);
      const double beta = duty_factor(s * vx, s * vz, s * wy, kRmax, kUmax);
      if (s < 1.0) {
        EXPECT_NEAR(beta, beta_min, 1e-12);
      } else {
        EXPECT_GE(beta, beta_min);
      }
    }
  }
}

TEST(DutyFactor, FloatScalar) {
  EXPECT_NEAR(duty_factor(0.03f, 0.04f, 0.0f, 0.35f, 0.05f), 0.5f, 1e-6f);
}

}  // namespace
