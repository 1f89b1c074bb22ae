#pragma once
/// \file workspace.hpp
/// The leg's horizontal workspace at a foot height (thesis §4.2.1, Figs. 4.8–4.9) and its
/// linearized, scalable polygon (the constrained working volume of Lee and Orin [28]).
///
/// Real-time safe: templated on the scalar S, no allocation, no exceptions, every loop
/// bounded by a compile-time constant.  The non-real-time side (the vertical planar
/// boundary from the joint limits, slicing it at a height, the slice table) is
/// `hexplorer/kinematics/workspace_builder.hpp` (target hexplorer::kinematics).
///
/// Frames and units.  Everything is in the leg frame {L} (thesis axes: x radial at θ3 = 0,
/// y up, z = x × y), metres and radians.  A horizontal point is the pair p = (x, z) of a
/// foot at height y; it maps to the leg plane by v = √(x² + z²), θ3 = −atan2(z, x) (eq. 4.17
/// with atan2), and back by (x, z) = v (cos θ3, −sin θ3) (eqs. 4.12, 4.14).
///
/// The exact horizontal workspace at height y is the annular sector
///     { v ∈ [v_min(y), v_max(y)],  θ3 ∈ [θ3_min, θ3_max] },
/// [v_min, v_max] being the cut of the vertical planar workspace (Fig. 4.7a) by the line
/// w = y.  It is an annular sector only when that cut is ONE interval; the builder checks
/// this for the geometry and reports otherwise.  The hip span θ3_max − θ3_min must lie in
/// (0, π] (Hexplorer: 60°), so the wedge is the intersection of two half-planes.
///
/// Workspace centre.  `centre()` is the centre of the largest circle inscribed in the
/// region (not its centroid, which `centroid()` also gives).  Reason: the thesis uses the
/// centre as the touch-down point from which a support foot must be able to travel in an
/// unknown direction (§3.1.6, §4.2.3; Yoneda's foothold circle is the largest circle in the
/// workspace).  The inscribed-circle centre maximises the worst-case distance to the
/// boundary over all directions of travel; the centroid of an annular sector is pulled
/// toward the wide outer arc and sits closer to it.
#include <array>
#include <limits>

#include <Eigen/Core>

#include "hexplorer/kinematics/coordinates.hpp"

