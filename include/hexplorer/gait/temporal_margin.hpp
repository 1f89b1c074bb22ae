#pragma once
/// \file temporal_margin.hpp
/// Temporal kinematic margin t_S (thesis eq. 3.27, §4.2.2) and the kinematic periods it
/// gives (eqs. 3.28–3.30).
///
/// t_S is the time until a support foot, moving relative to its leg frame with the motion
/// of eq. 4.24 (support_velocity.hpp), first leaves the constrained working volume: the
/// (scaled) linearized horizontal workspace, a convex polygon in (x, z) of {L_i} [m]
/// (workspace.hpp).  The distance d of eq. 3.27 is measured ALONG the motion, not as the
/// Euclidean distance to the boundary (the latter would stop a foot moving parallel to a
/// near edge).  Three path models, each intersected in closed form with every edge
/// (inward unit normal n, offset g(t) = n·(p(t) − a_k) ≥ 0 inside), the margin being the
/// smallest exit time over the edges:
///
///  - kFirstOrder (Lee and Orin; eqs. 3.27, 4.28): the straight line p₀ + t v₀ along the
///    current relative velocity v₀ = ṗ(0); g(t) = g₀ + (n·v₀) t.
///  - kQuadratic (the thesis's higher-order margin, eqs. 4.25–4.27): the exact path
///    p₀ + (sin θ/ω) v₀ + ((1 − cos θ)/ω) J v₀ (θ = ω t) with sin and cos replaced by the
///    least-squares quadratics on 0 ≤ θ ≤ 0.6 rad (`kQuadraticTrigFit`); ω < 0 by symmetry
///    (cos(ω t) = C(|ω| t), sin(ω t) = sgn(ω) S(|ω| t)).  The path is quadratic in t, so
///    every edge gives a quadratic equation g₀ + k₁ t + k₂ t² = 0.  At ω = 0 it is the line
///    4.28, as in the thesis.
///  - kExact (beyond the thesis): the exact circular arc about C (or the line when ω = 0).
///    With s = (2/ω) tan(θ/2) each edge gives the quadratic
///        (g₀ ω²/4 + ω (n·J v₀)/2) s² + (n·v₀) s + g₀ = 0,
///    regular as ω → 0; a root maps back by t = (2/ω) atan(ω s/2) (+ 2π/|ω| if negative).
///    This is the circle–line intersection of the arc with each edge, smallest positive
///    crossing angle / |ω|, without the 1/ω of the centre C.
///
/// Lines suffice for segments: the polygon is convex and the path starts inside, so it is
/// inside exactly while every g_k ≥ 0, and its first exit is the earliest first zero
/// crossing of any g_k (that crossing lies on the edge's segment, the others still ≥ 0).
///
/// Fit and anchoring (kQuadratic).  The continuous least-squares quadratics on [0, 0.6]
/// (computed at compile time below, in double):
///     cos θ ≈ c₀ + c₁ θ + c₂ θ²,  c₀ = 1.000455196, c₁ = −0.008105948, c₂ = −0.474605186
///     sin θ ≈ s₀ + s₁ θ + s₂ θ²,  s₀ = −0.001731262, s₁ = 1.034853604, s₂ = −0.146812588
/// (max residual 6.0e-4 for cos, 1.7e-3 for sin on the range).  Substituted literally into
/// eq. 4.25, c₀ ≠ 1 and s₀ ≠ 0 move the path's start off the foot by
/// |(c₀ − 1, s₀)|·|p₀ − C| ≈ 1.8e-3·|v₀|/|ω|, which diverges as ω → 0 (the centre C goes
/// to infinity: 3.5 cm at |v₀| = 2 cm/s, ω = 1e-3 rad/s).  The path is therefore anchored
/// at the foot: cos θ − 1 ≈ c₁ θ + c₂ θ² and sin θ ≈ s₁ θ + s₂ θ² (the fitted c₀, s₀ are
/// dropped), which keeps p(0) = p₀ and makes the path regular for every ω.
/// Error pattern: the anchored path leads the true one (s₁ > 1): in angle about C by
/// 1.0e-3 – 3.4e-3 rad for θ ∈ [0.05, 0.6] (relative lead → s₁ − 1 = 3.5 % as θ → 0),
/// growing fast beyond the fit range (1.6e-2 at 0.8 rad); so for crossings dominated by the
/// tangential motion the quadratic margin is slightly SHORTER than the exact one
/// (conservative), by at most ≈ 3.5 % while ω t_S ≤ 0.6.  (The literal substitution would
/// instead equioscillate in angle, −1.7e-3 … +1.7e-3 rad, sign changes near θ = 0.07, 0.30,
/// 0.55, on top of the start offset.)  As ω → 0 the quadratic margin tends to ≈ 1/s₁ of the
/// first-order one; at ω = 0 exactly both are eq. 4.28.
///
/// Boundary cases.  A foot outside the polygon by more than `tol`, or on the boundary
/// (within `tol`) and moving out through it, has t = 0, `outside` = true.  A foot on the
/// boundary moving inward (e.g. just touched down on a foothold chosen on the boundary,
/// foothold.hpp) has the ordinary positive margin.  A path that never leaves within
/// `horizon` gives t = horizon, `bounded` = false (e.g. a still foot, or the exact arc of a
/// pure rotation wholly inside the polygon).  An invalid polygon counts as outside.
///
/// Real-time safe: templated on the scalar S, no allocation, no exceptions, loops bounded
/// by the polygon's compile-time vertex count N.
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "hexplorer/gait/support_velocity.hpp"
#include "hexplorer/kinematics/workspace.hpp"

