#pragma once
/// \file can_leg_io.hpp
/// A HAL backend over CAN (remote leg I/O): the leg nodes run on a host — the robot's PC —
/// and each leg board is only its motors, encoders and switches behind the bus.  The host
/// side is `CanLegHardware`, an ordinary `hal::LegHardware` (so `LegHardwareComponent`,
/// `LegNode` and the brain run on it unchanged); the board side is `CanLegIoBoard`, which
/// serves local `LegHardware` backends (the real board's drivers, or the plant/Bullet in an
/// emulator) to the bus.  Messages IO_CMD, IO_COUNTS and IO_STATE of can/hexplorer.dbc.
///
/// Per 100 Hz tick:
///   board `CanLegIoBoard::sample`  → read each local leg; send its IO_COUNTS then IO_STATE
///   host  `CanLegHardware::read`   → pump the port; the leg's newest complete sample
///                                    (IO_COUNTS + IO_STATE, counts unwrapped)
///         `CanLegHardware::write`  → IO_CMD (duties, brake, E-stop reset, seq)
///   board `CanLegIoBoard::receive` → apply each leg's newest IO_CMD on arrival
/// so a command acts from (almost) the instant the host computed it, as in process.
///
/// Safety, both ends, so a leg never moves on stale commands (SPEC §6):
///  - the board applies a command only while it is fresh — no IO_CMD for `command_timeout`
///    (30 ms: three lost ticks) → it brakes that leg (and says so in IO_STATE.brake) until
///    the next command arrives;
///  - a tick without a new sample (a lost frame) reads the counts extrapolated from the last
///    two samples (constant velocity) — a held sample would read as joints that stopped
///    while driven, which the leg node's encoder watch calls a dead encoder within a tick or
///    two; switches hold their last state;
///  - the host fails `read` (ReturnType::kError, "leg 3 I/O: no sensor frames for 40 ms")
///    when the leg's newest complete sample is older than `sample_timeout` (30 ms), so the
///    leg node faults (a HAL failure) and the brain halts the robot.
///
/// Frames come and go through a `FramePort`: `SocketCanFramePort` over a SocketCanBus, or
/// `LoopbackFramePorts` (two connected in-memory ends with a fault hook) for tests.
///
/// Real-time safe after construction: no allocation, no exceptions, no locks, bounded
/// loops (a pump reads at most `kMaxFramesPerPump` frames).  Not thread-safe.
#include <array>
#include <cstdint>

#include "hexplorer/can/frame.hpp"
#include "hexplorer/can/protocol.hpp"
#include "hexplorer/hal/leg_hardware.hpp"
#include "hexplorer/can/socketcan_bus.hpp"
#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer::can {

/// Where frames go and come from.  Non-blocking both ways.
class FramePort {
 public:
  virtual ~FramePort() = default;
  /// Queues `f` for the bus; false when it cannot (queue full, bus down).
  virtual bool send(const can::Frame& f) noexcept = 0;
  /// The next waiting frame; false when none.
  virtual bool receive(can::Frame& f) noexcept = 0;
};

/// A FramePort over a SocketCanBus (error frames are counted, not returned).
class SocketCanFramePort final : public FramePort {
 public:
  explicit SocketCanFramePort(SocketCanBus& bus) noexcept : bus_(&bus) {}
  bool send(const can::Frame& f) noexcept override;
  bool receive(can::Frame& f) noexcept override;
  std::uint64_t bus_errors() const noexcept { return bus_errors_; }
  BusState last_bus_state() const noexcept { return state_; }

 private:
  SocketCanBus* bus_;
  std::uint64_t bus_errors_ = 0;
  BusState state_ = BusState::kUnknown;
};

/// Two FramePorts joined back to back in memory (a bus with two nodes), each direction a
/// fixed ring of `kCapacity` frames (a full ring refuses: send returns false).  `fault`,
/// when set, sees every frame sent either way and may drop it (return false) or change it.
class LoopbackFramePorts {
 public:
  static constexpr int kCapacity = 256;
  using Fault = bool (*)(can::Frame& f, void* context);
  FramePort& a() noexcept { return a_; }
  FramePort& b() noexcept { return b_; }
  void set_fault(Fault f, void* context) noexcept {
    fault_ = f;
    context_ = context;
  }

 private:
  struct Ring {
    std::array<can::Frame, kCapacity> frames{};
    int head = 0, size = 0;
  };
  class End final : public FramePort {
   public:
    End(LoopbackFramePorts* owner, Ring* out, Ring* in) noexcept : owner_(owner), out_(out), in_(in) {}
    bool send(const can::Frame& f) noexcept override;
    bool receive(can::Frame& f) noexcept override;

   private:
    LoopbackFramePorts* owner_;
    Ring* out_;
    Ring* in_;
  };
  Ring ab_, ba_;
  End a_{this, &ab_, &ba_};
  End b_{this, &ba_, &ab_};
  Fault fault_ = nullptr;
  void* context_ = nullptr;
};

struct CanLegIoConfig {
  hal::Duration sample_timeout = std::chrono::milliseconds(30);  ///< host: newest sample older → read fails
  hal::Duration command_timeout = std::chrono::milliseconds(30); ///< board: no command → brake
};

