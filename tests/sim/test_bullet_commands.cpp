// The Bullet backend over the space of commands: crab headings every 15° at 2 mm/s, 1 cm/s
// and the gait's top speed, forward speeds from 2 mm/s, rotation both ways alone and while
// crabbing.  Every walk: no halt, no fall, S_M > 0 over the feet whose switch is closed and
// at least three of them down in every row.  The grid holds the commands with a five-leg
// phase whose lone transfer leg's opposite foot is in mid-support (W/9 of the weight, at the
// contact switch's threshold; docs/simulation.md, "Commands walked"), which halt a leg node
// that takes an open switch for a lost foot; the walks are short (10 s, the slowest speeds
// longer: their first light foot comes later) to keep the grid within CI's budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "bullet_fixture.hpp"
#include "hexplorer/bullet/bullet_simulation.hpp"

namespace {

using hexplorer::gait::BodyInputs;
using hexplorer::bullet::BulletSimulation;
using hexplorer::bullet::BulletSimulationConfig;
using hexplorer::sim::TelemetryRow;

struct Case {
  std::string name;
  BodyInputs cmd;
  double seconds;
};

struct Outcome {
  bool halted = false, fell = false;
  std::string why;
  double min_margin = 1e9;
  int min_feet = 6;
  double time = 0.0;
};

Outcome run(const Case& c) {
  BulletSimulation sim;
  Outcome o;
  if (const ::testing::AssertionResult up = hexplorer::test::brought_up(sim, hexplorer::test::from_home()); !up) {
    o.halted = true;
    o.why = up.message();
    return o;
  }
  while (sim.time() < c.seconds - 1e-9 && !sim.halt().halted)
    sim.gait_tick(c.cmd, [&](const TelemetryRow& r) {
      o.min_margin = std::min(o.min_margin, r.stability_margin);
      int feet = 0;
      for (const auto& l : r.legs) feet += l.contact ? 1 : 0;
      o.min_feet = std::min(o.min_feet, feet);
    });
  o.halted = sim.halt().halted;
  o.why = sim.halt().reason;
  o.fell = sim.fell();
  o.time = sim.time();
  return o;
}

void expect_walks(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const Outcome o = run(c);
    std::printf("%-24s %5.1f s  min S_M %.3f  min feet %d%s%s\n", c.name.c_str(), o.time, o.min_margin, o.min_feet,
                o.halted ? "  halted: " : "", o.why.c_str());
    EXPECT_FALSE(o.halted) << c.name << ": " << o.why;
    EXPECT_FALSE(o.fell) << c.name;
    EXPECT_GT(o.min_margin, 0.0) << c.name;
    EXPECT_GE(o.min_feet, 3) << c.name;
  }
}

/// Crab every 15° at `speed` for `seconds`.
std::vector<Case> crab_grid(double speed, double seconds) {
  std::vector<Case> cases;
  for (int h = 0; h < 360; h += 15) {
    const double a = h * std::numbers::pi / 180.0;
    cases.push_back({"crab " + std::to_string(h) + " at " + std::to_string(speed),
                     BodyInputs{speed * std::cos(a), speed * std::sin(a), 0.0, 0.0}, seconds});
  }
  return cases;
}

TEST(BulletCommands, CrabEveryFifteenDegreesWalksWithoutHaltAndWithPositiveMargin) {
  expect_walks(crab_grid(0.01, 10.0));
}

TEST(BulletCommands, CrabEveryFifteenDegreesAtTwoMillimetresPerSecondWalks) {
  // As slow as the campaigns go; 20 s, as forward below: the first light foot comes late.
  expect_walks(crab_grid(0.002, 20.0));
}

TEST(BulletCommands, CrabEveryFifteenDegreesAtTheGaitsTopSpeedWalks) {
  // β ≥ ½ holds up to |v| = U_max (eq. 3.12, no turn): the fastest the brain walks unscaled.
  expect_walks(crab_grid(BulletSimulationConfig{}.u_max, 10.0));
}

TEST(BulletCommands, TurnsBothWaysAloneAndWhileCrabbingOnFourHeadingsWalk) {
  // The turn campaign's commands (docs/campaigns.md), 10 s each: ±0.05 and ±0.15 rad/s in
  // place and with 1 cm/s on 0°, 90°, 180° and 270°.
  std::vector<Case> cases;
  for (const double wy : {-0.15, -0.05, 0.05, 0.15}) {
    cases.push_back({"yaw " + std::to_string(wy), BodyInputs{0.0, 0.0, wy, 0.0}, 10.0});
    for (int h = 0; h < 360; h += 90) {
      const double a = h * std::numbers::pi / 180.0;
      cases.push_back({"crab " + std::to_string(h) + " yaw " + std::to_string(wy),
                       BodyInputs{0.01 * std::cos(a), 0.01 * std::sin(a), wy, 0.0}, 10.0});
    }
  }
  expect_walks(cases);
}

TEST(BulletCommands, ForwardFromTwoMillimetresPerSecondToTheGaitLimitWalks) {
  expect_walks({{"forward 0.002", BodyInputs{0.002, 0.0, 0.0, 0.0}, 20.0},
                {"forward 0.005", BodyInputs{0.005, 0.0, 0.0, 0.0}, 12.0},
                {"forward 0.015", BodyInputs{0.015, 0.0, 0.0, 0.0}, 10.0},
                {"forward 0.02", BodyInputs{0.02, 0.0, 0.0, 0.0}, 10.0},
                {"forward 0.03", BodyInputs{0.03, 0.0, 0.0, 0.0}, 10.0}});
}

TEST(BulletCommands, RotationBothWaysAndACombinedMotionWalk) {
  expect_walks({{"yaw +0.1", BodyInputs{0.0, 0.0, 0.1, 0.0}, 10.0},
                {"yaw -0.1", BodyInputs{0.0, 0.0, -0.1, 0.0}, 10.0},
                {"135 deg, -0.1", BodyInputs{-0.00707, 0.00707, -0.1, 0.0}, 10.0}});
}

}  // namespace
