// SocketCAN bus endpoint (include/hexplorer/can/socketcan_bus.hpp).
#include "hexplorer/can/socketcan_bus.hpp"

// <net/if.h> only: <linux/if.h> redefines its structures (linux/can.h does not pull it in).
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include <cerrno>
#include <cstring>

namespace hexplorer::can {
namespace {

constexpr std::size_t kMaxFilters = 64;  ///< filters `set_filters` takes without allocating

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

/// Waits until `fd` has `events` or `deadline_ns` (CLOCK_MONOTONIC) passes: 1 ready, 0 timeout,
/// −1 error (errno).  EINTR restarts the wait with the time left.
int wait_for(int fd, short events, std::int64_t deadline_ns) noexcept {
  for (;;) {
    const std::int64_t left = deadline_ns - monotonic_ns();
    if (left <= 0) return 0;
    pollfd p{fd, events, 0};
    const timespec ts = to_timespec(left);
    const int n = ppoll(&p, 1, &ts, nullptr);
    if (n > 0) return 1;
    if (n == 0) return 0;
    if (errno != EINTR) return -1;
  }
}

/// A bounded, allocation-free string builder for `describe`.
class Appender {
 public:
  Appender(char* buffer, std::size_t size) noexcept : buffer_(buffer), size_(size) {
    if (size_ > 0) buffer_[0] = '\0';
  }
  void put(const char* s) noexcept {
    for (; *s != '\0'; ++s) put(*s);
  }
  void put(char c) noexcept {
    if (size_ == 0 || length_ + 1 >= size_) return;
    buffer_[length_++] = c;
    buffer_[length_] = '\0';
  }
  void put_unsigned(unsigned v) noexcept {
    char digits[12];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0 && n < 12);
    while (n > 0) put(digits[--n]);
  }
  /// Starts a new "; "-separated part.
  void part(const char* s) noexcept {
    if (parts_++ > 0) put("; ");
    put(s);
  }
  /// Appends `s` to a ", "-separated list inside the current part.
  void item(const char* s, bool& first) noexcept {
    if (!first) put(", ");
    first = false;
    put(s);
  }
  std::size_t length() const noexcept { return length_; }

