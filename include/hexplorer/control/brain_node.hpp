#pragma once
/// \file brain_node.hpp
/// The brain node: the robot's state machine (thesis §5.1, Fig. 5.1; SPEC §2, §6), ticked
/// at the control rate (100 Hz) with a gait round every `control_per_gait` ticks (10 Hz).
///
///     IDLE --home--> HOMING (legs one at a time, §5.1) --all homed--> STANDING (all legs to
///     the start pose) --all ready--> READY --walk--> WALKING
///     any mode --a leg fault report, a silent leg, no answer--> HALTED (terminal)
///
/// A gait round n (one "gait cycle" here: the 10 Hz broadcast → collect iteration, NOT a
/// kinematic cycle of φ, which lasts seconds to minutes at walking speeds):
///   t_n            brain_step → broadcast {I, α, β, φ, tick n} to all legs;
///   t_n + deadline the round closes: the estimates φ_i answering tick n that arrived
///                  count (`brain_collect` with the valid mask: max φ_i); a leg without
///                  one has missed the round.  The brain never waits past the deadline.
/// A leg is SILENT when it missed `max_missed_rounds` (2) consecutive rounds: the brain
/// halts at the deadline of the second, i.e. 2 rounds after the leg's last estimate at
/// most: ≤ (max_missed_rounds − 1)·T + deadline after the first unanswered broadcast
/// (150 ms with T = 100 ms, deadline 50 ms), ≤ max_missed_rounds·T + deadline (250 ms)
/// after its last estimate.  One lost broadcast or estimate is tolerated (the leg
/// extrapolates φ; the round takes the max of the others).  Faster, while walking: the
/// brain asks every leg for its state each tick and halts on a leg unheard from for
/// `silent_timeout` (60 ms; BrainNodeConfig), ≤ 80 ms after the leg's last message.
///
/// Safe halt: on a leg's fault report (FaultMsg, any mode), a silent leg, a leg that does
/// not finish homing or standing in time, or a failed homing, the brain sends
/// ModeChange{kHalt} to all legs at once and repeats it every `halt_resend` (a lost halt
/// frame is not fatal; a walking leg also halts itself after `brain_timeout` without
/// broadcasts).  Legs brake all three motors on receipt — the lead screws self-lock, so
/// support feet hold.  Latency: the fault report is read on the next brain tick and the
/// legs brake on their tick after that: ≤ 2 control periods (20 ms) after the faulting
/// leg's tick.  `BrainNodeState::halt` names the leg, the reason and the joint.
///
/// Walking on the ground the brain also watches the support (brain_support_watch.hpp) and
/// sends each tick which legs may lift off (brain_lift_permit.hpp; the leg's half:
/// leg_lift_hold.hpp); a round in which a leg holds its lift-off advances φ no further than
/// that leg's estimate (hold_phase).
///
/// Real-time safe: no allocation, no exceptions, no locks, bounded loops.
#include <array>
#include <cstdint>
#include <optional>

#include "hexplorer/control/brain_lift_permit.hpp"
#include "hexplorer/control/brain_support_watch.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/gait/brain.hpp"
#include "hexplorer/hal/clock.hpp"
#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer::control {

enum class BrainMode : std::uint8_t { kIdle = 0, kHoming, kStanding, kReady, kWalking, kHalted };

constexpr const char* to_string(BrainMode m) noexcept {
  switch (m) {
    case BrainMode::kIdle: return "idle";
    case BrainMode::kHoming: return "homing";
    case BrainMode::kStanding: return "standing";
    case BrainMode::kReady: return "ready";
    case BrainMode::kWalking: return "walking";
    case BrainMode::kHalted: return "halted";
  }
  return "?";
}

