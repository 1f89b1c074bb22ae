// Temporal kinematic margin (eq. 3.27; §4.2.2, eqs. 4.25–4.28) and kinematic periods
// (eqs. 3.28–3.30): temporal_margin.hpp.
#include "hexplorer/gait/temporal_margin.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "hexplorer/gait/leg_numbering.hpp"

namespace {

using hexplorer::HorizontalWorkspace;
using hexplorer::Vec2;
using hexplorer::WorkspacePolygon;
using namespace hexplorer::gait;  // NOLINT: test brevity

constexpr double kPi = 3.14159265358979323846;
constexpr double kRho = 0.2;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A hand-made horizontal workspace: v ∈ [0.075, 0.15] m, θ3 ∈ ±30°, y = −0.24 m.
HorizontalWorkspace make_workspace() {
  HorizontalWorkspace ws;
  ws.v_min = 0.075;
  ws.v_max = 0.15;
  ws.theta3_min = -kPi / 6.0;
  ws.theta3_max = kPi / 6.0;
  ws.y = -0.24;
  return ws;
}
WorkspacePolygon make_polygon() { return hexplorer::linearize<8>(make_workspace()); }
WorkspacePolygon make_cwv() { return hexplorer::scaled(make_polygon(), 0.9); }

Vec2<double> random_inside(const WorkspacePolygon& poly, std::mt19937& rng, double margin) {
  std::uniform_real_distribution<double> ux(0.05, 0.16), uz(-0.09, 0.09);
  for (int k = 0; k < 100000; ++k) {
    const Vec2<double> p(ux(rng), uz(rng));
    if (hexplorer::signed_distance(poly, p) < -margin) return p;
  }
  return poly.centre;
}

FootMotion random_motion(std::mt19937& rng) {
  std::uniform_real_distribution<double> uv(-0.03, 0.03), uw(-0.3, 0.3);
  std::uniform_int_distribution<int> leg(1, 6);
  return foot_motion(BodyInputs{uv(rng), uv(rng), uw(rng), 0.0}, leg_delta<double>(leg(rng)),
                     kRho);
}

/// Brute force: march along the exact path with step dt; the first sample outside.
double march_exit(const FootMotion& m, const WorkspacePolygon& poly, const Vec2<double>& p0,
                  double horizon, double dt) {
  for (long k = 1;; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (t > horizon) return kInf;
    if (!hexplorer::contains(poly, foot_position_after(m, p0, t))) return t;
  }
}

/// The test's own least-squares quadratics of cos and sin on [0, 0.6]: discrete weighted
/// least squares with trapezoid weights on 60001 points (→ the continuous fit, O(h²)).
struct Fit {
  Eigen::Vector3d c, s;
};
Fit independent_fit() {
  const int M = 60001;
  const double T = 0.6, h = T / (M - 1);
  Eigen::MatrixXd A(M, 3);
  Eigen::VectorXd fc(M), fs(M);
  for (int i = 0; i < M; ++i) {
    const double th = i * h, w = std::sqrt((i == 0 || i == M - 1) ? 0.5 * h : h);
    A.row(i) << w, w * th, w * th * th;
    fc(i) = w * std::cos(th);
    fs(i) = w * std::sin(th);
  }
  const auto qr = A.colPivHouseholderQr();
  return Fit{qr.solve(fc), qr.solve(fs)};
}

TEST(TemporalMargin, QuadraticFitCoefficientsAreTheLeastSquaresFit) {
  const Fit f = independent_fit();
  // Trapezoid-weighted discrete LS differs from the continuous one by O(h²) ≈ 1e-10.
  EXPECT_NEAR(kQuadraticTrigFit.c0, f.c(0), 1e-8);
  EXPECT_NEAR(kQuadraticTrigFit.c1, f.c(1), 1e-8);
  EXPECT_NEAR(kQuadraticTrigFit.c2, f.c(2), 1e-8);
  EXPECT_NEAR(kQuadraticTrigFit.s0, f.s(0), 1e-8);
  EXPECT_NEAR(kQuadraticTrigFit.s1, f.s(1), 1e-8);
  EXPECT_NEAR(kQuadraticTrigFit.s2, f.s(2), 1e-8);
  EXPECT_DOUBLE_EQ(kQuadraticFitRange, 0.6);
}

TEST(TemporalMargin, ExactMatchesBruteForceMarch) {
  std::mt19937 rng(3);
  const WorkspacePolygon cwv = make_cwv();
  const double horizon = 4.0, dt = 1e-5;
  int bounded = 0;
  for (int trial = 0; trial < 24; ++trial) {
    FootMotion m = random_motion(rng);
    if (trial % 8 == 0) m.omega = 0.0;
    const Vec2<double> p0 = random_inside(cwv, rng, 1e-3);
    const MarginResult r = temporal_margin(MarginMethod::kExact, m, cwv, p0, horizon);
    const double t_march = march_exit(m, cwv, p0, horizon, dt);
    EXPECT_FALSE(r.outside);
    if (t_march == kInf) {
      EXPECT_FALSE(r.bounded) << trial;
      EXPECT_EQ(r.t, horizon);
      continue;
    }
    ++bounded;
    ASSERT_TRUE(r.bounded) << trial;
    // The true exit lies in (t_march − dt, t_march]; 1e-9 s for contains()'s rounding.
    EXPECT_LE(r.t, t_march + 1e-9) << trial;
    EXPECT_GE(r.t, t_march - dt - 1e-9) << trial;
  }
  EXPECT_GE(bounded, 16);
}

TEST(TemporalMargin, ExactMatchesMarchFromTheBoundaryMovingIn) {
  // A foot just placed on the boundary, moving inward, has its full stroke as margin.
  const WorkspacePolygon cwv = make_cwv();
  const Vec2<double> a = cwv.vertex.col(3), b = cwv.vertex.col(4);  // an outer chord
  const Vec2<double> p = 0.5 * (a + b);
  const Vec2<double> e = (b - a).normalized();
  const Vec2<double> n(-e(1), e(0));  // inward normal
  FootMotion m{0.0, 0.0, 0.15, kRho};
  const Vec2<double> want = 0.02 * n + 0.01 * e;  // velocity at p
  m.a = want(0) + m.omega * p(1);
  m.b = want(1) - m.omega * (m.rho + p(0));
  ASSERT_NEAR((foot_velocity_at(m, p) - want).norm(), 0.0, 1e-15);
  const MarginResult r = temporal_margin(MarginMethod::kExact, m, cwv, p, 10.0);
  ASSERT_TRUE(r.bounded);
  EXPECT_FALSE(r.outside);
  const double t_march = march_exit(m, cwv, p, 10.0, 1e-5);
  EXPECT_LE(r.t, t_march + 1e-9);
  EXPECT_GE(r.t, t_march - 1e-5 - 1e-9);
  EXPECT_GT(r.t, 1.0);  // ≈ 0.1 m of stroke at ≈ 2–4 cm/s
}

TEST(TemporalMargin, FirstOrderEqualsExactWithoutYaw) {
  std::mt19937 rng(5);
  const WorkspacePolygon cwv = make_cwv();
  for (int trial = 0; trial < 200; ++trial) {
    FootMotion m = random_motion(rng);
    m.omega = 0.0;
    const Vec2<double> p0 = random_inside(cwv, rng, 1e-4);
    const double horizon = 1e6;  // not binding for this sample
    const MarginResult r1 = temporal_margin(MarginMethod::kFirstOrder, m, cwv, p0, horizon);
    const MarginResult re = temporal_margin(MarginMethod::kExact, m, cwv, p0, horizon);
    const MarginResult rq = temporal_margin(MarginMethod::kQuadratic, m, cwv, p0, horizon);
    ASSERT_TRUE(r1.bounded);
    EXPECT_NEAR(r1.t, re.t, 1e-12 * r1.t);
    EXPECT_NEAR(r1.t, rq.t, 1e-12 * r1.t);  // ω = 0: eq. 4.28 for the quadratic too
  }
}

TEST(TemporalMargin, FirstOrderIsRayDistanceOverSpeed) {
  // Eq. 3.27 with d along the current velocity; ray_distance is an independent
  // implementation (workspace.hpp).
  std::mt19937 rng(6);
  const WorkspacePolygon cwv = make_cwv();
  for (int trial = 0; trial < 200; ++trial) {
    const FootMotion m = random_motion(rng);
    const Vec2<double> p0 = random_inside(cwv, rng, 1e-4);
    const Vec2<double> v = foot_velocity_at(m, p0);
    const MarginResult r = temporal_margin(MarginMethod::kFirstOrder, m, cwv, p0, 1e3);
    const auto ray = hexplorer::ray_distance(cwv, p0, Vec2<double>(v.normalized()));
    ASSERT_EQ(ray.status, hexplorer::RayStatus::kExit);
    EXPECT_NEAR(r.t, ray.distance / v.norm(), 1e-12 * r.t) << trial;
  }
}

/// Anchored-quadratic rotation angle about the centre after the true angle θ, from the
/// test's own fit: atan2(s₁θ + s₂θ², 1 + c₁θ + c₂θ²).
double quadratic_angle(const Fit& f, double th) {
  return std::atan2(f.s(1) * th + f.s(2) * th * th, 1.0 + f.c(1) * th + f.c(2) * th * th);
}

TEST(TemporalMargin, QuadraticLeadsTheExactArcForRotationAboutTheHip) {
  // ρ = 0, a = b = 0: the foot circles the hip (the leg origin), whose radial edges pass
  // through it, so the exit is decided by angle alone: exact Δ/ω for an angular gap Δ to the
  // edge θ3 = −30° (atan2 angle +30°).  The anchored quadratic path turns by
  // quadratic_angle(θ); it runs ahead (s₁ > 1), so its margin is shorter.
  const Fit f = independent_fit();
  const WorkspacePolygon poly = make_polygon();  // unscaled: radial edges through the hip
  const double r0 = 0.11;                        // clear of the inner edge and outer chords
  for (double w : {0.15, -0.15, 0.6}) {
    for (double gap : {0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.9}) {
      const double psi0 = w > 0 ? kPi / 6.0 - gap : -kPi / 6.0 + gap;
      const Vec2<double> p0(r0 * std::cos(psi0), r0 * std::sin(psi0));
      const FootMotion m{0.0, 0.0, w, 0.0};
      const MarginResult re = temporal_margin(MarginMethod::kExact, m, poly, p0, 100.0);
      const MarginResult rq = temporal_margin(MarginMethod::kQuadratic, m, poly, p0, 100.0);
      ASSERT_TRUE(re.bounded && rq.bounded);
      EXPECT_NEAR(re.t, gap / std::abs(w), 1e-12);
      // Predicted quadratic exit: quadratic_angle(θ) = gap, by bisection (increasing here).
      double lo = 0.0, hi = 2.0 * gap;
      for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (quadratic_angle(f, mid) < gap ? lo : hi) = mid;
      }
      EXPECT_NEAR(rq.t, 0.5 * (lo + hi) / std::abs(w), 1e-7 * re.t) << w << " " << gap;
      const double lead = gap - std::abs(w) * rq.t;  // [rad]
      EXPECT_GT(lead, 0.0) << gap;                    // conservative: shorter margin
      if (gap <= 0.6) {
        EXPECT_LT(lead, 3.6e-3) << gap;  // the fit's angle error within its range
        EXPECT_LT(lead / gap, 0.036) << gap;  // ≤ s₁ − 1 ≈ 3.5 % relative
      } else {
        EXPECT_GT(lead, 1e-2) << gap;  // extrapolated beyond 0.6 rad the error grows fast
      }
    }
  }
}

