#pragma once
/// \file leg_geometry.hpp
/// Immutable geometry and joint limits of one Hexplorer leg (thesis §2.1, §4.1, Fig. 4.4).
///
/// The leg frame {L} sits on the hip axis, thesis axes: x radial-horizontal at θ3 = 0,
/// y up, z = x × y.  The RPR mechanism lives in the leg's vertical plane, rotated by the
/// hip angle θ3 about y; its in-plane coordinates are v (horizontal, radial) and w
/// (vertical), so a planar point (v, w) sits at (v cos θ3, w, −v sin θ3) in {L}
/// (eqs. 4.12–4.14).
///
///  - f = (R3, 0), h = (R4, 0): body-fixed ends of lead screws L1 and L2;
///  - c, e: the screws' other ends, the two ends of the coupler (|c − e| = R5);
///  - m = (c + e)/2, the coupler midpoint, at distance R1 from the body pivot (R7, R6);
///    θ1 is the angle of m − pivot, θ2 the angle of e − c;
///  - the foot sits R2 from m, perpendicular to the coupler, below it.
/// All lengths in metres, angles in radians.
#include <array>

#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer {

/// Natural coordinates of a leg (eq. 4.4–4.5): the in-plane positions of the coupler
/// ends c and e [m], in the thesis's order {v_c, v_e, w_c, w_e}.
template <typename S>
struct NaturalCoordsTpl {
  S vc{}, ve{}, wc{}, we{};
};

template <typename S>
struct LegGeometryTpl {
  S R1{}, R2{}, R3{}, R4{}, R5{}, R6{}, R7{};  ///< link lengths and offsets [m] (Fig. 4.4)
  S L1_min{}, L1_max{};                        ///< lead screw 1 length range [m]
  S L2_min{}, L2_max{};                        ///< lead screw 2 length range [m]
  S theta3_min{}, theta3_max{};                ///< hip angle range [rad]
  /// The assembled home pose (L1 = L1_min, L2 = L2_min): the cold start of forward
  /// kinematics (§4.1.1).  Filled by `assemble_home()` when the model is loaded.
  NaturalCoordsTpl<S> home{};
  /// Sign (+1 or −1) of det ∂(L1, L2)/∂(θ1, θ2) on the branch the leg is assembled in.
  /// The assembly branches are separated by the lock-up fold where that determinant
  /// vanishes, so a pose with the other sign is not reachable by the robot even if its
  /// screw lengths are in range.  Filled by `assemble_home()`.
  int assembly_sign = 0;
  /// Range of the modelling angles θ1, θ2 [rad] over the joint box on that branch (the
  /// image of the box's edges, swept by `assemble_home()`).  The screw lengths of a pose
  /// outside it are those of another assembly.
  S theta1_lo{}, theta1_hi{}, theta2_lo{}, theta2_hi{};

  /// The same geometry in another scalar type (e.g. float for a microcontroller,
  /// ceres::Jet for calibration).
  template <typename T>
  LegGeometryTpl<T> cast() const {
    LegGeometryTpl<T> g;
    g.R1 = T(R1); g.R2 = T(R2); g.R3 = T(R3); g.R4 = T(R4); g.R5 = T(R5); g.R6 = T(R6);
    g.R7 = T(R7);
    g.L1_min = T(L1_min); g.L1_max = T(L1_max); g.L2_min = T(L2_min); g.L2_max = T(L2_max);
    g.theta3_min = T(theta3_min); g.theta3_max = T(theta3_max);
    g.home = {T(home.vc), T(home.ve), T(home.wc), T(home.we)};
    g.assembly_sign = assembly_sign;
    g.theta1_lo = T(theta1_lo); g.theta1_hi = T(theta1_hi);
    g.theta2_lo = T(theta2_lo); g.theta2_hi = T(theta2_hi);
    return g;
  }
};

/// The joint ranges' lower and upper ends in joint order {L1, L2, θ3} [m, m, rad].
template <typename S>
std::array<S, 3> joint_lower_limits(const LegGeometryTpl<S>& g) noexcept {
  return {g.L1_min, g.L2_min, g.theta3_min};
}
template <typename S>
std::array<S, 3> joint_upper_limits(const LegGeometryTpl<S>& g) noexcept {
  return {g.L1_max, g.L2_max, g.theta3_max};
}

using LegGeometry = LegGeometryTpl<double>;
using LegGeometryf = LegGeometryTpl<float>;

}  // namespace hexplorer
