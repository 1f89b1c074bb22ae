// control::Transport over SocketCAN (include/hexplorer/can/socketcan_transport.hpp), on a
// real kernel bus: the brain's transport on one socket, the six legs' on another, both on
// vcan0 in the VM of tests/can/vm/run-in-vm.sh (ctest SocketCanTransportInVm).
//
//  - every message kind crosses the bus and comes back as the message it was, within the
//    signal's resolution (docs/can-protocol.md, "Scalings");
//  - ticks and φ come back unwrapped; a broadcast missing a part, and corrupted frames,
//    are dropped and counted;
//  - the robot on the plant (body on a stand) homes, stands and walks with the brain and
//    the six leg nodes exchanging only real frames, and a candump log of the session
//    decodes frame by frame;
//  - a dead hip encoder parks its leg and the robot walks on five legs over real frames.
//
// SocketCanTransportUnwrap runs anywhere (ctest SocketCanHost-like entry).
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/protocol.hpp"
#include "hexplorer/can/socketcan_transport.hpp"
#include "every_message_kind.hpp"
#include "node_fixture.hpp"

namespace hexplorer {
namespace {

using namespace control;
using can::SocketCanTransport;
using namespace std::chrono_literals;

TEST(SocketCanTransportUnwrap, EightBitTicksComeBackNextToTheReference) {
  EXPECT_EQ(can::unwrap_tick8(0, 0), 0u);
  EXPECT_EQ(can::unwrap_tick8(44, 300), 300u);       // 300 = 0x12C
  EXPECT_EQ(can::unwrap_tick8(45, 300), 301u);       // the next one
  EXPECT_EQ(can::unwrap_tick8(0, 255), 256u);        // across the wrap, forward
  EXPECT_EQ(can::unwrap_tick8(255, 256), 255u);      // and back (a late reply)
  EXPECT_EQ(can::unwrap_tick8(200, 10), 200u);       // no negative ticks: nearest non-negative
  EXPECT_EQ(can::unwrap_tick8(0x34, 0x10000012u), 0x10000034u);
}

std::unique_ptr<SocketCanTransport> open_transport(can::EndpointMask local) {
  auto r = SocketCanTransport::open("vcan0", local);
  if (!r.ok()) ADD_FAILURE() << r.error << " (run this test through tests/can/vm/run-in-vm.sh)";
  return std::move(r.transport);
}

/// Sends `body` from `from` to `to` on `tx` and takes the message of that kind at `at` on
/// `rx` (the frames are in the receiver's socket when send returns on vcan; 1 s bound).
template <typename T>
bool cross(SocketCanTransport& tx, SocketCanTransport& rx, Endpoint from, Endpoint to, const T& body, Endpoint at,
           T& out, Endpoint* source = nullptr) {
  if (!send_message(tx, from, to, body)) return false;
  for (int k = 0; k < 100; ++k) {
    if (receive_message(rx, at, out, source)) return true;
    rx.pump(10ms);
  }
  return false;
}

TEST(SocketCanTransport, EveryMessageCrossesTheBus) {
  auto brain = open_transport(can::kBrainOnly);
  auto legs = open_transport(can::kAllLegsLocal);
  ASSERT_TRUE(brain && legs);

  // brain → legs: the broadcast reaches each of the six legs
  GaitBroadcastMsg g{0.031, -0.012, 0.15, 0.004, 0.6, 0.65, 2.375, 0.1, -1, 300};
  ASSERT_TRUE(send_message(*brain, kBrainEndpoint, kAllLegs, g));
  for (int leg = 1; leg <= 6; ++leg) {
    GaitBroadcastMsg b{};
    ASSERT_TRUE(receive_message(*legs, leg_endpoint(leg), b)) << "leg " << leg;
    EXPECT_NEAR(b.vx, g.vx, 0.5e-5);
    EXPECT_NEAR(b.vz, g.vz, 0.5e-5);
    EXPECT_NEAR(b.wy, g.wy, 0.5e-4);
    EXPECT_NEAR(b.heave, g.heave, 0.5e-5);
    EXPECT_NEAR(b.alpha, g.alpha, 0.5e-4);
    EXPECT_NEAR(b.beta, g.beta, 1e-5);
    EXPECT_NEAR(b.phi, g.phi, 1e-6);  // Q20
    EXPECT_NEAR(b.dt, g.dt, 0.5e-4);
    EXPECT_EQ(b.direction, -1);
    // 8 bits on the wire, unwrapped next to the last broadcast this side received (none
    // yet: 0), so a leg that joins at tick 300 counts from 44; it answers with the low 8
    // bits and the brain side restores its own 300 (below).  The leg gait does not use
    // the tick's value; a leg that hears the brain from tick 0 on counts as the brain does.
    EXPECT_EQ(b.tick, 300u % 256);
  }

  // legs → brain: an estimate for that broadcast comes back with the brain's 32-bit tick
  PhaseEstimateMsg e{2.3812, 300, 4, true}, e2{};
  Endpoint src = 0;
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(4), kBrainEndpoint, e, kBrainEndpoint, e2, &src));
  EXPECT_EQ(src, 4);
  EXPECT_EQ(e2.tick, 300u);
  EXPECT_EQ(e2.leg, 4);
  EXPECT_TRUE(e2.support);
  EXPECT_NEAR(e2.phi_estimate, e.phi_estimate, 1e-6);

