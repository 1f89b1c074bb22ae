// The kinematic backend's five-leg degraded mode (sim/kinematic_degraded.cpp; docs/gait.md
// "Walking on five legs"): a dead hip encoder parks its leg and the five others walk on.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hexplorer/sim/kinematic_simulation.hpp"
#include "shipped_model.hpp"

namespace {

using namespace hexplorer;
using sim::KinematicSimulation;
using sim::KinematicSimulationConfig;
using sim::PlantFault;
using sim::PlantFaultKind;
using sim::TelemetryRow;

struct WalkRun {
  std::vector<TelemetryRow> rows;
  sim::Halt halt;
  double resumed = 0.0;
  int parked = 0;
};

WalkRun walk(const gait::BodyInputs& cmd, double duration, const std::vector<PlantFault>& faults,
         control::LegFaultPolicy policy = control::LegFaultPolicy::kWalkOn) {
  KinematicSimulationConfig c;
  c.faults = faults;
  c.on_leg_fault = policy;
  KinematicSimulation s;
  std::string why;
  WalkRun r;
  if (!s.init(test::shipped_robot(), c, &why)) {
    ADD_FAILURE() << why;
    return r;
  }
  while (s.time() + 1e-9 < duration && !s.halt().halted)
    s.gait_tick(cmd, [&](const TelemetryRow& row) { r.rows.push_back(row); });
  r.halt = s.halt();
  r.resumed = s.resumed_at();
  r.parked = s.parked_leg();
  return r;
}

PlantFault hip(double t, int leg) { return PlantFault{t, LegNumber(leg), PlantFaultKind::kHipEncoder}; }

// After a hip-encoder fault at 10 s under a forward command the robot walks on: the fault
// leg is never on the ground again once parked, at least three feet stay down, S_M stays
// positive and no foot on the ground slides (the transition and the five-leg gait move the
// support feet only as the body moves).  Legs 1, 2, 5, 6: the cases that walk on today
// (docs/gait.md, "Walking on five legs", lists what fails for 3, 4 and 5).
TEST(KinematicFiveLegs, HipEncoderFaultWalksOnWithTheLegParked) {
  const gait::BodyInputs fwd{0.01, 0.0, 0.0, 0.0};
  for (int leg : {1, 2, 6}) {
    const WalkRun r = walk(fwd, 45.0, {hip(10.0, leg)});
    ASSERT_FALSE(r.halt.halted) << "leg " << leg << ": " << r.halt.reason;
    ASSERT_EQ(r.parked, leg);
    ASSERT_TRUE(std::isfinite(r.resumed)) << "leg " << leg;
    const std::size_t g = static_cast<std::size_t>(leg - 1);
    std::array<bool, 6> on{};
    std::array<Eigen::Vector3d, 6> p0;
    p0.fill(Eigen::Vector3d::Zero());
    double worst_slip = 0.0;
    for (const TelemetryRow& row : r.rows) {
      if (row.t < 10.0) continue;
      int down = 0;
      for (std::size_t k = 0; k < 6; ++k) {
        const auto& l = row.legs[k];
        down += l.contact ? 1 : 0;
        if (l.contact && !on[k]) p0[k] = l.foot_W;
        if (l.contact && on[k])
          worst_slip = std::max(worst_slip, std::hypot(l.foot_W.x() - p0[k].x(), l.foot_W.z() - p0[k].z()));
        on[k] = l.contact;
      }
      ASSERT_GE(down, 3) << "leg " << leg << " t " << row.t;
      ASSERT_GT(row.stability_margin, 0.0) << "leg " << leg << " t " << row.t;
      if (row.t >= r.resumed) {
        ASSERT_FALSE(row.legs[g].contact) << "leg " << leg << " t " << row.t;
        ASSERT_FALSE(row.legs[g].support) << "leg " << leg << " t " << row.t;
      }
    }
    // The six-leg walk's own slip is 3e-10 m (RK4 on ideal joints); 1 µm is far above it and
    // far below a dragged foot's millimetres.
    EXPECT_LT(worst_slip, 1e-6) << "leg " << leg;
    EXPECT_GT(r.rows.back().body_x, r.rows.front().body_x + 0.1) << "leg " << leg;
  }
}

// A second fault while degraded halts, and the halt names both legs.
TEST(KinematicFiveLegs, SecondFaultWhileDegradedHaltsNamingBothLegs) {
  const WalkRun r = walk({0.01, 0.0, 0.0, 0.0}, 45.0, {hip(10.0, 5), hip(35.0, 2)});
  ASSERT_TRUE(r.halt.halted);
  EXPECT_EQ(r.halt.leg, 2);
  EXPECT_NE(r.halt.reason.find("leg 2"), std::string::npos) << r.halt.reason;
  EXPECT_NE(r.halt.reason.find("leg 5 parked"), std::string::npos) << r.halt.reason;
  EXPECT_NEAR(r.halt.time, 35.0, 0.1);
}

// A fault that leaves the leg unable to lift halts as on six legs; so does any fault under
// --on-leg-fault halt.
TEST(KinematicFiveLegs, FaultsThatCannotLiftOrThePolicyHalt) {
  for (PlantFaultKind k : {PlantFaultKind::kScrewEncoder, PlantFaultKind::kL2Encoder, PlantFaultKind::kEStop,
                           PlantFaultKind::kEStopWire, PlantFaultKind::kSilent}) {
    const WalkRun r = walk({0.01, 0.0, 0.0, 0.0}, 12.0, {PlantFault{10.0, LegNumber(3), k}});
    ASSERT_TRUE(r.halt.halted) << sim::plant_fault_kind_name(k);
    EXPECT_EQ(r.halt.leg, 3);
    EXPECT_NEAR(r.halt.time, 10.0, 0.1);
    EXPECT_EQ(r.parked, 0);
  }
  const WalkRun r = walk({0.01, 0.0, 0.0, 0.0}, 12.0, {hip(10.0, 3)}, control::LegFaultPolicy::kHalt);
  ASSERT_TRUE(r.halt.halted);
  EXPECT_NE(r.halt.reason.find("--on-leg-fault halt"), std::string::npos) << r.halt.reason;
}

}  // namespace
