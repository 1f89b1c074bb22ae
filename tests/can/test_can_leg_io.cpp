// The HAL backend over CAN (include/hexplorer/can/can_leg_io.hpp): leg nodes on a host drive
// dumb leg boards through IO_CMD / IO_COUNTS / IO_STATE.
//
//  CanLegIoLoopback.* (anywhere; an in-memory bus between the host and the board):
//   - counts, switches and commands cross intact; counts unwrap across the wire widths;
//   - the board brakes a leg within its 30 ms command watchdog when commands stop;
//   - the host's read fails, naming the leg, when the board falls silent;
//   - a lost IO_STATE keeps the previous sample (counted), never a half sample;
//   - the whole robot (brain, six leg nodes) homes, stands and walks over the remote I/O,
//     and a board that goes silent mid-walk halts it safely within 100 ms naming the leg;
//   - the real-time calls allocate nothing.
//  CanLegIoVcan.* (in the VM of tests/can/vm/run-in-vm.sh, vcan0): the robot again, host
//  and boards on two sockets of a real kernel bus.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "hexplorer/can/can_leg_io.hpp"
#include "node_fixture.hpp"

namespace hexplorer {
namespace {

using namespace std::chrono_literals;
using control::BrainMode;
using control::LegMode;

/// A leg board's drivers as a script: counts and switches set by the test; records the
/// commands it was given.
class ScriptedLeg final : public hal::LegHardware {
 public:
  const char* name() const noexcept override { return "scripted leg"; }
  hal::ReturnType read(hal::Time t, hal::Duration, hal::LegSensors& s, hal::Reason&) noexcept override {
    s = sensors;
    s.stamp = t;
    return hal::ReturnType::kOk;
  }
  hal::ReturnType write(hal::Time t, hal::Duration, const hal::LegCommands& c, hal::Reason&) noexcept override {
    last = c;
    last_time = t;
    ++writes;
    return hal::ReturnType::kOk;
  }
  hal::LegSensors sensors;
  hal::LegCommands last;
  hal::Time last_time{};
  int writes = 0;
};

struct LoopbackRig {
  can::LoopbackFramePorts bus;
  can::CanLegIoLink link{bus.a()};
  ScriptedLeg leg3;
  can::CanLegIoBoard board{bus.b(), {nullptr, nullptr, &leg3, nullptr, nullptr, nullptr}};
  can::CanLegHardware hw{link, LegNumber(3)};
  hal::Reason why;
  hal::Time t{};
};

TEST(CanLegIoLoopback, CountsSwitchesAndCommandsCrossIntact) {
  LoopbackRig r;
  r.leg3.sensors.counts = {-12345, 39000, -321};
  r.leg3.sensors.screw_under_travel = {true, false};
  r.leg3.sensors.hip_over_travel = true;
  r.leg3.sensors.estop_line = false;
  r.leg3.sensors.estop_latched = false;
  r.leg3.sensors.foot_contact = true;
  hal::Reason why;
  ASSERT_EQ(r.hw.on_activate(why), hal::CallbackReturn::kFailure) << "activated without a sample";
  EXPECT_NE(std::string(why.c_str()).find("leg 3 I/O: no sample"), std::string::npos) << why.c_str();
  r.t += 10ms;
  ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why)) << r.why.c_str();
  hal::LegSensors s;
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk) << r.why.c_str();
  EXPECT_EQ(s.counts, r.leg3.sensors.counts);
  EXPECT_EQ(s.screw_under_travel, r.leg3.sensors.screw_under_travel);
  EXPECT_FALSE(s.hip_under_travel);
  EXPECT_TRUE(s.hip_over_travel);
  EXPECT_FALSE(s.estop_line);
  EXPECT_FALSE(s.estop_latched);
  EXPECT_TRUE(s.foot_contact);
  EXPECT_EQ(r.hw.on_activate(why), hal::CallbackReturn::kOk);

  hal::LegCommands c;
  c.pwm = {0.5, -0.7321, 1.0};
  c.brake = false;
  c.estop_reset = true;
  ASSERT_EQ(r.hw.write(r.t, 10ms, c, r.why), hal::ReturnType::kOk);
  ASSERT_TRUE(r.board.receive(r.t, 10ms, r.why));
  for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(r.leg3.last.pwm[j], c.pwm[j], 2.5e-5);  // 5e-5 steps
  EXPECT_FALSE(r.leg3.last.brake);
  EXPECT_TRUE(r.leg3.last.estop_reset);
  EXPECT_EQ(r.leg3.last_time, r.t);  // applied on arrival
  // The board echoes the command it applied and that it is not braking.
  r.t += 10ms;
  ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
  EXPECT_EQ(r.link.applied_seq(LegNumber(3)), 1);
  EXPECT_FALSE(r.link.board_braking(LegNumber(3)));
  // Non-finite duties never reach the bus.
  c.pwm[1] = std::nan("");
  EXPECT_EQ(r.hw.write(r.t, 10ms, c, r.why), hal::ReturnType::kError);
}