  // send update to leg 3 only
  SendUpdateMsg su{1234, 0x3B}, su2{};  // leg 3 may not lift
  ASSERT_TRUE(send_message(*brain, kBrainEndpoint, leg_endpoint(3), su));
  legs->pump(100ms);
  for (int leg = 1; leg <= 6; ++leg) {
    const bool got = receive_message(*legs, leg_endpoint(leg), su2);
    EXPECT_EQ(got, leg == 3) << "leg " << leg;
    if (got) {
      EXPECT_EQ(su2.tick % 256, 1234u % 256);
      EXPECT_EQ(su2.lift_permit, 0x3B);
    }
  }

  // a leg's heartbeat carries its mode: the next state reply shows it
  HeartbeatMsg hb{77, 2, static_cast<std::uint8_t>(LegMode::kReady), FaultReason::kNone}, hb2{};
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(2), kBrainEndpoint, hb, kBrainEndpoint, hb2));
  EXPECT_EQ(hb2.source, 2);
  EXPECT_EQ(hb2.counter, 77u);
  EXPECT_EQ(hb2.mode, static_cast<std::uint8_t>(LegMode::kReady));
  LegStateMsg ls{0.051, 0.047, -0.21, 0.12, -0.235, 0.013, 0.4375, 1234, 2, LegMode::kReady, true,
                 kSwitchContact | kSwitchL1Under, FaultReason::kNone};
  LegStateMsg ls2{};
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(2), kBrainEndpoint, ls, kBrainEndpoint, ls2));
  EXPECT_NEAR(ls2.L1, ls.L1, 1e-6);  // 2 µm steps
  EXPECT_NEAR(ls2.L2, ls.L2, 1e-6);
  EXPECT_NEAR(ls2.theta3, ls.theta3, 0.5e-4);
  EXPECT_NEAR(ls2.x, ls.x, 0.5e-5);
  EXPECT_NEAR(ls2.y, ls.y, 0.5e-5);
  EXPECT_NEAR(ls2.z, ls.z, 0.5e-5);
  EXPECT_NEAR(ls2.phi_L, ls.phi_L, 1e-5);
  EXPECT_EQ(ls2.tick, 1234u);  // unwrapped next to the brain's last SEND_UPDATE
  EXPECT_EQ(ls2.leg, 2);
  EXPECT_EQ(ls2.mode, LegMode::kReady);
  EXPECT_TRUE(ls2.support);
  EXPECT_EQ(ls2.switches, kSwitchContact | kSwitchL1Under);
  // before homing the joints are not available: NaN crosses as the n/a code
  LegStateMsg unhomed = ls;
  unhomed.L1 = unhomed.L2 = unhomed.theta3 = std::nan("");
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(2), kBrainEndpoint, unhomed, kBrainEndpoint, ls2));
  EXPECT_TRUE(std::isnan(ls2.L1) && std::isnan(ls2.L2) && std::isnan(ls2.theta3));

  HomeCommandMsg hc{5}, hc2{};
  ASSERT_TRUE(cross(*brain, *legs, kBrainEndpoint, leg_endpoint(5), hc, leg_endpoint(5), hc2));
  EXPECT_EQ(hc2.leg, 5);
  EXPECT_FALSE(receive_message(*legs, leg_endpoint(4), hc2));

  HomeResultMsg hr{21.37, 1.0469, {-38000, 39012, 351}, 5, true, FaultReason::kNone, kNoJoint}, hr2{};
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(5), kBrainEndpoint, hr, kBrainEndpoint, hr2));
  EXPECT_NEAR(hr2.duration, hr.duration, 0.005);
  EXPECT_NEAR(hr2.hip_span, hr.hip_span, 0.5e-4);
  EXPECT_EQ(hr2.counts_at_home[0], -38000);
  EXPECT_EQ(hr2.counts_at_home[1], 39012);
  EXPECT_EQ(hr2.counts_at_home[2], 351);
  EXPECT_TRUE(hr2.ok);
  EXPECT_EQ(hr2.joint, kNoJoint);

  EStopMsg es{6, true, true}, es2{};
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(6), kBrainEndpoint, es, kBrainEndpoint, es2));
  EXPECT_EQ(es2.leg, 6);
  EXPECT_TRUE(es2.line && es2.latched);

  FaultMsg fm{70.125, 412.5, 5, FaultReason::kEncoder, 2, LegMode::kWalking}, fm2{};
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(5), kBrainEndpoint, fm, kBrainEndpoint, fm2));
  EXPECT_NEAR(fm2.time, 70.125 - 65.536, 0.0005);  // modulo 65.536 s, 1 ms steps
  EXPECT_EQ(fm2.value, 412.5);                      // float32 holds it exactly
  EXPECT_EQ(fm2.reason, FaultReason::kEncoder);
  EXPECT_EQ(fm2.joint, 2);
  EXPECT_EQ(fm2.mode, LegMode::kWalking);
  FaultMsg fk{1.5, 0.0, 2, FaultReason::kKinematics, kNoJoint, LegMode::kWalking, FaultDetail::kIkJointLimit}, fk2{};
  ASSERT_TRUE(cross(*legs, *brain, leg_endpoint(2), kBrainEndpoint, fk, kBrainEndpoint, fk2));
  EXPECT_EQ(fk2.reason, FaultReason::kKinematics);
  EXPECT_EQ(fk2.detail, FaultDetail::kIkJointLimit);  // the FAULT frame carries the detail

  ModeChangeMsg mc{ModeRequest::kHalt, 5, FaultReason::kEncoder, 301};
  ASSERT_TRUE(send_message(*brain, kBrainEndpoint, kAllLegs, mc));
  for (int leg = 1; leg <= 6; ++leg) {
    ModeChangeMsg m2{};
    ASSERT_TRUE(receive_message(*legs, leg_endpoint(leg), m2));
    EXPECT_EQ(m2.request, ModeRequest::kHalt);
    EXPECT_EQ(m2.leg, 5);
    EXPECT_EQ(m2.reason, FaultReason::kEncoder);
    // unwrapped next to the last broadcast the legs had: they count this brain's ticks from
    // 44 (above), so its next tick, 301, is their 45
    EXPECT_EQ(m2.tick, 45u);
  }
  HeartbeatMsg bh{65537, kBrainEndpoint, 4, FaultReason::kNone};
  ASSERT_TRUE(send_message(*brain, kBrainEndpoint, kAllLegs, bh));
  HeartbeatMsg bh2{};
  ASSERT_TRUE(receive_message(*legs, leg_endpoint(1), bh2, &src));
  EXPECT_EQ(src, kBrainEndpoint);
  EXPECT_EQ(bh2.counter, 1u);  // 16 bits on the wire
  EXPECT_EQ(bh2.mode, 4);

  // an envelope whose kind is no message kind is refused, not sent
  Message bogus = pack(kBrainEndpoint, kAllLegs, bh);
  bogus.kind = static_cast<MessageKind>(200);
  const auto failures_before = brain->statistics().encode_failures;
  EXPECT_FALSE(brain->send(bogus));
  EXPECT_EQ(brain->statistics().encode_failures, failures_before + 1);

  // nothing was dropped or misread on the way
  EXPECT_EQ(brain->statistics().decode_failures + legs->statistics().decode_failures, 0u);
  EXPECT_EQ(brain->statistics().incomplete + legs->statistics().incomplete, 0u);
  EXPECT_EQ(brain->statistics().send_failures + legs->statistics().send_failures, 0u);
  // the legs' own frames never came back to the legs' socket (kernel filters)
  Message any;
  for (int k = 0; k < kNumMessageKinds; ++k)
    EXPECT_FALSE(legs->receive(kBrainEndpoint, static_cast<MessageKind>(k), any));
}

