#pragma once
/// \file crab_angle.hpp
/// Crab angle α(t): the heading of the body velocity in the body frame (thesis eq. 3.2).
///
/// α is measured in the horizontal plane of {B} from x_B (toward leg 1) toward +z_B
/// (z_B = x_B × y_B, y_B up); see leg_numbering.hpp.  Result in [0, 2π), the domain of
/// eqs. 3.16–3.17 and of Table 3.2.
///
/// Erratum, eq. 3.2: α = tan⁻¹(v_z / v_x) as printed covers only (−π/2, π/2) and divides
/// by zero at v_x = 0; the omnidirectional gait needs the four-quadrant atan2(v_z, v_x).
///
/// With no translation (pure yaw or standing) α is undefined; `crab_angle_or_hold` keeps
/// the previous value below a speed threshold, so ψ_i (eq. 3.18) does not jump.
/// Real-time safe: no allocation, no exceptions, no loops.
#include "hexplorer/gait/modulo.hpp"

namespace hexplorer::gait {

/// α = atan2(v_z, v_x) wrapped to [0, 2π)  (eq. 3.2 with atan2).
/// \param v_x, v_z body velocity components in {B} [m/s].  Returns 0 for v = 0.
template <typename S>
S crab_angle(const S& v_x, const S& v_z) noexcept {
  using std::atan2;
  return mod2pi(atan2(v_z, v_x));  // (3.2)
}

/// α from eq. 3.2 when the horizontal speed √(v_x² + v_z²) is at least `speed_min`
/// [m/s], otherwise `alpha_previous` (wrapped to [0, 2π)).
template <typename S>
S crab_angle_or_hold(const S& v_x, const S& v_z, const S& alpha_previous,
                     double speed_min) noexcept {
  const double vx = value_of(v_x), vz = value_of(v_z);
  if (vx * vx + vz * vz < speed_min * speed_min) return mod2pi(alpha_previous);
  return crab_angle(v_x, v_z);
}

}  // namespace hexplorer::gait
