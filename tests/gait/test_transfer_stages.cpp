// Transfer-foot position target, the thesis's three stages (§5.2.2; TransferShape::kStages,
// the default plan): transfer_trajectory.hpp.
#include "hexplorer/gait/transfer_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace {

using hexplorer::Vec2;
using hexplorer::Vec3;
using namespace hexplorer::gait;  // NOLINT: test brevity

const TransferPlan kPlan{};  // 0.3 / 0.7, as §5.2.2
const Vec3<double> kLiftoff(0.09, -0.24, -0.03);
const Vec2<double> kFoothold(0.13, 0.04);
constexpr double kYSupport = -0.24, kYClear = -0.20;

Vec3<double> target(double phi, const TransferPlan& plan = kPlan,
                    const Vec3<double>& lo = kLiftoff) {
  return transfer_target(plan, phi, lo, kFoothold, kYSupport, kYClear);
}
Vec3<double> rate(double phi, const TransferPlan& plan = kPlan,
                  const Vec3<double>& lo = kLiftoff) {
  return transfer_target_rate(plan, phi, lo, kFoothold, kYSupport, kYClear);
}

TEST(TransferStages, EndpointsAreLiftOffAndFoothold) {
  EXPECT_EQ(target(0.0), kLiftoff);
  const Vec3<double> td = target(1.0);
  EXPECT_DOUBLE_EQ(td(0), kFoothold(0));
  EXPECT_DOUBLE_EQ(td(1), kYSupport);
  EXPECT_DOUBLE_EQ(td(2), kFoothold(1));
  // Zero velocity relative to the leg at lift-off and touch-down.
  EXPECT_EQ(rate(0.0).norm(), 0.0);
  EXPECT_EQ(rate(1.0).norm(), 0.0);
  // Out-of-range phases clamp.
  EXPECT_EQ(target(-0.5), target(0.0));
  EXPECT_EQ(target(1.5), target(1.0));
}

TEST(TransferStages, StagesHoldWhatSection522Holds) {
  for (int k = 0; k <= 1000; ++k) {
    const double phi = k / 1000.0;
    const Vec3<double> p = target(phi);
    if (phi <= 0.3) {  // stage 1: x, z at lift-off, lifting
      EXPECT_EQ(p(0), kLiftoff(0));
      EXPECT_EQ(p(2), kLiftoff(2));
      EXPECT_GE(rate(phi)(1), 0.0);
    } else if (phi <= 0.7) {  // stage 2: y held at the clearance height
      EXPECT_EQ(p(1), kYClear);
    } else {  // stage 3: x, z at the foothold, lowering
      EXPECT_EQ(p(0), kFoothold(0));
      EXPECT_EQ(p(2), kFoothold(1));
      EXPECT_LE(rate(phi)(1), 0.0);
    }
  }
}

TEST(TransferStages, ContinuousAndC1AtTheStageBoundaries) {
  // Across each boundary b: values within |rate|·2h (= 0 here, rate → 0) + rounding, and
  // the rate → 0 from both sides (h'(0) = h'(1) = 0; h'(u) = 6u(1 − u) ≈ 6 u near 0, so
  // |rate| ≤ 6 (h/len) |Δ|/len ≈ 1e-8 for h = 1e-10).
  const double h = 1e-10;
  for (double b : {0.3, 0.7}) {
    const Vec3<double> left = target(b - h), right = target(b + h), at = target(b);
    EXPECT_NEAR((left - right).norm(), 0.0, 1e-12) << b;
    EXPECT_NEAR((at - right).norm(), 0.0, 1e-12) << b;
    EXPECT_NEAR(rate(b - h).norm(), 0.0, 1e-8) << b;
    EXPECT_NEAR(rate(b + h).norm(), 0.0, 1e-8) << b;
    EXPECT_EQ(rate(b).norm(), 0.0) << b;
  }
}

TEST(TransferStages, RateIsTheDerivativeOfTheTarget) {
  // Central differences: the target is piecewise cubic, error h²|p'''|/6 with
  // |p'''| = 12 |Δ| / len³ ≤ 12 · 0.07 / 0.3³ ≈ 31, so ≈ 5e-11 at h = 1e-6 (plus 1e-10
  // rounding); where the stencil straddles a boundary the error is O(h |p''|) ≈ 2e-5.
  const double h = 1e-6;
  for (int k = 1; k < 1000; ++k) {
    const double phi = k / 1000.0;
    const Vec3<double> fd = (target(phi + h) - target(phi - h)) / (2.0 * h);
    const double tol = (std::abs(phi - 0.3) < 2 * h || std::abs(phi - 0.7) < 2 * h) ? 5e-5 : 1e-8;
    EXPECT_NEAR((fd - rate(phi)).norm(), 0.0, tol) << phi;
  }
}

