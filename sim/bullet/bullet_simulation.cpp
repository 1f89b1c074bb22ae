#include "hexplorer/bullet/bullet_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/sim/node_degraded.hpp"
#include "hexplorer/sim/standing_start.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::bullet {

namespace {
constexpr hal::Duration kPeriod = control::RobotRuntime::kPeriod;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
std::size_t sz(int i) { return static_cast<std::size_t>(i); }
const sim::WorldSupport kBulletWorld = sim::world_support("bullet");

/// The open-loop map a calibration on the ground would measure: plant::ideal_feedforward's
/// sweep (dead zone, then four knots to full duty) with each drive also carrying `load`
/// {L1 [N], L2 [N], hip [N m]} (positive pushing toward +).  A self-locking drive's load
/// only resists — all of it when the motor works against it, `lowering` of it when the motor
/// goes with it (plant.hpp) — so it adds to the Coulomb friction of that branch.
control::LegFeedforward feedforward_under_load(const plant::Plant& plant, LegSlot slot, bool loaded,
                                               const std::array<double, 3>& load, double lowering) {
  control::LegFeedforward ff;
  for (int j = 0; j < 3; ++j) {
    for (int dir : {+1, -1}) {
      plant::JointParams p = plant.params(slot, static_cast<hal::Joint>(j));
      const double L = load[sz(j)];
      if (!p.back_drivable && std::isfinite(L))
        p.coulomb[loaded ? 1 : 0] += L * dir < 0.0 ? std::abs(L) : lowering * std::abs(L);
      control::FeedforwardBranch b;
      const double d0 = p.breakaway_duty(dir, loaded);
      b.n = 1;
      b.duty[0] = d0;
      b.speed[0] = 0.0;
      for (int k = 1; k <= 4 && d0 < 1.0; ++k) {
        const double d = d0 + (1.0 - d0) * k / 4.0;
        const double v = std::abs(p.steady_speed(dir * d, loaded));
        if (d > b.duty[b.n - 1] && v > b.speed[b.n - 1]) {
          b.duty[b.n] = d;
          b.speed[b.n] = v;
          ++b.n;
        }
      }
      (dir > 0 ? ff.joint[sz(j)].forward : ff.joint[sz(j)].reverse) = b;
    }
  }
  return ff;
}
}  // namespace

BulletSimulation::BulletSimulation() : fall_time_(kNaN) {}
BulletSimulation::~BulletSimulation() = default;

