// Transfer-foot position target, lift and move overlapping (TransferShape::kOverlapped):
// transfer_trajectory.hpp (docs/gait.md, "Transfers", derives the figures asserted here).
// The thesis's three stages: test_transfer_stages.cpp.
#include "hexplorer/gait/transfer_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace {

using hexplorer::Vec2;
using hexplorer::Vec3;
using namespace hexplorer::gait;  // NOLINT: test brevity

/// An overlapped plan: apex, the horizontal move's span, the ramps.
TransferPlan overlapped(double apex, double s0, double s1, double ramp) {
  TransferPlan p = overlapped_plan<double>();
  p.apex = apex;
  p.move_start = s0;
  p.move_end = s1;
  p.ramp = ramp;
  return p;
}
const TransferPlan kPlan = overlapped_plan<double>();  // apex ½, move over [0.15, 0.95], ramps 0.3
constexpr double kPi = 3.14159265358979323846;
/// Peak over mean of the unit move with quarter-sine ramps r = 0.3: 1/(1 − 2r (1 − 2/π)).
const double kV = 1.0 / (1.0 - 0.6 * (1.0 - 2.0 / kPi));
const Vec3<double> kLiftoff(0.09, -0.245, -0.03);
const Vec2<double> kFoothold(0.13, 0.004);
constexpr double kYSupport = -0.245, kYClear = -0.22;  // a 25 mm step

/// One transfer: lift-off point, foothold, heights.
struct Stroke {
  Vec3<double> lo;
  Vec2<double> f;
  double y_support, y_clear;
  Vec3<double> at(double s, const TransferPlan& plan = kPlan) const {
    return transfer_target(plan, s, lo, f, y_support, y_clear);
  }
  Vec3<double> rate(double s, const TransferPlan& plan = kPlan) const {
    return transfer_target_rate(plan, s, lo, f, y_support, y_clear);
  }
  double length() const { return (f - Vec2<double>(lo(0), lo(2))).norm(); }
  double step() const { return y_clear - y_support; }
  /// Horizontal progress along the stroke ∈ [0, 1].
  double progress(const Vec3<double>& p) const {
    const Vec2<double> d = f - Vec2<double>(lo(0), lo(2));
    return (Vec2<double>(p(0), p(2)) - Vec2<double>(lo(0), lo(2))).dot(d) / d.squaredNorm();
  }
};
const Stroke kStroke{kLiftoff, kFoothold, kYSupport, kYClear};

/// Strokes over the space the gait uses: lengths 0–0.1 m in every direction, step heights
/// 20–50 mm (`--step-height`), lift-off at the support height.
std::vector<Stroke> random_strokes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> len(0.0, 0.1), dir(-kPi, kPi), step(0.02, 0.05),
      x(0.06, 0.14), z(-0.05, 0.05);
  std::vector<Stroke> out;
  for (int k = 0; k < n; ++k) {
    const Vec3<double> lo(x(rng), kYSupport, z(rng));
    const double l = len(rng), a = dir(rng);
    out.push_back({lo, Vec2<double>(lo(0) + l * std::cos(a), lo(2) + l * std::sin(a)), kYSupport,
                   kYSupport + step(rng)});
  }
  return out;
}

TEST(TransferTrajectory, EndpointsAreLiftOffAndFootholdAtRest) {
  for (const Stroke& st : random_strokes(200, 1)) {
    EXPECT_EQ(st.at(0.0), st.lo);
    const Vec3<double> td = st.at(1.0);
    EXPECT_EQ(td(0), st.f(0));
    EXPECT_EQ(td(1), st.y_support);
    EXPECT_EQ(td(2), st.f(1));
    // Zero velocity relative to the leg at lift-off and touch-down.
    EXPECT_EQ(st.rate(0.0).norm(), 0.0);
    EXPECT_EQ(st.rate(1.0).norm(), 0.0);
    // Out-of-range phases clamp.
    EXPECT_EQ(st.at(-0.5), st.at(0.0));
    EXPECT_EQ(st.at(1.5), st.at(1.0));
  }
}

