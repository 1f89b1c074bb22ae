// Support polygon and static stability margin S_M (stability_margin.hpp).
#include "hexplorer/gait/stability_margin.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace {

using hexplorer::gait::GroundPoint;
using hexplorer::gait::signed_distance_to_polygon;
using hexplorer::gait::stability_margin;
using hexplorer::gait::support_polygon;
using P = GroundPoint<double>;
using Feet = std::array<P, 6>;
using Mask = std::array<bool, 6>;
constexpr double kPi = hexplorer::kPi<double>;

// Feet on a circle of radius r at the leg directions θ_i = (i−1)π/3 (x = r cos θ, z = r sin θ).
Feet nominal_feet(double r) {
  Feet f{};
  for (int i = 0; i < 6; ++i) f[static_cast<std::size_t>(i)] = P(r * std::cos(i * kPi / 3), r * std::sin(i * kPi / 3));
  return f;
}

TEST(StabilityMargin, CentredTripodIsOneHalf) {
  // Equilateral triangle inscribed in the foothold circle: inradius R/2 → S_M = ½ with L = R.
  const double R = 0.3;
  const Feet f = nominal_feet(R);
  EXPECT_NEAR(stability_margin(support_polygon(f, Mask{true, false, true, false, true, false}),
                               P(0, 0), R),
              0.5, 1e-12);
  EXPECT_NEAR(stability_margin(support_polygon(f, Mask{false, true, false, true, false, true}),
                               P(0, 0), R),
              0.5, 1e-12);
}

TEST(StabilityMargin, AllSixFeetIsTheHexagonInradius) {
  const double R = 0.3;
  const Feet f = nominal_feet(R);
  const auto poly = support_polygon(f, Mask{true, true, true, true, true, true});
  EXPECT_EQ(poly.size, 6u);
  EXPECT_NEAR(stability_margin(poly, P(0, 0), R), std::cos(kPi / 6), 1e-12);
  // Four feet (1, 2, 4, 5): a parallelogram; edges 1–2 and 4–5 are R cos 30° from the
  // centre, the long diagonals' sides 2–4 and 5–1 (length √3 R) only R/2.
  const auto quad = support_polygon(f, Mask{true, true, false, true, true, false});
  EXPECT_EQ(quad.size, 4u);
  EXPECT_NEAR(signed_distance_to_polygon(quad, P(0, 0)), R / 2, 1e-12);
}

TEST(StabilityMargin, HandComputedSquare) {
  const Feet f{P(1, 1), P(-1, 1), P(-1, -1), P(1, -1), P(0, 0), P(5, 5)};
  const Mask m{true, true, true, true, false, false};
  const auto sq = support_polygon(f, m);
  EXPECT_EQ(sq.size, 4u);
  EXPECT_NEAR(stability_margin(sq, P(0.0, 0.0), 1.0), 1.0, 1e-15);
  EXPECT_NEAR(stability_margin(sq, P(0.5, 0.0), 1.0), 0.5, 1e-15);
  EXPECT_NEAR(stability_margin(sq, P(0.5, -0.8), 2.0), 0.1, 1e-15);
  EXPECT_NEAR(stability_margin(sq, P(1.0, 0.3), 1.0), 0.0, 1e-15);    // on an edge
  EXPECT_NEAR(stability_margin(sq, P(1.5, 0.0), 1.0), -0.5, 1e-15);   // outside an edge
  EXPECT_NEAR(stability_margin(sq, P(2.0, 2.0), 1.0), -std::sqrt(2.0), 1e-15);  // by a vertex
  // An interior support foot does not change the hull.
  const auto sq5 = support_polygon(f, Mask{true, true, true, true, true, false});
  EXPECT_EQ(sq5.size, 4u);
  EXPECT_NEAR(stability_margin(sq5, P(0.5, 0.0), 1.0), 0.5, 1e-15);
}

