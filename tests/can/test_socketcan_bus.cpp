// hexplorer::can on a real kernel CAN bus (include/hexplorer/can/socketcan_bus.hpp).
//
// The suites SocketCanOpen and SocketCanErrorFrame run anywhere (ctest SocketCanHost runs
// them on the development kernel, which has no AF_CAN).  SocketCanBus needs vcan0 and
// vcan1 up and vcan2 down: tests/can/vm/run-in-vm.sh boots a kernel that has them (ctest
// SocketCanBusInVm).  Without them those tests fail with the open error — never skip.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/protocol.hpp"
#include "hexplorer/can/socketcan_bus.hpp"

namespace {

using hexplorer::can::Frame;
using hexplorer::can::BusState;
using hexplorer::can::CanFilter;
using hexplorer::can::Received;
using hexplorer::can::ReceiveStatus;
using hexplorer::can::SendStatus;
using hexplorer::can::SocketCanBus;
using hexplorer::can::SocketCanOptions;
using namespace std::chrono_literals;

bool kernel_has_can_raw() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Frame make_frame(std::uint16_t id, std::initializer_list<std::uint8_t> bytes) {
  Frame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

double now_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The bus on `iface`, or nothing with a test failure giving the reason.
std::optional<SocketCanBus> open_bus(const char* iface, const SocketCanOptions& options = {}) {
  auto r = SocketCanBus::open(iface, options);
  if (!r.ok())
    ADD_FAILURE() << "cannot open " << iface << ": " << r.error
                  << " (run this test through tests/can/vm/run-in-vm.sh)";
  return std::move(r.bus);
}

/// A raw socket of our own, to put frames on the bus that SocketCanBus refuses to send
/// (extended identifiers, error frames).
class RawSocket {
 public:
  explicit RawSocket(const char* iface) {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    EXPECT_GE(fd_, 0) << std::strerror(errno);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(iface));
    EXPECT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// errno of the write (0: sent)
  int write(canid_t id, std::initializer_list<std::uint8_t> bytes) {
    can_frame cf{};
    cf.can_id = id;
    cf.len = static_cast<std::uint8_t>(bytes.size());
    std::copy(bytes.begin(), bytes.end(), cf.data);
    return ::write(fd_, &cf, sizeof cf) == static_cast<ssize_t>(sizeof cf) ? 0 : errno;
  }

 private:
  int fd_ = -1;
};

// ------------------------------------------------------------------ open errors (anywhere)

TEST(SocketCanOpen, MissingInterfaceIsNamedWithTheReason) {
  const auto r = SocketCanBus::open("hxnope0");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("hxnope0: ", 0), 0u) << r.error;
  EXPECT_TRUE(contains(r.error, "no such network interface")) << r.error;
  // on a kernel without SocketCAN the message says that too (this development kernel)
  EXPECT_EQ(contains(r.error, "this kernel has no SocketCAN"), !kernel_has_can_raw()) << r.error;
}

TEST(SocketCanOpen, NonCanInterfaceOrKernelWithoutAfCan) {
  const auto r = SocketCanBus::open("lo");
  ASSERT_FALSE(r.ok());
  if (kernel_has_can_raw())
    EXPECT_EQ(r.error, "lo: not a CAN interface (link type 772, CAN is 280)");
  else
    EXPECT_TRUE(contains(r.error, "lo: this kernel has no SocketCAN raw sockets (socket(PF_CAN, SOCK_RAW, CAN_RAW): "))
        << r.error;
}

TEST(SocketCanOpen, BadNamesAreRejectedBeforeAnySystemCall) {
  EXPECT_EQ(SocketCanBus::open("").error, "(no interface): empty interface name");
  EXPECT_EQ(SocketCanBus::open("abcdefghijklmnop").error,
            "abcdefghijklmnop: interface name longer than 15 characters");
  EXPECT_EQ(SocketCanBus::open("can0/x").error, "can0/x: interface name contains '/' or white space");
  SocketCanOptions many;
  many.filters.resize(65);
  EXPECT_EQ(SocketCanBus::open("vcan0", many).error, "vcan0: 65 receive filters (at most 64)");
}

// ------------------------------------------------------------------ error-frame decoding (anywhere)

hexplorer::can::BusError decode(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  std::uint8_t data[8] = {};
  std::copy(bytes.begin(), bytes.end(), data);
  return hexplorer::can::decode_error_frame(id, data);
}

TEST(SocketCanErrorFrame, BusOffWithCounters) {
  const auto e = decode(CAN_ERR_FLAG | CAN_ERR_BUSOFF | CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 248, 3});
  EXPECT_EQ(e.state(), BusState::kBusOff);
  EXPECT_TRUE(e.bus_off());
  EXPECT_TRUE(e.has_counters);
  EXPECT_EQ(e.tx_errors, 248);
  EXPECT_EQ(e.rx_errors, 3);
  EXPECT_EQ(hexplorer::can::describe(e), "bus-off (the controller stopped transmitting); error counters TX 248, RX 3");
}

