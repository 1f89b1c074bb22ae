#pragma once
/// \file protocol.hpp
/// The Hexplorer CAN protocol (can/hexplorer.dbc, docs/can-protocol.md): classic CAN 2.0A,
/// 11-bit identifiers, 1 Mbit/s, one brain (node 0) and six leg boards (nodes 1..6).
/// Identifiers are `base + node`; a lower identifier wins arbitration, so the E-stop
/// (0x011–0x016) and fault reports (0x021–0x026) beat everything, then the brain's mode
/// changes (0x030, which carry the safe halt), then the gait loop, the state updates,
/// homing, and the heartbeats last.
///
/// The codec is table-driven: `kMessages` lists every message with its signals exactly as
/// the DBC states them; the typed structs below (plain decoded signals in SI units) are
/// thin wrappers over `encode_values` / `decode_values`.  The structs are the codec's
/// own: mapping them to hexplorer::control's messages (messages.hpp) is the CAN
/// transport's job (the table in docs/can-protocol.md, "Mapping").
///
/// Real-time safe: header-only, no allocation, no exceptions, no locks, bounded loops.
#include <array>
#include <cmath>
#include <cstdint>

#include "hexplorer/can/frame.hpp"
#include "hexplorer/can/signal.hpp"

namespace hexplorer::can {

inline constexpr std::uint8_t kBrainNode = 0;
inline constexpr std::uint8_t kFirstLeg = 1, kLastLeg = 6;
inline constexpr std::uint8_t kAllLegsTarget = 7;  ///< SEND_UPDATE target: every leg
inline constexpr std::uint8_t kNoJoint = 0xFF;      ///< a fault / homing result naming no joint
inline constexpr int kMaxSignals = 8;               ///< signals in the largest message

enum class MessageId : std::uint8_t {
  kEStop, kFault, kModeChange, kIoCommand, kIoCounts, kIoState, kGaitInput, kGaitPhase, kGaitAux,
  kPhaseEstimate, kSendUpdate, kLegJoints, kLegFoot, kHomeCommand, kHomeResult, kHomeCounts, kJointRun, kHeartbeat,
};
inline constexpr int kNumMessages = 18;

struct MessageSpec {
  MessageId message;
  const char* name;          ///< DBC name stem (per-node copies get _LEG<n> / _BRAIN)
  std::uint16_t base_id;     ///< identifier = base_id + node
  std::uint8_t first_node;   ///< nodes that send it: first_node..last_node
  std::uint8_t last_node;
  std::uint8_t dlc;          ///< fixed payload length; any other DLC is rejected
  double rate_hz;            ///< periodic rate per sending node while walking (0: on event, or
                             ///< not sent while walking) — the bus-load budget
  double cycle_hz;           ///< periodic rate per sending node whenever it is sent periodically,
                             ///< in any configuration (0: on event) — the DBC's GenMsgCycleTime
  const SignalSpec* signals;
  std::uint8_t num_signals;
};

// ------------------------------------------------------------------ signal tables
// {name, start bit, length, signed, kind, factor, offset, min, max, has_na, unit}
// Scalings: docs/can-protocol.md explains each choice (range against resolution).
namespace signals {
using K = SignalKind;
inline constexpr double kQ20 = 9.5367431640625e-07;     ///< 2^-20 cycle (φ)
inline constexpr double kQ16 = 1.52587890625e-05;       ///< 2^-16 cycle (φ_L)

inline constexpr SignalSpec kEStop[] = {
    {"line", 0, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
    {"latched", 1, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
};
inline constexpr SignalSpec kFault[] = {
    {"reason", 0, 4, false, K::kEnum, 1, 0, 0, 12, false, ""},
    {"joint", 8, 4, false, K::kEnum, 1, 0, 0, 2, true, ""},  // 15: none
    {"mode", 12, 4, false, K::kEnum, 1, 0, 0, 11, false, ""},  // control::LegMode
    {"value", 16, 32, false, K::kFloat32, 1, 0, -3.4e38, 3.4e38, false, ""},
    {"time", 48, 16, false, K::kScaled, 0.001, 0, 0, 65.535, false, "s"},
    {"detail", 4, 4, false, K::kEnum, 1, 0, 0, 7, false, ""},  // control::FaultDetail (kKinematics; kEncoder: 7)
};
inline constexpr SignalSpec kModeChange[] = {
    {"request", 0, 8, false, K::kEnum, 1, 0, 0, 6, false, ""},  // control::ModeRequest
    {"leg", 8, 8, false, K::kEnum, 1, 0, 0, 6, false, ""},
    {"reason", 16, 8, false, K::kEnum, 1, 0, 0, 12, false, ""},
    {"tick", 24, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},  // the next broadcast's, low 8 bits
};
// Remote leg I/O (hexplorer/can/can_leg_io.hpp): a host running the leg nodes drives dumb leg boards.
// IO_CMD's node is the ADDRESSED board (the host sends it); the others are the board's.
inline constexpr SignalSpec kIoCommand[] = {
    {"pwm1", 0, 16, true, K::kScaled, 5e-05, 0, -1.6384, 1.63835, false, ""},
    {"pwm2", 16, 16, true, K::kScaled, 5e-05, 0, -1.6384, 1.63835, false, ""},
    {"pwm3", 32, 16, true, K::kScaled, 5e-05, 0, -1.6384, 1.63835, false, ""},
    {"brake", 48, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
    {"estop_reset", 49, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
    {"seq", 56, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
};
/// The low 24/24/16 bits of the encoder counts; the receiver unwraps them next to the last.
inline constexpr SignalSpec kIoCounts[] = {
    {"l1_counts", 0, 24, true, K::kScaled, 1, 0, -8388608, 8388607, false, "count"},
    {"l2_counts", 24, 24, true, K::kScaled, 1, 0, -8388608, 8388607, false, "count"},
    {"hip_counts", 48, 16, true, K::kScaled, 1, 0, -32768, 32767, false, "count"},
};
inline constexpr SignalSpec kIoState[] = {
    {"switches", 0, 7, false, K::kEnum, 1, 0, 0, 127, false, ""},
    {"brake", 7, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
    {"seq", 8, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"tick", 16, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
};
inline constexpr SignalSpec kGaitInput[] = {
    {"tick", 0, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"vx", 8, 16, true, K::kScaled, 1e-05, 0, -0.32768, 0.32767, false, "m/s"},
    {"vz", 24, 16, true, K::kScaled, 1e-05, 0, -0.32768, 0.32767, false, "m/s"},
    {"wy", 40, 16, true, K::kScaled, 0.0001, 0, -3.2768, 3.2767, false, "rad/s"},
};
inline constexpr SignalSpec kGaitPhase[] = {
    {"tick", 0, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"phi", 8, 32, true, K::kPhase, kQ20, 0, -2048, 2047.99999904633, false, "cycle"},
    {"beta", 40, 16, false, K::kScaled, 2e-05, 0, 0, 1.3107, false, ""},
    {"reversed", 56, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
};
inline constexpr SignalSpec kGaitAux[] = {
    {"tick", 0, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"alpha", 8, 16, true, K::kAngle, 0.0001, 0, -3.2768, 3.2767, false, "rad"},
    {"heave", 24, 16, true, K::kScaled, 1e-05, 0, -0.32768, 0.32767, false, "m"},
    {"dt", 40, 16, false, K::kScaled, 0.0001, 0, 0, 6.5535, false, "s"},
};
inline constexpr SignalSpec kPhaseEstimate[] = {
    {"tick", 0, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"phi", 8, 32, true, K::kPhase, kQ20, 0, -2048, 2047.99999904633, false, "cycle"},
    {"support", 40, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
    {"lift_hold", 41, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
};
inline constexpr SignalSpec kSendUpdate[] = {
    {"tick", 0, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"target", 8, 8, false, K::kEnum, 1, 0, 1, 7, false, ""},
    {"lift_permit", 16, 6, false, K::kEnum, 1, 0, 0, 63, false, ""},
};
inline constexpr SignalSpec kLegJoints[] = {
    {"L1", 0, 16, false, K::kScaled, 2e-06, 0, 0, 0.131068, true, "m"},  // 0xFFFF: n/a
    {"L2", 16, 16, false, K::kScaled, 2e-06, 0, 0, 0.131068, true, "m"},
    {"theta3", 32, 16, true, K::kScaled, 0.0001, 0, -3.2767, 3.2767, true, "rad"},  // 0x8000: n/a
    {"phi_L", 48, 16, false, K::kScaled, kQ16, 0, 0, 0.999969482421875, true, "cycle"},
};
inline constexpr SignalSpec kLegFoot[] = {
    {"x", 0, 16, true, K::kScaled, 1e-05, 0, -0.32767, 0.32767, true, "m"},
    {"y", 16, 16, true, K::kScaled, 1e-05, 0, -0.32767, 0.32767, true, "m"},
    {"z", 32, 16, true, K::kScaled, 1e-05, 0, -0.32767, 0.32767, true, "m"},
    {"tick", 48, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"switches", 56, 7, false, K::kEnum, 1, 0, 0, 127, false, ""},
    {"support", 63, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
};
inline constexpr SignalSpec kHomeCommand[] = {
    {"leg", 0, 8, false, K::kEnum, 1, 0, 1, 6, false, ""},
};
inline constexpr SignalSpec kHomeResult[] = {
    {"ok", 0, 1, false, K::kEnum, 1, 0, 0, 1, false, ""},
    {"reason", 8, 8, false, K::kEnum, 1, 0, 0, 12, false, ""},
    {"joint", 16, 8, false, K::kEnum, 1, 0, 0, 2, true, ""},  // 255: none
    {"duration", 24, 16, false, K::kScaled, 0.01, 0, 0, 655.35, false, "s"},
    {"hip_span", 40, 16, false, K::kScaled, 0.0001, 0, 0, 6.5535, false, "rad"},
};
inline constexpr SignalSpec kHomeCounts[] = {
    {"l1_counts", 0, 24, true, K::kScaled, 1, 0, -8388608, 8388607, false, "count"},
    {"l2_counts", 24, 24, true, K::kScaled, 1, 0, -8388608, 8388607, false, "count"},
    {"hip_counts", 48, 16, true, K::kScaled, 1, 0, -32768, 32767, false, "count"},
};
/// The open-loop calibration sample (thesis §5.2.1; docs/calibration.md): the raw count read
/// and the duty applied from then on, 100 Hz, only while the leg runs an open-loop joint run
/// with the gait stopped.  `count` is the full 32-bit encoder count (HOME_COUNTS' 24 bits
/// would wrap on long screw runs); `pwm` in steps of 1/20000 duty.
inline constexpr SignalSpec kJointRun[] = {
    {"count", 0, 32, true, K::kScaled, 1, 0, -2147483648.0, 2147483647.0, false, "count"},
    {"pwm", 32, 16, true, K::kScaled, 5e-05, 0, -1.6384, 1.63835, false, ""},
    {"joint", 48, 2, false, K::kEnum, 1, 0, 0, 2, false, ""},
    {"tick", 56, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
};
inline constexpr SignalSpec kHeartbeat[] = {
    {"counter", 0, 16, false, K::kEnum, 1, 0, 0, 65535, false, ""},
    {"mode", 16, 8, false, K::kEnum, 1, 0, 0, 255, false, ""},
    {"fault", 24, 8, false, K::kEnum, 1, 0, 0, 12, false, ""},
};
template <std::size_t N>
constexpr std::uint8_t count(const SignalSpec (&)[N]) noexcept { return static_cast<std::uint8_t>(N); }
}  // namespace signals

/// Every message, in identifier (= priority) order.
inline constexpr std::array<MessageSpec, kNumMessages> kMessages{{
    {MessageId::kEStop, "ESTOP", 0x010, 1, 6, 1, 0, 0, signals::kEStop, signals::count(signals::kEStop)},
    {MessageId::kFault, "FAULT", 0x020, 1, 6, 8, 0, 0, signals::kFault, signals::count(signals::kFault)},
    {MessageId::kModeChange, "MODE_CHANGE", 0x030, 0, 0, 4, 0, 0, signals::kModeChange,
     signals::count(signals::kModeChange)},
    // remote leg I/O: rate 0 in the walking budget — it replaces the gait traffic (a host
    // runs the nodes); its own budget is io_bits_per_second(), at the leg nodes' 100 Hz
    {MessageId::kIoCommand, "IO_CMD", 0x0C0, 1, 6, 8, 0, 100, signals::kIoCommand,
     signals::count(signals::kIoCommand)},
    {MessageId::kIoCounts, "IO_COUNTS", 0x0D0, 1, 6, 8, 0, 100, signals::kIoCounts,
     signals::count(signals::kIoCounts)},
    {MessageId::kIoState, "IO_STATE", 0x0E0, 1, 6, 3, 0, 100, signals::kIoState,
     signals::count(signals::kIoState)},
    {MessageId::kGaitInput, "GAIT_INPUT", 0x100, 0, 0, 7, 10, 10, signals::kGaitInput,
     signals::count(signals::kGaitInput)},
    {MessageId::kGaitPhase, "GAIT_PHASE", 0x101, 0, 0, 8, 10, 10, signals::kGaitPhase,
     signals::count(signals::kGaitPhase)},
    {MessageId::kGaitAux, "GAIT_AUX", 0x102, 0, 0, 7, 10, 10, signals::kGaitAux,
     signals::count(signals::kGaitAux)},
    {MessageId::kPhaseEstimate, "PHASE_EST", 0x110, 1, 6, 6, 10, 10, signals::kPhaseEstimate,
     signals::count(signals::kPhaseEstimate)},
    {MessageId::kSendUpdate, "SEND_UPDATE", 0x180, 0, 0, 3, 100, 100, signals::kSendUpdate,
     signals::count(signals::kSendUpdate)},
    {MessageId::kLegJoints, "LEG_JOINTS", 0x200, 1, 6, 8, 100, 100, signals::kLegJoints,
     signals::count(signals::kLegJoints)},
    {MessageId::kLegFoot, "LEG_FOOT", 0x210, 1, 6, 8, 100, 100, signals::kLegFoot,
     signals::count(signals::kLegFoot)},
    {MessageId::kHomeCommand, "HOME_CMD", 0x300, 0, 0, 1, 0, 0, signals::kHomeCommand,
     signals::count(signals::kHomeCommand)},
    {MessageId::kHomeResult, "HOME_RESULT", 0x310, 1, 6, 7, 0, 0, signals::kHomeResult,
     signals::count(signals::kHomeResult)},
    {MessageId::kHomeCounts, "HOME_COUNTS", 0x320, 1, 6, 8, 0, 0, signals::kHomeCounts,
     signals::count(signals::kHomeCounts)},
    // rate 0: not in the walking budget — sent only during open-loop runs, gait stopped,
    // then at the leg nodes' 100 Hz
    {MessageId::kJointRun, "JOINT_RUN", 0x340, 1, 6, 8, 0, 100, signals::kJointRun,
     signals::count(signals::kJointRun)},
    {MessageId::kHeartbeat, "HEARTBEAT", 0x700, 0, 6, 4, 10, 10, signals::kHeartbeat,
     signals::count(signals::kHeartbeat)},
}};

constexpr const MessageSpec& spec(MessageId m) noexcept { return kMessages[static_cast<std::size_t>(m)]; }

/// The cycle time [ms] of a message sent periodically (the DBC's GenMsgCycleTime), 0 for
/// one sent on event.
constexpr int cycle_time_ms(const MessageSpec& m) noexcept {
  return m.cycle_hz > 0 ? static_cast<int>(1000.0 / m.cycle_hz + 0.5) : 0;
}

/// Identifier of message `m` sent by `node` (the caller checks the node range).
constexpr std::uint16_t can_id(MessageId m, std::uint8_t node) noexcept {
  return static_cast<std::uint16_t>(spec(m).base_id + node);
}

/// The message an identifier belongs to and its sending node; nullptr when none.
constexpr const MessageSpec* find_message(std::uint16_t id, std::uint8_t& node) noexcept {
  for (const MessageSpec& m : kMessages) {
    if (id >= m.base_id + m.first_node && id <= m.base_id + m.last_node) {
      node = static_cast<std::uint8_t>(id - m.base_id);
      return &m;
    }
  }
  return nullptr;
}

// ------------------------------------------------------------------ generic codec

/// Encodes `values` (one per signal of `m`, in table order, physical units) as the frame
/// sent by `node`.  On kInvalidValue `out` is left untouched.
inline Status encode_values(const MessageSpec& m, std::uint8_t node, const double* values, Frame& out) noexcept {
  if (node < m.first_node || node > m.last_node) return Status::kInvalidValue;
  std::uint64_t word = 0;
  Status result = Status::kOk;
  for (std::uint8_t i = 0; i < m.num_signals; ++i) {
    const Status s = encode_signal(m.signals[i], values[i], word);
    if (!ok(s)) return s;
    if (s == Status::kSaturated) result = s;
  }
  out = Frame{};
  out.id = static_cast<std::uint16_t>(m.base_id + node);
  out.dlc = m.dlc;
  set_payload_word(out, word);
  return result;
}

/// Decodes any protocol frame: its message, sending node and signal values (at least
/// kMaxSignals doubles).  Bytes beyond the DLC are ignored; unused bits are not checked.
inline Status decode_values(const Frame& f, const MessageSpec*& m, std::uint8_t& node, double* values) noexcept {
  m = find_message(f.id, node);
  if (m == nullptr) return Status::kUnknownId;
  if (f.dlc != m->dlc) return Status::kBadLength;
  Frame clean = f;
  for (int i = f.dlc; i < kMaxDlc; ++i) clean.data[static_cast<std::size_t>(i)] = 0;
  const std::uint64_t word = payload_word(clean);
  for (std::uint8_t i = 0; i < m->num_signals; ++i) {
    const Status s = decode_signal(m->signals[i], word, values[i]);
    if (s != Status::kOk) return s;
  }
  return Status::kOk;
}

namespace detail {
inline Status decode_as(MessageId want, const Frame& f, std::uint8_t& node, double* v) noexcept {
  const MessageSpec* m = nullptr;
  const Status s = decode_values(f, m, node, v);
  if (m != nullptr && m->message != want) return Status::kWrongMessage;
  return s;
}
constexpr double b(bool x) noexcept { return x ? 1.0 : 0.0; }
constexpr double u(std::uint32_t x) noexcept { return static_cast<double>(x); }
template <typename T>
constexpr T to(double x) noexcept { return static_cast<T>(x); }
inline double joint_out(std::uint8_t j, double none) noexcept { return j == kNoJoint ? none : u(j); }
inline std::uint8_t joint_in(double v, double none) noexcept {
  return v == none ? kNoJoint : static_cast<std::uint8_t>(v);
}
}  // namespace detail

// ------------------------------------------------------------------ typed messages
// Plain decoded signals, SI units.  Enumerations travel as their numbers (the codes of
// hexplorer::control's FaultReason, LegMode and ModeRequest; docs/can-protocol.md).

/// ESTOP_LEGn (leg → all): the E-stop line / latch of leg n changed.
struct EStop { std::uint8_t leg = 1; bool line = false; bool latched = false; };
/// FAULT_LEGn (leg → brain).  `time` is the leg's HAL time modulo 65.536 s, 1 ms steps.
struct Fault {
  std::uint8_t leg = 1, reason = 0, joint = kNoJoint, mode = 0;
  float value = 0;  ///< a figure for the report (IEEE single: its unit depends on the reason)
  double time = 0;  ///< [s]
  std::uint8_t detail = 0;  ///< control::FaultDetail: which computation failed (kKinematics), or 7 (kEncoder told by a limit switch)
};
/// MODE_CHANGE (brain → legs): stand/walk/halt/E-stop reset, the five-leg transition's
/// pause/step/park; the leg at fault (or to step, to park) and why; the low 8 bits of the
/// gait tick the brain broadcasts next (a leg in the transition takes no older broadcast).
struct ModeChange { std::uint8_t request = 0, leg = 0, reason = 0, tick = 0; };
/// GAIT_INPUT (brain → legs, 10 Hz): the filtered input I (eq. 3.1), horizontal part.
struct GaitInput { std::uint8_t tick = 0; double vx = 0, vz = 0, wy = 0; };
/// GAIT_PHASE (brain → legs, 10 Hz): φ (Q20, wraps modulo 4096 cycles), β (3.12), the sign.
struct GaitPhase { std::uint8_t tick = 0; double phi = 0, beta = 0; bool reversed = false; };
/// GAIT_AUX (brain → legs, 10 Hz): α (3.2, wrapped to [−π, π)), heave, gait period.
struct GaitAux { std::uint8_t tick = 0; double alpha = 0, heave = 0, dt = 0; };
/// PHASE_ESTn (leg → brain, 10 Hz): φ_i for the broadcast `tick` (§5.1).
/// `lift_hold`: the leg holds its lift-off and asks φ to wait (leg_lift_hold.hpp).
struct PhaseEstimate { std::uint8_t leg = 1, tick = 0; double phi = 0; bool support = false, lift_hold = false; };
/// SEND_UPDATE (brain → legs, 100 Hz): "send update" to leg `target` (1..6, 7: all), with
/// the legs that may lift off (bit k: leg k + 1; brain_lift_permit.hpp).
struct SendUpdate { std::uint8_t tick = 0, target = kAllLegsTarget, lift_permit = 0x3F; };
/// LEG_JOINTSn (leg → brain, 100 Hz): screws, hip, φ_Li.  NaN: not available (unhomed).
struct LegJoints { std::uint8_t leg = 1; double L1 = 0, L2 = 0, theta3 = 0, phi_L = 0; };
/// LEG_FOOTn (leg → brain, 100 Hz): foot in {L_i}; completes the state of the LEG_JOINTSn
/// sent just before it; `switches` holds the kSwitch* bits of messages.hpp (7 bits).
struct LegFoot {
  std::uint8_t leg = 1;
  double x = 0, y = 0, z = 0;
  std::uint8_t tick = 0, switches = 0;
  bool support = false;
};
/// HOME_CMD (brain → legs): home leg `leg` (one at a time, §5.1).
struct HomeCommand { std::uint8_t leg = 1; };
/// HOME_RESULTn (leg → brain).
struct HomeResult {
  std::uint8_t leg = 1;
  bool ok = false;
  std::uint8_t reason = 0, joint = kNoJoint;
  double duration = 0, hip_span = 0;  ///< [s], [rad]
};
/// HOME_COUNTSn (leg → brain): encoder counts at the switches {L1, L2 under; hip over}.
struct HomeCounts { std::uint8_t leg = 1; std::int32_t l1 = 0, l2 = 0, hip = 0; };
/// IO_CMDn (host → leg board n, 100 Hz): the three duties, the brake input and the E-stop
/// reset request of hal::LegCommands; `seq` counts commands modulo 256 (the board echoes it).
struct IoCommand {
  std::uint8_t leg = 1;
  std::array<double, 3> pwm{};
  bool brake = true, estop_reset = false;
  std::uint8_t seq = 0;
};
/// IO_COUNTSn (board n → host, 100 Hz): the encoder counts {L1, L2, hip}; on the wire only
/// their low 24/24/16 bits (`unwrap_count` restores the full count next to the last).
struct IoCounts { std::uint8_t leg = 1; std::int32_t l1 = 0, l2 = 0, hip = 0; };
/// IO_STATEn (board n → host, right after IO_COUNTSn; completes the sample): the switch
/// bits (kIoSwitch*), whether the board holds the brake (commanded, latched E-stop, or its
/// command watchdog), the last IO_CMD seq it applied, and a sample counter.
struct IoState { std::uint8_t leg = 1, switches = 0; bool brake = true; std::uint8_t seq = 0, tick = 0; };
inline constexpr std::uint8_t kIoSwitchL1Under = 0x01, kIoSwitchL2Under = 0x02, kIoSwitchHipUnder = 0x04,
                              kIoSwitchHipOver = 0x08, kIoSwitchEStopLine = 0x10, kIoSwitchEStopLatched = 0x20,
                              kIoSwitchFootContact = 0x40;

/// `raw` (the low `bits` bits of a count, sign-extended) unwrapped to the count nearest `last`.
constexpr std::int32_t unwrap_count(std::int32_t raw, std::int32_t last, int bits) noexcept {
  const std::int64_t span = std::int64_t{1} << bits;
  std::int64_t d = (static_cast<std::int64_t>(raw) - last) % span;
  if (d < 0) d += span;
  if (d >= span / 2) d -= span;
  return static_cast<std::int32_t>(last + d);
}
/// The low `bits` bits of `count`, sign-extended (what IO_COUNTS carries).
constexpr std::int32_t wrap_count(std::int32_t count, int bits) noexcept {
  const std::int64_t span = std::int64_t{1} << bits;
  std::int64_t r = static_cast<std::int64_t>(count) % span;
  if (r < 0) r += span;
  if (r >= span / 2) r -= span;
  return static_cast<std::int32_t>(r);
}

/// JOINT_RUNn (leg → brain, 100 Hz during an open-loop calibration run): `count` of `joint`
/// (0 L1, 1 L2, 2 hip) read at this tick, then `pwm` applied until the next; `tick` counts
/// frames modulo 256 so a reader can tell a lost frame.
struct JointRun { std::uint8_t leg = 1; std::int32_t count = 0; double pwm = 0; std::uint8_t joint = 0, tick = 0; };
/// HEARTBEAT_BRAIN / HEARTBEAT_LEGn (10 Hz each): liveness, mode and fault of `node`.
struct Heartbeat { std::uint8_t node = 0; std::uint16_t counter = 0; std::uint8_t mode = 0, fault = 0; };

inline Status encode(const EStop& m, Frame& f) noexcept {
  const double v[] = {detail::b(m.line), detail::b(m.latched)};
  return encode_values(spec(MessageId::kEStop), m.leg, v, f);
}
inline Status decode(const Frame& f, EStop& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kEStop, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, v[0] != 0, v[1] != 0};
  return s;
}

inline Status encode(const Fault& m, Frame& f) noexcept {
  const double t = std::isfinite(m.time) ? m.time - 65.536 * std::floor(m.time / 65.536) : m.time;
  const double v[] = {detail::u(m.reason), detail::joint_out(m.joint, 15), detail::u(m.mode), static_cast<double>(m.value),
                      t >= 65.5355 ? 0.0 : t, detail::u(m.detail)};
  return encode_values(spec(MessageId::kFault), m.leg, v, f);
}
inline Status decode(const Frame& f, Fault& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kFault, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, detail::to<std::uint8_t>(v[0]), detail::joint_in(v[1], 15), detail::to<std::uint8_t>(v[2]),
       static_cast<float>(v[3]), v[4], detail::to<std::uint8_t>(v[5])};
  return s;
}

inline Status encode(const ModeChange& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.request), detail::u(m.leg), detail::u(m.reason), detail::u(m.tick)};
  return encode_values(spec(MessageId::kModeChange), kBrainNode, v, f);
}
inline Status decode(const Frame& f, ModeChange& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kModeChange, f, node, v);
  if (s != Status::kOk) return s;
  m = {detail::to<std::uint8_t>(v[0]), detail::to<std::uint8_t>(v[1]), detail::to<std::uint8_t>(v[2]),
       detail::to<std::uint8_t>(v[3])};
  return s;
}

inline Status encode(const IoCommand& m, Frame& f) noexcept {
  const double v[] = {m.pwm[0], m.pwm[1], m.pwm[2], detail::b(m.brake), detail::b(m.estop_reset), detail::u(m.seq)};
  return encode_values(spec(MessageId::kIoCommand), m.leg, v, f);
}
inline Status decode(const Frame& f, IoCommand& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kIoCommand, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, {v[0], v[1], v[2]}, v[3] != 0, v[4] != 0, detail::to<std::uint8_t>(v[5])};
  return s;
}

inline Status encode(const IoCounts& m, Frame& f) noexcept {
  const double v[] = {static_cast<double>(wrap_count(m.l1, 24)), static_cast<double>(wrap_count(m.l2, 24)),
                      static_cast<double>(wrap_count(m.hip, 16))};
  return encode_values(spec(MessageId::kIoCounts), m.leg, v, f);
}
/// The counts as on the wire (low bits, sign-extended): unwrap them with unwrap_count.
inline Status decode(const Frame& f, IoCounts& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kIoCounts, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, detail::to<std::int32_t>(v[0]), detail::to<std::int32_t>(v[1]), detail::to<std::int32_t>(v[2])};
  return s;
}

inline Status encode(const IoState& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.switches), detail::b(m.brake), detail::u(m.seq), detail::u(m.tick)};
  return encode_values(spec(MessageId::kIoState), m.leg, v, f);
}
inline Status decode(const Frame& f, IoState& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kIoState, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, detail::to<std::uint8_t>(v[0]), v[1] != 0, detail::to<std::uint8_t>(v[2]), detail::to<std::uint8_t>(v[3])};
  return s;
}

inline Status encode(const GaitInput& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.tick), m.vx, m.vz, m.wy};
  return encode_values(spec(MessageId::kGaitInput), kBrainNode, v, f);
}
inline Status decode(const Frame& f, GaitInput& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kGaitInput, f, node, v);
  if (s != Status::kOk) return s;
  m = {detail::to<std::uint8_t>(v[0]), v[1], v[2], v[3]};
  return s;
}

