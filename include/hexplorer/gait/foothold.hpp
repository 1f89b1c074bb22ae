#pragma once
/// \file foothold.hpp
/// Horizontal foothold selection for a transfer leg (thesis §3.1.6, §4.2.3).
///
/// Where should a transfer foot touch down so that its next support stroke is as long as
/// possible?  Both methods work in the leg frame {L_i}, horizontal (x, z) [m], with the
/// support motion `m` the foot will have after touch-down (eq. 4.24, from the current,
/// filtered inputs; the foothold is re-selected every tick until touch-down).
///
///  - kCircle (Yoneda): a circle of radius r about the workspace centre.  The thesis says
///    the point on the circle is "selected based on the crab angle"; generalised to yaw,
///    it is the point upstream of the support motion at the centre,
///        p_f = centre − r v̂,   v̂ = foot_velocity_at(m, centre)/|·|,
///    so that the next support stroke runs through the centre.  Under pure translation at
///    speed V and crab angle α, (a, b) = −V (cos(α + δ), sin(α + δ)), so
///    p_f = centre + r (cos(α + δ), sin(α + δ)): the point of the circle at the crab angle
///    seen from {L_i}, which is the rule of §3.1.6; with yaw, v̂ also turns with ω.
///  - kMargin (the thesis's method, §4.2.3): from the workspace centre, run the temporal
///    margin (temporal_margin.hpp, with `margin_method`) under the reversed inputs −I(t)
///    (motion with a, b, ω negated), and take the foot position on that method's path at
///    that time: the point where the reversed path from the centre meets the (scaled)
///    boundary.  The forward support path from there passes back through the centre, and
///    the whole stroke uses the workspace's length in the direction of travel.  Starting
///    from the centre rather than from the foot "prevents the foot-holds from getting
///    locked into the corners of the workspace" (§4.2.3).  If the reversed path does not
///    meet the boundary within `horizon` [s], the point at `horizon` is returned.
///
/// A still motion (a = b = ω = 0), a zero velocity at the centre, or a centre outside the
/// polygon gives the centre.  Real-time safe: no allocation, no exceptions, loops bounded
/// by N.
#include "hexplorer/gait/support_velocity.hpp"
#include "hexplorer/gait/temporal_margin.hpp"
#include "hexplorer/kinematics/workspace.hpp"

namespace hexplorer::gait {

enum class FootholdMethod {
  kCircle,  ///< Yoneda's circle of radius `circle_radius` about the centre (§3.1.6)
  kMargin,  ///< the margin under −I(t) from the centre (§4.2.3)
};

/// Yoneda's circle foothold: centre − r v̂ [m] (see the file comment).
template <typename S>
Vec2<S> circle_foothold(const FootMotionTpl<S>& m, const Vec2<S>& centre, S circle_radius) {
  using std::sqrt;
  const Vec2<S> v = foot_velocity_at(m, centre);
  const S speed2 = v.squaredNorm();
  if (!(value_of(speed2) > 0.0)) return centre;
  return centre - (circle_radius / sqrt(speed2)) * v;
}

/// The thesis's foothold: where the reversed path from `centre` meets the polygon's
/// boundary [m] (see the file comment).
template <typename S, int N>
Vec2<S> margin_foothold(MarginMethod margin_method, const FootMotionTpl<S>& m,
                        const WorkspacePolygonTpl<S, N>& poly, const Vec2<S>& centre, S horizon) {
  if (is_still(m)) return centre;
  const FootMotionTpl<S> reversed = reversed_motion(m);                      // −I(t)
  const MarginResultTpl<S> r = temporal_margin(margin_method, reversed, poly, centre, horizon);
  if (r.outside) return centre;
  return margin_path_position(margin_method, reversed, centre, r.t);
}

/// The foothold (x, z) [m] in {L_i} for the next support phase of motion `m`.
/// `centre` [m]: the workspace centre (e.g. `poly.centre`); `circle_radius` [m]: Yoneda's
/// radius (kCircle only); `horizon` [s]: the margin's cap (kMargin only).
template <typename S, int N>
Vec2<S> select_foothold(FootholdMethod method, MarginMethod margin_method,
                        const FootMotionTpl<S>& m, const WorkspacePolygonTpl<S, N>& poly,
                        const Vec2<S>& centre, S circle_radius, S horizon) {
  if (method == FootholdMethod::kCircle) return circle_foothold(m, centre, circle_radius);
  return margin_foothold(margin_method, m, poly, centre, horizon);
}

}  // namespace hexplorer::gait
