#pragma once
/// \file transfer_trajectory.hpp
/// Position target of a transfer foot, in its leg frame {L_i} [m], as a function of the
/// trajectory's phase s ∈ [0, 1] (0 on the lift-off point, 1 on the foothold; leg_gait.hpp
/// maps the transfer phase φ_T onto it).  Two shapes (TransferShape; docs/gait.md,
/// "Transfers", derives both and compares them):
///
/// kStages, the thesis's three stages (§5.2.2), each a cubic smoothstep h(u) = 3u² − 2u³ of
/// its own normalized phase:
///   1. s ≤ lift_end (0.3):        x, z held at lift-off; y rises to y_clear;
///   2. lift_end < s ≤ lower_start: y held at y_clear; (x, z) moves in a straight line
///                                  from the lift-off point to the foothold (§3.1.6);
///   3. s > lower_start (0.7):      x, z held at the foothold; y lowers to y_support.
/// Peak rate in a stage: 1.5 × (its displacement)/(its phase length), so the move's 40 % of
/// the trajectory drives the foot at ≈ 4 U_max (U_max sets the transfer's duration, eq. 3.12).
///
/// kOverlapped, one curve whose lift and move overlap, for real drives:
///   vertical:   y(s) = y_0 + (y_clear − y_0) P(s/s_a)                        s ≤ s_a (apex, ½)
///               y(s) = y_clear + (y_support − y_clear) P((s − s_a)/(1 − s_a))  s > s_a
///   horizontal: (x, z)(s) = p_0 + (f − p_0) P((s − s_0)/(s_1 − s_0))  (held outside [s_0, s_1])
///
/// with y_0, p_0 the lift-off point, f the foothold, and P(u) the unit move whose velocity is
/// a trapezoid with quarter-sine ramps of fraction r at both ends (TransferPlan::ramp):
///
///   P'(u) = V w(u),  V = 1/(1 − 2r (1 − 2/π)),  w = sin(π u/(2r)) on [0, r], 1 on [r, 1 − r],
///                                                 sin(π (1 − u)/(2r)) on [1 − r, 1];
///   P(u)  = V (2r/π) (1 − cos(π u/(2r)))          on [0, r],
///           V (u − r + 2r/π)                      on [r, 1 − r],
///           1 − P(1 − u)                          on [1 − r, 1].
///
/// P(0) = 0, P(1) = 1, P'(0) = P'(1) = 0: the target and its rate are continuous in s, the
/// rate zero at both ends (the foot leaves and meets the ground at rest), and P'' is
/// continuous inside (0, 1) — at the apex too, where the rise's deceleration meets the
/// fall's acceleration.  P'' is not zero at the ends: the foot starts off the ground with an
/// acceleration (a jerk-limited, raised-cosine ramp starts it as t³ and keeps the kinematic
/// foot within its 10 µm contact band for 2–3 control ticks, dragged: docs/gait.md).  Peak
/// rate of each axis: V (1.28 for r = 0.3) times its mean.
///
/// Clearance.  The horizontal move starts after the lift (s_0 > 0) and ends before the
/// landing (s_1 < 1), so the foot moves horizontally only off the ground.  With the default
/// plan (apex ½, move over [0.15, 0.95], r = 0.3) the move starts with the target a quarter
/// of the step height (y_clear − y_support) up — on the physics the foot spring and the
/// drives' lag keep the foot on the ground until then (docs/gait.md) — and the foot is at
/// least 0.61 of the step height above the support height over the middle half of the
/// stroke (horizontal progress ¼ … ¾), 0.35 of it over the middle 80 %; within a fifth of
/// the step height of the ground it has under 3.5 % of its stroke left to go
/// (tests/gait/test_transfer_trajectory.cpp).
///
/// Heights.  The rise starts from the lift-off height p_liftoff.y (not from y_support) so
/// that s = 0 is exactly the lift-off point even when the support height drifted (heave,
/// height loop); in steady walking p_liftoff.y = y_support and the two agree.  The fall ends
/// at y_support.  The maximum height is y_clear provided y_clear ≥ both (y up).
///
/// The caller re-selects the foothold every tick; a change δf of the foothold moves the
/// target by P(·) δf (no jump before the move starts).  The horizontal path is the straight
/// line from the lift-off point to the foothold (§3.1.6), inside a convex region containing
/// both ends (the linearized workspace, if it contains them).
///
/// Both shapes are C1 in s (the rate continuous) with zero rate at both ends: the foot
/// leaves and meets the ground at rest.
///
/// Precondition `is_valid_plan`; otherwise the plan's numbers are clamped into range (a
/// stage or move of no length is a step, its rate 0).  Real-time safe: no allocation, no
/// exceptions, no loops.
#include <cmath>
#include <cstdint>

