#pragma once
/// \file jacobian.hpp
/// The leg Jacobian of eq. 4.20, joint velocities from foot velocities and back, and
/// lock-up detection (thesis §4.1.3).  Real-time safe: closed-form 2×2 algebra, no
/// allocation, no loops.
///
/// As in the thesis, the Jacobian goes through the modelling variables: the coupler and
/// foot strut are one rigid body whose midpoint m turns on a circle of radius R1 about
/// the pivot, so in the leg plane
///   N = ∂(v, w)_foot/∂(θ1, θ2)   (columns R1 (−sin θ1, cos θ1) and R2 (cos θ2, sin θ2)),
///   M = ∂(L1, L2)/∂(θ1, θ2)      (from c, e = m ∓ (R5/2)(cos θ2, sin θ2), eqs. 4.18–4.19),
/// and ∂(v, w)/∂(L1, L2) = N M⁻¹.  cos/sin of θ1, θ2 come straight from the natural
/// coordinates ((m − pivot)/R1 and (e − c)/R5), so no trigonometry is evaluated.
///
/// Lock-up: M singular is an actuation singularity (the screws cannot hold the leg: the
/// thesis's "lock-up condition" where eq. 4.20's matrix cannot be inverted the other way
/// round); N singular is the workspace boundary where thigh and shank align (the foot
/// cannot move radially); v = 0 puts the foot on the hip axis.
#include <Eigen/Core>

#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer {

enum class JacobianStatus {
  kOk,
  kIllConditioned,  ///< condition number above the threshold: close to a lock-up
  kSingular,        ///< not invertible (or the kinematic state is invalid)
};

/// Threshold on the condition number of M, N above which the leg is "ill-conditioned".
inline constexpr double kLockupCondition = 1e3;

template <typename S>
struct LegJacobianTpl {
  Eigen::Matrix<S, 3, 3> J = Eigen::Matrix<S, 3, 3>::Zero();  ///< ∂p_LegFoot/∂(L1, L2, θ3), eq. 4.20
  Eigen::Matrix<S, 2, 2> M = Eigen::Matrix<S, 2, 2>::Zero();  ///< ∂(L1, L2)/∂(θ1, θ2)
  Eigen::Matrix<S, 2, 2> N = Eigen::Matrix<S, 2, 2>::Zero();  ///< ∂(v, w)_foot/∂(θ1, θ2)
  S radial{};                  ///< v: foot distance from the hip axis [m]
  double condition = 0.0;      ///< max(cond M, cond N) (2-norm)
  JacobianStatus status = JacobianStatus::kSingular;
};
using LegJacobian = LegJacobianTpl<double>;

namespace detail {
/// 2-norm condition number of a 2×2 matrix, closed form; +inf when singular.
template <typename S>
double condition_2x2(const Eigen::Matrix<S, 2, 2>& A) {
  const double a = value_of(A(0, 0)), b = value_of(A(0, 1)), c = value_of(A(1, 0)),
               d = value_of(A(1, 1));
  const double fro2 = a * a + b * b + c * c + d * d;
  const double det = a * d - b * c;
  const double det_abs = det < 0 ? -det : det;
  if (!(det_abs > 0.0)) return 1e300;
  // σ1² + σ2² = ‖A‖_F², σ1 σ2 = |det|  ⇒  κ + 1/κ = ‖A‖_F² / |det|
  const double k = fro2 / det_abs;
  const double disc = k * k - 4.0;
  return 0.5 * (k + std::sqrt(disc > 0 ? disc : 0.0));
}

template <typename S>
Eigen::Matrix<S, 2, 2> inverse_2x2(const Eigen::Matrix<S, 2, 2>& A) {
  const S inv_det = S(1) / (A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0));
  Eigen::Matrix<S, 2, 2> I;
  I << A(1, 1) * inv_det, -A(0, 1) * inv_det, -A(1, 0) * inv_det, A(0, 0) * inv_det;
  return I;
}
}  // namespace detail

