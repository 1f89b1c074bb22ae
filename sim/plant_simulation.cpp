#include "hexplorer/sim/plant_simulation.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/sim/node_degraded.hpp"
#include "hexplorer/sim/standing_start.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::sim {

namespace {

constexpr hal::Duration kPeriod = control::RobotRuntime::kPeriod;
const WorldSupport kPlantWorld = world_support("plant");

}  // namespace



PlantSimulation::PlantSimulation() = default;
PlantSimulation::~PlantSimulation() = default;

bool PlantSimulation::init(const RobotModel& robot, const PlantSimulationConfig& config, std::string* why) {
  initialized_ = false;
  runtime_.clear();  // its components drive the plant about to be replaced
  robot_ = robot;
  config_ = config;
  const auto fail = [&](const std::string& m) {
    if (why) *why = "plant simulation: " + m;
    return false;
  };
  if (config.u_max > 0.0) robot_.u_max = config.u_max;
  if (std::abs(config.gait.gait_rate * config.brain.control_dt * config.brain.control_per_gait - 1.0) > 1e-9)
    return fail("the brain's control_dt × control_per_gait must be the gait period");
  if (std::abs(config.brain.control_dt - 0.01) > 1e-12 || std::abs(config.leg.dt - 0.01) > 1e-12)
    return fail("the nodes run at 100 Hz (control_dt = 0.01 s)");
  std::string e;
  if (!check_world(config.world_settings, kPlantWorld, "plant", robot_, &e)) return fail(e);
  config_.plant = plant_config_in(config.plant, config.world_settings);
  if (!faults_.init(config.faults, &e)) return fail(e);
  if (!gait::make_gait_models(robot_, config.gait, gait_, why)) return false;
  plant_ = plant::Plant::create(robot_, config_.plant, why);
  if (!plant_) return false;
  plant_->set_on_stand();
  control::RobotRuntimeConfig rc;
  rc.leg = config.leg;
  // The watch is told its encoders' jitter (the plant's sensor model), as a robot's
  // configuration states it for its own.
  rc.leg.edge_watch_jitter.fill(config_.plant.encoder_jitter);
  rc.leg.transition_speed = robot_.u_max;  // the five-leg transition's steps move as the gait's transfers
  rc.brain = config.brain;
  rc.hardware = [this](LegSlot slot) { return std::make_unique<plant::PlantLegHardware>(*plant_, slot); };
  rc.feedforward = [this](LegSlot slot) { return plant::ideal_feedforward(*plant_, slot); };
  rc.braked = [this](LegSlot slot) { return plant_->brake_engaged(slot); };
  if (!runtime_.init(robot_, gait_, rc, &e)) return fail(e);
  faults_.attach(*runtime_.in_process_transport());
  for (std::size_t k = 0; k < 6; ++k) reset_to_home(robot_.legs[k].geometry, truth_kin_[k]);
  control::brain_node_request_home(runtime_.brain());
  control::brain_node_request_walk(runtime_.brain());
  t_ = hal::Time{};
  t_walk0_ = hal::Time{};
  if (config.start == Start::kStanding &&
      (!place_plant_standing(*plant_, runtime_.leg_models(), &e) || !runtime_.assume_standing(t_, &e)))
    return fail("standing start: " + e);
  walking_ = bring_up_failed_ = false;
  phi0_ = runtime_.brain().gait.phi;
  homing_time_ = bring_up_time_ = 0.0;
  halt_ = Halt{};
  initialized_ = true;
  fill_row();
  return true;
}

double PlantSimulation::time() const { return hal::to_seconds(t_ - t_walk0_); }

double PlantSimulation::fall_time() const { return std::numeric_limits<double>::quiet_NaN(); }

const std::string& PlantSimulation::fall_reason() const {
  static const std::string none;
  return none;
}

void PlantSimulation::inject(const PlantFault& f) { faults_.inject(*plant_, f); }

void PlantSimulation::step(const gait::BodyInputs& raw) {
  // The step about to run covers (t, t + 10 ms]: a fault at T applies from the first step
  // ending at or after T, i.e. it is in place for the sensors read at that step.
  if (walking_) faults_.apply_due(*plant_, hal::to_seconds(t_ + kPeriod - t_walk0_));
  t_ += kPeriod;
  runtime_.step(t_, raw);
  if (walking_ && !halt_.halted && runtime_.halted()) halt_ = brain_halt(runtime_);
}

bool PlantSimulation::bring_up(const std::function<void(const TelemetryRow&)>& sink) {
  if (!initialized_) return false;
  if (walking_) return true;
  if (bring_up_failed_) return false;
  std::vector<TelemetryRow> rows;
  if (config_.homing_telemetry) rows.push_back(row_);
  const int n = static_cast<int>(std::lround(config_.max_bring_up / 0.01));
  const gait::BodyInputs none{};
  const control::BrainNodeState& brain = runtime_.brain();
  for (int k = 0; k < n; ++k) {
    step(none);
    if (brain.mode == control::BrainMode::kWalking) {
      walking_ = true;
      break;
    }
    if (brain.mode == control::BrainMode::kHalted) break;
    if (config_.homing_telemetry) {
      fill_row();
      rows.push_back(row_);
    }
  }
  // The walk's time line starts at the first broadcast (sent in this very tick), or, when
  // the bring-up failed, at its end.
  t_walk0_ = t_;
  bring_up_time_ = hal::to_seconds(t_);
  homing_time_ = 0.0;
  for (const control::HomeResultMsg& r : brain.home_results) homing_time_ += r.duration;
  phi0_ = brain.gait.phi;
  if (walking_) {
    runtime_.start_walk(t_walk0_);
  } else {
    bring_up_failed_ = true;
    halt_ = bring_up_halt(runtime_, fmt::format("not walking after {:.0f} s", config_.max_bring_up));
  }
  for (TelemetryRow& r : rows) r.t -= bring_up_time_;
  if (sink)
    for (const TelemetryRow& r : rows) sink(r);
  fill_row();
  return walking_;
}

