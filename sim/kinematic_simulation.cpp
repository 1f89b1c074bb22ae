#include "hexplorer/sim/kinematic_simulation.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::sim {

namespace {
/// A foot within this of the ground is in contact [m]: ideal joints land the foot on a
/// smooth profile that meets the ground tangentially; the switch closes within 10 µm.
constexpr double kContactTolerance = 1e-5;
Eigen::Vector3d as_vec(const JointCoords& q) { return {q.L1, q.L2, q.theta3}; }
JointCoords as_joint(const Eigen::Vector3d& v) { return {v(0), v(1), v(2)}; }
}  // namespace

bool KinematicSimulation::init(const RobotModel& robot, const KinematicSimulationConfig& config,
                               std::string* why) {
  robot_ = robot;
  config_ = config;
  if (!(config.control_rate > 0.0)) {
    if (why) *why = "simulation: control_rate must be positive";
    return false;
  }
  if (!gait::make_gait_models(robot, config.gait, models_, why)) return false;
  const double ratio = config.control_rate / config.gait.gait_rate;
  control_per_gait_ = static_cast<int>(std::lround(ratio));
  if (control_per_gait_ < 1 || std::abs(ratio - control_per_gait_) > 1e-9) {
    if (why) *why = "simulation: control_rate must be a whole multiple of the gait rate";
    return false;
  }
  pose_ = BodyPose{};
  pose_.height = -config.gait.y_support;
  t_ = 0.0;
  halt_ = Halt{};
  gait::brain_reset(models_.brain, brain_);
  phi0_ = brain_.phi;
  double rf = 0.0;
  for (int i = 0; i < 6; ++i) {
    const LegModel& leg = robot_.legs[static_cast<std::size_t>(i)];
    const gait::LegGaitModel& m = models_.legs[static_cast<std::size_t>(i)];
    const Eigen::Vector3d p(m.centre(0), m.y_support, m.centre(1));
    JointCoords q;
    if (inverse_kinematics(leg.geometry, p, q) != IkStatus::kOk) {
      if (why) *why = fmt::format("simulation: leg {}: the workspace centre is unreachable", leg.index);
      return false;
    }
    NaturalCoords n;
    if (!assemble(leg.geometry, q.L1, q.L2, n)) {
      if (why) *why = fmt::format("simulation: leg {}: cannot assemble at the start pose", leg.index);
      return false;
    }
    q_[static_cast<std::size_t>(i)] = q;
    LegKinematicState& k = kin_[static_cast<std::size_t>(i)];
    k.natural = n;
    k.valid = true;
    forward_kinematics(leg.geometry, q, k);
    gait::leg_gait_reset(m, legs_[static_cast<std::size_t>(i)], k.p_LegFoot);
    rf += std::hypot(robot_.rho + m.centre(0), m.centre(1)) / 6.0;
  }
  foothold_radius_ = rf;
  if (!gait::make_five_leg_plans(robot_, models_, config.five_leg, plans_, why)) return false;
  for (const PlantFault& f : config.faults)
    if (!(f.time >= 0.0)) {
      if (why) *why = "simulation: a fault's time must be >= 0";
      return false;
    }
  if (!(config.transition_speed > 0.0)) {
    if (why) *why = "simulation: transition_speed must be positive";
    return false;
  }
  fault_applied_.assign(config.faults.size(), false);
  deg_ = Degraded{};
  fill_row();
  return true;
}

double KinematicSimulation::fall_time() const { return std::numeric_limits<double>::quiet_NaN(); }

const std::string& KinematicSimulation::fall_reason() const {
  static const std::string none;
  return none;
}

std::unique_ptr<Simulation> make_kinematic_simulation(const RobotModel& robot, const SimulationOptions& options,
                                                      std::string* why) {
  if (!check_world(options.world, world_support("kinematic"), "kinematic", robot, why)) return nullptr;
  auto s = std::make_unique<KinematicSimulation>();
  KinematicSimulationConfig config;
  config.gait = options.gait;
  config.start = options.start;
  config.faults = options.faults;
  config.on_leg_fault = options.on_leg_fault;
  if (!s->init(robot, config, why)) return nullptr;
  return s;
}

