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
#include <memory>
#include <string>
#include <vector>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/kinematics.hpp"
#include "hexplorer/sim/halt.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::sim {

struct KinematicSimulationConfig {
  gait::GaitConfig gait{};
  Start start = Start::kBringUp;  ///< reported only: either way the robot starts standing
  double control_rate = 100.0;  ///< leg controller rate [Hz]
};

/// As a `Simulation`: nothing to bring up (it walks from t = 0), no motor columns, no
/// report fields of its own; it never falls and stops at a halt.
class KinematicSimulation final : public Simulation {
 public:
  /// Sets up the robot standing with every foot at its workspace centre at the support
  /// height; false with `why` on a bad model or configuration.
  bool init(const RobotModel& robot, const KinematicSimulationConfig& config, std::string* why);

  /// One gait tick: brain step with the raw command, six leg gait steps, the brain's
  /// phase update, then the control ticks up to the next gait tick.  Calls `sink` with a
  /// telemetry row after every control tick.  Does nothing once halted.
  void gait_tick(const gait::BodyInputs& raw, const std::function<void(const TelemetryRow&)>& sink) override;

  /// Nothing to do: the robot stands in the start pose from `init` on.  True.
  bool bring_up(const TelemetrySink&) override { return true; }
  double time() const override { return t_; }
  double phi() const override { return brain_.phi; }
  double start_phi() const override { return phi0_; }
  bool walking() const override { return true; }
  bool runs_after_halt() const override { return false; }
  const BodyPose& pose() const { return pose_; }
  const Halt& halt() const override { return halt_; }
  bool fell() const override { return false; }
  double fall_time() const override;
  const std::string& fall_reason() const override;
  const TelemetryRow& last_row() const override { return row_; }
  const gait::GaitModels& gait_models() const override { return models_; }
  const gait::BrainState& gait_state() const override { return brain_; }
  const gait::LegGaitState& leg_state(LegSlot s) const { return legs_[s.index()]; }
  const RobotModel& robot() const override { return robot_; }
  bool motor_telemetry() const override { return false; }
  bool has_ground() const override { return true; }
  /// world: world_json of the default world (the backend honours none of its settings) and
  /// the start asked for (standing or bring-up: the same here, it starts standing).
  std::vector<ReportField> report_fields() const override;
  std::string bring_up_plan() const override { return {}; }
  std::string bring_up_summary() const override { return {}; }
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

/// The kinematic backend from the common options (`options.gait`; faults are refused:
/// ideal joints have no encoders, switches or transport to break).
std::unique_ptr<Simulation> make_kinematic_simulation(const RobotModel& robot, const SimulationOptions& options,
                                                      std::string* why);

}  // namespace hexplorer::sim
