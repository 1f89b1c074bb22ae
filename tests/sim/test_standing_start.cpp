// The standing start (sim::Start::kStanding, control::RobotRuntime::assume_standing): the
// state a bring-up leaves, set directly.
//  (a) on the plant, after assume_standing every leg node is READY and homed with its joint
//      readings within one encoder count of the start pose, the brain READY with every leg
//      homed and ready, and its first step walks and broadcasts; a runtime that has ticked is
//      refused;
//      On Bullet the robot is put down with every foot on the ground (its sphere's lowest
//      point within 0.5 mm of it), its contact switch closed, the body level at the height
//      the springs predict;
//  (b) the plant (body on a stand): a standing-start walk at 1 cm/s toward leg 1 runs its
//      third kinematic cycle (φ from 2 to 3 after the walk starts) as the bring-up run does:
//      the same cycle time and, time-aligned, every foot within 1.5 mm in the body frame
//      (measured 0.49–0.74 mm over cycles 1–3, seed 1: the start pose a bring-up reaches is
//      the standing mode's arrival tolerance off q_start);
//  (c) Bullet (on the ground), seeds 1 and 2: the same cycle against the bring-up run's,
//      the standing run shifted by the lag (within ±1 s) that best aligns the feet: every
//      foot within 16 mm in the body frame, the body's displacement over the cycle within
//      3.5 mm, the cycle time within 0.4 s, the mean body height within 0.3 mm.  Measured
//      over cycles 2–3 of seeds 1–3: feet 6.2–8.1 mm, displacement 0.2–1.7 mm, cycle time
//      0–0.2 s, height ≤ 0.1 mm; for scale, one bring-up run's cycle 2 against its own
//      cycle 3 (aligned the same way) differs by 4–16 mm (docs/simulation.md, "Standing
//      start").
// The CPU cost of a standing-start run is bench/bench_standing_start.cpp's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/sim/plant_simulation.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/standing_start.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

using sim::Start;
using sim::TelemetryRow;

const RobotModel& robot() { return test::shipped_robot(); }

/// The walk's rows (t ≥ 0) of `duration` s at 1 cm/s toward leg 1.
std::vector<TelemetryRow> walk(sim::SimulationFactory make, Start start, std::uint64_t seed, double duration) {
  sim::SimulationOptions o;
  o.seed = seed;
  o.start = start;
  o.homing_telemetry = false;
  std::string why;
  const std::unique_ptr<sim::Simulation> s = make(robot(), o, &why);
  EXPECT_TRUE(s) << why;
  if (!s) return {};
  std::vector<TelemetryRow> rows;
  const auto sink = [&](const TelemetryRow& r) {
    if (r.t >= -1e-9) rows.push_back(r);
  };
  EXPECT_TRUE(s->bring_up(sink)) << s->halt().reason;
  while (s->time() + 1e-9 < duration && !s->halt().halted) s->gait_tick(gait::BodyInputs{0.01, 0.0, 0.0, 0.0}, sink);
  EXPECT_FALSE(s->halt().halted) << s->halt().reason;
  return rows;
}

/// Foot `k` in the body frame (heading about y only; the body stays level within a degree).
Eigen::Vector3d foot_in_body(const TelemetryRow& r, std::size_t k) {
  const double c = std::cos(r.body_yaw), s = std::sin(r.body_yaw);
  const double dx = r.legs[k].foot_W.x() - r.body_x, dz = r.legs[k].foot_W.z() - r.body_z;
  return {c * dx - s * dz, r.legs[k].foot_W.y() - r.body_y, s * dx + c * dz};
}

/// The rows of the kinematic cycle φ − φ(0) ∈ [n, n + 1): first and one past the last index.
std::pair<std::size_t, std::size_t> cycle(const std::vector<TelemetryRow>& rows, int n) {
  std::size_t a = rows.size(), b = rows.size();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double p = rows[k].phi - rows.front().phi;
    if (a == rows.size() && p >= n) a = k;
    if (p >= n + 1) {
      b = k;
      break;
    }
  }
  return {a, b};
}

