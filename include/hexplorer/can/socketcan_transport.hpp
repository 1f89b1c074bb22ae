#pragma once
/// \file socketcan_transport.hpp
/// `control::Transport` over a SocketCAN bus: the brain's and the leg nodes' messages
/// (control/messages.hpp) travel as the protocol's frames (can/protocol.hpp,
/// can/hexplorer.dbc), one process per side — the brain (endpoint 0) in the robot binary,
/// the legs (1..6) on their boards or in the leg-board emulator — or both in one process.
///
/// Mapping (docs/can-protocol.md, "Mapping"):
///
/// | message           | frames                          | receiver side                          |
/// |-------------------|---------------------------------|----------------------------------------|
/// | GaitBroadcastMsg  | GAIT_INPUT, GAIT_PHASE, GAIT_AUX | delivered when all three of one tick arrived |
/// | PhaseEstimateMsg  | PHASE_EST_LEGn                  | tick and φ unwrapped next to the last broadcast sent |
/// | SendUpdateMsg     | SEND_UPDATE (target = dest)     | to the target leg, or every local leg (7) |
/// | LegStateMsg       | LEG_JOINTSn, then LEG_FOOTn     | LEG_FOOT completes it; mode and fault from the leg's latest HEARTBEAT / FAULT |
/// | HomeCommandMsg    | HOME_CMD                        | to leg `leg`                           |
/// | HomeResultMsg     | HOME_COUNTSn, then HOME_RESULTn | HOME_RESULT completes it               |
/// | EStopMsg          | ESTOP_LEGn                      | to the brain                           |
/// | FaultMsg          | FAULT_LEGn                      | time modulo 65.536 s, value as float32 |
/// | ModeChangeMsg     | MODE_CHANGE                     | to every local leg (the frame has no destination) |
/// | HeartbeatMsg      | HEARTBEAT_BRAIN / HEARTBEAT_LEGn | brain's to every local leg, legs' to the brain |
///
/// 8-bit ticks on the wire are unwrapped to the 32-bit ticks of the messages next to the
/// last tick this side sent (replies) or received (broadcasts, requests); φ likewise
/// (Q20 wraps modulo 4096 cycles).  A multi-frame message missing a part is dropped and
/// counted (`incomplete`), like a lost frame.  Frames that do not decode (unknown
/// identifier, wrong length, a bad enumeration) are dropped and counted.
///
/// Semantics are Transport's: `send` never blocks (a full device queue drops the frame:
/// false), `receive` never blocks — it first reads every frame waiting on the socket
/// (bounded) into fixed queues of `kQueueCapacity` messages per (local endpoint, kind).
/// Error frames from the controller are counted and the latest bus state kept
/// (`bus_state()`: bus-off is the robot's cue to halt with that reason).
///
/// Real-time safe after `open`: no allocation, no exceptions, no locks, bounded loops.
/// Not thread-safe: one thread drives it (the brain's loop, or the emulator's).
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "hexplorer/can/frame.hpp"
#include "hexplorer/can/protocol.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/can/socketcan_bus.hpp"

namespace hexplorer::can {

/// Which endpoints this process hosts: bit e for endpoint e (0 the brain, 1..6 the legs).
using EndpointMask = std::uint8_t;
inline constexpr EndpointMask kBrainOnly = 0x01;
inline constexpr EndpointMask kAllLegsLocal = 0x7E;
constexpr EndpointMask endpoint_bit(control::Endpoint e) noexcept { return static_cast<EndpointMask>(1u << e); }

struct SocketCanTransportStatistics {
  std::uint64_t messages_sent = 0;      ///< send() calls whose every frame went out
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;      ///< frames not sent (queue full, bus down)
  std::uint64_t encode_failures = 0;    ///< messages that cannot be encoded (NaN where none allowed, bad node)
  std::uint64_t frames_received = 0;    ///< data frames read from the socket
  std::uint64_t decode_failures = 0;    ///< dropped: unknown identifier, wrong length, bad value
  std::uint64_t incomplete = 0;         ///< dropped: a multi-frame message missing a part
  std::uint64_t delivered = 0;          ///< messages queued for a local endpoint
  std::uint64_t overflowed = 0;         ///< dropped: that endpoint's queue was full
  std::uint64_t received = 0;           ///< messages taken by receive()
  std::uint64_t bus_errors = 0;         ///< error frames
  std::uint64_t receive_failures = 0;   ///< socket errors (ENETDOWN, …)
  can::Status last_decode_status = can::Status::kOk;
  std::uint64_t injected_drops = 0, injected_duplicates = 0, injected_corruptions = 0;  ///< by the hook
};

struct SocketCanTransportOpenResult;

/// A test hook on every outgoing frame (fault injection, like InProcessTransport's drop
/// filter): kDrop loses it (send still reports success: a sender cannot tell on CAN),
/// kDuplicate sends it twice, kCorrupt sends the frame as the hook modified it.
enum class FrameFault : std::uint8_t { kNone, kDrop, kDuplicate, kCorrupt };
using FrameFaultHook = FrameFault (*)(can::Frame& frame, void* context);

class SocketCanTransport final : public control::Transport {
 public:
  static constexpr int kQueueCapacity = 16;
  static constexpr int kMaxFramesPerPump = 256;

