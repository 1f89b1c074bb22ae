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
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "hexplorer/control/leg_fault_policy.hpp"
#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/gait/five_leg_models.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/gait/stability_margin.hpp"
#include "hexplorer/kinematics/kinematics.hpp"
#include "hexplorer/sim/halt.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::sim {

struct KinematicSimulationConfig {
  gait::GaitConfig gait{};
  Start start = Start::kBringUp;  ///< reported only: either way the robot starts standing
  double control_rate = 100.0;  ///< leg controller rate [Hz]
  /// Leg faults at walk times (fault_injection.hpp's kinds): on ideal joints a fault is the
  /// leg's own report of it.  A hip encoder leaves the leg able to lift; every other kind
  /// does not (kinematic_degraded.cpp).
  std::vector<PlantFault> faults;
  control::LegFaultPolicy on_leg_fault = control::LegFaultPolicy::kWalkOn;
  gait::FiveLegConfig five_leg{};
  /// Body speed of the transition's shift and sways, and foot speed of its steps [m/s].
  double transition_speed = 0.01;
};

/// The kinematic simulation's degraded mode (kinematic_degraded.cpp; docs/gait.md, "Walking
/// on five legs"): after a fault that leaves the leg able to lift, the gait stops with every
/// foot down, the five healthy legs step one at a time (the faulty foot still bearing load)
/// to where the shift will carry them onto the five-leg footholds, the body shifts away from
/// the faulty leg along its foot's ray (the hip braked, so the screws alone keep that foot
/// planted), the faulty leg lifts clear and parks, and the five-leg gait resumes with a
/// lift-off guard (wait, sway, or halt).
enum class DegradedPhase { kNone, kStopping, kShifting, kParking, kStepping, kSwaying, kWalking };
const char* degraded_phase_name(DegradedPhase p);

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
  /// The models the gait walks with now: the six-leg ones, or the five-leg plan's once it
  /// walks on five legs (so the app's command-limit line names the five-leg β floor).
  const gait::GaitModels& gait_models() const override { return active_models(); }
  const gait::BrainState& gait_state() const override { return brain_; }
  const gait::LegGaitState& leg_state(LegSlot s) const { return legs_[s.index()]; }
  const RobotModel& robot() const override { return robot_; }
  bool motor_telemetry() const override { return false; }
  bool legs_active_telemetry() const override { return !config_.faults.empty(); }
  bool has_ground() const override { return true; }
  /// world: world_json of the default world (the backend honours none of its settings) and
  /// the start asked for (standing or bring-up: the same here, it starts standing);
  /// legs_active, on_leg_fault, and with a fault: degraded_since, the fault, the five-leg
  /// walk's start and the transition's smallest S_M.
  std::vector<ReportField> report_fields() const override;
  std::string bring_up_plan() const override { return {}; }
  std::string bring_up_summary() const override { return {}; }
  double gait_dt() const { return models_.brain.dt; }
  double foothold_radius() const { return foothold_radius_; }
  DegradedPhase degraded_phase() const { return deg_.phase; }
  int parked_leg() const { return deg_.phase == DegradedPhase::kNone ? 0 : deg_.leg; }
  double degraded_since() const { return deg_.since; }  ///< NaN when never degraded
  double resumed_at() const { return deg_.resumed; }     ///< five-leg walk start, NaN before
  /// The smallest S_M of the transition's lift-offs and sways.
  double transition_min_margin() const { return deg_.min_margin; }
  int sways() const { return deg_.sways; }
  int ring_sense() const { return five_models_.legs[0].parked_sense; }
  const std::array<gait::FiveLegPlan, 6>& five_leg_plans() const { return plans_; }

 private:
  struct Degraded {
    DegradedPhase phase = DegradedPhase::kNone;
    int leg = 0;
    PlantFaultKind kind = PlantFaultKind::kHipEncoder;
    double since = std::numeric_limits<double>::quiet_NaN();
    double resumed = std::numeric_limits<double>::quiet_NaN();
    double theta3_braked = 0.0;
    Eigen::Vector2d dir_B = Eigen::Vector2d::Zero();  ///< body motion of a shift or sway
    Eigen::Vector2d shift_B = Eigen::Vector2d::Zero();  ///< the planned shift, {B} [m]
    double left = 0.0;                                ///< its distance still to go [m]
    DegradedPhase after_sway = DegradedPhase::kNone;
    int sway_for = 0;                                 ///< the leg a sway makes room to lift
    bool second_sway = false;                         ///< its second sway is under way
    Eigen::Vector2d lift_travel = Eigen::Vector2d::Zero();  ///< COM travel over that lift, {W}
    std::array<Eigen::Vector3d, 3> path{};            ///< parking: from, up, park
    double s = 0.0;                                   ///< progress along a path or step
    double length = 0.0;
    std::array<int, 5> order{};
    int step = 0;
    bool stepping = false;
    Eigen::Vector3d from = Eigen::Vector3d::Zero();
    Eigen::Vector2d step_to = Eigen::Vector2d::Zero();
    double min_margin = std::numeric_limits<double>::infinity();
    int sways = 0;
    int waits = 0;  ///< gait ticks a lift waited for the last foot to land
    int wait_run = 0;  ///< consecutive such ticks
  };
  const gait::GaitModels& active_models() const;
  void apply_faults();
  void transition_tick(double dt);
  bool start_step();
  /// A sway before leg `lifted_leg` lifts, then `then`; `second`: the other direction.
  bool start_sway(int lifted_leg, DegradedPhase then, bool second);
  void resume_on_five();
  /// The polygon of the feet on the ground but `without` (0: none), {W}.
  gait::SupportPolygon<double> ground_polygon_without(int without) const;
  /// S_M of the feet on the ground but `without` (0: none), COM on the body axis.
  double margin_without(int without) const;
  /// The smaller S_M of leg j's lift: at its start, and with the COM moved by
  /// `deg_.lift_travel` at its end (the polygon is fixed, the COM moves on a line).
  double lift_margin(int j) const;
  /// Five-leg walk: the lift-off the new φ would cause next tick, held back (φ restored to
  /// `phi_before`) while a sway makes room for it.
  void guard_lift_off(double phi_before);
  /// The lift waits a tick: φ back to `phi_before`, the body and the support feet still.
  void hold_for_a_tick(double phi_before);
  /// A support foot of leg slot k moved by the body's velocity (eq. 3.26) over dt; false on
  /// a kinematics failure.
  bool move_support_foot(std::size_t k, const gait::BodyInputs& I, double dt, bool hip_braked);
  bool place_foot(std::size_t k, const Eigen::Vector3d& p_L);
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
  std::array<gait::FiveLegPlan, 6> plans_{};
  gait::GaitModels five_models_;  ///< the parked leg's plan with the ring sense chosen at the walk's start
  std::vector<bool> fault_applied_;
  Degraded deg_;
};

/// The kinematic backend from the common options (`options.gait`, the faults and the
/// leg-fault policy).
std::unique_ptr<Simulation> make_kinematic_simulation(const RobotModel& robot, const SimulationOptions& options,
                                                      std::string* why);

}  // namespace hexplorer::sim
