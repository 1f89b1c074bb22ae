// The physics defaults (BulletSimulationConfig: U_max 5 cm/s, the overlapped transfer, 35 mm
// step), standing start, seed 1: the report's mean support slip a step (walk_metrics.hpp: a
// stance from the foot's switch closing to its opening, the foot's horizontal drift from its
// touch-down point) over a small grid of commands — crab at 0°, 90° and 210° at 2 mm/s,
// 1 and 5 cm/s, and turning on the spot at 0.1 rad/s — stays within the bounds measured for
// it (docs/campaigns.md, "Support slip").  Measured: 2 mm/s 1.10, 1.14, 1.30 mm; 1 cm/s 1.59,
// 1.09, 1.14 mm (the lift-off unload and the carried landing, β ≥ 0.65); 5 cm/s 3.82, 4.05,
// 4.48 mm; the turn 1.63 mm (unloaded, carried, and lifted off early enough for the unload:
// docs/gait.md).  30 s a walk, ≈ 2 s wall each (≈ 20 s in all, one core).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/sim/walk_metrics.hpp"
#include "shipped_model.hpp"

namespace {

using hexplorer::bullet::BulletSimulation;
using hexplorer::bullet::BulletSimulationConfig;
using hexplorer::gait::BodyInputs;
using hexplorer::sim::TelemetryRow;

constexpr double kPi = 3.14159265358979323846;
constexpr double kWalk = 30.0;  ///< [s]

struct Slip {
  bool halted = false;
  std::string why;
  double mean = 0.0;  ///< the report's mean_support_slip_m [m]
  int stances = 0;
};

Slip walk(const BodyInputs& cmd) {
  BulletSimulation sim;
  BulletSimulationConfig c;  // the physics defaults
  c.plant.seed = 1;
  c.homing_telemetry = false;
  c.start = hexplorer::sim::Start::kStanding;
  std::string why;
  EXPECT_TRUE(sim.init(hexplorer::test::shipped_robot(), c, &why)) << why;
  EXPECT_TRUE(sim.bring_up(nullptr)) << sim.halt().reason;
  hexplorer::sim::WalkMetricsAccumulator acc;
  while (sim.time() < kWalk - 1e-9 && !sim.halt().halted && !sim.fell())
    sim.gait_tick(cmd, [&](const TelemetryRow& r) { acc.add(r); });
  Slip s;
  s.halted = sim.halt().halted || sim.fell();
  s.why = sim.halt().halted ? sim.halt().reason : sim.fall_reason();
  const hexplorer::sim::WalkMetrics m = acc.result();
  s.mean = m.mean_support_slip;
  s.stances = m.support_phases;
  return s;
}

BodyInputs crab(double speed, double heading_deg) {
  const double h = heading_deg * kPi / 180.0;
  return BodyInputs{speed * std::cos(h), speed * std::sin(h), 0.0, 0.0};
}

TEST(BulletSlip, SupportFeetSlipWithinTheMeasuredBoundsAcrossHeadingsSpeedsAndTurning) {
  struct Case {
    const char* name;
    BodyInputs cmd;
    double bound;  ///< [m]
  };
  // Bounds: each class's largest figure over the 24 headings of the 15° crab grid plus twice
  // its spread there (docs/campaigns.md, "Support slip": 2 mm/s 1.51 mm + 2 × 0.18, 1 cm/s
  // 1.78 + 2 × 0.19; 5 cm/s, from the 30° grid, 4.64 + 2 × 0.35); the turn: the clean rule's
  // 2 mm a step (1.63 measured; the turns campaign's ±0.05 and ±0.15 rad/s walks 1.23–1.82 mm).
  // Every slow-class figure and the turn's are under the clean rule's 2 mm a step; at 5 cm/s
  // the bound is a guard that the slip does not grow.
  const double k2mm = 1.9e-3, k1cm = 2.2e-3, k5cm = 5.35e-3, kTurn = 2.0e-3;
  const Case cases[] = {
      {"2 mm/s at 0 deg", crab(0.002, 0.0), k2mm},   {"2 mm/s at 90 deg", crab(0.002, 90.0), k2mm},
      {"2 mm/s at 210 deg", crab(0.002, 210.0), k2mm}, {"1 cm/s at 0 deg", crab(0.01, 0.0), k1cm},
      {"1 cm/s at 90 deg", crab(0.01, 90.0), k1cm},   {"1 cm/s at 210 deg", crab(0.01, 210.0), k1cm},
      {"5 cm/s at 0 deg", crab(0.05, 0.0), k5cm},     {"5 cm/s at 90 deg", crab(0.05, 90.0), k5cm},
      {"5 cm/s at 210 deg", crab(0.05, 210.0), k5cm}, {"turn 0.1 rad/s", BodyInputs{0.0, 0.0, 0.1, 0.0}, kTurn},
  };
  for (const Case& k : cases) {
    const Slip s = walk(k.cmd);
    std::printf("%-18s %s%s mean support slip %.2f mm a step over %d stances\n", k.name,
                s.halted ? "halted: " : "", s.why.c_str(), 1e3 * s.mean, s.stances);
    EXPECT_FALSE(s.halted) << k.name << ": " << s.why;
    EXPECT_GT(s.stances, 6) << k.name;
    EXPECT_LE(s.mean, k.bound) << k.name;
  }
}

}  // namespace
