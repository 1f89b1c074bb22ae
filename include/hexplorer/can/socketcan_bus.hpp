#pragma once
/// \file socketcan_bus.hpp
/// A Linux SocketCAN bus endpoint: one CAN_RAW socket bound to one interface (can0, vcan0),
/// carrying the protocol's classic CAN 2.0A data frames (hexplorer::can::Frame).
///
///  - Receive filters: a list of {id, mask} (a frame passes when `(id_rx & mask) ==
///    (id & mask)` for at least one entry); only standard-identifier data frames ever pass
///    (extended and remote frames are filtered out in the kernel); no filter: every one.
///  - Non-blocking I/O with timeouts: `send` and `receive` wait at most the given time
///    (ppoll on the socket), 0 meaning "do not wait".
///  - Error frames (CAN_ERR_FLAG) are enabled by default and come out of `receive` as
///    `ReceiveStatus::kBusError` with the decoded `BusError` (bus-off, error-passive,
///    error-warning, controller overflows, protocol violations, transceiver faults, lost
///    arbitration, missing ACK, error counters); `describe` gives the reason in words.
///  - `record_candump` writes live traffic through can::CandumpWriter (candump_log.hpp),
///    with the kernel's reception timestamps.
///
/// Real-time safety: `send`, `receive`, `set_filters`, `decode_error_frame`, `describe`
/// and the accessors allocate nothing, throw nothing and take no locks (system calls:
/// ppoll, sendto/recvmsg, setsockopt).  `open` and `record_candump` are configuration and
/// logging code: they allocate and return their errors as text naming the interface.
/// One SocketCanBus is used from one thread at a time.
///
/// Library: hexplorer::can (src/can/socketcan_bus.cpp).  Linux only.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/frame.hpp"

namespace hexplorer::can {

/// One receive filter: a standard frame with identifier `id_rx` passes when
/// `(id_rx & mask) == (id & mask)`.  `{0x110, 0x7F0}` passes 0x110..0x11F.
struct CanFilter {
  std::uint16_t id = 0;
  std::uint16_t mask = can::kMaxStandardId;
  bool operator==(const CanFilter&) const = default;
};

/// The controller's fault-confinement state an error frame reports (ISO 11898-1):
/// error-active (TEC, REC < 96), warning (≥ 96), error-passive (≥ 128), bus-off (TEC > 255).
enum class BusState : std::uint8_t { kUnknown, kErrorActive, kErrorWarning, kErrorPassive, kBusOff };
const char* to_string(BusState s) noexcept;

/// A decoded SocketCAN error frame (linux/can/error.h): the error classes of its
/// identifier and the detail bytes that go with them.
struct BusError {
  std::uint32_t classes = 0;           ///< CAN_ERR_* class bits (CAN_ERR_BUSOFF, CAN_ERR_CRTL, …)
  std::uint8_t lost_arbitration_bit = 0;  ///< data[0] with CAN_ERR_LOSTARB (0: unspecified)
  std::uint8_t controller = 0;         ///< data[1] with CAN_ERR_CRTL: CAN_ERR_CRTL_* bits
  std::uint8_t protocol = 0;           ///< data[2] with CAN_ERR_PROT: CAN_ERR_PROT_* bits
  std::uint8_t protocol_location = 0;  ///< data[3] with CAN_ERR_PROT: CAN_ERR_PROT_LOC_*
  std::uint8_t transceiver = 0;        ///< data[4] with CAN_ERR_TRX: CAN_ERR_TRX_*
  bool has_counters = false;           ///< CAN_ERR_CNT: the counters below are valid
  std::uint8_t tx_errors = 0;          ///< data[6]: transmit error counter
  std::uint8_t rx_errors = 0;          ///< data[7]: receive error counter