bool BulletSimulation::init(const RobotModel& robot, const BulletSimulationConfig& config, std::string* why) {
  initialized_ = false;
  runtime_.clear();  // its components drive the world and plant about to be replaced
  robot_ = robot;
  config_ = config;
  config_.plant.support_load = {0.0, 0.0, 0.0};  // the physics loads the drives
  config_.leg.expect_ground_contact = false;       // on the stand until the release
  if (config.u_max > 0.0) robot_.u_max = config.u_max;
  const auto fail = [&](const std::string& m) {
    if (why) *why = "bullet simulation: " + m;
    return false;
  };
  if (std::abs(config.gait.gait_rate * config.brain.control_dt * config.brain.control_per_gait - 1.0) > 1e-9)
    return fail("the brain's control_dt × control_per_gait must be the gait period");
  if (std::abs(config.brain.control_dt - 0.01) > 1e-12 || std::abs(config.leg.dt - 0.01) > 1e-12)
    return fail("the nodes run at 100 Hz (control_dt = 0.01 s)");
  if (config.plant.physics_step != std::chrono::milliseconds(1))
    return fail("the physics runs at 1 kHz (plant.physics_step = 1 ms)");
  if (!(config.stand_clearance >= 0.0) || !(config.lower_speed > 0.0) || !(config.settle_time >= 0.0) ||
      !(config.fall_height > 0.0) || !(config.fall_tilt > 0.0) || !(config.max_bring_up > 0.0))
    return fail("stand_clearance, settle_time must be >= 0; lower_speed, fall_height, fall_tilt, max_bring_up > 0");
  std::string e;
  const sim::WorldOptions& w = config.world_settings;
  if (!sim::check_world(w, kBulletWorld, "bullet", robot_, &e)) return fail(e);
  config_.plant = sim::plant_config_in(config_.plant, w);
  if (w.friction) config_.world.foot_friction = *w.friction;
  if (w.gravity) config_.world.gravity = *w.gravity;
  if (w.mass_scale) config_.world.mass_scale = *w.mass_scale;
  if (w.payload) {
    config_.world.payload_kg = w.payload->kg;
    config_.world.payload_x = w.payload->x;
    config_.world.payload_z = w.payload->z;
  }
  if (!faults_.init(config.faults, &e)) return fail(e);
  if (!gait::make_gait_models(robot_, config.gait, gait_, why)) return false;
  plant_ = plant::Plant::create(robot_, config_.plant, why);
  if (!plant_) return false;
  // The stand: the lowest foot of any pose (home, spring extended) clear of the ground.
  double h_stand = 0.0;
  for (const LegModel& leg : robot_.legs) {
    const double y_home = planar_foot_from_natural(leg.geometry, leg.geometry.home)(1);
    h_stand = std::max(h_stand, -y_home + leg.foot.travel + leg.foot.radius + config.stand_clearance);
  }
  world_ = BulletWorld::create(robot_, *plant_, config_.world, h_stand, why);
  if (!world_) return false;
  world_->hold_base(h_stand, 0.0);
  world_->set_kinematic_stand(config.kinematic_stand);
  control::RobotRuntimeConfig rc;
  rc.leg = config_.leg;
  // The watch is told its encoders' jitter (the plant's sensor model), as a robot's
  // configuration states it for its own.
  rc.leg.edge_watch_jitter.fill(config_.plant.encoder_jitter);
  rc.leg.transition_speed = robot_.u_max;  // the five-leg transition's steps move as the gait's transfers
  rc.brain = config.brain;
  rc.hardware = [this](LegSlot slot) { return std::make_unique<BulletLegHardware>(*world_, *plant_, slot); };
  // On the stand the drives are unloaded: the unloaded map; on the ground the chosen one.
  rc.feedforward = [this](LegSlot slot) { return plant::ideal_feedforward(*plant_, slot, false); };
  rc.braked = [this](LegSlot slot) { return plant_->brake_engaged(slot); };
  rc.after_legs = [this](hal::Time t) { world_->advance(t); };  // also when no leg reads (all FINALIZED)
  if (!runtime_.init(robot_, gait_, rc, &e)) return fail(e);
  faults_.attach(*runtime_.in_process_transport());
  for (LegSlot i : kLegSlots) {
    const std::size_t k = i.index();
    if (!runtime_.make_leg_model(i.number(), plant::ideal_feedforward(*plant_, i, config.loaded_feedforward),
                                 ground_models_[k], &e))
      return fail(e);
    reset_to_home(robot_.legs[k].geometry, truth_kin_[k]);
  }
  control::brain_node_request_home(runtime_.brain());
  control::brain_node_request_walk(runtime_.brain());
  t_ = t_walk0_ = hal::Time{};
  walking_ = bring_up_failed_ = released_ = fell_ = false;
  if (config.start == sim::Start::kStanding) {
    // Put down standing on the ground, as the lowering leaves it, and released.
    if (!sim::place_plant_standing(*plant_, runtime_.leg_models(), &e)) return fail("standing start: " + e);
    world_->place(expected_standing_height(), expected_compression());
    world_->release_base();
    released_ = true;
    runtime_.leg_models() = ground_models_;
    if (!runtime_.assume_standing(t_, &e)) return fail("standing start: " + e);
  }
  phi0_ = runtime_.brain().gait.phi;
  homing_time_ = bring_up_time_ = 0.0;
  fall_time_ = kNaN;
  fall_reason_.clear();
  fidelity_ = ChainFidelity{};
  screw_sq_sum_ = 0.0;
  halt_ = sim::Halt{};
  initialized_ = true;
  fill_row();
  return true;
}

double BulletSimulation::expected_compression() const {
  double feet = 0.0;
  for (const LegModel& l : robot_.legs) feet += l.foot_link.mass * config_.world.mass_scale;
  const LegModel& leg = robot_.legs[0];
  const double share = (world_->total_mass() - feet) * config_.world.gravity / 6.0;
  return std::clamp((share - leg.foot.preload) / leg.foot.stiffness, 0.0, leg.foot.travel);
}

double BulletSimulation::expected_standing_height() const {
  const LegModel& leg = robot_.legs[0];
  return -config_.gait.y_support + leg.foot.radius + (leg.foot.travel - expected_compression());
}

double BulletSimulation::time() const { return hal::to_seconds(t_ - t_walk0_); }

void BulletSimulation::inject(const sim::PlantFault& f) { faults_.inject(*plant_, f); }

void BulletSimulation::step(const gait::BodyInputs& raw) {
  if (walking_) faults_.apply_due(*plant_, hal::to_seconds(t_ + kPeriod - t_walk0_));
  t_ += kPeriod;
  runtime_.step(t_, raw);  // brain, legs, then the physics (the after-legs hook)
  if (released_) check_fall();
  if (walking_ && !halt_.halted && runtime_.halted()) halt_ = sim::brain_halt(runtime_);
}