TEST(TemporalMargin, QuadraticPathStaysWithinTheFitErrorOfTheExactPath) {
  // Where the quadratic path meets the boundary, the exact path is within
  // (max|E_s| + max|E_c|)·|v₀|/|ω| of it (E the anchored fit residuals on [0, |ω| t]), so
  // its signed distance to the boundary is bounded by that (1-Lipschitz).
  const Fit f = independent_fit();
  auto Es = [&](double x) { return f.s(1) * x + f.s(2) * x * x - std::sin(x); };
  auto Ec = [&](double x) { return f.c(1) * x + f.c(2) * x * x - (std::cos(x) - 1.0); };
  std::mt19937 rng(9);
  const WorkspacePolygon cwv = make_cwv();
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const FootMotion m = random_motion(rng);
    if (std::abs(m.omega) < 1e-3) continue;
    const Vec2<double> p0 = random_inside(cwv, rng, 1e-4);
    const MarginResult rq = temporal_margin(MarginMethod::kQuadratic, m, cwv, p0, 100.0);
    if (!rq.bounded) continue;
    const double th = std::abs(m.omega) * rq.t;
    if (th > 0.6) continue;
    double es = 0.0, ec = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      const double x = th * k / 1000.0;
      es = std::max(es, std::abs(Es(x)));
      ec = std::max(ec, std::abs(Ec(x)));
    }
    const double bound = (es + ec) * foot_velocity_at(m, p0).norm() / std::abs(m.omega);
    const Vec2<double> pq = margin_path_position(MarginMethod::kQuadratic, m, p0, rq.t);
    EXPECT_NEAR(hexplorer::signed_distance(cwv, pq), 0.0, 1e-12);  // on the boundary
    const Vec2<double> pe = foot_position_after(m, p0, rq.t);
    EXPECT_LE((pe - pq).norm(), bound + 1e-12) << trial;
    EXPECT_LE(std::abs(hexplorer::signed_distance(cwv, pe)), bound + 1e-12) << trial;
    ++checked;
  }
  EXPECT_GE(checked, 100);
}

