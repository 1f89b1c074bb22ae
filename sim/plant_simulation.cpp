#include "hexplorer/sim/plant_simulation.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::sim {

namespace {

constexpr hal::Duration kPeriod = std::chrono::milliseconds(10);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct KindName {
  const char* name;
  PlantFaultKind kind;
};
constexpr KindName kKinds[] = {
    {"hip-encoder", PlantFaultKind::kHipEncoder}, {"screw-encoder", PlantFaultKind::kScrewEncoder},
    {"l2-encoder", PlantFaultKind::kL2Encoder},   {"estop", PlantFaultKind::kEStop},
    {"estop-wire", PlantFaultKind::kEStopWire},   {"silent", PlantFaultKind::kSilent},
};

}  // namespace

const char* plant_fault_kind_name(PlantFaultKind k) {
  for (const KindName& n : kKinds)
    if (n.kind == k) return n.name;
  return "?";
}

bool parse_plant_fault(const std::string& text, PlantFault& out, std::string* why) {
  auto fail = [&](const std::string& e) {
    if (why) *why = fmt::format("--inject-fault '{}': {} (expected T:LEG:KIND, e.g. 5.5:5:hip-encoder)", text, e);
    return false;
  };
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string::npos ? std::string::npos : text.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos || text.find(':', b + 1) != std::string::npos)
    return fail("needs exactly three fields separated by ':'");
  const std::string ts = text.substr(0, a), ls = text.substr(a + 1, b - a - 1), ks = text.substr(b + 1);
  if (ts.empty()) return fail("the time T is missing");
  char* end = nullptr;
  errno = 0;
  const double t = std::strtod(ts.c_str(), &end);
  if (end == ts.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(t))
    return fail(fmt::format("the time '{}' is not a number of seconds", ts));
  if (t < 0.0) return fail(fmt::format("the time {} is negative (T counts from the start of the walk)", ts));
  if (ls.empty()) return fail("the leg is missing");
  errno = 0;
  const long leg = std::strtol(ls.c_str(), &end, 10);
  if (end == ls.c_str() || *end != '\0' || errno == ERANGE) return fail(fmt::format("the leg '{}' is not a number", ls));
  if (leg < 1 || leg > 6) return fail(fmt::format("the leg {} is not in 1..6", leg));
  for (const KindName& n : kKinds)
    if (ks == n.name) {
      out.time = t;
      out.leg = static_cast<int>(leg);
      out.kind = n.kind;
      return true;
    }
  return fail(fmt::format("unknown kind '{}' (hip-encoder, screw-encoder, l2-encoder, estop, estop-wire, silent)", ks));
}

PlantSimulation::PlantSimulation() : first_fault_time_(kNaN), all_braked_time_(kNaN) {}
PlantSimulation::~PlantSimulation() = default;

bool PlantSimulation::init(const RobotModel& robot, const PlantSimulationConfig& config, std::string* why) {
  initialized_ = false;
  robot_ = robot;
  config_ = config;
  if (config.u_max > 0.0) robot_.u_max = config.u_max;
  if (std::abs(config.gait.gait_rate * config.brain.control_dt * config.brain.control_per_gait - 1.0) > 1e-9) {
    if (why) *why = "plant simulation: the brain's control_dt × control_per_gait must be the gait period";
    return false;
  }
  if (std::abs(config.brain.control_dt - 0.01) > 1e-12 || std::abs(config.leg.dt - 0.01) > 1e-12) {
    if (why) *why = "plant simulation: the nodes run at 100 Hz (control_dt = 0.01 s)";
    return false;
  }
  for (const PlantFault& f : config.faults)
    if (f.leg < 1 || f.leg > 6 || !(f.time >= 0.0)) {
      if (why) *why = "plant simulation: a fault needs a leg in 1..6 and a time ≥ 0";
      return false;
    }
  if (!gait::make_gait_models(robot_, config.gait, gait_, why)) return false;
  plant_ = plant::Plant::create(robot_, config.plant, why);
  if (!plant_) return false;
  plant_->set_on_stand();
  tx_ = std::make_unique<control::InProcessTransport>();
  tx_->set_drop_filter(&PlantSimulation::drop_filter, this);
  silent_ = {};
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (robot_.legs[k].index != i + 1) {
      if (why) *why = "plant simulation: leg slots are not in thesis order";
      return false;
    }
    if (!control::make_leg_node_model(robot_.legs[k], gait_.legs[k], plant::ideal_feedforward(*plant_, i), config.leg,
                                      leg_models_[k], why))
      return false;
    hw_[k] = std::make_unique<hal::LegHardwareComponent>(std::make_unique<plant::PlantLegHardware>(*plant_, i));
    if (hw_[k]->configure() != hal::LifecycleState::kInactive ||
        hw_[k]->activate() != hal::LifecycleState::kActive) {
      if (why) *why = fmt::format("plant simulation: leg {}: {}", i + 1, hw_[k]->last_error());
      return false;
    }
    legs_[k] = std::make_unique<control::LegNode>(leg_models_[k], *hw_[k], *tx_);
    reset_to_home(robot_.legs[k].geometry, truth_kin_[k]);
  }
  brain_model_.brain = gait_.brain;
  brain_model_.config = config.brain;
  control::brain_node_reset(brain_model_, brain_);
  control::brain_node_request_home(brain_);
  control::brain_node_request_walk(brain_);
  fault_applied_.assign(config.faults.size(), false);
  t_ = hal::Time{};
  t_walk0_ = hal::Time{};
  walking_ = bring_up_failed_ = false;
  phi0_ = brain_.gait.phi;
  homing_time_ = bring_up_time_ = 0.0;
  first_fault_time_ = all_braked_time_ = kNaN;
  halt_ = Halt{};
  initialized_ = true;
  fill_row();
  return true;
}

