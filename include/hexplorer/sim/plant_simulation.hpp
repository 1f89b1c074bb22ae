#pragma once
/// \file plant_simulation.hpp
/// The plant backend of the simulation: the brain node and six leg nodes
/// (include/hexplorer/control/) run unchanged on the plant (include/hexplorer/plant/plant.hpp:
/// PWM-driven motor, gearbox, encoder and switch models) through the in-process transport,
/// with the body ON A STAND — the thesis's "swimming" (§5.4): every leg unloaded, no foot
/// ever touches the ground, so no body motion results.
///
/// A `Simulation` (simulation.hpp): `init` from a RobotModel and a configuration,
/// `gait_tick` advances one gait period (10 control ticks of 10 ms: brain first, then legs
/// 1..6) with the raw command and calls the telemetry sink after every control tick;
/// `time()`, `phi()`, `halt()`.
///
/// ### Bring-up and the time line
/// Before the walk, the brain homes the legs ONE AT A TIME (§2.2.4, §5.1) and stands them
/// in the start pose (the CWV centre at the support height, the kinematic simulation's
/// initial pose); `bring_up` runs that (the first `gait_tick` calls it).  That is simulated
/// time: `homing_time()` (Σ of the legs' homing durations, HomeResultMsg::duration) and
/// `bring_up_time()` (power-on until the brain walks: homing, the hand-overs between legs,
/// standing).  The time line of every public figure, telemetry row included, is the WALK's:
/// t = 0 at the brain's first gait broadcast, the instant the kinematic simulation starts
/// at; bring-up rows have t in [−bring_up_time(), 0).  With `homing_telemetry` false they
/// are not passed to the sink.  Injected fault times are on the same line (seconds after
/// the walk starts).
///
/// ### Telemetry (SPEC §7, WITH the motor columns)
///  - body on a stand: the body frame is fixed, {B} = {W} shifted up by −y_support (body_x,
///    body_z, body_yaw = 0, body_y = −y_support), so foot{i}_* in {W} are the body-fixed
///    foot positions (a world frame whose origin is on the ground under the body);
///  - foot{i}_*, leg{i}_L1/L2/theta3: the TRUE joint positions (the plant's, hip = the
///    axle after the backlash) and forward kinematics of them — what the leg did, not what
///    its controller believes;
///  - foot{i}_contact: the plant's contact switch: always 0 on the stand;
///  - leg{i}_support, leg{i}_phase: the leg node's gait phase (support/transfer, φ_Li);
///  - stability_margin: of the support polygon of the legs the GAIT has in support (the
///    margin the robot would have on the ground; on the stand nothing is supported);
///  - phi, beta, alpha, cmd_*: the brain node's gait state (filtered, scaled command);
///  - leg{i}_pwm1..3: the duties the plant applies {L1, L2, hip}; leg{i}_brake: 1 when the
///    leg's motors are held (commanded brake, or the E-stop latch);
///  - leg{i}_fault: the leg node's fault code, the number of control::FaultReason
///    (messages.hpp), set while the leg is FAULTED, or HALTED on its own account:
///        0 none (also: halted on the brain's order — the cause is the faulted leg's code,
///          and the report's halt_reason)
///        1 E-stop latched             2 limit switch outside homing
///        3 encoder (count frozen while driven)
///        4 kinematics (Newton / Jacobian / IK)   5 contact lost in support
///        6 homing timeout             7 homing inconsistent (hip span)
///        8 hardware (HAL) error       9 brain silent (the leg halted itself)
///    (10 leg silent and 11 leg no answer are the brain's reasons: they appear in the
///    report's halt_reason, never in a leg column.)
///
/// ### Fault injection (`PlantFault`, `--inject-fault T:LEG:KIND`: fault_injection.hpp)
/// A fault halts the robot through the nodes' own logic (nothing here halts it).
///
/// The nodes, their components and the transport are a control::RobotRuntime on the
/// plant's PlantLegHardware; this class adds the plant, the stand, the bring-up, the
/// injected faults and the telemetry.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/control/leg_node.hpp"
#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/sim/fault_injection.hpp"
#include "hexplorer/sim/halt.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/telemetry.hpp"
#include "hexplorer/sim/world.hpp"

