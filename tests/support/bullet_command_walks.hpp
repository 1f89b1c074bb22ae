#pragma once
// Walks of the Bullet backend over lists of commands, as the command-grid tests run them:
// each from a bring-up, for its time or until a halt; every walk must end without a halt or
// a fall, with S_M > 0 over the grounded feet (the robot's support: the ground carries them,
// whatever their switches read; test_bullet_grounded.cpp) and at least three of them in
// every row.  The switches' S_M and count are printed beside.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "bullet_fixture.hpp"
#include "hexplorer/bullet/bullet_simulation.hpp"

namespace hexplorer::test {

using hexplorer::gait::BodyInputs;
using hexplorer::bullet::BulletSimulation;
using hexplorer::sim::TelemetryRow;

struct Case {
  std::string name;
  BodyInputs cmd;
  double seconds;
};

struct Outcome {
  bool halted = false, fell = false;
  std::string why;
  double min_margin = 1e9, min_switch_margin = 1e9;
  int min_feet = 6, min_switch_feet = 6;
  double time = 0.0;
};

inline Outcome run_walk(const Case& c) {
  BulletSimulation sim;
  Outcome o;
  if (const ::testing::AssertionResult up = brought_up(sim, from_home()); !up) {
    o.halted = true;
    o.why = up.message();
    return o;
  }
  while (sim.time() < c.seconds - 1e-9 && !sim.halt().halted)
    sim.gait_tick(c.cmd, [&](const TelemetryRow& r) {
      o.min_margin = std::min(o.min_margin, r.ground_margin);
      o.min_switch_margin = std::min(o.min_switch_margin, r.stability_margin);
      int feet = 0, closed = 0;
      for (const auto& l : r.legs) {
        feet += l.grounded ? 1 : 0;
        closed += l.contact ? 1 : 0;
      }
      o.min_feet = std::min(o.min_feet, feet);
      o.min_switch_feet = std::min(o.min_switch_feet, closed);
    });
  o.halted = sim.halt().halted;
  o.why = sim.halt().reason;
  o.fell = sim.fell();
  o.time = sim.time();
  return o;
}

inline void expect_walks(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const Outcome o = run_walk(c);
    std::printf("%-24s %5.1f s  min S_M %.3f  min feet %d  (switches: %.3f, %d)%s%s\n", c.name.c_str(), o.time,
                o.min_margin, o.min_feet, o.min_switch_margin, o.min_switch_feet, o.halted ? "  halted: " : "",
                o.why.c_str());
    EXPECT_FALSE(o.halted) << c.name << ": " << o.why;
    EXPECT_FALSE(o.fell) << c.name;
    EXPECT_GT(o.min_margin, 0.0) << c.name;
    EXPECT_GE(o.min_feet, 3) << c.name;
  }
}

/// Crab every 15° at `speed` for `seconds`.
inline std::vector<Case> crab_grid(double speed, double seconds) {
  std::vector<Case> cases;
  for (int h = 0; h < 360; h += 15) {
    const double a = h * std::numbers::pi / 180.0;
    cases.push_back({"crab " + std::to_string(h) + " at " + std::to_string(speed),
                     BodyInputs{speed * std::cos(a), speed * std::sin(a), 0.0, 0.0}, seconds});
  }
  return cases;
}

}  // namespace hexplorer::test