// send, receive and pump allocate nothing (the heap counter of tests/support): every kind
// of message both ways, received by every local endpoint, each kind asserted by name.
TEST(SocketCanTransport, EveryMessageKindSentAndReceivedOverTheBusAllocatesNothing) {
  auto brain = open_transport(can::kBrainOnly);
  auto legs = open_transport(can::kAllLegsLocal);
  ASSERT_TRUE(brain && legs);
  Message m;
  int got_by_legs = 0, got_by_brain = 0;
  std::array<int, kNumMessageKinds> kinds{};
  {  // the counter counts in this binary
    test::g_allocations = 0;
    auto probe = std::make_unique<int>(1);
    EXPECT_EQ(test::g_allocations.load(), 1);
  }
  test::g_allocations = 0;
  test::g_counting = true;
  for (std::uint32_t round = 0; round < 20; ++round) {
    test::send_brain_kinds(*brain, round, 2);
    for (int leg = 1; leg <= 6; ++leg)
      for (int k = 0; k < kNumMessageKinds; ++k)
        while (legs->receive(leg_endpoint(leg), static_cast<MessageKind>(k), m)) {
          ++got_by_legs;
          ++kinds[static_cast<std::size_t>(m.kind)];
        }
    const auto leg = static_cast<std::uint8_t>(1 + round % 6);
    test::send_leg_kinds(*legs, round, leg);
    for (int k = 0; k < kNumMessageKinds; ++k)
      while (brain->receive(kBrainEndpoint, static_cast<MessageKind>(k), m)) {
        ++got_by_brain;
        ++kinds[static_cast<std::size_t>(m.kind)];
      }
  }
  test::g_counting = false;
  for (int k = 0; k < kNumMessageKinds; ++k)
    EXPECT_GT(kinds[static_cast<std::size_t>(k)], 0) << to_string(static_cast<MessageKind>(k));
  EXPECT_EQ(test::g_allocations.load(), 0);
  EXPECT_EQ(got_by_legs, 20 * (6 * 4 + 1));  // broadcast, update, mode, heartbeat to six; home to one
  EXPECT_EQ(got_by_brain, 20 * 6);
}

