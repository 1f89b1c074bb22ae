#pragma once
/// \file bullet_simulation.hpp
/// The Bullet backend of the simulation: the brain node and six leg nodes
/// (include/hexplorer/control/) run unchanged on BulletLegHardware (the plant's drive,
/// encoder and switch models over the btMultiBody of bullet_world.hpp) through the
/// in-process transport — a control::RobotRuntime whose after-legs hook advances the
/// physics.  Physics at 1 kHz, leg nodes at 100 Hz, brain at 10 Hz.
///
/// A sim::Simulation like PlantSimulation (plant_simulation.hpp: time line, telemetry
/// columns, fault codes and fault injection are the same), with the body in the physics:
///
/// ### Bring-up (`start` = kBringUp; kStanding skips 1–2, see BulletSimulationConfig::start)
///  1. on the stand: the base is held level with the lowest possible foot (the home pose,
///     spring extended) `stand_clearance` above the ground; the brain homes the legs one
///     at a time and stands them in the start pose, as on the plant (with
///     `kinematic_stand`, the legs are posed at the drives' positions without dynamics);
///  2. once the brain walks (zero command), the stand lowers the robot at `lower_speed`
///     until every foot's contact switch has closed, then lets go;
///  3. the robot settles for `settle_time`; the legs are then told to expect ground contact
///     (LegNodeConfig::expect_ground_contact), and the walk's time line starts (t = 0).
/// Rows of the bring-up have t < 0, as on the plant.
///
/// ### Fall detection
/// From the release on: the body origin below `fall_height` above the ground, a tilt over
/// `fall_tilt`, or the body's collider on the ground is a fall: `fell()`, `fall_time()`,
/// `fall_reason()`.  A fall also halts the run (`halt()`, reason "fell: …").
///
/// ### Telemetry (SPEC §7, with the motor columns)
///  - body_*: the base from the physics (body-frame origin, heading about y);
///  - foot{i}_*: the lowest point of the foot's sphere in {W} (on the ground: y = 0);
///  - foot{i}_contact: the foot's contact switch (spring compressed ≥ 1 mm);
///  - leg{i}_L1/L2/theta3: the drives' true positions (the plant's);
///  - stability_margin: of the polygon of the feet in contact, about the projected centre
///    of mass of the whole multibody;
///  - the rest as on the plant.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hexplorer/bullet/bullet_hardware.hpp"
#include "hexplorer/bullet/bullet_world.hpp"
#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/control/leg_node.hpp"
#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/sim/backends.hpp"
#include "hexplorer/sim/fault_injection.hpp"
#include "hexplorer/sim/halt.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::bullet {

/// The gait the physics walks by default, at U_max = 5 cm/s (BulletSimulationConfig::u_max):
/// the overlapped transfer (transfer_trajectory.hpp) with a 35 mm step.  The thesis's three
/// stages drive a foot at ≈ 4 U_max, twice what the screws and the hip give; the overlapped
/// curve peaks at 1.8 U_max horizontally, and 35 mm is the step whose feet clear the ground
/// by ≥ 7.5 mm in every transfer measured (docs/simulation.md, "The transfer at 5 cm/s").
inline gait::GaitConfig physics_gait_config() {
  gait::GaitConfig g;
  g.transfer = gait::overlapped_plan<double>();
  g.step_height = 0.035;
  return g;
}

/// The brain on the physics: the library's defaults but for the five-leg lift guard's margin
/// (BrainNodeConfig::five_leg_lift_margin), 0.2 instead of 0.08.  The guard's S_M puts the
/// centre of mass on the body axis; on five legs the legs (two thirds of the mass) and the
/// parked leg hold it about 7 mm toward the gap, and the far feet of a four-foot support
/// need load enough to keep their contact switches closed (docs/gait.md, "On the node
/// backends"; values tried: docs/tuning.md).
inline control::BrainNodeConfig physics_brain_config() {
  control::BrainNodeConfig b;
  b.five_leg_lift_margin = 0.2;
  return b;
}