#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

/// Which curve a transfer foot follows (see the file comment).
enum class TransferShape : std::uint8_t {
  kStages,      ///< the thesis's lift, move, lower (§5.2.2)
  kOverlapped,  ///< lift and move overlapping, trapezoidal speeds
};

/// The transfer's shape and timing, fractions of the trajectory's phase s (docs/gait.md,
/// "Transfers").  The default is the thesis's.
template <typename S>
struct TransferPlanTpl {
  TransferShape shape = TransferShape::kStages;
  S lift_end = S(0.3);     ///< kStages: end of stage 1 (lift)
  S lower_start = S(0.7);  ///< kStages: start of stage 3 (lower)
  S apex = S(0.5);        ///< kOverlapped: the vertical rises over [0, apex] and falls over [apex, 1]
  S move_start = S(0.15); ///< kOverlapped: the horizontal move runs over [move_start, move_end]
  S move_end = S(0.95);
  S ramp = S(0.3);        ///< kOverlapped: each profile's quarter-sine ramps, a fraction of its length
};
using TransferPlan = TransferPlanTpl<double>;

/// The overlapped plan with its defaults (the physics backend's, docs/gait.md).
template <typename S>
TransferPlanTpl<S> overlapped_plan() {
  TransferPlanTpl<S> p;
  p.shape = TransferShape::kOverlapped;
  return p;
}

/// kStages: 0 < lift_end < lower_start < 1.  kOverlapped: 0 < apex < 1, 0 < move_start <
/// move_end < 1 and 0 < ramp ≤ ½.
template <typename S>
bool is_valid_plan(const TransferPlanTpl<S>& plan) {
  if (plan.shape == TransferShape::kStages) {
    const double l1 = value_of(plan.lift_end), l2 = value_of(plan.lower_start);
    return l1 > 0.0 && l1 < l2 && l2 < 1.0;
  }
  const double a = value_of(plan.apex), s0 = value_of(plan.move_start), s1 = value_of(plan.move_end),
               r = value_of(plan.ramp);
  return plan.shape == TransferShape::kOverlapped && a > 0.0 && a < 1.0 && s0 > 0.0 && s0 < s1 && s1 < 1.0 &&
         r > 0.0 && r <= 0.5;
}

