// Crab angle α = atan2(v_z, v_x) in [0, 2π) (crab_angle.hpp; thesis eq. 3.2 with atan2).
#include "hexplorer/gait/crab_angle.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace {

using hexplorer::gait::crab_angle;
using hexplorer::gait::crab_angle_or_hold;
constexpr double kPi = hexplorer::kPi<double>;

TEST(CrabAngle, AllFourQuadrants) {
  EXPECT_DOUBLE_EQ(crab_angle(1.0, 0.0), 0.0);              // toward leg 1
  EXPECT_NEAR(crab_angle(1.0, 1.0), kPi / 4, 1e-15);
  EXPECT_NEAR(crab_angle(0.0, 1.0), kPi / 2, 1e-15);        // v_x = 0: eq. 3.2 as printed divides by 0
  EXPECT_NEAR(crab_angle(-1.0, 1.0), 3 * kPi / 4, 1e-15);
  EXPECT_NEAR(crab_angle(-1.0, 0.0), kPi, 1e-15);
  EXPECT_NEAR(crab_angle(-1.0, -1.0), 5 * kPi / 4, 1e-15);  // tan⁻¹(v_z/v_x) would give π/4
  EXPECT_NEAR(crab_angle(0.0, -1.0), 3 * kPi / 2, 1e-15);
  EXPECT_NEAR(crab_angle(1.0, -1.0), 7 * kPi / 4, 1e-15);
}

TEST(CrabAngle, RangeIsZeroToTwoPi) {
  for (double a = -10.0; a < 10.0; a += 0.01) {
    const double alpha = crab_angle(std::cos(a), std::sin(a));
    EXPECT_GE(alpha, 0.0);
    EXPECT_LT(alpha, 2 * kPi);
    EXPECT_NEAR(std::remainder(alpha - a, 2 * kPi), 0.0, 1e-12);
  }
  EXPECT_LT(crab_angle(1.0, -1e-300), 2 * kPi);
}

TEST(CrabAngle, ScaleInvariantAndFloat) {
  EXPECT_NEAR(crab_angle(0.003, -0.004), crab_angle(3.0, -4.0), 1e-15);
  EXPECT_NEAR(crab_angle(-0.01f, -0.01f), static_cast<float>(5 * kPi / 4), 1e-6f);
}

TEST(CrabAngle, HoldsBelowSpeedThreshold) {
  EXPECT_DOUBLE_EQ(crab_angle(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(crab_angle_or_hold(0.0, 0.0, 1.5, 1e-4), 1.5);
  EXPECT_DOUBLE_EQ(crab_angle_or_hold(1e-5, 0.0, 1.5, 1e-4), 1.5);
  EXPECT_NEAR(crab_angle_or_hold(1e-5, 0.0, -0.5, 1e-4), 2 * kPi - 0.5, 1e-15);
  EXPECT_NEAR(crab_angle_or_hold(0.0, 0.01, 1.5, 1e-4), kPi / 2, 1e-15);
}

}  // namespace