inline Status encode(const GaitPhase& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.tick), m.phi, m.beta, detail::b(m.reversed)};
  return encode_values(spec(MessageId::kGaitPhase), kBrainNode, v, f);
}
inline Status decode(const Frame& f, GaitPhase& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kGaitPhase, f, node, v);
  if (s != Status::kOk) return s;
  m = {detail::to<std::uint8_t>(v[0]), v[1], v[2], v[3] != 0};
  return s;
}

inline Status encode(const GaitAux& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.tick), m.alpha, m.heave, m.dt};
  return encode_values(spec(MessageId::kGaitAux), kBrainNode, v, f);
}
inline Status decode(const Frame& f, GaitAux& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kGaitAux, f, node, v);
  if (s != Status::kOk) return s;
  m = {detail::to<std::uint8_t>(v[0]), v[1], v[2], v[3]};
  return s;
}

inline Status encode(const PhaseEstimate& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.tick), m.phi, detail::b(m.support), detail::b(m.lift_hold)};
  return encode_values(spec(MessageId::kPhaseEstimate), m.leg, v, f);
}
inline Status decode(const Frame& f, PhaseEstimate& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kPhaseEstimate, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, detail::to<std::uint8_t>(v[0]), v[1], v[2] != 0, v[3] != 0};
  return s;
}

