#pragma once
/// \file coordinates.hpp
/// The four coordinate sets of a leg (thesis §4.1, Fig. 4.5) and the closed-form maps
/// between them.  Real-time safe: no allocation, no exceptions, no loops.
///
///   joint      {L1, L2, θ3}              lead-screw lengths and hip angle     (4.2)
///   natural    {v_c, v_e, w_c, w_e}      coupler ends in the leg plane        (4.4)
///   modelling  {θ1, θ2, θ3}              serial-equivalent link angles        (4.3)
///   Cartesian  p_LegFoot = {x, y, z}     foot in the leg frame {L}            (4.1)
///
/// Thesis errata handled here: eqs. 4.10 and 4.11 need atan2, not tan⁻¹ of a ratio
/// (the ratio loses the quadrant once a link passes the vertical).
#include <Eigen/Core>

#include "hexplorer/kinematics/leg_geometry.hpp"

namespace hexplorer {

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

template <typename S>
struct JointCoordsTpl {
  S L1{}, L2{}, theta3{};  ///< [m], [m], [rad]
};

template <typename S>
struct ModellingCoordsTpl {
  S theta1{}, theta2{}, theta3{};  ///< [rad]
};

using JointCoords = JointCoordsTpl<double>;
using ModellingCoords = ModellingCoordsTpl<double>;
using NaturalCoords = NaturalCoordsTpl<double>;

/// Coupler midpoint m = (c + e)/2 in the leg plane (v, w) [m].
template <typename S>
Vec2<S> coupler_midpoint(const NaturalCoordsTpl<S>& n) {
  return Vec2<S>(S(0.5) * (n.vc + n.ve), S(0.5) * (n.wc + n.we));
}

/// In-plane foot position (v, w) [m] from natural coordinates: the foot sits R2 below the
/// coupler midpoint, perpendicular to the coupler: (v, w) = m + R2 (sin θ2, −cos θ2) with
/// (cos θ2, sin θ2) = (e − c)/R5.  Exact on the constraint manifold |e − c| = R5.
template <typename S>
Vec2<S> planar_foot_from_natural(const LegGeometryTpl<S>& g, const NaturalCoordsTpl<S>& n) {
  const S k = g.R2 / g.R5;
  return Vec2<S>(S(0.5) * (n.vc + n.ve) + k * (n.we - n.wc),
                 S(0.5) * (n.wc + n.we) - k * (n.ve - n.vc));
}

/// Leg-plane point (v, w) at hip angle θ3 to the leg frame: (v cos θ3, w, −v sin θ3)
/// (eqs. 4.12–4.14).
template <typename S>
Vec3<S> leg_frame_from_planar(const Vec2<S>& vw, S theta3) {
  using std::cos;
  using std::sin;
  return Vec3<S>(vw(0) * cos(theta3), vw(1), -vw(0) * sin(theta3));
}

/// Foot position in the leg frame from modelling coordinates, eqs. 4.12–4.14.
template <typename S>
Vec3<S> foot_from_modelling(const LegGeometryTpl<S>& g, const ModellingCoordsTpl<S>& q) {
  using std::cos;
  using std::sin;
  const S v = g.R7 + g.R1 * cos(q.theta1) + g.R2 * sin(q.theta2);
  const S w = g.R6 + g.R1 * sin(q.theta1) - g.R2 * cos(q.theta2);
  return Vec3<S>(v * cos(q.theta3), w, -v * sin(q.theta3));
}

/// Natural coordinates from modelling coordinates: c, e = m ∓ (R5/2)(cos θ2, sin θ2),
/// m = (R7, R6) + R1 (cos θ1, sin θ1).
template <typename S>
NaturalCoordsTpl<S> natural_from_modelling(const LegGeometryTpl<S>& g,
                                           const ModellingCoordsTpl<S>& q) {
  using std::cos;
  using std::sin;
  const S mv = g.R7 + g.R1 * cos(q.theta1);
  const S mw = g.R6 + g.R1 * sin(q.theta1);
  const S hv = S(0.5) * g.R5 * cos(q.theta2);
  const S hw = S(0.5) * g.R5 * sin(q.theta2);
  return NaturalCoordsTpl<S>{mv - hv, mv + hv, mw - hw, mw + hw};
}

/// Modelling coordinates from natural coordinates, eqs. 4.10–4.11 with atan2 (erratum).
template <typename S>
ModellingCoordsTpl<S> modelling_from_natural(const LegGeometryTpl<S>& g,
                                             const NaturalCoordsTpl<S>& n, S theta3) {
  using std::atan2;
  const S theta1 = atan2(S(0.5) * (n.wc + n.we) - g.R6, S(0.5) * (n.vc + n.ve) - g.R7);
  const S theta2 = atan2(n.we - n.wc, n.ve - n.vc);
  return ModellingCoordsTpl<S>{theta1, theta2, theta3};
}

/// Lead-screw lengths from modelling coordinates, eqs. 4.18–4.19.
template <typename S>
JointCoordsTpl<S> joint_from_modelling(const LegGeometryTpl<S>& g,
                                       const ModellingCoordsTpl<S>& q) {
  const NaturalCoordsTpl<S> n = natural_from_modelling(g, q);
  using std::sqrt;
  const S a = n.vc - g.R3, b = n.ve - g.R4;
  return JointCoordsTpl<S>{sqrt(a * a + n.wc * n.wc), sqrt(b * b + n.we * n.we), q.theta3};
}

/// Lead-screw lengths from natural coordinates: |c − f| and |e − h|.
template <typename S>
JointCoordsTpl<S> joint_from_natural(const LegGeometryTpl<S>& g, const NaturalCoordsTpl<S>& n,
                                     S theta3) {
  using std::sqrt;
  const S a = n.vc - g.R3, b = n.ve - g.R4;
  return JointCoordsTpl<S>{sqrt(a * a + n.wc * n.wc), sqrt(b * b + n.we * n.we), theta3};
}

/// det ∂(L1, L2)/∂(θ1, θ2) at a configuration, up to the positive factor 1/(L1 L2):
/// its sign tells the assembly branch (see LegGeometryTpl::assembly_sign).
template <typename S>
S actuation_determinant(const LegGeometryTpl<S>& g, const NaturalCoordsTpl<S>& x) {
  // ∂c/∂θ1 = ∂e/∂θ1 = R1 (−sin θ1, cos θ1) = (−(m_w − R6), m_v − R7);
  // ∂e/∂θ2 = −∂c/∂θ2 = (R5/2)(−sin θ2, cos θ2) = ½ (−(w_e − w_c), v_e − v_c).
  const S mv1 = -(S(0.5) * (x.wc + x.we) - g.R6), mw1 = S(0.5) * (x.vc + x.ve) - g.R7;
  const S hv2 = S(-0.5) * (x.we - x.wc), hw2 = S(0.5) * (x.ve - x.vc);
  const S pv = x.vc - g.R3, pw = x.wc, qv = x.ve - g.R4, qw = x.we;
  const S m00 = pv * mv1 + pw * mw1, m01 = -(pv * hv2 + pw * hw2);
  const S m10 = qv * mv1 + qw * mw1, m11 = qv * hv2 + qw * hw2;
  return m00 * m11 - m01 * m10;
}

}  // namespace hexplorer