TEST(CanLegIoLoopback, CountsUnwrapAcrossTheWireWidths) {
  LoopbackRig r;
  // Steps under half the wire's span per tick: 3·10^6 counts (24 bits: ±8.4·10^6), 20,000
  // hip counts (16 bits: ±32,768) — far beyond what the joints can do in 10 ms.
  std::int64_t l1 = 0, hip = 0;
  for (int k = 0; k < 200; ++k) {
    l1 += (k < 100 ? 3000000 : -3000000);
    hip += (k % 7 < 4 ? 20000 : -20000);
    r.leg3.sensors.counts = {static_cast<std::int32_t>(l1), -static_cast<std::int32_t>(l1 / 3),
                             static_cast<std::int32_t>(hip)};
    r.t += 10ms;
    ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
    hal::LegSensors s;
    ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
    ASSERT_EQ(s.counts, r.leg3.sensors.counts) << "tick " << k;
  }
}

TEST(CanLegIoLoopback, BoardBrakesWithinItsWatchdogWhenCommandsStop) {
  LoopbackRig r;
  hal::LegCommands c;
  c.pwm = {0.4, 0.4, 0.2};
  c.brake = false;
  for (int k = 0; k < 5; ++k) {
    r.t += 10ms;
    ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
    ASSERT_EQ(r.hw.write(r.t, 10ms, c, r.why), hal::ReturnType::kOk);
    ASSERT_TRUE(r.board.receive(r.t, 10ms, r.why));
    ASSERT_FALSE(r.leg3.last.brake);
  }
  const hal::Time last_command = r.t;
  // The host stops sending; the board samples on.  Within 30 ms + one tick it brakes.
  hal::Time braked_at{};
  for (int k = 0; k < 10 && braked_at == hal::Time{}; ++k) {
    r.t += 10ms;
    ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
    if (r.leg3.last.brake) braked_at = r.t;
  }
  ASSERT_NE(braked_at, hal::Time{}) << "never braked";
  EXPECT_GT(braked_at - last_command, 30ms);   // not before the watchdog's 30 ms
  EXPECT_LE(braked_at - last_command, 40ms);   // at the first tick after it
  for (double u : r.leg3.last.pwm) EXPECT_EQ(u, 0.0);
  hal::LegSensors s;
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
  EXPECT_TRUE(r.link.board_braking(LegNumber(3)));
  EXPECT_GT(r.board.statistics().watchdog_brakes, 0u);
}

TEST(CanLegIoLoopback, HostReadFailsNamingTheLegWhenTheBoardFallsSilent) {
  LoopbackRig r;
  r.t += 10ms;
  ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
  hal::LegSensors s;
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
  // 30 ms of silence is tolerated (two lost samples), the fourth tick is not.
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(r.hw.read(r.t + k * 10ms, 10ms, s, r.why), hal::ReturnType::kOk) << k;
  EXPECT_EQ(r.hw.read(r.t + 40ms, 10ms, s, r.why), hal::ReturnType::kError);
  EXPECT_STREQ(r.why.c_str(), "leg 3 I/O: no sensor frames for 40 ms");
}

