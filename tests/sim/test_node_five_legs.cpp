// The five-leg degraded mode of the backends that run the nodes (control/leg_transition.hpp,
// the brain's transition and five-leg guard; docs/gait.md "Walking on five legs", the node
// backends): a hip encoder dies at 20 s of a 60 s walk from a standing start.
//  - plant (legs swimming on the stand: S_M and the feet are the gait's, there is no body to
//    travel): one fault per command kind — forward, crab, rotation — walks the rest of the
//    run on five legs without a halt, S_M > 0 and ≥ 3 feet throughout, the parked leg never
//    in support again; a second fault on five legs halts naming both legs;
//  - Bullet: what holds there (docs/gait.md): the transition completes and the robot does not
//    fall; the parked leg never touches the ground again; walking on five legs the gait
//    keeps four legs in support (one transfer at a time, β ≥ 0.82), and a walk that loses its
//    support ends in the brain's safe halt, not a fall; walking forward with leg 2 or 5
//    parked it walks to the end; the crab walks that halted when the far feet, light while a
//    neighbour of the gap is lifted, searched for the ground walk to the end with those feet
//    holding their height, the grounded feet leaving the body without static support for
//    moments only.  (Its five-leg walk does not keep S_M > 0 throughout yet, and makes almost
//    no headway with the gap ahead: docs/gait.md.)
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/sim/walk_metrics.hpp"
#include "hexplorer/sim/node_degraded.hpp"
#include "hexplorer/sim/plant_simulation.hpp"
#include "shipped_model.hpp"

