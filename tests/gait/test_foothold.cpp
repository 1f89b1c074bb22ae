// Foothold selection: Yoneda's circle (§3.1.6) and the reversed-input margin (§4.2.3):
// foothold.hpp.  Also the real-time contract of the four support/transfer headers.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include "hexplorer/gait/foothold.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "hexplorer/gait/leg_numbering.hpp"
#include "hexplorer/gait/support_velocity.hpp"
#include "hexplorer/gait/temporal_margin.hpp"
#include "hexplorer/gait/transfer_trajectory.hpp"

using hexplorer::test::g_allocations;
using hexplorer::test::g_counting;



namespace {

using hexplorer::HorizontalWorkspace;
using hexplorer::Vec2;
using hexplorer::Vec3;
using hexplorer::WorkspacePolygon;
using namespace hexplorer::gait;  // NOLINT: test brevity

constexpr double kPi = 3.14159265358979323846;
constexpr double kRho = 0.2;
constexpr double kHorizon = 1000.0;

WorkspacePolygon make_cwv(double s = 0.8) {
  HorizontalWorkspace ws;
  ws.v_min = 0.075;
  ws.v_max = 0.15;
  ws.theta3_min = -kPi / 6.0;
  ws.theta3_max = kPi / 6.0;
  ws.y = -0.24;
  return hexplorer::scaled(hexplorer::linearize<8>(ws), s);
}

constexpr MarginMethod kMethods[] = {MarginMethod::kFirstOrder, MarginMethod::kQuadratic,
                                     MarginMethod::kExact};

TEST(Foothold, MarginFootholdLiesOnTheScaledBoundaryUpstream) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> uv(-0.03, 0.03), uw(-0.3, 0.3);
  const WorkspacePolygon cwv = make_cwv();
  const Vec2<double> c = cwv.centre;
  for (int trial = 0; trial < 200; ++trial) {
    BodyInputs I{uv(rng), uv(rng), uw(rng), 0.0};
    if (trial % 5 == 0) I.wy = 0.0;
    const FootMotion m = foot_motion(I, leg_delta<double>(1 + trial % 6), kRho);
    const Vec2<double> v_c = foot_velocity_at(m, c);
    for (MarginMethod method : kMethods) {
      const Vec2<double> f = select_foothold(FootholdMethod::kMargin, method, m, cwv, c, 0.0,
                                             kHorizon);
      // On the scaled boundary (closed-form roots: rounding ≈ 1e-17 m).
      EXPECT_NEAR(hexplorer::signed_distance(cwv, f), 0.0, 1e-12) << trial;
      // Upstream: the support motion at the centre points from the foothold to the centre.
      EXPECT_GT((c - f).dot(v_c), 0.0) << trial;
      // A real step: the scaled boundary is ≥ 0.8 × 3.67 cm from the centre everywhere.
      EXPECT_GT((f - c).norm(), 0.01) << trial;
    }
  }
}

TEST(Foothold, ExactMarginFootholdsStrokeRunsThroughTheCentre) {
  // With the exact arc the forward path from the foothold reaches the centre after the
  // reversed margin, and the margin from the foothold is that plus the centre's margin.
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> uv(-0.03, 0.03), uw(-0.3, 0.3);
  const WorkspacePolygon cwv = make_cwv();
  const Vec2<double> c = cwv.centre;
  for (int trial = 0; trial < 100; ++trial) {
    const FootMotion m =
        foot_motion(BodyInputs{uv(rng), uv(rng), uw(rng), 0.0}, leg_delta<double>(1 + trial % 6), kRho);
    const MarginResult back =
        temporal_margin(MarginMethod::kExact, reversed_motion(m), cwv, c, kHorizon);
    ASSERT_TRUE(back.bounded);
    const Vec2<double> f =
        select_foothold(FootholdMethod::kMargin, MarginMethod::kExact, m, cwv, c, 0.0, kHorizon);
    EXPECT_NEAR((foot_position_after(m, f, back.t) - c).norm(), 0.0, 1e-12) << trial;
    const MarginResult fwd_c = temporal_margin(MarginMethod::kExact, m, cwv, c, kHorizon);
    const MarginResult fwd_f = temporal_margin(MarginMethod::kExact, m, cwv, f, kHorizon);
    ASSERT_TRUE(fwd_c.bounded);
    EXPECT_FALSE(fwd_f.outside) << trial;  // on the boundary, moving in
    EXPECT_NEAR(fwd_f.t, back.t + fwd_c.t, 1e-9 * fwd_f.t) << trial;
  }
}

TEST(Foothold, TranslationTowardLegOnePlacesItsFootOutward) {
  // Table 4.5's input: v_x > 0 (toward leg 1).  Leg 1's support foot moves −x_L, so its
  // foothold is on the outer side of the centre, on the centre's radial line (z = z_c).
  const WorkspacePolygon cwv = make_cwv();
  const FootMotion m = foot_motion(BodyInputs{0.02, 0.0, 0.0, 0.0}, leg_delta<double>(1), kRho);
  const Vec2<double> f = select_foothold(FootholdMethod::kMargin, MarginMethod::kFirstOrder, m,
                                         cwv, cwv.centre, 0.0, kHorizon);
  EXPECT_GT(f(0), cwv.centre(0) + 0.01);
  EXPECT_NEAR(f(1), cwv.centre(1), 1e-15);
  const auto ray = hexplorer::ray_distance(cwv, cwv.centre, Vec2<double>(1.0, 0.0));
  EXPECT_NEAR(f(0) - cwv.centre(0), ray.distance, 1e-12);
}