struct BulletSimulationConfig {
  gait::GaitConfig gait = physics_gait_config();
  /// Seed, drive parameter ranges and power-on pose.  `support_load` is ignored: the
  /// physics loads the drives.
  plant::PlantConfig plant{};
  /// The library's defaults: the encoder watch's load allowance (LegNodeConfig::
  /// edge_watch_load) covers the drives the physics loads.
  control::LegNodeConfig leg{};
  control::BrainNodeConfig brain = physics_brain_config();
  BulletWorldConfig world{};
  /// Transfer-foot speed U_max for the gait (eq. 3.12) [m/s]; ≤ 0 keeps the robot model's.
  /// The thesis's 5 cm/s (§3.1.3), with physics_gait_config's transfer.
  double u_max = 0.05;
  /// Which open-loop map the legs' feed-forward uses on the ground, from the release on,
  /// until calibrated (plant::ideal_feedforward): the loaded (support) friction or the
  /// unloaded (transfer) one.  Loaded by default: on the ground a leg spends most of its
  /// time in support, where the unloaded map leaves a loaded screw below breakaway.  On the
  /// stand (homing, standing, lowering) the legs hang and their drives are unloaded, so the
  /// legs use the unloaded map there whatever this says (with the loaded map's wider dead
  /// zone a hanging screw limit-cycles about the start pose, never within its arrival
  /// tolerance).
  bool loaded_feedforward = true;
  /// At t = 0 (standing on the ground, settled) the maps are remade with each drive's
  /// standing load from the physics (× `standing_load_factor`) added to its friction (a
  /// self-locking drive's load only resists): what open-loop runs on the ground would
  /// measure, so a standing support screw's PWM clears the breakaway its load adds instead
  /// of sitting just above the unloaded map's dead zone.
  bool standing_load_feedforward = true;
  double standing_load_factor = 1.0;
  bool homing_telemetry = true;    ///< pass the bring-up rows (t < 0) to the sink
  double max_bring_up = 400.0;     ///< [s]
  double stand_clearance = 0.01;   ///< lowest foot above the ground on the stand [m]
  /// Homing on the stand without dynamics (BulletWorld::set_kinematic_stand): ≈ 10× faster
  /// bring-up; the hanging legs' weight then does not load the drives.
  bool kinematic_stand = true;
  double lower_speed = 0.02;       ///< the stand's lowering speed [m/s]
  double settle_time = 1.0;        ///< standing after the release, before t = 0 [s]
  double fall_height = 0.12;       ///< body origin below this above the ground: fell [m]
  double fall_tilt = 0.349065850398866;  ///< tilt over this: fell [rad] (20°)
  std::vector<sim::PlantFault> faults;
  /// The world (sim/world.hpp), every setting honoured: friction → world.foot_friction,
  /// mass scale and payload → world.mass_scale, payload_*, gravity → world.gravity, drive
  /// spread and sensor noise → the plant (sim::plant_config_in).  Absent: these defaults.
  sim::WorldOptions world_settings;
  /// kStanding: no homing, standing or lowering: the drives placed at the start pose, the
  /// robot put down standing on the ground (BulletWorld::place: springs at their static
  /// compression, the body level at expected_standing_height) and released, the nodes set
  /// READY (control::RobotRuntime::assume_standing); then `settle_time` as after a
  /// bring-up, and t = 0.
  sim::Start start = sim::Start::kBringUp;
};

/// What the serial-chain emulation costs: the simulated chain's joints vs the drives'
/// (FK of the plant's screws), sampled at every control tick from the release on.
struct ChainFidelity {
  double max_screw_error = 0.0;  ///< max |L(simulated θ1, θ2) − L_drive| [m]
  double rms_screw_error = 0.0;  ///< [m]
  double max_hip_error = 0.0;    ///< max |θ3 simulated − θ3 drive| [rad]
  double max_foot_error = 0.0;   ///< max |foot(simulated chain) − foot(FK of the drives)| [m]
  long samples = 0;
};

class BulletSimulation final : public sim::Simulation {
 public:
  BulletSimulation();
  ~BulletSimulation();
  BulletSimulation(const BulletSimulation&) = delete;
  BulletSimulation& operator=(const BulletSimulation&) = delete;

  /// Builds plant, physics (robot on the stand), nodes and transport; false with `why`.
  bool init(const RobotModel& robot, const BulletSimulationConfig& config, std::string* why);

  /// Homes, stands, lowers and settles the robot (rows to `sink` if `homing_telemetry`).
  /// True once standing on the ground and walking; false on a halt or timeout.  Idempotent.
  bool bring_up(const std::function<void(const sim::TelemetryRow&)>& sink) override;