TEST(SocketCanErrorFrame, ControllerStates) {
  const auto passive = decode(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE});
  EXPECT_EQ(passive.state(), BusState::kErrorPassive);
  EXPECT_TRUE(passive.error_passive());
  EXPECT_EQ(hexplorer::can::describe(passive), "controller: TX error-passive");
  const auto warning = decode(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_RX_OVERFLOW});
  EXPECT_EQ(warning.state(), BusState::kErrorWarning);
  EXPECT_EQ(hexplorer::can::describe(warning), "controller: RX buffer overflow, RX error-warning");
  const auto active = decode(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE});
  EXPECT_EQ(active.state(), BusState::kErrorActive);
  const auto restarted = decode(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {});
  EXPECT_EQ(restarted.state(), BusState::kErrorActive);
  EXPECT_EQ(hexplorer::can::describe(restarted), "controller restarted");
  // counters alone: ISO 11898-1 thresholds 96 (warning) and 128 (passive)
  EXPECT_EQ(decode(CAN_ERR_FLAG | CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 95, 0}).state(), BusState::kErrorActive);
  EXPECT_EQ(decode(CAN_ERR_FLAG | CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 0, 96}).state(), BusState::kErrorWarning);
  EXPECT_EQ(decode(CAN_ERR_FLAG | CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 128, 0}).state(), BusState::kErrorPassive);
}

TEST(SocketCanErrorFrame, ProtocolTransceiverArbitrationAck) {
  const auto prot = decode(CAN_ERR_FLAG | CAN_ERR_PROT | CAN_ERR_BUSERROR,
                           {0, 0, CAN_ERR_PROT_STUFF | CAN_ERR_PROT_TX, CAN_ERR_PROT_LOC_DATA});
  EXPECT_EQ(prot.state(), BusState::kUnknown);
  EXPECT_EQ(hexplorer::can::describe(prot),
            "protocol violation: bit stuffing error, while transmitting at the data field; bus error");
  const auto trx = decode(CAN_ERR_FLAG | CAN_ERR_TRX, {0, 0, 0, 0, CAN_ERR_TRX_CANH_SHORT_TO_GND});
  EXPECT_EQ(hexplorer::can::describe(trx), "transceiver: CANH shorted to ground");
  const auto arb = decode(CAN_ERR_FLAG | CAN_ERR_LOSTARB | CAN_ERR_ACK, {5});
  EXPECT_EQ(hexplorer::can::describe(arb), "lost arbitration at bit 5; no ACK on transmission (no other node on the bus?)");
  // detail bytes without their class bit are not read
  const auto none = decode(CAN_ERR_FLAG, {7, 7, 7, 7, 7, 7, 7, 7});
  EXPECT_EQ(none.controller, 0);
  EXPECT_FALSE(none.has_counters);
  EXPECT_EQ(hexplorer::can::describe(none), "error frame without an error class");
}

TEST(SocketCanErrorFrame, DescribeTruncatesIntoSmallBuffers) {
  const auto e = decode(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {});
  char small[8];
  std::memset(small, 'x', sizeof small);
  EXPECT_EQ(hexplorer::can::describe(e, small, sizeof small), 7u);
  EXPECT_STREQ(small, "bus-off");
  char none[1] = {'x'};
  EXPECT_EQ(hexplorer::can::describe(e, none, 1), 0u);
  EXPECT_EQ(none[0], '\0');
}

// ------------------------------------------------------------------ on a real bus (vcan, in the VM)