TEST(CanLegIoLoopback, LostStateFrameExtrapolatesTheCountsNeverAHalfSample) {
  LoopbackRig r;
  hal::LegSensors s;
  r.leg3.sensors.counts = {60, 160, 2};
  r.t += 10ms;
  ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
  r.leg3.sensors.counts = {100, 200, 3};
  r.t += 10ms;
  ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
  // Drop the next IO_STATE: its IO_COUNTS alone must not become a sample.
  struct Drop {
    static bool state(can::Frame& f, void*) { return f.id != can::can_id(can::MessageId::kIoState, 3); }
  };
  r.bus.set_fault(&Drop::state, nullptr);
  r.leg3.sensors.counts = {150, 250, 4};
  r.t += 10ms;
  ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
  // Not the half-sample's {150, 250, 4}: the last two samples' motion carried on a tick.
  EXPECT_EQ(s.counts, (std::array<std::int32_t, 3>{140, 240, 4}));
  EXPECT_EQ(s.stamp, r.t - 10ms);  // and it says how old the sample it comes from is
  EXPECT_EQ(r.link.statistics().extrapolated, 1u);
  r.bus.set_fault(nullptr, nullptr);
  r.t += 10ms;
  ASSERT_TRUE(r.board.sample(r.t, 10ms, r.why));
  ASSERT_EQ(r.hw.read(r.t, 10ms, s, r.why), hal::ReturnType::kOk);
  EXPECT_EQ(s.counts, (std::array<std::int32_t, 3>{150, 250, 4}));
  EXPECT_EQ(r.link.statistics().incomplete, 1u);
}

/// The robot in one process with its six legs' I/O on boards behind a frame port pair.
struct RemoteIoRobot {
  // Declared before the rig: the rig's components brake through the link when destroyed.
  can::FramePort* host_port = nullptr;
  can::FramePort* board_port = nullptr;
  std::unique_ptr<can::CanLegIoLink> link;
  std::unique_ptr<can::CanLegIoBoard> board;
  std::array<std::unique_ptr<plant::PlantLegHardware>, 6> drivers{};
  test::Rig rig;
  bool board_alive = true;  ///< false: every board stops (power lost on the bus)
  hal::Reason why;

  bool init(can::FramePort& host, can::FramePort& boards, std::string* err) {
    host_port = &host;
    board_port = &boards;
    link = std::make_unique<can::CanLegIoLink>(host);
    rig.make_hardware = [this](plant::Plant& p, LegSlot slot) -> std::unique_ptr<hal::LegHardware> {
      if (slot == kLegSlots.front()) {  // the boards power up first: all six drivers, then a first sample
        std::array<hal::LegHardware*, 6> local{};
        for (LegSlot s : kLegSlots) {
          const std::size_t i = s.index();
          drivers[i] = std::make_unique<plant::PlantLegHardware>(p, s);
          hal::Reason r;
          drivers[i]->on_configure(r);
          drivers[i]->on_activate(r);
          local[i] = drivers[i].get();
        }
        board = std::make_unique<can::CanLegIoBoard>(*board_port, local);
        board->sample(rig.t, test::Rig::kPeriod, why);
        link->pump(rig.t);
      }
      return std::make_unique<can::CanLegHardware>(*link, slot.number());
    };
    rig.before_legs = [this](hal::Time t) {
      if (!board_alive) return;
      board->sample(t, test::Rig::kPeriod, why);
    };
    rig.after_legs = [this](hal::Time t) {
      if (board_alive) board->receive(t, test::Rig::kPeriod, why);
    };
    return rig.init(plant::PlantConfig{}, {}, err);
  }
};