TEST(SocketCanTransport, BroadcastTicksAndPhaseUnwrapOnTheLegSide) {
  auto brain = open_transport(can::kBrainOnly);
  auto legs = open_transport(can::kAllLegsLocal);
  ASSERT_TRUE(brain && legs);
  // ticks 250..262 cross the 8-bit wrap; φ crosses the Q20 wrap at 2048 cycles
  for (std::uint32_t tick = 250; tick <= 262; ++tick) {
    GaitBroadcastMsg g{};
    g.beta = 0.6;
    g.dt = 0.1;
    g.direction = 1;
    g.tick = tick;
    g.phi = 2047.9 + 0.02 * (tick - 250);
    ASSERT_TRUE(send_message(*brain, kBrainEndpoint, kAllLegs, g));
    GaitBroadcastMsg b{};
    ASSERT_TRUE(receive_message(*legs, leg_endpoint(1), b));
    EXPECT_EQ(b.tick, tick);
    EXPECT_NEAR(b.phi, g.phi, 1e-6) << "tick " << tick;
  }
  // a mode change's tick (the next broadcast's) unwraps next to the last broadcast, 262
  ModeChangeMsg pause{ModeRequest::kPause, 5, FaultReason::kNone, 263};
  ASSERT_TRUE(send_message(*brain, kBrainEndpoint, kAllLegs, pause));
  ModeChangeMsg back{};
  ASSERT_TRUE(receive_message(*legs, leg_endpoint(1), back));
  EXPECT_EQ(back.tick, 263u);
}

TEST(SocketCanTransport, LostPartsAndCorruptFramesAreDroppedAndCounted) {
  auto legs = open_transport(can::kAllLegsLocal);
  ASSERT_TRUE(legs);
  auto raw = can::SocketCanBus::open("vcan0");
  ASSERT_TRUE(raw.ok()) << raw.error;
  can::Frame f;
  // tick 5: GAIT_INPUT and GAIT_PHASE only (GAIT_AUX lost) …
  ASSERT_TRUE(can::ok(can::encode(can::GaitInput{5, 0.01, 0, 0}, f)));
  ASSERT_EQ(raw.bus->send(f), can::SendStatus::kOk);
  ASSERT_TRUE(can::ok(can::encode(can::GaitPhase{5, 1.0, 0.6, false}, f)));
  ASSERT_EQ(raw.bus->send(f), can::SendStatus::kOk);
  // … a corrupted GAIT_PHASE (wrong length) and an identifier of no message …
  can::Frame bad = f;
  bad.dlc = 5;
  ASSERT_EQ(raw.bus->send(bad), can::SendStatus::kOk);
  can::Frame unknown;
  unknown.id = 0x050;  // brain-looking id no message uses… filtered out in the kernel
  ASSERT_EQ(raw.bus->send(unknown), can::SendStatus::kOk);
  // … then tick 6 whole
  ASSERT_TRUE(can::ok(can::encode(can::GaitInput{6, 0.02, 0, 0}, f)));
  ASSERT_EQ(raw.bus->send(f), can::SendStatus::kOk);
  ASSERT_TRUE(can::ok(can::encode(can::GaitPhase{6, 1.1, 0.6, false}, f)));
  ASSERT_EQ(raw.bus->send(f), can::SendStatus::kOk);
  ASSERT_TRUE(can::ok(can::encode(can::GaitAux{6, 0.0, 0.0, 0.1}, f)));
  ASSERT_EQ(raw.bus->send(f), can::SendStatus::kOk);
  legs->pump(100ms);
  GaitBroadcastMsg b{};
  ASSERT_TRUE(receive_message(*legs, leg_endpoint(2), b));
  EXPECT_EQ(b.tick, 6u);
  EXPECT_NEAR(b.vx, 0.02, 1e-5);
  EXPECT_FALSE(receive_message(*legs, leg_endpoint(2), b));  // tick 5 never completed
  EXPECT_EQ(legs->statistics().incomplete, 1u);
  EXPECT_EQ(legs->statistics().decode_failures, 1u);
  EXPECT_EQ(legs->statistics().last_decode_status, can::Status::kBadLength);
  EXPECT_EQ(legs->statistics().frames_received, 6u);  // 0x050 never reached the socket
}

// ------------------------------------------------------------------ the robot over CAN