Eigen::Vector3d KinematicSimulation::foot_world(std::size_t k) const {
  return world_from_body(pose_, body_from_leg(robot_.legs[k], robot_.rho, kin_[k].p_LegFoot));
}

bool KinematicSimulation::in_contact(std::size_t k) const {
  return foot_world(k).y() <= kContactTolerance;
}

void KinematicSimulation::stop(int leg, const std::string& reason) {
  if (halt_.halted) return;
  halt_.halted = true;
  halt_.time = t_;
  halt_.leg = leg;
  halt_.reason = reason;
}

void KinematicSimulation::gait_tick(const gait::BodyInputs& raw,
                                    const std::function<void(const TelemetryRow&)>& sink) {
  if (halt_.halted) return;
  apply_faults();
  if (halt_.halted) return;
  const double dt = models_.brain.dt / control_per_gait_;
  if (deg_.phase != DegradedPhase::kNone && deg_.phase != DegradedPhase::kWalking) {
    // The transition: the gait is stopped, φ holds, the body moves only as it plans.
    for (int c = 0; c < control_per_gait_ && !halt_.halted; ++c) {
      transition_tick(dt);
      fill_row();
      if (sink) sink(row_);
    }
    return;
  }
  const gait::GaitModels& models = active_models();
  const int parked = deg_.phase == DegradedPhase::kWalking ? deg_.leg : 0;
  const gait::GaitBroadcast b = gait::brain_step(models.brain, brain_, raw);
  std::array<double, 6> est{};
  std::array<bool, 6> valid{};
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (i + 1 == parked) continue;  // a parked leg sends no estimate
    const bool contact = in_contact(k);
    const gait::LegGaitOutput o =
        gait::leg_gait_step(models.legs[k], legs_[k], b, kin_[k].p_LegFoot, contact);
    est[k] = o.phi_estimate;
    valid[k] = true;
  }
  const double phi_before = brain_.phi;
  gait::brain_collect(models.brain, brain_, est, valid);
  if (parked != 0) {
    guard_lift_off(phi_before);
    if (halt_.halted || deg_.phase != DegradedPhase::kWalking) return;
  }
  for (int c = 0; c < control_per_gait_ && !halt_.halted; ++c) {
    control_tick(c * dt, dt);
    fill_row();
    if (sink) sink(row_);
  }
}

