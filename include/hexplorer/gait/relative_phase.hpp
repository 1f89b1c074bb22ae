#pragma once
/// \file relative_phase.hpp
/// Relative leg phases ψ_i(α, β) of Yoneda's omnidirectional variable-duty-factor wave
/// gait (thesis §3.1.4, eqs. 3.14–3.18, Table 3.2).
///
/// ψ_i is the value of the kinematic phase φ at which leg i touches down.  It is built
/// from two families that are exact wave gaits at the crab angles α = (2k − 1)π/6:
///   * β = ½ (tripod):  ψ_i(α, ½) = ¼ for i = 1, 3, 5, ¾ otherwise          (3.15)
///   * β = ⅔:           piecewise linear in α' = [α − (2i − 1)π/6] mod 2π  (3.16, 3.17)
/// and interpolated (extrapolated) linearly in β through those two (3.14 → 3.18):
///     ψ_i(α, β) = (6[ψ⅔ − ψ½] β − [3ψ⅔ − 4ψ½] mod 1) mod 1,  ψ⅔, ψ½ taken mod 1.  (3.18)
///
/// Normative data: the 72 entries of Table 3.2 (β ∈ {½, ⅔}, α ∈ {π/6, 3π/6, …, 11π/6}) are
/// reproduced to rounding (tests/gait/test_relative_phase.cpp).  The leg numbering and
/// the sense of δ_i that make Table 3.2 a forward wave gait along the heading
/// α = atan2(v_z, v_x) are fixed in leg_numbering.hpp: δ_i = −(i − 1)π/3.
///
/// What the laws guarantee (and the tests check):
///   * at α = (2k − 1)π/6 and any β ∈ [½, 1): a conventional forward wave gait: in each
///     group (the three legs on one side of the heading) touch-downs run hindmost →
///     foremost with ψ_front − ψ_back ≡ 1 − β, and the two groups differ by ½;
///   * at any α and β ∈ [½, 1): touch-downs run hindmost → foremost in each group and
///     adjacent legs of a group differ by d ≡ ψ_front − ψ_back with 1 − β ≤ d ≤ β, so two
///     adjacent legs of a group are never in transfer at once.  Between the tabulated
///     crab angles d = 1 − β holds for one adjacent pair of each group only: the linear
///     interpolation cannot keep d = 1 − β for the legs that change group at α = kπ/3
///     (the thesis's "by inspection satisfies all of the conditions", after eq. 3.17,
///     claims more than the equations give; e.g. α = π/4, β = ⅔: ψ_6 − ψ_5 = 3/8);
///   * ψ_i is continuous in α (ψ⅔ mod 1 stays in [0, ⅓] for odd legs and [½, ⅚] for even
///     legs, so the mod-1 inside eq. 3.18 never jumps) and in β, up to the final mod-1 wrap.
///
/// Real-time safe: no allocation, no exceptions, no loops beyond the six legs.
/// Templated on S (double, float, ceres::Jet); piece selection uses `value_of`.
#include <array>
#include <cassert>

#include "hexplorer/gait/leg_numbering.hpp"
#include "hexplorer/gait/modulo.hpp"
#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer::gait {

/// ψ_i(α, ½) of eq. 3.15 (independent of α), leg i = 1 … 6.
template <typename S>
S relative_phase_tripod(int i) noexcept {
  assert(i >= 1 && i <= kNumGaitLegs);
  return is_odd_leg(i) ? S(0.25) : S(0.75);  // (3.15)
}

/// α' = [α − (2i − 1)π/6] mod 2π of eq. 3.17 [rad], in [0, 2π).
template <typename S>
S shifted_crab_angle(const S& alpha, int i) noexcept {
  return mod2pi(alpha - S(2 * i - 1) * S(kPi<double>) / S(6));  // (3.17)
}

/// ψ_i(α, ⅔) of eqs. 3.16–3.17, reduced mod 1 (as eq. 3.18 uses it), leg i = 1 … 6.
/// The even-leg branch −α'/2π + ⅓ of eq. 3.16 is negative as printed; mod 1 makes it
/// ⅚ … ½, continuous with the neighbouring pieces.
template <typename S>
S relative_phase_two_thirds(const S& alpha, int i) noexcept {
  assert(i >= 1 && i <= kNumGaitLegs);
  const S a = shifted_crab_angle(alpha, i);                 // α' (3.17)
  const S u = a / (S(2) * S(kPi<double>));                 // α'/2π ∈ [0, 1)
  // Piece boundaries α' = 2π/3, π, 5π/3 ⇔ u = 1/3, 1/2, 5/6; both neighbours agree there.
  const double uv = value_of(u);
  if (is_odd_leg(i)) {                                      // (3.16), i = 1, 3, 5
    if (uv <= 1.0 / 3.0) return u;
    if (uv <= 0.5) return S(1) / S(3);
    if (uv <= 5.0 / 6.0) return S(5) / S(6) - u;
    return S(0);
  }
  //                                                           (3.16), i = 2, 4, 6
  if (uv <= 1.0 / 3.0) return u + S(0.5);
  if (uv <= 0.5) return S(5) / S(6);
  if (uv <= 5.0 / 6.0) return S(4) / S(3) - u;  // (−α'/2π + ⅓) mod 1
  return S(0.5);
}

/// ψ_i(α, β) of eq. 3.18, in [0, 1), leg i = 1 … 6.
/// \param alpha crab angle α [rad] (any real; eq. 3.17 wraps it)
/// \param beta  duty factor β, normally in [½, 1] (eq. 3.12); the law is linear in β.
template <typename S>
S relative_phase(const S& alpha, const S& beta, int i) noexcept {
  const S psi_23 = relative_phase_two_thirds(alpha, i);  // ψ_i(α, ⅔) mod 1, (3.16)
  const S psi_12 = relative_phase_tripod<S>(i);          // ψ_i(α, ½) mod 1, (3.15)
  return mod1(S(6) * (psi_23 - psi_12) * beta -
              mod1(S(3) * psi_23 - S(4) * psi_12));      // (3.18)
}

/// ψ_1 … ψ_6 (eq. 3.18) into slots 0 … 5.
template <typename S>
std::array<S, kNumGaitLegs> relative_phases(const S& alpha, const S& beta) noexcept {
  std::array<S, kNumGaitLegs> psi{};
  for (LegNumber n : kLegNumbers) psi[n.slot().index()] = relative_phase(alpha, beta, n.value());
  return psi;
}

}  // namespace hexplorer::gait