/// The Jacobian at the last forward-kinematics solution in `state` (which must be valid).
template <typename S>
LegJacobianTpl<S> leg_jacobian(const LegGeometryTpl<S>& g,
                               const LegKinematicStateTpl<S>& state) {
  LegJacobianTpl<S> out;
  if (!state.valid) return out;
  const NaturalCoordsTpl<S>& x = state.natural;
  const S c1 = (S(0.5) * (x.vc + x.ve) - g.R7) / g.R1;
  const S s1 = (S(0.5) * (x.wc + x.we) - g.R6) / g.R1;
  const S c2 = (x.ve - x.vc) / g.R5;
  const S s2 = (x.we - x.wc) / g.R5;
  // ∂m/∂θ1 = R1 (−s1, c1); ∂(e − m)/∂θ2 = (R5/2)(−s2, c2) = −∂(c − m)/∂θ2
  const S mv1 = -g.R1 * s1, mw1 = g.R1 * c1;
  const S hv2 = S(-0.5) * g.R5 * s2, hw2 = S(0.5) * g.R5 * c2;
  const S pv = x.vc - g.R3, pw = x.wc, qv = x.ve - g.R4, qw = x.we;
  using std::sqrt;
  const S L1 = sqrt(pv * pv + pw * pw), L2 = sqrt(qv * qv + qw * qw);
  out.M << (pv * mv1 + pw * mw1) / L1, -(pv * hv2 + pw * hw2) / L1,  //
      (qv * mv1 + qw * mw1) / L2, (qv * hv2 + qw * hw2) / L2;
  out.N << mv1, g.R2 * c2,  //
      mw1, g.R2 * s2;
  const Vec2<S> vw = planar_foot_from_natural(g, x);
  out.radial = vw(0);
  const double condM = detail::condition_2x2(out.M), condN = detail::condition_2x2(out.N);
  out.condition = condM > condN ? condM : condN;
  if (!(out.condition < 1e12)) {
    out.status = JacobianStatus::kSingular;
    return out;
  }
  const Eigen::Matrix<S, 2, 2> Jp = out.N * detail::inverse_2x2(out.M);  // ∂(v,w)/∂(L1,L2)
  const S c3 = state.cos_theta3, s3 = state.sin_theta3, v = vw(0);
  out.J << c3 * Jp(0, 0), c3 * Jp(0, 1), -v * s3,  //
      Jp(1, 0), Jp(1, 1), S(0),                    //
      -s3 * Jp(0, 0), -s3 * Jp(0, 1), -v * c3;
  const double vabs = value_of(v) < 0 ? -value_of(v) : value_of(v);
  if (vabs < 1e-9) {
    out.status = JacobianStatus::kSingular;
  } else {
    out.status =
        out.condition > kLockupCondition ? JacobianStatus::kIllConditioned : JacobianStatus::kOk;
  }
  return out;
}

/// Joint velocities {L̇1, L̇2, θ̇3} for a foot velocity v_LegFoot expressed in {L} (the
/// inverse of eq. 4.20, through the modelling variables as in §4.1.3).  Returns the
/// Jacobian's status; on kSingular `qdot` is zero (the leg should stop, not fly off).
template <typename S>
JacobianStatus joint_velocities(const LegGeometryTpl<S>& g,
                                const LegKinematicStateTpl<S>& state,
                                const Vec3<S>& v_LegFoot, Vec3<S>& qdot) {
  qdot.setZero();
  if (!state.valid) return JacobianStatus::kSingular;
  const NaturalCoordsTpl<S>& x = state.natural;
  const S c1 = (S(0.5) * (x.vc + x.ve) - g.R7) / g.R1;
  const S s1 = (S(0.5) * (x.wc + x.we) - g.R6) / g.R1;
  const S c2 = (x.ve - x.vc) / g.R5;
  const S s2 = (x.we - x.wc) / g.R5;
  const S c3 = state.cos_theta3, s3 = state.sin_theta3;
  const Vec2<S> vw = planar_foot_from_natural(g, x);
  const S v = vw(0);
  const double vabs = value_of(v) < 0 ? -value_of(v) : value_of(v);
  if (vabs < 1e-9) return JacobianStatus::kSingular;
  // Split the foot velocity into the leg plane (radial v̇, vertical ẇ) and the hip rate.
  const S vdot = c3 * v_LegFoot(0) - s3 * v_LegFoot(2);
  const S wdot = v_LegFoot(1);
  const S t3dot = -(s3 * v_LegFoot(0) + c3 * v_LegFoot(2)) / v;
  // θ̇ = N⁻¹ (v̇, ẇ)
  const S n00 = -g.R1 * s1, n01 = g.R2 * c2, n10 = g.R1 * c1, n11 = g.R2 * s2;
  const S detN = n00 * n11 - n01 * n10;
  const double detN_abs = value_of(detN) < 0 ? -value_of(detN) : value_of(detN);
  if (!(detN_abs > 1e-12 * value_of(g.R1 * g.R2))) return JacobianStatus::kSingular;
  const S t1dot = (n11 * vdot - n01 * wdot) / detN;
  const S t2dot = (-n10 * vdot + n00 * wdot) / detN;
  // L̇ = M θ̇
  const S mv1 = -g.R1 * s1, mw1 = g.R1 * c1;
  const S hv2 = S(-0.5) * g.R5 * s2, hw2 = S(0.5) * g.R5 * c2;
  const S pv = x.vc - g.R3, pw = x.wc, qv = x.ve - g.R4, qw = x.we;
  using std::sqrt;
  const S L1 = sqrt(pv * pv + pw * pw), L2 = sqrt(qv * qv + qw * qw);
  qdot(0) = ((pv * mv1 + pw * mw1) * t1dot - (pv * hv2 + pw * hw2) * t2dot) / L1;
  qdot(1) = ((qv * mv1 + qw * mw1) * t1dot + (qv * hv2 + qw * hw2) * t2dot) / L2;
  qdot(2) = t3dot;
  return JacobianStatus::kOk;
}

/// Foot velocity in {L} from joint velocities (eq. 4.20 forward).
template <typename S>
JacobianStatus foot_velocity(const LegGeometryTpl<S>& g, const LegKinematicStateTpl<S>& state,
                             const Vec3<S>& qdot, Vec3<S>& v_LegFoot) {
  v_LegFoot.setZero();
  const LegJacobianTpl<S> jac = leg_jacobian(g, state);
  if (jac.status == JacobianStatus::kSingular) return jac.status;
  v_LegFoot = jac.J * qdot;
  return jac.status;
}

}  // namespace hexplorer