TEST(TransferStages, NeverAboveTheClearanceHeightAndReachesIt) {
  double y_max = -1.0;
  for (int k = 0; k <= 10000; ++k) {
    const double y = target(k / 10000.0)(1);
    EXPECT_LE(y, kYClear);
    EXPECT_GE(y, kYSupport);
    y_max = std::max(y_max, y);
  }
  EXPECT_EQ(y_max, kYClear);
}

TEST(TransferStages, StraightRelocationWithSmoothstepTiming) {
  // Stage 2 runs on the segment lift-off → foothold; halfway in phase is halfway in space
  // (h(½) = ½) and the peak rate is 1.5 |Δ| / 0.4.
  const Vec2<double> lo(kLiftoff(0), kLiftoff(2));
  const Vec3<double> mid = target(0.5);
  const Vec2<double> m2(mid(0), mid(2));
  EXPECT_NEAR((m2 - 0.5 * (lo + kFoothold)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(rate(0.5).norm(), 1.5 * (kFoothold - lo).norm() / 0.4, 1e-12);
  for (int k = 0; k <= 100; ++k) {
    const Vec3<double> p = target(0.3 + 0.4 * k / 100.0);
    const Vec2<double> d(p(0) - lo(0), p(2) - lo(1));
    const Vec2<double> e = kFoothold - lo;
    EXPECT_NEAR(d(0) * e(1) - d(1) * e(0), 0.0, 1e-15);  // on the line
  }
}

TEST(TransferStages, LiftOffHeightOffSupportHeightDoesNotJump) {
  const Vec3<double> lo(0.1, -0.232, 0.0);  // support height drifted by 8 mm
  EXPECT_EQ(target(0.0, kPlan, lo), lo);
  EXPECT_NEAR(target(1.0, kPlan, lo)(1), kYSupport, 1e-15);
}

TEST(TransferStages, CustomPlanAndValidity) {
  const TransferPlan plan{TransferShape::kStages, 0.2, 0.9};
  EXPECT_TRUE(is_valid_plan(plan));
  EXPECT_TRUE(is_valid_plan(kPlan));
  EXPECT_FALSE(is_valid_plan(TransferPlan{TransferShape::kStages, 0.0, 0.5}));
  EXPECT_FALSE(is_valid_plan(TransferPlan{TransferShape::kStages, 0.6, 0.5}));
  EXPECT_FALSE(is_valid_plan(TransferPlan{TransferShape::kStages, 0.3, 1.0}));
  EXPECT_EQ(target(0.2, plan)(1), kYClear);
  EXPECT_EQ(target(0.9, plan)(0), kFoothold(0));
  EXPECT_NEAR(rate(0.2, plan).norm(), 0.0, 1e-15);
  EXPECT_NEAR(rate(0.9, plan).norm(), 0.0, 1e-15);
  // A degenerate plan still gives finite values (documented jump, rate 0 in the empty stage).
  const TransferPlan bad{TransferShape::kStages, 0.0, 0.0};
  EXPECT_TRUE(std::isfinite(target(0.0, bad).norm()));
  EXPECT_TRUE(std::isfinite(rate(0.0, bad).norm()));
}

TEST(TransferStages, FloatInstantiation) {
  const TransferPlanTpl<float> plan{};
  const Vec3<float> p = transfer_target(plan, 0.5f, Vec3<float>(0.09f, -0.24f, -0.03f),
                                        Vec2<float>(0.13f, 0.04f), -0.24f, -0.2f);
  EXPECT_NEAR(static_cast<double>(p(0)), 0.11, 1e-7);
  const Vec3<float> v = transfer_target_rate(plan, 0.5f, Vec3<float>(0.09f, -0.24f, -0.03f),
                                             Vec2<float>(0.13f, 0.04f), -0.24f, -0.2f);
  EXPECT_NEAR(static_cast<double>(v(0)), 1.5 * 0.04 / 0.4, 1e-6);
}

}  // namespace
