#pragma once
/// \file brain_support_watch.hpp
/// The brain's watch on the support (thesis §3.1.4, the static stability margin S_M): from
/// the legs' state reports (LegStateMsg: the foot in {L_i}, and whether it is down — a
/// searching foot is not, leg_ground_search.hpp) the support polygon in {B} and S_M with
/// the centre of mass on the body axis (the gait's assumption).  The robot has lost its
/// support when S_M < 0, or fewer than 3 feet are down (no polygon), for longer than
/// `support_debounce` — not when one foot's switch opens: a light foot searches for the
/// ground and the others carry the body meanwhile.  Real-time safe: six feet, fixed-size
/// storage, bounded loops.
#include <array>
#include <cmath>
#include <cstddef>

#include "hexplorer/control/messages.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/gait/stability_margin.hpp"
#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer::control {

/// Where the legs' frames sit in {B}: p_B = R_y(δ_i) p_L + ρ (cos δ_i, 0, −sin δ_i).
struct BrainLegFrames {
  std::array<double, 6> delta{};  ///< δ_i by slot [rad]
  double rho = 0.0;               ///< ρ [m]
  double normalizing_length = 0.0;  ///< S_M's L: the gait's r_max [m] (stability_margin.hpp)
};

/// The frames from the legs' gait models (by slot) and the gait's r_max.
inline BrainLegFrames brain_leg_frames(const std::array<gait::LegGaitModel, 6>& legs, double r_max) noexcept {
  BrainLegFrames f;
  for (std::size_t k = 0; k < 6; ++k) f.delta[k] = legs[k].delta;
  f.rho = legs[0].rho;
  f.normalizing_length = r_max;
  return f;
}

/// The support as the brain sees it this tick.
struct SupportView {
  int feet_down = 0;     ///< legs reporting their foot down
  bool polygon = false;  ///< those feet span a polygon (≥ 3, not on one line)
  double margin = 0.0;   ///< S_M over it (0 without a polygon)
};

/// S_M over the feet reported down; `reports` by slot.
inline SupportView support_view(const BrainLegFrames& f, const std::array<LegStateMsg, 6>& reports) noexcept {
  std::array<gait::GroundPoint<double>, gait::kMaxSupportFeet> feet{};
  std::array<bool, gait::kMaxSupportFeet> down{};
  SupportView v;
  for (std::size_t k = 0; k < 6; ++k) {
    const LegStateMsg& r = reports[k];
    down[k] = r.support && std::isfinite(r.x) && std::isfinite(r.z);
    if (!down[k]) continue;
    ++v.feet_down;
    const double c = std::cos(f.delta[k]), s = std::sin(f.delta[k]);
    feet[k] = gait::GroundPoint<double>(c * r.x + s * r.z + f.rho * c, -s * r.x + c * r.z - f.rho * s);
  }
  const gait::SupportPolygon<double> poly = gait::support_polygon(feet, down);
  v.polygon = poly.size >= 3;
  if (v.polygon) v.margin = gait::stability_margin(poly, gait::GroundPoint<double>(0.0, 0.0), f.normalizing_length);
  return v;
}

/// Debounce state of the watch.
struct SupportWatchState {
  double lost_time = 0.0;  ///< how long the support has been lost without a break [s]
  SupportView last{};      ///< the view of the last tick
  double min_margin = 1.0; ///< the smallest S_M seen over a polygon while walking
  int min_feet = 6;        ///< the fewest feet down seen while walking
};

/// One tick of `dt`: true once the support has been lost for longer than `debounce`.
inline bool support_watch_step(SupportWatchState& w, const SupportView& v, double dt, double debounce) noexcept {
  w.last = v;
  if (v.polygon && v.margin < w.min_margin) w.min_margin = v.margin;
  if (v.feet_down < w.min_feet) w.min_feet = v.feet_down;
  const bool lost = !v.polygon || v.margin < 0.0;
  w.lost_time = lost ? w.lost_time + dt : 0.0;
  return w.lost_time > debounce + 1e-9;
}

}  // namespace hexplorer::control