/// The node-test rig (tests/control/node_fixture.hpp) with the brain and the legs on two
/// SocketCAN transports instead of the in-process one: the robot runtime with the brain on
/// one socket and the legs on the other; lock-step at 100 Hz, one thread.
struct CanRig {
  static constexpr hal::Duration kPeriod = RobotRuntime::kPeriod;
  RobotModel robot;
  gait::GaitModels gait;
  std::unique_ptr<plant::Plant> plant;
  std::unique_ptr<SocketCanTransport> brain_tx, legs_tx;
  RobotRuntime runtime;  ///< after the plant and the transports: destroyed before them
  const std::array<LegNodeModel, 6>& leg_models = runtime.leg_models();
  std::array<LegNode*, 6> legs{};
  BrainNodeState& brain = runtime.brain();
  gait::BodyInputs input{};
  hal::Time t{};
  LegFaultPolicy on_leg_fault = LegFaultPolicy::kHalt;  ///< the brain's, set before init

  bool init(std::string* why) {
    brain_tx = open_transport(can::kBrainOnly);
    legs_tx = open_transport(can::kAllLegsLocal);
    if (!brain_tx || !legs_tx) return false;
    robot = test::shipped_robot();
    robot.u_max = 0.025;  // as the in-process rig (node_fixture.hpp explains)
    if (!gait::make_gait_models(robot, gait::GaitConfig{}, gait, why)) return false;
    plant::PlantConfig pc;
    pc.seed = 1;
    plant = plant::Plant::create(robot, pc, why);
    if (!plant) return false;
    plant->set_on_stand();
    RobotRuntimeConfig rc;
    rc.transport = legs_tx.get();
    rc.brain_transport = brain_tx.get();
    rc.brain.on_leg_fault = on_leg_fault;
    rc.hardware = [this](LegSlot slot) { return std::make_unique<plant::PlantLegHardware>(*plant, slot); };
    rc.feedforward = [this](LegSlot slot) { return test::plant_feedforward(*plant, slot); };
    if (!runtime.init(robot, gait, rc, why)) return false;
    for (LegSlot s : kLegSlots) legs[s.index()] = &runtime.leg(s.number());
    return true;
  }
  std::array<bool, 6> board_alive{true, true, true, true, true, true};  ///< by slot; false: that board is dead (silent)
  void step() {
    t += kPeriod;
    for (LegSlot s : kLegSlots) runtime.set_leg_enabled(s.number(), board_alive[s.index()]);
    runtime.step(t, input);
  }
  template <typename Pred>
  bool run_until(Pred pred, double seconds, const std::function<void()>& each = {}) {
    const int n = static_cast<int>(std::lround(seconds / 0.01));
    for (int k = 0; k < n; ++k) {
      if (pred()) return true;
      step();
      if (each) each();
    }
    return pred();
  }
};