TEST(TransferTrajectory, PeakSpeedWithinOnePointFiveOfTheMean) {
  // Per axis the peak is V = 1/(1 − 2r (1 − 2/π)) = 1.28 times that axis's mean over its
  // span; the vertical spans the whole trajectory (mean 2h), the horizontal 0.8 of it (mean
  // D/0.8).  Over the path: peak |v| / (path length / 1) in [1.27, 1.48] for step heights
  // 20–50 mm and strokes up to 0.1 m (docs/gait.md); the three stages of §5.2.2 give 1.51.
  double lo_ratio = 1e9, hi_ratio = 0.0;
  for (const Stroke& st : random_strokes(300, 2)) {
    double peak = 0.0, path = 0.0;
    const int n = 4000;
    Vec3<double> prev = st.at(0.0);
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      const Vec3<double> p = st.at(s);
      path += (p - prev).norm();
      prev = p;
      peak = std::max(peak, st.rate(s).norm());
    }
    const double ratio = peak / path;
    lo_ratio = std::min(lo_ratio, ratio);
    hi_ratio = std::max(hi_ratio, ratio);
    EXPECT_LE(ratio, 1.50) << "stroke " << st.length() << " m, step " << st.step() << " m";
    // Each axis's peak is V times its mean over its span, as derived.
    const double vy_peak = st.rate(0.25)(1), vh_peak = Vec2<double>(st.rate(0.55)(0), st.rate(0.55)(2)).norm();
    EXPECT_NEAR(vy_peak, kV * st.step() / 0.5, 1e-12);
    EXPECT_NEAR(vh_peak, kV * st.length() / 0.8, 1e-12);
  }
  EXPECT_GE(lo_ratio, 1.24);
  std::printf("peak/mean over 300 strokes: %.3f – %.3f\n", lo_ratio, hi_ratio);
}

TEST(TransferTrajectory, PositionAndRateContinuous) {
  // Every point (the ramps' ends, the apex, the move's ends included): the target moves by
  // at most max|rate|·δ and the rate by at most max|rate'|·δ over a step δ.  max|P''| =
  // V π/(2r) per unit span², so |rate'| ≤ V π/(2r) (h/0.5² + D/0.8²) in s.
  const double c2 = kV * kPi / (2 * 0.3);
  for (const Stroke& st : random_strokes(50, 3)) {
    const double rate_max = kV * (st.step() / 0.5 + st.length() / 0.8);
    const double acc_max = c2 * (st.step() / 0.25 + st.length() / 0.64);
    const double d = 1e-5;
    for (int k = 0; k < 100000; ++k) {
      const double s = k * d;
      EXPECT_LE((st.at(s + d) - st.at(s)).norm(), rate_max * d * (1 + 1e-9) + 1e-15) << s;
      EXPECT_LE((st.rate(s + d) - st.rate(s)).norm(), acc_max * d * (1 + 1e-9) + 1e-12) << s;
    }
    // Across the joints of the pieces from both sides, at 1e-9.
    for (double b : {0.15, 0.35, 0.5, 0.65, 0.85, 0.39, 0.71, 0.95}) {
      EXPECT_NEAR((st.at(b - 1e-9) - st.at(b + 1e-9)).norm(), 0.0, 2e-9 * rate_max) << b;
      EXPECT_NEAR((st.rate(b - 1e-9) - st.rate(b + 1e-9)).norm(), 0.0, 2e-9 * acc_max + 1e-12) << b;
    }
  }
}

TEST(TransferTrajectory, RateIsTheDerivativeOfTheTarget) {
  // Central differences: error h²|p'''|/6 with |P'''| ≤ V (π/(2r))² ≈ 35 per unit span³,
  // i.e. ≤ 35 (0.05/0.125 + 0.1/0.51) ≈ 21 in s: ≈ 4e-12 at h = 1e-6, plus 1e-10 rounding.
  // Where the horizontal move starts and ends (s = 0.15, 0.95) P'' jumps from 0 to V π/(2r)
  // and the stencil straddling it errs by h·|jump|/4 ≤ 1e-6 · 6.7 · 0.1/0.64 / 4 ≈ 2.6e-7.
  const double h = 1e-6;
  for (const Stroke& st : random_strokes(20, 4)) {
    for (int k = 1; k < 1000; ++k) {
      const double s = k / 1000.0;
      const Vec3<double> fd = (st.at(s + h) - st.at(s - h)) / (2.0 * h);
      const double tol = (std::abs(s - 0.15) < 2 * h || std::abs(s - 0.95) < 2 * h) ? 5e-7 : 1e-8;
      EXPECT_NEAR((fd - st.rate(s)).norm(), 0.0, tol) << s;
    }
  }
}

