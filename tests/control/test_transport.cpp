// Messages and the in-process transport: packing, per-(destination, kind) FIFO queues,
// broadcast, overflow, the drop filter; and brain ↔ leg round trips through it on the
// plant, with lost messages (a lost broadcast or estimate is tolerated; a leg silent for
// two gait rounds halts the robot).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using test::Rig;

TEST(Transport, PackUnpackRoundTripAndKindCheck) {
  GaitBroadcastMsg g{};
  g.vx = 0.01;
  g.alpha = 0.5;
  g.beta = 0.8;
  g.phi = 1.25;
  g.tick = 42;
  g.direction = -1;
  const Message m = pack(kBrainEndpoint, kAllLegs, g);
  EXPECT_EQ(m.kind, MessageKind::kGaitBroadcast);
  GaitBroadcastMsg back{};
  ASSERT_TRUE(unpack(m, back));
  EXPECT_EQ(back.vx, 0.01);
  EXPECT_EQ(back.phi, 1.25);
  EXPECT_EQ(back.tick, 42u);
  EXPECT_EQ(back.direction, -1);
  PhaseEstimateMsg wrong{};
  EXPECT_FALSE(unpack(m, wrong));
  FaultMsg f{};
  f.leg = 5;
  f.reason = FaultReason::kEncoder;
  f.joint = 2;
  FaultMsg f2{};
  ASSERT_TRUE(unpack(pack(leg_endpoint(5), kBrainEndpoint, f), f2));
  EXPECT_EQ(f2.reason, FaultReason::kEncoder);
  EXPECT_STREQ(fault_joint_name(f2.joint), "hip");
}

TEST(Transport, QueuesArePerDestinationAndKindFifoBoundedAndNonBlocking) {
  auto tx = std::make_unique<InProcessTransport>();
  Message out;
  EXPECT_FALSE(tx->receive(kBrainEndpoint, MessageKind::kPhaseEstimate, out));  // empty: no wait
  for (std::uint32_t k = 0; k < 8; ++k) {
    PhaseEstimateMsg e{};
    e.tick = k;
    e.leg = 3;
    EXPECT_TRUE(send_message(*tx, leg_endpoint(3), kBrainEndpoint, e));
  }
  PhaseEstimateMsg e{};
  EXPECT_FALSE(send_message(*tx, leg_endpoint(3), kBrainEndpoint, e));  // full
  EXPECT_EQ(tx->statistics().overflowed, 1u);
  EXPECT_FALSE(tx->receive(kBrainEndpoint, MessageKind::kFault, out));  // other kinds untouched
  for (std::uint32_t k = 0; k < 8; ++k) {
    PhaseEstimateMsg r{};
    Endpoint from = 0;
    ASSERT_TRUE(receive_message(*tx, kBrainEndpoint, r, &from));
    EXPECT_EQ(r.tick, k);
    EXPECT_EQ(from, leg_endpoint(3));
  }
  // Broadcast: one copy per leg, none to the brain.
  ModeChangeMsg mc{};
  mc.request = ModeRequest::kHalt;
  EXPECT_TRUE(send_message(*tx, kBrainEndpoint, kAllLegs, mc));
  for (int i = 1; i <= 6; ++i) EXPECT_EQ(tx->pending(leg_endpoint(i), MessageKind::kModeChange), 1);
  EXPECT_EQ(tx->pending(kBrainEndpoint, MessageKind::kModeChange), 0);
}

bool drop_to_leg4(const Message& m, Endpoint to, void*) {
  return m.kind == MessageKind::kModeChange && to == leg_endpoint(4);
}

TEST(Transport, DropFilterDropsOneDelivery) {
  auto tx = std::make_unique<InProcessTransport>();
  tx->set_drop_filter(drop_to_leg4);
  ModeChangeMsg mc{};
  EXPECT_FALSE(send_message(*tx, kBrainEndpoint, kAllLegs, mc));
  EXPECT_EQ(tx->pending(leg_endpoint(4), MessageKind::kModeChange), 0);
  EXPECT_EQ(tx->pending(leg_endpoint(3), MessageKind::kModeChange), 1);
  EXPECT_EQ(tx->statistics().dropped, 1u);
}

// ---------------------------------------------------------------- round trips on the plant

struct DropPlan {
  MessageKind kind;
  Endpoint from, to;  ///< 0xFF: any
  int remaining;      ///< deliveries still to drop (−1: all)
};
bool drop_planned(const Message& m, Endpoint to, void* ctx) {
  auto* p = static_cast<DropPlan*>(ctx);
  if (p->remaining == 0 || m.kind != p->kind) return false;
  if (p->from != 0xFF && m.source != p->from) return false;
  if (p->to != 0xFF && to != p->to) return false;
  if (p->remaining > 0) --p->remaining;
  return true;
}

void walking(Rig& rig) {
  std::string why;
  ASSERT_TRUE(rig.init({}, {}, &why)) << why;
  ASSERT_TRUE(test::bring_up_walking(rig, 0.01));
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 1.0);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
}

