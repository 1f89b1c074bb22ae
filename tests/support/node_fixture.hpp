#pragma once
// The robot in one process for the node tests: the shipped URDF, the plant backend (on a
// stand unless told otherwise), and on it the robot runtime (control/robot_runtime.hpp:
// six leg nodes on their HAL components, the brain node, an in-process transport), stepped
// in lock-step at 100 Hz (brain first, then legs 1..6, each 10 ms).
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
#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/hal/hal.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/description/robot_description.hpp"

namespace hexplorer::test {

inline const RobotModel& shipped_robot() {
  static const RobotModel m = [] {
    description::LoadResult r = description::load_robot_model(HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf");
    return r ? *r.model : RobotModel{};
  }();
  return m;
}

/// The plant's own open-loop map (what a perfect sweep would measure).
inline control::LegFeedforward plant_feedforward(const plant::Plant& plant, LegSlot slot, bool loaded = false) {
  return plant::ideal_feedforward(plant, slot, loaded);
}

/// A control::RobotRuntime on the plant with its parts in reach of the tests: the transport
/// (the rig's own, so a test can filter it), the leg models, components and nodes, the
/// brain's state, and the clock `t`, which the rig owns (tests also drive components by
/// hand at `t`).
struct Rig {
  static constexpr hal::Duration kPeriod = control::RobotRuntime::kPeriod;

  RobotModel robot;
  gait::GaitModels gait;
  std::unique_ptr<plant::Plant> plant;
  std::unique_ptr<control::InProcessTransport> tx = std::make_unique<control::InProcessTransport>();
  control::RobotRuntime runtime;  ///< after the plant and the transport: destroyed before them
  const std::array<control::LegNodeModel, 6>& leg_models = runtime.leg_models();
  std::array<hal::LegHardwareComponent*, 6> hw{};  ///< the runtime's, after init
  std::array<control::LegNode*, 6> legs{};         ///< the runtime's, after init
  const control::BrainNodeModel& brain_model = runtime.brain_model();
  control::BrainNodeState& brain = runtime.brain();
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
  std::function<std::unique_ptr<hal::LegHardware>(plant::Plant&, LegSlot slot)> make_hardware;
  /// Optional: run each step at time t before the legs tick, and after (a remote-I/O board
  /// samples before the legs read and applies their commands after they write).
  std::function<void(hal::Time)> before_legs, after_legs;
  /// The brain's configuration (the five-leg policy: on_leg_fault).
  control::BrainNodeConfig brain_config{};

  /// Builds everything; false with the reason.
  bool init(const plant::PlantConfig& pc = {}, const control::LegNodeConfig& lc = {},
            std::string* why = nullptr) {
    runtime.clear();  // its components drive the plant about to be replaced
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
    control::RobotRuntimeConfig rc;
    rc.leg = lc;
    rc.leg.transition_speed = u_max;
    rc.brain = brain_config;
    rc.transport = tx.get();
    rc.hardware = [this](LegSlot slot) {
      return make_hardware ? make_hardware(*plant, slot) : std::make_unique<plant::PlantLegHardware>(*plant, slot);
    };
    rc.feedforward = [this](LegSlot slot) { return plant_feedforward(*plant, slot); };
    rc.before_legs = [this](hal::Time now) {
      if (before_legs) before_legs(now);
    };
    rc.after_legs = [this](hal::Time now) {
      if (after_legs) after_legs(now);
    };
    if (!runtime.init(robot, gait, rc, why)) return false;
    for (LegSlot s : kLegSlots) {
      hw[s.index()] = &runtime.hardware(s.number());
      legs[s.index()] = &runtime.leg(s.number());
    }
    return true;
  }

  control::LegNode& leg(LegNumber n) { return runtime.leg(n); }

  /// 10 ms: the brain, then the six legs.
  void step() {
    t += kPeriod;
    runtime.set_brain_enabled(brain_enabled);
    runtime.step(t, input);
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