  /// Opens `interface` for the endpoints in `local` (filters: only frames those endpoints
  /// can receive; both sides local: the socket also reads its own frames).  The result
  /// holds the transport or the bus's error naming the interface.
  static SocketCanTransportOpenResult open(std::string_view interface, EndpointMask local);

  bool send(const control::Message& m) noexcept override;
  bool receive(control::Endpoint at, control::MessageKind kind, control::Message& out) noexcept override;

  /// Reads every frame waiting (at most kMaxFramesPerPump), waiting up to `timeout` for the
  /// first; returns the number of data frames read.  `receive` calls it with 0.
  int pump(std::chrono::nanoseconds timeout = {}) noexcept;

  /// Installs (nullptr: removes) the fault-injection hook.
  void set_frame_fault_hook(FrameFaultHook hook, void* context = nullptr) noexcept {
    fault_hook_ = hook;
    fault_context_ = context;
  }

  const SocketCanTransportStatistics& statistics() const noexcept { return stats_; }
  /// The state the last error frame reported (kUnknown: none seen).
  BusState bus_state() const noexcept { return bus_state_; }
  /// The last error frame, decoded (`describe` it for the reason).
  const BusError& last_bus_error() const noexcept { return last_bus_error_; }
  SocketCanBus& bus() noexcept { return bus_; }
  EndpointMask local() const noexcept { return local_; }

  explicit SocketCanTransport(SocketCanBus bus, EndpointMask local) noexcept;

 private:
  struct Queue {
    std::array<control::Message, kQueueCapacity> slot{};
    int head = 0, size = 0;
  };
  struct BroadcastParts {  ///< GAIT_INPUT/PHASE/AUX of one tick
    bool active = false;
    std::uint8_t tick = 0;
    std::uint8_t have = 0;  ///< bits: 1 input, 2 phase, 4 aux
    control::GaitBroadcastMsg msg{};
  };
  struct LegParts {  ///< what the brain side keeps per leg
    bool joints = false, counts = false;
    double L1 = 0, L2 = 0, theta3 = 0, phi_L = 0;
    std::int32_t counts_at_home[3] = {0, 0, 0};
    control::LegMode mode = control::LegMode::kUnhomed;
    control::FaultReason fault = control::FaultReason::kNone;
  };

  bool is_local(control::Endpoint e) const noexcept { return e < control::kNumEndpoints && (local_ & endpoint_bit(e)) != 0; }
  bool send_frame(const can::Frame& f, can::Status encoded) noexcept;
  void deliver(control::Endpoint to, const control::Message& m) noexcept;
  void deliver_to_local_legs(const control::Message& m) noexcept;
  void handle(const can::Frame& f) noexcept;
  void handle_from_brain(const can::MessageSpec& spec, const can::Frame& f) noexcept;
  void handle_from_leg(const can::MessageSpec& spec, std::uint8_t leg, const can::Frame& f) noexcept;
  void gait_part(std::uint8_t tick, std::uint8_t bit) noexcept;

  SocketCanBus bus_;
  EndpointMask local_;
  std::array<std::array<Queue, control::kNumMessageKinds>, control::kNumEndpoints> queues_{};
  // brain side: what it last sent, to unwrap the legs' replies
  std::uint32_t sent_broadcast_tick_ = 0, sent_update_tick_ = 0;
  double sent_phi_ = 0;
  std::array<LegParts, 6> legs_{};
  // leg side: what it last received
  std::uint32_t rx_broadcast_tick_ = 0, rx_update_tick_ = 0;
  double rx_phi_ = 0;
  BroadcastParts broadcast_{};
  SocketCanTransportStatistics stats_;
  BusState bus_state_ = BusState::kUnknown;
  BusError last_bus_error_{};
  FrameFaultHook fault_hook_ = nullptr;
  void* fault_context_ = nullptr;
};

struct SocketCanTransportOpenResult {
  std::unique_ptr<SocketCanTransport> transport;
  std::string error;  ///< "IFACE: reason", empty on success
  bool ok() const noexcept { return transport != nullptr; }
};

/// The 32-bit tick whose low 8 bits are `low`, nearest to `reference`.
constexpr std::uint32_t unwrap_tick8(std::uint8_t low, std::uint32_t reference) noexcept {
  const std::int64_t ref = reference;
  std::int64_t t = (ref & ~std::int64_t{0xFF}) | low;
  if (t - ref > 128) t -= 256;
  else if (ref - t > 128) t += 256;
  return t < 0 ? low : static_cast<std::uint32_t>(t);
}

}  // namespace hexplorer::can