TEST(Foothold, CircleFootholdIsAtTheRadiusUpstream) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> uv(-0.03, 0.03), uw(-0.3, 0.3);
  const WorkspacePolygon cwv = make_cwv();
  const Vec2<double> c = cwv.centre;
  const double r = 0.03;
  for (int trial = 0; trial < 100; ++trial) {
    const FootMotion m =
        foot_motion(BodyInputs{uv(rng), uv(rng), uw(rng), 0.0}, leg_delta<double>(1 + trial % 6), kRho);
    const Vec2<double> f =
        select_foothold(FootholdMethod::kCircle, MarginMethod::kExact, m, cwv, c, r, kHorizon);
    EXPECT_NEAR((f - c).norm(), r, 1e-15);
    const Vec2<double> v = foot_velocity_at(m, c);
    EXPECT_NEAR((c - f).normalized().dot(v.normalized()), 1.0, 1e-12);  // along +v from f
  }
}

TEST(Foothold, CircleFootholdFollowsTheCrabAngleInTranslation) {
  // §3.1.6: "selected based on the crab angle": under pure translation at crab angle α the
  // foothold of leg i is centre + r (cos(α + δ_i), sin(α + δ_i)).
  const WorkspacePolygon cwv = make_cwv();
  const double r = 0.02, V = 0.02;
  for (int i = 1; i <= kNumGaitLegs; ++i) {
    for (double alpha = 0.0; alpha < 2.0 * kPi; alpha += 0.3) {
      const double delta = leg_delta<double>(i);
      const FootMotion m =
          foot_motion(BodyInputs{V * std::cos(alpha), V * std::sin(alpha), 0.0, 0.0}, delta, kRho);
      const Vec2<double> f = circle_foothold(m, cwv.centre, r);
      EXPECT_NEAR(f(0), cwv.centre(0) + r * std::cos(alpha + delta), 1e-15);
      EXPECT_NEAR(f(1), cwv.centre(1) + r * std::sin(alpha + delta), 1e-15);
    }
  }
}

TEST(Foothold, StillMotionGivesTheCentre) {
  const WorkspacePolygon cwv = make_cwv();
  const FootMotion still{0.0, 0.0, 0.0, kRho};
  for (MarginMethod method : kMethods) {
    for (FootholdMethod fm : {FootholdMethod::kCircle, FootholdMethod::kMargin}) {
      const Vec2<double> f = select_foothold(fm, method, still, cwv, cwv.centre, 0.03, kHorizon);
      EXPECT_EQ(f, cwv.centre);
    }
  }
}

TEST(Foothold, PureRotationUsesTheOblongWorkspace) {
  // §4.2.3, Table 4.6: in pure rotation the margin foothold reaches further than a circle
  // that fits the narrow radial width (the inscribed circle of the scaled polygon).
  const WorkspacePolygon cwv = make_cwv();
  const FootMotion m = foot_motion(BodyInputs{0.0, 0.0, 0.15, 0.0}, 0.0, kRho);
  const double r_in = -hexplorer::signed_distance(cwv, cwv.centre);
  for (MarginMethod method : kMethods) {
    const Vec2<double> f = select_foothold(FootholdMethod::kMargin, method, m, cwv, cwv.centre,
                                           0.0, kHorizon);
    EXPECT_GT((f - cwv.centre).norm(), 1.5 * r_in);
  }
}

TEST(Foothold, FloatInstantiation) {
  hexplorer::HorizontalWorkspaceTpl<float> ws{0.075f, 0.15f, -0.5235988f, 0.5235988f, -0.24f};
  const auto cwv = hexplorer::scaled(hexplorer::linearize<8>(ws), 0.8f);
  const FootMotionTpl<float> m{-0.02f, 0.005f, 0.1f, 0.2f};
  const Vec2<float> f = select_foothold(FootholdMethod::kMargin, MarginMethod::kQuadratic, m,
                                        cwv, cwv.centre, 0.0f, 100.0f);
  EXPECT_NEAR(static_cast<double>(hexplorer::signed_distance(cwv, f)), 0.0, 1e-6);
}

TEST(SupportTransferRealtime, NoAllocation) {
  {
    const long before = g_allocations.load();
    std::string s(100, 'x');
    EXPECT_GT(g_allocations.load() - before, 0);  // the counter works
    EXPECT_EQ(s.size(), 100u);
  }
  const WorkspacePolygon cwv = make_cwv();  // configuration time
  const long before = g_allocations.load();
  double checksum = 0.0;
  for (int k = 0; k < 100; ++k) {
    const BodyInputs I{0.01 * std::cos(0.1 * k), 0.01 * std::sin(0.1 * k), 0.002 * k, 0.0};
    const FootMotion m = foot_motion(I, leg_delta<double>(1 + k % 6), kRho);
    const Vec3<double> p(0.1, -0.24, 0.01);
    checksum += support_foot_velocity(I, leg_delta<double>(1 + k % 6), kRho, p)(0);
    for (MarginMethod method : kMethods) {
      const MarginResult r = temporal_margin(method, m, cwv, cwv.centre, kHorizon);
      checksum += leg_kinematic_period(support_period(r, 0.3), 0.6).tau * 1e-9;
      const Vec2<double> f = select_foothold(FootholdMethod::kMargin, method, m, cwv,
                                             cwv.centre, 0.02, kHorizon);
      checksum += f(0);
      const Vec3<double> t =
          transfer_target(TransferPlan{}, 0.01 * k, p, f, -0.24, -0.2) +
          transfer_target_rate(TransferPlan{}, 0.01 * k, p, f, -0.24, -0.2);
      checksum += t(1);
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