void PlantSimulation::gait_tick(const gait::BodyInputs& raw,
                                const std::function<void(const TelemetryRow&)>& sink) {
  if (!initialized_) return;
  if (!walking_ && !bring_up(sink)) return;
  for (int c = 0; c < config_.brain.control_per_gait; ++c) {
    step(raw);
    fill_row();
    if (sink) sink(row_);
  }
}

std::vector<ReportField> PlantSimulation::report_fields() const {
  std::vector<ReportField> f =
      node_report_fields(config_.plant.seed, config_.u_max, homing_time_, bring_up_time_, first_fault_time(),
                         all_braked_time(), config_.faults,
                         world_json(config_.world_settings, kPlantWorld, WorldDefaults{}, config_.start));
  if (node_degraded_reported(config_.faults, config_.brain.on_leg_fault, runtime_.brain()))
    for (ReportField& d :
         node_degraded_report_fields(runtime_.brain(), config_.brain.on_leg_fault, hal::to_seconds(t_walk0_)))
      f.push_back(std::move(d));
  return f;
}

bool PlantSimulation::legs_active_telemetry() const {
  return node_legs_active_telemetry(config_.faults, config_.brain.on_leg_fault);
}

std::string PlantSimulation::bring_up_plan() const {
  return config_.start == Start::kStanding ? "standing start: homed and standing, set directly..."
                                           : "homing the legs one at a time, then standing...";
}

std::string PlantSimulation::bring_up_summary() const {
  if (config_.start == Start::kStanding)
    return fmt::format("standing start: walking after {:.2f} s of simulated time", bring_up_time_);
  return fmt::format("bring-up: homing {:.2f} s (sum over the legs), walking after {:.2f} s of simulated time",
                     homing_time_, bring_up_time_);
}

std::unique_ptr<Simulation> make_plant_simulation(const RobotModel& robot, const SimulationOptions& options,
                                                  std::string* why) {
  return make_node_simulation<PlantSimulation, PlantSimulationConfig>(robot, options, why);
}

void PlantSimulation::fill_row() {
  const double y_body = -config_.gait.y_support;
  const control::BrainNodeState& brain = runtime_.brain();
  row_.t = walking_ || bring_up_failed_ ? time() : hal::to_seconds(t_);
  row_.phi = brain.gait.phi;
  row_.beta = brain.gait.beta;
  row_.alpha = brain.gait.alpha;
  row_.body_x = 0.0;
  row_.body_y = y_body;
  row_.body_z = 0.0;
  row_.body_yaw = 0.0;
  row_.cmd_vx = brain.gait.commanded.vx;
  row_.cmd_vz = brain.gait.commanded.vz;
  row_.cmd_wy = brain.gait.commanded.wy;
  node_degraded_row(brain, row_);
  BodyPose X;
  X.height = y_body;
  std::array<gait::GroundPoint<double>, 6> feet{};
  std::array<bool, 6> support{};
  // The warm start extrapolates from the last two solves: only valid for consecutive ticks.
  const bool consecutive = t_ - t_fk_ == kPeriod;
  t_fk_ = t_;
  for (LegSlot i : kLegSlots) {
    const std::size_t k = i.index();
    const LegModel& leg = robot_.legs[k];
    const JointCoords q{plant_->truth(i, hal::Joint::kL1).position, plant_->truth(i, hal::Joint::kL2).position,
                        plant_->truth(i, hal::Joint::kHip).position};
    if (!consecutive) {
      // A fresh start on the robot's own assembly branch (continuation from home): a warm
      // start from a pose long ago can converge on another branch.
      NaturalCoords n;
      if (assemble(leg.geometry, q.L1, q.L2, n)) {
        truth_kin_[k].natural = n;
        truth_kin_[k].valid = true;
      } else {
        reset_to_home(leg.geometry, truth_kin_[k]);
      }
      truth_kin_[k].has_previous = false;
    }
    const control::LegNodeState& s = runtime_.leg(i.number()).state();
    LegTelemetry& l = row_.legs[k];
    forward_kinematics(leg.geometry, q, truth_kin_[k]);  // on failure: the last good foot
    l.L1 = q.L1;
    l.L2 = q.L2;
    l.theta3 = q.theta3;
    l.foot_W = world_from_body(X, body_from_leg(leg, robot_.rho, truth_kin_[k].p_LegFoot));
    l.contact = plant_->sense(i).foot_contact;
    l.grounded = l.contact;
    l.support = node_leg_support(s);
    l.phase = s.gait.phase.phi_L;
    const hal::LegCommands& c = plant_->commands(i);
    l.brake = plant_->brake_engaged(i);
    for (std::size_t j = 0; j < 3; ++j) l.pwm[j] = l.brake ? 0.0 : c.pwm[j];
    const bool own = s.mode == control::LegMode::kFaulted || s.mode == control::LegMode::kParking ||
                     s.mode == control::LegMode::kParked ||
                     (s.mode == control::LegMode::kHalted && s.fault != control::FaultReason::kNone);
    l.fault = own ? static_cast<int>(s.fault) : 0;
    feet[k] = gait::GroundPoint<double>(l.foot_W.x(), l.foot_W.z());
    support[k] = walking_ && l.support;
  }
  const gait::SupportPolygon<double> poly = gait::support_polygon(feet, support);
  row_.stability_margin = gait::stability_margin(poly, gait::GroundPoint<double>(0.0, 0.0), gait_.r_max);
  row_.ground_margin = row_.stability_margin;
}

}  // namespace hexplorer::sim
