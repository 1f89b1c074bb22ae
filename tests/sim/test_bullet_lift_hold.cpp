// The lift hold on the physics (include/hexplorer/control/leg_lift_hold.hpp,
// brain_lift_permit.hpp; off by default, on here at lift_hold_time 0.3 s), at the speed where
// the hand-overs dip without the lift-off unload: crab at 2 cm/s every 45°, the physics
// defaults (U_max 5 cm/s, the overlapped transfer, the lift-off unload), standing start, seed
// 1, 15 s.  S_M and the feet over the grounded feet (the ground pushing a foot up:
// BulletSimulation), the switches' printed beside.  Measured with the hold: no fall, no halt,
// S_M 0.326–0.392 on 4 grounded feet on all eight (the switches' 0.004–0.392, 3–4 closed),
// 2–9 holds a walk (0–4 run out); without it 0.357–0.413 on 4 (the switches' −0.006–0.411:
// with the lift-off unload the lifting foot stays on the ground, moving with it, until its
// switch opens, and the deep hand-over dips the hold is for do not occur at these headings,
// docs/campaigns.md).  Asserted: no fall, no halt, S_M > 0.19 (the least measured less twice
// the spread) and ≥ 3 grounded feet on every heading.  Wall time ≈ 1–2 s a walk.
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
  double min_ground_margin = 1.0;
  int min_grounded = 6;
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
      w.min_ground_margin = std::min(w.min_ground_margin, r.ground_margin);
      int grounded = 0;
      for (const auto& l : r.legs) grounded += l.grounded ? 1 : 0;
      w.min_grounded = std::min(w.min_grounded, grounded);
    });
  }
  for (hexplorer::LegNumber n : kLegNumbers) {
    w.holds += sim.leg(n).state().lift_holds.count;
    w.expired += sim.leg(n).state().lift_holds.expired;
  }
  w.halted = sim.halt().halted;
  w.fell = sim.fell();
  w.why = w.halted ? sim.halt().reason : sim.fall_reason();
  std::printf("crab 2 cm/s at %3.0f deg: %.1f s%s%s, min S_M %.3f, min feet %d (grounded: %.3f, %d), %u lift holds "
              "(%u run out)\n",
              heading_deg, sim.time(), w.halted || w.fell ? ": " : "", w.why.c_str(), w.min_margin, w.min_feet,
              w.min_ground_margin, w.min_grounded, w.holds, w.expired);
  return w;
}

TEST(BulletLiftHold, CrabAtTwoCentimetresASecondKeepsSMPositiveOnThreeGroundedFeetOnEveryHeading) {
  for (int k = 0; k < 8; ++k) {
    const double heading = 45.0 * k;
    const Walk w = crab(heading);
    EXPECT_FALSE(w.fell) << heading << " deg: " << w.why;
    EXPECT_FALSE(w.halted) << heading << " deg: " << w.why;
    EXPECT_GE(w.min_grounded, 3) << heading << " deg";
    EXPECT_GT(w.min_ground_margin, 0.19) << heading << " deg";  // 0.326–0.392 measured
  }
}

}  // namespace
