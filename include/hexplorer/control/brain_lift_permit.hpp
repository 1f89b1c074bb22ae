#pragma once
/// \file brain_lift_permit.hpp
/// Which legs may lift off now (thesis §3.1.4 S_M, §3.1.5 eq. 3.21, §3.2 late touch-down):
/// the brain's half of the lift hold (leg_lift_hold.hpp).  A leg lifts on schedule when φ_L
/// passes β (3.21), counting on the legs that should have touched down before it; a foot
/// that is late (§3.2) has not closed its switch, and for the ticks until it does the
/// polygon is short a foot.  Only the brain sees every foot (LegStateMsg), so it tells
/// each leg whether its lift keeps the body up: bit k of the mask (the leg in slot k) is
/// set when, without that leg and without every other leg about to lift,
///     the feet reported down span a polygon (≥ 3 feet) with S_M > `margin`.
/// "About to lift" is a foot down whose φ_L lies in [β − w, β + (1 − β)/2]: w is the
/// largest advance of φ in one round (the speed governor's cap, brain.hpp:
/// max(max_transfer_step (1 − β), min_phase_cap)), so every leg the next broadcast can
/// turn into a transfer leg is in it, and so is a leg holding past β (it holds for less
/// than half its transfer, LegNodeConfig::lift_hold_phase); legs lifting at one broadcast
/// (a tripod's three) are judged together.  The far half of the transfer is the landing
/// side (a foot down there is touching down, §3.2).  A leg whose foot is not down gets
/// its bit: its lift takes nothing from the polygon.
/// Real-time safe: six feet, fixed-size storage, at most seven polygons.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hexplorer/control/brain_support_watch.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::control {

/// The phase window w of "about to lift" [cycles]: the most φ advances in one round.
inline double lift_window(double beta, double max_transfer_step, double min_phase_cap) noexcept {
  return std::fmax(max_transfer_step * (1.0 - beta), min_phase_cap);
}

/// Whether a foot down at leg phase φ_L is about to lift (or holding past β) at duty factor β.
inline bool about_to_lift(double phi_L, double beta, double window) noexcept {
  const double d = phi_L - beta;
  return d >= -window && d <= 0.5 * (1.0 - beta);
}

/// The lift-permit mask over the legs' last reports (by slot), for duty factor `beta`,
/// window `window` (lift_window) and threshold `margin` on S_M.
inline std::uint8_t lift_permit_mask(const BrainLegFrames& f, const std::array<LegStateMsg, 6>& reports,
                                     double beta, double window, double margin) noexcept {
  std::array<gait::GroundPoint<double>, gait::kMaxSupportFeet> feet{};
  std::array<bool, gait::kMaxSupportFeet> down{}, stays{};
  for (std::size_t k = 0; k < 6; ++k) {
    const LegStateMsg& r = reports[k];
    down[k] = r.support && std::isfinite(r.x) && std::isfinite(r.z);
    if (!down[k]) continue;
    const double c = std::cos(f.delta[k]), s = std::sin(f.delta[k]);
    feet[k] = gait::GroundPoint<double>(c * r.x + s * r.z + f.rho * c, -s * r.x + c * r.z - f.rho * s);
    stays[k] = !(std::isfinite(r.phi_L) && about_to_lift(r.phi_L, beta, window));
  }
  const auto holds = [&](const std::array<bool, gait::kMaxSupportFeet>& set) {
    const gait::SupportPolygon<double> poly = gait::support_polygon(feet, set);
    return poly.size >= 3 &&
           gait::stability_margin(poly, gait::GroundPoint<double>(0.0, 0.0), f.normalizing_length) > margin;
  };
  const bool lifters_ok = holds(stays);  // every leg about to lift gone
  std::uint8_t mask = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    bool ok = true;
    if (down[k]) {
      if (!stays[k]) {
        ok = lifters_ok;
      } else {
        std::array<bool, gait::kMaxSupportFeet> without = stays;
        without[k] = false;
        ok = holds(without);
      }
    }
    if (ok) mask = static_cast<std::uint8_t>(mask | (1u << k));
  }
  return mask;
}

}  // namespace hexplorer::control