inline Status encode(const SendUpdate& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.tick), detail::u(m.target), detail::u(m.lift_permit)};
  return encode_values(spec(MessageId::kSendUpdate), kBrainNode, v, f);
}
inline Status decode(const Frame& f, SendUpdate& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kSendUpdate, f, node, v);
  if (s != Status::kOk) return s;
  m = {detail::to<std::uint8_t>(v[0]), detail::to<std::uint8_t>(v[1]), detail::to<std::uint8_t>(v[2])};
  return s;
}

inline Status encode(const LegJoints& m, Frame& f) noexcept {
  const double v[] = {m.L1, m.L2, m.theta3, m.phi_L};
  return encode_values(spec(MessageId::kLegJoints), m.leg, v, f);
}
inline Status decode(const Frame& f, LegJoints& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kLegJoints, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, v[0], v[1], v[2], v[3]};
  return s;
}

inline Status encode(const LegFoot& m, Frame& f) noexcept {
  const double v[] = {m.x, m.y, m.z, detail::u(m.tick), detail::u(m.switches), detail::b(m.support)};
  return encode_values(spec(MessageId::kLegFoot), m.leg, v, f);
}
inline Status decode(const Frame& f, LegFoot& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kLegFoot, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, v[0], v[1], v[2], detail::to<std::uint8_t>(v[3]), detail::to<std::uint8_t>(v[4]), v[5] != 0};
  return s;
}