namespace hexplorer::sim {

struct PlantSimulationConfig {
  gait::GaitConfig gait{};
  plant::PlantConfig plant{};        ///< seed, drive parameter ranges, power-on pose
  control::LegNodeConfig leg{};
  control::BrainNodeConfig brain{};
  /// Transfer-foot speed U_max for the gait (eq. 3.12) [m/s]; ≤ 0 keeps the robot model's.
  /// Default 2.5 cm/s: the drives reach 5 cm/s at the foot, but the gait's three-stage
  /// transfer peaks at ≈ 2.5 U_max (horizontal move in 40 % of the transfer, the 40 mm lift
  /// in 30 %), so at the thesis's 5 cm/s transfers fall short and the phase runs away (§5.4).
  double u_max = 0.025;
  bool homing_telemetry = true;  ///< pass the bring-up rows (t < 0) to the sink
  double max_bring_up = 400.0;   ///< give up bringing up after this [s] (the brain's own timeouts fire first)
  std::vector<PlantFault> faults;
  /// The world (world.hpp): the plant honours the drive spread and the sensor noise; with
  /// the body on a stand it refuses friction, mass scale, payload and gravity.
  WorldOptions world_settings;
  /// kStanding: no homing and standing — the drives placed at the start pose and the nodes
  /// set READY (standing_start.hpp, RobotRuntime::assume_standing); the walk starts at the
  /// first control tick.
  Start start = Start::kBringUp;
};

class PlantSimulation final : public Simulation {
 public:
  PlantSimulation();
  ~PlantSimulation();
  PlantSimulation(const PlantSimulation&) = delete;
  PlantSimulation& operator=(const PlantSimulation&) = delete;

  /// Builds the plant (legs at their power-on pose, on the stand), the nodes and the
  /// transport; false with `why` on a bad model or configuration.
  bool init(const RobotModel& robot, const PlantSimulationConfig& config, std::string* why);

  /// Homes (one leg at a time) and stands the robot until the brain walks; rows to `sink`
  /// if `homing_telemetry`.  True once walking; false when the brain halted (see `halt()`)
  /// or `max_bring_up` passed.  Idempotent.
  bool bring_up(const std::function<void(const TelemetryRow&)>& sink) override;

  /// One gait period (10 control ticks) with the raw command; `sink` after every control
  /// tick.  Brings up first if needed.  After a halt the nodes keep running (braked): the
  /// telemetry shows what a halted robot does.
  void gait_tick(const gait::BodyInputs& raw, const std::function<void(const TelemetryRow&)>& sink) override;

  /// Injects `f` now (ignores f.time).
  void inject(const PlantFault& f);

  double time() const override;  ///< on the walk's time line [s]
  double phi() const override { return runtime_.brain().gait.phi; }
  double start_phi() const override { return phi0_; }
  bool walking() const override { return walking_; }
  /// Once brought up the nodes keep running (braked) after a halt.
  bool runs_after_halt() const override { return walking_; }
  const Halt& halt() const override { return halt_; }
  bool fell() const override { return false; }  ///< on the stand: never
  double fall_time() const override;
  const std::string& fall_reason() const override;
  const TelemetryRow& last_row() const override { return row_; }
  double homing_time() const { return homing_time_; }
  double bring_up_time() const { return bring_up_time_; }
  /// Walk time of the first leg entering FAULTED (NaN if none).
  double first_fault_time() const { return runtime_.first_fault_time(); }
  /// Walk time from which every motor of all six legs has been braked without a break
  /// (NaN while some motor runs).
  double all_braked_time() const { return runtime_.all_braked_time(); }
  double gait_dt() const { return gait_.brain.dt; }
  const RobotModel& robot() const override { return robot_; }
  const gait::GaitModels& gait_models() const override { return gait_; }
  const gait::BrainState& gait_state() const override { return runtime_.brain().gait; }
  bool motor_telemetry() const override { return true; }
  /// With walk-on and a hip-encoder fault: the brain may park a leg (node_degraded.hpp).
  bool legs_active_telemetry() const override;
  bool has_ground() const override { return false; }
  /// seed, u_max, homing_time, bring_up_time, first_fault_time, all_braked_time,
  /// injected_faults, world (world_json).
  std::vector<ReportField> report_fields() const override;
  std::string bring_up_plan() const override;
  std::string bring_up_summary() const override;
  const control::BrainNodeState& brain() const { return runtime_.brain(); }
  const control::LegNode& leg(LegNumber n) const { return runtime_.leg(n); }
  const plant::Plant& plant() const { return *plant_; }

 private:
  void step(const gait::BodyInputs& raw);
  void fill_row();

  RobotModel robot_;
  PlantSimulationConfig config_;
  gait::GaitModels gait_;
  std::unique_ptr<plant::Plant> plant_;  ///< outlives the runtime (its components brake it)
  FaultInjector faults_;  ///< outlives the runtime (its transport filters through it)
  control::RobotRuntime runtime_;
  std::array<LegKinematicState, 6> truth_kin_{};
  hal::Time t_{};          ///< HAL time since power-on
  hal::Time t_walk0_{};    ///< HAL time of the first broadcast
  hal::Time t_fk_{};       ///< HAL time of the last truth FK (fill_row)
  bool initialized_ = false, walking_ = false, bring_up_failed_ = false;
  double phi0_ = 0.0;
  double homing_time_ = 0.0, bring_up_time_ = 0.0;
  Halt halt_;
  TelemetryRow row_;
};

/// The plant backend from the common options (gait, seed, U_max, homing telemetry, faults,
/// world, start; the rest PlantSimulationConfig's defaults).
std::unique_ptr<Simulation> make_plant_simulation(const RobotModel& robot, const SimulationOptions& options,
                                                  std::string* why);

}  // namespace hexplorer::sim
