#pragma once
/// \file transfer_trajectory.hpp
/// Position target of a transfer foot (thesis §5.2.2), in its leg frame {L_i} [m], as a
/// function of the transfer phase φ_T ∈ [0, 1] (0 at lift-off, 1 at touch-down; phase.hpp,
/// eq. 3.23 corrected).  Three stages, as in §5.2.2:
///
///   1. φ_T ≤ lift_end (0.3):        x, z held at lift-off; y rises to y_clear;
///   2. lift_end < φ_T ≤ lower_start: y held at y_clear; (x, z) moves in a straight line
///                                    from the lift-off point to the foothold (§3.1.6);
///   3. φ_T > lower_start (0.7):      x, z held at the foothold; y lowers to y_support.
///
/// Each stage follows the cubic smoothstep h(u) = 3u² − 2u³ of its own normalized phase u,
/// with h(0) = 0, h(1) = 1 and h'(0) = h'(1) = 0, so the target is C1 in φ_T: it never
/// jumps, and its rate is zero at every stage boundary, in particular at lift-off and
/// touch-down (the foot leaves and meets the ground with no velocity relative to the leg).
/// Peak rate in a stage: 1.5 × (its displacement)/(its phase length) per unit φ_T.
///
/// Heights.  Stage 1 starts from the lift-off height p_liftoff.y (not from y_support) so
/// that φ_T = 0 is exactly the lift-off point even when the support height drifted (heave,
/// height loop); in steady walking p_liftoff.y = y_support and the two agree.  Stage 3 ends
/// at y_support.  The maximum height is y_clear provided y_clear ≥ both (y up).
///
/// The caller re-selects the foothold every tick; in stage 2 a change δf of the foothold
/// moves the target by h(u) δf (no jump at u = 0).  Stage 2's straight line stays in a
/// convex region containing both ends (the linearized workspace at y_clear, if it contains
/// them; the annular sector itself is not convex).
///
/// Precondition 0 < lift_end < lower_start < 1 (`is_valid_plan`); otherwise a stage of zero
/// length is skipped (its end value is used, its rate is 0), which makes the target jump.
/// Real-time safe: no allocation, no exceptions, no loops.
#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

/// Stage boundaries of the transfer, fractions of the transfer phase φ_T (§5.2.2).
template <typename S>
struct TransferPlanTpl {
  S lift_end = S(0.3);     ///< end of stage 1 (lift)
  S lower_start = S(0.7);  ///< start of stage 3 (lower)
};
using TransferPlan = TransferPlanTpl<double>;

/// True when 0 < lift_end < lower_start < 1.
template <typename S>
bool is_valid_plan(const TransferPlanTpl<S>& plan) {
  const double l1 = value_of(plan.lift_end), l2 = value_of(plan.lower_start);
  return l1 > 0.0 && l1 < l2 && l2 < 1.0;
}

namespace transfer_detail {
/// h(u) = 3u² − 2u³ on [0, 1].
template <typename S>
S smoothstep(const S& u) {
  return u * u * (S(3) - S(2) * u);
}
/// h'(u) = 6u(1 − u).
template <typename S>
S smoothstep_rate(const S& u) {
  return S(6) * u * (S(1) - u);
}
template <typename S>
S clamp(const S& x, const S& lo, const S& hi) {
  if (value_of(x) < value_of(lo)) return lo;
  if (value_of(x) > value_of(hi)) return hi;
  return x;
}

/// Which stage φ_T is in, its normalized phase u ∈ [0, 1] and du/dφ_T (0 for a stage of
/// zero length).
template <typename S>
struct Stage {
  int index;
  S u;
  S du;
};
template <typename S>
Stage<S> stage_of(const TransferPlanTpl<S>& plan, const S& phi_T) {
  const S phi = clamp(phi_T, S(0), S(1));
  const S l1 = clamp(plan.lift_end, S(0), S(1));
  const S l2 = clamp(plan.lower_start, l1, S(1));
  auto make = [&](int index, const S& start, const S& end) -> Stage<S> {
    const S len = end - start;
    if (!(value_of(len) > 0.0)) return Stage<S>{index, S(1), S(0)};
    return Stage<S>{index, S((phi - start) / len), S(S(1) / len)};
  };
  if (value_of(phi) <= value_of(l1)) return make(1, S(0), l1);
  if (value_of(phi) <= value_of(l2)) return make(2, l1, l2);
  return make(3, l2, S(1));
}
}  // namespace transfer_detail

/// Target foot position [m] in {L_i} at transfer phase φ_T (clamped to [0, 1]).
/// p_liftoff: the foot at lift-off [m]; foothold_xz: (x, z) of the foothold [m];
/// y_support: the touch-down height [m]; y_clear: the height of the swing [m].
template <typename S>
Vec3<S> transfer_target(const TransferPlanTpl<S>& plan, S phi_T, const Vec3<S>& p_liftoff,
                        const Vec2<S>& foothold_xz, S y_support, S y_clear) {
  using namespace transfer_detail;
  const Stage<S> st = stage_of(plan, phi_T);
  const S h = smoothstep(st.u);
  switch (st.index) {
    case 1:  // lift: x, z at lift-off
      return Vec3<S>(p_liftoff(0), p_liftoff(1) + (y_clear - p_liftoff(1)) * h, p_liftoff(2));
    case 2:  // relocate at y_clear
      return Vec3<S>(p_liftoff(0) + (foothold_xz(0) - p_liftoff(0)) * h, y_clear,
                     p_liftoff(2) + (foothold_xz(1) - p_liftoff(2)) * h);
    default:  // lower: x, z at the foothold
      return Vec3<S>(foothold_xz(0), y_clear + (y_support - y_clear) * h, foothold_xz(1));
  }
}

/// d transfer_target / d φ_T [m per unit phase]; multiply by dφ_T/dt [1/s] for a velocity.
template <typename S>
Vec3<S> transfer_target_rate(const TransferPlanTpl<S>& plan, S phi_T, const Vec3<S>& p_liftoff,
                             const Vec2<S>& foothold_xz, S y_support, S y_clear) {
  using namespace transfer_detail;
  const Stage<S> st = stage_of(plan, phi_T);
  const S dh = smoothstep_rate(st.u) * st.du;
  switch (st.index) {
    case 1:
      return Vec3<S>(S(0), (y_clear - p_liftoff(1)) * dh, S(0));
    case 2:
      return Vec3<S>((foothold_xz(0) - p_liftoff(0)) * dh, S(0),
                     (foothold_xz(1) - p_liftoff(2)) * dh);
    default:
      return Vec3<S>(S(0), (y_support - y_clear) * dh, S(0));
  }
}

}  // namespace hexplorer::gait
