// The command grids the Bullet walk does not hold yet: crab every 15° at 2 mm/s and the
// turn campaign's commands, where S_M dips below 0 at a hand-over (a support foot's switch
// open as the next leg lifts; docs/campaigns.md, "The lift hold").  Label slow: CI leaves
// them out; they fail today and measure the open work (ctest -L slow).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "bullet_command_walks.hpp"

namespace {

using hexplorer::gait::BodyInputs;
using hexplorer::test::Case;
using hexplorer::test::crab_grid;
using hexplorer::test::expect_walks;

TEST(BulletCommands, CrabEveryFifteenDegreesAtTwoMillimetresPerSecondWalks) {
  // As slow as the campaigns go; 20 s, as forward below: the first light foot comes late.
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