 private:
  char* buffer_;
  std::size_t size_;
  std::size_t length_ = 0;
  int parts_ = 0;
};

const char* protocol_location(std::uint8_t loc) noexcept {
  switch (loc) {
    case CAN_ERR_PROT_LOC_SOF: return "start of frame";
    case CAN_ERR_PROT_LOC_ID28_21: return "identifier bits 10-3";
    case CAN_ERR_PROT_LOC_ID20_18: return "identifier bits 2-0";
    case CAN_ERR_PROT_LOC_SRTR: return "RTR bit";
    case CAN_ERR_PROT_LOC_IDE: return "identifier extension bit";
    case CAN_ERR_PROT_LOC_ID17_13: return "extended identifier bits 17-13";
    case CAN_ERR_PROT_LOC_ID12_05: return "extended identifier bits 12-5";
    case CAN_ERR_PROT_LOC_ID04_00: return "extended identifier bits 4-0";
    case CAN_ERR_PROT_LOC_RTR: return "RTR bit (extended)";
    case CAN_ERR_PROT_LOC_RES1: return "reserved bit 1";
    case CAN_ERR_PROT_LOC_RES0: return "reserved bit 0";
    case CAN_ERR_PROT_LOC_DLC: return "data length code";
    case CAN_ERR_PROT_LOC_DATA: return "data field";
    case CAN_ERR_PROT_LOC_CRC_SEQ: return "CRC sequence";
    case CAN_ERR_PROT_LOC_CRC_DEL: return "CRC delimiter";
    case CAN_ERR_PROT_LOC_ACK: return "ACK slot";
    case CAN_ERR_PROT_LOC_ACK_DEL: return "ACK delimiter";
    case CAN_ERR_PROT_LOC_EOF: return "end of frame";
    case CAN_ERR_PROT_LOC_INTERM: return "intermission";
    default: return nullptr;
  }
}

const char* transceiver_status(std::uint8_t t) noexcept {
  switch (t) {
    case CAN_ERR_TRX_CANH_NO_WIRE: return "CANH wire missing";
    case CAN_ERR_TRX_CANH_SHORT_TO_BAT: return "CANH shorted to battery";
    case CAN_ERR_TRX_CANH_SHORT_TO_VCC: return "CANH shorted to VCC";
    case CAN_ERR_TRX_CANH_SHORT_TO_GND: return "CANH shorted to ground";
    case CAN_ERR_TRX_CANL_NO_WIRE: return "CANL wire missing";
    case CAN_ERR_TRX_CANL_SHORT_TO_BAT: return "CANL shorted to battery";
    case CAN_ERR_TRX_CANL_SHORT_TO_VCC: return "CANL shorted to VCC";
    case CAN_ERR_TRX_CANL_SHORT_TO_GND: return "CANL shorted to ground";
    case CAN_ERR_TRX_CANL_SHORT_TO_CANH: return "CANL shorted to CANH";
    default: return "unspecified fault";
  }
}

std::string errno_text(int e) {
  const char* d = strerrordesc_np(e);
  return d != nullptr ? std::string(d) : "error " + std::to_string(e);
}

/// The kernel's filter list for ours: standard data frames only (EFF and RTR in the mask,
/// clear in the identifier); none given: one filter passing every standard data frame.
std::size_t kernel_filters(const CanFilter* f, std::size_t n, can_filter (&out)[kMaxFilters]) noexcept {
  constexpr canid_t kKind = CAN_EFF_FLAG | CAN_RTR_FLAG;
  if (n == 0) {
    out[0] = can_filter{0, kKind};
    return 1;
  }
  for (std::size_t i = 0; i < n; ++i)
    out[i] = can_filter{static_cast<canid_t>(f[i].id & CAN_SFF_MASK),
                        static_cast<canid_t>((f[i].mask & CAN_SFF_MASK) | kKind)};
  return n;
}

}  // namespace

// ------------------------------------------------------------------ error frames

