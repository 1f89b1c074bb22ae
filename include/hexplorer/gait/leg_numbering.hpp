#pragma once
/// \file leg_numbering.hpp
/// The project's leg numbering and the sense of the leg angles δ_i (SPEC §3).
///
/// Frames (thesis §3.1.6, Fig. 3.13): body frame {B} with x_B toward leg 1, y_B up,
/// z_B = x_B × y_B.  Leg frame {L_i} sits at the hip, a distance ρ from the body axis,
/// rotated by δ_i about +y_B, so that the rotation R_y(δ) maps x to (cos δ, 0, −sin δ):
///     p_B = R_y(δ_i) p_L + ρ (cos δ_i, 0, −sin δ_i).
/// The crab angle α = atan2(v_z, v_x) (eq. 3.2) is the heading measured in the (x_B, z_B)
/// plane from x_B toward +z_B.
///
/// Convention (decided here, pinned by tests/gait/test_relative_phase.cpp):
///
///     δ_i = −(i − 1) π/3,   i = 1 … 6,
///
/// so leg i points along (cos θ_i, 0, sin θ_i) with θ_i = −δ_i = (i − 1) π/3: the legs are
/// numbered in the same angular sense as α grows (viewed from above, i.e. looking down
/// −y_B, both run clockwise from x_B, because z_B = x_B × y_B points "down the page" when
/// x_B points right).  Leg i lies exactly ahead when α = θ_i.
///
/// Evidence: with this numbering the heading α = π/6 splits the legs into ⟨5, 6, 1⟩ and
/// ⟨4, 3, 2⟩ ordered from hindmost to foremost, as the thesis states under eq. 3.4, and
/// every row of Table 3.2 satisfies the wave-gait rule of §3.1.4 (in each group
/// ψ_front − ψ_back ≡ 1 − β, the foremost legs of the two groups differ by ½).  With the
/// mirror numbering δ_i = +(i − 1) π/3 the split at α = π/6 is ⟨3, 2, 1⟩ / ⟨4, 5, 6⟩ and
/// Table 3.2 fails the rule (ψ_1 − ψ_2 = ½ at β = 2/3 instead of 1/3).  Eq. 3.26 holds for
/// either sign (it is written with a general δ); with this one its rows, rotated back to
/// {B}, give the support-foot velocity −(v_x, 0, v_z) − ω_y ŷ × p_BFoot.
///
/// Leg indices are the thesis's, 1 … 6 (as `LegModel::index`, `LegNumber`); array slots are i − 1
/// (`LegNumber::slot`, kinematics/leg_id.hpp).
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

inline constexpr int kNumGaitLegs = 6;

/// δ_i [rad], the nominal rotation of leg frame {L_i} about +y_B, i = 1 … 6.
template <typename S = double>
constexpr S leg_delta(int i) noexcept {
  return -S(i - 1) * S(kPi<double>) / S(3);
}

/// θ_i = −δ_i [rad]: the direction of leg i measured like the crab angle α
/// (from x_B toward +z_B), i = 1 … 6.  Leg i is straight ahead when α = θ_i.
template <typename S = double>
constexpr S leg_heading_angle(int i) noexcept {
  return S(i - 1) * S(kPi<double>) / S(3);
}

/// True for the legs the thesis's piecewise laws group as i = 1, 3, 5 (eqs. 3.15–3.16).
constexpr bool is_odd_leg(int i) noexcept { return (i % 2) == 1; }

}  // namespace hexplorer::gait