namespace hexplorer::gait {

/// Which path model the margin intersects with the workspace boundary.
enum class MarginMethod {
  kFirstOrder,  ///< straight line along the current velocity (3.27, 4.28)
  kQuadratic,   ///< sin/cos replaced by least-squares quadratics (4.25–4.27), anchored
  kExact,       ///< exact circular arc (or line at ω = 0), closed form
};

template <typename S>
struct MarginResultTpl {
  S t{};                 ///< temporal kinematic margin t_S [s] (3.27), capped at `horizon`
  bool outside = false;  ///< the foot is already on/outside the boundary (t = 0)
  bool bounded = false;  ///< the path meets the boundary within the horizon (true if outside)
};
using MarginResult = MarginResultTpl<double>;

/// Coefficients of the quadratic least-squares fits of cos and sin (eqs. 4.26–4.27).
struct QuadraticTrigFit {
  double c0, c1, c2;  ///< cos θ ≈ c0 + c1 θ + c2 θ²
  double s0, s1, s2;  ///< sin θ ≈ s0 + s1 θ + s2 θ²
};

namespace margin_detail {

/// sin and cos by their Taylor series (constexpr; |x| ≤ 1 here: 20 terms are exact to
/// rounding).
constexpr double sin_series(double x) {
  double term = x, sum = x;
  for (int k = 1; k < 20; ++k) {
    term *= -x * x / (static_cast<double>(2 * k) * static_cast<double>(2 * k + 1));
    sum += term;
  }
  return sum;
}
constexpr double cos_series(double x) {
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 20; ++k) {
    term *= -x * x / (static_cast<double>(2 * k - 1) * static_cast<double>(2 * k));
    sum += term;
  }
  return sum;
}
constexpr double det3(const std::array<std::array<double, 3>, 3>& M) {
  return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
         M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
         M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
}
/// Solves G c = r (3×3) by Cramer's rule.
constexpr std::array<double, 3> solve3(const std::array<std::array<double, 3>, 3>& G,
                                       const std::array<double, 3>& r) {
  const double D = det3(G);
  std::array<double, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    auto M = G;
    for (std::size_t i = 0; i < 3; ++i) M[i][k] = r[i];
    c[k] = det3(M) / D;
  }
  return c;
}
/// Continuous least-squares quadratics of cos and sin on [0, T]: the normal equations
/// Σ_j G_ij c_j = ∫₀ᵀ θⁱ f(θ) dθ with G_ij = T^(i+j+1)/(i+j+1), the moments in closed form.
constexpr QuadraticTrigFit least_squares_trig_fit(double T) {
  const double sT = sin_series(T), cT = cos_series(T);
  std::array<std::array<double, 3>, 3> G{};
  const double Tp[5] = {T, T * T, T * T * T, T * T * T * T, T * T * T * T * T};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      G[i][j] = Tp[i + j] / static_cast<double>(i + j + 1);
  const std::array<double, 3> mc = {sT, T * sT + cT - 1.0, T * T * sT + 2.0 * T * cT - 2.0 * sT};
  const std::array<double, 3> ms = {1.0 - cT, sT - T * cT,
                                    -T * T * cT + 2.0 * T * sT + 2.0 * cT - 2.0};
  const auto c = solve3(G, mc);
  const auto s = solve3(G, ms);
  return QuadraticTrigFit{c[0], c[1], c[2], s[0], s[1], s[2]};
}