bool PlantSimulation::drop_filter(const control::Message& m, control::Endpoint, void* self) {
  const auto* s = static_cast<const PlantSimulation*>(self);
  return m.source >= 1 && m.source <= 6 && s->silent_[m.source];
}

double PlantSimulation::time() const { return hal::to_seconds(t_ - t_walk0_); }

void PlantSimulation::inject(const PlantFault& f) {
  const int slot = f.leg - 1;
  switch (f.kind) {
    case PlantFaultKind::kHipEncoder: plant_->inject_encoder_stuck(slot, hal::Joint::kHip, true); break;
    case PlantFaultKind::kScrewEncoder: plant_->inject_encoder_stuck(slot, hal::Joint::kL1, true); break;
    case PlantFaultKind::kL2Encoder: plant_->inject_encoder_stuck(slot, hal::Joint::kL2, true); break;
    case PlantFaultKind::kEStop: plant_->inject_estop_pressed(slot, true); break;
    case PlantFaultKind::kEStopWire: plant_->inject_estop_wire_broken(slot, true); break;
    case PlantFaultKind::kSilent: silent_[static_cast<std::size_t>(f.leg)] = true; break;
  }
}

void PlantSimulation::apply_due_faults() {
  if (!walking_) return;
  // The step about to run covers (t, t + 10 ms]: a fault at T applies from the first step
  // ending at or after T, i.e. it is in place for the sensors read at that step.
  const double t_next = hal::to_seconds(t_ + kPeriod - t_walk0_);
  for (std::size_t k = 0; k < config_.faults.size(); ++k)
    if (!fault_applied_[k] && config_.faults[k].time <= t_next + 1e-9) {
      inject(config_.faults[k]);
      fault_applied_[k] = true;
    }
}

void PlantSimulation::step(const gait::BodyInputs& raw) {
  apply_due_faults();
  t_ += kPeriod;
  control::brain_node_update(brain_model_, brain_, t_, raw, *tx_);
  for (auto& l : legs_) l->tick(t_, kPeriod);
  if (walking_) update_halt();
}

void PlantSimulation::update_halt() {
  const double t = time();
  if (std::isnan(first_fault_time_))
    for (const auto& l : legs_)
      if (l->state().mode == control::LegMode::kFaulted) {
        first_fault_time_ = t;
        break;
      }
  bool all = true;
  for (int i = 0; i < 6; ++i) all = all && plant_->brake_engaged(i);
  if (!all) all_braked_time_ = kNaN;
  else if (std::isnan(all_braked_time_)) all_braked_time_ = t;
  if (!halt_.halted && brain_.mode == control::BrainMode::kHalted) {
    const control::HaltReport& h = brain_.halt;
    halt_.halted = true;
    halt_.leg = h.leg;
    halt_.time = h.time - hal::to_seconds(t_walk0_);
    std::string joint = h.joint != control::kNoJoint
                            ? fmt::format(", joint {}", control::fault_joint_name(h.joint))
                            : std::string();
    // The leg's figure (FaultMsg::value): for an encoder fault the time driven without an
    // edge [s] or the predicted travel [m | rad].
    const std::string figure =
        h.reason == control::FaultReason::kEncoder ? fmt::format(" (figure {:.3g})", h.value) : std::string();
    const std::string detail =
        h.detail != control::FaultDetail::kNone ? fmt::format(": {}", control::to_string(h.detail)) : std::string();
    halt_.reason = fmt::format("leg {}: {}{}{}{}", h.leg, control::to_string(h.reason), detail, joint, figure);
  }
}