void BulletSimulation::check_fall() {
  if (fell_) return;
  const BodyState b = world_->body();
  std::string why;
  if (b.p_WB.y() < config_.fall_height)
    why = fmt::format("body height {:.3f} m under {:.3f} m", b.p_WB.y(), config_.fall_height);
  else if (b.tilt > config_.fall_tilt)
    why = fmt::format("tilt {:.1f} deg over {:.1f} deg", b.tilt * 180.0 / std::numbers::pi, config_.fall_tilt * 180.0 / std::numbers::pi);
  else if (world_->base_on_ground())
    why = "the body touches the ground";
  if (why.empty()) return;
  fell_ = true;
  fall_time_ = time();
  fall_reason_ = why;
  if (!halt_.halted) {
    halt_.halted = true;
    halt_.time = fall_time_;
    halt_.leg = 0;
    halt_.reason = "fell: " + why;
  }
}

bool BulletSimulation::bring_up(const std::function<void(const sim::TelemetryRow&)>& sink) {
  if (!initialized_) return false;
  if (walking_) return true;
  if (bring_up_failed_) return false;
  std::vector<sim::TelemetryRow> rows;
  if (config_.homing_telemetry) rows.push_back(row_);
  const long n = std::lround(config_.max_bring_up / 0.01);
  const gait::BodyInputs none{};
  enum class Phase { kHoming, kLowering, kSettling };
  // A standing start is released at t_ already (init): it only settles.
  Phase phase = config_.start == sim::Start::kStanding ? Phase::kSettling : Phase::kHoming;
  const control::BrainNodeState& brain = runtime_.brain();
  hal::Time t_release = t_;
  bool ok = false;
  for (long k = 0; k < n; ++k) {
    step(none);
    if (brain.mode == control::BrainMode::kHalted || fell_) break;
    if (phase == Phase::kHoming && brain.mode == control::BrainMode::kWalking) {
      phase = Phase::kLowering;
      world_->set_kinematic_stand(false);
      world_->hold_base(world_->body().p_WB.y(), -config_.lower_speed);
    }
    if (phase == Phase::kLowering) {
      bool all = true;
      for (LegSlot i : kLegSlots) all = all && world_->foot_contact(i);
      // Let go once every foot is loaded (or, if some foot never touches, at the height
      // the springs predict, so a bad leg cannot hang the robot on the stand).
      if (all || world_->body().p_WB.y() < expected_standing_height() - 0.005) {
        world_->release_base();
        released_ = true;
        // Standing on the feet: the drives are loaded from here on (the nodes keep pointing
        // at the runtime's leg models; contact is expected only once walking, below).
        runtime_.leg_models() = ground_models_;
        t_release = t_;
        phase = Phase::kSettling;
      }
    }
    if (phase == Phase::kSettling && hal::to_seconds(t_ - t_release) >= config_.settle_time - 1e-9) {
      ok = true;
      break;
    }
    if (config_.homing_telemetry) {
      fill_row();
      rows.push_back(row_);
    }
  }
  t_walk0_ = t_;
  bring_up_time_ = hal::to_seconds(t_);
  homing_time_ = 0.0;
  for (const control::HomeResultMsg& r : brain.home_results) homing_time_ += r.duration;
  phi0_ = brain.gait.phi;
  if (ok && config_.standing_load_feedforward) {
    // Calibrated on the ground: the maps from here on include the loads the physics puts
    // on each drive while the robot stands (the body's weight through the legs).
    for (LegSlot i : kLegSlots) {
      const std::size_t k = i.index();
      std::array<double, 3> load = world_->joint_load(i);
      for (double& l : load) l *= config_.standing_load_factor;
      const control::LegFeedforward ff = feedforward_under_load(*plant_, i, config_.loaded_feedforward, load,
                                                                config_.plant.self_locking_lowering);
      control::LegNodeModel m;
      std::string why;
      if (runtime_.make_leg_model(i.number(), ff, m, &why)) runtime_.leg_models()[k] = m;
    }
  }
  if (ok) {
    walking_ = true;
    runtime_.start_walk(t_walk0_);
    // On the ground now: a support foot without contact searches for the ground and is a
    // fault once it has not found it; the brain watches the support.
    for (auto& m : runtime_.leg_models()) m.config.expect_ground_contact = true;
    runtime_.brain_model().config.expect_ground_contact = true;
  } else {
    bring_up_failed_ = true;
    if (fell_) {
      halt_ = sim::Halt{true, 0.0, "bring-up: fell: " + fall_reason_, 0};
    } else {
      halt_ = sim::bring_up_halt(
          runtime_, fmt::format("not standing on the ground after {:.0f} s", config_.max_bring_up));
    }
  }
  for (sim::TelemetryRow& r : rows) r.t -= bring_up_time_;
  if (sink)
    for (const sim::TelemetryRow& r : rows) sink(r);
  fill_row();
  return walking_;
}