struct BrainNodeConfig {
  double control_dt = 0.01;      ///< brain tick [s]
  int control_per_gait = 10;     ///< ticks per gait round (10 Hz)
  double collect_deadline = 0.05;  ///< round closes this long after its broadcast [s]
  int max_missed_rounds = 2;     ///< consecutive rounds without an estimate → silent
  double homing_timeout = 60.0;  ///< one leg's homing [s]
  double home_resend = 1.0;      ///< home command repeat while waiting [s]
  double stand_timeout = 30.0;   ///< all legs to the start pose [s]
  double halt_resend = 0.1;      ///< halt repeat [s]
  double heartbeat_period = 0.1;
  /// Walking: the brain asks every leg for its state each tick ("send update", §5.1, 100 Hz)
  /// and a leg it has not heard from for this long is silent [s] (≤ 0: only the rounds
  /// decide).  Five unanswered requests: one lost frame is routine on a busy bus, five in a
  /// row are a dead board; the halt comes ≤ silent_timeout + two ticks after the leg's last
  /// word, within the 100 ms allowed for telling a dead board (docs/can-protocol.md).
  double silent_timeout = 0.06;
  /// Walking on the ground (false on a stand: no foot is down there): the brain halts on a
  /// loss of support (brain_support_watch.hpp).
  bool expect_ground_contact = false;
  /// How long S_M < 0, or fewer than 3 feet down, must last before the halt [s].  Range
  /// [0, 1]: longer than a switch flicker at a hand-over (one or two 10 ms ticks) and the
  /// few ticks a searching foot takes to close its switch, short against the ≈ 0.3 s a
  /// statically unstable body takes to tip onto a transfer foot.  Values tried: docs/tuning.md.
  double support_debounce = 0.1;
  /// Walking on the ground: a leg may lift off only while the feet down without it (and
  /// without the others about to lift) keep S_M above this (brain_lift_permit.hpp; the
  /// mask rides on each tick's "send update").  Range [0, 0.5): 0.5 is a tripod's S_M on
  /// its nominal footholds, the least a wave gait plans for.  Values tried: docs/tuning.md.
  double lift_margin = 0.05;
};

struct BrainNodeModel {
  gait::BrainModel brain;
  BrainNodeConfig config;
  BrainLegFrames legs{};  ///< for the support watch (brain_leg_frames)
};

/// Why and when the robot halted.
struct HaltReport {
  bool halted = false;
  int leg = 0;                          ///< 1..6 (0: none)
  FaultReason reason = FaultReason::kNone;
  std::uint8_t joint = kNoJoint;
  double time = 0.0;                    ///< brain time of the halt [s]
  double leg_time = 0.0;                ///< the leg's fault time, from its report [s]
  double value = 0.0;                   ///< the leg's figure (FaultMsg::value); kSupportLost: S_M
  FaultDetail detail = FaultDetail::kNone;  ///< FaultMsg::detail
  int feet_down = 0;                    ///< kSupportLost: the feet down at the halt
};

struct BrainNodeState {
  BrainMode mode = BrainMode::kIdle;
  gait::BrainState gait{};
  bool home_requested = false, walk_requested = false;
  hal::Time now{};
  bool started = false;
  std::uint64_t ticks = 0;
  // Homing / standing.
  LegNumber homing_leg = LegNumber(1);  ///< the leg being homed (kHoming)
  hal::Time t_mode{}, t_leg{}, t_sent{};
  std::array<bool, 6> homed{}, ready{};
  std::array<HomeResultMsg, 6> home_results{};
  // Gait rounds.
  bool round_open = false;
  std::uint32_t round_tick = 0;
  hal::Time t_round{}, t_next_round{};
  std::array<double, 6> estimate{};
  std::array<bool, 6> got{};
  std::array<bool, 6> holding{};  ///< the estimate came from a leg holding its lift-off
  std::array<int, 6> missed{};
  std::uint64_t rounds = 0, estimates_missed = 0;
  // Leg reports.
  std::array<LegStateMsg, 6> leg_state{};
  std::array<bool, 6> estop{};
  std::array<hal::Time, 6> last_heard{};
  HaltReport halt{};
  SupportWatchState support{};  ///< while walking on the ground (BrainNodeConfig::expect_ground_contact)
  std::uint8_t lift_permit = kLiftPermitAll;  ///< the mask sent with this tick's "send update"
  hal::Time t_halt_sent{}, t_heartbeat{};
  std::uint32_t heartbeat_counter = 0;
};

inline void brain_node_reset(const BrainNodeModel& m, BrainNodeState& st) noexcept {
  st = BrainNodeState{};
  gait::brain_reset(m.brain, st.gait);
}
/// The operator's requests (the thesis's GUI): home all legs; walk once ready.
inline void brain_node_request_home(BrainNodeState& st) noexcept { st.home_requested = true; }
inline void brain_node_request_walk(BrainNodeState& st) noexcept { st.walk_requested = true; }