double max_foot_difference(const std::vector<TelemetryRow>& A, const std::vector<TelemetryRow>& B, std::size_t a0,
                           std::size_t a1, long lag) {
  double m = 0.0;
  for (std::size_t k = a0; k < a1; ++k) {
    const auto j = static_cast<std::size_t>(static_cast<long>(k) + lag);
    for (std::size_t i = 0; i < 6; ++i) m = std::max(m, (foot_in_body(A[k], i) - foot_in_body(B[j], i)).norm());
  }
  return m;
}

TEST(StandingStart, TheRuntimeIsLeftAsABringUpLeavesIt) {
  std::string why;
  sim::PlantSimulationConfig c;
  gait::GaitModels gm;
  RobotModel r = robot();
  r.u_max = c.u_max;
  ASSERT_TRUE(gait::make_gait_models(r, c.gait, gm, &why)) << why;
  std::unique_ptr<plant::Plant> p = plant::Plant::create(r, c.plant, &why);
  ASSERT_TRUE(p) << why;
  control::RobotRuntimeConfig rc;
  rc.hardware = [&](LegSlot s) { return std::make_unique<plant::PlantLegHardware>(*p, s); };
  rc.feedforward = [&](LegSlot s) { return plant::ideal_feedforward(*p, s); };
  control::RobotRuntime rt;
  ASSERT_TRUE(rt.init(r, gm, rc, &why)) << why;
  ASSERT_TRUE(sim::place_plant_standing(*p, rt.leg_models(), &why)) << why;
  ASSERT_TRUE(rt.assume_standing(hal::Time{}, &why)) << why;
  for (LegNumber n : kLegNumbers) {
    const control::LegNodeState& st = rt.leg(n).state();
    const control::LegNodeModel& m = rt.leg_models()[n.slot().index()];
    EXPECT_EQ(st.mode, control::LegMode::kReady) << n.value();
    EXPECT_TRUE(st.homed);
    const LegSlot s = n.slot();
    // The node's readings against the drives' true joints: within one count.
    EXPECT_NEAR(st.q.L1, p->truth(s, hal::Joint::kL1).position, m.resolution[0]);
    EXPECT_NEAR(st.q.L2, p->truth(s, hal::Joint::kL2).position, m.resolution[1]);
    EXPECT_NEAR(st.q.theta3, p->truth(s, hal::Joint::kHip).position, m.resolution[2]);
    EXPECT_NEAR((st.kin.p_LegFoot - m.p_start).norm(), 0.0, 1e-6) << n.value();
  }
  const control::BrainNodeState& b = rt.brain();
  EXPECT_EQ(b.mode, control::BrainMode::kReady);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_TRUE(b.homed[k] && b.ready[k] && b.home_results[k].ok);
  control::brain_node_request_walk(rt.brain());
  rt.step(hal::Time{} + control::RobotRuntime::kPeriod, gait::BodyInputs{});
  EXPECT_EQ(rt.brain().mode, control::BrainMode::kWalking);
  EXPECT_EQ(rt.brain().gait.tick, 1u);  // the first round broadcast
  for (LegNumber n : kLegNumbers) EXPECT_EQ(rt.leg(n).state().mode, control::LegMode::kWalking);
  EXPECT_FALSE(rt.assume_standing(hal::Time{} + 2 * control::RobotRuntime::kPeriod, &why));
  EXPECT_NE(why.find("has ticked already"), std::string::npos) << why;
}

TEST(StandingStart, OnBulletTheRobotIsPutDownStandingOnItsFeet) {
  bullet::BulletSimulation s;
  bullet::BulletSimulationConfig c;
  c.start = Start::kStanding;
  std::string why;
  ASSERT_TRUE(s.init(robot(), c, &why)) << why;
  const bullet::BulletWorld& w = s.world();
  EXPECT_FALSE(w.base_held());
  EXPECT_NEAR(w.body().p_WB.y(), s.expected_standing_height(), 1e-6);
  EXPECT_NEAR(w.body().tilt, 0.0, 1e-6);
  for (LegSlot i : kLegSlots) {
    EXPECT_NEAR(w.foot_W(i).y(), 0.0, 0.5e-3) << i.value();
    EXPECT_TRUE(w.foot_contact(i)) << i.value();
  }
  EXPECT_EQ(s.brain().mode, control::BrainMode::kReady);
}