TEST(SocketCanBus, SendReceiveRoundTrip) {
  auto a = open_bus("vcan0");
  ASSERT_TRUE(a);
  auto b = open_bus("vcan0");
  ASSERT_TRUE(b);
  EXPECT_STREQ(a->interface(), "vcan0");
  EXPECT_GT(a->interface_index(), 0);

  const Frame sent = make_frame(0x101, {1, 2, 3, 4, 5, 6, 7, 8});
  const double t0 = now_seconds(CLOCK_REALTIME);
  ASSERT_EQ(a->send(sent), SendStatus::kOk);
  Received r;
  ASSERT_EQ(b->receive(r, 1s), ReceiveStatus::kFrame);
  EXPECT_EQ(r.frame, sent);
  EXPECT_FALSE(r.own);
  // the kernel's reception stamp: after t0 and within the second the test took
  const double stamp = 1e-9 * static_cast<double>(r.timestamp_ns);
  EXPECT_GE(stamp, t0 - 1e-3);
  EXPECT_LE(stamp, now_seconds(CLOCK_REALTIME) + 1e-3);
  // a socket does not see its own frames unless asked to (CAN_RAW_RECV_OWN_MSGS off)
  EXPECT_EQ(a->receive(r, 0ns), ReceiveStatus::kTimeout);
  // zero-length frame
  ASSERT_EQ(a->send(make_frame(0x7FF, {})), SendStatus::kOk);
  ASSERT_EQ(b->receive(r, 1s), ReceiveStatus::kFrame);
  EXPECT_EQ(r.frame, make_frame(0x7FF, {}));

  // ping-pong: a → b → a, timed; every frame must come back unchanged and in order
  constexpr int kRounds = 2000;
  std::vector<double> rtt_us;
  rtt_us.reserve(kRounds);
  for (int i = 0; i < kRounds; ++i) {
    const Frame ping = make_frame(0x110, {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8)});
    const double s = now_seconds(CLOCK_MONOTONIC);
    ASSERT_EQ(a->send(ping), SendStatus::kOk);
    ASSERT_EQ(b->receive(r, 1s), ReceiveStatus::kFrame) << "round " << i;
    ASSERT_EQ(r.frame, ping);
    Frame pong = r.frame;
    pong.id = 0x111;
    ASSERT_EQ(b->send(pong), SendStatus::kOk);
    ASSERT_EQ(a->receive(r, 1s), ReceiveStatus::kFrame) << "round " << i;
    ASSERT_EQ(r.frame, pong);
    rtt_us.push_back(1e6 * (now_seconds(CLOCK_MONOTONIC) - s));
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  const double p50 = rtt_us[kRounds / 2], p99 = rtt_us[kRounds * 99 / 100], max = rtt_us.back();
  std::printf("round trip a->b->a on vcan0 over %d rounds: p50 %.1f us, p99 %.1f us, max %.1f us\n", kRounds, p50,
              p99, max);
  RecordProperty("rtt_p50_us", std::to_string(p50));
  RecordProperty("rtt_p99_us", std::to_string(p99));
  // TCG on a shared 2-core host measured ≈ 12 µs; a 100 Hz control loop needs the median
  // far below its 10 ms period — 2 ms leaves room for a loaded machine
  EXPECT_LT(p50, 2000.0);
  EXPECT_EQ(a->statistics().sent, kRounds + 2u);
  EXPECT_EQ(b->statistics().received, kRounds + 2u);
  EXPECT_EQ(a->statistics().received, static_cast<std::uint64_t>(kRounds));
}

// The real-time calls allocate nothing (the heap counter of tests/support).
TEST(SocketCanBus, SendReceiveFiltersAndDescribeAllocateNothing) {
  auto a = open_bus("vcan0");
  ASSERT_TRUE(a);
  auto b = open_bus("vcan0");
  ASSERT_TRUE(b);
  RawSocket raw("vcan0");
  const CanFilter filters[] = {{0x100, 0x700}};
  Received r;
  char reason[128];
  int frames = 0, errors = 0;
  {  // the counter counts in this binary
    hexplorer::test::g_allocations = 0;
    auto probe = std::make_unique<int>(1);
    EXPECT_EQ(hexplorer::test::g_allocations.load(), 1);
  }
  hexplorer::test::g_allocations = 0;
  hexplorer::test::g_counting = true;
  for (int i = 0; i < 200; ++i) {
    if (a->send(make_frame(static_cast<std::uint16_t>(0x100 + i % 0x100), {1, 2, 3})) == SendStatus::kOk &&
        b->receive(r, 100ms) == ReceiveStatus::kFrame)
      ++frames;
  }
  const bool filtered = b->set_filters(filters, 1);
  const int injected = raw.write(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_PASSIVE});
  if (b->receive(r, 100ms) == ReceiveStatus::kBusError) {
    ++errors;
    hexplorer::can::describe(r.error, reason, sizeof reason);
  }
  const bool none = b->receive(r, 1ms) == ReceiveStatus::kTimeout;
  hexplorer::test::g_counting = false;
  EXPECT_EQ(hexplorer::test::g_allocations.load(), 0);
  EXPECT_EQ(frames, 200);
  EXPECT_TRUE(filtered);
  EXPECT_EQ(injected, 0);
  EXPECT_EQ(errors, 1);
  EXPECT_TRUE(none);
  EXPECT_STREQ(reason, "controller: RX error-passive");
}