/// The brain a bring-up leaves behind, set directly: every leg homed (at zero homing time)
/// and ready, the brain READY at `now`; with a walk requested it walks on its next tick.
/// For a runtime whose legs were set standing (RobotRuntime::assume_standing).
inline void brain_node_assume_ready(BrainNodeState& st, hal::Time now) noexcept {
  st.started = true;
  st.now = now;
  st.t_mode = st.t_leg = st.t_sent = st.t_heartbeat = now;
  st.home_requested = true;
  st.homing_leg = kLegNumbers.back();
  for (LegNumber n : kLegNumbers) {
    const std::size_t k = n.slot().index();
    st.homed[k] = st.ready[k] = true;
    HomeResultMsg r{};
    r.leg = static_cast<std::uint8_t>(n.value());
    r.ok = true;
    r.joint = kNoJoint;
    st.home_results[k] = r;
    st.last_heard[k] = now;
  }
  st.mode = BrainMode::kReady;
}

namespace detail_brain {

inline double since(hal::Time a, hal::Time b) noexcept { return hal::to_seconds(b - a); }

inline void enter(BrainNodeState& st, BrainMode m) noexcept {
  st.mode = m;
  st.t_mode = st.now;
}

inline void send_halt(BrainNodeState& st, Transport& tx) noexcept {
  ModeChangeMsg mc{};
  mc.request = ModeRequest::kHalt;
  mc.leg = static_cast<std::uint8_t>(st.halt.leg);
  mc.reason = st.halt.reason;
  send_message(tx, kBrainEndpoint, kAllLegs, mc);
  st.t_halt_sent = st.now;
}

/// Halts the robot for leg `leg` (the report's number, 1..6; 0: no leg).
inline void halt(BrainNodeState& st, Transport& tx, int leg, FaultReason reason,
                 std::uint8_t joint = kNoJoint, double leg_time = 0.0, double value = 0.0,
                 FaultDetail detail = FaultDetail::kNone) noexcept {
  if (st.mode == BrainMode::kHalted) return;
  st.halt.detail = detail;
  st.halt.halted = true;
  st.halt.leg = leg;
  st.halt.reason = reason;
  st.halt.joint = joint;
  st.halt.time = hal::to_seconds(st.now);
  st.halt.leg_time = leg_time;
  st.halt.value = value;
  st.round_open = false;
  enter(st, BrainMode::kHalted);
  send_halt(st, tx);
}

/// Walking on the ground: which legs may lift off, from the legs' last reports
/// (brain_lift_permit.hpp); every leg elsewhere.
inline std::uint8_t lift_permit(const BrainNodeModel& m, const BrainNodeState& st) noexcept {
  if (!m.config.expect_ground_contact) return kLiftPermitAll;
  const double w = lift_window(st.gait.beta, m.brain.max_transfer_step, m.brain.min_phase_cap);
  return lift_permit_mask(m.legs, st.leg_state, st.gait.beta, w, m.config.lift_margin);
}

/// Walking on the ground: the support watch over the legs' last reports (all walking);
/// a halt (kSupportLost, no leg) once the support has been lost for the debounce.
inline void check_support(const BrainNodeModel& m, BrainNodeState& st, Transport& tx) noexcept {
  if (!m.config.expect_ground_contact) return;
  for (const LegStateMsg& r : st.leg_state)
    if (r.mode != LegMode::kWalking) return;  // not every leg on the walk yet (or one stopped: its own report halts)
  const SupportView v = support_view(m.legs, st.leg_state);
  if (support_watch_step(st.support, v, m.config.control_dt, m.config.support_debounce)) {
    halt(st, tx, 0, FaultReason::kSupportLost, kNoJoint, 0.0, v.margin);
    st.halt.feet_down = v.feet_down;
  }
}

inline void send_home(BrainNodeState& st, Transport& tx) noexcept {
  HomeCommandMsg h{};
  h.leg = static_cast<std::uint8_t>(st.homing_leg.value());
  send_message(tx, kBrainEndpoint, leg_endpoint(st.homing_leg), h);
  st.t_sent = st.now;
}

inline void send_stand(BrainNodeState& st, Transport& tx) noexcept {
  ModeChangeMsg mc{};
  mc.request = ModeRequest::kStand;
  send_message(tx, kBrainEndpoint, kAllLegs, mc);
  SendUpdateMsg su{};
  su.tick = static_cast<std::uint32_t>(st.ticks);
  send_message(tx, kBrainEndpoint, kAllLegs, su);
  st.t_sent = st.now;
}

/// A round in which a leg holds its lift-off (its estimate says so, leg_lift_hold.hpp) ends
/// with φ no further than that leg's estimate — the φ it was given: §3.2 advances φ for an
/// early touch-down and a leg at its boundary; a late one holds it, so the held leg's
/// transfer and every leg's schedule wait together instead of squeezing the held transfer.
inline void hold_phase(BrainNodeState& st) noexcept {
  for (std::size_t k = 0; k < 6; ++k)
    if (st.got[k] && st.holding[k] && (st.gait.direction > 0 ? st.estimate[k] < st.gait.phi : st.estimate[k] > st.gait.phi))
      st.gait.phi = st.estimate[k];
}

inline void close_round(const BrainNodeModel& m, BrainNodeState& st, Transport& tx, int max_missed) noexcept {
  st.round_open = false;
  ++st.rounds;
  for (LegSlot s : kLegSlots) {
    const std::size_t k = s.index();
    if (st.got[k]) {
      st.missed[k] = 0;
    } else {
      ++st.missed[k];
      ++st.estimates_missed;
    }
  }
  gait::brain_collect(m.brain, st.gait, st.estimate, st.got);
  if (m.config.expect_ground_contact) hold_phase(st);  // walking on the ground, as the permit
  for (LegNumber n : kLegNumbers)
    if (st.missed[n.slot().index()] >= max_missed) {
      halt(st, tx, n.value(), FaultReason::kLegSilent);
      return;
    }
}

inline void drain(BrainNodeState& st, Transport& tx) noexcept {
  constexpr int kMaxDrain = 64;  // bounded: ≥ 6 legs × the queue capacity
  for (int k = 0; k < kMaxDrain; ++k) {
    FaultMsg f{};
    if (!receive_message(tx, kBrainEndpoint, f)) break;
    if (const std::optional<LegNumber> n = leg_number(f.leg)) {
      st.last_heard[n->slot().index()] = st.now;
      halt(st, tx, n->value(), f.reason, f.joint, f.time, f.value, f.detail);
    }
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    HomeResultMsg r{};
    if (!receive_message(tx, kBrainEndpoint, r)) break;
    const std::optional<LegNumber> n = leg_number(r.leg);
    if (!n) continue;
    st.home_results[n->slot().index()] = r;
    if (st.mode != BrainMode::kHoming || *n != st.homing_leg) continue;
    if (!r.ok) {
      halt(st, tx, n->value(), r.reason, r.joint);
      continue;
    }
    st.homed[n->slot().index()] = true;
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    LegStateMsg s{};
    if (!receive_message(tx, kBrainEndpoint, s)) break;
    const std::optional<LegNumber> n = leg_number(s.leg);
    if (!n) continue;
    const std::size_t i = n->slot().index();
    st.leg_state[i] = s;
    st.last_heard[i] = st.now;
    if (s.mode == LegMode::kReady) st.ready[i] = true;
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    PhaseEstimateMsg e{};
    if (!receive_message(tx, kBrainEndpoint, e)) break;
    const std::optional<LegNumber> n = leg_number(e.leg);
    if (!n) continue;
    const std::size_t i = n->slot().index();
    st.last_heard[i] = st.now;
    if (st.round_open && e.tick == st.round_tick) {  // a late answer to an old round: ignored
      st.estimate[i] = e.phi_estimate;
      st.holding[i] = e.lift_hold;
      st.got[i] = true;
    }
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    EStopMsg e{};
    if (!receive_message(tx, kBrainEndpoint, e)) break;
    if (const std::optional<LegNumber> n = leg_number(e.leg)) st.estop[n->slot().index()] = e.latched;
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    HeartbeatMsg h{};
    if (!receive_message(tx, kBrainEndpoint, h)) break;
    if (const std::optional<LegNumber> n = leg_number(h.source)) st.last_heard[n->slot().index()] = st.now;
  }
}

}  // namespace detail_brain

