#pragma once
/// \file leg_node_state.hpp
/// What a leg node holds: its mutable state (`LegNodeState`; the model is
/// leg_node_model.hpp's), the reset to power-on, and the few helpers every mode uses
/// (time between stamps, the braked command, entering a mode).  Real-time safe.
#include <array>
#include <cstdint>

#include "hexplorer/control/encoder_watch.hpp"
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/velocity_estimator.hpp"
#include "hexplorer/control/velocity_pi.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/hal/clock.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::control {

enum class HomingStage : std::uint8_t { kEStopReset, kScrews, kHipRetract, kHipProtract };

/// Mutable state of one leg node.  The encoder watch's state is its base, so the watch's
/// fields read as the node's (`st.edge_reach_peak`).
/// The lift holds of one leg: how many, how long, how many ran out of their bound.
struct LiftHoldStats {
  /// Upper edges of the duration bins [s]; the last bin is everything longer.
  static constexpr std::array<double, 6> kBinEdges{0.01, 0.02, 0.05, 0.1, 0.2, 0.5};
  std::uint32_t count = 0;    ///< lift-offs that held
  std::uint32_t expired = 0;  ///< of those, released by a bound with the permit still clear
  double total = 0.0;         ///< summed duration [s]
  double longest = 0.0;       ///< [s]
  std::array<std::uint32_t, kBinEdges.size() + 1> bins{};  ///< durations ≤ each edge, then longer
};

struct LegNodeState : EncoderWatchState {
  LegMode mode = LegMode::kUnhomed;
  // The fault (kFaulted) or the reason of a halt (kHalted).
  FaultReason fault = FaultReason::kNone;
  FaultDetail fault_detail = FaultDetail::kNone;
  std::uint8_t fault_joint = kNoJoint;
  double fault_value = 0.0;
  hal::Time fault_time{};
  LegMode mode_at_fault = LegMode::kUnhomed;

  hal::Time now{};
  bool started = false;
  hal::Time t_mode{};              ///< entry into the current mode
  hal::Time t_stage{};             ///< entry into the current homing stage
  hal::Time t_broadcast{};         ///< receipt of the last broadcast
  hal::Time t_fault_sent{}, t_heartbeat{};

  // Homing.
  HomingStage stage = HomingStage::kEStopReset;
  std::array<bool, 2> screw_done{};
  std::array<double, 3> home_count{};  ///< count at the switch {L1, L2 under; hip over}
  double hip_under_count = 0.0;
  double homing_duration = 0.0;        ///< [s]
  double hip_span = 0.0;               ///< measured [rad]
  bool homed = false;

  // Estimation and kinematics.
  std::array<EdgeKalmanState, 3> estimator{};
  std::array<double, 3> v_meas{};  ///< [unit/s]
  JointCoords q{};
  LegKinematicState kin{};

  // Control.
  std::array<VelocityPiState, 3> vpi{};
  std::array<PositionPiState, 3> ppi{};
  bool velocity_controlled = false;  ///< the last walking tick used velocity control
  /// Support: where the foot should be — eq. 3.26 integrated from the foot at the start of
  /// support (x, z; y is the height loop's), {L} [m].
  Vec3<double> p_support_ref = Vec3<double>::Zero();
  Vec3<double> v_LegFoot_cmd = Vec3<double>::Zero();  ///< the foot velocity commanded this tick
  Vec3<double> qdot_ref = Vec3<double>::Zero();
  JointCoords q_target{};
  /// Late touch-down (leg_walking.hpp): whether one has begun since the last transfer tick
  /// (the flag is cleared there and when the walk starts), and its target, the foothold
  /// carried with the ground since the support began, {L} [m].
  bool late_touchdown_active = false;
  Vec3<double> p_late = Vec3<double>::Zero();
  /// Lift-off unload (leg_lift_unload.hpp): the foot is unloading, for how long [s].
  bool unloading = false;
  double unload_elapsed = 0.0;
  bool transfer_target_valid = false;  ///< the last walking tick commanded a transfer target (motion.p_target)

  // Gait.
  gait::LegGaitState gait{};
  gait::LegMotionCommand motion{};
  double phi_estimate = 0.0;
  std::uint32_t last_tick = 0;
  std::uint64_t broadcasts = 0, estimates_sent = 0;

  /// The joint velocity the controller asked for this tick (0 when braked) [unit/s]: what the
  /// encoder watch judges the next tick's counts by.
  std::array<double, 3> v_reference{};

  double no_contact_time = 0.0;
  /// Ground search: how far below the support height the foot's height target is [m]
  /// (LegNodeConfig::contact_search_depth; 0 outside a search).
  double search_depth = 0.0;
  /// A light foot of the five-leg walk (leg_ground_search.hpp): whether the switch has closed
  /// in this stance, how long it has been open since [s], and the last tick's verdict.
  bool stance_loaded = false;
  double light_time = 0.0;
  bool light_foot = false;
  /// Lift hold (leg_lift_hold.hpp): the brain's last word on this leg's lift-off, whether
  /// the leg is holding past its lift-off and for how long [s], and the tally.
  bool lift_permitted = true;
  bool lift_armed = false;          ///< a lift-off on schedule whose foot has not left the ground
  bool lift_hold = false;           ///< ... held in support
  bool lift_hold_expired = false;   ///< ... and a bound released it
  double lift_hold_elapsed = 0.0;   ///< held so far since the lift-off on schedule [s]
  LiftHoldStats lift_holds{};
  std::uint8_t prev_switches = 0;
  bool estop_seen = false;
  hal::LegCommands commands{};  ///< what the last update returned
  std::uint32_t heartbeat_counter = 0;
  std::uint64_t ticks = 0;

  // The five-leg transition (leg_transition.hpp).
  double last_alpha = 0.0;  ///< α of the last broadcast [rad]
  int parked_leg = 0;       ///< the leg the gait walks without (0: six legs); picks the model (LegNode)
  int parked_sense = 1;     ///< the five-leg ring's sense σ for that leg
  std::uint32_t pause_tick = 0;  ///< the pause's ModeChangeMsg::tick: older broadcasts are stale
  bool transition_down = false;  ///< paused or stepping: the foot is down, braked
  double transition_contact_time = 0.0;  ///< how long its contact switch has been closed [s]
  Vec3<double> transition_from = Vec3<double>::Zero(), transition_via = Vec3<double>::Zero(),
               transition_to = Vec3<double>::Zero();  ///< the move's path, {L} [m]
  double transition_s = 0.0;         ///< its progress (stepping: [0, 1]; parking: metres)
  double transition_duration = 0.0;  ///< a step's duration [s]
};

namespace detail_node {

inline double seconds_between(hal::Time a, hal::Time b) noexcept { return hal::to_seconds(b - a); }

inline hal::LegCommands braked() noexcept {
  hal::LegCommands c;
  c.brake = true;
  return c;
}

inline void enter(LegNodeState& st, LegMode mode) noexcept {
  st.mode = mode;
  st.t_mode = st.now;
}

}  // namespace detail_node

/// Resets the node to power-on (UNHOMED, braked).
inline void leg_node_reset(const LegNodeModel& m, LegNodeState& st) noexcept {
  st = LegNodeState{};
  reset_to_home(m.geometry, st.kin);
  st.commands = detail_node::braked();
}

}  // namespace hexplorer::control
