#pragma once
/// \file simulation.hpp
/// `Simulation`: the one interface of the simulated robot, whatever the backend
/// (kinematic_simulation.hpp: ideal joints; plant_simulation.hpp: the nodes on the plant's
/// motor models, body on a stand; bullet/bullet_simulation.hpp: the nodes on the drives
/// inside a Bullet multibody on the ground).  The apps, campaigns and bindings drive it:
///
///     std::unique_ptr<Simulation> s = make_plant_simulation(robot, options, &why);
///     s->bring_up(sink);                        // homing, standing (rows with t < 0)
///     while (s->time() < T && !s->halt().halted) s->gait_tick(schedule.at(s->time()), sink);
///
/// Every backend has the same time line (t = 0 at the walk's first gait broadcast; the
/// bring-up's rows before it), the same telemetry rows (telemetry.hpp; the motor columns
/// when `motor_telemetry()`), the same `Halt`, and adds its own report fields.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hexplorer/control/leg_fault_policy.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/sim/fault_injection.hpp"
#include "hexplorer/sim/halt.hpp"
#include "hexplorer/sim/telemetry.hpp"
#include "hexplorer/sim/world.hpp"

namespace hexplorer::sim {

using TelemetrySink = std::function<void(const TelemetryRow&)>;

/// One backend-specific entry of a run's report: its key and its value as JSON text.
struct ReportField {
  std::string key;
  std::string json;
};

/// `v` as a JSON number (shortest round trip), or null when not finite.
std::string json_number(double v);
/// `s` as a JSON string (quotes, backslashes and control characters escaped).
std::string json_string(std::string_view s);

class Simulation {
 public:
  virtual ~Simulation() = default;

  /// Brings the robot to walking (homing, standing, ...; rows to `sink`, t < 0).  True once
  /// walking; false when the bring-up halted (see `halt()`).  Idempotent.
  virtual bool bring_up(const TelemetrySink& sink) = 0;
  /// One gait period with the raw command `raw`; `sink` after every control tick.
  virtual void gait_tick(const gait::BodyInputs& raw, const TelemetrySink& sink) = 0;

  virtual double time() const = 0;       ///< on the walk's time line [s]
  virtual double phi() const = 0;        ///< the brain's gait phase φ
  virtual double start_phi() const = 0;  ///< φ at t = 0
  virtual bool walking() const = 0;      ///< brought up (stays true after a halt)
  /// After a halt the run goes on (the nodes keep running braked); false: `gait_tick` does
  /// nothing once halted.
  virtual bool runs_after_halt() const = 0;
  virtual const Halt& halt() const = 0;
  virtual bool fell() const = 0;
  virtual double fall_time() const = 0;  ///< NaN if it never fell
  virtual const std::string& fall_reason() const = 0;
  virtual const TelemetryRow& last_row() const = 0;
  virtual const RobotModel& robot() const = 0;  ///< the model the run uses (its U_max)
  virtual const gait::GaitModels& gait_models() const = 0;
  /// The brain's gait state after the last gait tick: β, the broadcast command, and the
  /// scales it applied to the filtered command — `input_scale` so that β ≥ β_min (eq. 3.12
  /// with the tripod's floor, §3.1.1; 1: none) and `governor_scale` (brain_collect; 1: none).
  virtual const gait::BrainState& gait_state() const = 0;
  /// The telemetry has the motor columns (pwm, brake, fault).
  virtual bool motor_telemetry() const = 0;
  /// The telemetry has the legs_active and parked_leg columns: the backend can walk on five
  /// legs and the run injects faults (kinematic).
  virtual bool legs_active_telemetry() const { return false; }
  /// The feet meet a ground: foot{i}_contact is physical (kinematic, Bullet), not always 0
  /// as for a robot on a stand (plant).
  virtual bool has_ground() const = 0;
  /// The backend's own report fields (seed, bring-up times, injected faults, ...).
  virtual std::vector<ReportField> report_fields() const = 0;
  /// What `bring_up` does and what it took, for progress output (empty: nothing to say).
  virtual std::string bring_up_plan() const = 0;
  virtual std::string bring_up_summary() const = 0;

 protected:
  Simulation() = default;
  Simulation(const Simulation&) = default;
  Simulation& operator=(const Simulation&) = default;
};

/// What every backend is made from (the apps' options); each backend uses what it models.
struct SimulationOptions {
  gait::GaitConfig gait{};
  std::uint64_t seed = 1;          ///< plant, bullet: drive parameters and power-on pose
  double u_max = 0.025;            ///< plant, bullet: transfer-foot speed U_max [m/s]
  bool homing_telemetry = true;    ///< plant, bullet: pass the bring-up rows (t < 0)
  std::vector<PlantFault> faults;  ///< kinematic, plant, bullet
  /// A fault that leaves the leg able to lift parks it and walks on five legs (walk-on) or
  /// halts (halt); kinematic: its own transition, plant and bullet: the brain's
  /// (brain_node.hpp, BrainNodeConfig::on_leg_fault).
  control::LegFaultPolicy on_leg_fault = control::LegFaultPolicy::kWalkOn;
  WorldOptions world;              ///< what the backend honours of it (world.hpp); it refuses the rest
  Start start = Start::kBringUp;   ///< plant, bullet (kinematic: it starts standing either way)
};

/// A backend's factory: null with `why` on a bad model or options.
using SimulationFactory = std::unique_ptr<Simulation> (*)(const RobotModel& robot, const SimulationOptions& options,
                                                          std::string* why);

/// The factory of a backend that runs the nodes (plant, Bullet): `Config`'s defaults with
/// the options' gait, seed, U_max, homing telemetry, faults, world and start, then `Sim::init`.
template <class Sim, class Config>
std::unique_ptr<Simulation> make_node_simulation(const RobotModel& robot, const SimulationOptions& options,
                                                 std::string* why) {
  Config c;
  c.gait = options.gait;
  c.plant.seed = options.seed;
  c.u_max = options.u_max;
  c.homing_telemetry = options.homing_telemetry;
  c.faults = options.faults;
  c.brain.on_leg_fault = options.on_leg_fault;
  c.world_settings = options.world;
  c.start = options.start;
  auto s = std::make_unique<Sim>();
  if (!s->init(robot, c, why)) return nullptr;
  return s;
}

/// The report fields of the backends that run the nodes (plant, Bullet); `world` is
/// world_json's object.
std::vector<ReportField> node_report_fields(std::uint64_t seed, double u_max, double homing_time,
                                            double bring_up_time, double first_fault_time,
                                            double all_braked_time, const std::vector<PlantFault>& faults,
                                            const std::string& world);

}  // namespace hexplorer::sim