const char* to_string(BusState s) noexcept {
  switch (s) {
    case BusState::kUnknown: return "unknown";
    case BusState::kErrorActive: return "error-active";
    case BusState::kErrorWarning: return "error-warning";
    case BusState::kErrorPassive: return "error-passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "?";
}

const char* to_string(ReceiveStatus s) noexcept {
  switch (s) {
    case ReceiveStatus::kFrame: return "frame";
    case ReceiveStatus::kBusError: return "bus error";
    case ReceiveStatus::kTimeout: return "timeout";
    case ReceiveStatus::kFailed: return "failed";
  }
  return "?";
}

const char* to_string(SendStatus s) noexcept {
  switch (s) {
    case SendStatus::kOk: return "ok";
    case SendStatus::kTimeout: return "timeout (transmit queue full)";
    case SendStatus::kInvalidFrame: return "invalid frame";
    case SendStatus::kFailed: return "failed";
  }
  return "?";
}

BusState BusError::state() const noexcept {
  if ((classes & CAN_ERR_BUSOFF) != 0) return BusState::kBusOff;
  if ((classes & CAN_ERR_CRTL) != 0) {
    if ((controller & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) return BusState::kErrorPassive;
    if ((controller & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) return BusState::kErrorWarning;
    if ((controller & CAN_ERR_CRTL_ACTIVE) != 0) return BusState::kErrorActive;
  }
  if ((classes & CAN_ERR_RESTARTED) != 0) return BusState::kErrorActive;
  if (has_counters) {
    const unsigned worst = tx_errors > rx_errors ? tx_errors : rx_errors;
    if (worst >= CAN_ERROR_PASSIVE_THRESHOLD) return BusState::kErrorPassive;
    if (worst >= CAN_ERROR_WARNING_THRESHOLD) return BusState::kErrorWarning;
    return BusState::kErrorActive;
  }
  return BusState::kUnknown;
}

BusError decode_error_frame(std::uint32_t can_id, const std::uint8_t (&data)[8]) noexcept {
  BusError e;
  e.classes = can_id & CAN_ERR_MASK;
  if ((e.classes & CAN_ERR_LOSTARB) != 0) e.lost_arbitration_bit = data[0];
  if ((e.classes & CAN_ERR_CRTL) != 0) e.controller = data[1];
  if ((e.classes & CAN_ERR_PROT) != 0) {
    e.protocol = data[2];
    e.protocol_location = data[3];
  }
  if ((e.classes & CAN_ERR_TRX) != 0) e.transceiver = data[4];
  if ((e.classes & CAN_ERR_CNT) != 0) {
    e.has_counters = true;
    e.tx_errors = data[6];
    e.rx_errors = data[7];
  }
  return e;
}

std::size_t describe(const BusError& e, char* buffer, std::size_t size) noexcept {
  Appender a(buffer, size);
  const std::uint32_t c = e.classes;
  if ((c & CAN_ERR_BUSOFF) != 0) a.part("bus-off (the controller stopped transmitting)");
  if ((c & CAN_ERR_RESTARTED) != 0) a.part("controller restarted");
  if ((c & CAN_ERR_CRTL) != 0) {
    a.part("controller: ");
    bool first = true;
    const std::uint8_t b = e.controller;
    if ((b & CAN_ERR_CRTL_RX_OVERFLOW) != 0) a.item("RX buffer overflow", first);
    if ((b & CAN_ERR_CRTL_TX_OVERFLOW) != 0) a.item("TX buffer overflow", first);
    if ((b & CAN_ERR_CRTL_RX_WARNING) != 0) a.item("RX error-warning", first);
    if ((b & CAN_ERR_CRTL_TX_WARNING) != 0) a.item("TX error-warning", first);
    if ((b & CAN_ERR_CRTL_RX_PASSIVE) != 0) a.item("RX error-passive", first);
    if ((b & CAN_ERR_CRTL_TX_PASSIVE) != 0) a.item("TX error-passive", first);
    if ((b & CAN_ERR_CRTL_ACTIVE) != 0) a.item("back to error-active", first);
    if (first) a.put("unspecified problem");
  }
  if ((c & CAN_ERR_PROT) != 0) {
    a.part("protocol violation: ");
    bool first = true;
    const std::uint8_t b = e.protocol;
    if ((b & CAN_ERR_PROT_BIT) != 0) a.item("bit error", first);
    if ((b & CAN_ERR_PROT_FORM) != 0) a.item("frame format error", first);
    if ((b & CAN_ERR_PROT_STUFF) != 0) a.item("bit stuffing error", first);
    if ((b & CAN_ERR_PROT_BIT0) != 0) a.item("unable to send a dominant bit", first);
    if ((b & CAN_ERR_PROT_BIT1) != 0) a.item("unable to send a recessive bit", first);
    if ((b & CAN_ERR_PROT_OVERLOAD) != 0) a.item("bus overload", first);
    if ((b & CAN_ERR_PROT_ACTIVE) != 0) a.item("active error announcement", first);
    if ((b & CAN_ERR_PROT_TX) != 0) a.item("while transmitting", first);
    if (first) a.put("unspecified");
    if (const char* where = protocol_location(e.protocol_location)) {
      a.put(" at the ");
      a.put(where);
    }
  }
  if ((c & CAN_ERR_TRX) != 0) {
    a.part("transceiver: ");
    a.put(transceiver_status(e.transceiver));
  }
  if ((c & CAN_ERR_LOSTARB) != 0) {
    a.part("lost arbitration");
    if (e.lost_arbitration_bit != 0) {
      a.put(" at bit ");
      a.put_unsigned(e.lost_arbitration_bit);
    }
  }
  if ((c & CAN_ERR_ACK) != 0) a.part("no ACK on transmission (no other node on the bus?)");
  if ((c & CAN_ERR_TX_TIMEOUT) != 0) a.part("transmit timeout");
  if ((c & CAN_ERR_BUSERROR) != 0) a.part("bus error");
  if (e.has_counters) {
    a.part("error counters TX ");
    a.put_unsigned(e.tx_errors);
    a.put(", RX ");
    a.put_unsigned(e.rx_errors);
  }
  if (c == 0) a.part("error frame without an error class");
  return a.length();
}

std::string describe(const BusError& e) {
  char text[512];
  const std::size_t n = describe(e, text, sizeof text);
  return std::string(text, n);
}

// ------------------------------------------------------------------ the bus

SocketCanOpenResult SocketCanBus::open(std::string_view interface, const SocketCanOptions& options) {
  SocketCanOpenResult result;
  const std::string name(interface);
  auto why_text = [&](const std::string& why) { return (name.empty() ? std::string("(no interface)") : name) + ": " + why; };
  auto fail = [&](const std::string& why) -> SocketCanOpenResult {
    result.error = why_text(why);
    return std::move(result);
  };
  if (name.empty()) return fail("empty interface name");
  if (name.size() >= IFNAMSIZ) return fail("interface name longer than " + std::to_string(IFNAMSIZ - 1) + " characters");
  if (name.find_first_of("/ \t\r\n") != std::string::npos) return fail("interface name contains '/' or white space");
  if (options.filters.size() > kMaxFilters)
    return fail(std::to_string(options.filters.size()) + " receive filters (at most " + std::to_string(kMaxFilters) + ")");

  SocketCanBus bus;
  bus.fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  const int socket_errno = bus.fd_ < 0 ? errno : 0;
  const std::string no_socketcan =
      "this kernel has no SocketCAN raw sockets (socket(PF_CAN, SOCK_RAW, CAN_RAW): " + errno_text(socket_errno) +
      "; load the can and can-raw modules, or use a kernel with CONFIG_CAN_RAW)";

  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0) {
    const int e = errno;
    std::string why = e == ENODEV ? "no such network interface (a virtual bus for tests: ip link add dev " + name +
                                        " type vcan && ip link set " + name + " up)"
                                  : "cannot look the interface up: " + errno_text(e);
    if (socket_errno == EAFNOSUPPORT || socket_errno == EPROTONOSUPPORT) why += "; besides, " + no_socketcan;
    return fail(why);
  }
  if (socket_errno == EPERM || socket_errno == EACCES) return fail("not permitted to open a CAN_RAW socket: " + errno_text(socket_errno));
  if (socket_errno != 0) return fail(no_socketcan);

  {  // the link type and state, through a socket of a family every kernel has
    const int probe = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (probe >= 0) {
      ifreq ifr{};
      std::memcpy(ifr.ifr_name, name.c_str(), name.size() + 1);
      if (::ioctl(probe, SIOCGIFHWADDR, &ifr) == 0 && ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
        const int type = ifr.ifr_hwaddr.sa_family;
        ::close(probe);
        return fail("not a CAN interface (link type " + std::to_string(type) + ", CAN is " + std::to_string(ARPHRD_CAN) + ")");
      }
      ifr = ifreq{};
      std::memcpy(ifr.ifr_name, name.c_str(), name.size() + 1);
      if (::ioctl(probe, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0) {
        ::close(probe);
        return fail("interface is down (ip link set " + name + " up)");
      }
      ::close(probe);
    }
  }

  auto set = [&](int level, int option, const void* value, socklen_t size, const char* what) -> bool {
    if (::setsockopt(bus.fd_, level, option, value, size) == 0) return true;
    result.error = why_text(std::string("cannot set ") + what + ": " + errno_text(errno));
    return false;
  };
  can_filter filters[kMaxFilters];
  const std::size_t nf = kernel_filters(options.filters.data(), options.filters.size(), filters);
  if (!set(SOL_CAN_RAW, CAN_RAW_FILTER, filters, static_cast<socklen_t>(nf * sizeof(can_filter)), "the receive filters"))
    return result;
  const can_err_mask_t err_mask = options.error_frames ? CAN_ERR_MASK : 0;
  if (!set(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask, "the error-frame filter")) return result;
  const int loopback = options.loopback ? 1 : 0, own = options.receive_own_messages ? 1 : 0, on = 1;
  if (!set(SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof loopback, "CAN_RAW_LOOPBACK")) return result;
  if (!set(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own, "CAN_RAW_RECV_OWN_MSGS")) return result;
  if (options.receive_buffer_bytes > 0 &&
      !set(SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof options.receive_buffer_bytes, "SO_RCVBUF"))
    return result;
  if (!set(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on, "SO_TIMESTAMPNS")) return result;
  if (!set(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on, "SO_RXQ_OVFL")) return result;

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(bus.fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    return fail(e == ENODEV ? std::string("not a CAN interface (bind: ") + errno_text(e) + ")"
                            : "cannot bind the CAN_RAW socket: " + errno_text(e));
  }
  bus.index_ = static_cast<int>(index);
  std::memcpy(bus.name_, name.c_str(), name.size() + 1);
  result.bus.emplace(std::move(bus));
  return result;
}

SocketCanBus::SocketCanBus(SocketCanBus&& other) noexcept { *this = std::move(other); }

SocketCanBus& SocketCanBus::operator=(SocketCanBus&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    index_ = other.index_;
    errno_ = other.errno_;
    std::memcpy(name_, other.name_, sizeof name_);
    stats_ = other.stats_;
    state_ = other.state_;
    other.fd_ = -1;
  }
  return *this;
}

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

SendStatus SocketCanBus::send(const can::Frame& frame, std::chrono::nanoseconds timeout) noexcept {
  if (frame.id > can::kMaxStandardId || frame.dlc > can::kMaxDlc) {
    ++stats_.send_failures;
    errno_ = EINVAL;
    return SendStatus::kInvalidFrame;
  }
  can_frame cf{};
  cf.can_id = frame.id;
  cf.len = frame.dlc;
  std::memcpy(cf.data, frame.data.data(), frame.dlc);
  const std::int64_t deadline = monotonic_ns() + timeout.count();
  for (;;) {
    const ssize_t n = ::send(fd_, &cf, sizeof cf, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof cf)) {
      ++stats_.sent;
      return SendStatus::kOk;
    }
    const int e = n < 0 ? errno : EIO;
    if (e == EINTR) continue;
    if (e != EAGAIN && e != ENOBUFS) {
      errno_ = e;
      ++stats_.send_failures;
      return SendStatus::kFailed;
    }
    errno_ = e;
    if (monotonic_ns() >= deadline) break;
    if (e == EAGAIN) {  // socket send buffer full: writable again when the kernel frees it
      if (wait_for(fd_, POLLOUT, deadline) < 0 && errno != EINTR) {
        errno_ = errno;
        ++stats_.send_failures;
        return SendStatus::kFailed;
      }
    } else {  // ENOBUFS: the device queue is full, and poll does not say when it drains
      const std::int64_t left = deadline - monotonic_ns();
      const timespec nap = to_timespec(left < 100'000 ? left : 100'000);
      clock_nanosleep(CLOCK_MONOTONIC, 0, &nap, nullptr);
    }
  }
  ++stats_.send_timeouts;
  return SendStatus::kTimeout;
}

ReceiveStatus SocketCanBus::receive(Received& out, std::chrono::nanoseconds timeout) noexcept {
  out.status = ReceiveStatus::kTimeout;
  out.own = false;
  out.timestamp_ns = 0;
  out.sys_errno = 0;
  const std::int64_t deadline = monotonic_ns() + timeout.count();
  can_frame cf{};
  alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  for (;;) {
    iovec iov{&cf, sizeof cf};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n >= 0) {
      if (n != static_cast<ssize_t>(sizeof cf)) continue;  // not a classic frame (never with FD off)
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          out.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
          std::uint32_t drops = 0;
          std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
          stats_.kernel_drops = drops;
        }
      }
      out.own = (msg.msg_flags & MSG_CONFIRM) != 0;
      if ((cf.can_id & CAN_ERR_FLAG) != 0) {
        std::uint8_t data[8];
        std::memcpy(data, cf.data, sizeof data);
        out.error = decode_error_frame(cf.can_id, data);
        if (const BusState s = out.error.state(); s != BusState::kUnknown) state_ = s;
        ++stats_.bus_errors;
        out.status = ReceiveStatus::kBusError;
        return out.status;
      }
      if ((cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) continue;  // filtered in the kernel already
      out.frame = can::Frame{};
      out.frame.id = static_cast<std::uint16_t>(cf.can_id & CAN_SFF_MASK);
      out.frame.dlc = cf.len > can::kMaxDlc ? static_cast<std::uint8_t>(can::kMaxDlc) : cf.len;
      std::memcpy(out.frame.data.data(), cf.data, out.frame.dlc);
      ++stats_.received;
      out.status = ReceiveStatus::kFrame;
      return out.status;
    }
    const int e = errno;
    if (e == EINTR) continue;
    if (e != EAGAIN) {
      errno_ = out.sys_errno = e;
      ++stats_.receive_failures;
      out.status = ReceiveStatus::kFailed;
      return out.status;
    }
    const int w = wait_for(fd_, POLLIN, deadline);
    if (w == 0) return out.status;  // kTimeout
    if (w < 0) {
      errno_ = out.sys_errno = errno;
      ++stats_.receive_failures;
      out.status = ReceiveStatus::kFailed;
      return out.status;
    }
  }
}

