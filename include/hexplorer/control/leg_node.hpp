#pragma once
/// \file leg_node.hpp
/// The leg node: one leg's 100 Hz state machine (thesis §5.1, Fig. 5.1; SPEC §2, §6) on a
/// `hal::LegHardwareComponent`, talking to the brain through a `Transport`.
///
///     UNHOMED --home cmd--> HOMING --ok--> HOMED --stand--> STANDING --arrived--> READY
///                             |                                                   | 1st broadcast
///                             +--fault--+                 HALTED <--halt-- WALKING <+
///                                       v                   ^ (brain's order, or no broadcast
///     any mode --fault--> FAULTED (brakes, reports, no more φ_i)   for brain_timeout)
///
/// The parts, one idea each: leg_node_model.hpp (configuration, model), leg_node_state.hpp
/// (state), encoder_watch.hpp (the dead-encoder rules), leg_homing.hpp (HOMING),
/// leg_standing.hpp (STANDING), leg_walking.hpp (WALKING: support, late touch-down,
/// transfer), leg_position_control.hpp, leg_node_reports.hpp (messages to the brain),
/// leg_faults.hpp (faulting).  This file ties them together.
///
/// Each tick: encoder counts → velocity estimates (edge-timing Kalman on all three joints,
/// velocity_estimator.hpp) → joint coordinates (the homing offsets) → forward kinematics
/// (warm start) → mode logic → PWM.  Walking: on each broadcast `leg_gait_step` and a
/// phase estimate back; between broadcasts `leg_motion_command` (leg_walking.hpp).
///
/// Faults (reason codes in messages.hpp), each braking all three motors, stopping the
/// phase estimates and reporting (FaultMsg, repeated every `fault_repeat`):
///  - the E-stop latch set (outside the reset at the start of homing);
///  - a limit switch: any in READY/WALKING; one newly reached while STANDING;
///  - an encoder (encoder_watch.hpp, `encoder_watch` to switch it off): (a) no edge although
///    bounds of the joint's motion since the last edge (the controller's velocity reference
///    and the map's speed for the PWM, through the slowest motor lag) say it must have
///    crossed `edge_watch_counts` cells, plus the backlash after a reversal — the fast rule,
///    ≈ n·res/|v|; (b) a stall rule for any speed (driven above the dead zone for
///    `encoder_stall_time`, or the map's open-loop travel past backlash + a margin).  In a
///    LOADED leg (its foot's contact switch closed) both take the map's speed less what the
///    load the joint was last seen to carry (the watch's load observer, from its edges) and
///    a further `edge_watch_load` take off it: a loaded screw or hip legitimately stalls at
///    a PWM its map says moves it, and no rule on the counts can tell that stall from a
///    dead encoder until the PWM beats the load;
///  - kinematics (kKinematics, with a FaultDetail): a joint reading more than
///    `reading_margin` outside its range (impossible: the hard stops are closer), Newton not
///    converging (the readings do not assemble), a singular Jacobian, an IK target outside
///    the workspace or more than `ik_limit_tolerance` beyond a joint limit (less is
///    rounding: clamped);
///  - contact lost in support, only with `expect_ground_contact` (off on a stand: the legs
///    "swim" and contact is never expected), for φ_S inside the contact window, once the
///    foot's ground search has run to its depth without closing the switch
///    (leg_ground_search.hpp);
///  - a HAL read/write failure.
///
/// Model apart from state (`LegNodeModel` immutable, `LegNodeState` mutable).
/// `leg_node_update` is the pure step (sensors in, commands out, messages through the
/// transport); `LegNode` wraps it with the HAL read/write.  Real-time safe: no allocation,
/// no exceptions, no locks, bounded loops (message drains are bounded by the queue
/// capacity).  `make_leg_node_model` runs at configuration and may allocate.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hexplorer/control/encoder_watch.hpp"
#include "hexplorer/control/leg_faults.hpp"
#include "hexplorer/control/leg_homing.hpp"
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_reports.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/leg_position_control.hpp"
#include "hexplorer/control/leg_standing.hpp"
#include "hexplorer/control/leg_transition.hpp"
#include "hexplorer/control/leg_walking.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/control/velocity_estimator.hpp"
#include "hexplorer/hal/leg_hardware_component.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::control {
namespace detail_node {

inline void handle_messages(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                            Transport& tx, hal::LegCommands& extra) noexcept {
  const Endpoint me = leg_endpoint(m.index);
  constexpr int kMaxDrain = 16;  // ≥ the queue capacity: bounded
  for (int k = 0; k < kMaxDrain; ++k) {
    ModeChangeMsg mc{};
    if (!receive_message(tx, me, mc)) break;
    switch (mc.request) {
      case ModeRequest::kHalt:
        if (st.mode != LegMode::kFaulted && st.mode != LegMode::kHalted) {
          st.fault = FaultReason::kNone;
          enter(st, LegMode::kHalted);
        }
        break;
      case ModeRequest::kStand:
        if (st.mode == LegMode::kHomed) start_standing(m, st);
        break;
      case ModeRequest::kWalk:
        break;  // the first broadcast starts the walk
      case ModeRequest::kEStopReset:
        extra.estop_reset = true;
        break;
      case ModeRequest::kPause:
      case ModeRequest::kStep:
      case ModeRequest::kPark:
        transition_request(m, st, mc);
        break;
    }
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    HomeCommandMsg hc{};
    if (!receive_message(tx, me, hc)) break;
    if (hc.leg != m.index) continue;
    if (st.mode == LegMode::kUnhomed) start_homing(m, st);
    else if (st.homed && st.mode != LegMode::kFaulted) send_home_result(m, st, tx, true);  // a repeat
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    SendUpdateMsg su{};
    if (!receive_message(tx, me, su)) break;
    st.lift_permitted = lift_permitted(su.lift_permit, m.index);
    send_state(m, st, s, su.tick, tx);
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    HeartbeatMsg h{};
    if (!receive_message(tx, me, h)) break;  // the brain's: its liveness shows in the broadcasts
  }
  bool have = false;
  GaitBroadcastMsg b{};
  for (int k = 0; k < kMaxDrain; ++k) {
    GaitBroadcastMsg x{};
    if (!receive_message(tx, me, x)) break;
    b = x;  // only the newest matters
    have = true;
  }
  if (!have || stale_broadcast(st, b)) return;
  st.last_alpha = b.alpha;
  // A paused leg walks on with the broadcast (the five-leg gait: LegNode picks the model).
  if (st.mode == LegMode::kReady || st.mode == LegMode::kPaused) start_walking(m, st);
  if (st.mode != LegMode::kWalking) return;
  walking_broadcast_step(m, st, s, b, tx);
}

}  // namespace detail_node