inline Status encode(const HomeCommand& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.leg)};
  return encode_values(spec(MessageId::kHomeCommand), kBrainNode, v, f);
}
inline Status decode(const Frame& f, HomeCommand& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kHomeCommand, f, node, v);
  if (s != Status::kOk) return s;
  m = {detail::to<std::uint8_t>(v[0])};
  return s;
}

inline Status encode(const HomeResult& m, Frame& f) noexcept {
  const double v[] = {detail::b(m.ok), detail::u(m.reason), detail::joint_out(m.joint, 255), m.duration, m.hip_span};
  return encode_values(spec(MessageId::kHomeResult), m.leg, v, f);
}
inline Status decode(const Frame& f, HomeResult& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kHomeResult, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, v[0] != 0, detail::to<std::uint8_t>(v[1]), detail::joint_in(v[2], 255), v[3], v[4]};
  return s;
}

inline Status encode(const HomeCounts& m, Frame& f) noexcept {
  const double v[] = {static_cast<double>(m.l1), static_cast<double>(m.l2), static_cast<double>(m.hip)};
  return encode_values(spec(MessageId::kHomeCounts), m.leg, v, f);
}
inline Status decode(const Frame& f, HomeCounts& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kHomeCounts, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, detail::to<std::int32_t>(v[0]), detail::to<std::int32_t>(v[1]), detail::to<std::int32_t>(v[2])};
  return s;
}

