#pragma once
/// \file messages.hpp
/// The messages between the brain and the six leg nodes (thesis §5.1, Fig. 5.1: what the
/// robot's CAN traffic carried), as plain fixed-size, trivially copyable structs.  A CAN
/// codec (later) maps each to one or more 2.0A frames; in-process they travel whole
/// through `Transport` (transport.hpp) inside a `Message` envelope.
///
///   brain → legs   GaitBroadcastMsg {I, α, β, φ, dt, direction, tick}      10 Hz
///                  SendUpdateMsg    "send update": reply with LegStateMsg; which legs may lift off
///                  HomeCommandMsg   home this leg (§2.2.4), one leg at a time (§5.1)
///                  ModeChangeMsg    stand / walk / halt (safe halt) / reset E-stop latch /
///                                   the five-leg transition's pause, step and park
///                  HeartbeatMsg     the brain is alive (and its mode)
///   legs → brain   PhaseEstimateMsg φ_i for broadcast `tick` (§5.1); whether the leg holds its lift-off
///                  LegStateMsg      joints, foot, support/transfer, switches, mode
///                  HomeResultMsg    success, or the fault, with the homing figures
///                  EStopMsg         the E-stop line / latch changed
///                  FaultMsg         a leg fault with its reason code
///                  HeartbeatMsg     the leg is alive (mode, fault)
///
/// Units SI (m, rad, s); times are seconds on the sender's HAL time line.
/// Endpoints: 0 the brain, 1..6 the legs (the thesis's numbering), 7 all legs.
/// Real-time safe: everything is fixed size; packing is a memcpy.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer::control {

using Endpoint = std::uint8_t;
inline constexpr Endpoint kBrainEndpoint = 0;
inline constexpr Endpoint kAllLegs = 7;  ///< broadcast to legs 1..6
inline constexpr int kNumEndpoints = 7;  ///< brain + six legs
/// Endpoint of leg `index` (1..6).
constexpr Endpoint leg_endpoint(int index) noexcept { return static_cast<Endpoint>(index); }
constexpr Endpoint leg_endpoint(LegNumber n) noexcept { return leg_endpoint(n.value()); }

enum class MessageKind : std::uint8_t {
  kGaitBroadcast = 0,
  kPhaseEstimate,
  kSendUpdate,
  kLegState,
  kHomeCommand,
  kHomeResult,
  kEStop,
  kFault,
  kModeChange,
  kHeartbeat,
};
inline constexpr int kNumMessageKinds = 10;

constexpr const char* to_string(MessageKind k) noexcept {
  switch (k) {
    case MessageKind::kGaitBroadcast: return "gait broadcast";
    case MessageKind::kPhaseEstimate: return "phase estimate";
    case MessageKind::kSendUpdate: return "send update";
    case MessageKind::kLegState: return "leg state";
    case MessageKind::kHomeCommand: return "home command";
    case MessageKind::kHomeResult: return "home result";
    case MessageKind::kEStop: return "E-stop";
    case MessageKind::kFault: return "fault";
    case MessageKind::kModeChange: return "mode change";
    case MessageKind::kHeartbeat: return "heartbeat";
  }
  return "?";
}

/// Why a leg (or the robot) stopped.  Codes are stable: telemetry's `leg{i}_fault` and the
/// CAN fault frame carry the number.
enum class FaultReason : std::uint8_t {
  kNone = 0,
  kEStopLatched = 1,        ///< the E-stop latch braked the leg (a switch, or a broken wire)
  kLimitSwitch = 2,         ///< a joint reached a limit switch outside homing
  kEncoder = 3,             ///< an encoder count stopped changing while its motor was driven
  kKinematics = 4,          ///< forward kinematics (Newton), the Jacobian or IK failed
  kContactLost = 5,         ///< no foot contact in support where the gait expects a load, the ground search exhausted
  kHomingTimeout = 6,       ///< a homing switch was not reached within its timeout
  kHomingInconsistent = 7,  ///< the measured hip span disagrees with the model
  kHardware = 8,            ///< a HAL read/write failed (the component left ACTIVE)
  kBrainSilent = 9,         ///< (leg) no broadcast for too long: the leg halted itself
  kLegSilent = 10,          ///< (brain) a leg sent no phase estimate for the bound
  kLegNoAnswer = 11,        ///< (brain) a leg did not answer homing / standing in time
  kSupportLost = 12,        ///< (brain) the feet down no longer hold the body (S_M < 0, or < 3 feet)
};