TEST(TemporalMargin, OutsideFootHasZeroMargin) {
  const WorkspacePolygon cwv = make_cwv();
  const FootMotion m = foot_motion(BodyInputs{0.02, 0.0, 0.1, 0.0}, 0.0, kRho);
  for (MarginMethod method :
       {MarginMethod::kFirstOrder, MarginMethod::kQuadratic, MarginMethod::kExact}) {
    const MarginResult r = temporal_margin(method, m, cwv, Vec2<double>(0.0, 0.0), 10.0);
    EXPECT_TRUE(r.outside);
    EXPECT_EQ(r.t, 0.0);
    const MarginResult r2 = temporal_margin(method, m, cwv, Vec2<double>(0.2, 0.0), 10.0);
    EXPECT_TRUE(r2.outside);
    EXPECT_EQ(r2.t, 0.0);
  }
}

TEST(TemporalMargin, OnTheBoundaryDependsOnTheDirection) {
  const WorkspacePolygon cwv = make_cwv();
  for (int edge = 0; edge < 8; ++edge) {
    const Vec2<double> a = cwv.vertex.col(edge), b = cwv.vertex.col((edge + 1) % 8);
    const Vec2<double> p = 0.5 * (a + b);
    const Vec2<double> e = (b - a).normalized();
    const Vec2<double> n(-e(1), e(0));
    for (double w : {0.0, 0.2, -0.2}) {
      for (double sense : {1.0, -1.0}) {
        FootMotion m{0.0, 0.0, w, kRho};
        const Vec2<double> want = sense * 0.02 * n + 0.005 * e;
        m.a = want(0) + w * p(1);
        m.b = want(1) - w * (kRho + p(0));
        for (MarginMethod method :
             {MarginMethod::kFirstOrder, MarginMethod::kQuadratic, MarginMethod::kExact}) {
          const MarginResult r = temporal_margin(method, m, cwv, p, 100.0);
          if (sense < 0) {
            EXPECT_TRUE(r.outside) << edge;
            EXPECT_EQ(r.t, 0.0);
          } else {
            EXPECT_FALSE(r.outside) << edge;
            EXPECT_GT(r.t, 0.5) << edge;  // crosses the polygon (≥ 1 cm wide) at ≤ 3 cm/s
          }
        }
        if (sense > 0 && w == 0.0) {  // the line: cross-check with ray_distance
          const MarginResult r = temporal_margin(MarginMethod::kFirstOrder, m, cwv, p, 100.0);
          const auto ray = hexplorer::ray_distance(cwv, p, Vec2<double>(want.normalized()));
          EXPECT_NEAR(r.t, ray.distance / want.norm(), 1e-12);
        }
      }
    }
  }
}