TEST(SocketCanBus, ReceiveOwnMessagesWhenAsked) {
  SocketCanOptions o;
  o.receive_own_messages = true;
  auto a = open_bus("vcan0", o);
  ASSERT_TRUE(a);
  ASSERT_EQ(a->send(make_frame(0x200, {9})), SendStatus::kOk);
  Received r;
  ASSERT_EQ(a->receive(r, 1s), ReceiveStatus::kFrame);
  EXPECT_TRUE(r.own);
  EXPECT_EQ(r.frame, make_frame(0x200, {9}));
}

TEST(SocketCanBus, FramesStayOnTheirInterface) {
  auto a = open_bus("vcan0");
  ASSERT_TRUE(a);
  auto other = open_bus("vcan1");
  ASSERT_TRUE(other);
  ASSERT_EQ(a->send(make_frame(0x100, {1})), SendStatus::kOk);
  Received r;
  EXPECT_EQ(other->receive(r, 100ms), ReceiveStatus::kTimeout);
}

TEST(SocketCanBus, ReceiveFilters) {
  auto a = open_bus("vcan0");
  ASSERT_TRUE(a);
  SocketCanOptions o;
  o.filters = {CanFilter{0x110, 0x7F0}, CanFilter{0x030, 0x7FF}};  // PHASE_EST*, MODE_CHANGE
  auto b = open_bus("vcan0", o);
  ASSERT_TRUE(b);
  for (std::uint16_t id : std::initializer_list<std::uint16_t>{0x010, 0x030, 0x031, 0x110, 0x116, 0x11F, 0x120, 0x200})
    ASSERT_EQ(a->send(make_frame(id, {static_cast<std::uint8_t>(id)})), SendStatus::kOk);
  RawSocket raw("vcan0");  // an extended frame whose low bits match a filter, and a remote frame
  ASSERT_EQ(raw.write(CAN_EFF_FLAG | 0x110, {1}), 0);
  ASSERT_EQ(raw.write(CAN_RTR_FLAG | 0x030, {}), 0);
  Received r;
  std::vector<std::uint16_t> got;
  while (b->receive(r, 100ms) == ReceiveStatus::kFrame) got.push_back(r.frame.id);
  EXPECT_EQ(got, (std::vector<std::uint16_t>{0x030, 0x110, 0x116, 0x11F}));

  // replaced at run time
  const CanFilter only_joints[] = {{0x200, 0x7F0}};
  ASSERT_TRUE(b->set_filters(only_joints, 1));
  for (std::uint16_t id : std::initializer_list<std::uint16_t>{0x110, 0x030, 0x201})
    ASSERT_EQ(a->send(make_frame(id, {})), SendStatus::kOk);
  got.clear();
  while (b->receive(r, 100ms) == ReceiveStatus::kFrame) got.push_back(r.frame.id);
  EXPECT_EQ(got, (std::vector<std::uint16_t>{0x201}));
  // no filters: every standard data frame again
  ASSERT_TRUE(b->set_filters(nullptr, 0));
  ASSERT_EQ(a->send(make_frame(0x555, {})), SendStatus::kOk);
  ASSERT_EQ(b->receive(r, 1s), ReceiveStatus::kFrame);
  EXPECT_EQ(r.frame.id, 0x555);
}

