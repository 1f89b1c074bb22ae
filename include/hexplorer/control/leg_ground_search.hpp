#pragma once
/// \file leg_ground_search.hpp
/// The ground search of a foot that should be down (thesis §3.2, a foot that loses contact
/// in support; §5.2.1, the body-height loop): while its contact switch is open the foot's
/// height target sinks below the support height at `contact_search_rate`, down to
/// `contact_search_depth` (LegNodeConfig); the depth reached is held while the switch is
/// closed again, so the foot keeps the load it found, and dropped at lift-off.  A foot
/// searching with its switch open does not count as down (it bears nothing the gait can
/// rely on: reported_support); a search at its full depth with the switch still open is a
/// foot without ground.
/// Real-time safe.
#include <cmath>

#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/messages.hpp"

namespace hexplorer::control::detail_node {

/// Whether the leg searches at all: only where ground is expected (not on a stand), and
/// with a depth to search.
inline bool ground_search_enabled(const LegNodeConfig& c) noexcept {
  return c.expect_ground_contact && c.contact_search_depth > 0.0;
}

/// The search depth after one tick of `dt` for a foot that should be down: deeper by
/// rate·dt while the switch is open, at most the configured depth; held while it is closed.
inline double ground_search_step(const LegNodeConfig& c, double depth, bool contact, double dt) noexcept {
  if (!ground_search_enabled(c) || contact) return depth;
  return std::fmin(c.contact_search_depth, depth + c.contact_search_rate * dt);
}

/// The search has run to its depth without closing the switch.
inline bool ground_search_exhausted(const LegNodeConfig& c, double depth, bool contact) noexcept {
  return !contact && (!ground_search_enabled(c) || depth >= c.contact_search_depth);
}

/// The vertical foot velocity of §5.2.1's height loop toward `depth` below the support
/// height y_s (heave included): k (y_s − depth − y), saturated at ±max_rate [m/s].
inline double ground_search_height_rate(double gain, double max_rate, double y_support, double depth,
                                        double y_foot) noexcept {
  const double vy = gain * (y_support - depth - y_foot);
  return std::fmax(-max_rate, std::fmin(max_rate, vy));
}

/// A light foot of the five-leg walk.  With a leg parked, when a neighbour of the gap is in
/// transfer the four feet down are the other neighbour and the leg beyond the lifted one —
/// their feet on a line close to the centre of mass — and the two far feet, which together
/// bear only W·D/L (D the centre of mass's distance from that line, L theirs), less than
/// their switches need.  A far foot that searched would push its side up about the line and
/// tip the body toward the gap: its load is set by D, not by how hard it pushes.  So a
/// support foot whose switch opens after it has closed in this stance holds its height and
/// counts as down for up to `light_foot_hold`; one that has not closed (a late touch-down, a
/// hole) or stays open longer searches as on six legs.  True while the foot is such a light foot.
inline bool light_foot_step(const LegNodeModel& m, LegNodeState& st, bool contact, double dt) noexcept {
  st.light_foot = false;
  if (contact) {
    st.stance_loaded = true;
    st.light_time = 0.0;
    return false;
  }
  if (m.gait.parked_leg == 0 || !st.stance_loaded || st.light_time + dt > m.config.light_foot_hold + 1e-9) return false;
  st.light_time += dt;
  st.light_foot = true;
  return true;
}

/// One tick of a foot that should be down: a light foot of the five-leg walk holds its depth,
/// any other searches (ground_search_step).
inline void support_ground_step(const LegNodeModel& m, LegNodeState& st, bool contact, double dt) noexcept {
  if (!light_foot_step(m, st, contact, dt)) st.search_depth = ground_search_step(m.config, st.search_depth, contact, dt);
}

/// A stance's search and light-foot record cleared: the next support searches afresh.
inline void clear_ground_search(LegNodeState& st) noexcept {
  st.search_depth = 0.0;
  st.stance_loaded = st.light_foot = false;
  st.light_time = 0.0;
}

/// What the leg reports as its support (LegStateMsg::support): walking where it searches,
/// whether its foot is down — its switch closed: a foot searching for the ground is not, a
/// transfer foot not yet lifted off is; elsewhere (on a stand, or without a search) the
/// gait's support phase.
inline bool reported_support(const LegNodeModel& m, const LegNodeState& st, bool contact) noexcept {
  // The five-leg transition (leg_transition.hpp): a paused or stepping foot is down once it
  // has landed (on the ground: its switch held closed) and is braked there — a braked foot
  // on the ground carries the body when it leans that way, though its switch may flicker
  // under a light load; a parking or parked one never.
  if (st.mode == LegMode::kPaused || st.mode == LegMode::kStepping) return st.transition_down;
  if (st.mode == LegMode::kParking || st.mode == LegMode::kParked) return false;
  if (st.mode == LegMode::kWalking && ground_search_enabled(m.config))
    return contact || (st.light_foot && st.gait.phase.support);
  return st.gait.phase.support;
}

}  // namespace hexplorer::control::detail_node