  /// The state this frame reports (kUnknown when it says nothing about the state).
  BusState state() const noexcept;
  bool bus_off() const noexcept { return state() == BusState::kBusOff; }
  bool error_passive() const noexcept { return state() == BusState::kErrorPassive; }
};

/// Decodes the error frame with identifier `can_id` (CAN_ERR_FLAG set) and payload `data`.
BusError decode_error_frame(std::uint32_t can_id, const std::uint8_t (&data)[8]) noexcept;

/// Writes the reason of `e` in words ("bus-off; controller: TX error-passive; …") into
/// `buffer` (always NUL-terminated when `size` > 0; truncated to fit); returns the length
/// written.  Real-time safe.
std::size_t describe(const BusError& e, char* buffer, std::size_t size) noexcept;
/// The same as a string (not real-time).
std::string describe(const BusError& e);

enum class ReceiveStatus : std::uint8_t {
  kFrame,     ///< `frame` holds a data frame that passed the filters
  kBusError,  ///< `error` holds a decoded error frame
  kTimeout,   ///< nothing arrived within the timeout
  kFailed,    ///< a system call failed: `sys_errno` says why (ENETDOWN: interface down)
};
enum class SendStatus : std::uint8_t {
  kOk,            ///< queued in the kernel for transmission
  kTimeout,       ///< the transmit queue stayed full for the whole timeout (ENOBUFS/EAGAIN)
  kInvalidFrame,  ///< identifier above 0x7FF or DLC above 8: nothing sent
  kFailed,        ///< a system call failed: `last_errno()` says why
};
const char* to_string(ReceiveStatus s) noexcept;
const char* to_string(SendStatus s) noexcept;

/// What `receive` returns.
struct Received {
  ReceiveStatus status = ReceiveStatus::kTimeout;
  can::Frame frame;                ///< kFrame
  BusError error;                  ///< kBusError
  std::int64_t timestamp_ns = 0;   ///< kernel reception time, CLOCK_REALTIME [ns] (0: none)
  bool own = false;                ///< a frame this socket sent (with receive_own_messages)
  int sys_errno = 0;               ///< kFailed
};

struct SocketCanOptions {
  std::vector<CanFilter> filters;  ///< empty: every standard data frame
  bool error_frames = true;        ///< receive error frames (all classes)
  bool loopback = true;            ///< other sockets on this host see our frames (CAN_RAW_LOOPBACK)
  bool receive_own_messages = false;  ///< this socket sees its own frames (CAN_RAW_RECV_OWN_MSGS)
  int receive_buffer_bytes = 0;    ///< SO_RCVBUF; 0: the kernel's default
};

/// Counters of one bus endpoint (real-time path: plain increments).
struct BusStatistics {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;        ///< data frames
  std::uint64_t bus_errors = 0;      ///< error frames
  std::uint64_t send_timeouts = 0;
  std::uint64_t send_failures = 0;   ///< kFailed and kInvalidFrame
  std::uint64_t receive_failures = 0;
  std::uint32_t kernel_drops = 0;    ///< frames the kernel dropped on a full receive queue (SO_RXQ_OVFL)
};

struct SocketCanOpenResult;

class SocketCanBus {
 public:
  /// Opens a CAN_RAW socket on `interface` and configures it.  Errors name the interface:
  /// no such interface, not a CAN interface, interface down, a kernel without SocketCAN
  /// (AF_CAN / CAN_RAW), permission, a failed option.
  static SocketCanOpenResult open(std::string_view interface, const SocketCanOptions& options = {});

  SocketCanBus(SocketCanBus&& other) noexcept;
  SocketCanBus& operator=(SocketCanBus&& other) noexcept;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;
  ~SocketCanBus();

  /// Sends one frame, waiting at most `timeout` for room in the transmit queue.
  SendStatus send(const can::Frame& frame, std::chrono::nanoseconds timeout = {}) noexcept;
  /// Takes the next frame or error frame, waiting at most `timeout` (0: poll once).
  ReceiveStatus receive(Received& out, std::chrono::nanoseconds timeout = {}) noexcept;
  /// Replaces the receive filters (`count` 0: every standard data frame); false with
  /// `last_errno()` on failure.
  bool set_filters(const CanFilter* filters, std::size_t count) noexcept;

  const char* interface() const noexcept { return name_; }
  int interface_index() const noexcept { return index_; }
  int fd() const noexcept { return fd_; }  ///< for an outer poll loop
  int last_errno() const noexcept { return errno_; }
  const BusStatistics& statistics() const noexcept { return stats_; }
  /// The last bus state an error frame reported (kUnknown before any).
  BusState last_state() const noexcept { return state_; }

 private:
  SocketCanBus() = default;
  void close() noexcept;

  int fd_ = -1;
  int index_ = 0;
  int errno_ = 0;
  char name_[16] = {};
  BusStatistics stats_;
  BusState state_ = BusState::kUnknown;
};

/// The result of `SocketCanBus::open`: a bus, or the reason there is none.
struct SocketCanOpenResult {
  std::optional<SocketCanBus> bus;
  std::string error;  ///< "IFACE: reason", empty on success
  bool ok() const noexcept { return bus.has_value(); }
};

/// Options of `record_candump`.
struct RecordOptions {
  std::chrono::nanoseconds duration{std::chrono::seconds(1)};  ///< stop after this long
  std::size_t max_frames = 0;                ///< stop after this many data frames (0: no limit)
  std::chrono::nanoseconds idle_timeout{};   ///< stop after this long without a frame (0: never)
  const std::atomic<bool>* stop = nullptr;   ///< stop within 50 ms of it turning true (another thread)
};
struct RecordResult {
  std::size_t frames = 0;        ///< data frames written
  std::size_t bus_errors = 0;    ///< error frames seen (not written: the log holds 2.0A data frames)
  std::string last_bus_error;    ///< `describe` of the last one
  std::string error;             ///< why recording stopped early (empty: it ran to its limit)
  bool ok() const noexcept { return error.empty(); }
};

/// Records the data frames `bus` receives into `writer` (candump log lines stamped with the
/// kernel's reception time, interface name = the bus's) until one of the limits in
/// `options` is reached.  Not real-time (the writer formats strings).
RecordResult record_candump(SocketCanBus& bus, can::CandumpWriter& writer, const RecordOptions& options);

/// The candump log record of a received data frame on `interface`.
can::LogRecord to_log_record(const Received& r, std::string_view interface);

}  // namespace hexplorer::can