constexpr const char* to_string(FaultReason r) noexcept {
  switch (r) {
    case FaultReason::kNone: return "none";
    case FaultReason::kEStopLatched: return "E-stop latched";
    case FaultReason::kLimitSwitch: return "limit switch outside homing";
    case FaultReason::kEncoder: return "encoder fault (count frozen while driven)";
    case FaultReason::kKinematics: return "kinematics failure (Newton/Jacobian/IK)";
    case FaultReason::kContactLost: return "foot contact lost in support (no ground within the search depth)";
    case FaultReason::kHomingTimeout: return "homing switch not reached (timeout)";
    case FaultReason::kHomingInconsistent: return "homing inconsistent (hip span)";
    case FaultReason::kHardware: return "hardware (HAL) error";
    case FaultReason::kBrainSilent: return "brain silent";
    case FaultReason::kLegSilent: return "leg silent (no phase estimates or state replies)";
    case FaultReason::kLegNoAnswer: return "leg did not answer";
    case FaultReason::kSupportLost: return "support lost (statically unstable, or fewer than 3 feet down)";
  }
  return "?";
}

/// Which kinematic computation failed (FaultReason::kKinematics); 0 for the other reasons.
enum class FaultDetail : std::uint8_t {
  kNone = 0,
  kFkNotConverged = 1,    ///< Newton on the closure (eq. 4.6) did not converge: the joint readings do not assemble
  kJacobianSingular = 2,  ///< the support leg's Jacobian (eq. 4.20) is singular: no joint rates for the foot velocity
  kIkUnreachable = 3,     ///< the transfer target is outside every assembly of the mechanism (eqs. 4.15–4.19)
  kIkJointLimit = 4,      ///< the transfer target needs a joint beyond its range (more than the rounding slack)
  kIkInvalidTarget = 5,   ///< the transfer target is not finite (a corrupt input reached the gait)
  kReadingOutOfRange = 6, ///< a joint reading beyond the joint's mechanical range (a count glitch, a slipped encoder)
  /// With kEncoder: a limit switch closed while the joint's count is away from it (the
  /// count froze or slipped, the joint did not).
  kCountAwayFromSwitch = 7,
};

constexpr const char* to_string(FaultDetail d) noexcept {
  switch (d) {
    case FaultDetail::kNone: return "none";
    case FaultDetail::kFkNotConverged: return "forward kinematics did not converge";
    case FaultDetail::kJacobianSingular: return "Jacobian singular";
    case FaultDetail::kIkUnreachable: return "transfer target outside the workspace";
    case FaultDetail::kIkJointLimit: return "transfer target beyond a joint limit";
    case FaultDetail::kIkInvalidTarget: return "transfer target not finite";
    case FaultDetail::kReadingOutOfRange: return "joint reading beyond its mechanical range";
    case FaultDetail::kCountAwayFromSwitch: return "a limit switch reached with the count away from it";
  }
  return "?";
}

/// Joint named in a fault (hal::Joint order), or none.
inline constexpr std::uint8_t kNoJoint = 0xFF;
constexpr const char* fault_joint_name(std::uint8_t j) noexcept {
  return j == 0 ? "L1" : j == 1 ? "L2" : j == 2 ? "hip" : "-";
}

/// A leg node's mode (its state machine, leg_node.hpp).
enum class LegMode : std::uint8_t {
  kUnhomed = 0,  ///< power-on: braked, encoder offsets unknown
  kHoming,       ///< §2.2.4 in progress
  kHomed,        ///< on the home switches, braked
  kStanding,     ///< moving to the start pose (position control)
  kReady,        ///< at the start pose, braked, waiting for the first broadcast
  kWalking,      ///< the gait: support velocity / transfer position control
  kHalted,       ///< safe halt (brain's order, or the brain fell silent): braked
  kFaulted,      ///< a fault of this leg: braked, no phase estimates, fault reported
  // The five-leg transition (leg_transition.hpp; docs/gait.md "Walking on five legs").
  kPaused,       ///< the gait stopped: the foot down (a transfer foot lowered), braked
  kStepping,     ///< a transition step onto the five-leg start foothold (position control)
  kParking,      ///< the faulty leg lifting clear with its screws, the hip still
  kParked,       ///< the faulty leg held clear of the ground, braked
};