namespace transfer_detail {
template <typename S>
S clamp(const S& x, const S& lo, const S& hi) {
  if (value_of(x) < value_of(lo)) return lo;
  if (value_of(x) > value_of(hi)) return hi;
  return x;
}

/// The unit move P(u) and its rate P'(u) on u ∈ [0, 1] (clamped), ramp fraction r.
template <typename S>
struct UnitMove {
  S p;
  S rate;
};
template <typename S>
UnitMove<S> unit_move(const S& u_in, const S& r_in) {
  using std::cos;
  using std::sin;
  const S pi = S(3.14159265358979323846);
  const S u = clamp(u_in, S(0), S(1));
  const S r = clamp(r_in, S(1e-6), S(0.5));
  const S ramp_area = S(2) * r / pi;  // ∫ sin(π w/(2r)) dw over [0, r]
  const S V = S(1) / (S(1) - S(2) * r + S(2) * ramp_area);
  const bool tail = value_of(u) > 0.5;
  const S w = tail ? S(S(1) - u) : u;  // distance from the nearer end
  S p, rate;
  if (value_of(w) < value_of(r)) {
    const S arg = pi * w / (S(2) * r);
    p = V * ramp_area * (S(1) - cos(arg));
    rate = V * sin(arg);
  } else {
    p = V * (w - r + ramp_area);
    rate = V;
  }
  if (tail) p = S(1) - p;
  return UnitMove<S>{p, rate};
}

/// The unit move over the span [start, end] of s: P((s − start)/(end − start)) and its
/// derivative in s (0 outside the span; a span of no length is a step at `start`).
template <typename S>
UnitMove<S> span_move(const S& s, const S& start, const S& end, const S& r) {
  const S len = end - start;
  if (!(value_of(len) > 0.0)) return UnitMove<S>{S(value_of(s) < value_of(start) ? 0 : 1), S(0)};
  const UnitMove<S> m = unit_move(S((s - start) / len), r);
  const bool inside = value_of(s) > value_of(start) && value_of(s) < value_of(end);
  return UnitMove<S>{m.p, inside ? S(m.rate / len) : S(0)};
}

/// Height and horizontal fraction of the trajectory at s, with their derivatives in s.
template <typename S>
struct Profiles {
  bool rising;   ///< s before the apex
  UnitMove<S> v; ///< the rise's (rising) or the fall's fraction
  UnitMove<S> h; ///< the horizontal move's fraction
};
template <typename S>
Profiles<S> profiles_at(const TransferPlanTpl<S>& plan, const S& s_in) {
  const S s = clamp(s_in, S(0), S(1));
  const S apex = clamp(plan.apex, S(0), S(1));
  const S s0 = clamp(plan.move_start, S(0), S(1));
  const S s1 = clamp(plan.move_end, s0, S(1));
  Profiles<S> out;
  out.rising = value_of(s) <= value_of(apex);
  out.v = out.rising ? span_move(s, S(0), apex, plan.ramp) : span_move(s, apex, S(1), plan.ramp);
  out.h = span_move(s, s0, s1, plan.ramp);
  return out;
}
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
/// kStages: which stage s is in, its normalized phase u ∈ [0, 1] and du/dφ_T (0 for a stage of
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

/// Target foot position [m] in {L_i} at trajectory phase s (clamped to [0, 1]).
/// p_liftoff: the foot at lift-off [m]; foothold_xz: (x, z) of the foothold [m];
/// y_support: the touch-down height [m]; y_clear: the height of the apex [m].
/// (Each coordinate is (1 − P) a + P b, exact at both ends: the lift-off point at s = 0, the
/// apex at s_a, the foothold at the support height at s = 1.)
template <typename S>
Vec3<S> transfer_target(const TransferPlanTpl<S>& plan, S s, const Vec3<S>& p_liftoff,
                        const Vec2<S>& foothold_xz, S y_support, S y_clear) {
  using namespace transfer_detail;
  if (plan.shape == TransferShape::kStages) {
    const Stage<S> st = stage_of(plan, s);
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
  const transfer_detail::Profiles<S> pr = transfer_detail::profiles_at(plan, s);
  auto lerp = [](const S& a, const S& b, const S& t) { return S((S(1) - t) * a + t * b); };
  const S y = pr.rising ? lerp(p_liftoff(1), y_clear, pr.v.p) : lerp(y_clear, y_support, pr.v.p);
  return Vec3<S>(lerp(p_liftoff(0), foothold_xz(0), pr.h.p), y, lerp(p_liftoff(2), foothold_xz(1), pr.h.p));
}

/// d transfer_target / d s [m per unit phase]; multiply by ds/dt [1/s] for a velocity.
template <typename S>
Vec3<S> transfer_target_rate(const TransferPlanTpl<S>& plan, S s, const Vec3<S>& p_liftoff,
                             const Vec2<S>& foothold_xz, S y_support, S y_clear) {
  using namespace transfer_detail;
  if (plan.shape == TransferShape::kStages) {
    const Stage<S> st = stage_of(plan, s);
    const S dh = smoothstep_rate(st.u) * st.du;
    switch (st.index) {
      case 1:
        return Vec3<S>(S(0), (y_clear - p_liftoff(1)) * dh, S(0));
      case 2:
        return Vec3<S>((foothold_xz(0) - p_liftoff(0)) * dh, S(0), (foothold_xz(1) - p_liftoff(2)) * dh);
      default:
        return Vec3<S>(S(0), (y_support - y_clear) * dh, S(0));
    }
  }
  const transfer_detail::Profiles<S> pr = transfer_detail::profiles_at(plan, s);
  const S vy = pr.rising ? S((y_clear - p_liftoff(1)) * pr.v.rate) : S((y_support - y_clear) * pr.v.rate);
  return Vec3<S>((foothold_xz(0) - p_liftoff(0)) * pr.h.rate, vy, (foothold_xz(1) - p_liftoff(2)) * pr.h.rate);
}

}  // namespace hexplorer::gait