bool PlantSimulation::bring_up(const std::function<void(const TelemetryRow&)>& sink) {
  if (!initialized_) return false;
  if (walking_) return true;
  if (bring_up_failed_) return false;
  std::vector<TelemetryRow> rows;
  if (config_.homing_telemetry) rows.push_back(row_);
  const int n = static_cast<int>(std::lround(config_.max_bring_up / 0.01));
  const gait::BodyInputs none{};
  for (int k = 0; k < n; ++k) {
    step(none);
    if (brain_.mode == control::BrainMode::kWalking) {
      walking_ = true;
      break;
    }
    if (brain_.mode == control::BrainMode::kHalted) break;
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
  for (const control::HomeResultMsg& r : brain_.home_results) homing_time_ += r.duration;
  phi0_ = brain_.gait.phi;
  if (!walking_) {
    bring_up_failed_ = true;
    const control::HaltReport& h = brain_.halt;
    halt_.halted = true;
    halt_.time = 0.0;
    halt_.leg = h.halted ? h.leg : 0;
    halt_.reason = h.halted ? fmt::format("bring-up: leg {}: {}{}", h.leg, control::to_string(h.reason),
                                          h.joint != control::kNoJoint
                                              ? fmt::format(", joint {}", control::fault_joint_name(h.joint))
                                              : std::string())
                            : fmt::format("bring-up: not walking after {:.0f} s", config_.max_bring_up);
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
  for (int c = 0; c < brain_model_.config.control_per_gait; ++c) {
    step(raw);
    fill_row();
    if (sink) sink(row_);
  }
}

void PlantSimulation::fill_row() {
  const double y_body = -config_.gait.y_support;
  row_.t = walking_ || bring_up_failed_ ? time() : hal::to_seconds(t_);
  row_.phi = brain_.gait.phi;
  row_.beta = brain_.gait.beta;
  row_.alpha = brain_.gait.alpha;
  row_.body_x = 0.0;
  row_.body_y = y_body;
  row_.body_z = 0.0;
  row_.body_yaw = 0.0;
  row_.cmd_vx = brain_.gait.commanded.vx;
  row_.cmd_vz = brain_.gait.commanded.vz;
  row_.cmd_wy = brain_.gait.commanded.wy;
  BodyPose X;
  X.height = y_body;
  std::array<gait::GroundPoint<double>, 6> feet{};
  std::array<bool, 6> support{};
  // The warm start extrapolates from the last two solves: only valid for consecutive ticks.
  const bool consecutive = t_ - t_fk_ == kPeriod;
  t_fk_ = t_;
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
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
    const control::LegNodeState& s = legs_[k]->state();
    LegTelemetry& l = row_.legs[k];
    forward_kinematics(leg.geometry, q, truth_kin_[k]);  // on failure: the last good foot
    l.L1 = q.L1;
    l.L2 = q.L2;
    l.theta3 = q.theta3;
    l.foot_W = world_from_body(X, body_from_leg(leg, robot_.rho, truth_kin_[k].p_LegFoot));
    l.contact = plant_->sense(i).foot_contact;
    l.support = s.gait.phase.support;
    l.phase = s.gait.phase.phi_L;
    const hal::LegCommands& c = plant_->commands(i);
    l.brake = plant_->brake_engaged(i);
    for (std::size_t j = 0; j < 3; ++j) l.pwm[j] = l.brake ? 0.0 : c.pwm[j];
    const bool own = s.mode == control::LegMode::kFaulted ||
                     (s.mode == control::LegMode::kHalted && s.fault != control::FaultReason::kNone);
    l.fault = own ? static_cast<int>(s.fault) : 0;
    feet[k] = gait::GroundPoint<double>(l.foot_W.x(), l.foot_W.z());
    support[k] = walking_ && l.support;
  }
  const gait::SupportPolygon<double> poly = gait::support_polygon(feet, support);
  row_.stability_margin = gait::stability_margin(poly, gait::GroundPoint<double>(0.0, 0.0), gait_.r_max);
}

}  // namespace hexplorer::sim