/// One control tick at `now` with the sensors just read: messages in, state machine, PWM
/// out (returned; also kept in `st.commands`).  Real-time safe.
inline hal::LegCommands leg_node_update(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                        hal::Time now, Transport& tx) noexcept {
  using namespace detail_node;
  const LegNodeConfig& c = m.config;
  double dt = c.dt;
  if (st.started) {
    const double d = seconds_between(st.now, now);
    if (d > 0.0 && std::isfinite(d)) dt = d;
  } else {
    st.t_mode = now;
    st.t_heartbeat = now;
  }
  st.now = now;
  st.started = true;
  ++st.ticks;
  const double t_s = hal::to_seconds(now);

  // Encoder counts → velocity estimates (offset-free: they run before homing too).
  for (std::size_t j = 0; j < 3; ++j)
    st.v_meas[j] = edge_kalman_step(m.estimator[j], st.estimator[j], t_s, static_cast<std::int64_t>(s.counts[j]));

  // The encoder watch judges the period just ended, driven by the previous commands.  Not
  // on the faulty leg of the five-leg transition: its hip encoder is the dead one.
  if (st.mode != LegMode::kFaulted && !hip_dead(m, st)) {
    // (The breakaway band for the walking legs' position loops: transfer targets.)
    const bool position_loop = st.mode == LegMode::kWalking && !st.velocity_controlled;
    const EncoderVerdict v =
        encoder_watch_step(m.watch, st, s, st.commands, st.v_reference, position_loop, dt, c.encoder_watch);
    if (v.dead()) leg_node_fault(m, st, tx, FaultReason::kEncoder, static_cast<std::uint8_t>(v.joint), v.value);
  }

  // Joint coordinates (checked against the mechanical range) and forward kinematics (warm
  // start).
  if (st.homed) {
    joints_from_counts(m, st, s);
    const bool used = st.mode == LegMode::kStanding || st.mode == LegMode::kWalking || st.mode == LegMode::kReady ||
                      transition_mode(st.mode);
    if (readings_plausible(m, st, used, tx)) {
      const FkResult fk = forward_kinematics(m.geometry, st.q, st.kin, c.fk);
      if (!fk.converged() && used)
        leg_node_fault(m, st, tx, FaultReason::kKinematics, kNoJoint, fk.residual, FaultDetail::kFkNotConverged);
    }
  }

  hal::LegCommands extra;  // flags requested by messages (E-stop reset)
  extra.brake = true;
  if (st.mode != LegMode::kFaulted) handle_messages(m, st, s, tx, extra);
  else faulted_messages(m, st, tx);

  // Safety checks.
  check_switches(m, st, s, tx);

  // Brain link: a walking leg with no broadcast for brain_timeout halts itself.
  check_brain_link(m, st, now, tx);

  hal::LegCommands cmd = braked();
  st.v_reference = {};
  switch (st.mode) {
    case LegMode::kHoming: cmd = homing_step(m, st, s, tx); break;
    case LegMode::kStanding: cmd = standing_step(m, st, s, tx); break;
    case LegMode::kWalking: cmd = walking_step(m, st, s, dt, tx); break;
    case LegMode::kPaused:
    case LegMode::kStepping:
    case LegMode::kParking:
    case LegMode::kParked: cmd = transition_step(m, st, s, dt); break;
    default: break;  // unhomed, homed, ready, halted, faulted: braked
  }
  if (st.mode == LegMode::kFaulted || st.mode == LegMode::kHalted) cmd = braked();
  if (cmd.brake) st.v_reference = {};
  if (extra.estop_reset) cmd.estop_reset = true;

  // Reports.
  if (st.mode == LegMode::kFaulted && seconds_between(st.t_fault_sent, now) >= c.fault_repeat - 1e-9) {
    send_fault(m, st, tx);
    st.t_fault_sent = now;
  }
  if (seconds_between(st.t_heartbeat, now) >= c.heartbeat_period - 1e-9) {
    HeartbeatMsg h{};
    h.counter = st.heartbeat_counter++;
    h.source = leg_endpoint(m.index);
    h.mode = static_cast<std::uint8_t>(st.mode);
    h.fault = st.fault;
    send_message(tx, leg_endpoint(m.index), kBrainEndpoint, h);
    st.t_heartbeat = now;
  }
  st.commands = cmd;
  return cmd;
}