constexpr const char* to_string(LegMode m) noexcept {
  switch (m) {
    case LegMode::kUnhomed: return "unhomed";
    case LegMode::kHoming: return "homing";
    case LegMode::kHomed: return "homed";
    case LegMode::kStanding: return "standing";
    case LegMode::kReady: return "ready";
    case LegMode::kWalking: return "walking";
    case LegMode::kHalted: return "halted";
    case LegMode::kFaulted: return "faulted";
    case LegMode::kPaused: return "paused";
    case LegMode::kStepping: return "stepping";
    case LegMode::kParking: return "parking";
    case LegMode::kParked: return "parked";
  }
  return "?";
}

/// What a mode change asks of the legs.
enum class ModeRequest : std::uint8_t {
  kStand = 0,     ///< homed → move to the start pose
  kWalk = 1,      ///< ready → follow the broadcasts (a broadcast also starts it)
  kHalt = 2,      ///< safe halt: brake every motor now (support feet hold: the screws self-lock)
  kEStopReset = 3,  ///< reset the E-stop latch (honoured by the HAL only with the line inactive)
  /// The five-leg transition (`leg`: the faulty leg, whose gait the others take up):
  kPause = 4,     ///< walking → stop the gait, every foot down, braked
  kStep = 5,      ///< `leg` steps onto its five-leg start foothold, then pauses again
  kPark = 6,      ///< `leg` (faulted, able to lift) lifts clear with its screws and holds
};

// ------------------------------------------------------------------ brain → legs

struct GaitBroadcastMsg {
  static constexpr MessageKind kKind = MessageKind::kGaitBroadcast;
  double vx, vz, wy, heave;  ///< filtered input I (eq. 3.1) [m/s, m/s, rad/s, m]
  double alpha;              ///< crab angle α [rad] (3.2)
  double beta;               ///< duty factor β (3.12)
  double phi;                ///< kinematic phase φ [cycles]
  double dt;                 ///< gait period [s]
  std::int32_t direction;    ///< +1, or −1 in a reversed (signed) period
  std::uint32_t tick;        ///< gait tick; the estimates answer it
};

/// Every leg may lift off (SendUpdateMsg::lift_permit): bit k for the leg in slot k (leg k + 1).
inline constexpr std::uint8_t kLiftPermitAll = 0x3F;
/// Whether `mask` lets leg `index` (1..6) lift off.
constexpr bool lift_permitted(std::uint8_t mask, int index) noexcept {
  return index >= 1 && index <= 6 && ((mask >> (index - 1)) & 1u) != 0;
}

struct SendUpdateMsg {
  static constexpr MessageKind kKind = MessageKind::kSendUpdate;
  std::uint32_t tick;  ///< echoed in the reply
  /// Which legs may lift off now (bit k: the leg in slot k), from the feet the brain saw down
  /// at its last tick (brain_lift_permit.hpp); a leg due to lift without its bit holds its
  /// foot in support (leg_lift_hold.hpp).
  std::uint8_t lift_permit = kLiftPermitAll;
};

struct HomeCommandMsg {
  static constexpr MessageKind kKind = MessageKind::kHomeCommand;
  std::uint8_t leg;  ///< 1..6
};

struct ModeChangeMsg {
  static constexpr MessageKind kKind = MessageKind::kModeChange;
  ModeRequest request;
  std::uint8_t leg;     ///< the leg at fault when halting (0: none)
  FaultReason reason;   ///< why, when halting
  /// The gait tick of the brain's next broadcast: a broadcast with an earlier tick was sent
  /// before this request, and a leg in the five-leg transition walks on none of those.
  std::uint32_t tick = 0;
};

// ------------------------------------------------------------------ legs → brain