bool SocketCanBus::set_filters(const CanFilter* filters, std::size_t count) noexcept {
  if (count > kMaxFilters) {
    errno_ = EINVAL;
    return false;
  }
  can_filter k[kMaxFilters];
  const std::size_t n = kernel_filters(filters, count, k);
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k, static_cast<socklen_t>(n * sizeof(can_filter))) != 0) {
    errno_ = errno;
    return false;
  }
  return true;
}

// ------------------------------------------------------------------ recording

can::LogRecord to_log_record(const Received& r, std::string_view interface) {
  std::int64_t ns = r.timestamp_ns;
  if (ns <= 0) {
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    ns = static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
  }
  can::LogRecord rec;
  rec.seconds = ns / 1'000'000'000;
  rec.microseconds = static_cast<std::uint32_t>((ns % 1'000'000'000) / 1000);
  rec.interface.assign(interface);
  rec.frame = r.frame;
  return rec;
}

RecordResult record_candump(SocketCanBus& bus, can::CandumpWriter& writer, const RecordOptions& options) {
  RecordResult result;
  const std::int64_t end = monotonic_ns() + options.duration.count();
  const std::int64_t idle = options.idle_timeout.count();
  std::int64_t last = monotonic_ns();
  Received r;
  for (;;) {
    const std::int64_t now = monotonic_ns();
    if (now >= end) break;
    if (idle > 0 && now - last >= idle) break;
    std::int64_t wait = end - now;
    if (idle > 0 && last + idle - now < wait) wait = last + idle - now;
    if (options.stop != nullptr) {
      if (options.stop->load(std::memory_order_relaxed)) break;
      if (wait > 50'000'000) wait = 50'000'000;
    }
    const ReceiveStatus s = bus.receive(r, std::chrono::nanoseconds(wait));
    if (s == ReceiveStatus::kTimeout) continue;
    if (s == ReceiveStatus::kFailed) {
      result.error = std::string(bus.interface()) + ": receive failed: " + errno_text(r.sys_errno);
      break;
    }
    last = monotonic_ns();
    if (s == ReceiveStatus::kBusError) {
      ++result.bus_errors;
      result.last_bus_error = describe(r.error);
      continue;
    }
    if (!writer.write(to_log_record(r, bus.interface()))) {
      result.error = std::string(bus.interface()) + ": candump log: " + writer.error();
      break;
    }
    ++result.frames;
    if (options.max_frames > 0 && result.frames >= options.max_frames) break;
  }
  return result;
}

}  // namespace hexplorer::can