TEST(TransferTrajectory, BetweenTheGroundAndTheApexAndReachesIt) {
  for (const Stroke& st : random_strokes(100, 5)) {
    double y_max = -1.0;
    for (int k = 0; k <= 10000; ++k) {
      const double y = st.at(k / 10000.0)(1);
      EXPECT_LE(y, st.y_clear + 1e-16);  // (1 − P) a + P b: within rounding of [a, b]
      EXPECT_GE(y, st.y_support - 1e-16);
      y_max = std::max(y_max, y);
    }
    EXPECT_EQ(y_max, st.y_clear);
    EXPECT_EQ(st.at(0.5)(1), st.y_clear);  // the apex
  }
}

TEST(TransferTrajectory, ClearsTheStepHeightOverTheMiddleOfTheStroke) {
  // Over horizontal progress [¼, ¾] the height is least at one of its ends (rise then fall,
  // the move monotonic).  Progress ¾ falls in the move's constant-speed part: V (u − r +
  // 2r/π) = ¾ at u = 0.6955, s = 0.15 + 0.8 u = 0.7064, where the fall (u = 2s − 1 = 0.413,
  // also constant-speed) has come down V (2s − 1 − r + 2r/π) = 0.388 of the step: 0.612 of it
  // left; at progress ¼ (s = 0.394, in the rise's last ramp) the foot is higher, 0.864.  Over
  // the middle 80 % (progress 0.9, in the move's last ramp) 0.355 by sampling (docs/gait.md).
  const double r = 0.3, a = 2 * r / kPi;
  const double u = 0.75 / kV + r - a, s = 0.15 + 0.8 * u, quarter = 1.0 - kV * (2 * s - 1 - r + a);
  for (const Stroke& st : random_strokes(300, 6)) {
    if (st.length() < 1e-3) continue;
    double min_half = 1e9, min_80 = 1e9;
    for (int k = 0; k <= 20000; ++k) {
      const Vec3<double> p = st.at(k / 20000.0);
      const double pr = st.progress(p), c = (p(1) - st.y_support) / st.step();
      if (pr >= 0.25 && pr <= 0.75) min_half = std::min(min_half, c);
      if (pr >= 0.1 && pr <= 0.9) min_80 = std::min(min_80, c);
    }
    EXPECT_GE(min_half, quarter - 1e-3) << st.length();
    EXPECT_LE(min_half, quarter + 1e-3) << st.length();
    EXPECT_GE(min_80, 0.35) << st.length();
  }
  EXPECT_NEAR(quarter, 0.6115, 5e-4);
}

TEST(TransferTrajectory, MovesHorizontallyOnlyOffTheGround) {
  // No drag: the horizontal rate is zero before the move starts and after it ends, and
  // wherever it is not the foot is strictly above the support height.  The move starts with
  // the foot V (2r/π) = 0.244 of the step up, so within a fifth of the step height of the
  // ground the foot has not begun its stroke when lifting, and has under 3.5 % of it left
  // when landing (3.48 % sampled).
  for (const Stroke& st : random_strokes(200, 7)) {
    for (int k = 0; k <= 10000; ++k) {
      const double s = k / 10000.0;
      const Vec3<double> p = st.at(s), v = st.rate(s);
      const double vh = std::hypot(v(0), v(2));
      if (s <= 0.15 || s >= 0.95) {
        EXPECT_EQ(vh, 0.0) << s;
      }
      if (vh > 0.0) {
        EXPECT_GT(p(1), st.y_support) << s;
      }
      if (p(1) - st.y_support < 0.2 * st.step() && st.length() > 0.0) {
        const double pr = st.progress(p);
        if (s < 0.5) {
          EXPECT_EQ(pr, 0.0) << s;
        } else {
          EXPECT_LT(1.0 - pr, 0.035) << s;
        }
      }
    }
  }
}