template <typename S>
S inf() {
  return S(std::numeric_limits<double>::infinity());
}

/// Real roots of k2 x² + k1 x + k0 = 0 (numerically stable); 0, 1 or 2 of them.  A double
/// root (tangency, discriminant ≤ 0) counts as none: the path touches without crossing.
template <typename S>
int real_roots(const S& k2, const S& k1, const S& k0, S (&r)[2]) {
  using std::sqrt;
  if (value_of(k2) == 0.0) {
    if (value_of(k1) == 0.0) return 0;
    r[0] = -k0 / k1;
    return 1;
  }
  const S disc = k1 * k1 - S(4) * k2 * k0;
  if (!(value_of(disc) > 0.0)) return 0;
  const S sq = sqrt(disc);
  const S q = value_of(k1) >= 0.0 ? S(-(k1 + sq) / S(2)) : S((sq - k1) / S(2));
  r[0] = q / k2;
  r[1] = k0 / q;
  return 2;
}

/// t = (2/ω) atan(ω s/2) ∈ (−π/|ω|, π/|ω|), with its series near ω s = 0 (t = s at ω = 0).
template <typename S>
S time_from_half_angle(const S& s, const S& omega) {
  using std::atan;
  const S x = omega * s / S(2);
  if (detail::abs_value(x) < 1e-4) {
    const S x2 = x * x;
    return s * (S(1) - x2 / S(3) + x2 * x2 / S(5));
  }
  return S(2) * atan(x) / omega;
}

/// First time t > 0 at which g(t) = g0 + k1 t + k2 t² turns negative, g0 ≥ 0 (+inf if
/// never).  `on_edge`: g0 is treated as 0 and the root at t = 0 decides by the slope.
template <typename S>
S polynomial_exit_time(S g0, const S& k1, const S& k2, bool on_edge) {
  if (on_edge) {
    g0 = S(0);
    const double d1 = value_of(k1), d2 = value_of(k2);
    if (d1 < 0.0 || (d1 == 0.0 && d2 < 0.0)) return S(0);  // leaving at once
    if (d2 < 0.0 && d1 > 0.0) return S(-k1 / k2);           // the other root
    return inf<S>();
  }
  S r[2];
  const int n = real_roots(k2, k1, g0, r);
  S best = inf<S>();
  for (int i = 0; i < n; ++i)
    if (value_of(r[i]) > 0.0 && value_of(r[i]) < value_of(best)) best = r[i];
  return best;
}

