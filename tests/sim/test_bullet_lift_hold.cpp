// The lift hold on the physics (include/hexplorer/control/leg_lift_hold.hpp,
// brain_lift_permit.hpp; off by default, on here at lift_hold_time 0.3 s), at the speed where
// the hand-overs dip: crab at 2 cm/s every 45°, the physics defaults (U_max 5 cm/s, the
// overlapped transfer), standing start, seed 1, 15 s.  Without the hold a leg lifts off on
// schedule while the foot taking over has not closed its switch: measured, S_M over the
// switches −0.374 at 45° and 315° (three neighbouring feet down), ≤ 0.001 at 90°, 135°, 225°
// and 270°, 0.363–0.369 at 0° and 180°.  With it: no fall, no halt, four feet down at every
// tick and S_M 0.303–0.388 on all eight, with 4–11 holds a walk (0–3 run out).  Asserted:
// S_M > 0.15 and ≥ 3 feet on every heading.  Wall time ≈ 1–2 s a walk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "shipped_model.hpp"

namespace {

using hexplorer::kLegNumbers;
using hexplorer::gait::BodyInputs;
using hexplorer::bullet::BulletSimulation;
using hexplorer::bullet::BulletSimulationConfig;
using hexplorer::sim::TelemetryRow;

constexpr double kPi = 3.14159265358979323846;

struct Walk {
  bool halted = false, fell = false;
  std::string why;
  double min_margin = 1.0;
  int min_feet = 6;
  unsigned holds = 0, expired = 0;
};

Walk crab(double heading_deg) {
  const double h = heading_deg * kPi / 180.0;
  const BodyInputs cmd{0.02 * std::cos(h), 0.02 * std::sin(h), 0.0, 0.0};
  BulletSimulation sim;
  BulletSimulationConfig c;  // the physics defaults, with the lift hold on (off by default)
  c.leg.lift_hold_time = 0.3;
  c.plant.seed = 1;
  c.homing_telemetry = false;
  c.start = hexplorer::sim::Start::kStanding;
  std::string why;
  EXPECT_TRUE(sim.init(hexplorer::test::shipped_robot(), c, &why)) << why;
  EXPECT_TRUE(sim.bring_up(nullptr)) << sim.halt().reason;
  Walk w;
  while (sim.time() < 15.0 - 1e-9 && !sim.halt().halted && !sim.fell()) {
    sim.gait_tick(cmd, [&](const TelemetryRow& r) {
      if (r.t < 0.0) return;
      w.min_margin = std::min(w.min_margin, r.stability_margin);
      int feet = 0;
      for (const auto& l : r.legs) feet += l.contact ? 1 : 0;
      w.min_feet = std::min(w.min_feet, feet);
    });
  }
  for (hexplorer::LegNumber n : kLegNumbers) {
    w.holds += sim.leg(n).state().lift_holds.count;
    w.expired += sim.leg(n).state().lift_holds.expired;
  }
  w.halted = sim.halt().halted;
  w.fell = sim.fell();
  w.why = w.halted ? sim.halt().reason : sim.fall_reason();
  std::printf("crab 2 cm/s at %3.0f deg: %.1f s%s%s, min S_M %.3f, min feet %d, %u lift holds (%u run out)\n",
              heading_deg, sim.time(), w.halted || w.fell ? ": " : "", w.why.c_str(), w.min_margin, w.min_feet,
              w.holds, w.expired);
  return w;
}

TEST(BulletLiftHold, CrabAtTwoCentimetresASecondKeepsSMPositiveAndThreeFeetOnEveryHeading) {
  for (int k = 0; k < 8; ++k) {
    const double heading = 45.0 * k;
    const Walk w = crab(heading);
    EXPECT_FALSE(w.fell) << heading << " deg: " << w.why;
    EXPECT_FALSE(w.halted) << heading << " deg: " << w.why;
    EXPECT_GE(w.min_feet, 3) << heading << " deg";
    EXPECT_GT(w.min_margin, 0.15) << heading << " deg";  // 0.303–0.388 measured; −0.374 without the hold
  }
}

}  // namespace
