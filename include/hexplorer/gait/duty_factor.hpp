#pragma once
/// \file duty_factor.hpp
/// Variable duty factor β(t) (thesis §3.1.4, eqs. 3.8–3.12).
///
/// β is the fraction of a gait cycle a leg spends in support.  Equating the relative
/// distance a foot covers in support (speed |v_av|, time τβ) and in transfer (speed
/// U_max, time τ(1 − β)) gives β = U_max / (|v_av| + U_max) (3.8), with the worst-case
/// support-foot speed |v_av| = √(v_x² + v_z²) + |ω_y| r_max (3.11):
///
///     β(t) = U_max / (√(v_x² + v_z²) + |ω_y| r_max + U_max)           (3.12)
///
/// β = 1 at rest; a statically stable wave gait needs β ≥ ½ (§3.1.1), which eq. 3.12
/// gives only while √(v_x² + v_z²) + |ω_y| r_max ≤ U_max.  `input_scale_for_duty_factor`
/// returns the factor by which to scale the input I(t) to keep β at a floor.
///
/// Units: v_x, v_z [m/s] in {B}; ω_y [rad/s] about y_B; r_max [m] the largest horizontal
/// distance of a foot from the body axis (from the robot model: ρ plus the outer radius
/// of the leg workspace); U_max [m/s] the transfer-foot speed (5 cm/s on Hexplorer).
/// Real-time safe: no allocation, no exceptions, no loops.
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

/// The smallest duty factor of a statically stable wave gait (tripod), §3.1.1.
template <typename S = double>
inline constexpr S kMinStaticDutyFactor = S(0.5);

/// Worst-case support-foot speed relative to the body, |v_av| of eq. 3.11 [m/s].
template <typename S>
S support_foot_speed_bound(const S& v_x, const S& v_z, const S& omega_y,
                           const S& r_max) noexcept {
  using std::abs;
  using std::sqrt;
  return sqrt(v_x * v_x + v_z * v_z) + abs(omega_y) * r_max;  // (3.11)
}

/// β(t) of eq. 3.12, in (0, 1].  Precondition: u_max > 0, r_max ≥ 0.
/// (For autodiff scalars the derivative of √ at v = 0 is not defined.)
template <typename S>
S duty_factor(const S& v_x, const S& v_z, const S& omega_y, const S& r_max,
              const S& u_max) noexcept {
  return u_max / (support_foot_speed_bound(v_x, v_z, omega_y, r_max) + u_max);  // (3.12)
}

/// The largest worst-case support-foot speed |v_av| at which eq. 3.12 still gives β_min:
/// U_max (1/β_min − 1) [m/s].  Precondition: β_min ∈ (0, 1].
template <typename S>
S support_speed_limit(const S& u_max, const S& beta_min) noexcept {
  return u_max * (S(1) / beta_min - S(1));
}

/// The factor k ∈ (0, 1] by which to scale the whole input I(t) = {v_x, v_z, ω_y} so that
/// eq. 3.12 gives at least β_min (β = β_min ⇔ k |v_av| = U_max (1/β_min − 1)).
/// Returns 1 when the input already satisfies it.  Precondition: β_min ∈ (0, 1).
template <typename S>
S input_scale_for_duty_factor(const S& v_x, const S& v_z, const S& omega_y,
                              const S& r_max, const S& u_max,
                              const S& beta_min = kMinStaticDutyFactor<S>) noexcept {
  const S v_av = support_foot_speed_bound(v_x, v_z, omega_y, r_max);
  const S v_allowed = support_speed_limit(u_max, beta_min);
  if (value_of(v_av) <= value_of(v_allowed)) return S(1);
  return v_allowed / v_av;
}

}  // namespace hexplorer::gait