namespace hexplorer {

/// Exact horizontal workspace of a leg at one foot height (an annular sector in {L}).
template <typename S>
struct HorizontalWorkspaceTpl {
  S v_min{}, v_max{};            ///< radial interval at this height [m]
  S theta3_min{}, theta3_max{};  ///< hip range [rad]
  S y{};                         ///< foot height in {L} [m]
};
using HorizontalWorkspace = HorizontalWorkspaceTpl<double>;
using HorizontalWorkspacef = HorizontalWorkspaceTpl<float>;

/// How a ray meets a region's boundary.
enum class RayStatus {
  kExit,   ///< the start point is in the region: `distance` to where the ray leaves it
  kEntry,  ///< the start point is outside: `distance` to where the ray first enters
  kNone,   ///< the ray never meets the region (`distance` = +inf), or u = 0
};

template <typename S>
struct RayResultTpl {
  S distance{};  ///< along the unit direction [m]; +inf when kNone
  RayStatus status = RayStatus::kNone;
};
using RayResult = RayResultTpl<double>;

/// A circle in the horizontal plane, (x, z) centre [m] and radius [m].
template <typename S>
struct CircleTpl {
  Vec2<S> centre = Vec2<S>::Zero();
  S radius{};
};

namespace workspace_detail {

template <typename S>
S inf() {
  return S(std::numeric_limits<double>::infinity());
}
template <typename S>
S cross(const Vec2<S>& a, const Vec2<S>& b) {
  return a(0) * b(1) - a(1) * b(0);
}
template <typename S>
S min_s(const S& a, const S& b) {
  return value_of(a) < value_of(b) ? a : b;
}
template <typename S>
S max_s(const S& a, const S& b) {
  return value_of(a) > value_of(b) ? a : b;
}
/// Closed interval [lo, hi] of the ray parameter; empty when lo > hi.
template <typename S>
struct Interval {
  S lo, hi;
  bool empty() const { return value_of(lo) > value_of(hi); }
};
/// Restricts [lo, hi] to { t : k0 + k1 t ≥ 0 }.
template <typename S>
void clip_half_line(Interval<S>& I, const S& k0, const S& k1) {
  const double a1 = value_of(k1);
  if (a1 > 0.0) {
    I.lo = max_s(I.lo, S(-k0 / k1));
  } else if (a1 < 0.0) {
    I.hi = min_s(I.hi, S(-k0 / k1));
  } else if (value_of(k0) < 0.0) {
    I.lo = inf<S>();
    I.hi = -inf<S>();
  }
}
/// Parameters where the line p + t u (|u| = 1) is within the disc of radius r:
/// t² + 2 b t + c ≤ 0, b = p·u, c = |p|² − r².  `open` = false when the line misses it.
template <typename S>
bool disc_interval(const Vec2<S>& p, const Vec2<S>& u, const S& r, Interval<S>& I) {
  using std::sqrt;
  const S b = p.dot(u);
  const S c = p.squaredNorm() - r * r;
  const S disc = b * b - c;
  if (!(value_of(disc) > 0.0)) return false;
  const S sq = sqrt(disc);
  // Stable roots: q = −(b + sign(b) √disc), t = q and c/q.
  const S q = value_of(b) >= 0.0 ? S(-(b + sq)) : S(-b + sq);
  S t0 = q, t1 = c / q;
  if (!(value_of(q) != 0.0)) {
    t0 = -sq;
    t1 = sq;
  }
  I.lo = min_s(t0, t1);
  I.hi = max_s(t0, t1);
  return true;
}
/// Distance from p to the segment [a, b].
template <typename S>
S point_segment_distance(const Vec2<S>& p, const Vec2<S>& a, const Vec2<S>& b) {
  const Vec2<S> ab = b - a;
  const S L2 = ab.squaredNorm();
  S t = value_of(L2) > 0.0 ? S((p - a).dot(ab) / L2) : S(0);
  if (value_of(t) < 0.0) t = S(0);
  if (value_of(t) > 1.0) t = S(1);
  return (p - (a + t * ab)).norm();
}
/// First boundary crossing at t ≥ 0 from up to two parameter intervals of the region.
template <typename S>
RayResultTpl<S> first_crossing(const Interval<S>* I, int n, double tol) {
  RayResultTpl<S> r;
  r.distance = inf<S>();
  r.status = RayStatus::kNone;
  for (int k = 0; k < n; ++k) {  // start point inside an interval: exit at its end
    if (I[k].empty()) continue;
    if (value_of(I[k].lo) <= tol && value_of(I[k].hi) >= -tol) {
      r.distance = max_s(I[k].hi, S(0));
      r.status = RayStatus::kExit;
      return r;
    }
  }
  for (int k = 0; k < n; ++k) {  // otherwise the nearest interval ahead
    if (I[k].empty() || !(value_of(I[k].lo) > 0.0)) continue;
    if (value_of(I[k].lo) < value_of(r.distance)) {
      r.distance = I[k].lo;
      r.status = RayStatus::kEntry;
    }
  }
  return r;
}

}  // namespace workspace_detail

/// Unit radial direction of the leg plane at hip angle θ3, as (x, z) in {L}.
template <typename S>
Vec2<S> radial_direction(const S& theta3) {
  using std::cos;
  using std::sin;
  return Vec2<S>(cos(theta3), -sin(theta3));
}

/// Horizontal point (x, z) of a foot at radial distance v and hip angle θ3.
template <typename S>
Vec2<S> horizontal_from_polar(const S& v, const S& theta3) {
  return v * radial_direction(theta3);
}

/// Radial distance v = √(x² + z²) [m] and hip angle θ3 = −atan2(z, x) [rad] of (x, z).
template <typename S>
void polar_from_horizontal(const Vec2<S>& p_xz, S& v, S& theta3) {
  using std::atan2;
  using std::sqrt;
  v = sqrt(p_xz.squaredNorm());
  theta3 = -atan2(p_xz(1), p_xz(0));
}

/// Whether the hip span is usable: 0 < θ3_max − θ3_min ≤ π and v_min < v_max.
template <typename S>
bool is_valid(const HorizontalWorkspaceTpl<S>& ws) {
  const double span = value_of(ws.theta3_max) - value_of(ws.theta3_min);
  return span > 0.0 && span <= value_of(kPi<S>) + 1e-12 && value_of(ws.v_min) >= 0.0 &&
         value_of(ws.v_max) > value_of(ws.v_min);
}

/// Whether (x, z) lies in the annular sector; `tol` [m] widens it on every side.
template <typename S>
bool contains(const HorizontalWorkspaceTpl<S>& ws, const Vec2<S>& p_xz, double tol = 0.0) {
  using workspace_detail::cross;
  const Vec2<S> a_lo = radial_direction(ws.theta3_max);  // clockwise edge (smaller atan2)
  const Vec2<S> a_hi = radial_direction(ws.theta3_min);
  const double r2 = value_of(p_xz.squaredNorm());
  const double rmin = value_of(ws.v_min) - tol, rmax = value_of(ws.v_max) + tol;
  if (r2 > rmax * rmax) return false;
  if (rmin > 0.0 && r2 < rmin * rmin) return false;
  return value_of(cross(a_lo, p_xz)) >= -tol && value_of(cross(p_xz, a_hi)) >= -tol;
}

/// Signed Euclidean distance from (x, z) to the sector's boundary [m]: negative inside,
/// positive outside, exact (min over the two arcs and the two radial segments).
template <typename S>
S signed_distance(const HorizontalWorkspaceTpl<S>& ws, const Vec2<S>& p_xz) {
  using workspace_detail::cross;
  using workspace_detail::min_s;
  using workspace_detail::point_segment_distance;
  using std::abs;
  const Vec2<S> a_lo = radial_direction(ws.theta3_max);
  const Vec2<S> a_hi = radial_direction(ws.theta3_min);
  const bool in_wedge =
      value_of(cross(a_lo, p_xz)) >= 0.0 && value_of(cross(p_xz, a_hi)) >= 0.0;
  const S r = p_xz.norm();
  auto arc_distance = [&](const S& rad) -> S {
    if (in_wedge) return abs(r - rad);
    return min_s(S((p_xz - rad * a_lo).norm()), S((p_xz - rad * a_hi).norm()));
  };
  S d = min_s(arc_distance(ws.v_min), arc_distance(ws.v_max));
  d = min_s(d, point_segment_distance<S>(p_xz, ws.v_min * a_lo, ws.v_max * a_lo));
  d = min_s(d, point_segment_distance<S>(p_xz, ws.v_min * a_hi, ws.v_max * a_hi));
  return contains(ws, p_xz) ? S(-d) : d;
}

/// Distance from (x, z) along the unit direction u to the sector's boundary, closed form:
/// the ray p + t u is in the outer disc ∩ both half-planes of the wedge on one interval
/// [A, B] and in the open inner disc on (C, D), so it is in the sector on
/// [A, min(B, C)] ∪ [max(A, D), B].  From a point inside (within `tol` [m]) this returns the
/// exit distance (kExit; 0 on the boundary heading out); from outside the distance to
/// the first entry (kEntry) or kNone with +inf.
template <typename S>
RayResultTpl<S> ray_distance(const HorizontalWorkspaceTpl<S>& ws, const Vec2<S>& p_xz,
                             const Vec2<S>& u, double tol = -1.0) {
  using namespace workspace_detail;
  if (tol < 0.0) tol = 64.0 * epsilon_of<S>() * value_of(ws.v_max);
  if (!(value_of(u.squaredNorm()) > 0.0)) return RayResultTpl<S>{inf<S>(), RayStatus::kNone};
  Interval<S> I{-inf<S>(), inf<S>()};
  Interval<S> outer{};
  if (!disc_interval<S>(p_xz, u, ws.v_max, outer)) {
    return RayResultTpl<S>{inf<S>(), RayStatus::kNone};
  }
  I = outer;
  const Vec2<S> a_lo = radial_direction(ws.theta3_max);
  const Vec2<S> a_hi = radial_direction(ws.theta3_min);
  clip_half_line<S>(I, cross(a_lo, p_xz), cross(a_lo, u));
  clip_half_line<S>(I, cross(p_xz, a_hi), cross(u, a_hi));
  Interval<S> parts[2] = {I, Interval<S>{inf<S>(), -inf<S>()}};
  Interval<S> inner{};
  if (!I.empty() && value_of(ws.v_min) > 0.0 && disc_interval<S>(p_xz, u, ws.v_min, inner)) {
    parts[0] = Interval<S>{I.lo, min_s(I.hi, inner.lo)};
    parts[1] = Interval<S>{max_s(I.lo, inner.hi), I.hi};
  }
  return first_crossing<S>(parts, 2, tol);
}

/// The largest circle inscribed in the sector (its centre is `centre()`).  On the
/// bisector θm at radius r the clearances are r − v_min, v_max − r and the distance to the
/// radial edges (r sin α while the perpendicular foot r cos α lies on the edge, α the
/// half span).  Mid-radius if the edges do not bind; otherwise where edge and outer-arc
/// clearances meet, r = v_max / (1 + sin α) (bounded bisection if the foot leaves the
/// edge).  Precondition: `is_valid(ws)`.
template <typename S>
CircleTpl<S> inscribed_circle(const HorizontalWorkspaceTpl<S>& ws) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S alpha = S(0.5) * (ws.theta3_max - ws.theta3_min);
  const S theta_m = S(0.5) * (ws.theta3_max + ws.theta3_min);
  const S sa = sin(alpha), ca = cos(alpha);
  auto edge_clearance = [&](const S& r) -> S {
    const S along = r * ca;
    if (value_of(along) >= value_of(ws.v_min)) return r * sa;
    const S dv = along - ws.v_min, dw = r * sa;
    return sqrt(dv * dv + dw * dw);
  };
  const S half_width = S(0.5) * (ws.v_max - ws.v_min);
  S r = S(0.5) * (ws.v_max + ws.v_min);
  S radius = half_width;
  if (value_of(edge_clearance(r)) < value_of(half_width)) {
    S r1 = ws.v_max / (S(1) + sa);
    if (!(value_of(r1 * ca) >= value_of(ws.v_min))) {
      S lo = r, hi = ws.v_max;  // g(r) = edge(r) − (v_max − r) is increasing
      for (int k = 0; k < 64; ++k) {
        const S mid = S(0.5) * (lo + hi);
        if (value_of(edge_clearance(mid)) < value_of(ws.v_max - mid)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      r1 = S(0.5) * (lo + hi);
    }
    r = r1;
    radius = ws.v_max - r1;
  }
  return CircleTpl<S>{horizontal_from_polar(r, theta_m), radius};
}

/// The workspace centre: the centre of the largest inscribed circle (see the file
/// comment for why not the centroid).
template <typename S>
Vec2<S> centre(const HorizontalWorkspaceTpl<S>& ws) {
  return inscribed_circle(ws).centre;
}

/// Area centroid of the annular sector: on the bisector at
/// r_c = (2/3) (v_max³ − v_min³)/(v_max² − v_min²) · sin α / α.
template <typename S>
Vec2<S> centroid(const HorizontalWorkspaceTpl<S>& ws) {
  using std::sin;
  const S alpha = S(0.5) * (ws.theta3_max - ws.theta3_min);
  const S theta_m = S(0.5) * (ws.theta3_max + ws.theta3_min);
  const S a = ws.v_min, b = ws.v_max;
  const S rc = S(2) / S(3) * (b * b * b - a * a * a) / (b * b - a * a) * sin(alpha) / alpha;
  return horizontal_from_polar(rc, theta_m);
}

// ------------------------------------------------------------------ linearized polygon

/// How the polygon replaces the concave inner arc.
enum class InnerEdge {
  kTangent,  ///< the tangent to the inner arc at the bisector: conservative (default)
  kChord,    ///< the chord through the inner corners: overestimates by ≤ v_min (1 − cos α)
};

/// The thesis's linearized horizontal workspace (§4.2.1, Fig. 4.9b): a convex polygon of
/// N vertices (fixed at compile time), counter-clockwise in (x, z): the inner edge, the
/// radial edge at θ3_max, N − 3 chords of the outer arc, the radial edge at θ3_min.
/// The outer chords lie inside the outer arc; with InnerEdge::kTangent the whole polygon
/// lies inside the sector it was built from, so a scaled copy (s ≤ 1) about an interior
/// point does too (convexity): that copy is the constrained working volume.
template <typename S, int N = 8>
struct WorkspacePolygonTpl {
  static_assert(N >= 4, "the polygon needs the inner edge, two radial edges and one chord");
  static constexpr int kVertices = N;
  Eigen::Matrix<S, 2, N> vertex = Eigen::Matrix<S, 2, N>::Zero();  ///< columns: (x, z) [m]
  Vec2<S> centre = Vec2<S>::Zero();  ///< the point `scaled()` scales about [m]
  S y{};                             ///< foot height [m]
  S scale{1};                        ///< scale factor relative to the linearization
  bool valid = false;                ///< false if the region was too thin to linearize
};
using WorkspacePolygon = WorkspacePolygonTpl<double>;

/// Builds the linearized polygon of a horizontal workspace, centred on `centre(ws)`.
template <int N = 8, typename S>
WorkspacePolygonTpl<S, N> linearize(const HorizontalWorkspaceTpl<S>& ws,
                                    InnerEdge inner = InnerEdge::kTangent) {
  using std::cos;
  WorkspacePolygonTpl<S, N> poly;
  poly.y = ws.y;
  poly.scale = S(1);
  if (!is_valid(ws)) return poly;
  const S alpha = S(0.5) * (ws.theta3_max - ws.theta3_min);
  const S r_in = inner == InnerEdge::kTangent ? S(ws.v_min / cos(alpha)) : ws.v_min;
  // Vertex 0: inner corner on the θ3_max edge; 1 … N−2: outer arc from θ3_max to θ3_min
  // (increasing atan2, i.e. counter-clockwise); N−1: inner corner on the θ3_min edge.
  poly.vertex.col(0) = horizontal_from_polar(r_in, ws.theta3_max);
  for (int k = 0; k < N - 2; ++k) {
    const S t = S(k) / S(N - 3);
    poly.vertex.col(k + 1) =
        horizontal_from_polar(ws.v_max, S(ws.theta3_max + t * (ws.theta3_min - ws.theta3_max)));
  }
  poly.vertex.col(N - 1) = horizontal_from_polar(r_in, ws.theta3_min);
  poly.centre = centre(ws);
  poly.valid = value_of(r_in) < value_of(ws.v_max);
  return poly;
}

/// Copy scaled by s about `poly.centre` (s ≤ 1 shrinks; the CWV's step-size knob).
template <typename S, int N>
WorkspacePolygonTpl<S, N> scaled(const WorkspacePolygonTpl<S, N>& poly, const S& s) {
  WorkspacePolygonTpl<S, N> out = poly;
  for (int k = 0; k < N; ++k)
    out.vertex.col(k) = poly.centre + s * (poly.vertex.col(k) - poly.centre);
  out.scale = poly.scale * s;
  return out;
}

/// Whether (x, z) lies in the (convex, counter-clockwise) polygon; `tol` [m] widens it.
template <typename S, int N>
bool contains(const WorkspacePolygonTpl<S, N>& poly, const Vec2<S>& p_xz, double tol = 0.0) {
  if (!poly.valid) return false;
  for (int k = 0; k < N; ++k) {
    const Vec2<S> a = poly.vertex.col(k), b = poly.vertex.col((k + 1) % N);
    const Vec2<S> e = b - a;
    const double len = value_of(e.norm());
    if (!(len > 0.0)) continue;
    if (value_of(workspace_detail::cross<S>(e, p_xz - a)) < -tol * len) return false;
  }
  return true;
}

/// Signed distance to the polygon's boundary [m], negative inside, exact.
template <typename S, int N>
S signed_distance(const WorkspacePolygonTpl<S, N>& poly, const Vec2<S>& p_xz) {
  S d = workspace_detail::inf<S>();
  for (int k = 0; k < N; ++k)
    d = workspace_detail::min_s(d, workspace_detail::point_segment_distance<S>(
                                       p_xz, poly.vertex.col(k), poly.vertex.col((k + 1) % N)));
  return contains(poly, p_xz) ? S(-d) : d;
}

/// Distance from (x, z) along the unit direction u to the polygon's boundary (ray casting
/// against the N edge half-planes): kExit from inside, kEntry from outside, kNone (+inf).
template <typename S, int N>
RayResultTpl<S> ray_distance(const WorkspacePolygonTpl<S, N>& poly, const Vec2<S>& p_xz,
                             const Vec2<S>& u, double tol = -1.0) {
  using namespace workspace_detail;
  if (!poly.valid || !(value_of(u.squaredNorm()) > 0.0))
    return RayResultTpl<S>{inf<S>(), RayStatus::kNone};
  if (tol < 0.0) tol = 64.0 * epsilon_of<S>() * value_of(poly.vertex.cwiseAbs().maxCoeff());
  Interval<S> I{-inf<S>(), inf<S>()};
  for (int k = 0; k < N; ++k) {
    const Vec2<S> a = poly.vertex.col(k), b = poly.vertex.col((k + 1) % N);
    const Vec2<S> e = b - a;
    const S len = e.norm();
    if (!(value_of(len) > 0.0)) continue;
    // inside: cross(e, p + t u − a)/|e| ≥ 0
    clip_half_line<S>(I, S(cross<S>(e, p_xz - a) / len), S(cross<S>(e, u) / len));
  }
  return first_crossing<S>(&I, 1, tol);
}

// ------------------------------------------------------------------ slice table

/// Slices of the workspace on a uniform grid of foot heights, for the gait to
/// interpolate in real time.  Filled by `build_workspace_table()` (workspace_builder.hpp).
template <typename S, int K = 64>
struct WorkspaceTableTpl {
  static_assert(K >= 2);
  static constexpr int kSize = K;
  S y_min{}, y_max{};                  ///< grid heights y_k = y_min + k (y_max − y_min)/(K − 1)
  S theta3_min{}, theta3_max{};        ///< hip range [rad]
  std::array<S, K> v_min{}, v_max{};   ///< radial interval at y_k [m]
  std::array<bool, K> valid{};         ///< whether the slice at y_k exists (non-empty)
};
using WorkspaceTable = WorkspaceTableTpl<double>;

/// The horizontal workspace at height y by linear interpolation of v_min, v_max between the
/// two neighbouring grid slices.  False (and `out` untouched) outside [y_min, y_max] or
/// next to an empty slice.  Interpolation error ≈ h² |v''| / 8 for grid step h.
template <typename S, int K>
bool slice_at(const WorkspaceTableTpl<S, K>& t, const S& y, HorizontalWorkspaceTpl<S>& out) {
  const double y0 = value_of(t.y_min), y1 = value_of(t.y_max), yv = value_of(y);
  if (!(yv >= y0 && yv <= y1) || !(y1 > y0)) return false;
  const S h = (t.y_max - t.y_min) / S(K - 1);
  int k = static_cast<int>((yv - y0) / value_of(h));
  if (k > K - 2) k = K - 2;
  if (k < 0) k = 0;
  if (!t.valid[k] || !t.valid[k + 1]) return false;
  const S a = (y - (t.y_min + S(k) * h)) / h;
  out.v_min = t.v_min[k] + a * (t.v_min[k + 1] - t.v_min[k]);
  out.v_max = t.v_max[k] + a * (t.v_max[k + 1] - t.v_max[k]);
  out.theta3_min = t.theta3_min;
  out.theta3_max = t.theta3_max;
  out.y = y;
  return value_of(out.v_max) > value_of(out.v_min);
}

}  // namespace hexplorer
