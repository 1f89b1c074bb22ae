#pragma once
/// \file inverse_kinematics.hpp
/// Closed-form inverse kinematics of a leg, eqs. 4.15–4.19 (thesis §4.1.2).
/// Real-time safe: no allocation, no exceptions, no loops; never returns a NaN.
///
/// With r = √(x² + z²) − R7 and h = y − R6 the pivot-to-foot distance is d = √(r² + h²);
/// the thigh (R1) and shank (R2) close a triangle on d.  Eqs. 4.15–4.16 pick the branch
/// θ1 = γ + A, θ2 − π/2 = γ − B with γ = atan2(h, r), i.e. the coupler midpoint above the
/// pivot–foot line: the branch the robot is assembled in (eqs. 4.15–4.19 are right as
/// printed and encode this branch).  γ uses atan2, so a foot with r ≤ 0 (directly under
/// the body rings, the case the thesis adds) needs no special case.  Eq. 4.17 needs atan2
/// as well (erratum): θ3 = −atan2(z, x).  A foot on the hip axis (x = z = 0) has no
/// defined θ3; the caller's hint is kept.
#include "hexplorer/kinematics/coordinates.hpp"

namespace hexplorer {

enum class IkStatus {
  kOk,              ///< a solution within the joint limits
  kUnreachable,     ///< no assembly reaches the point (triangle inequality fails)
  kOutsideLimits,   ///< reachable by the mechanism, but a joint would leave its range
  kInvalidInput,    ///< non-finite target
};

/// Slack on the joint-limit test [m or rad]: points computed on the workspace boundary
/// land on a limit only to rounding.
inline constexpr double kJointLimitSlack = 1e-9;

template <typename S>
bool within_limits(const LegGeometryTpl<S>& g, const JointCoordsTpl<S>& q,
                   double slack = kJointLimitSlack) {
  const double L1 = value_of(q.L1), L2 = value_of(q.L2), t3 = value_of(q.theta3);
  return L1 >= value_of(g.L1_min) - slack && L1 <= value_of(g.L1_max) + slack &&
         L2 >= value_of(g.L2_min) - slack && L2 <= value_of(g.L2_max) + slack &&
         t3 >= value_of(g.theta3_min) - slack && t3 <= value_of(g.theta3_max) + slack;
}

/// Modelling coordinates of the foot at p_LegFoot (eqs. 4.15–4.17).
/// Returns kOk or kUnreachable (or kInvalidInput); `q` is written only on kOk.
/// Besides the triangle inequality, a point is unreachable when the mechanism would have
/// to be in the other assembly branch (the thesis does not consider this: with lead
/// screws of fixed lengths the RPR closure has up to six assemblies, and the foot
/// positions of the others are not the robot's).
template <typename S>
IkStatus modelling_from_cartesian(const LegGeometryTpl<S>& g, const Vec3<S>& p_LegFoot,
                                  ModellingCoordsTpl<S>& q, S theta3_hint = S(0)) {
  using std::acos;
  using std::atan2;
  using std::sqrt;
  const S x = p_LegFoot(0), y = p_LegFoot(1), z = p_LegFoot(2);
  if (!detail::finite_value(x) || !detail::finite_value(y) || !detail::finite_value(z))
    return IkStatus::kInvalidInput;
  const S rad2 = x * x + z * z;
  S rad{}, theta3{};
  if (value_of(rad2) < 1e-24) {  // on the hip axis: θ3 undefined, keep the hint
    rad = S(0);
    theta3 = theta3_hint;
  } else {
    rad = sqrt(rad2);
    theta3 = -atan2(z, x);  // eq. 4.17 with atan2
  }
  const S r = rad - g.R7;
  const S h = y - g.R6;
  const S d2 = r * r + h * h;
  if (!(value_of(d2) > 1e-24)) return IkStatus::kUnreachable;
  const S d = sqrt(d2);
  const S cosA = (g.R1 * g.R1 - g.R2 * g.R2 + d2) / (S(2) * g.R1 * d);
  const S cosB = (g.R2 * g.R2 - g.R1 * g.R1 + d2) / (S(2) * g.R2 * d);
  if (!(value_of(cosA) >= -1.0 && value_of(cosA) <= 1.0 && value_of(cosB) >= -1.0 &&
        value_of(cosB) <= 1.0))
    return IkStatus::kUnreachable;
  const S gamma = atan2(h, r);  // = −atan2(R6 − y, r) of eqs. 4.15–4.16
  ModellingCoordsTpl<S> m;
  m.theta1 = acos(cosA) + gamma;                      // (4.15)
  m.theta2 = S(0.5 * kPi<double>) - acos(cosB) + gamma;    // (4.16)
  m.theta3 = theta3;                                  // (4.17)
  // Screw lengths in range do not make a pose the robot's: another assembly of the
  // closure (beyond the lock-up fold, or with the coupler turned) can have them too.
  // Reject poses outside the branch's (θ1, θ2) range or with the wrong sign of
  // det ∂L/∂θ (see LegGeometryTpl::assembly_sign).
  if (g.assembly_sign != 0) {
    const double t1 = value_of(m.theta1), t2 = value_of(m.theta2);
    constexpr double slack = 1e-9;
    if (t1 < value_of(g.theta1_lo) - slack || t1 > value_of(g.theta1_hi) + slack ||
        t2 < value_of(g.theta2_lo) - slack || t2 > value_of(g.theta2_hi) + slack)
      return IkStatus::kUnreachable;
    const double det = value_of(actuation_determinant(g, natural_from_modelling(g, m)));
    if (det * g.assembly_sign <= 0.0) return IkStatus::kUnreachable;
  }
  q = m;
  return IkStatus::kOk;
}

/// Inverse kinematics: foot in the leg frame → joint coordinates (eqs. 4.15–4.19).
/// `q` is written whenever the mechanism can reach the point (kOk or kOutsideLimits), so a
/// caller can see how far outside the limits it is; never on kUnreachable/kInvalidInput.
template <typename S>
IkStatus inverse_kinematics(const LegGeometryTpl<S>& g, const Vec3<S>& p_LegFoot,
                            JointCoordsTpl<S>& q, S theta3_hint = S(0)) {
  ModellingCoordsTpl<S> m;
  const IkStatus s = modelling_from_cartesian(g, p_LegFoot, m, theta3_hint);
  if (s != IkStatus::kOk) return s;
  q = joint_from_modelling(g, m);  // (4.18–4.19)
  return within_limits(g, q) ? IkStatus::kOk : IkStatus::kOutsideLimits;
}

}  // namespace hexplorer
