#pragma once
/// \file brain_five_leg_guard.hpp
/// The brain's lift-off guard of the five-leg walk on the node backends (docs/gait.md
/// "Walking on five legs"): the lift of leg j that the new φ would cause this gait round is
/// checked against the feet the legs report down — S_M of those but j, with the COM on the
/// body axis at the lift's start and moved by the command over the transfer at its end (the
/// polygon is fixed during the transfer and the COM moves on a line, so the two ends bound
/// it).  Below the margin the round holds φ (the lift waits) and the broadcast carries a
/// sway instead of the command: every support foot moves by eq. 3.26, the body toward the
/// centroid of the feet staying down (every edge of their polygon recedes from the COM on
/// average), until the margin is back or the sway has run its length.  Real-time safe.
#include <array>
#include <cmath>
#include <cstddef>

#include "hexplorer/control/brain_support_watch.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::control {

/// The feet the legs report down but leg `without` (1..6), in {B} (x, z).
struct GuardFeet {
  std::array<gait::GroundPoint<double>, gait::kMaxSupportFeet> feet{};
  std::array<bool, gait::kMaxSupportFeet> down{};
  int count = 0;
};

inline GuardFeet guard_feet(const BrainLegFrames& f, const std::array<LegStateMsg, 6>& reports, int without) noexcept {
  GuardFeet g;
  for (std::size_t k = 0; k < 6; ++k) {
    const LegStateMsg& r = reports[k];
    g.down[k] = static_cast<int>(k) + 1 != without && r.support && std::isfinite(r.x) && std::isfinite(r.z);
    if (!g.down[k]) continue;
    ++g.count;
    const double c = std::cos(f.delta[k]), s = std::sin(f.delta[k]);
    g.feet[k] = gait::GroundPoint<double>(c * r.x + s * r.z + f.rho * c, -s * r.x + c * r.z - f.rho * s);
  }
  return g;
}

/// The smaller S_M of leg `j`'s lift: the COM at the body axis, and moved by `travel` (x, z
/// in {B}); −1 without a polygon.
inline double guard_lift_margin(const BrainLegFrames& f, const std::array<LegStateMsg, 6>& reports, int j,
                                double travel_x, double travel_z) noexcept {
  const GuardFeet g = guard_feet(f, reports, j);
  const gait::SupportPolygon<double> poly = gait::support_polygon(g.feet, g.down);
  if (poly.size < 3) return -1.0;
  const double a = gait::stability_margin(poly, gait::GroundPoint<double>(0.0, 0.0), f.normalizing_length);
  const double b = gait::stability_margin(poly, gait::GroundPoint<double>(travel_x, travel_z), f.normalizing_length);
  return std::fmin(a, b);
}

/// The direction (x, z in {B}, unit) from the body axis to the centroid of the feet down but
/// leg `j`; false when there are fewer than 3 or the centroid is on the axis.
inline bool guard_sway_direction(const BrainLegFrames& f, const std::array<LegStateMsg, 6>& reports, int j,
                                 double& dir_x, double& dir_z) noexcept {
  const GuardFeet g = guard_feet(f, reports, j);
  if (g.count < 3) return false;
  double cx = 0.0, cz = 0.0;
  for (std::size_t k = 0; k < 6; ++k)
    if (g.down[k]) {
      cx += g.feet[k].x();
      cz += g.feet[k].y();
    }
  const double n = std::hypot(cx, cz);
  if (!(n > 0.0)) return false;
  dir_x = cx / n;
  dir_z = cz / n;
  return true;
}

}  // namespace hexplorer::control