/// One brain tick at `now` with the raw supervisory input `raw` (used at gait rounds).
inline void brain_node_update(const BrainNodeModel& m, BrainNodeState& st, hal::Time now,
                              const gait::BodyInputs& raw, Transport& tx) noexcept {
  using namespace detail_brain;
  const BrainNodeConfig& c = m.config;
  if (!st.started) {
    st.t_mode = now;
    st.t_heartbeat = now;
    st.started = true;
  }
  st.now = now;
  ++st.ticks;
  drain(st, tx);

  switch (st.mode) {
    case BrainMode::kIdle:
      if (st.home_requested) {
        enter(st, BrainMode::kHoming);
        st.homing_leg = kLegNumbers.front();
        st.t_leg = now;
        send_home(st, tx);
      }
      break;
    case BrainMode::kHoming:
      if (st.homed[st.homing_leg.slot().index()]) {
        if (st.homing_leg == kLegNumbers.back()) {
          enter(st, BrainMode::kStanding);
          send_stand(st, tx);
          break;
        }
        st.homing_leg = LegNumber(st.homing_leg.value() + 1);  // §5.1: one leg at a time
        st.t_leg = now;
        send_home(st, tx);
      } else if (since(st.t_leg, now) > c.homing_timeout) {
        halt(st, tx, st.homing_leg.value(), FaultReason::kLegNoAnswer);
      } else if (since(st.t_sent, now) >= c.home_resend) {
        send_home(st, tx);  // idempotent on the leg: a lost command is not fatal
      }
      break;
    case BrainMode::kStanding: {
      bool all = true;
      int first_missing = 0;
      for (LegNumber n : kLegNumbers)
        if (!st.ready[n.slot().index()]) {
          all = false;
          if (first_missing == 0) first_missing = n.value();
        }
      if (all) {
        enter(st, BrainMode::kReady);
      } else if (since(st.t_mode, now) > c.stand_timeout) {
        halt(st, tx, first_missing, FaultReason::kLegNoAnswer);
      } else if (since(st.t_sent, now) >= c.control_dt * c.control_per_gait - 1e-9) {
        send_stand(st, tx);
      }
      break;
    }
    case BrainMode::kReady:
      if (st.walk_requested) {
        enter(st, BrainMode::kWalking);
        gait::brain_reset(m.brain, st.gait);
        st.t_next_round = now;
        st.missed = {};
        st.last_heard.fill(now);  // the silence clock starts with the walk
        st.support = SupportWatchState{};
      }
      break;
    case BrainMode::kWalking:
      check_support(m, st, tx);
      if (st.mode == BrainMode::kWalking && c.silent_timeout > 0.0) {
        for (LegNumber n : kLegNumbers)
          if (since(st.last_heard[n.slot().index()], now) > c.silent_timeout + 1e-9) {
            halt(st, tx, n.value(), FaultReason::kLegSilent);
            break;
          }
        if (st.mode == BrainMode::kWalking) {
          SendUpdateMsg su{};
          su.tick = static_cast<std::uint32_t>(st.ticks);
          st.lift_permit = lift_permit(m, st);
          su.lift_permit = st.lift_permit;
          send_message(tx, kBrainEndpoint, kAllLegs, su);
        }
      }
      break;
    case BrainMode::kHalted:
      if (since(st.t_halt_sent, now) >= c.halt_resend - 1e-9) send_halt(st, tx);
      break;
  }

  if (st.mode == BrainMode::kWalking) {
    if (st.round_open && since(st.t_round, now) >= c.collect_deadline - 1e-9)
      close_round(m, st, tx, c.max_missed_rounds);
    if (st.mode == BrainMode::kWalking && now >= st.t_next_round) {
      if (st.round_open) close_round(m, st, tx, c.max_missed_rounds);  // deadline ≥ period
      if (st.mode == BrainMode::kWalking) {
        const gait::GaitBroadcast b = gait::brain_step(m.brain, st.gait, raw);
        GaitBroadcastMsg g{};
        g.vx = b.I.vx;
        g.vz = b.I.vz;
        g.wy = b.I.wy;
        g.heave = b.I.heave;
        g.alpha = b.alpha;
        g.beta = b.beta;
        g.phi = b.phi;
        g.dt = b.dt;
        g.direction = b.direction;
        g.tick = b.tick;
        send_message(tx, kBrainEndpoint, kAllLegs, g);
        st.round_open = true;
        st.round_tick = b.tick;
        st.t_round = now;
        st.got = {};
        st.holding = {};
        st.t_next_round += hal::from_seconds(c.control_dt * c.control_per_gait);
      }
    }
  }

  if (since(st.t_heartbeat, now) >= c.heartbeat_period - 1e-9) {
    HeartbeatMsg h{};
    h.counter = st.heartbeat_counter++;
    h.source = kBrainEndpoint;
    h.mode = static_cast<std::uint8_t>(st.mode);
    h.fault = st.halt.reason;
    send_message(tx, kBrainEndpoint, kAllLegs, h);
    st.t_heartbeat = now;
  }
}

}  // namespace hexplorer::control