struct PhaseEstimateMsg {
  static constexpr MessageKind kKind = MessageKind::kPhaseEstimate;
  double phi_estimate;  ///< φ_i (§5.1)
  std::uint32_t tick;   ///< the broadcast it answers
  std::uint8_t leg;
  bool support;         ///< support (true) or transfer
  /// The leg holds its lift-off (leg_lift_hold.hpp): φ_i is the broadcast φ, and the brain
  /// advances φ no further this round.
  bool lift_hold = false;
};

/// Switch bits of LegStateMsg::switches.
inline constexpr std::uint8_t kSwitchL1Under = 1, kSwitchL2Under = 2, kSwitchHipUnder = 4,
                              kSwitchHipOver = 8, kSwitchEStopLine = 16, kSwitchEStopLatched = 32,
                              kSwitchContact = 64;

struct LegStateMsg {
  static constexpr MessageKind kKind = MessageKind::kLegState;
  double L1, L2, theta3;     ///< joint coordinates [m, m, rad] (NaN before homing)
  double x, y, z;            ///< foot in the leg frame {L_i} [m]
  double phi_L;              ///< the leg's phase φ_Li
  std::uint32_t tick;        ///< the request's tick
  std::uint8_t leg;
  LegMode mode;
  /// The foot is down: walking on the ground, its contact switch closed (a foot searching
  /// for the ground is not; leg_ground_search.hpp); otherwise the gait's support phase.
  bool support;
  std::uint8_t switches;     ///< kSwitch* bits
  FaultReason fault;
};

struct HomeResultMsg {
  static constexpr MessageKind kKind = MessageKind::kHomeResult;
  double duration;     ///< homing time [s]
  double hip_span;     ///< measured θ3_max − θ3_min from the encoder [rad] (backlash included)
  std::int32_t counts_at_home[3];  ///< encoder counts at the switches {L1, L2 under; hip over}
  std::uint8_t leg;
  bool ok;
  FaultReason reason;  ///< when !ok
  std::uint8_t joint;  ///< the joint at fault, or kNoJoint
};

struct EStopMsg {
  static constexpr MessageKind kKind = MessageKind::kEStop;
  std::uint8_t leg;
  bool line;     ///< E-stop line active (switch open or wire broken)
  bool latched;  ///< latch holding the brakes
};

struct FaultMsg {
  static constexpr MessageKind kKind = MessageKind::kFault;
  double time;         ///< when the leg detected it [s, leg's HAL time]
  double value;        ///< a figure for the report (e.g. ms without an encoder edge)
  std::uint8_t leg;
  FaultReason reason;
  std::uint8_t joint;  ///< kNoJoint when not joint-specific
  LegMode mode;        ///< the mode the leg was in
  FaultDetail detail;  ///< which computation, for kKinematics; for kEncoder, what told it
};

struct HeartbeatMsg {
  static constexpr MessageKind kKind = MessageKind::kHeartbeat;
  std::uint32_t counter;
  std::uint8_t source;  ///< endpoint
  std::uint8_t mode;    ///< LegMode (legs) or BrainMode (brain) as a number
  FaultReason fault;
};

// ------------------------------------------------------------------ the envelope

/// One message in flight: its kind, source and destination, and the payload bytes.
struct Message {
  static constexpr std::size_t kPayloadBytes = 96;
  MessageKind kind = MessageKind::kHeartbeat;
  Endpoint source = 0;
  Endpoint dest = 0;
  std::array<std::byte, kPayloadBytes> payload{};
};

/// Wraps `body` (any of the message structs above).
template <typename T>
Message pack(Endpoint source, Endpoint dest, const T& body) noexcept {
  static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= Message::kPayloadBytes);
  Message m;
  m.kind = T::kKind;
  m.source = source;
  m.dest = dest;
  std::memcpy(m.payload.data(), &body, sizeof(T));
  return m;
}

/// Unwraps into `out`; false (and `out` untouched) when the kind differs.
template <typename T>
bool unpack(const Message& m, T& out) noexcept {
  static_assert(std::is_trivially_copyable_v<T> && sizeof(T) <= Message::kPayloadBytes);
  if (m.kind != T::kKind) return false;
  std::memcpy(&out, m.payload.data(), sizeof(T));
  return true;
}

}  // namespace hexplorer::control