void KinematicSimulation::control_tick(double since, double dt) {
  const gait::GaitModels& models = active_models();
  const int parked = deg_.phase == DegradedPhase::kWalking ? deg_.leg : 0;
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (i + 1 == parked) continue;  // braked hip, screws holding the park pose
    const LegModel& leg = robot_.legs[k];
    const LegGeometry& g = leg.geometry;
    const gait::LegGaitModel& m = models.legs[k];
    const gait::LegGaitState& st = legs_[k];
    const bool contact = in_contact(k);
    const gait::LegMotionCommand cmd_end =
        gait::leg_motion_command(m, st, kin_[k].p_LegFoot, since + dt, contact);
    if (cmd_end.support) {
      // RK4 on q̇ = J(q)⁻¹ v(p(q)) with the leg controller's law at every stage.
      LegKinematicState ks = kin_[k];
      bool ok = true;
      auto rate = [&](const Eigen::Vector3d& q, double t_rel) -> Eigen::Vector3d {
        if (!forward_kinematics(g, as_joint(q), ks).converged()) {
          ok = false;
          return Eigen::Vector3d::Zero();
        }
        const gait::LegMotionCommand cmd = gait::leg_motion_command(m, st, ks.p_LegFoot, t_rel, contact);
        Eigen::Vector3d qdot;
        if (joint_velocities(g, ks, cmd.v_LegFoot, qdot) == JacobianStatus::kSingular) ok = false;
        return qdot;
      };
      const Eigen::Vector3d q0 = as_vec(q_[k]);
      const Eigen::Vector3d k1 = rate(q0, since);
      const Eigen::Vector3d k2 = rate(q0 + 0.5 * dt * k1, since + 0.5 * dt);
      const Eigen::Vector3d k3 = rate(q0 + 0.5 * dt * k2, since + 0.5 * dt);
      const Eigen::Vector3d k4 = rate(q0 + dt * k3, since + dt);
      if (!ok) {
        stop(leg.index, fmt::format("leg {}: kinematics failed in support (FK or Jacobian)", leg.index));
        return;
      }
      q_[k] = as_joint(q0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
    } else {
      const gait::LegMotionCommand& cmd = cmd_end;
      JointCoords q;
      const IkStatus s = inverse_kinematics(g, cmd.p_target, q, q_[k].theta3);
      if (s != IkStatus::kOk) {
        stop(leg.index, fmt::format("leg {}: transfer target ({:.4f}, {:.4f}, {:.4f}) m unreachable",
                                    leg.index, cmd.p_target.x(), cmd.p_target.y(), cmd.p_target.z()));
        return;
      }
      q_[k] = q;
    }
    if (!within_limits(g, q_[k], 1e-6)) {
      stop(leg.index, fmt::format("leg {}: joint limit (L1 {:.5f}, L2 {:.5f}, theta3 {:.4f})",
                                  leg.index, q_[k].L1, q_[k].L2, q_[k].theta3));
      return;
    }
    if (!forward_kinematics(g, q_[k], kin_[k]).converged()) {
      stop(leg.index, fmt::format("leg {}: forward kinematics failed", leg.index));
      return;
    }
  }
  for (auto& l : legs_) l.since_broadcast += dt;
  pose_ = integrate_body(pose_, brain_.commanded, dt);
  t_ += dt;
}

void KinematicSimulation::fill_row() {
  row_.t = t_;
  row_.phi = brain_.phi;
  row_.beta = brain_.beta;
  row_.alpha = brain_.alpha;
  row_.body_x = pose_.x;
  row_.body_y = pose_.height;
  row_.body_z = pose_.z;
  row_.body_yaw = pose_.yaw;
  row_.cmd_vx = brain_.commanded.vx;
  row_.cmd_vz = brain_.commanded.vz;
  row_.cmd_wy = brain_.commanded.wy;
  row_.legs_active = deg_.phase == DegradedPhase::kWalking ? 5 : 6;
  row_.parked_leg = parked_leg();
  std::array<gait::GroundPoint<double>, 6> feet{};
  std::array<bool, 6> support{};
  for (int i = 0; i < 6; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    LegTelemetry& l = row_.legs[k];
    l.support = legs_[k].phase.support && i + 1 != parked_leg();
    l.phase = legs_[k].phase.phi_L;
    l.foot_W = foot_world(k);
    l.contact = l.foot_W.y() <= kContactTolerance;
    l.grounded = l.contact;
    l.L1 = q_[k].L1;
    l.L2 = q_[k].L2;
    l.theta3 = q_[k].theta3;
    // In the five-leg transition the gait is stopped: a foot on the ground supports.
    if (deg_.phase != DegradedPhase::kNone && deg_.phase != DegradedPhase::kWalking) l.support = l.contact;
    feet[k] = gait::GroundPoint<double>(l.foot_W.x(), l.foot_W.z());
    // The polygon of the feet on the ground: a support leg whose foot has not landed yet
    // bears nothing, a transfer foot that has not lifted yet still does.
    support[k] = l.contact;
  }
  const gait::SupportPolygon<double> poly = gait::support_polygon(feet, support);
  row_.stability_margin = gait::stability_margin(
      poly, gait::GroundPoint<double>(pose_.x, pose_.z), foothold_radius_);
  row_.ground_margin = row_.stability_margin;
}

}  // namespace hexplorer::sim
