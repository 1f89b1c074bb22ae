// Mathematical modulo and circular phase distances (modulo.hpp; thesis eq. 3.4 corrected).
#include "hexplorer/gait/modulo.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace {

using hexplorer::gait::mod;
using hexplorer::gait::mod1;
using hexplorer::gait::mod2pi;
using hexplorer::gait::phase_difference;
using hexplorer::gait::phase_distance;

TEST(GaitModulo, PositiveAndNegativeArguments) {
  EXPECT_DOUBLE_EQ(mod1(0.25), 0.25);
  EXPECT_DOUBLE_EQ(mod1(3.5), 0.5);
  EXPECT_DOUBLE_EQ(mod1(-0.25), 0.75);  // eq. 3.4 as printed gives ⌈0.25⌉ − (−0.25) = 1.25
  EXPECT_DOUBLE_EQ(mod1(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(mod1(-2.75), 0.25);
  EXPECT_DOUBLE_EQ(mod(7.0, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(mod(-7.0, 3.0), 2.0);
  EXPECT_NEAR(mod2pi(-0.5), 2.0 * hexplorer::kPi<double> - 0.5, 1e-15);
}

TEST(GaitModulo, ResultAlwaysInHalfOpenInterval) {
  // x a hair below 0: x − ⌊x⌋ rounds to 1.0; the result must still be < 1.
  EXPECT_LT(mod1(-1e-17), 1.0);
  EXPECT_GE(mod1(-1e-17), 0.0);
  EXPECT_LT(mod1(-std::numeric_limits<double>::denorm_min()), 1.0);
  EXPECT_LT(mod1(-1e-9f), 1.0f);
  EXPECT_LT(mod2pi(-1e-17), 2.0 * hexplorer::kPi<double>);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> dist(-1e3, 1e3);
  for (int k = 0; k < 100000; ++k) {
    const double x = dist(rng);
    const double r = mod1(x);
    ASSERT_GE(r, 0.0);
    ASSERT_LT(r, 1.0);
    EXPECT_NEAR(std::remainder(x - r, 1.0), 0.0, 1e-12);
  }
}

TEST(GaitModulo, NonFiniteStaysNonFinite) {
  EXPECT_TRUE(std::isnan(mod1(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_FALSE(std::isfinite(mod1(std::numeric_limits<double>::infinity())));
}

TEST(GaitModulo, CircularPhaseDistance) {
  EXPECT_NEAR(phase_distance(0.99, 0.01), 0.02, 1e-15);
  EXPECT_NEAR(phase_difference(0.01, 0.99), 0.02, 1e-15);
  EXPECT_NEAR(phase_difference(0.99, 0.01), -0.02, 1e-15);
  EXPECT_NEAR(phase_distance(0.0, 1.0 - 1e-16), 0.0, 1e-15);
  EXPECT_NEAR(phase_distance(0.25, 0.75), 0.5, 1e-15);
  EXPECT_NEAR(phase_distance(3.3, -0.7), 0.0, 1e-12);
}

}  // namespace