TEST(SocketCanTransport, TheRobotHomesStandsAndWalksOverRealFrames) {
  // the same robot in one process, for reference
  test::Rig ref;
  std::string why;
  ASSERT_TRUE(ref.init(plant::PlantConfig{1}, {}, &why)) << why;
  ASSERT_TRUE(test::bring_up_walking(ref, 0.01));
  const double ref_walking_at = ref.now(), ref_phi0 = ref.brain.gait.phi;
  ref.run_until([&] { return ref.brain.mode != BrainMode::kWalking; }, 4.0);
  ASSERT_EQ(ref.brain.mode, BrainMode::kWalking);
  const double ref_dphi = ref.brain.gait.phi - ref_phi0;

  CanRig rig;
  ASSERT_TRUE(rig.init(&why)) << why;
  // a third socket records the session as candump (test code: drained every tick)
  can::SocketCanOptions ro;
  ro.receive_buffer_bytes = 1 << 20;
  auto rec = can::SocketCanBus::open("vcan0", ro);
  ASSERT_TRUE(rec.ok()) << rec.error;
  const char* dir = std::getenv("HEXPLORER_VM_OUT");
  const std::string path = std::string(dir != nullptr ? dir : "/tmp") + "/robot_over_can.log";
  std::ofstream log(path, std::ios::trunc);
  can::CandumpWriter writer(log);
  can::Received r;
  std::size_t recorded = 0, bus_errors = 0;
  auto drain = [&] {
    for (;;) {
      const auto s = rec.bus->receive(r, 0ns);
      if (s == can::ReceiveStatus::kFrame) recorded += writer.write(can::to_log_record(r, "vcan0")) ? 1 : 0;
      else if (s == can::ReceiveStatus::kBusError) ++bus_errors;
      else break;
    }
  };

  const auto wall0 = std::chrono::steady_clock::now();
  rig.input = gait::BodyInputs{0.01, 0.0, 0.0, 0.0};
  brain_node_request_home(rig.brain);
  brain_node_request_walk(rig.brain);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode == BrainMode::kWalking || rig.brain.mode == BrainMode::kHalted; },
                            300.0, drain));
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking)
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason);
  const double walking_at = hal::to_seconds(rig.t), phi0 = rig.brain.gait.phi;
  for (LegSlot s : kLegSlots) {
    EXPECT_TRUE(rig.brain.home_results[s.index()].ok) << "leg " << s.number().value();
    EXPECT_GT(rig.brain.home_results[s.index()].duration, 1.0) << "leg " << s.number().value();
  }
  const std::size_t frames_at_walk = recorded;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 4.0, drain);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking)
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason);
  const double dphi = rig.brain.gait.phi - phi0;
  log.close();
  std::printf("over CAN: walking after %.2f s simulated (in-process %.2f s); dphi %.4f in 4 s (in-process %.4f);"
              " %.1f s wall for %.0f s simulated\n",
              walking_at, ref_walking_at, dphi, ref_dphi, wall, walking_at + 4.0);
  // The frames quantize what the nodes exchange (φ to 2^-20, inputs to 1e-5 m/s, α to 1e-4)
  // and the brain learns a leg's mode from its 10 Hz heartbeat, so the bring-up may lag
  // the in-process one by a few gait rounds; the walk itself must match: every round
  // answered, φ advancing as in one process (to 2 %: quantization only).
  EXPECT_EQ(rig.brain.estimates_missed, 0u);
  EXPECT_GT(rig.brain.rounds, 35u);
  EXPECT_NEAR(dphi, ref_dphi, 0.02 * ref_dphi);
  EXPECT_NEAR(walking_at, ref_walking_at, 2.0);
  for (const auto& l : rig.legs) EXPECT_EQ(l->state().mode, LegMode::kWalking);
  const auto& bs = rig.brain_tx->statistics();
  const auto& ls = rig.legs_tx->statistics();
  EXPECT_EQ(bs.decode_failures + ls.decode_failures + bs.incomplete + ls.incomplete, 0u);
  EXPECT_EQ(bs.send_failures + ls.send_failures + bs.overflowed + ls.overflowed, 0u);
  EXPECT_EQ(bus_errors, 0u);

  // the capture decodes, frame by frame, and holds what the walk needs
  const auto capture = can::read_candump_file(path);
  ASSERT_TRUE(capture.ok()) << capture.error;
  ASSERT_EQ(capture.records.size(), recorded);
  EXPECT_EQ(recorded, bs.frames_sent + ls.frames_sent);  // the recorder saw every frame
  std::map<std::string, int> per_message;
  double bits_walking = 0;
  for (std::size_t i = 0; i < capture.records.size(); ++i) {
    const can::Frame& f = capture.records[i].frame;
    const can::MessageSpec* m = nullptr;
    std::uint8_t node = 0;
    double v[can::kMaxSignals];
    ASSERT_EQ(can::decode_values(f, m, node, v), can::Status::kOk) << "line " << i + 1;
    ++per_message[m->name];
    if (i >= frames_at_walk) bits_walking += can::frame_bits_worst(f.dlc);
  }
  for (const char* must : {"GAIT_INPUT", "GAIT_PHASE", "GAIT_AUX", "PHASE_EST", "HOME_CMD", "HOME_RESULT",
                           "HOME_COUNTS", "LEG_JOINTS", "LEG_FOOT", "SEND_UPDATE", "MODE_CHANGE", "HEARTBEAT"})
    EXPECT_GT(per_message[must], 0) << must;
  // 4 s of walking: 40 broadcasts × 3 frames, 40 × 6 estimates
  EXPECT_GE(per_message["PHASE_EST"], 6 * 39);
  std::printf("capture: %zu frames (%s); bus load while walking %.2f %% of 1 Mbit/s (worst-case stuffing)\n",
              recorded, path.c_str(), 100.0 * bits_walking / 4.0 / can::kBitrate);

  // §5.4 over the bus: leg 5's board dies mid-walk (no more frames).  The brain must halt
  // naming leg 5 within 100 ms (the bound for a dead board; brain_node.hpp: its 100 Hz state
  // requests go unanswered for silent_timeout = 60 ms, + two ticks), and every other leg
  // must brake on the halt it receives over CAN — no deadlock, no leg walking on.
  const hal::Time t_dead = rig.t;
  const LegNumber dead(5);
  rig.board_alive[dead.slot().index()] = false;
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode == BrainMode::kHalted; }, 1.0));
  const double halt_after = rig.brain.halt.time - hal::to_seconds(t_dead);
  EXPECT_EQ(rig.brain.halt.leg, 5);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kLegSilent);
  EXPECT_LE(halt_after, 0.100 + 1e-9);
  rig.run_until([] { return false; }, 0.05);  // two ticks: the halt frame reaches the boards
  for (LegNumber n : kLegNumbers) {
    if (n == dead) continue;
    EXPECT_EQ(rig.legs[n.slot().index()]->state().mode, LegMode::kHalted) << "leg " << n.value();
  }
  std::printf("leg 5 silent: the brain halted naming it %.0f ms after its board died\n", 1e3 * halt_after);
}

