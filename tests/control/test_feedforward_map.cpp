// Piecewise-linear PWM ↔ velocity map (§5.2.1): lookups in both directions, both branches,
// the dead zone, and the load-time validation.
#include <gtest/gtest.h>

#include "hexplorer/control/feedforward_map.hpp"

namespace hexplorer::control {
namespace {

FeedforwardMap three_knot_map() {
  FeedforwardMap m;
  m.forward.n = 3;
  m.forward.duty = {0.12, 0.5, 1.0};
  m.forward.speed = {0.0, 0.011, 0.025};
  m.reverse.n = 4;
  m.reverse.duty = {0.10, 0.3, 0.6, 0.9};
  m.reverse.speed = {0.0, 0.004, 0.012, 0.021};
  return m;
}

TEST(FeedforwardMap, KnotsAndSegments) {
  const FeedforwardMap m = three_knot_map();
  EXPECT_TRUE(is_valid_feedforward_map(m));
  // At the knots, exactly (up to one rounding of the interpolation).
  EXPECT_NEAR(feedforward_pwm(m, 0.011), 0.5, 1e-15);
  EXPECT_NEAR(feedforward_velocity(m, 0.5), 0.011, 1e-15);
  EXPECT_NEAR(feedforward_pwm(m, -0.012), -0.6, 1e-15);
  // Mid-segment.
  EXPECT_NEAR(feedforward_velocity(m, 0.75), 0.018, 1e-15);
  EXPECT_NEAR(feedforward_velocity(m, -0.45), -0.008, 1e-15);
  // Reverse is negative on both sides.
  EXPECT_LT(feedforward_pwm(m, -0.001), 0.0);
  EXPECT_LT(feedforward_velocity(m, -0.5), 0.0);
}

TEST(FeedforwardMap, DeadZone) {
  const FeedforwardMap m = three_knot_map();
  EXPECT_EQ(feedforward_pwm(m, 0.0), 0.0);
  // Inside the dead zone the joint does not move.
  EXPECT_EQ(feedforward_velocity(m, 0.12), 0.0);
  EXPECT_EQ(feedforward_velocity(m, 0.05), 0.0);
  EXPECT_EQ(feedforward_velocity(m, -0.10), 0.0);
  EXPECT_GT(feedforward_velocity(m, -0.1001), -1e-5);
  // The smallest velocity needs at least the dead-zone duty: the feed-forward jumps it.
  EXPECT_NEAR(feedforward_pwm(m, 1e-9), 0.12, 1e-6);
  EXPECT_NEAR(feedforward_pwm(m, -1e-9), -0.10, 1e-6);
}

TEST(FeedforwardMap, BeyondTheLastKnotAndSaturation) {
  const FeedforwardMap m = three_knot_map();
  // Reverse ends at duty 0.9: its last segment extends to duty 1 (slope 0.03 per duty).
  EXPECT_NEAR(feedforward_velocity(m, -1.0), -0.024, 1e-15);
  EXPECT_NEAR(feedforward_velocity(m, -3.0), -0.024, 1e-15);  // |PWM| read as 1
  EXPECT_EQ(feedforward_pwm(m, 1.0), 1.0);                    // clamped
  EXPECT_EQ(feedforward_pwm(m, -1.0), -1.0);
  EXPECT_NEAR(feedforward_max_speed(m), 0.024, 1e-15);        // the slower direction
}

TEST(FeedforwardMap, InverseRoundTrip) {
  const FeedforwardMap m = three_knot_map();
  for (double v = -0.024; v <= 0.025; v += 0.0005) {
    if (v == 0.0) continue;
    EXPECT_NEAR(feedforward_velocity(m, feedforward_pwm(m, v)), v, 1e-12) << v;
  }
  for (double u = -1.0; u <= 1.0; u += 0.01) {
    if (std::fabs(u) <= 0.12) continue;
    EXPECT_NEAR(feedforward_pwm(m, feedforward_velocity(m, u)), u, 1e-12) << u;
  }
}

TEST(FeedforwardMap, MonotoneEverywhere) {
  const FeedforwardMap m = three_knot_map();
  double prev = feedforward_pwm(m, -0.03);
  for (double v = -0.03; v <= 0.03; v += 1e-4) {
    const double u = feedforward_pwm(m, v);
    EXPECT_GE(u, prev);
    prev = u;
  }
}

TEST(FeedforwardMap, ValidationRejectsBadBranches) {
  std::string why;
  std::size_t knot = 99;
  FeedforwardMap m = three_knot_map();
  m.forward.duty[1] = 0.1;  // below the dead-zone edge
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  EXPECT_EQ(why, "forward knot 1: duty not strictly increasing");
  m = three_knot_map();
  m.reverse.speed[2] = 0.004;  // flat: not invertible
  EXPECT_NE(feedforward_branch_error(m.reverse, &knot), nullptr);
  EXPECT_EQ(knot, 2u);
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  EXPECT_NE(why.find("reverse knot 2: speed not strictly increasing"), std::string::npos);
  m = three_knot_map();
  m.forward.speed[0] = 0.001;  // dead-zone edge that moves
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  EXPECT_NE(why.find("dead-zone edge"), std::string::npos);
  m = three_knot_map();
  m.forward.duty[2] = 1.2;
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  EXPECT_NE(why.find("[0, 1]"), std::string::npos);
  m = three_knot_map();
  m.reverse.speed[1] = -0.004;  // signed instead of a magnitude
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  EXPECT_NE(why.find("magnitudes"), std::string::npos);
  m = three_knot_map();
  m.forward.n = 1;
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  m = three_knot_map();
  m.forward.n = 17;
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  m = three_knot_map();
  m.forward.speed[1] = std::nan("");
  EXPECT_FALSE(is_valid_feedforward_map(m, &why));
  EXPECT_NE(why.find("non-finite"), std::string::npos);
}

TEST(FeedforwardMap, FloatInstantiation) {
  const FeedforwardMapf m = make_linear_feedforward_map(0.1f, 0.3f, 0.12f, 0.28f);
  EXPECT_TRUE(is_valid_feedforward_map(m));
  EXPECT_NEAR(feedforward_pwm(m, 0.15f), 0.55f, 1e-6f);
  EXPECT_NEAR(feedforward_velocity(m, -1.0f), -0.28f, 1e-6f);
}

}  // namespace
}  // namespace hexplorer::control