/// An exit on the exact arc, kept in the half-angle parameter s (θ = ω t, s = (2/ω) tan(θ/2))
/// so that the edges can be compared without an atan each: t(s) = (2/ω) atan(ω s/2) is
/// increasing in s, positive for s > 0 (θ ∈ (0, π)), and for s < 0 it is wrapped by a
/// period (θ ∈ (π, 2π)).  Order: cls 0 (s > 0; s = +∞ is θ = π) before cls 1 (wrapped;
/// s = 0 is a whole period) before cls 2 (no exit); within a class by s.
template <typename S>
struct ArcExit {
  int cls = 2;
  S s{};
};
template <typename S>
bool earlier(const ArcExit<S>& a, const ArcExit<S>& b) {
  if (a.cls != b.cls) return a.cls < b.cls;
  return value_of(a.s) < value_of(b.s);
}
template <typename S>
ArcExit<S> arc_exit_at(const S& s) {
  return value_of(s) > 0.0 ? ArcExit<S>{0, s} : ArcExit<S>{1, s};
}
/// The time [s] of an exit (+inf for none).
template <typename S>
S arc_exit_time_of(const ArcExit<S>& x, const S& omega) {
  using std::abs;
  const S period = S(2) * S(kPi<double>) / abs(omega);
  if (x.cls == 2) return inf<S>();
  if (x.cls == 0) {
    if (std::isinf(value_of(x.s))) return S(kPi<double>) / abs(omega);  // θ = π
    return time_from_half_angle(x.s, omega);
  }
  const S t = time_from_half_angle(x.s, omega) + period;  // s ≤ 0; s = 0: a whole period
  return value_of(t) < value_of(period) ? t : period;
}

/// First exit through one edge on the exact arc: g(θ) = g0 + A sin θ/ω + B(1 − cos θ)/ω,
/// A = n·v₀, B = n·J v₀, ω ≠ 0 (ω = 0 is the line, handled by the caller).
template <typename S>
ArcExit<S> arc_exit(S g0, const S& A, const S& B, const S& omega, bool on_edge) {
  const ArcExit<S> half{0, S(std::numeric_limits<double>::infinity())};
  if (on_edge) {
    g0 = S(0);
    const double dA = value_of(A), dwB = value_of(omega * B);
    if (dA < 0.0 || (dA == 0.0 && dwB < 0.0)) return ArcExit<S>{0, S(0)};  // leaving at once
    if (dA == 0.0) return ArcExit<S>{};  // moving along the edge, curving inward: touches only
    // Roots s = 0 (back here after a full turn) and s = −A/α, α = ω B/2.
    const S alpha = omega * B / S(2);
    if (value_of(alpha) == 0.0) return half;  // g ∝ sin θ: crosses at θ = π
    return arc_exit_at(S(-A / alpha));
  }
  const S alpha = omega * (g0 * omega + S(2) * B) / S(4);
  S r[2];
  const int n = real_roots(alpha, A, g0, r);
  ArcExit<S> best{};
  for (int i = 0; i < n; ++i) {
    const ArcExit<S> x = arc_exit_at(r[i]);
    if (earlier(x, best)) best = x;
  }
  if (value_of(alpha) == 0.0 && value_of(A) != 0.0) {
    // One root went to s = ∞, i.e. θ = π, where g(π) = g0 + 2B/ω = 0: a second crossing.
    if (earlier(half, best)) best = half;
  }
  return best;
}

}  // namespace margin_detail

/// The least-squares fit range of eqs. 4.26–4.27 [rad] (§4.2.2: "0 ≤ ω t ≤ 0.6 rad").
inline constexpr double kQuadraticFitRange = 0.6;

/// The fitted coefficients, computed once at compile time (values in the file comment).
inline constexpr QuadraticTrigFit kQuadraticTrigFit =
    margin_detail::least_squares_trig_fit(kQuadraticFitRange);
static_assert(kQuadraticTrigFit.c0 > 1.0004 && kQuadraticTrigFit.c0 < 1.0005);
static_assert(kQuadraticTrigFit.s1 > 1.0348 && kQuadraticTrigFit.s1 < 1.0349);