TEST(TransferTrajectory, StraightHorizontalPathToTheFoothold) {
  for (const Stroke& st : random_strokes(100, 8)) {
    const Vec2<double> lo(st.lo(0), st.lo(2)), e = st.f - lo;
    for (int k = 0; k <= 200; ++k) {
      const Vec3<double> p = st.at(k / 200.0);
      const Vec2<double> d(p(0) - lo(0), p(2) - lo(1));
      EXPECT_NEAR(d(0) * e(1) - d(1) * e(0), 0.0, 1e-15);  // on the line
    }
    // Halfway through the move (s = 0.55) is halfway in space (the profile is symmetric).
    const Vec3<double> mid = st.at(0.55);
    EXPECT_NEAR((Vec2<double>(mid(0), mid(2)) - 0.5 * (lo + st.f)).norm(), 0.0, 1e-15);
  }
}

TEST(TransferTrajectory, LiftOffHeightOffSupportHeightDoesNotJump) {
  const Vec3<double> lo(0.1, -0.237, 0.0);  // support height drifted by 8 mm
  const Stroke st{lo, kFoothold, kYSupport, kYClear};
  EXPECT_EQ(st.at(0.0), lo);
  EXPECT_NEAR(st.at(1.0)(1), kYSupport, 1e-15);
  EXPECT_EQ(st.at(0.5)(1), kYClear);
}

TEST(TransferTrajectory, CustomPlanAndValidity) {
  const TransferPlan plan = overlapped(0.4, 0.1, 0.8, 0.2);
  EXPECT_TRUE(is_valid_plan(plan));
  EXPECT_TRUE(is_valid_plan(kPlan));
  EXPECT_TRUE(is_valid_plan(TransferPlan{}));  // the stages
  EXPECT_FALSE(is_valid_plan(overlapped(0.0, 0.05, 0.95, 0.3)));
  EXPECT_FALSE(is_valid_plan(overlapped(0.5, 0.0, 0.95, 0.3)));  // moves on the ground
  EXPECT_FALSE(is_valid_plan(overlapped(0.5, 0.05, 1.0, 0.3)));
  EXPECT_FALSE(is_valid_plan(overlapped(0.5, 0.6, 0.5, 0.3)));
  EXPECT_FALSE(is_valid_plan(overlapped(0.5, 0.05, 0.95, 0.0)));
  EXPECT_FALSE(is_valid_plan(overlapped(0.5, 0.05, 0.95, 0.6)));
  EXPECT_EQ(kStroke.at(0.4, plan)(1), kYClear);
  EXPECT_EQ(kStroke.at(0.1, plan)(0), kLiftoff(0));
  EXPECT_EQ(kStroke.at(0.8, plan)(0), kFoothold(0));  // exact at the ends
  EXPECT_NEAR(kStroke.rate(0.4, plan)(1), 0.0, 1e-15);
  // A degenerate plan still gives finite values (a move of no length is a step, rate 0).
  const TransferPlan bad = overlapped(0.0, 0.5, 0.5, 0.0);
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    EXPECT_TRUE(std::isfinite(kStroke.at(s, bad).norm())) << s;
    EXPECT_TRUE(std::isfinite(kStroke.rate(s, bad).norm())) << s;
  }
}

TEST(TransferTrajectory, FloatInstantiation) {
  const TransferPlanTpl<float> plan = overlapped_plan<float>();
  const Vec3<float> lo(0.09f, -0.245f, -0.03f);
  const Vec2<float> f(0.13f, 0.004f);
  for (int k = 0; k <= 20; ++k) {
    const float s = static_cast<float>(k) / 20.0f;
    const Vec3<float> p = transfer_target(plan, s, lo, f, -0.245f, -0.22f);
    const Vec3<float> v = transfer_target_rate(plan, s, lo, f, -0.245f, -0.22f);
    const Vec3<double> pd = kStroke.at(static_cast<double>(s)), vd = kStroke.rate(static_cast<double>(s));
    EXPECT_NEAR((p.cast<double>() - pd).norm(), 0.0, 1e-7) << s;
    EXPECT_NEAR((v.cast<double>() - vd).norm(), 0.0, 1e-6) << s;
  }
}

}  // namespace