struct CanLegIoStatistics {
  std::uint64_t frames_sent = 0, send_failures = 0, frames_received = 0;
  std::uint64_t samples = 0;           ///< complete samples (IO_COUNTS followed by its IO_STATE)
  std::uint64_t extrapolated = 0;      ///< host reads without a new sample (counts extrapolated)
  std::uint64_t incomplete = 0;        ///< an IO_STATE without its IO_COUNTS, or the other way
  std::uint64_t decode_failures = 0;   ///< our identifiers that did not decode
  std::uint64_t commands = 0;          ///< board: IO_CMD taken
  std::uint64_t watchdog_brakes = 0;   ///< board: ticks a leg was braked for want of a command
};

/// Host side: the link to the boards over one port, shared by the six CanLegHardware.
class CanLegIoLink {
 public:
  static constexpr int kMaxFramesPerPump = 256;
  explicit CanLegIoLink(FramePort& port, const CanLegIoConfig& config = {}) noexcept : port_(&port), config_(config) {}

  /// Reads every waiting frame (bounded) into the legs' latest samples, stamped `now`.
  void pump(hal::Time now) noexcept;
  /// Leg `leg`: its newest complete sample and when it arrived; false if none yet.
  bool latest(LegNumber leg, hal::LegSensors& out, hal::Time& arrived) const noexcept;
  /// The sample for a read at `now`: the newest, or — when it is more than half a `period`
  /// old — its counts extrapolated to `now` from the last two samples.  False if none yet.
  bool sample_at(LegNumber leg, hal::Time now, hal::Duration period, hal::LegSensors& out, hal::Time& arrived) noexcept;
  /// Sends IO_CMD to leg `leg`.
  bool send_command(LegNumber leg, const hal::LegCommands& c) noexcept;
  const CanLegIoConfig& config() const noexcept { return config_; }
  const CanLegIoStatistics& statistics() const noexcept { return stats_; }
  /// The last IO_CMD seq leg `leg` reported applied, and whether it is holding its brake.
  std::uint8_t applied_seq(LegNumber leg) const noexcept { return legs_[leg.slot().index()].applied_seq; }
  bool board_braking(LegNumber leg) const noexcept { return legs_[leg.slot().index()].board_brake; }

 private:
  struct Leg {
    bool have = false, pending_counts = false, have_counts_ever = false;
    std::array<std::int32_t, 3> counts{}, pending{}, prev_counts{};
    hal::LegSensors sample;
    hal::Time arrived{}, prev_arrived{};
    bool have_prev = false;
    std::uint8_t seq_out = 0, applied_seq = 0;
    bool board_brake = true;
  };
  FramePort* port_;
  CanLegIoConfig config_;
  std::array<Leg, 6> legs_{};  ///< by slot
  CanLegIoStatistics stats_;
};

/// Host side: one leg's hardware, through the link.
class CanLegHardware final : public hal::LegHardware {
 public:
  CanLegHardware(CanLegIoLink& link, LegNumber leg) noexcept;
  const char* name() const noexcept override { return name_.data(); }
  /// Activation needs a fresh sample from the board (it is there and answering).
  hal::CallbackReturn on_activate(hal::Reason& why) noexcept override;
  hal::CallbackReturn on_deactivate(hal::Reason& why) noexcept override;
  hal::CallbackReturn on_error(hal::LifecycleState previous, const hal::Reason& cause,
                               hal::Reason& why) noexcept override;
  hal::ReturnType read(hal::Time time, hal::Duration period, hal::LegSensors& sensors,
                       hal::Reason& why) noexcept override;
  hal::ReturnType write(hal::Time time, hal::Duration period, const hal::LegCommands& commands,
                        hal::Reason& why) noexcept override;

 private:
  void brake() noexcept;
  CanLegIoLink* link_;
  LegNumber leg_;
  std::array<char, 24> name_{};
};

/// Board side: serves up to six local LegHardware backends (already active) to the bus.
class CanLegIoBoard {
 public:
  static constexpr int kMaxFramesPerPump = 256;
  /// `local[slot.index()]` is that leg's backend, or nullptr when it is not on this board.
  CanLegIoBoard(FramePort& port, const std::array<hal::LegHardware*, 6>& local,
                const CanLegIoConfig& config = {}) noexcept
      : port_(&port), local_(local), config_(config) {}
  /// Takes every waiting IO_CMD and applies the newest per leg from `now` (a board runs this
  /// on its CAN receive interrupt, an emulator every millisecond).  False with `why` when a
  /// local backend refused a command.
  bool receive(hal::Time now, hal::Duration period, hal::Reason& why) noexcept;
  /// The board's tick: brakes each leg whose newest command is older than
  /// `command_timeout`, then reads each local leg and sends IO_COUNTS, IO_STATE.  False with
  /// `why` when a local backend failed (that leg is then braked and sends nothing: the
  /// host's sample timeout reports it).
  bool sample(hal::Time now, hal::Duration period, hal::Reason& why) noexcept;
  const CanLegIoStatistics& statistics() const noexcept { return stats_; }

 private:
  struct Leg {
    bool have_command = false;
    hal::LegCommands command;
    hal::Time received{};
    std::uint8_t seq = 0, tick = 0;
    bool braking = true;
  };
  FramePort* port_;
  std::array<hal::LegHardware*, 6> local_;
  CanLegIoConfig config_;
  std::array<Leg, 6> legs_{};
  CanLegIoStatistics stats_;
};

}  // namespace hexplorer::can
