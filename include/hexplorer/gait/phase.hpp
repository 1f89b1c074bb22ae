#pragma once
/// \file phase.hpp
/// Kinematic phase φ and leg states (thesis §3.1.5, eqs. 3.19–3.23).
///
///   φ(t) = ∫ dη / τ(η), kept mod 1                                    (3.19)
///   φ_Li = [φ − ψ_i] mod 1                                            (3.20)
///   support iff 0 ≤ φ_Li ≤ β, transfer iff β < φ_Li < 1               (3.21)
///   φ_Si = φ_Li / β                 0 at touch-down, 1 at lift-off     (3.22)
///   φ_Ti = (φ_Li − β) / (1 − β)     0 at lift-off, 1 at touch-down     (3.23, corrected)
///
/// Erratum, eq. 3.23: the thesis prints φ_Ti = (1 − φ_Li)/(1 − β), which is 1 at lift-off
/// (φ_Li = β) and 0 at touch-down (φ_Li → 1): the fraction of the transfer still to go,
/// the reverse of the definition in §3.1.1 ("0 at lift-off, 1 at touch-down") and of its
/// use in §5.2.2 (lift while φ_T ≤ 0.3, lower when φ_T > 0.7).  The corrected form is used.
///
/// All phases are fractions of a cycle (dimensionless), times in seconds.
/// Real-time safe: no allocation, no exceptions, no loops.
#include "hexplorer/gait/modulo.hpp"

namespace hexplorer::gait {

/// φ advanced by one tick of length dt [s] with kinematic period τ [s]: (φ + dt/τ) mod 1,
/// the rectangle rule for eq. 3.19.  τ may be negative (Orin's signed period, §3.2: φ
/// runs backwards) or infinite (no support leg near its boundary: φ holds).  A step
/// that is not finite (τ = 0) leaves φ unchanged rather than produce a NaN.
template <typename S>
S advance_kinematic_phase(const S& phi, const S& dt, const S& tau) noexcept {
  const S dphi = dt / tau;                      // dφ = dt/τ (3.19)
  if (!detail::finite_value(dphi)) return mod1(phi);
  return mod1(phi + dphi);
}

/// φ_Li = [φ − ψ_i] mod 1, in [0, 1)  (3.20).
template <typename S>
S leg_phase(const S& phi, const S& psi_i) noexcept {
  return mod1(phi - psi_i);  // (3.20)
}

/// True if a leg with leg phase φ_Li is in support at duty factor β  (3.21).
template <typename S>
bool is_support(const S& phi_L, const S& beta) noexcept {
  return value_of(phi_L) <= value_of(beta);  // (3.21)
}

/// φ_Si = φ_Li/β (3.22): support completion, 0 at touch-down, 1 at lift-off.
/// Meaningful for a support leg (φ_Li ≤ β); precondition β > 0.
template <typename S>
S support_phase(const S& phi_L, const S& beta) noexcept {
  return phi_L / beta;  // (3.22)
}

/// φ_Ti = (φ_Li − β)/(1 − β) (3.23 corrected): transfer completion, 0 at lift-off,
/// 1 at touch-down.  Meaningful for a transfer leg (β < φ_Li < 1, hence β < 1).
template <typename S>
S transfer_phase(const S& phi_L, const S& beta) noexcept {
  return (phi_L - beta) / (S(1) - beta);  // (3.23), corrected (thesis: (1 − φ_Li)/(1 − β))
}

/// The state of one leg at one instant: the inputs of the foot motion planner (§3.1.5).
template <typename S>
struct LegPhaseState {
  S phi_L{};          ///< φ_Li ∈ [0, 1) (3.20)
  bool support{true}; ///< φ_Li ≤ β (3.21)
  S phi_S{};          ///< φ_Si ∈ [0, 1] in support (3.22); 1 in transfer
  S phi_T{};          ///< φ_Ti ∈ (0, 1) in transfer (3.23 corrected); 0 in support
};

/// Eqs. 3.20–3.23 for leg i with relative phase ψ_i at kinematic phase φ and duty factor β.
/// Precondition: 0 < β ≤ 1 (at β = 1 every leg is in support, so 1 − β is never divided by).
template <typename S>
LegPhaseState<S> calc_leg_phase_state(const S& phi, const S& psi_i, const S& beta) noexcept {
  LegPhaseState<S> st;
  st.phi_L = leg_phase(phi, psi_i);
  st.support = is_support(st.phi_L, beta);
  if (st.support) {
    st.phi_S = support_phase(st.phi_L, beta);
    st.phi_T = S(0);
  } else {
    st.phi_S = S(1);
    st.phi_T = transfer_phase(st.phi_L, beta);
  }
  return st;
}

/// The kinematic phase at which leg i touches down: ψ_i (φ_Li = 0).  Advancing φ to it
/// reclassifies a transfer leg that touched down early as a support leg (§3.2).
template <typename S>
S touch_down_phase(const S& psi_i) noexcept {
  return mod1(psi_i);
}

/// The kinematic phase at which leg i lifts off: (ψ_i + β) mod 1 (φ_Li = β).  Advancing φ
/// just past it makes a support leg that reached its workspace boundary early a transfer
/// leg (§3.2).
template <typename S>
S lift_off_phase(const S& psi_i, const S& beta) noexcept {
  return mod1(psi_i + beta);
}

}  // namespace hexplorer::gait
