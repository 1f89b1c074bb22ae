// The Bullet backend over the space of commands: crab headings every 15° at 2 mm/s, 1 cm/s
// and the gait's top speed, forward speeds from 2 mm/s, rotation both ways alone and while
// crabbing (the turn campaign's commands).  Every walk: no halt, no fall, S_M > 0 over the
// grounded feet and at least three of them in every row (bullet_command_walks.hpp).  The
// grid holds the commands with a five-leg phase whose lone transfer leg's opposite foot is
// in mid-support (W/9 of the weight, at the contact switch's threshold; docs/simulation.md,
// "Commands walked"), which halt a leg node that takes an open switch for a lost foot; the
// walks are short (10 s, the slowest speeds longer: their first light foot comes later) to
// keep the grid within CI's budget.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "bullet_command_walks.hpp"

namespace {

using hexplorer::bullet::BulletSimulationConfig;
using hexplorer::gait::BodyInputs;
using hexplorer::test::Case;
using hexplorer::test::crab_grid;
using hexplorer::test::expect_walks;

TEST(BulletCommands, CrabEveryFifteenDegreesWalksWithoutHaltAndWithPositiveMargin) {
  expect_walks(crab_grid(0.01, 10.0));
}

TEST(BulletCommands, CrabEveryFifteenDegreesAtTheGaitsTopSpeedWalks) {
  // β ≥ ½ holds up to |v| = U_max (eq. 3.12, no turn): the fastest the brain walks unscaled.
  expect_walks(crab_grid(BulletSimulationConfig{}.u_max, 10.0));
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

TEST(BulletCommands, CrabEveryFifteenDegreesAtTwoMillimetresPerSecondWalks) {
  // As slow as the campaigns go; 20 s, as forward above: the first light foot comes late.
  expect_walks(crab_grid(0.002, 20.0));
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

}  // namespace