TEST(TemporalMargin, StillFootAndHorizonCap) {
  const WorkspacePolygon cwv = make_cwv();
  const Vec2<double> p = cwv.centre;
  for (MarginMethod method :
       {MarginMethod::kFirstOrder, MarginMethod::kQuadratic, MarginMethod::kExact}) {
    const MarginResult still = temporal_margin(method, FootMotion{0.0, 0.0, 0.0, kRho}, cwv, p, 7.0);
    EXPECT_FALSE(still.outside);
    EXPECT_FALSE(still.bounded);
    EXPECT_EQ(still.t, 7.0);
    const FootMotion slow = foot_motion(BodyInputs{0.001, 0.0, 0.0, 0.0}, 0.0, kRho);
    const MarginResult capped = temporal_margin(method, slow, cwv, p, 2.0);  // needs ≈ 30 s
    EXPECT_FALSE(capped.bounded);
    EXPECT_FALSE(capped.outside);
    EXPECT_EQ(capped.t, 2.0);
  }
}

TEST(TemporalMargin, ExactArcWhollyInsideIsUnbounded) {
  // Rotation about a fixed point C at the workspace centre, foot 5 mm from it: the exact
  // circle never leaves; the straight line and the extrapolated parabola do.
  const WorkspacePolygon cwv = make_cwv();
  const Vec2<double> C = cwv.centre;
  const double w = 0.2;
  const FootMotion m{w * C(1), -w * (kRho + C(0)), w, kRho};
  ASSERT_NEAR(foot_velocity_at(m, C).norm(), 0.0, 1e-16);
  const Vec2<double> p = C + Vec2<double>(0.005, 0.0);
  const MarginResult re = temporal_margin(MarginMethod::kExact, m, cwv, p, 1000.0);
  EXPECT_FALSE(re.bounded);
  EXPECT_EQ(re.t, 1000.0);
  EXPECT_TRUE(temporal_margin(MarginMethod::kFirstOrder, m, cwv, p, 1000.0).bounded);
}

