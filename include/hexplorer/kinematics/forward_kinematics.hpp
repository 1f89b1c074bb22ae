#pragma once
/// \file forward_kinematics.hpp
/// Forward kinematics of the planar parallel RPR leg by Newton–Raphson on the natural
/// coordinates (thesis §4.1.1, eqs. 4.6–4.9), then eqs. 4.12–4.14 for the foot.
///
/// Real-time safe: no allocation, no exceptions, at most `FkOptions::max_iterations`
/// Newton steps, and a result that says whether it converged and with what residual.
///
/// The linear solve of eq. 4.8 exploits the Jacobian's structure instead of a generic
/// LU.  With p = c − f, q = e − h, d = c − e, n = m − (R7, R6) the four rows read
///     p·Δc = −φ1/2,   q·Δe = −φ2/2,   d·(Δc − Δe) = −φ3/2,   n·(Δc + Δe) = −φ0,
/// so writing Δc = (r1/|p|²) p + s p⊥ and Δe = (r2/|q|²) q + t q⊥ satisfies the two
/// screw rows exactly and leaves a 2×2 system in (s, t).  The map is invertible
/// whenever |p| = L1 > 0 and |q| = L2 > 0, so the reduced system is singular exactly when
/// the 4×4 Jacobian is: the same answer as LU with partial pivoting, in ≈ 40 flops.
///
/// Thesis erratum: eq. 4.7's first row, as printed [v_c+v_e−R7, …], is not the
/// derivative of eq. 4.6's first row; the correct row is
/// [½(v_c+v_e)−R7, ½(v_c+v_e)−R7, ½(w_c+w_e)−R6, ½(w_c+w_e)−R6].  With the printed row
/// Newton converges only linearly (12–14 iterations cold); with the correct one it is
/// quadratic.  `natural_constraint_jacobian()` below gives the correct matrix (tests
/// compare it against finite differences of eq. 4.6).
#include <Eigen/Core>

#include "hexplorer/kinematics/coordinates.hpp"

