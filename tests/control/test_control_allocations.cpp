// 10,000 updates of every control law (velocity PI, both velocity estimators, position PI,
// body height; double and float), and 10,000 steps of the robot runtime (brain, six leg
// nodes, their components, the in-process transport, the walk's bookkeeping) allocate
// nothing: counted by the allocation counter (every C and C++ allocation form); nor does the
// in-process transport carrying every kind of message, each asserted by name as received.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "hexplorer/control/body_height.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/control/velocity_estimator.hpp"
#include "hexplorer/control/velocity_pi.hpp"
#include "every_message_kind.hpp"
#include "probe_leg.hpp"
#include "shipped_model.hpp"

using hexplorer::test::g_allocations;
using hexplorer::test::g_counting;



namespace hexplorer::control {
namespace {

template <typename S>
S run(int ticks) {
  VelocityPiModelTpl<S> vm;
  vm.feedforward = make_linear_feedforward_map(S(0.1), S(0.3), S(0.1), S(0.3));
  vm.kp = S(0.5);
  vm.ki = S(2);
  VelocityPiStateTpl<S> vs;
  const DifferenceButterworthModelTpl<S> bm = make_difference_butterworth(S(6), S(100));
  DifferenceButterworthStateTpl<S> bs;
  const EdgeKalmanModelTpl<S> em = make_edge_kalman(S(0.0031), S(0.01), S(0.01));
  EdgeKalmanStateTpl<S> es;
  PositionPiModelTpl<S> pm;
  pm.feedforward = vm.feedforward;
  pm.v_max = S(0.25);
  pm.a_max = S(1);
  pm.tolerance = S(0.005);
  pm.integral_band = S(0.05);
  pm.integral_limit = S(0.05);
  PositionPiStateTpl<S> ps;
  const BodyHeightModelTpl<S> hm;
  BodyHeightStateTpl<S> hs;
  S theta(0), v(0), sink(0);
  for (int k = 0; k < ticks; ++k) {
    const S t = S(static_cast<float>(k)) * S(0.01);
    const auto count = static_cast<std::int64_t>(std::floor(value_of(theta) / 0.0031));
    const S v_fd = difference_butterworth_step(bm, bs, S(static_cast<float>(count)) * S(0.0031));
    const S v_ek = edge_kalman_step(em, es, t, count);
    const S target = (k / 500) % 2 == 0 ? S(0.4) : S(-0.4);
    const PositionPiOutputTpl<S> po = position_pi_step(pm, ps, target, theta);
    const VelocityPiOutputTpl<S> vo = velocity_pi_step(vm, vs, S(0.1), v_ek);
    const S vy = body_height_step(hm, hs, S(-0.245), S(-0.245) + S(0.001) * po.pwm);
    v = feedforward_velocity(vm.feedforward, po.pwm);
    theta += v * S(0.01);
    sink += v_fd + vo.pwm + vy;
  }
  return sink;
}

TEST(ControlAllocations, TenThousandUpdatesAllocateNothing) {
  g_allocations = 0;
  g_counting = true;
  const double a = run<double>(10000);
  const float b = run<float>(10000);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(a));
  EXPECT_TRUE(std::isfinite(b));
}

// The runtime on six probe legs (probe_leg.hpp): the brain asks to home and walk, leg 1
// drives toward its home switch, its counts never move, its encoder watch faults it, the
// brain halts the robot — the step's every part and a fault path, for 100 s of robot time.
TEST(ControlAllocations, TenThousandRobotRuntimeStepsAllocateNothing) {
  g_counting = false;
  test::ProbeLog log;
  RobotRuntimeConfig c;
  c.hardware = [&](LegSlot slot) { return std::make_unique<test::ProbeLeg>(log, slot); };
  c.feedforward = [](LegSlot) {
    LegFeedforward ff;
    for (auto& j : ff.joint) j = make_linear_feedforward_map(0.1, 0.05, 0.1, 0.05);
    return ff;
  };
  int hooks = 0;
  c.before_legs = [&](hal::Time) { ++hooks; };
  c.after_legs = [&](hal::Time) { ++hooks; };
  const RobotModel& robot = test::shipped_robot();
  gait::GaitModels gait;
  std::string why;
  ASSERT_TRUE(gait::make_gait_models(robot, gait::GaitConfig{}, gait, &why)) << why;
  RobotRuntime runtime;
  ASSERT_TRUE(runtime.init(robot, gait, c, &why)) << why;
  brain_node_request_home(runtime.brain());
  brain_node_request_walk(runtime.brain());
  runtime.start_walk(hal::Time{});
  const gait::BodyInputs input{0.01, 0.0, 0.0, 0.0};
  hal::Time t{};
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 10000; ++k) runtime.step(t += RobotRuntime::kPeriod, input);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(hooks, 20000);
  for (int n : log.reads) EXPECT_EQ(n, 10000);
  EXPECT_EQ(runtime.brain().ticks, 10000u);
  ASSERT_TRUE(runtime.halted());
  EXPECT_EQ(runtime.halt_report().reason, FaultReason::kEncoder) << runtime.halt_reason();
  EXPECT_EQ(runtime.halt_report().leg, 1);
}

// Every message kind (all kNumMessageKinds) through the in-process transport, both ways, 1,000
// rounds: sent, queued and received inside the counted region; each kind asserted by name.
TEST(ControlAllocations, EveryMessageKindThroughTheInProcessTransportAllocatesNothing) {
  g_counting = false;
  auto tx = std::make_unique<InProcessTransport>();
  std::array<long, kNumMessageKinds> received{};
  Message m;
  g_allocations = 0;
  g_counting = true;
  for (std::uint32_t round = 0; round < 1000; ++round) {
    const auto leg = static_cast<std::uint8_t>(1 + round % 6);
    test::send_brain_kinds(*tx, round, leg);
    test::send_leg_kinds(*tx, round, leg);
    for (Endpoint e = 0; e < kNumEndpoints; ++e)
      for (int k = 0; k < kNumMessageKinds; ++k)
        while (tx->receive(e, static_cast<MessageKind>(k), m)) ++received[static_cast<std::size_t>(m.kind)];
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  for (int k = 0; k < kNumMessageKinds; ++k)
    EXPECT_GE(received[static_cast<std::size_t>(k)], 1000) << to_string(static_cast<MessageKind>(k));
  EXPECT_EQ(tx->statistics().overflowed, 0u);
}

}  // namespace
}  // namespace hexplorer::control