TEST(TemporalMargin, InvalidPolygonCountsAsOutside) {
  WorkspacePolygon bad;  // valid = false
  const MarginResult r = temporal_margin(MarginMethod::kExact, FootMotion{0.01, 0.0, 0.0, kRho},
                                         bad, Vec2<double>(0.1, 0.0), 5.0);
  EXPECT_TRUE(r.outside);
  EXPECT_EQ(r.t, 0.0);
}

TEST(TemporalMargin, SmallYawRateIsContinuousWithTheLine) {
  // No 1/ω blow-up: as ω → 0 the exact margin tends to the first-order one.
  const WorkspacePolygon cwv = make_cwv();
  const Vec2<double> p(0.1, 0.01);
  FootMotion m = foot_motion(BodyInputs{0.01, 0.02, 0.0, 0.0}, leg_delta<double>(2), kRho);
  const double t0 = temporal_margin(MarginMethod::kFirstOrder, m, cwv, p, 100.0).t;
  for (double w : {1e-3, -1e-5, 1e-8, -1e-12}) {
    m.omega = w;
    const double te = temporal_margin(MarginMethod::kExact, m, cwv, p, 100.0).t;
    const double tq = temporal_margin(MarginMethod::kQuadratic, m, cwv, p, 100.0).t;
    // The arc bends the path by ≈ |ω| t²|v|/2 over the stroke: relative change ~ |ω| t.
    EXPECT_NEAR(te, t0, 2.0 * std::abs(w) * t0 * t0 + 1e-12) << w;
    // The anchored quadratic's initial speed is s₁ ≈ 1.035 times the true one.
    EXPECT_NEAR(tq * kQuadraticTrigFit.s1, t0, 0.01 * t0) << w;
    EXPECT_TRUE(std::isfinite(te) && std::isfinite(tq));
  }
}