TEST(SocketCanBus, ReceiveTimeouts) {
  auto b = open_bus("vcan0");
  ASSERT_TRUE(b);
  Received r;
  for (auto timeout : {0ms, 20ms, 150ms}) {
    const double s = now_seconds(CLOCK_MONOTONIC);
    EXPECT_EQ(b->receive(r, timeout), ReceiveStatus::kTimeout);
    const double waited = now_seconds(CLOCK_MONOTONIC) - s;
    const double want = std::chrono::duration<double>(timeout).count();
    // never early; late by at most 250 ms (TCG guest on a loaded host: timer slack and
    // scheduling, not our code — the loop waits once for the time left)
    EXPECT_GE(waited, want) << "timeout " << want;
    EXPECT_LT(waited, want + 0.25) << "timeout " << want;
  }
  // a frame already queued is returned at once even with a long timeout
  auto a = open_bus("vcan0");
  ASSERT_TRUE(a);
  ASSERT_EQ(a->send(make_frame(0x300, {1})), SendStatus::kOk);
  const double s = now_seconds(CLOCK_MONOTONIC);
  EXPECT_EQ(b->receive(r, 10s), ReceiveStatus::kFrame);
  EXPECT_LT(now_seconds(CLOCK_MONOTONIC) - s, 1.0);
}

TEST(SocketCanBus, InvalidFramesAreNotSent) {
  auto a = open_bus("vcan0");
  ASSERT_TRUE(a);
  auto b = open_bus("vcan0");
  ASSERT_TRUE(b);
  Frame f = make_frame(0x7FF, {});
  f.id = 0x800;
  EXPECT_EQ(a->send(f), SendStatus::kInvalidFrame);
  f.id = 0x100;
  f.dlc = 9;
  EXPECT_EQ(a->send(f), SendStatus::kInvalidFrame);
  EXPECT_EQ(a->last_errno(), EINVAL);
  EXPECT_EQ(a->statistics().send_failures, 2u);
  Received r;
  EXPECT_EQ(b->receive(r, 100ms), ReceiveStatus::kTimeout);
}

TEST(SocketCanBus, OpenErrorsOnARealCanKernel) {
  auto down = SocketCanBus::open("vcan2");  // created by run-in-vm.sh, left down
  ASSERT_FALSE(down.ok());
  EXPECT_EQ(down.error, "vcan2: interface is down (ip link set vcan2 up)");
  auto lo = SocketCanBus::open("lo");
  EXPECT_EQ(lo.error, "lo: not a CAN interface (link type 772, CAN is 280)");
}

// vcan has no controller, so it never raises error frames itself; but the kernel routes an
// error frame written to the bus by another socket exactly like a driver's (af_can delivers
// CAN_ERR_FLAG frames only to sockets whose CAN_RAW_ERR_FILTER matches).  So these are
// crafted payloads going through the real kernel path, not a controller's own reports.
TEST(SocketCanBus, ErrorFramesFromTheKernelAreSurfacedWithReasons) {
  auto b = open_bus("vcan0");
  ASSERT_TRUE(b);
  SocketCanOptions quiet;
  quiet.error_frames = false;
  auto no_errors = open_bus("vcan0", quiet);
  ASSERT_TRUE(no_errors);
  RawSocket raw("vcan0");
  ASSERT_EQ(raw.write(CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 130, 0}), 0);
  ASSERT_EQ(raw.write(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}), 0);
  Received r;
  ASSERT_EQ(b->receive(r, 1s), ReceiveStatus::kBusError);
  EXPECT_TRUE(r.error.error_passive());
  EXPECT_EQ(b->last_state(), BusState::kErrorPassive);
  EXPECT_EQ(hexplorer::can::describe(r.error), "controller: TX error-passive; error counters TX 130, RX 0");
  ASSERT_EQ(b->receive(r, 1s), ReceiveStatus::kBusError);
  EXPECT_TRUE(r.error.bus_off());
  EXPECT_EQ(b->last_state(), BusState::kBusOff);
  EXPECT_EQ(b->statistics().bus_errors, 2u);
  EXPECT_EQ(b->statistics().received, 0u);
  // with error frames off they never arrive
  EXPECT_EQ(no_errors->receive(r, 100ms), ReceiveStatus::kTimeout);
}

