#pragma once
/// \file five_leg_phase.hpp
/// Relative phases of the five-leg wave gait: the robot walks on after one leg is parked
/// (docs/gait.md, "Walking on five legs").
///
/// With leg g parked the five remaining legs take turns in a single wave around the body,
/// starting from the neighbour after the gap in the ring's sense σ = ±1 (+1: leg numbers
/// increasing, mod 6):
///     seq_k = ((g − 1 + σ (1 + k)) mod 6) + 1,   k = 0 … 4,
///     ψ_{seq_k} = k / 5                                                 (five-leg ψ)
/// A leg's transfer is φ_L ∈ (β, 1] (eq. 3.21), one (1 − β) of a cycle; consecutive legs'
/// transfers start 1/5 apart, so with β ≥ 4/5 no two transfers overlap: at most one leg is
/// off the ground and four feet support the body at every phase (Yang and Kim's condition
/// for a hexapod with one leg lost: the remaining legs form a five-legged wave gait whose
/// support polygon never has fewer than four vertices).  ψ does not depend on α: the
/// sequence is a ring, omnidirectional, and the temporal kinematic margin (eqs. 3.27–3.30)
/// sets the phase rate for any heading and yaw as on six legs.
///
/// Real-time safe: no allocation, no exceptions, no loops beyond the six legs.
#include <cassert>
#include <cmath>

#include "hexplorer/gait/leg_numbering.hpp"
#include "hexplorer/gait/modulo.hpp"

namespace hexplorer::gait {

/// The smallest duty factor of the five-leg wave gait: one leg in transfer at a time.
inline constexpr double kFiveLegMinDutyFactor = 0.8;
/// The floor the five-leg brain keeps β above: the bound plus a fiftieth of a cycle, so one
/// leg's touch-down (φ_L = 1) and the next leg's lift-off (φ_L = β, 1/5 later in ψ) never
/// fall on one φ — a lift held back for a late foot (docs/gait.md) lets φ run on to that
/// foot's support, and the height loop brings it down.
inline constexpr double kFiveLegDutyFactorFloor = kFiveLegMinDutyFactor + 0.02;

/// k ∈ {0 … 4}: leg i's place in the five-leg sequence with leg `parked` out
/// (both 1 … 6, i ≠ parked), ring sense σ = ±1.
constexpr int five_leg_sequence_index(int i, int parked, int sense = 1) noexcept {
  return ((sense * (i - parked)) % 6 + 6) % 6 - 1;
}

/// The leg at place k (0 … 4) of the sequence with leg `parked` out, ring sense σ = ±1.
constexpr int five_leg_sequence_leg(int k, int parked, int sense = 1) noexcept {
  return ((parked - 1 + sense * (1 + k)) % 6 + 6) % 6 + 1;
}

/// ψ_i of the five-leg wave gait (see the file comment), in [0, 1).  The parked leg has no
/// phase; asked for it, this returns 0.
template <typename S>
S five_leg_relative_phase(int i, int parked, int sense = 1) noexcept {
  assert(i >= 1 && i <= kNumGaitLegs && parked >= 1 && parked <= kNumGaitLegs);
  if (i == parked) return S(0);
  return S(five_leg_sequence_index(i, parked, sense)) / S(5);
}

/// The ring sense for heading α with leg `parked` out: −1 when the heading lies on the
/// positive side of the gap's direction θ_g (sin(α − θ_g) > 0), +1 otherwise.  Measured
/// (docs/gait.md, "Walking on five legs"): with σ = +1 the lift of the gap's neighbour
/// that comes last in the ring has no margin the body can sway to for headings 136°–160°
/// from the gap; the mirror sense mirrors that band.
template <typename S>
int five_leg_ring_sense(const S& alpha, int parked) noexcept {
  using std::sin;
  return value_of(sin(alpha - leg_heading_angle<S>(parked))) > 0.0 ? -1 : 1;
}

/// The kinematic phase (mod 1) at which the five-leg gait starts with every leg on the
/// ground: the last leg of the sequence has just touched down (φ_L = 0) and the first
/// lifts at φ = β ≥ 4/5.
inline constexpr double kFiveLegStartPhase = 0.8;

}  // namespace hexplorer::gait
