#pragma once
/// \file leg_lift_unload.hpp
/// The lift-off's unload (thesis §3.2, §5.2.1–§5.2.2; walking on the ground).  A foot carries
/// its share of the body on the foot spring (the contact switch's preload and stiffness,
/// robot description): under a third of the robot's weight the spring is compressed by
/// about a centimetre, and the foot stays on the ground, loaded, until its leg has risen
/// that far.  The transfer trajectory starts at rest in {L} (§5.2.2: x, z held at the
/// lift-off point while the foot rises), so meanwhile the foot holds the body fixed to the
/// ground: the body stops, and the feet that have just taken over slide under their support
/// stroke.  So a lift-off on schedule (φ_L passing β, eq. 3.21) whose foot's switch is closed
/// first unloads the foot: the leg stays under the support step's velocity control — eq. 3.26
/// at its ground point with the support's position feedback, so the foot moves with the
/// ground — and the foot rises at `lift_unload_rate` until its switch opens; the transfer
/// then starts from where the foot is, at the transfer phase φ has reached
/// (gait::leg_gait_delayed_lift_off).  Bounded: at most `lift_unload_time`, and while φ_T ≤
/// `lift_unload_phase` (the rest of the transfer must still bring the foot to its foothold);
/// run out, the transfer starts from the foot anyway.  Not on a stand (no ground), nor in a
/// reversed cycle, nor for a lift-off held for the brain's permit (leg_lift_hold.hpp: the
/// hold restarts the transfer from the foot itself).
///
/// Only where the transfer has time to spare (ground_carry, with the late touch-down's
/// landing carried with the ground, leg_walking.hpp): the unload takes up to
/// `lift_unload_time` and U × that much extra travel out of the transfer, and a landing
/// carried with the ground lands behind its foothold; near the gait's limit (β → ½, eq. 3.12)
/// the transfers already run the screws at their position loops' cap, the next strokes come
/// out short, φ races and the speed governor slows the body (docs/tuning.md).
/// Real-time safe.
#include <cmath>

#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/gait/leg_gait.hpp"