/// A leg node on its hardware: read → `leg_node_update` → write, once per 100 Hz tick.
/// The model, the hardware component and the transport must outlive it.
class LegNode {
 public:
  LegNode(const LegNodeModel& model, hal::LegHardwareComponent& hardware, Transport& transport) noexcept
      : model_(&model), hw_(&hardware), tx_(&transport) {
    leg_node_reset(model, state_);
  }

  /// One cycle at `now` (`period` since the last).  A failed read or write faults the leg
  /// (kHardware); the component's own error handling has braked the backend by then.
  void tick(hal::Time now, hal::Duration period) noexcept {
    const LegNodeModel& m = active_model();
    if (hw_->read(now, period, sensors_) != hal::ReturnType::kOk) {
      state_.now = now;
      leg_node_fault(m, state_, *tx_, FaultReason::kHardware);
      return;
    }
    const hal::LegCommands cmd = leg_node_update(m, state_, sensors_, now, *tx_);
    if (hw_->write(now, period, cmd) != hal::ReturnType::kOk)
      leg_node_fault(m, state_, *tx_, FaultReason::kHardware);
  }

  /// This leg's gait model with leg `parked` (1..6) out and ring sense σ = ±1 (the
  /// five-leg plan's, parked_sense σ): from a pause for that leg on the node runs on its
  /// model with this gait (leg_transition.hpp).  Not set: that pause keeps the six-leg gait.
  /// Not real time; between ticks.
  void set_five_leg_gait(int parked, int sense, const gait::LegGaitModel& gait) noexcept {
    if (parked < 1 || parked > 6) return;
    const std::size_t g = static_cast<std::size_t>(parked - 1), si = sense < 0 ? 1 : 0;
    five_gait_[g][si] = gait;
    five_set_[g][si] = true;
  }
  /// The model the node runs on now: its model, with the five-leg gait of its pause (a copy
  /// made each tick, so a model changed between steps carries over; no allocation).
  const LegNodeModel& active_model() noexcept {
    const int g = state_.parked_leg;
    if (g < 1 || g > 6) return *model_;
    const std::size_t gi = static_cast<std::size_t>(g - 1), si = state_.parked_sense < 0 ? 1 : 0;
    if (!five_set_[gi][si]) return *model_;
    five_model_ = *model_;
    five_model_.gait = five_gait_[gi][si];
    return five_model_;
  }

  /// A node that has not ticked, on a leg standing at its start pose: reads the sensors at
  /// `now` and sets the node READY as a bring-up would (leg_node_assume_standing).  False
  /// on a failed read or a start pose that does not assemble.  Not real-time.
  bool assume_standing(hal::Time now) noexcept {
    if (hw_->read(now, hal::Duration::zero(), sensors_) != hal::ReturnType::kOk) return false;
    return leg_node_assume_standing(*model_, state_, sensors_, now);
  }

  const LegNodeState& state() const noexcept { return state_; }
  LegNodeState& state() noexcept { return state_; }
  const LegNodeModel& model() const noexcept { return *model_; }
  const hal::LegSensors& sensors() const noexcept { return sensors_; }

 private:
  const LegNodeModel* model_;
  hal::LegHardwareComponent* hw_;
  Transport* tx_;
  std::array<std::array<gait::LegGaitModel, 2>, 6> five_gait_{};  ///< [parked − 1][σ < 0]
  std::array<std::array<bool, 2>, 6> five_set_{};
  LegNodeModel five_model_{};
  LegNodeState state_{};
  hal::LegSensors sensors_{};
};

}  // namespace hexplorer::control