/// Brings the robot up walking over the remote I/O, walks `seconds`, then cuts the boards.
void walk_then_cut_the_boards(RemoteIoRobot& r, double seconds) {
  std::string err;
  ASSERT_TRUE(r.init(*r.host_port, *r.board_port, &err)) << err;
  ASSERT_TRUE(test::bring_up_walking(r.rig, 0.01))
      << "halted: leg " << r.rig.brain.halt.leg << " " << to_string(r.rig.brain.halt.reason) << " ("
      << r.rig.brain.halt.value << ")";
  const double t0 = r.rig.now();
  const double phi0 = r.rig.brain.gait.phi;
  r.rig.run_until([&] { return r.rig.brain.mode != BrainMode::kWalking; }, seconds);
  ASSERT_EQ(r.rig.brain.mode, BrainMode::kWalking)
      << "halted after " << r.rig.now() - t0 << " s: leg " << r.rig.brain.halt.leg << " "
      << to_string(r.rig.brain.halt.reason);
  EXPECT_GT(r.rig.brain.gait.phi, phi0 + 0.05) << "the gait did not advance";
  EXPECT_EQ(r.link->statistics().incomplete, 0u);
  std::printf("walked %.1f s over remote I/O: phi %.3f -> %.3f; host %llu samples, board %llu commands\n",
              r.rig.now() - t0, phi0, r.rig.brain.gait.phi,
              static_cast<unsigned long long>(r.link->statistics().samples),
              static_cast<unsigned long long>(r.board->statistics().commands));
  // Every board goes silent: every leg's read fails after 30 ms, the legs fault, the brain
  // halts; meanwhile the boards (the plant's drivers) brake on their own watchdog.
  const double t_cut = r.rig.now();
  r.board_alive = false;
  double t_halt = -1;
  r.rig.run_until([&] {
    if (t_halt < 0 && r.rig.brain.mode == BrainMode::kHalted) t_halt = r.rig.now();
    return t_halt >= 0;
  }, 1.0);
  ASSERT_GE(t_halt, 0) << "no halt within 1 s of the boards going silent";
  EXPECT_LE(t_halt - t_cut, 0.100 + 1e-9) << "halt " << (t_halt - t_cut) * 1e3 << " ms after the cut";
  EXPECT_GE(r.rig.brain.halt.leg, 1);
  std::printf("boards cut: halted %.0f ms later, naming leg %d (%s)\n", (t_halt - t_cut) * 1e3,
              r.rig.brain.halt.leg, to_string(r.rig.brain.halt.reason));
  // The legs' own reasons: the I/O loss (a HAL error), or — for a leg whose last two samples
  // did not show the motion it was driving — an encoder fault just before (extrapolation
  // cannot predict a start).
  int hal_errors = 0;
  for (LegNumber leg : kLegNumbers) {
    std::printf("  leg %d: %s\n", leg.value(), to_string(r.rig.leg(leg).state().fault));
    if (r.rig.leg(leg).state().fault == control::FaultReason::kHardware) ++hal_errors;
  }
  EXPECT_GE(hal_errors, 4);
}

TEST(CanLegIoLoopback, RobotWalksOverRemoteIoAndHaltsWhenTheBoardsGoSilent) {
  can::LoopbackFramePorts bus;
  RemoteIoRobot r;
  r.host_port = &bus.a();
  r.board_port = &bus.b();
  walk_then_cut_the_boards(r, 5.0);
}

