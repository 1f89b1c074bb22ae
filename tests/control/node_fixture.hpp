#pragma once
// The robot in one process for the node tests and the bench: the shipped URDF, the plant
// backend (on a stand unless told otherwise), six leg nodes on their HAL components, the
// brain node and an in-process transport, stepped in lock-step at 100 Hz
// (brain first, then legs 1..6, each 10 ms).
//
// Feed-forward maps: DERIVED FROM THE PLANT'S OWN PARAMETERS (JointParams::breakaway_duty
// and ::steady_speed, unloaded: the legs swim), i.e. what a perfect open-loop sweep
// (§5.2.1) of each joint would measure — five knots per branch.
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/control/leg_node.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/hal/hal.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/description/robot_description.hpp"

namespace hexplorer::test {

#ifndef HEXPLORER_NODE_FIXTURE_MODEL
#define HEXPLORER_NODE_FIXTURE_MODEL HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf"
#endif

inline const RobotModel& shipped_robot() {
  static const RobotModel m = [] {
    description::LoadResult r = description::load_robot_model(HEXPLORER_NODE_FIXTURE_MODEL);
    return r ? *r.model : RobotModel{};
  }();
  return m;
}

/// The plant's own open-loop map (what a perfect sweep would measure).
inline control::LegFeedforward plant_feedforward(const plant::Plant& plant, int slot, bool loaded = false) {
  return plant::ideal_feedforward(plant, slot, loaded);
}

struct Rig {
  static constexpr hal::Duration kPeriod = std::chrono::milliseconds(10);

  RobotModel robot;
  gait::GaitModels gait;
  std::unique_ptr<plant::Plant> plant;
  std::unique_ptr<control::InProcessTransport> tx = std::make_unique<control::InProcessTransport>();
  std::array<control::LegNodeModel, 6> leg_models{};
  std::array<std::unique_ptr<hal::LegHardwareComponent>, 6> hw{};
  std::array<std::unique_ptr<control::LegNode>, 6> legs{};
  control::BrainNodeModel brain_model;
  control::BrainNodeState brain;
  gait::BodyInputs input{};
  hal::Time t{};
  bool brain_enabled = true;
  /// Transfer-foot speed U_max for the gait (eq. 3.12) [m/s].  The shipped drives reach the
  /// thesis's 5 cm/s at the foot in every direction (80 mm/s screws, 0.8 rad/s hip), but
  /// the gait's three-stage transfer (§5.2.2) moves the foot horizontally in 40 % of the
  /// transfer and lifts 40 mm in 30 % of it, so its peak speeds are ≈ 2.5 U_max: at
  /// 5 cm/s no drive of this size keeps up, transfers fall short and the phase runs away
  /// (the thesis's own §5.4 symptom).  The rig asks for 2.5 cm/s (peaks ≈ 6 cm/s).
  double u_max = 0.025;
  /// Optional: the HAL backend of slot `slot` (default: the plant's own PlantLegHardware);
  /// tests wrap the plant's to fake a sensor (ground contact, a count glitch).
  std::function<std::unique_ptr<hal::LegHardware>(plant::Plant&, int slot)> make_hardware;
  /// Optional: run each step at time t before the legs tick, and after (a remote-I/O board
  /// samples before the legs read and applies their commands after they write).
  std::function<void(hal::Time)> before_legs, after_legs;

  /// Builds everything; false with the reason.
  bool init(const plant::PlantConfig& pc = {}, const control::LegNodeConfig& lc = {},
            std::string* why = nullptr) {
    robot = shipped_robot();
    if (robot.legs[0].index == 0) {
      if (why) *why = "could not load the shipped URDF";
      return false;
    }
    robot.u_max = u_max;
    if (!gait::make_gait_models(robot, gait::GaitConfig{}, gait, why)) return false;
    plant = plant::Plant::create(robot, pc, why);
    if (!plant) return false;
    plant->set_on_stand();
    for (int i = 0; i < 6; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (robot.legs[k].index != i + 1) {
        if (why) *why = "leg slots are not in thesis order";
        return false;
      }
      if (!control::make_leg_node_model(robot.legs[k], gait.legs[k], plant_feedforward(*plant, i), lc,
                                        leg_models[k], why))
        return false;
      hw[k] = std::make_unique<hal::LegHardwareComponent>(
          make_hardware ? make_hardware(*plant, i) : std::make_unique<plant::PlantLegHardware>(*plant, i));
      if (hw[k]->configure() != hal::LifecycleState::kInactive || hw[k]->activate() != hal::LifecycleState::kActive) {
        if (why) *why = std::string(hw[k]->last_error());
        return false;
      }
      legs[k] = std::make_unique<control::LegNode>(leg_models[k], *hw[k], *tx);
    }
    brain_model.brain = gait.brain;
    control::brain_node_reset(brain_model, brain);
    return true;
  }

  control::LegNode& leg(int index) { return *legs[static_cast<std::size_t>(index - 1)]; }

  /// 10 ms: the brain, then the six legs.
  void step() {
    t += kPeriod;
    if (before_legs) before_legs(t);
    if (brain_enabled) control::brain_node_update(brain_model, brain, t, input, *tx);
    for (auto& l : legs) l->tick(t, kPeriod);
    if (after_legs) after_legs(t);
  }

  /// Steps until `pred()` or `seconds` pass; true when `pred()` held.
  template <typename Pred>
  bool run_until(Pred pred, double seconds) {
    const int n = static_cast<int>(std::lround(seconds / 0.01));
    for (int k = 0; k < n; ++k) {
      if (pred()) return true;
      step();
    }
    return pred();
  }

  double now() const { return hal::to_seconds(t); }

  bool all_legs(control::LegMode m) const {
    for (const auto& l : legs)
      if (l->state().mode != m) return false;
    return true;
  }
};

}  // namespace hexplorer::test

namespace hexplorer::test {

/// Homes, stands and starts walking with input `vx` [m/s]; true once the brain walks.
inline bool bring_up_walking(Rig& rig, double vx, double max_seconds = 300.0) {
  rig.input = gait::BodyInputs{vx, 0.0, 0.0, 0.0};
  control::brain_node_request_home(rig.brain);
  control::brain_node_request_walk(rig.brain);
  return rig.run_until([&] { return rig.brain.mode == control::BrainMode::kWalking ||
                                    rig.brain.mode == control::BrainMode::kHalted; },
                       max_seconds) &&
         rig.brain.mode == control::BrainMode::kWalking;
}

}  // namespace hexplorer::test