/// The position [m] after time t [s] from p_xz on the path model of `method`: the line
/// (kFirstOrder), the anchored quadratic (kQuadratic), the exact arc (kExact,
/// = foot_position_after).
template <typename S>
Vec2<S> margin_path_position(MarginMethod method, const FootMotionTpl<S>& m,
                             const Vec2<S>& p_xz, S t) {
  using std::abs;
  const Vec2<S> v0 = foot_velocity_at(m, p_xz);
  switch (method) {
    case MarginMethod::kFirstOrder:
      return p_xz + t * v0;  // (4.28) / (3.27)
    case MarginMethod::kQuadratic: {
      if (value_of(m.omega) == 0.0) return p_xz + t * v0;  // (4.28)
      constexpr QuadraticTrigFit f = kQuadraticTrigFit;
      const S aw = abs(m.omega);
      const S sgn = value_of(m.omega) > 0.0 ? S(1) : S(-1);
      // sin θ/ω ≈ s₁ t + s₂ |ω| t²;  (1 − cos θ)/ω ≈ −(c₁ sgn(ω) t + c₂ ω t²)   (4.26–4.27)
      const S k_s = S(f.s1) * t + S(f.s2) * aw * t * t;
      const S k_c = -(S(f.c1) * sgn * t + S(f.c2) * m.omega * t * t);
      return p_xz + k_s * v0 + k_c * perp(v0);
    }
    case MarginMethod::kExact:
    default:
      return foot_position_after(m, p_xz, t);
  }
}

/// Temporal kinematic margin t_S [s] (3.27) of a foot at p_xz [m] in {L_i} moving with
/// `m`, against the convex polygon `poly` (the scaled linearized workspace, i.e. the
/// constrained working volume), capped at `horizon` [s] (≥ 0).  `tol` [m]: the boundary
/// band (default 64 ε · the polygon's extent).
template <typename S, int N>
MarginResultTpl<S> temporal_margin(MarginMethod method, const FootMotionTpl<S>& m,
                                   const WorkspacePolygonTpl<S, N>& poly, const Vec2<S>& p_xz,
                                   S horizon, double tol = -1.0) {
  using margin_detail::inf;
  using std::abs;
  MarginResultTpl<S> out;
  const S cap = value_of(horizon) > 0.0 ? horizon : S(0);
  if (!poly.valid) {
    out.t = S(0);
    out.outside = true;
    out.bounded = true;
    return out;
  }
  if (tol < 0.0) tol = 64.0 * epsilon_of<S>() * value_of(poly.vertex.cwiseAbs().maxCoeff());
  const Vec2<S> v0 = foot_velocity_at(m, p_xz);
  const Vec2<S> Jv0 = perp(v0);
  const bool line = value_of(m.omega) == 0.0;
  constexpr QuadraticTrigFit f = kQuadraticTrigFit;
  const S sgn = value_of(m.omega) > 0.0 ? S(1) : S(-1);
  S t_exit = inf<S>();
  margin_detail::ArcExit<S> arc_best{};  // kExact: the earliest exit, timed once at the end
  for (int k = 0; k < N; ++k) {
    const Vec2<S> a = poly.vertex.col(k), b = poly.vertex.col((k + 1) % N);
    const Vec2<S> e = b - a;
    const S len = e.norm();
    if (!(value_of(len) > 0.0)) continue;
    const Vec2<S> n = perp(e) / len;      // inward unit normal (counter-clockwise polygon)
    const S g0 = n.dot(p_xz - a);         // ≥ 0 inside
    if (value_of(g0) < -tol) {
      out.t = S(0);
      out.outside = true;
      out.bounded = true;
      return out;
    }
    const bool on_edge = value_of(g0) <= tol;
    const S A = n.dot(v0), B = n.dot(Jv0);
    S t_k = inf<S>();
    if (method == MarginMethod::kFirstOrder || line) {
      t_k = margin_detail::polynomial_exit_time(g0, A, S(0), on_edge);  // (3.27), (4.28)
    } else if (method == MarginMethod::kQuadratic) {
      const S k1 = S(f.s1) * A - S(f.c1) * sgn * B;                     // (4.25–4.27)
      const S k2 = S(f.s2) * abs(m.omega) * A - S(f.c2) * m.omega * B;
      t_k = margin_detail::polynomial_exit_time(g0, k1, k2, on_edge);
    } else {
      const margin_detail::ArcExit<S> x = margin_detail::arc_exit(g0, A, B, m.omega, on_edge);
      if (margin_detail::earlier(x, arc_best)) arc_best = x;
      continue;
    }
    if (value_of(t_k) < value_of(t_exit)) t_exit = t_k;
  }
  if (method == MarginMethod::kExact && !line) t_exit = margin_detail::arc_exit_time_of(arc_best, m.omega);
  if (!(value_of(t_exit) > 0.0)) {
    out.t = S(0);
    out.outside = true;
    out.bounded = true;
    return out;
  }
  if (value_of(t_exit) <= value_of(cap)) {
    out.t = t_exit;
    out.bounded = true;
  } else {
    out.t = cap;
    out.bounded = false;
  }
  return out;
}