/// 1 % of the frames each side sends dropped, duplicated or with one payload bit flipped
/// (a third each), from a seeded xorshift: the same faults every run.
struct FaultInjector {
  std::uint64_t state;
  double p = 0.01;
  std::uint64_t next() {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  }
  static can::FrameFault hook(can::Frame& f, void* context) {
    auto& self = *static_cast<FaultInjector*>(context);
    const double u = static_cast<double>(self.next() >> 11) * 0x1.0p-53;
    if (u >= self.p) return can::FrameFault::kNone;
    const int kind = static_cast<int>(3.0 * u / self.p);
    if (kind == 0) return can::FrameFault::kDrop;
    if (kind == 1 || f.dlc == 0) return can::FrameFault::kDuplicate;
    const auto bit = static_cast<unsigned>(self.next() % (8u * f.dlc));
    f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    return can::FrameFault::kCorrupt;
  }
};

// The five-leg transition over real frames (docs/can-protocol.md, "The five-leg transition on
// the bus"): the brain's pause, steps and park are MODE_CHANGE frames, the legs' progress their
// STATE replies, and the walk on five the ordinary gait frames.  Crab-wise, so the hip moves
// in every stroke and its dead encoder is told within one.
TEST(SocketCanTransport, ADeadHipEncoderParksItsLegAndTheRobotWalksOnFiveOverRealFrames) {
  CanRig rig;
  rig.on_leg_fault = LegFaultPolicy::kWalkOn;
  std::string why;
  ASSERT_TRUE(rig.init(&why)) << why;
  rig.input = gait::BodyInputs{0.007, 0.007, 0.0, 0.0};
  brain_node_request_home(rig.brain);
  brain_node_request_walk(rig.brain);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode == BrainMode::kWalking || rig.brain.mode == BrainMode::kHalted; },
                            300.0));
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking) << describe_halt(rig.brain.halt);
  rig.run_until([] { return false; }, 5.0);
  const LegNumber g(5);
  rig.plant->inject_encoder_stuck(g.slot(), hal::Joint::kHip, true);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.five_legs || rig.brain.mode == BrainMode::kHalted; }, 60.0))
      << to_string(rig.brain.mode);
  ASSERT_TRUE(rig.brain.five_legs) << describe_halt(rig.brain.halt);
  EXPECT_EQ(rig.brain.parked_leg, 5);
  const double phi0 = rig.brain.gait.phi;
  ASSERT_FALSE(rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 10.0)) << describe_halt(rig.brain.halt);
  EXPECT_GT(rig.brain.gait.phi - phi0, 0.5) << "half a cycle of the five-leg gait in 10 s";
  for (LegNumber n : kLegNumbers) {
    const LegNodeState& st = rig.legs[n.slot().index()]->state();
    if (n == g) {
      EXPECT_EQ(st.mode, LegMode::kParked);
      continue;
    }
    EXPECT_EQ(st.mode, LegMode::kWalking) << "leg " << n.value();
    EXPECT_EQ(rig.legs[n.slot().index()]->active_model().gait.parked_leg, 5) << "leg " << n.value();
  }
  const auto& bs = rig.brain_tx->statistics();
  const auto& ls = rig.legs_tx->statistics();
  EXPECT_EQ(bs.decode_failures + ls.decode_failures + bs.incomplete + ls.incomplete, 0u);
}

