#pragma once
// The Bullet tests' set-up: a configuration from the home power-on pose (a shorter homing
// than a random pose) without the bring-up rows, and a simulation on the shipped model
// brought up to walking, with the reason when it is not.
#include <string>

#include <gtest/gtest.h>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "shipped_model.hpp"

namespace hexplorer::test {

/// `c` (the physics defaults unless given) with the home power-on pose and no bring-up rows.
inline bullet::BulletSimulationConfig from_home(bullet::BulletSimulationConfig c = {}) {
  c.plant.initial_pose = plant::InitialPose::kHome;
  c.homing_telemetry = false;
  return c;
}

/// `sim` made from `c` on the shipped model and brought up to walking; the failure names
/// the init's reason or the bring-up's halt.
inline ::testing::AssertionResult brought_up(bullet::BulletSimulation& sim, const bullet::BulletSimulationConfig& c) {
  std::string why;
  if (!sim.init(shipped_robot(), c, &why)) return ::testing::AssertionFailure() << "init: " << why;
  if (!sim.bring_up(nullptr)) return ::testing::AssertionFailure() << "bring-up halted: " << sim.halt().reason;
  return ::testing::AssertionSuccess();
}

}  // namespace hexplorer::test