inline Status encode(const JointRun& m, Frame& f) noexcept {
  const double v[] = {static_cast<double>(m.count), m.pwm, detail::u(m.joint), detail::u(m.tick)};
  return encode_values(spec(MessageId::kJointRun), m.leg, v, f);
}
inline Status decode(const Frame& f, JointRun& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kJointRun, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, detail::to<std::int32_t>(v[0]), v[1], detail::to<std::uint8_t>(v[2]), detail::to<std::uint8_t>(v[3])};
  return s;
}

inline Status encode(const Heartbeat& m, Frame& f) noexcept {
  const double v[] = {detail::u(m.counter), detail::u(m.mode), detail::u(m.fault)};
  return encode_values(spec(MessageId::kHeartbeat), m.node, v, f);
}
inline Status decode(const Frame& f, Heartbeat& m) noexcept {
  double v[kMaxSignals];
  std::uint8_t node = 0;
  const Status s = detail::decode_as(MessageId::kHeartbeat, f, node, v);
  if (s != Status::kOk) return s;
  m = {node, detail::to<std::uint16_t>(v[0]), detail::to<std::uint8_t>(v[1]), detail::to<std::uint8_t>(v[2])};
  return s;
}

// ------------------------------------------------------------------ bus load

/// Bits per second the periodic traffic of the table needs; `worst` adds the worst-case
/// stuff bits.  Each sending node of a message sends it at `rate_hz`.
constexpr double periodic_bits_per_second(bool worst) noexcept {
  double bits = 0;
  for (const MessageSpec& m : kMessages) {
    const int per_frame = worst ? frame_bits_worst(m.dlc) : frame_bits_nominal(m.dlc);
    bits += m.rate_hz * (m.last_node - m.first_node + 1) * per_frame;
  }
  return bits;
}
/// Bus load of the periodic traffic at 1 Mbit/s, as a fraction.
constexpr double periodic_bus_load(bool worst) noexcept { return periodic_bits_per_second(worst) / kBitrate; }

/// Bits per second of the remote-I/O configuration (hexplorer/can/can_leg_io.hpp): IO_CMD, IO_COUNTS
/// and IO_STATE for each of the six legs at `rate_hz` (100: the leg nodes' tick), plus the
/// E-stop and fault frames on event (not counted).  Nothing of the gait traffic runs then.
constexpr double io_bits_per_second(bool worst, double rate_hz = 100.0) noexcept {
  double bits = 0;
  for (MessageId id : {MessageId::kIoCommand, MessageId::kIoCounts, MessageId::kIoState}) {
    const MessageSpec& m = spec(id);
    bits += rate_hz * (m.last_node - m.first_node + 1) * (worst ? frame_bits_worst(m.dlc) : frame_bits_nominal(m.dlc));
  }
  return bits;
}

}  // namespace hexplorer::can
