// The kinematic backend's five-leg degraded mode (sim/kinematic_degraded.cpp; docs/gait.md
// "Walking on five legs"): a dead hip encoder parks its leg and the five others walk on.
#include <gtest/gtest.h>

#include <array>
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

struct Command {
  const char* name;
  gait::BodyInputs I;
};

/// Travel from t0 to the end: the distance, or for a turn on the spot the yaw.
double travel(const WalkRun& r, double t0, bool rotation) {
  const TelemetryRow* a = nullptr;
  for (const TelemetryRow& row : r.rows)
    if (row.t >= t0 - 1e-9) {
      a = &row;
      break;
    }
  if (a == nullptr) return 0.0;
  const TelemetryRow& b = r.rows.back();
  return rotation ? std::abs(b.body_yaw - a->body_yaw) : std::hypot(b.body_x - a->body_x, b.body_z - a->body_z);
}

// After a hip-encoder fault at 10 s, for every leg and forward (toward leg 1), crab at
// 30°, 110° and 250° and a turn on the spot, 60 s runs: from the fault on at least three
// feet are down (four, measured), S_M stays positive, no foot on the ground slides (the
// transition and the five-leg gait move support feet only as the body moves), the parked
// leg never touches down again, and the robot travels at least 60 % of what six legs do
// after 10 s under the same command (measured 63–82 %); the transition itself never lets
// S_M below the lift-off threshold.
TEST(KinematicFiveLegs, HipEncoderFaultWalksOnForEveryLegAndCommand) {
  const std::array<Command, 5> commands{{{"forward", {0.01, 0.0, 0.0, 0.0}},
                                         {"crab 30", {0.00866, 0.005, 0.0, 0.0}},
                                         {"crab 110", {-0.00342, 0.0094, 0.0, 0.0}},
                                         {"crab 250", {-0.00342, -0.0094, 0.0, 0.0}},
                                         {"rotation", {0.0, 0.0, 0.03, 0.0}}}};
  constexpr double kT = 60.0, kFault = 10.0;
  const double threshold = gait::FiveLegConfig{}.margin_threshold;
  for (const Command& c : commands) {
    const bool rotation = c.I.vx == 0.0 && c.I.vz == 0.0;
    const WalkRun six = walk(c.I, kT, {});
    ASSERT_FALSE(six.halt.halted) << c.name;
    const double six_travel = travel(six, kFault, rotation);
    for (int leg = 1; leg <= 6; ++leg) {
      const WalkRun r = walk(c.I, kT, {hip(kFault, leg)});
      const std::string what = std::string(c.name) + ", leg " + std::to_string(leg);
      ASSERT_FALSE(r.halt.halted) << what << ": " << r.halt.reason;
      ASSERT_EQ(r.parked, leg) << what;
      ASSERT_TRUE(std::isfinite(r.resumed)) << what;
      EXPECT_GE(travel(r, kFault, rotation), 0.6 * six_travel) << what;
      const std::size_t g = static_cast<std::size_t>(leg - 1);
      std::array<bool, 6> on{};
      std::array<Eigen::Vector3d, 6> p0;
      p0.fill(Eigen::Vector3d::Zero());
      double worst_slip = 0.0;
      for (const TelemetryRow& row : r.rows) {
        if (row.t < kFault) continue;
        int down = 0;
        for (std::size_t k = 0; k < 6; ++k) {
          const auto& l = row.legs[k];
          down += l.contact ? 1 : 0;
          if (l.contact && !on[k]) p0[k] = l.foot_W;
          if (l.contact && on[k])
            worst_slip = std::max(worst_slip, std::hypot(l.foot_W.x() - p0[k].x(), l.foot_W.z() - p0[k].z()));
          on[k] = l.contact;
        }
        ASSERT_GE(down, 3) << what << " t " << row.t;
        ASSERT_GT(row.stability_margin, 0.0) << what << " t " << row.t;
        // The six → five transition lifts nothing that leaves S_M below the threshold.
        if (!(row.t >= r.resumed)) {
          ASSERT_GE(row.stability_margin, threshold) << what << " t " << row.t;
        }
        if (std::isfinite(r.resumed) && row.t >= r.resumed) {
          ASSERT_FALSE(row.legs[g].contact) << what << " t " << row.t;
          ASSERT_FALSE(row.legs[g].support) << what << " t " << row.t;
        }
      }
      // The six-leg walk's own slip is 3e-10 m (RK4 on ideal joints); 1 µm is far above it
      // and far below a dragged foot's millimetres.
      EXPECT_LT(worst_slip, 1e-6) << what;
    }
  }
}

// Every heading α in 1° steps, at the speed that gives the five-leg bound β = 4/5
// (U_max/4, which the brain scales to its floor β = 0.82) on even degrees and at 0.4 of it
// (β ≈ 0.91) on odd ones, the parked leg cycling
// through 1 … 6 with α: the robot walks on, and after the fault (5 s, the input filter
// settled) the ground feet stay put, at least three are down (four, measured) and the
// projected COM is inside their polygon (S_M > 0; 0.016 at the least, measured).
TEST(KinematicFiveLegs, EveryHeadingKeepsFeetFixedAndTheComInside) {
  const double u_max = test::shipped_robot().u_max;
  for (int deg = 0; deg < 360; ++deg) {
    const double a = deg * std::acos(-1.0) / 180.0;
    const double v = (deg % 2 == 0 ? 1.0 : 0.4) * u_max / 4.0 * (1.0 - 1e-9);
    const int leg = deg % 6 + 1;
    const WalkRun r = walk({v * std::cos(a), v * std::sin(a), 0.0, 0.0}, 30.0, {hip(5.0, leg)});
    const std::string what = "alpha " + std::to_string(deg) + " deg, leg " + std::to_string(leg);
    ASSERT_FALSE(r.halt.halted) << what << ": " << r.halt.reason;
    ASSERT_EQ(r.parked, leg) << what;
    std::array<bool, 6> on{};
    std::array<Eigen::Vector3d, 6> p0;
    p0.fill(Eigen::Vector3d::Zero());
    for (const TelemetryRow& row : r.rows) {
      if (row.t < 5.0) continue;
      int down = 0;
      for (std::size_t k = 0; k < 6; ++k) {
        const auto& l = row.legs[k];
        down += l.contact ? 1 : 0;
        if (l.contact && !on[k]) p0[k] = l.foot_W;
        if (l.contact && on[k]) {
          ASSERT_LT(std::hypot(l.foot_W.x() - p0[k].x(), l.foot_W.z() - p0[k].z()), 1e-6) << what << " t " << row.t;
        }
        on[k] = l.contact;
      }
      ASSERT_GE(down, 3) << what << " t " << row.t;
      ASSERT_GT(row.stability_margin, 0.0) << what << " t " << row.t;
    }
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