namespace {

using namespace hexplorer;
using sim::PlantFault;
using sim::PlantFaultKind;
using sim::TelemetryRow;

struct WalkRun {
  std::vector<TelemetryRow> rows;
  sim::Halt halt;
  bool fell = false;
  std::string report;  ///< the report fields, "key=value;" each
};

PlantFault hip(double t, int leg) { return PlantFault{t, LegNumber(leg), PlantFaultKind::kHipEncoder}; }

WalkRun walk(sim::SimulationFactory make, sim::SimulationOptions o, const gait::BodyInputs& cmd, double duration) {
  o.start = sim::Start::kStanding;
  std::string why;
  WalkRun r;
  const std::unique_ptr<sim::Simulation> s = make(test::shipped_robot(), o, &why);
  if (!s) {
    ADD_FAILURE() << why;
    return r;
  }
  const auto sink = [&](const TelemetryRow& row) {
    if (row.t >= 0.0) r.rows.push_back(row);
  };
  while (s->time() + 1e-9 < duration && !s->halt().halted && !s->fell()) s->gait_tick(cmd, sink);
  r.halt = s->halt();
  r.fell = s->fell();
  for (const sim::ReportField& f : s->report_fields()) r.report += f.key + "=" + f.json + ";";
  return r;
}

/// The first row walking on five legs (legs_active 5), or null.
const TelemetryRow* five_from(const WalkRun& r) {
  for (const TelemetryRow& row : r.rows)
    if (row.legs_active == 5) return &row;
  return nullptr;
}

/// A Bullet walk from a standing start with the physics' gait and U_max, leg `leg`'s hip
/// encoder dead at 20 s.
WalkRun bullet_walk(const gait::BodyInputs& cmd, int leg, double duration) {
  sim::SimulationOptions o;
  o.gait = bullet::physics_gait_config();
  o.u_max = bullet::BulletSimulationConfig{}.u_max;
  o.faults = {hip(20.0, leg)};
  return walk(&bullet::make_bullet_simulation, o, cmd, duration);
}

struct Case {
  const char* name;
  gait::BodyInputs I;
  int leg;
};

TEST(NodeFiveLegs, OnThePlantOneFaultPerCommandKindWalksOnFiveLegsWithAMarginAndThreeFeet) {
  const Case cases[] = {{"forward", {0.01, 0.0, 0.0, 0.0}, 2},
                        {"crab 90 deg", {0.0, 0.01, 0.0, 0.0}, 5},
                        {"rotation", {0.0, 0.0, 0.05, 0.0}, 3}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    sim::SimulationOptions o;
    o.faults = {hip(20.0, c.leg)};
    const WalkRun r = walk(&sim::make_plant_simulation, o, c.I, 60.0);
    EXPECT_FALSE(r.halt.halted) << r.halt.reason;
    const TelemetryRow* five = five_from(r);
    ASSERT_NE(five, nullptr) << "never walked on five legs";
    EXPECT_LT(five->t, 50.0);
    double sm = 1e9;
    int feet = 6;
    for (const TelemetryRow& row : r.rows) {
      sm = std::min(sm, row.stability_margin);
      int n = 0;
      for (const sim::LegTelemetry& l : row.legs) n += l.support;
      feet = std::min(feet, n);
      if (row.t >= five->t) {
        EXPECT_EQ(row.parked_leg, c.leg);
        EXPECT_FALSE(row.legs[static_cast<std::size_t>(c.leg - 1)].support) << "t = " << row.t;
      }
    }
    EXPECT_GT(sm, 0.0);
    EXPECT_GE(feet, 3);
    EXPECT_NE(r.report.find("legs_active=5;"), std::string::npos) << r.report;
    EXPECT_NE(r.report.find("\"kind\":\"hip-encoder\""), std::string::npos) << r.report;
  }
}

TEST(NodeFiveLegs, OnThePlantASecondFaultOnFiveLegsHaltsNamingBothLegs) {
  sim::SimulationOptions o;
  o.faults = {hip(20.0, 5), hip(50.0, 2)};
  const WalkRun r = walk(&sim::make_plant_simulation, o, gait::BodyInputs{0.0, 0.01, 0.0, 0.0}, 60.0);
  ASSERT_NE(five_from(r), nullptr);
  ASSERT_TRUE(r.halt.halted);
  EXPECT_NE(r.halt.reason.find("leg 2: "), std::string::npos) << r.halt.reason;
  EXPECT_NE(r.halt.reason.find("leg 5 parked"), std::string::npos) << r.halt.reason;
}

TEST(NodeFiveLegs, OnBulletTheTransitionCompletesWithoutAFallAndTheParkedFootStaysUp) {
  const WalkRun r = bullet_walk(gait::BodyInputs{0.01, 0.0, 0.0, 0.0}, 5, 40.0);
  EXPECT_FALSE(r.fell);
  const TelemetryRow* five = five_from(r);
  ASSERT_NE(five, nullptr) << r.halt.reason;
  EXPECT_LT(five->t, 32.0) << "the transition at U_max 5 cm/s: measured 8.1-9.5 s";
  for (const TelemetryRow& row : r.rows)
    if (row.t >= five->t) {
      EXPECT_FALSE(row.legs[4].contact) << "t = " << row.t;
    }
}

TEST(NodeFiveLegs, OnBulletTheFiveLegWalkKeepsFourLegsInSupportAndEndsInASafeHaltIfAny) {
  // Legs 2 and 5 × forward and rotation: the cases of docs/gait.md "On the node backends".
  const Case cases[] = {{"forward, leg 5", {0.01, 0.0, 0.0, 0.0}, 5},
                        {"forward, leg 2", {0.01, 0.0, 0.0, 0.0}, 2},
                        {"rotation, leg 5", {0.0, 0.0, 0.05, 0.0}, 5},
                        {"rotation, leg 2", {0.0, 0.0, 0.05, 0.0}, 2}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const WalkRun r = bullet_walk(c.I, c.leg, 60.0);
    EXPECT_FALSE(r.fell);
    const TelemetryRow* five = five_from(r);
    ASSERT_NE(five, nullptr) << r.halt.reason;
    EXPECT_LT(five->t, 32.0) << "measured 28.1-30.3 s";
    for (const TelemetryRow& row : r.rows) {
      if (row.t < five->t) continue;
      int in_support = 0;
      for (const sim::LegTelemetry& l : row.legs) in_support += l.support;
      EXPECT_GE(in_support, 4) << "t = " << row.t;
      EXPECT_FALSE(row.legs[static_cast<std::size_t>(c.leg - 1)].contact) << "t = " << row.t;
    }
    if (r.halt.halted) {
      EXPECT_NE(r.halt.reason.find("support lost"), std::string::npos) << r.halt.reason;
      EXPECT_GT(r.halt.time, five->t) << r.halt.reason;
    }
  }
}

TEST(NodeFiveLegs, OnBulletAForwardWalkWithLeg2Or5ParkedWalksToTheEnd) {
  // The lift guard's margin on the physics (bullet::physics_brain_config): measured, seeds
  // 1-3, no halt and 0.071-0.089 m from the fault to the end (six legs: 0.40 m).
  for (int leg : {2, 5}) {
    SCOPED_TRACE("leg " + std::to_string(leg));
    const WalkRun r = bullet_walk(gait::BodyInputs{0.01, 0.0, 0.0, 0.0}, leg, 60.0);
    EXPECT_FALSE(r.halt.halted) << r.halt.reason;
    ASSERT_NE(five_from(r), nullptr);
    const TelemetryRow* at_fault = nullptr;
    for (const TelemetryRow& row : r.rows)
      if (row.t >= 20.0) {
        at_fault = &row;
        break;
      }
    ASSERT_NE(at_fault, nullptr);
    const TelemetryRow& end = r.rows.back();
    EXPECT_GT(std::hypot(end.body_x - at_fault->body_x, end.body_z - at_fault->body_z), 0.04);
  }
}

TEST(NodeFiveLegs, OnBulletTheCrabWalksWhoseFarFeetGoLightWalkToTheEnd) {
  // Crab 45° with leg 1 parked, 90° with leg 2, 135° with leg 3 (seed 1): with the far feet
  // searching at once all three halted on lost support 16-22 s after the fault.  Measured with
  // the light foot: no halt, 0.16, 0.04 and 0.17 s without static support (at most 0.37 s in
  // 168 five-leg runs, docs/gait.md).
  const Case cases[] = {{"crab 45, leg 1", {0.007071, 0.007071, 0.0, 0.0}, 1},
                        {"crab 90, leg 2", {0.0, 0.01, 0.0, 0.0}, 2},
                        {"crab 135, leg 3", {-0.007071, 0.007071, 0.0, 0.0}, 3}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const WalkRun r = bullet_walk(c.I, c.leg, 60.0);
    EXPECT_FALSE(r.halt.halted) << r.halt.reason;
    EXPECT_FALSE(r.fell);
    const TelemetryRow* five = five_from(r);
    ASSERT_NE(five, nullptr) << r.halt.reason;
    sim::WalkMetricsAccumulator acc;
    for (const TelemetryRow& row : r.rows) {
      if (row.t < five->t) continue;
      acc.add(row);
      EXPECT_FALSE(row.legs[static_cast<std::size_t>(c.leg - 1)].contact) << "t = " << row.t;
    }
    EXPECT_LE(acc.result().unsupported_time, 0.4);
    EXPECT_GE(r.rows.back().t, 60.0 - 0.02);
  }
}

// The report's degraded fields: with a hip-encoder fault injected under walk-on, and in any
// run whose brain parked a leg — a fault its own watch found is reported as an injected one is
// (the leg, the kind, the time on the walk's line), not left out.
TEST(NodeDegradedReport, AParkedLegIsReportedWhetherItsFaultWasInjectedOrFound) {
  control::BrainNodeState brain;
  const std::vector<PlantFault> none, injected{{20.0, LegNumber(5), PlantFaultKind::kHipEncoder}};
  EXPECT_FALSE(sim::node_degraded_reported(none, control::LegFaultPolicy::kWalkOn, brain));
  EXPECT_TRUE(sim::node_degraded_reported(injected, control::LegFaultPolicy::kWalkOn, brain));
  EXPECT_FALSE(sim::node_degraded_reported(injected, control::LegFaultPolicy::kHalt, brain));
  brain.parked_leg = 4;
  brain.five_legs = true;
  brain.degraded_since = 30.5;
  brain.five_legs_since = 40.0;
  EXPECT_TRUE(sim::node_degraded_reported(none, control::LegFaultPolicy::kWalkOn, brain));
  std::string fault, active;
  for (const sim::ReportField& f : sim::node_degraded_report_fields(brain, control::LegFaultPolicy::kWalkOn, 10.0)) {
    if (f.key == "degraded_fault") fault = f.json;
    if (f.key == "legs_active") active = f.json;
  }
  EXPECT_EQ(active, "5");
  EXPECT_NE(fault.find("\"leg\":4"), std::string::npos) << fault;
  EXPECT_NE(fault.find("\"kind\":\"hip-encoder\""), std::string::npos) << fault;
  EXPECT_NE(fault.find("\"time\":20.5"), std::string::npos) << fault;
}

}  // namespace