// 1 % of the frames lost, both ways (a deterministic generator): the robot walks on, or
// halts safely with a reason — and a board never drives a leg on a command older than its
// watchdog.
TEST(CanLegIoLoopback, OnePercentFrameLossWalksOnOrHaltsSafely) {
  can::LoopbackFramePorts bus;
  struct Loss {
    std::uint64_t state = 0x9E3779B97F4A7C15ULL;
    std::uint64_t dropped = 0, seen = 0;
    static bool hook(can::Frame&, void* ctx) {
      auto* l = static_cast<Loss*>(ctx);
      l->state = l->state * 6364136223846793005ULL + 1442695040888963407ULL;
      ++l->seen;
      if ((l->state >> 33) % 100 == 0) {
        ++l->dropped;
        return false;
      }
      return true;
    }
  } loss;
  RemoteIoRobot r;
  r.host_port = &bus.a();
  r.board_port = &bus.b();
  std::string err;
  ASSERT_TRUE(r.init(*r.host_port, *r.board_port, &err)) << err;
  ASSERT_TRUE(test::bring_up_walking(r.rig, 0.01));
  bus.set_fault(&Loss::hook, &loss);
  const double t0 = r.rig.now();
  r.rig.run_until([&] { return r.rig.brain.mode != BrainMode::kWalking; }, 20.0);
  const double walked = r.rig.now() - t0;
  std::printf("1 %% loss (%llu of %llu frames): %s after %.1f s; %llu reads extrapolated, %llu incomplete\n",
              static_cast<unsigned long long>(loss.dropped), static_cast<unsigned long long>(loss.seen),
              r.rig.brain.mode == BrainMode::kWalking ? "still walking" : "halted", walked,
              static_cast<unsigned long long>(r.link->statistics().extrapolated),
              static_cast<unsigned long long>(r.link->statistics().incomplete));
  EXPECT_GT(loss.dropped, 0u);
  if (r.rig.brain.mode != BrainMode::kWalking) {
    EXPECT_EQ(r.rig.brain.mode, BrainMode::kHalted);
    EXPECT_NE(r.rig.brain.halt.reason, control::FaultReason::kNone);
    std::printf("halt: leg %d %s\n", r.rig.brain.halt.leg, to_string(r.rig.brain.halt.reason));
  }
}

TEST(CanLegIoLoopback, RealTimeCallsAllocateNothing) {
  LoopbackRig r;
  hal::LegCommands c;
  c.brake = false;
  c.pwm = {0.1, 0.2, 0.3};
  hal::LegSensors s;
  // warm up (first sample, first command)
  r.t += 10ms;
  r.board.sample(r.t, 10ms, r.why);
  r.hw.read(r.t, 10ms, s, r.why);
  test::g_allocations = 0;
  test::g_counting = true;
  for (int k = 0; k < 100; ++k) {
    r.t += 10ms;
    r.board.sample(r.t, 10ms, r.why);
    r.hw.read(r.t, 10ms, s, r.why);
    r.hw.write(r.t, 10ms, c, r.why);
    r.board.receive(r.t, 10ms, r.why);
  }
  test::g_counting = false;
  EXPECT_EQ(test::g_allocations.load(), 0);
}

// ------------------------------------------------------------------ on a real kernel bus

TEST(CanLegIoVcan, RobotWalksOverRemoteIoOnVcan) {
  can::SocketCanOptions host_opt, board_opt;
  host_opt.filters = {{0x0D0, 0x7F0}, {0x0E0, 0x7F0}};  // IO_COUNTS, IO_STATE
  board_opt.filters = {{0x0C0, 0x7F0}};                  // IO_CMD
  auto host = can::SocketCanBus::open("vcan0", host_opt);
  auto boards = can::SocketCanBus::open("vcan0", board_opt);
  ASSERT_TRUE(host.ok()) << host.error << " (run this test through tests/can/vm/run-in-vm.sh)";
  ASSERT_TRUE(boards.ok()) << boards.error;
  can::SocketCanFramePort hp(*host.bus), bp(*boards.bus);
  RemoteIoRobot r;
  r.host_port = &hp;
  r.board_port = &bp;
  walk_then_cut_the_boards(r, 5.0);
  EXPECT_EQ(hp.bus_errors(), 0u);
}

}  // namespace
}  // namespace hexplorer