TEST(StabilityMargin, HandComputedTriangle) {
  const Feet f{P(0, 0), P(1, 0), P(0, 1), P(9, 9), P(9, 9), P(9, 9)};
  const auto t = support_polygon(f, Mask{true, true, true, false, false, false});
  EXPECT_EQ(t.size, 3u);
  // Incentre of the right isoceles triangle: r = (a + b − c)/2 = (2 − √2)/2.
  const double r = (2.0 - std::sqrt(2.0)) / 2.0;
  EXPECT_NEAR(signed_distance_to_polygon(t, P(r, r)), r, 1e-15);
  EXPECT_NEAR(signed_distance_to_polygon(t, P(-1, -1)), -std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(signed_distance_to_polygon(t, P(2, 0)), -1.0, 1e-15);
  EXPECT_NEAR(signed_distance_to_polygon(t, P(1, 1)), -std::sqrt(0.5), 1e-15);
}

TEST(StabilityMargin, ZeroWithFewerThanThreeFeetOrCollinearFeet) {
  const Feet f = nominal_feet(0.3);
  EXPECT_EQ(stability_margin(support_polygon(f, Mask{}), P(0, 0), 0.3), 0.0);
  EXPECT_EQ(stability_margin(support_polygon(f, Mask{true}), P(0, 0), 0.3), 0.0);
  EXPECT_EQ(stability_margin(support_polygon(f, Mask{true, false, false, true}), P(0, 0), 0.3), 0.0);
  EXPECT_EQ(support_polygon(f, Mask{true}).size, 1u);
  EXPECT_EQ(support_polygon(f, Mask{true, false, false, true}).size, 2u);
  const Feet line{P(0, 0), P(1, 1), P(2, 2), P(3, 3), P(0, 0), P(0, 0)};
  const auto l = support_polygon(line, Mask{true, true, true, true, true, true});
  EXPECT_LT(l.size, 3u);
  EXPECT_EQ(stability_margin(l, P(1, 1), 1.0), 0.0);
  const Feet same{P(1, 2), P(1, 2), P(1, 2), P(1, 2), P(1, 2), P(1, 2)};
  EXPECT_EQ(stability_margin(support_polygon(same, Mask{true, true, true, true, true, true}), P(1, 2), 1.0), 0.0);
}

TEST(StabilityMargin, IndependentOfFootOrder) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int trial = 0; trial < 500; ++trial) {
    Feet f{};
    for (auto& p : f) p = P(u(rng), u(rng));
    const Mask m{true, true, true, true, true, true};
    const P com(u(rng) * 0.5, u(rng) * 0.5);
    const double s = stability_margin(support_polygon(f, m), com, 0.3);
    std::array<std::size_t, 6> idx{0, 1, 2, 3, 4, 5};
    std::shuffle(idx.begin(), idx.end(), rng);
    Feet g{};
    for (std::size_t k = 0; k < 6; ++k) g[k] = f[idx[k]];
    EXPECT_NEAR(stability_margin(support_polygon(g, m), com, 0.3), s, 1e-14);
  }
}

// Brute force: an edge (a, b) of the hull has every other support point on its left.
double brute_force_signed_distance(const std::vector<P>& pts, const P& c) {
  double inside_min = 1e300, outside_min = 1e300;
  bool inside = true;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (i == j) continue;
      const P a = pts[i], b = pts[j], e = b - a;
      bool edge = true;
      for (const P& q : pts) {
        const double cr = e(0) * (q(1) - a(1)) - e(1) * (q(0) - a(0));
        if (cr < -1e-12) edge = false;
      }
      if (!edge) continue;
      const double line = (e(0) * (c(1) - a(1)) - e(1) * (c(0) - a(0))) / e.norm();
      inside_min = std::min(inside_min, line);
      if (line < 0) inside = false;
      const double t = std::clamp((c - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      outside_min = std::min(outside_min, (c - (a + t * e)).norm());
    }
  return inside ? inside_min : -outside_min;
}

TEST(StabilityMargin, MatchesBruteForceOnRandomFeet) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  std::bernoulli_distribution on(0.7);
  int compared = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    Feet f{};
    Mask m{};
    std::vector<P> pts;
    for (std::size_t k = 0; k < 6; ++k) {
      f[k] = P(u(rng), u(rng));
      m[k] = on(rng);
      if (m[k]) pts.push_back(f[k]);
    }
    const P com(u(rng), u(rng));
    const auto poly = support_polygon(f, m);
    if (pts.size() < 3) {
      EXPECT_EQ(stability_margin(poly, com, 0.3), 0.0);
      continue;
    }
    ASSERT_GE(poly.size, 3u);
    EXPECT_NEAR(stability_margin(poly, com, 0.3), brute_force_signed_distance(pts, com) / 0.3, 1e-12);
    ++compared;
  }
  EXPECT_GT(compared, 3000);
}

TEST(StabilityMargin, ThreeDimensionalOverloadDropsTheVerticalAxis) {
  using V = Eigen::Vector3d;
  const double R = 0.3;
  std::array<V, 6> feet{};
  for (int i = 0; i < 6; ++i)
    feet[static_cast<std::size_t>(i)] = V(R * std::cos(i * kPi / 3), -0.24 - 0.01 * i, R * std::sin(i * kPi / 3));
  EXPECT_NEAR(stability_margin(feet, Mask{true, false, true, false, true, false}, V(0, 0.1, 0), R), 0.5, 1e-12);
  // COM shifted toward leg 1 by R/4: edge 3–5 (at x = −R/2) moves to 3R/4, edges 1–3 and
  // 5–1 (outward normals at ±60°) come to R/2 − (R/4) cos 60° = 3R/8.
  EXPECT_NEAR(stability_margin(feet, Mask{true, false, true, false, true, false}, V(R / 4, 0, 0), R), 3.0 / 8.0, 1e-12);
}

TEST(StabilityMargin, FloatScalar) {
  using Pf = GroundPoint<float>;
  const std::array<Pf, 6> f{Pf(1, 1), Pf(-1, 1), Pf(-1, -1), Pf(1, -1), Pf(0, 0), Pf(0, 0)};
  const auto sq = support_polygon(f, Mask{true, true, true, true, false, false});
  EXPECT_NEAR(stability_margin(sq, Pf(0.5f, 0.0f), 1.0f), 0.5f, 1e-6f);
}

}  // namespace