TEST(SocketCanBus, RecordsLiveTrafficAsACandumpLogOurReaderReadsBack) {
  auto recorder = open_bus("vcan0");
  ASSERT_TRUE(recorder);
  auto a = open_bus("vcan0");
  ASSERT_TRUE(a);
  RawSocket raw("vcan0");
  // one gait broadcast and a leg's replies, as the protocol encodes them, and odd lengths
  std::vector<Frame> sent;
  Frame f;
  namespace can = hexplorer::can;
  ASSERT_TRUE(can::ok(can::encode(can::GaitInput{7, 0.05, -0.02, 0.1}, f)));
  sent.push_back(f);
  ASSERT_TRUE(can::ok(can::encode(can::GaitPhase{7, 12.345, 0.6, false}, f)));
  sent.push_back(f);
  ASSERT_TRUE(can::ok(can::encode(can::PhaseEstimate{3, 7, 12.35, true}, f)));
  sent.push_back(f);
  for (int i = 0; i <= 8; ++i) {
    Frame g = make_frame(static_cast<std::uint16_t>(0x700 + i), {});
    g.dlc = static_cast<std::uint8_t>(i);
    for (int k = 0; k < i; ++k) g.data[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(0x11 * (k + 1));
    sent.push_back(g);
  }
  const double t0 = now_seconds(CLOCK_REALTIME);
  for (std::size_t i = 0; i < sent.size(); ++i) {
    ASSERT_EQ(a->send(sent[i]), SendStatus::kOk);
    if (i == 4) {
      ASSERT_EQ(raw.write(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}), 0);
    }
  }
  const char* dir = std::getenv("HEXPLORER_VM_OUT");
  const std::string path = std::string(dir != nullptr ? dir : "/tmp") + "/socketcan_record.log";
  std::ofstream out(path, std::ios::trunc);
  ASSERT_TRUE(out) << path;
  hexplorer::can::CandumpWriter writer(out);
  hexplorer::can::RecordOptions options;
  options.duration = 5s;
  options.max_frames = sent.size();
  const auto result = hexplorer::can::record_candump(*recorder, writer, options);
  out.close();
  const double t1 = now_seconds(CLOCK_REALTIME);
  ASSERT_TRUE(result.ok()) << result.error;
  EXPECT_EQ(result.frames, sent.size());
  EXPECT_EQ(result.bus_errors, 1u);
  EXPECT_EQ(result.last_bus_error, "bus-off (the controller stopped transmitting)");

  const auto log = hexplorer::can::read_candump_file(path);
  ASSERT_TRUE(log.ok()) << log.error;
  ASSERT_EQ(log.records.size(), sent.size());
  double previous = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(log.records[i].frame, sent[i]) << "line " << i + 1;
    EXPECT_EQ(log.records[i].interface, "vcan0");
    const double t = hexplorer::can::timestamp(log.records[i]);
    EXPECT_GE(t, previous);
    EXPECT_GE(t, t0 - 1e-3);  // the log's stamps are when the kernel received the frames
    EXPECT_LE(t, t1 + 1e-3);
    previous = t;
  }
  // the decoded gait broadcast survives the trip through the kernel and the log
  hexplorer::can::GaitPhase phase;
  ASSERT_EQ(hexplorer::can::decode(log.records[1].frame, phase), hexplorer::can::Status::kOk);
  EXPECT_NEAR(phase.phi, 12.345, 1e-6);  // Q20: 2^-20 cycle ≈ 9.5e-7

  // an idle bus ends a recording with idle_timeout, having written nothing
  std::ostringstream none;
  hexplorer::can::CandumpWriter idle_writer(none);
  options.idle_timeout = 100ms;
  const double s = now_seconds(CLOCK_MONOTONIC);
  const auto idle = hexplorer::can::record_candump(*recorder, idle_writer, options);
  const double waited = now_seconds(CLOCK_MONOTONIC) - s;
  EXPECT_TRUE(idle.ok()) << idle.error;
  EXPECT_EQ(idle.frames, 0u);
  EXPECT_TRUE(none.str().empty());
  EXPECT_GE(waited, 0.1);
  EXPECT_LT(waited, 0.1 + 0.25);  // same slack as ReceiveTimeouts

  // another thread ends a long recording through `stop` (the robot's --record)
  std::atomic<bool> stop{false};
  options = hexplorer::can::RecordOptions{};
  options.duration = 30s;
  options.stop = &stop;
  const double s2 = now_seconds(CLOCK_MONOTONIC);
  std::thread stopper([&] {
    std::this_thread::sleep_for(100ms);
    stop = true;
  });
  const auto stopped = hexplorer::can::record_candump(*recorder, idle_writer, options);
  stopper.join();
  const double took = now_seconds(CLOCK_MONOTONIC) - s2;
  EXPECT_TRUE(stopped.ok()) << stopped.error;
  EXPECT_GE(took, 0.1);
  EXPECT_LT(took, 0.1 + 0.05 + 0.25);  // the 50 ms polling slice, and the same slack
}

}  // namespace