void BulletSimulation::gait_tick(const gait::BodyInputs& raw, const std::function<void(const sim::TelemetryRow&)>& sink) {
  if (!initialized_) return;
  if (!walking_ && !bring_up(sink)) return;
  for (int c = 0; c < config_.brain.control_per_gait; ++c) {
    step(raw);
    fill_row();
    if (sink) sink(row_);
  }
}

std::vector<sim::ReportField> BulletSimulation::report_fields() const {
  std::vector<sim::ReportField> f = sim::node_report_fields(config_.plant.seed, config_.u_max, homing_time_,
                                                            bring_up_time_, first_fault_time(), all_braked_time(),
                                                            config_.faults,
                                                            sim::world_json(config_.world_settings, kBulletWorld,
                                                                            {config_.world.foot_friction,
                                                                             config_.world.gravity},
                                                                            config_.start));
  f.push_back({"fall_time", sim::json_number(fall_time_)});
  f.push_back({"fall_reason", sim::json_string(fall_reason_)});
  f.push_back({"standing_height_expected", fmt::format("{}", expected_standing_height())});
  f.push_back({"chain_max_screw_error", fmt::format("{}", fidelity_.max_screw_error)});
  f.push_back({"chain_rms_screw_error", fmt::format("{}", fidelity_.rms_screw_error)});
  f.push_back({"chain_max_hip_error", fmt::format("{}", fidelity_.max_hip_error)});
  f.push_back({"chain_max_foot_error", fmt::format("{}", fidelity_.max_foot_error)});
  // The lift holds of all six legs (leg_lift_hold.hpp): how many, how long, the bound's.
  control::LiftHoldStats h;
  for (LegNumber n : kLegNumbers) {
    const control::LiftHoldStats& l = runtime_.leg(n).state().lift_holds;
    h.count += l.count;
    h.expired += l.expired;
    h.total += l.total;
    h.longest = std::max(h.longest, l.longest);
    for (std::size_t b = 0; b < h.bins.size(); ++b) h.bins[b] += l.bins[b];
  }
  f.push_back({"lift_hold", fmt::format(R"({{"count":{},"expired":{},"total_s":{},"longest_s":{},"bin_edges_s":[{}],"bins":[{}]}})",
                                        h.count, h.expired, sim::json_number(h.total), sim::json_number(h.longest),
                                        fmt::join(control::LiftHoldStats::kBinEdges, ","), fmt::join(h.bins, ","))});
  if (sim::node_degraded_reported(config_.faults, config_.brain.on_leg_fault, runtime_.brain()))
    for (sim::ReportField& d :
         sim::node_degraded_report_fields(runtime_.brain(), config_.brain.on_leg_fault, hal::to_seconds(t_walk0_)))
      f.push_back(std::move(d));
  return f;
}

bool BulletSimulation::legs_active_telemetry() const {
  return sim::node_legs_active_telemetry(config_.faults, config_.brain.on_leg_fault);
}

std::string BulletSimulation::bring_up_plan() const {
  if (config_.start == sim::Start::kStanding) return "standing start: put down standing on the ground, settling...";
  return "homing the legs one at a time on the stand, then lowering onto the feet...";
}

std::string BulletSimulation::bring_up_summary() const {
  if (config_.start == sim::Start::kStanding)
    return fmt::format("standing start: settled on the ground after {:.2f} s of simulated time", bring_up_time_);
  return fmt::format("bring-up: homing {:.2f} s (sum over the legs), standing on the ground after {:.2f} s of "
                     "simulated time", homing_time_, bring_up_time_);
}

std::unique_ptr<sim::Simulation> make_bullet_simulation(const RobotModel& robot, const sim::SimulationOptions& options,
                                                        std::string* why) {
  return sim::make_node_simulation<BulletSimulation, BulletSimulationConfig>(robot, options, why);
}

sim::Backend bullet_backend() {
  return sim::Backend{"bullet", &make_bullet_simulation, physics_gait_config(), BulletSimulationConfig{}.u_max};
}

