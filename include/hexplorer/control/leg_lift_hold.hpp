#pragma once
/// \file leg_lift_hold.hpp
/// The lift hold, the leg node's half (thesis §3.1.5 eq. 3.21, §3.2 late touch-down; the
/// brain's half is brain_lift_permit.hpp): a lift-off waits for the feet that must carry
/// the body without this one.  Eq. 3.21 makes a leg a transfer leg the moment φ_L passes
/// β, whatever the other feet are doing; the gait plans the lander's touch-down before it
/// (touchdown_phase), but a late foot (§3.2) is still coming down, and a leg that lifts
/// then leaves the polygon short a foot.  So at a broadcast that turns this leg from
/// support to transfer, if the brain's last "send update" has its lift-permit bit clear,
/// the leg holds: its foot stays in support (eq. 3.26 with the height loop, the ground
/// search, the support step's joint-range guard) while φ runs on.  It lifts at the first
/// tick the bit is set — the transfer then starts from where the foot is, at the transfer
/// phase φ has reached (gait::leg_gait_delayed_lift_off) — or when the hold runs out:
/// after `lift_hold_time`, or once φ_T passes `lift_hold_phase` (what is left of the
/// transfer must still bring the foot to its foothold).  Run out, the leg lifts anyway:
/// the permit is the brain's view one tick old, the leg's foot is heading for the edge of
/// its workspace, and the brain's support watch halts the robot if the polygon stays lost
/// (brain_support_watch.hpp).  The hold never starts where there is no ground to wait for
/// (on a stand), nor without a bound (lift_hold_time 0), nor in a reversed cycle.
/// Real-time safe: no allocation, a fixed number of bins.
#include <cstddef>

#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/gait/leg_gait.hpp"

namespace hexplorer::control::detail_node {

/// Whether lift-offs may be held at all.
inline bool lift_hold_enabled(const LegNodeConfig& c) noexcept {
  return c.expect_ground_contact && c.lift_hold_time > 0.0;
}

/// Records the hold of one lift-off, `duration` in all (`expired`: a bound released it).
inline void lift_hold_record(LiftHoldStats& s, double duration, bool expired) noexcept {
  ++s.count;
  if (expired) ++s.expired;
  s.total += duration;
  if (duration > s.longest) s.longest = duration;
  std::size_t b = 0;
  while (b < LiftHoldStats::kBinEdges.size() && duration > LiftHoldStats::kBinEdges[b] + 1e-9) ++b;
  ++s.bins[b];
}

/// A foot late to the ground, where the lift hold looks (walking on the ground, forward): a
/// transfer whose trajectory has run to its end on the foothold (φ_T ≥ touchdown_phase)
/// with the foot neither there nor on the ground, or a support begun with the foot still in
/// the air (late touch-down, leg_walking.hpp).  Its lateness holds φ as a held lift-off does
/// (§3.2: φ advances for an early touch-down; for a late one it waits), so the legs due to
/// lift next wait with it instead of lifting off a polygon short of it.
inline bool landing_late(const LegNodeModel& m, const LegNodeState& st, bool contact) noexcept {
  if (!lift_hold_enabled(m.config) || contact || st.gait.direction < 0) return false;
  const gait::LegGaitState& g = st.gait;
  if (!g.phase.support) return !st.lift_armed && !g.arrived && !(g.phase.phi_T < m.gait.touchdown_phase);
  return !st.velocity_controlled && st.transfer_target_valid &&
         st.kin.p_LegFoot(1) > m.gait.y_support - g.I.heave + m.gait.early_touchdown_height;
}

/// The lift-off is over (the foot left the ground, or the leg is a support leg again): its
/// hold, if any, goes into the tally.
inline void lift_hold_finish(LegNodeState& st) noexcept {
  if (st.lift_armed && st.lift_hold_elapsed > 0.0)
    lift_hold_record(st.lift_holds, st.lift_hold_elapsed, st.lift_hold_expired);
  st.lift_armed = st.lift_hold = st.lift_hold_expired = false;
  st.lift_hold_elapsed = 0.0;
}

/// At a broadcast, after the gait step: a lift-off on schedule (`was_support`, the leg a
/// support leg before it, now a transfer leg, forward) arms the hold — it holds at once
/// without the brain's permit; a broadcast that makes the leg a support leg again ends it
/// (it never lifted).
inline void lift_hold_at_broadcast(const LegNodeModel& m, LegNodeState& st, bool was_support) noexcept {
  const gait::LegGaitState& g = st.gait;
  if (st.lift_armed && (g.phase.support || g.direction < 0)) {
    lift_hold_finish(st);
    return;
  }
  if (st.lift_armed || !lift_hold_enabled(m.config)) return;
  if (was_support && !g.phase.support && g.direction > 0) {
    st.lift_armed = true;
    st.lift_hold_elapsed = 0.0;
    st.lift_hold_expired = false;
    st.lift_hold = !st.lift_permitted;
  }
}

/// One walking tick of an armed lift-off, `since` seconds after the last broadcast, with the
/// foot's switch `contact`: true while the leg holds (the tick is a support tick); false
/// while it lifts.  A held leg lifts once the permit comes or a bound runs out (the transfer
/// restarted from the foot); a lifting foot still on the ground whose permit is withdrawn
/// holds again, within the same bounds (the time counts from the lift-off on schedule).  The
/// lift-off is over once the lifting foot's switch opens.
inline bool lift_hold_step(const LegNodeModel& m, LegNodeState& st, double since, double dt, bool contact) noexcept {
  if (!st.lift_armed) return false;
  if (!st.lift_hold && !contact) {
    lift_hold_finish(st);
    return false;
  }
  const double phi_T = gait::extrapolated_transfer_phase(st.gait, since);
  const bool out = st.lift_hold_elapsed + dt > m.config.lift_hold_time + 1e-9 || phi_T > m.config.lift_hold_phase;
  if (st.lift_hold) {
    if (st.lift_permitted || out) {
      st.lift_hold = false;
      if (!st.lift_permitted) st.lift_hold_expired = true;
      gait::leg_gait_delayed_lift_off(m.gait, st.gait, st.kin.p_LegFoot, since);
      return false;
    }
  } else if (st.lift_permitted || out) {
    return false;
  }
  st.lift_hold = true;
  st.lift_hold_elapsed += dt;
  return true;
}

}  // namespace hexplorer::control::detail_node