TEST(TemporalMarginPeriod, SupportAndLegPeriods) {
  const Period tS = support_period(2.0, 0.5);  // (3.28)
  EXPECT_TRUE(tS.bounded);
  EXPECT_DOUBLE_EQ(tS.tau, 4.0);
  const Period ti = leg_kinematic_period(tS, 2.0 / 3.0);  // (3.29)
  EXPECT_TRUE(ti.bounded);
  EXPECT_DOUBLE_EQ(ti.tau, 6.0);
  // Guards: no division by zero, never NaN.
  for (const Period& p : {support_period(2.0, 1.0), support_period(0.0, 1.0),
                          support_period(2.0, 1.5), support_period(kInf, 0.2),
                          leg_kinematic_period(tS, 0.0),
                          leg_kinematic_period(support_period(2.0, 1.0), 0.5)}) {
    EXPECT_FALSE(p.bounded);
    EXPECT_EQ(p.tau, kUnboundedPeriod);
  }
  const Period at_boundary = support_period(0.0, 0.3);
  EXPECT_TRUE(at_boundary.bounded);
  EXPECT_EQ(at_boundary.tau, 0.0);
  MarginResult unbounded;
  unbounded.t = 5.0;
  unbounded.bounded = false;
  EXPECT_FALSE(support_period(unbounded, 0.2).bounded);
}

TEST(TemporalMarginPeriod, MinimumOverSupportLegs) {
  std::array<Period, 6> tau{};
  std::array<bool, 6> support{};
  EXPECT_FALSE(kinematic_period(tau, support).bounded);  // no support legs
  tau[0] = Period{3.0, true};
  tau[1] = Period{1.0, true};
  tau[2] = Period{2.0, true};
  support = {true, false, true, true, false, false};
  const Period p = kinematic_period(tau, support);  // (3.30): leg 2 is in transfer
  EXPECT_TRUE(p.bounded);
  EXPECT_EQ(p.tau, 2.0);
}

TEST(TemporalMargin, FloatInstantiation) {
  const auto poly = hexplorer::scaled(
      hexplorer::linearize<8>(hexplorer::HorizontalWorkspaceTpl<float>{
          0.075f, 0.15f, -0.5235988f, 0.5235988f, -0.24f}),
      0.9f);
  const FootMotionTpl<float> m{-0.02f, 0.0f, 0.1f, 0.2f};
  const WorkspacePolygon pd = make_cwv();
  const FootMotion md{-0.02, 0.0, 0.1, 0.2};
  for (MarginMethod method :
       {MarginMethod::kFirstOrder, MarginMethod::kQuadratic, MarginMethod::kExact}) {
    const MarginResultTpl<float> r = temporal_margin(method, m, poly, poly.centre, 100.0f);
    const MarginResult rd = temporal_margin(method, md, pd, pd.centre, 100.0);
    EXPECT_TRUE(r.bounded);
    EXPECT_NEAR(static_cast<double>(r.t), rd.t, 1e-4 * rd.t);  // float: ~1e-7 relative per op
  }
  const PeriodTpl<float> p = leg_kinematic_period(support_period(1.0f, 0.5f), 0.5f);
  EXPECT_FLOAT_EQ(p.tau, 4.0f);
}

}  // namespace