  /// One gait period (10 control ticks) with the raw command; `sink` after every tick.
  void gait_tick(const gait::BodyInputs& raw, const std::function<void(const sim::TelemetryRow&)>& sink) override;

  void inject(const sim::PlantFault& f);

  double time() const override;  ///< on the walk's time line [s]
  double phi() const override { return runtime_.brain().gait.phi; }
  double start_phi() const override { return phi0_; }
  bool walking() const override { return walking_; }
  /// Once brought up the nodes keep running (braked) after a halt or a fall.
  bool runs_after_halt() const override { return walking_; }
  const sim::Halt& halt() const override { return halt_; }
  bool fell() const override { return fell_; }
  double fall_time() const override { return fall_time_; }
  const std::string& fall_reason() const override { return fall_reason_; }
  const sim::TelemetryRow& last_row() const override { return row_; }
  double homing_time() const { return homing_time_; }
  double bring_up_time() const { return bring_up_time_; }
  double first_fault_time() const { return runtime_.first_fault_time(); }
  double all_braked_time() const { return runtime_.all_braked_time(); }
  double gait_dt() const { return gait_.brain.dt; }
  const RobotModel& robot() const override { return robot_; }
  const gait::GaitModels& gait_models() const override { return gait_; }
  const gait::BrainState& gait_state() const override { return runtime_.brain().gait; }
  bool motor_telemetry() const override { return true; }
  /// With walk-on and a hip-encoder fault: the brain may park a leg (node_degraded.hpp).
  bool legs_active_telemetry() const override;
  bool has_ground() const override { return true; }
  /// The plant's fields (sim::node_report_fields, with the world), fall_time, fall_reason,
  /// standing_height_expected and the chain fidelity (chain_*).
  std::vector<sim::ReportField> report_fields() const override;
  std::string bring_up_plan() const override;
  std::string bring_up_summary() const override;
  const control::BrainNodeState& brain() const { return runtime_.brain(); }
  const control::LegNode& leg(LegNumber n) const { return runtime_.leg(n); }
  const plant::Plant& plant() const { return *plant_; }
  BulletWorld& world() { return *world_; }
  const BulletWorld& world() const { return *world_; }
  const ChainFidelity& fidelity() const { return fidelity_; }
  /// The standing height the springs predict for the commanded support height: body
  /// origin = −y_support + foot radius + spring extension under an equal share of the
  /// weight carried by the springs [m].
  double expected_standing_height() const;
  /// The spring compression under that share [m].
  double expected_compression() const;

 private:
  void step(const gait::BodyInputs& raw);
  void fill_row();
  void check_fall();

  RobotModel robot_;
  BulletSimulationConfig config_;
  gait::GaitModels gait_;
  std::unique_ptr<plant::Plant> plant_;   ///< outlives the world and the runtime
  std::unique_ptr<BulletWorld> world_;    ///< outlives the runtime (its backends drive it)
  sim::FaultInjector faults_;             ///< outlives the runtime (its transport filters through it)
  control::RobotRuntime runtime_;         ///< the nodes point at its leg models
  std::array<control::LegNodeModel, 6> ground_models_{};  ///< from the release on (loaded_feedforward)
  std::array<LegKinematicState, 6> truth_kin_{};
  hal::Time t_{}, t_walk0_{}, t_fk_{};
  bool initialized_ = false, walking_ = false, bring_up_failed_ = false, released_ = false;
  double phi0_ = 0.0;
  double homing_time_ = 0.0, bring_up_time_ = 0.0;
  bool fell_ = false;
  double fall_time_;
  std::string fall_reason_;
  double screw_sq_sum_ = 0.0;
  ChainFidelity fidelity_;
  sim::Halt halt_;
  sim::TelemetryRow row_;
};

/// The Bullet backend from the common options (gait, seed, U_max, homing telemetry,
/// faults, world, start; the rest BulletSimulationConfig's defaults).
std::unique_ptr<sim::Simulation> make_bullet_simulation(const RobotModel& robot, const sim::SimulationOptions& options,
                                                        std::string* why);

/// The backend "bullet" (sim/backends.hpp): make_bullet_simulation, physics_gait_config and
/// BulletSimulationConfig's U_max.
sim::Backend bullet_backend();

}  // namespace hexplorer::bullet