TEST(StandingStart, OnThePlantTheThirdCycleIsTheBringUpRunsTimeAligned) {
  const std::vector<TelemetryRow> A = walk(&sim::make_plant_simulation, Start::kBringUp, 1, 22.0);
  const std::vector<TelemetryRow> B = walk(&sim::make_plant_simulation, Start::kStanding, 1, 22.0);
  const auto [a0, a1] = cycle(A, 2);
  const auto [b0, b1] = cycle(B, 2);
  ASSERT_LT(a1, A.size());
  ASSERT_LT(b1, B.size());
  EXPECT_NEAR(A[a1].t - A[a0].t, B[b1].t - B[b0].t, 0.05);
  ASSERT_LE(a1, B.size());
  const double d = max_foot_difference(A, B, a0, a1, 0);
  std::printf("plant, seed 1, cycle 3: feet within %.2f mm of the bring-up run's\n", 1e3 * d);
  EXPECT_LT(d, 1.5e-3);
}

TEST(StandingStart, OnBulletTheThirdCycleIsTheBringUpRunsWithinItsOwnVariation) {
  for (std::uint64_t seed : {1u, 2u}) {
    const std::vector<TelemetryRow> A = walk(&bullet::make_bullet_simulation, Start::kBringUp, seed, 22.0);
    const std::vector<TelemetryRow> B = walk(&bullet::make_bullet_simulation, Start::kStanding, seed, 22.0);
    const auto [a0, a1] = cycle(A, 2);
    const auto [b0, b1] = cycle(B, 2);
    ASSERT_LT(a1, A.size());
    ASSERT_LT(b1, B.size());
    // The lag (10 ms steps, ±1 s) that best aligns the feet (least squares over the cycle).
    long best = 0;
    double best_ss = 1e300;
    for (long lag = -100; lag <= 100; ++lag) {
      if (static_cast<long>(a0) + lag < 0 || static_cast<long>(a1) + lag > static_cast<long>(B.size())) continue;
      double ss = 0.0;
      for (std::size_t k = a0; k < a1; k += 5)
        for (std::size_t i = 0; i < 6; ++i)
          ss += (foot_in_body(A[k], i) - foot_in_body(B[static_cast<std::size_t>(static_cast<long>(k) + lag)], i))
                    .squaredNorm();
      if (ss < best_ss) best_ss = ss, best = lag;
    }
    const double d = max_foot_difference(A, B, a0, a1, best);
    const double disp_a = std::hypot(A[a1].body_x - A[a0].body_x, A[a1].body_z - A[a0].body_z);
    const double disp_b = std::hypot(B[b1].body_x - B[b0].body_x, B[b1].body_z - B[b0].body_z);
    double ya = 0.0, yb = 0.0;
    for (std::size_t k = a0; k < a1; ++k) ya += A[k].body_y / static_cast<double>(a1 - a0);
    for (std::size_t k = b0; k < b1; ++k) yb += B[k].body_y / static_cast<double>(b1 - b0);
    std::printf("bullet, seed %u, cycle 3: lag %.2f s, feet within %.2f mm, displacement %.1f vs %.1f mm, cycle "
                "%.2f vs %.2f s, mean height %.2f mm apart\n",
                static_cast<unsigned>(seed), 0.01 * static_cast<double>(best), 1e3 * d, 1e3 * disp_a, 1e3 * disp_b,
                A[a1].t - A[a0].t, B[b1].t - B[b0].t, 1e3 * (ya - yb));
    EXPECT_LT(d, 16e-3) << seed;
    EXPECT_NEAR(disp_a, disp_b, 3.5e-3) << seed;
    EXPECT_NEAR(A[a1].t - A[a0].t, B[b1].t - B[b0].t, 0.4) << seed;
    EXPECT_NEAR(ya, yb, 0.3e-3) << seed;
  }
}

}  // namespace
}  // namespace hexplorer