// Faults and bad input: with 1 % of the frames dropped, duplicated or corrupted,
// the robot keeps walking or halts safely with a reason — never a hang (the brain ends in
// WALKING or HALTED, never stuck on the way), never a leg walking on stale commands (a
// walking leg has had a broadcast within its brain_timeout, every tick), and after a halt
// every leg brakes.  (A real bus's CRC would catch the flipped bits; this is the decoder's
// and the nodes' robustness beyond it.)
void walk_with_faulty_frames(double p, bool& halted_out) {
  CanRig rig;
  std::string why;
  ASSERT_TRUE(rig.init(&why)) << why;
  FaultInjector brain_faults{0x9E3779B97F4A7C15ull, p}, leg_faults{0xD1B54A32D192ED03ull, p};
  rig.brain_tx->set_frame_fault_hook(&FaultInjector::hook, &brain_faults);
  rig.legs_tx->set_frame_fault_hook(&FaultInjector::hook, &leg_faults);
  int stale = 0;
  auto check_no_stale_walk = [&] {
    for (std::size_t k = 0; k < 6; ++k) {
      const auto& st = rig.legs[k]->state();
      if (st.mode == LegMode::kWalking &&
          hal::to_seconds(rig.t - st.t_broadcast) > rig.leg_models[k].config.brain_timeout + 0.011)
        ++stale;
    }
  };
  rig.input = gait::BodyInputs{0.01, 0.0, 0.0, 0.0};
  brain_node_request_home(rig.brain);
  brain_node_request_walk(rig.brain);
  rig.run_until([&] { return rig.brain.mode == BrainMode::kWalking || rig.brain.mode == BrainMode::kHalted; }, 400.0,
                check_no_stale_walk);
  ASSERT_TRUE(rig.brain.mode == BrainMode::kWalking || rig.brain.mode == BrainMode::kHalted)
      << "stuck in " << to_string(rig.brain.mode);
  const double walking_at = hal::to_seconds(rig.t);
  if (rig.brain.mode == BrainMode::kWalking)
    rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 4.0, check_no_stale_walk);
  const bool halted = rig.brain.mode == BrainMode::kHalted;
  if (halted) {
    EXPECT_NE(rig.brain.halt.reason, FaultReason::kNone);  // a halt names its reason
    rig.run_until([] { return false; }, 0.5, check_no_stale_walk);
    for (LegSlot s : kLegSlots) {
      const LegMode m = rig.legs[s.index()]->state().mode;
      EXPECT_TRUE(m == LegMode::kHalted || m == LegMode::kFaulted) << "leg " << s.number().value() << " " << to_string(m);
      EXPECT_TRUE(rig.plant->brake_engaged(s)) << "leg " << s.number().value();
    }
  } else {
    for (const auto& l : rig.legs) EXPECT_EQ(l->state().mode, LegMode::kWalking);
  }
  EXPECT_EQ(stale, 0);
  const auto& b = rig.brain_tx->statistics();
  const auto& l = rig.legs_tx->statistics();
  // the faults did happen, on both sides, of every kind
  EXPECT_GT(b.injected_drops, 0u);
  EXPECT_GT(b.injected_duplicates, 0u);
  EXPECT_GT(b.injected_corruptions, 0u);
  EXPECT_GT(l.injected_drops, 0u);
  EXPECT_GT(l.injected_duplicates, 0u);
  EXPECT_GT(l.injected_corruptions, 0u);
  halted_out = halted;
  std::printf("%g %% faulty frames: brain %s at %.2f s%s%s (leg %d); injected brain %llu/%llu/%llu, legs %llu/%llu/%llu "
              "drop/dup/corrupt of %llu + %llu frames; dropped on receipt: %llu undecodable, %llu incomplete; "
              "%llu estimates missed over %llu rounds\n",
              100 * p, halted ? "halted" : "walking", hal::to_seconds(rig.t), halted ? ": " : "",
              halted ? to_string(rig.brain.halt.reason) : "", rig.brain.halt.leg,
              static_cast<unsigned long long>(b.injected_drops), static_cast<unsigned long long>(b.injected_duplicates),
              static_cast<unsigned long long>(b.injected_corruptions), static_cast<unsigned long long>(l.injected_drops),
              static_cast<unsigned long long>(l.injected_duplicates),
              static_cast<unsigned long long>(l.injected_corruptions), static_cast<unsigned long long>(b.frames_sent),
              static_cast<unsigned long long>(l.frames_sent),
              static_cast<unsigned long long>(b.decode_failures + l.decode_failures),
              static_cast<unsigned long long>(b.incomplete + l.incomplete),
              static_cast<unsigned long long>(rig.brain.estimates_missed),
              static_cast<unsigned long long>(rig.brain.rounds));
  (void)walking_at;
}

TEST(SocketCanTransport, OnePercentFaultyFramesWalkOnOrHaltSafely) {
  bool halted = false;
  walk_with_faulty_frames(0.01, halted);
}

// Ten times as many: the robot walks on or halts safely (walk_with_faulty_frames checks
// either way).  With the brain's 100 Hz state requests the seeded faults of this run let
// it walk through; the safe-halt branch is exercised below.
TEST(SocketCanTransport, TenPercentFaultyFramesWalkOnOrHaltSafely) {
  bool halted = false;
  walk_with_faulty_frames(0.10, halted);
}

// Thirty percent, so that the safe-halt branch is exercised too: with a third of the frames
// damaged a leg's state requests go unanswered for 60 ms within seconds — it must be a
// halt with a reason and all legs braked.
TEST(SocketCanTransport, ThirtyPercentFaultyFramesHaltSafelyWithAReason) {
  bool halted = false;
  walk_with_faulty_frames(0.30, halted);
  EXPECT_TRUE(halted);
}

TEST(SocketCanTransport, ErrorFramesReachTheTransportAsTheBusState) {
  auto brain = open_transport(can::kBrainOnly);
  ASSERT_TRUE(brain);
  EXPECT_EQ(brain->bus_state(), can::BusState::kUnknown);
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);  // vcan raises none itself: write one
  ASSERT_GE(fd, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex("vcan0"));
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  can_frame cf{};
  cf.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  cf.len = CAN_ERR_DLC;
  ASSERT_EQ(::write(fd, &cf, sizeof cf), static_cast<ssize_t>(sizeof cf));
  ::close(fd);
  brain->pump(1s);
  EXPECT_EQ(brain->bus_state(), can::BusState::kBusOff);
  EXPECT_EQ(brain->statistics().bus_errors, 1u);
  EXPECT_EQ(can::describe(brain->last_bus_error()), "bus-off (the controller stopped transmitting)");
}

}  // namespace
}  // namespace hexplorer
