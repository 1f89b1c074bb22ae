#pragma once
/// \file kinematic_simulation.hpp
/// The kinematic simulation (thesis §4.2): the brain and six leg nodes of the gait run
/// unchanged on ideal joints.  Each joint achieves exactly what its leg controller
/// commands: a support leg the joint rates J⁻¹ v_foot of eq. 3.26 (+ the height loop),
/// integrated with classical RK4 over each 10 ms control tick with the law re-evaluated
/// at every stage (FK warm-started); a transfer leg the IK of its position target.  The
/// body integrates the filtered command exactly at a fixed height.  So a support foot
/// stays put in the world only if eq. 3.26, the Jacobian and the phase logic are right:
/// nothing here pins it.
#include <array>
#include <functional>
#include <string>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/kinematics.hpp"
#include "hexplorer/sim/halt.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::sim {

struct KinematicSimulationConfig {
  gait::GaitConfig gait{};
  double control_rate = 100.0;  ///< leg controller rate [Hz]
};

class KinematicSimulation {
 public:
  /// Sets up the robot standing with every foot at its workspace centre at the support
  /// height; false with `why` on a bad model or configuration.
  bool init(const RobotModel& robot, const KinematicSimulationConfig& config, std::string* why);

  /// One gait tick: brain step with the raw command, six leg gait steps, the brain's
  /// phase update, then the control ticks up to the next gait tick.  Calls `sink` with a
  /// telemetry row after every control tick.  Does nothing once halted.
  void gait_tick(const gait::BodyInputs& raw, const std::function<void(const TelemetryRow&)>& sink);

  double time() const { return t_; }
  double phi() const { return brain_.phi; }
  double start_phi() const { return phi0_; }
  const BodyPose& pose() const { return pose_; }
  const Halt& halt() const { return halt_; }
  const TelemetryRow& last_row() const { return row_; }
  const gait::GaitModels& gait_models() const { return models_; }
  const gait::LegGaitState& leg_state(int i) const { return legs_[static_cast<std::size_t>(i)]; }
  const RobotModel& robot() const { return robot_; }
  double gait_dt() const { return models_.brain.dt; }
  double foothold_radius() const { return foothold_radius_; }

 private:
  void control_tick(double t_since_broadcast, double dt);
  void fill_row();
  void stop(int leg, const std::string& reason);
  /// Foot k in {W} from the last forward kinematics and the body pose.
  Eigen::Vector3d foot_world(std::size_t k) const;
  /// Whether foot k is on the ground (within the contact tolerance).
  bool in_contact(std::size_t k) const;

  RobotModel robot_;
  KinematicSimulationConfig config_;
  gait::GaitModels models_;
  gait::BrainState brain_;
  std::array<gait::LegGaitState, 6> legs_{};
  std::array<JointCoords, 6> q_{};
  std::array<LegKinematicState, 6> kin_{};
  BodyPose pose_;
  double t_ = 0.0, phi0_ = 0.0;
  double foothold_radius_ = 0.0;
  int control_per_gait_ = 10;
  Halt halt_;
  TelemetryRow row_;
};

}  // namespace hexplorer::sim