namespace hexplorer {

/// Why forward kinematics stopped.
enum class FkStatus {
  kConverged,      ///< residual ≤ tolerance
  kMaxIterations,  ///< iteration cap reached with the residual above tolerance
  kSingular,       ///< the constraint Jacobian is singular (mechanism at a lock-up)
  kInvalidInput,   ///< non-finite or non-positive screw lengths
};

/// Options of the Newton–Raphson solve (part of the immutable model).
struct FkOptions {
  int max_iterations = 8;  ///< hard cap on Newton steps (bounded loop)
  /// Convergence threshold on the constraint residual expressed as a length [m]
  /// (max over the four constraints of |φ_k| / (2 ℓ_k), ℓ_k the constrained length).
  /// Non-positive: choose from the scalar's precision (1e-10 m for double, ≈ 2e-6 m for
  /// float).  The foot error is at most ≈ 3× the residual over the workspace (the
  /// Jacobian's gain), so the double default keeps FK within 1e-9 m of exact; a 100 Hz
  /// controller may use 1e-7 m (a tenth of the screw encoder's 1.1 µm count).
  double tolerance = 0.0;
};

/// Residual tolerance to use for scalar S given the options.
template <typename S>
double fk_tolerance(const FkOptions& o) {
  if (o.tolerance > 0.0) return o.tolerance;
  const double eps_based = 64.0 * epsilon_of<S>() * 0.3;  // 0.3 m: the leg's size
  return eps_based > 1e-10 ? eps_based : 1e-10;
}

template <typename S>
struct FkResultTpl {
  FkStatus status = FkStatus::kInvalidInput;
  int iterations = 0;  ///< Newton steps taken
  S residual{};        ///< final constraint residual as a length [m]
  bool converged() const { return status == FkStatus::kConverged; }
};
using FkResult = FkResultTpl<double>;

/// Constraint vector φ of eq. 4.6 (thesis row order: R1 link, screw 1, screw 2, coupler).
template <typename S>
Eigen::Matrix<S, 4, 1> natural_constraints(const LegGeometryTpl<S>& g,
                                           const NaturalCoordsTpl<S>& x, S L1, S L2) {
  const S nv = S(0.5) * (x.vc + x.ve) - g.R7, nw = S(0.5) * (x.wc + x.we) - g.R6;
  const S pv = x.vc - g.R3, qv = x.ve - g.R4;
  const S dv = x.vc - x.ve, dw = x.wc - x.we;
  Eigen::Matrix<S, 4, 1> phi;
  phi << nv * nv + nw * nw - g.R1 * g.R1, pv * pv + x.wc * x.wc - L1 * L1,
      qv * qv + x.we * x.we - L2 * L2, dv * dv + dw * dw - g.R5 * g.R5;
  return phi;
}

/// ∂φ/∂x_Nat (eq. 4.7 with its first row corrected), columns {v_c, v_e, w_c, w_e}.
template <typename S>
Eigen::Matrix<S, 4, 4> natural_constraint_jacobian(const LegGeometryTpl<S>& g,
                                                   const NaturalCoordsTpl<S>& x) {
  const S nv = S(0.5) * (x.vc + x.ve) - g.R7, nw = S(0.5) * (x.wc + x.we) - g.R6;
  const S dv = x.vc - x.ve, dw = x.wc - x.we;
  Eigen::Matrix<S, 4, 4> J;
  J << nv, nv, nw, nw,                                   //
      S(2) * (x.vc - g.R3), S(0), S(2) * x.wc, S(0),    //
      S(0), S(2) * (x.ve - g.R4), S(0), S(2) * x.we,    //
      S(2) * dv, S(-2) * dv, S(2) * dw, S(-2) * dw;
  return J;
}

/// Solves φ(x; L1, L2) = 0 for the natural coordinates by Newton–Raphson.
/// `x` holds the initial guess on entry (the last solution, or the home pose) and the
/// last iterate on exit; on kSingular or kInvalidInput it is left unchanged.
template <typename S>
FkResultTpl<S> solve_natural(const LegGeometryTpl<S>& g, S L1, S L2, NaturalCoordsTpl<S>& x,
                             const FkOptions& options = {}) {
  FkResultTpl<S> r;
  if (!(value_of(L1) > 0.0) || !(value_of(L2) > 0.0) || !detail::finite_value(L1) ||
      !detail::finite_value(L2)) {
    r.status = FkStatus::kInvalidInput;
    return r;
  }
  const double tol = fk_tolerance<S>(options);
  const S inv2R1 = S(0.5) / g.R1, inv2R5 = S(0.5) / g.R5;
  const S inv2L1 = S(0.5) / L1, inv2L2 = S(0.5) / L2;
  NaturalCoordsTpl<S> xk = x;
  for (int k = 0;; ++k) {
    // Residual at the current iterate.
    const S nv = S(0.5) * (xk.vc + xk.ve) - g.R7, nw = S(0.5) * (xk.wc + xk.we) - g.R6;
    const S pv = xk.vc - g.R3, pw = xk.wc;
    const S qv = xk.ve - g.R4, qw = xk.we;
    const S dv = xk.vc - xk.ve, dw = xk.wc - xk.we;
    const S phi0 = nv * nv + nw * nw - g.R1 * g.R1;
    const S p2 = pv * pv + pw * pw, q2 = qv * qv + qw * qw;
    const S phi1 = p2 - L1 * L1;
    const S phi2 = q2 - L2 * L2;
    const S phi3 = dv * dv + dw * dw - g.R5 * g.R5;
    double res = detail::abs_value(phi0 * inv2R1);
    const double r1v = detail::abs_value(phi1 * inv2L1);
    const double r2v = detail::abs_value(phi2 * inv2L2);
    const double r3v = detail::abs_value(phi3 * inv2R5);
    res = res > r1v ? res : r1v;
    res = res > r2v ? res : r2v;
    res = res > r3v ? res : r3v;
    r.residual = S(res);
    r.iterations = k;
    if (!(res == res)) {  // NaN guard: never let a NaN leave
      r.status = FkStatus::kInvalidInput;
      return r;
    }
    if (res <= tol) {
      r.status = FkStatus::kConverged;
      x = xk;
      return r;
    }
    if (k >= options.max_iterations) {
      r.status = FkStatus::kMaxIterations;
      x = xk;
      return r;
    }
    // Structured solve of eq. 4.8 (see the file comment).
    const S a1 = (S(-0.5) * phi1) / p2;  // Δc = a1 p + s p⊥
    const S a2 = (S(-0.5) * phi2) / q2;  // Δe = a2 q + t q⊥
    const S c0v = a1 * pv, c0w = a1 * pw, e0v = a2 * qv, e0w = a2 * qw;
    // p⊥ = (−pw, pv), q⊥ = (−qw, qv)
    const S d_pp = -dv * pw + dw * pv, d_qp = -dv * qw + dw * qv;
    const S n_pp = -nv * pw + nw * pv, n_qp = -nv * qw + nw * qv;
    // [d_pp  −d_qp] [s]   [b1]
    // [n_pp   n_qp] [t] = [b2]
    const S det = d_pp * n_qp + d_qp * n_pp;
    // d·(c0 + s p⊥ − e0 − t q⊥) = −φ3/2 ; n·(c0 + s p⊥ + e0 + t q⊥) = −φ0
    const S b1 = S(-0.5) * phi3 - (dv * (c0v - e0v) + dw * (c0w - e0w));
    const S b2 = -phi0 - (nv * (c0v + e0v) + nw * (c0w + e0w));
    // Relative singularity test: |det| against the product of the row/column scales.
    const double scale = (detail::abs_value(d_pp) + detail::abs_value(d_qp)) *
                         (detail::abs_value(n_pp) + detail::abs_value(n_qp));
    if (!(detail::abs_value(det) > 1e-12 * scale) || !(scale > 0.0)) {
      r.status = FkStatus::kSingular;
      return r;
    }
    const S inv_det = S(1) / det;
    const S s = (b1 * n_qp + d_qp * b2) * inv_det;
    const S t = (d_pp * b2 - n_pp * b1) * inv_det;
    xk.vc += c0v - s * pw;
    xk.wc += c0w + s * pv;
    xk.ve += e0v - t * qw;
    xk.we += e0w + t * qv;
  }
}

/// Mutable kinematic state of one leg (warm start and the quantities derived from the
/// last solve), in the spirit of mjData: one per leg, owned by the caller.
template <typename S>
struct LegKinematicStateTpl {
  NaturalCoordsTpl<S> natural{};   ///< last solution: the next warm start
  NaturalCoordsTpl<S> previous{};  ///< the solution before it (for the extrapolated start)
  bool has_previous = false;       ///< `previous` is the converged solve just before
  S theta3{};                      ///< hip angle of the last solve [rad]
  S cos_theta3{1}, sin_theta3{};   ///< its cosine and sine
  Vec3<S> p_LegFoot = Vec3<S>::Zero();  ///< foot in the leg frame [m]
  FkResultTpl<S> last{};           ///< result of the last solve
  bool valid = false;              ///< whether `natural` holds a converged solution
};
using LegKinematicState = LegKinematicStateTpl<double>;

/// Resets the warm start to the model's home pose (the cold start, §4.1.1).
template <typename S>
void reset_to_home(const LegGeometryTpl<S>& g, LegKinematicStateTpl<S>& state) {
  state.natural = g.home;
  state.valid = false;
  state.has_previous = false;
}

/// Forward kinematics: joint coordinates → foot in the leg frame.
/// Warm-starts from `state.natural` (the last converged solution, or the home pose after
/// `reset_to_home`).  On success writes the solution, θ3 and the foot into `state` and
/// returns kConverged; on failure `state.valid` is false and `state.p_LegFoot` keeps the
/// last good foot (never a NaN).
template <typename S>
FkResultTpl<S> forward_kinematics(const LegGeometryTpl<S>& g, const JointCoordsTpl<S>& q,
                                  LegKinematicStateTpl<S>& state,
                                  const FkOptions& options = {}) {
  if (!state.valid) {
    state.natural = g.home;
    state.has_previous = false;
  }
  // Warm start.  After two consecutive converged solves the start is extrapolated
  // linearly, 2 x_k − x_{k−1}: a leg controller samples smooth joint trajectories at
  // 100 Hz, so the prediction misses by O(q̈ Δt²) instead of O(q̇ Δt) and one Newton step
  // is enough where the plain previous solution needs two.  A sudden stop costs one
  // extra step (the prediction overshoots by one sample's motion, well inside the basin).
  NaturalCoordsTpl<S> x = state.natural;
  if (state.has_previous) {
    x.vc = S(2) * state.natural.vc - state.previous.vc;
    x.ve = S(2) * state.natural.ve - state.previous.ve;
    x.wc = S(2) * state.natural.wc - state.previous.wc;
    x.we = S(2) * state.natural.we - state.previous.we;
  }
  FkResultTpl<S> r;
  if (!detail::finite_value(q.theta3)) {
    r.status = FkStatus::kInvalidInput;
  } else {
    r = solve_natural(g, q.L1, q.L2, x, options);
  }
  state.last = r;
  if (!r.converged()) {
    state.valid = false;
    state.has_previous = false;
    return r;
  }
  using std::cos;
  using std::sin;
  state.previous = state.natural;
  state.has_previous = state.valid;
  state.natural = x;
  state.theta3 = q.theta3;
  state.cos_theta3 = cos(q.theta3);
  state.sin_theta3 = sin(q.theta3);
  const Vec2<S> vw = planar_foot_from_natural(g, x);
  state.p_LegFoot = Vec3<S>(vw(0) * state.cos_theta3, vw(1), -vw(0) * state.sin_theta3);
  state.valid = true;
  return r;
}

/// Finds an assembly of the mechanism at screw lengths (L1, L2) with no prior solution
/// (not real-time: a bounded grid search over (θ1, θ2), then Newton).  Picks the branch
/// the robot is built in: screws rising from f and h to the coupler (w_c, w_e > 0),
/// coupler within ±90° of horizontal.  Used once, for the home pose; false when no such
/// assembly exists.
template <typename S>
bool assemble_by_search(const LegGeometryTpl<S>& g, S L1, S L2, NaturalCoordsTpl<S>& out) {
  using std::cos;
  using std::sin;
  constexpr int kGrid = 180;
  double best = 1e300;
  NaturalCoordsTpl<S> best_x{};
  for (int i = 0; i < kGrid; ++i) {
    const S t1 = S(-kPi<double> + 2.0 * kPi<double> * i / kGrid);
    for (int j = 0; j < kGrid / 2; ++j) {
      const S t2 = S(-0.5 * kPi<double> + kPi<double> * j / (kGrid / 2));
      const NaturalCoordsTpl<S> x =
          natural_from_modelling(g, ModellingCoordsTpl<S>{t1, t2, S(0)});
      if (!(value_of(x.wc) > 0.0 && value_of(x.we) > 0.0)) continue;
      const Eigen::Matrix<S, 4, 1> phi = natural_constraints(g, x, L1, L2);
      const double e = value_of(phi(1) * phi(1) / (L1 * L1) + phi(2) * phi(2) / (L2 * L2));
      if (e < best) {
        best = e;
        best_x = x;
      }
    }
  }
  if (best >= 1e300) return false;
  FkOptions o;
  o.max_iterations = 50;
  const FkResultTpl<S> r = solve_natural(g, L1, L2, best_x, o);
  if (!r.converged()) return false;
  if (!(value_of(best_x.wc) > 0.0 && value_of(best_x.we) > 0.0)) return false;
  if (!(value_of(best_x.ve) > value_of(best_x.vc))) return false;  // |θ2| < 90°
  out = best_x;
  return true;
}

/// Assembles the mechanism at screw lengths (L1, L2) the way the robot gets there: by
/// continuation from the home pose along the straight line in (L1, L2), in steps of at
/// most 1 mm, each warm-started (not real-time: up to a few hundred Newton solves).  So
/// the result is on the robot's own assembly branch, and false means the robot cannot
/// reach those lengths without crossing a lock-up.  Needs `g.home` (assemble_home()).
template <typename S>
bool assemble(const LegGeometryTpl<S>& g, S L1, S L2, NaturalCoordsTpl<S>& out) {
  if (g.assembly_sign == 0) return assemble_by_search(g, L1, L2, out);
  using std::ceil;
  using std::sqrt;
  const double dL1 = value_of(L1 - g.L1_min), dL2 = value_of(L2 - g.L2_min);
  const double span = std::sqrt(dL1 * dL1 + dL2 * dL2);
  const int steps = 1 + static_cast<int>(std::ceil(span / 1e-3));
  if (steps > 10000) return false;  // 10 m away from home: not a leg of this robot
  NaturalCoordsTpl<S> x = g.home;
  FkOptions o;
  o.max_iterations = 20;
  for (int k = 1; k <= steps; ++k) {
    const S s = S(static_cast<double>(k) / steps);
    const FkResultTpl<S> r =
        solve_natural(g, g.L1_min + s * (L1 - g.L1_min), g.L2_min + s * (L2 - g.L2_min), x, o);
    if (!r.converged()) return false;
    if (value_of(actuation_determinant(g, x)) * g.assembly_sign <= 0.0) return false;
  }
  out = x;
  return true;
}

/// Fills `g.home`, `g.assembly_sign` and the (θ1, θ2) ranges by assembling the mechanism
/// at (L1_min, L2_min) and sweeping the joint box's edges; false if the mechanism cannot
/// assemble at home or cannot traverse its whole screw range on one branch.
template <typename S>
bool assemble_home(LegGeometryTpl<S>& g) {
  g.assembly_sign = 0;
  if (!assemble_by_search(g, g.L1_min, g.L2_min, g.home)) return false;
  const double det = value_of(actuation_determinant(g, g.home));
  if (!(det != 0.0)) return false;  // home exactly at a lock-up
  g.assembly_sign = det > 0.0 ? 1 : -1;
  // Sweep the edges of the joint box (0.5 mm steps, warm-started) for the range of
  // (θ1, θ2) on this branch; the box maps one-to-one onto a region whose boundary is the
  // image of the box's boundary, so the extremes lie there.  A step that fails to
  // converge or crosses the fold means the robot cannot use its whole screw range.
  const S corners[5][2] = {{g.L1_min, g.L2_min}, {g.L1_max, g.L2_min}, {g.L1_max, g.L2_max},
                           {g.L1_min, g.L2_max}, {g.L1_min, g.L2_min}};
  NaturalCoordsTpl<S> x = g.home;
  ModellingCoordsTpl<S> m = modelling_from_natural(g, x, S(0));
  g.theta1_lo = g.theta1_hi = m.theta1;
  g.theta2_lo = g.theta2_hi = m.theta2;
  FkOptions o;
  o.max_iterations = 20;
  for (int edge = 0; edge < 4; ++edge) {
    const S a1 = corners[edge][0], a2 = corners[edge][1];
    const S b1 = corners[edge + 1][0], b2 = corners[edge + 1][1];
    const double len = std::abs(value_of(b1 - a1)) + std::abs(value_of(b2 - a2));
    const int steps = 1 + static_cast<int>(std::ceil(len / 5e-4));
    if (steps > 10000) return false;
    for (int k = 1; k <= steps; ++k) {
      const S s = S(static_cast<double>(k) / steps);
      if (!solve_natural(g, a1 + s * (b1 - a1), a2 + s * (b2 - a2), x, o).converged())
        return false;
      if (value_of(actuation_determinant(g, x)) * g.assembly_sign <= 0.0) return false;
      m = modelling_from_natural(g, x, S(0));
      if (value_of(m.theta1) < value_of(g.theta1_lo)) g.theta1_lo = m.theta1;
      if (value_of(m.theta1) > value_of(g.theta1_hi)) g.theta1_hi = m.theta1;
      if (value_of(m.theta2) < value_of(g.theta2_lo)) g.theta2_lo = m.theta2;
      if (value_of(m.theta2) > value_of(g.theta2_hi)) g.theta2_hi = m.theta2;
    }
  }
  return true;
}

}  // namespace hexplorer