TEST(Transport, SendUpdateRoundTripCarriesTheLegState) {
  Rig rig;
  walking(rig);
  if (HasFatalFailure()) return;
  SendUpdateMsg su{};
  su.tick = 777;
  send_message(*rig.tx, kBrainEndpoint, leg_endpoint(2), su);
  rig.brain_enabled = false;  // read the reply ourselves
  rig.step();
  // The walking brain polls every leg each tick (BrainNodeConfig::silent_timeout): its own
  // requests' replies are queued too; ours is the one answering tick 777.
  LegStateMsg r{};
  bool found = false;
  for (LegStateMsg x{}; receive_message(*rig.tx, kBrainEndpoint, x);)
    if (x.tick == 777u) {
      r = x;
      found = true;
    }
  ASSERT_TRUE(found) << "no reply to the request";
  const LegNodeState& s = rig.leg(LegNumber(2)).state();
  EXPECT_EQ(r.tick, 777u);
  EXPECT_EQ(r.leg, 2);
  EXPECT_EQ(r.mode, LegMode::kWalking);
  EXPECT_NEAR(r.L1, s.q.L1, 1e-4);
  EXPECT_NEAR(r.theta3, s.q.theta3, 0.01);
  EXPECT_NEAR(r.y, s.kin.p_LegFoot(1), 1e-3);
  EXPECT_EQ(r.support, s.gait.phase.support);
  EXPECT_EQ(r.switches & kSwitchContact, 0);  // on the stand
}

TEST(Transport, LostBroadcastAndLostEstimateAreTolerated) {
  Rig rig;
  walking(rig);
  if (HasFatalFailure()) return;
  DropPlan plan{MessageKind::kGaitBroadcast, kBrainEndpoint, leg_endpoint(3), 1};
  rig.tx->set_drop_filter(drop_planned, &plan);
  const std::uint64_t missed0 = rig.brain.estimates_missed;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 0.5);
  EXPECT_EQ(plan.remaining, 0);
  EXPECT_EQ(rig.brain.mode, BrainMode::kWalking);
  EXPECT_EQ(rig.brain.estimates_missed, missed0 + 1);  // leg 3 missed one round
  DropPlan plan2{MessageKind::kPhaseEstimate, leg_endpoint(2), 0xFF, 1};
  rig.tx->set_drop_filter(drop_planned, &plan2);
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 0.5);
  EXPECT_EQ(plan2.remaining, 0);
  EXPECT_EQ(rig.brain.mode, BrainMode::kWalking);
  EXPECT_EQ(rig.brain.estimates_missed, missed0 + 2);
  for (LegSlot s : kLegSlots) EXPECT_EQ(rig.brain.missed[s.index()], 0);
}

TEST(Transport, LegSilentForTwoRoundsHaltsTheRobot) {
  Rig rig;
  walking(rig);
  if (HasFatalFailure()) return;
  // Leg 4 goes silent: every estimate it sends is lost (a dead CAN transceiver).
  DropPlan plan{MessageKind::kPhaseEstimate, leg_endpoint(4), 0xFF, -1};
  rig.tx->set_drop_filter(drop_planned, &plan);
  const std::uint32_t first_lost_tick = rig.brain.gait.tick;  // the next broadcast's
  double t_first = -1;
  ASSERT_TRUE(rig.run_until(
      [&] {
        if (t_first < 0 && rig.brain.round_open && rig.brain.round_tick == first_lost_tick)
          t_first = hal::to_seconds(rig.brain.t_round);
        return rig.brain.mode == BrainMode::kHalted;
      },
      2.0));
  EXPECT_EQ(rig.brain.halt.leg, 4);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kLegSilent);
  // Bound: the deadline of the 2nd missed round = 1 period + 50 ms after the first lost one.
  EXPECT_LE(rig.brain.halt.time - t_first, 0.150 + 1e-6);
  rig.step();
  rig.step();
  for (LegSlot s : kLegSlots) EXPECT_TRUE(rig.plant->brake_engaged(s)) << "slot " << s.value();
  std::printf("leg 4 silent: halted %.0f ms after the first unanswered broadcast\n",
              1e3 * (rig.brain.halt.time - t_first));
}

// A dead leg board (every message it sends is lost): the walking brain's 100 Hz state
// requests go unanswered and it halts on the silence within 100 ms (the bound for a dead board;
// BrainNodeConfig::silent_timeout 60 ms + two ticks), naming the leg.
bool drop_from_leg4(const Message& m, Endpoint /*to*/, void* /*context*/) { return m.source == leg_endpoint(4); }

TEST(Transport, DeadLegBoardHaltsWithin100Milliseconds) {
  Rig rig;
  walking(rig);
  if (HasFatalFailure()) return;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 1.0);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  const double t_dead = rig.now();
  rig.tx->set_drop_filter(drop_from_leg4);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode == BrainMode::kHalted; }, 1.0));
  EXPECT_EQ(rig.brain.halt.leg, 4);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kLegSilent);
  const double latency = rig.brain.halt.time - t_dead;
  EXPECT_LE(latency, 0.100 + 1e-9);
  rig.step();
  rig.step();
  for (LegSlot s : kLegSlots) {
    if (s != LegNumber(4).slot()) {
      EXPECT_TRUE(rig.plant->brake_engaged(s)) << "slot " << s.value();
    }
  }
  std::printf("leg 4's board dead: halted %.0f ms later\n", 1e3 * latency);
}

}  // namespace
}  // namespace hexplorer::control