// ------------------------------------------------------------------ kinematic periods

/// The value standing for an unbounded period [s]: finite, so that dt/τ ≈ 0 and no
/// arithmetic downstream makes a NaN.
inline constexpr double kUnboundedPeriod = 1e9;

/// A period [s] and whether it is bounded (false: `tau` = kUnboundedPeriod, meaning the
/// leg puts no limit on how fast φ must advance).
template <typename S>
struct PeriodTpl {
  S tau = S(kUnboundedPeriod);
  bool bounded = false;
};
using Period = PeriodTpl<double>;

/// Support period τ_S = t_S/(1 − φ_S) [s] (3.28).  Unbounded when 1 − φ_S ≤ 0 (the support
/// phase is over) or t_S is not finite.  τ_S = 0 (t_S = 0, the foot at its boundary) is a
/// bounded 0: the caller advances φ to the leg's lift-off instead (§3.2).
template <typename S>
PeriodTpl<S> support_period(const S& t_S, const S& phi_S) {
  PeriodTpl<S> p;
  const S remaining = S(1) - phi_S;
  if (!(value_of(remaining) > 0.0) || !detail::finite_value(t_S) || value_of(t_S) < 0.0)
    return p;
  p.tau = t_S / remaining;  // (3.28)
  p.bounded = detail::finite_value(p.tau) && value_of(p.tau) < kUnboundedPeriod;
  if (!p.bounded) p.tau = S(kUnboundedPeriod);
  return p;
}

/// Support period from a margin: unbounded when the margin is (the path never meets the
/// boundary within the horizon).
template <typename S>
PeriodTpl<S> support_period(const MarginResultTpl<S>& margin, const S& phi_S) {
  if (!margin.bounded) return PeriodTpl<S>{};
  return support_period(margin.t, phi_S);
}

/// Kinematic period of one support leg τ_i = τ_S/β [s] (3.29); unbounded if τ_S is or
/// β ≤ 0.
template <typename S>
PeriodTpl<S> leg_kinematic_period(const PeriodTpl<S>& tau_S, const S& beta) {
  PeriodTpl<S> p;
  if (!tau_S.bounded || !(value_of(beta) > 0.0)) return p;
  p.tau = tau_S.tau / beta;  // (3.29)
  p.bounded = detail::finite_value(p.tau) && value_of(p.tau) < kUnboundedPeriod;
  if (!p.bounded) p.tau = S(kUnboundedPeriod);
  return p;
}

/// τ = min over the support legs of τ_i (3.30); unbounded if no support leg is bounded.
template <typename S, std::size_t K>
PeriodTpl<S> kinematic_period(const std::array<PeriodTpl<S>, K>& tau_i,
                              const std::array<bool, K>& support) {
  PeriodTpl<S> best;
  for (std::size_t k = 0; k < K; ++k) {
    if (!support[k] || !tau_i[k].bounded) continue;
    if (!best.bounded || value_of(tau_i[k].tau) < value_of(best.tau)) best = tau_i[k];  // (3.30)
  }
  return best;
}

}  // namespace hexplorer::gait
