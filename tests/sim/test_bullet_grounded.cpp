// The robot's own support on the physics: a foot is grounded when the ground pushes it up
// by more than twice its own weight, whatever its switch reads (the switch closes only at
// 5 N of preload plus 1 mm of spring, 7.5 N), and the ground S_M is over the grounded feet.
// Over crab walks at 2 cm/s on headings where the switches' S_M dips through a hand-over
// (docs/simulation.md, "Commands walked": the BulletCommands paragraph), at every control tick:
//  - a closed switch is a grounded foot (its spring carries ≥ 7.5 N, the ground under it);
//  - a foot whose sphere is more than 2 mm above the ground is not grounded;
//  - the ground S_M is at least the switches' (its polygon holds theirs);
//  - some feet carry the robot with their switch open (else the two measures are one);
//  - the ground S_M stays above 0.3, with at least 4 feet grounded: measured 0.376–0.381
//    and 4 feet on these three headings, seed 1, standing start, 15 s (the switches' S_M
//    down to −0.372 … −0.385 on the same walks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/sim/backends.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

TEST(BulletGrounded, AGroundedFootIsOneTheGroundCarriesAndTheGroundMarginHoldsThroughSwitchDips) {
  for (const int heading : {45, 165, 285}) {
    // The physics backend as hexplorer-sim runs it: its gait and U_max.
    const sim::Backend b = bullet::bullet_backend();
    sim::SimulationOptions o;
    o.gait = b.gait;
    o.u_max = b.u_max;
    o.seed = 1;
    o.start = sim::Start::kStanding;
    o.homing_telemetry = false;
    std::string why;
    const std::unique_ptr<sim::Simulation> s = bullet::make_bullet_simulation(test::shipped_robot(), o, &why);
    ASSERT_TRUE(s) << why;
    const double a = heading * std::numbers::pi / 180.0;
    const gait::BodyInputs cmd{0.02 * std::cos(a), 0.02 * std::sin(a), 0.0, 0.0};
    long rows = 0, light = 0, closed_not_grounded = 0, air_grounded = 0, below = 0;
    double min_ground = 1e9, min_switch = 1e9;
    int min_grounded = 6;
    const auto check = [&](const sim::TelemetryRow& r) {
      if (r.t < 0.0) return;
      ++rows;
      int grounded = 0;
      for (const sim::LegTelemetry& l : r.legs) {
        grounded += l.grounded ? 1 : 0;
        if (l.contact && !l.grounded) ++closed_not_grounded;
        if (l.foot_W.y() > 0.002 && l.grounded) ++air_grounded;
        if (l.grounded && !l.contact) ++light;
      }
      if (r.ground_margin < r.stability_margin - 1e-12) ++below;
      min_ground = std::min(min_ground, r.ground_margin);
      min_switch = std::min(min_switch, r.stability_margin);
      min_grounded = std::min(min_grounded, grounded);
    };
    ASSERT_TRUE(s->bring_up(check)) << s->halt().reason;
    while (s->time() + 1e-9 < 15.0 && !s->halt().halted) s->gait_tick(cmd, check);
    std::printf("crab 2 cm/s at %3d deg: %ld rows, ground S_M %.3f (switches %.3f), %d feet grounded at least, "
                "%ld foot-rows grounded with the switch open\n",
                heading, rows, min_ground, min_switch, min_grounded, light);
    ASSERT_FALSE(s->halt().halted) << heading << ": " << s->halt().reason;
    EXPECT_EQ(closed_not_grounded, 0) << heading;
    EXPECT_EQ(air_grounded, 0) << heading;
    EXPECT_EQ(below, 0) << heading;
    EXPECT_GT(light, 0) << heading;
    EXPECT_GT(min_ground, 0.3) << heading;
    EXPECT_GE(min_grounded, 4) << heading;
  }
}

}  // namespace
}  // namespace hexplorer
