#pragma once
/// \file stability_margin.hpp
/// Static stability margin S_M (thesis §3.1.4, after eq. 3.8; reported in Tables 4.3–4.7).
///
/// The support polygon is the convex hull of the support feet projected on the ground
/// (the horizontal (x, z) plane of a frame whose y axis is vertical: {W}, or {B} while the
/// body neither pitches nor rolls, as the gait assumes).  S_M is the signed distance from
/// the projected centre of mass to the nearest edge of that polygon, divided by a
/// normalizing length L:
///     S_M = +min_edges dist(COM, edge line) / L     COM inside the polygon
///     S_M = −dist(COM, polygon) / L                  COM outside
///     S_M = 0                                        fewer than 3 support feet, or all
///                                                    support feet on one line
///
/// Normalization (the thesis does not say which length it uses): L is a parameter; the
/// project passes the nominal foothold radius R_f, the horizontal distance from the body
/// axis to the centre of a leg's workspace (ρ plus the radial coordinate of the workspace
/// centre in {L_i}).  Then a tripod with its feet on their nominal footholds and the COM on
/// the body axis has S_M = ½ (the inradius of an equilateral triangle is half its
/// circumradius) and all six feet give cos(π/6) ≈ 0.866, bracketing the thesis's
/// minimum 0.30–0.43 and mean 0.46–0.52 for gaits near the tripod (Tables 4.3–4.7).
///
/// Real-time safe: at most six feet, fixed-size storage, no allocation, no exceptions,
/// bounded loops.  Templated on S; orientation tests use `value_of`.
#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

inline constexpr std::size_t kMaxSupportFeet = 6;

/// A point on the ground: (x, z) of a frame with y up [m].
template <typename S>
using GroundPoint = Eigen::Matrix<S, 2, 1>;

/// The projection of a point given in a y-up frame, (x, y, z) → (x, z).
template <typename S>
GroundPoint<S> project_to_ground(const Eigen::Matrix<S, 3, 1>& p) {
  return GroundPoint<S>(p(0), p(2));
}

/// Convex support polygon, vertices counter-clockwise in the (x, z) coordinates
/// (positive signed area x₁z₂ − z₁x₂), no repeated or collinear vertices.
/// size < 3 means a degenerate polygon (no feet, a point or a segment).
template <typename S>
struct SupportPolygon {
  std::array<GroundPoint<S>, kMaxSupportFeet> vertex{};
  std::size_t size = 0;
};

namespace detail {
/// (b − a) × (c − a) in the (x, z) plane.
template <typename S>
S cross2(const GroundPoint<S>& a, const GroundPoint<S>& b, const GroundPoint<S>& c) {
  return (b(0) - a(0)) * (c(1) - a(1)) - (b(1) - a(1)) * (c(0) - a(0));
}
}  // namespace detail

/// Convex hull (Andrew's monotone chain) of the feet whose `support` flag is set.
template <typename S>
SupportPolygon<S> support_polygon(const std::array<GroundPoint<S>, kMaxSupportFeet>& feet,
                                  const std::array<bool, kMaxSupportFeet>& support) {
  // Gather and sort the support feet by (x, z): insertion sort on ≤ 6 points.
  std::array<GroundPoint<S>, kMaxSupportFeet> p{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < kMaxSupportFeet; ++k) {
    if (!support[k]) continue;
    std::size_t j = n++;
    const double x = value_of(feet[k](0)), z = value_of(feet[k](1));
    while (j > 0 && (value_of(p[j - 1](0)) > x ||
                     (value_of(p[j - 1](0)) == x && value_of(p[j - 1](1)) > z))) {
      p[j] = p[j - 1];
      --j;
    }
    p[j] = feet[k];
  }
  // Lower then upper chain; a chain of n points has at most n + 1 entries in total.
  std::array<GroundPoint<S>, 2 * kMaxSupportFeet> h{};
  std::size_t m = 0;
  for (std::size_t k = 0; k < n; ++k) {  // lower
    while (m >= 2 && value_of(detail::cross2(h[m - 2], h[m - 1], p[k])) <= 0.0) --m;
    h[m++] = p[k];
  }
  const std::size_t lower = m + 1;
  for (std::size_t k = n; k-- > 1;) {    // upper, p[n−2] … p[0]
    const GroundPoint<S>& q = p[k - 1];
    while (m >= lower && value_of(detail::cross2(h[m - 2], h[m - 1], q)) <= 0.0) --m;
    h[m++] = q;
  }
  SupportPolygon<S> poly;
  if (n == 0) return poly;
  if (m > 1) --m;  // the last point repeats the first
  // Fewer than 3 distinct hull vertices: duplicates or a line collapse to ≤ 2.
  poly.size = m < kMaxSupportFeet ? m : kMaxSupportFeet;
  for (std::size_t k = 0; k < poly.size; ++k) poly.vertex[k] = h[k];
  return poly;
}

/// Signed distance [m] from p to the boundary of a convex polygon with size ≥ 3:
/// positive inside (distance to the nearest edge), negative outside (minus the distance
/// to the polygon).  Returns 0 for a degenerate polygon (size < 3).
template <typename S>
S signed_distance_to_polygon(const SupportPolygon<S>& poly, const GroundPoint<S>& p) {
  using std::sqrt;
  if (poly.size < 3) return S(0);
  bool inside = true;
  S inside_min{}, outside_min2{};
  for (std::size_t k = 0; k < poly.size; ++k) {
    const GroundPoint<S>& a = poly.vertex[k];
    const GroundPoint<S>& b = poly.vertex[(k + 1) % poly.size];
    const GroundPoint<S> e = b - a;
    const S len2 = e.squaredNorm();
    const S line = detail::cross2(a, b, p) / sqrt(len2);  // > 0 left of a→b (inside)
    if (k == 0 || value_of(line) < value_of(inside_min)) inside_min = line;
    if (value_of(line) < 0.0) inside = false;
    // Distance to the segment a–b.
    S t = (p - a).dot(e) / len2;
    if (value_of(t) < 0.0) t = S(0);
    if (value_of(t) > 1.0) t = S(1);
    const S d2 = (p - (a + t * e)).squaredNorm();
    if (k == 0 || value_of(d2) < value_of(outside_min2)) outside_min2 = d2;
  }
  if (inside) return inside_min;
  return -sqrt(outside_min2);
}

/// S_M = signed distance from the projected COM to the support polygon's nearest edge,
/// divided by `normalizing_length` [m] (> 0; the nominal foothold radius, see above).
/// 0 when the polygon is degenerate (fewer than 3 support feet, or collinear feet).
template <typename S>
S stability_margin(const SupportPolygon<S>& poly, const GroundPoint<S>& com,
                   const S& normalizing_length) {
  if (poly.size < 3) return S(0);
  return signed_distance_to_polygon(poly, com) / normalizing_length;
}

/// S_M from foot and COM positions in a y-up frame (x, y, z) [m] and the support flags.
template <typename S>
S stability_margin(const std::array<Eigen::Matrix<S, 3, 1>, kMaxSupportFeet>& p_feet,
                   const std::array<bool, kMaxSupportFeet>& support,
                   const Eigen::Matrix<S, 3, 1>& p_com, const S& normalizing_length) {
  std::array<GroundPoint<S>, kMaxSupportFeet> g{};
  for (std::size_t k = 0; k < kMaxSupportFeet; ++k) g[k] = project_to_ground(p_feet[k]);
  return stability_margin(support_polygon(g, support), project_to_ground(p_com),
                          normalizing_length);
}

}  // namespace hexplorer::gait