void BulletSimulation::fill_row() {
  const BodyState b = world_->body();
  const control::BrainNodeState& brain = runtime_.brain();
  row_.t = walking_ || bring_up_failed_ ? time() : hal::to_seconds(t_);
  row_.phi = brain.gait.phi;
  row_.beta = brain.gait.beta;
  row_.alpha = brain.gait.alpha;
  row_.body_x = b.p_WB.x();
  row_.body_y = b.p_WB.y();
  row_.body_z = b.p_WB.z();
  row_.body_yaw = b.yaw;
  row_.cmd_vx = brain.gait.commanded.vx;
  row_.cmd_vz = brain.gait.commanded.vz;
  row_.cmd_wy = brain.gait.commanded.wy;
  sim::node_degraded_row(brain, row_);
  std::array<gait::GroundPoint<double>, 6> feet{};
  std::array<bool, 6> contact{}, grounded{};
  const bool consecutive = t_ - t_fk_ == kPeriod;
  t_fk_ = t_;
  for (LegSlot i : kLegSlots) {
    const std::size_t k = i.index();
    const LegModel& leg = robot_.legs[k];
    const JointCoords q{plant_->truth(i, hal::Joint::kL1).position, plant_->truth(i, hal::Joint::kL2).position,
                        plant_->truth(i, hal::Joint::kHip).position};
    if (!consecutive) {
      NaturalCoords n;
      if (assemble(leg.geometry, q.L1, q.L2, n)) {
        truth_kin_[k].natural = n;
        truth_kin_[k].valid = true;
      } else {
        reset_to_home(leg.geometry, truth_kin_[k]);
      }
      truth_kin_[k].has_previous = false;
    }
    forward_kinematics(leg.geometry, q, truth_kin_[k]);
    if (released_ && truth_kin_[k].valid) {
      // What the serial chain costs: its joints vs the drives'.
      const ModellingCoords s = world_->simulated_modelling(i);
      const JointCoords Ls = joint_from_modelling(leg.geometry, s);
      const double e1 = std::abs(Ls.L1 - q.L1), e2 = std::abs(Ls.L2 - q.L2);
      fidelity_.max_screw_error = std::max({fidelity_.max_screw_error, e1, e2});
      screw_sq_sum_ += e1 * e1 + e2 * e2;
      fidelity_.max_hip_error = std::max(fidelity_.max_hip_error, std::abs(s.theta3 - q.theta3));
      fidelity_.max_foot_error =
          std::max(fidelity_.max_foot_error, (foot_from_modelling(leg.geometry, s) - truth_kin_[k].p_LegFoot).norm());
      ++fidelity_.samples;
    }
    const control::LegNodeState& st = runtime_.leg(i.number()).state();
    sim::LegTelemetry& l = row_.legs[k];
    l.L1 = q.L1;
    l.L2 = q.L2;
    l.theta3 = q.theta3;
    l.foot_W = world_->foot_W(i);
    l.contact = world_->foot_contact(i);
    // Grounded: the ground pushes the foot up by more than twice its own weight (a foot
    // that only rests carries itself, not the robot).
    const double foot_weight = leg.foot_link.mass * config_.world.mass_scale * config_.world.gravity;
    l.grounded = world_->foot_ground_force(i).y() > 2.0 * foot_weight;
    l.support = sim::node_leg_support(st);
    l.phase = st.gait.phase.phi_L;
    const hal::LegCommands& c = plant_->commands(i);
    l.brake = plant_->brake_engaged(i);
    for (std::size_t j = 0; j < 3; ++j) l.pwm[j] = l.brake ? 0.0 : c.pwm[j];
    const bool own = st.mode == control::LegMode::kFaulted || st.mode == control::LegMode::kParking ||
                     st.mode == control::LegMode::kParked ||
                     (st.mode == control::LegMode::kHalted && st.fault != control::FaultReason::kNone);
    l.fault = own ? static_cast<int>(st.fault) : 0;
    feet[k] = gait::GroundPoint<double>(l.foot_W.x(), l.foot_W.z());
    contact[k] = l.contact;
    grounded[k] = l.grounded;
  }
  if (fidelity_.samples > 0)
    fidelity_.rms_screw_error = std::sqrt(screw_sq_sum_ / (2.0 * static_cast<double>(fidelity_.samples)));
  const Eigen::Vector3d com = world_->com_W();
  const gait::GroundPoint<double> com_ground(com.x(), com.z());
  row_.stability_margin = gait::stability_margin(gait::support_polygon(feet, contact), com_ground, gait_.r_max);
  row_.ground_margin = gait::stability_margin(gait::support_polygon(feet, grounded), com_ground, gait_.r_max);
}

}  // namespace hexplorer::bullet