namespace hexplorer::control::detail_node {

/// The broadcast's support-foot speed at this leg's workspace centre, in its two parts: the
/// translation's |v| and the turn's |ω| r, r the centre's distance from the body axis.
struct FootSpeedParts {
  double translation = 0.0, turn = 0.0;
};
inline FootSpeedParts foot_speed_parts(const LegNodeModel& m, const gait::BodyInputs& I) noexcept {
  const double r = std::hypot(m.gait.rho + m.gait.centre(0), m.gait.centre(1));
  return {std::hypot(I.vx, I.vz), std::fabs(I.wy) * r};
}

/// The duty factor the broadcast's translation alone gives: eq. 3.12, 1/β − 1 = u/U_max with
/// u = |v| + |ω| r_max, taken with the turn's share of u left out (r at this leg's workspace
/// centre), so it follows the broadcast β's own rate limit.  A pure translation's is β.
inline double translation_duty_factor(const LegNodeModel& m, const LegNodeState& st) noexcept {
  const double beta = st.gait.beta;
  const FootSpeedParts u = foot_speed_parts(m, st.gait.I);
  if (!(u.turn > 0.0) || !(beta > 0.0) || !(beta < 1.0)) return beta;
  return 1.0 / (1.0 + (1.0 / beta - 1.0) * u.translation / (u.translation + u.turn));
}

/// Whether a foot is matched to the ground's speed at lift-off (the unload) and at a late
/// touch-down (the carried landing): walking on the ground on six legs, with the
/// translation's duty factor ≥ `ground_carry_min_beta`.  The translation's, not the whole
/// command's: near the gait's limit in translation the transfers have no time to spare
/// (every foot's stroke is the command's), while a turn's strokes shrink toward the axis and
/// its feet slip most at lift-off (docs/tuning.md).  Not on five legs: more of the five-leg
/// walks halt with it.
inline bool ground_carry(const LegNodeModel& m, const LegNodeState& st) noexcept {
  return m.config.expect_ground_contact && m.gait.parked_leg == 0 &&
         !(translation_duty_factor(m, st) < m.config.ground_carry_min_beta);
}

/// Whether lift-offs unload at all.
inline bool lift_unload_enabled(const LegNodeConfig& c) noexcept {
  return c.expect_ground_contact && c.lift_unload_rate > 0.0 && c.lift_unload_time > 0.0;
}

/// How early a support foot lifts off (gait::leg_gait_step's `liftoff_lead`) [s]: where lift-offs
/// unload, `lift_unload_lead` times the share of the support motion across the leg's plane
/// (|v_z| / |v| at the workspace centre, eq. 3.26 in {L}) times the turn's share of the foot
/// speed (|ω| r / (|v| + |ω| r), r at the workspace centre).  The unload moves the foot with the
/// ground past the CWV's boundary, where the support ended.  Across the leg's plane that
/// boundary is the hip's range, and the position loops keep the hip `target_clearance` inside
/// it, a few millimetres at the foot past the CWV: a foot that unloads there meets the hip's
/// end, stops while the ground moves on, and is dragged until it leaves.  In a turn every foot
/// lifts there; lifting off that much earlier leaves the unload its room.  Not in a
/// translation, where only the legs moving across their planes would gain and the walks
/// measured did not (docs/tuning.md).
inline double liftoff_lead(const LegNodeModel& m, const LegNodeState& st) noexcept {
  if (!(m.config.lift_unload_lead > 0.0) || !lift_unload_enabled(m.config) || !ground_carry(m, st)) return 0.0;
  const gait::BodyInputs& I = st.gait.I;
  const FootSpeedParts u = foot_speed_parts(m, I);
  const Vec2<double> v = gait::foot_velocity_at(gait::foot_motion(I, m.gait.delta, m.gait.rho), m.gait.centre);
  const double speed = v.norm();
  if (!(u.turn > 0.0) || !(speed > 0.0)) return 0.0;
  const double turn_share = u.turn / (u.translation + u.turn);
  return turn_share * m.config.lift_unload_lead * std::fabs(v(1)) / speed;
}

/// At a broadcast, after the gait step and the lift hold's: a lift-off on schedule
/// (`was_support`, a support leg before it, a transfer leg now, forward) with the foot's
/// switch closed (`contact`), not held, where the foot is matched to the ground, starts the
/// unload; a broadcast that makes the leg a support leg again, or reverses the cycle, ends it.
inline void lift_unload_at_broadcast(const LegNodeModel& m, LegNodeState& st, bool was_support, bool contact) noexcept {
  const gait::LegGaitState& g = st.gait;
  if (st.unloading && (g.phase.support || g.direction < 0)) st.unloading = false;
  if (st.unloading || !lift_unload_enabled(m.config) || !ground_carry(m, st) || st.lift_hold || !contact)
    return;
  if (was_support && !g.phase.support && g.direction > 0) {
    st.unloading = true;
    st.unload_elapsed = 0.0;
  }
}

/// One walking tick of an unloading foot, `since` seconds after the last broadcast, with the
/// foot's switch `contact`: true while it unloads — `st.motion` is then the support tick's
/// (the rise in y; the support step keeps x, z on the ground point) — false once it is over
/// (the transfer restarted from the foot) or there is none.
inline bool lift_unload_step(const LegNodeModel& m, LegNodeState& st, double since, double dt, bool contact) noexcept {
  if (!st.unloading) return false;
  const gait::LegGaitState& g = st.gait;
  const double phi_T = gait::extrapolated_transfer_phase(g, since);
  if (!contact || g.phase.support || g.direction < 0 || st.unload_elapsed + dt > m.config.lift_unload_time + 1e-9 ||
      phi_T > m.config.lift_unload_phase) {
    st.unloading = false;
    gait::leg_gait_delayed_lift_off(m.gait, st.gait, st.kin.p_LegFoot, since);  // (none in support or reversed)
    return false;
  }
  st.unload_elapsed += dt;
  st.search_depth = 0.0;  // lifting: the support's ground search is over
  st.motion = gait::LegMotionCommand{};
  st.motion.v_LegFoot = Vec3<double>(0.0, m.config.lift_unload_rate, 0.0);
  return true;
}

}  // namespace hexplorer::control::detail_node
