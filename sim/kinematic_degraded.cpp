// The kinematic simulation's degraded mode (kinematic_simulation.hpp, DegradedPhase;
// docs/gait.md "Walking on five legs"): the transition from six legs to five and the
// second-fault rule.
#include "hexplorer/sim/kinematic_simulation.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "hexplorer/gait/five_leg_phase.hpp"
#include "hexplorer/gait/stability_margin.hpp"
#include "hexplorer/gait/transfer_trajectory.hpp"

namespace hexplorer::sim {

namespace {
Eigen::Vector3d as_vec(const JointCoords& q) { return {q.L1, q.L2, q.theta3}; }
JointCoords as_joint(const Eigen::Vector3d& v) { return {v(0), v(1), v(2)}; }
/// A foot this close to its step target needs no step [m].
constexpr double kStepTolerance = 0.002;
/// A shift or sway stops this far inside a foot's CWV [m].
constexpr double kReachMargin = 0.002;
/// The most gait ticks in a row a lift waits for a foot coming down: 2 s, in which the height
/// loop (at U_max) lowers a late foot 10 cm, 2.5 times the 4 cm lift.
constexpr int kMaxWaitTicks = 20;
}  // namespace

const char* degraded_phase_name(DegradedPhase p) {
  switch (p) {
    case DegradedPhase::kNone: return "six legs";
    case DegradedPhase::kStopping: return "stopping";
    case DegradedPhase::kShifting: return "shifting";
    case DegradedPhase::kParking: return "parking";
    case DegradedPhase::kStepping: return "stepping";
    case DegradedPhase::kSwaying: return "swaying";
    case DegradedPhase::kWalking: return "five legs";
  }
  return "?";
}

const gait::GaitModels& KinematicSimulation::active_models() const {
  return deg_.phase == DegradedPhase::kWalking ? five_models_ : models_;
}

void KinematicSimulation::apply_faults() {
  for (std::size_t n = 0; n < config_.faults.size() && !halt_.halted; ++n) {
    const PlantFault& f = config_.faults[n];
    if (fault_applied_[n] || f.time > t_ + 1e-9) continue;
    fault_applied_[n] = true;
    const int leg = f.leg.value();
    const char* kind = plant_fault_kind_name(f.kind);
    if (deg_.phase != DegradedPhase::kNone) {
      // The parked leg's own later faults change nothing once it is parked: it is braked.
      if (leg == deg_.leg && deg_.phase == DegradedPhase::kWalking) continue;
      stop(leg, fmt::format("leg {}: {} fault while {} (leg {} parked since t = {:.2f} s: {}): halted", leg, kind,
                            deg_.phase == DegradedPhase::kWalking ? "walking on five legs" : "changing to five legs",
                            deg_.leg, deg_.since, plant_fault_kind_name(deg_.kind)));
      return;
    }
    // Only a dead hip encoder leaves the leg able to lift: the hip is braked and the screws,
    // position-controlled from their own encoders, still move the foot in the leg's plane.
    const bool can_lift = f.kind == PlantFaultKind::kHipEncoder;
    if (!can_lift || config_.on_leg_fault == control::LegFaultPolicy::kHalt) {
      stop(leg, fmt::format("leg {}: {} fault: halted ({})", leg, kind,
                            can_lift ? "--on-leg-fault halt" : "the leg cannot lift"));
      return;
    }
    deg_ = Degraded{};
    deg_.phase = DegradedPhase::kStopping;
    deg_.leg = leg;
    deg_.kind = f.kind;
    deg_.since = t_;
    deg_.theta3_braked = q_[static_cast<std::size_t>(leg - 1)].theta3;
  }
}

gait::SupportPolygon<double> KinematicSimulation::ground_polygon_without(int without) const {
  std::array<gait::GroundPoint<double>, 6> feet{};
  std::array<bool, 6> on{};
  for (std::size_t k = 0; k < 6; ++k) {
    const Eigen::Vector3d p = foot_world(k);
    feet[k] = gait::GroundPoint<double>(p.x(), p.z());
    on[k] = static_cast<int>(k) + 1 != without && in_contact(k);
  }
  return gait::support_polygon(feet, on);
}

double KinematicSimulation::margin_without(int without) const {
  return gait::stability_margin(ground_polygon_without(without), gait::GroundPoint<double>(pose_.x, pose_.z),
                                foothold_radius_);
}

double KinematicSimulation::lift_margin(int j) const {
  const gait::SupportPolygon<double> poly = ground_polygon_without(j);
  const gait::GroundPoint<double> c0(pose_.x, pose_.z);
  const double a = gait::stability_margin(poly, c0, foothold_radius_);
  const double b = gait::stability_margin(poly, gait::GroundPoint<double>(c0 + deg_.lift_travel), foothold_radius_);
  return std::min(a, b);
}

void KinematicSimulation::hold_for_a_tick(double phi_before) {
  // φ held and the body still for this tick: the support feet are told the body stands (the
  // lifting foot is at its boundary and must not run past it), a foot coming down keeps
  // coming down (the height loop).
  brain_.phi = phi_before;
  brain_.commanded.vx = brain_.commanded.vz = brain_.commanded.wy = 0.0;
  for (gait::LegGaitState& l : legs_) l.I.vx = l.I.vz = l.I.wy = 0.0;
}

void KinematicSimulation::guard_lift_off(double phi_before) {
  const double threshold = config_.five_leg.margin_threshold;
  for (std::size_t k = 0; k < 6; ++k) {
    const int j = static_cast<int>(k) + 1;
    if (j == deg_.leg || !legs_[k].phase.support) continue;
    const double phi_L = gait::leg_phase(brain_.phi, legs_[k].psi);
    if (!(phi_L > brain_.beta) || !(legs_[k].phase.phi_L <= brain_.beta)) continue;
    // Leg j lifts next tick.  A foot still in the air (its transfer trailing φ, which
    // stepped ahead when a leg at its boundary asked for it) lands first: the lift waits, φ
    // advancing only to just before j's lift-off, the body and the support feet still, while
    // the late foot comes down (its trajectory, or the height loop at U_max).
    bool others_down = true;
    for (std::size_t o = 0; o < 6; ++o)
      if (o != k && static_cast<int>(o) + 1 != deg_.leg && !in_contact(o)) others_down = false;
    if (!others_down) {
      // Bounded: a foot that has not come down in kMaxWaitTicks is not coming.
      if (++deg_.wait_run > kMaxWaitTicks) {
        stop(j, fmt::format("leg {}: its lift waited {:.1f} s for a foot that did not come down: halted", j,
                            kMaxWaitTicks * models_.brain.dt));
        return;
      }
      const double cap = phi_before + std::max(0.0, legs_[k].beta - legs_[k].phase.phi_L - gait::kPhaseNudge);
      const double phi_new = std::min(brain_.phi, cap);
      hold_for_a_tick(phi_before);
      brain_.phi = std::max(phi_before, phi_new);
      ++deg_.waits;
      return;
    }
    deg_.wait_run = 0;
    // Its transfer lasts (1 − β) of a cycle at the phase rate just granted; the COM travels
    // with the command meanwhile.
    const double rate = (brain_.phi - phi_before) / models_.brain.dt;
    const double t_transfer = rate > 0.0 ? (1.0 - brain_.beta) / rate : 0.0;
    const Eigen::Vector3d v_W = rotate_y(pose_.yaw, Eigen::Vector3d(brain_.commanded.vx, 0.0, brain_.commanded.vz));
    deg_.lift_travel = Eigen::Vector2d(v_W.x(), v_W.z()) * t_transfer;
    const double sm = lift_margin(j);
    if (sm >= threshold) {
      deg_.min_margin = std::min(deg_.min_margin, sm);
      if (deg_.sway_for == j) {
        deg_.after_sway = DegradedPhase::kNone;
        deg_.second_sway = false;
      }
      continue;
    }
    if (deg_.after_sway == DegradedPhase::kWalking && deg_.sway_for == j) {
      // Swayed already for this lift: it goes ahead while the margin stays positive; else
      // one more sway, the other way (start_sway), then a halt.
      if (sm > 0.0 || deg_.second_sway) {
        deg_.after_sway = DegradedPhase::kNone;
        deg_.min_margin = std::min(deg_.min_margin, sm);
        const bool second = deg_.second_sway;
        deg_.second_sway = false;
        if (sm > 0.0) continue;
        stop(j, fmt::format("leg {}: lifting it would leave S_M {:.3f} after {} sways: halted", j, sm,
                            second ? 2 : 1));
        return;
      }
      brain_.phi = phi_before;
      deg_.second_sway = true;
      if (!start_sway(j, DegradedPhase::kWalking, true))
        stop(j, fmt::format("leg {}: lifting it would leave S_M {:.3f} and the body cannot sway: halted", j, sm));
      return;
    }
    // The lift waits: φ holds and the body sways toward the remaining feet first.
    brain_.phi = phi_before;
    if (!start_sway(j, DegradedPhase::kWalking, false))
      stop(j, fmt::format("leg {}: lifting it would leave S_M {:.3f} and the body cannot sway: halted", j, sm));
    return;
  }
}

bool KinematicSimulation::move_support_foot(std::size_t k, const gait::BodyInputs& I, double dt, bool hip_braked) {
  const LegModel& leg = robot_.legs[k];
  const LegGeometry& g = leg.geometry;
  LegKinematicState ks = kin_[k];
  bool ok = true;
  auto rate = [&](const Eigen::Vector3d& q) -> Eigen::Vector3d {
    if (!forward_kinematics(g, as_joint(q), ks).converged()) {
      ok = false;
      return Eigen::Vector3d::Zero();
    }
    const Eigen::Vector3d v = gait::support_foot_velocity(I, leg.delta, robot_.rho, ks.p_LegFoot);  // (3.26)
    Eigen::Vector3d qdot;
    if (joint_velocities(g, ks, v, qdot) == JacobianStatus::kSingular) ok = false;
    if (hip_braked) qdot(2) = 0.0;
    return qdot;
  };
  const Eigen::Vector3d q0 = as_vec(q_[k]);
  const Eigen::Vector3d k1 = rate(q0);
  const Eigen::Vector3d k2 = rate(q0 + 0.5 * dt * k1);
  const Eigen::Vector3d k3 = rate(q0 + 0.5 * dt * k2);
  const Eigen::Vector3d k4 = rate(q0 + dt * k3);
  if (!ok) {
    stop(leg.index, fmt::format("leg {}: kinematics failed in the five-leg transition", leg.index));
    return false;
  }
  q_[k] = as_joint(q0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  if (!within_limits(g, q_[k], 1e-6) || !forward_kinematics(g, q_[k], kin_[k]).converged()) {
    stop(leg.index, fmt::format("leg {}: joint limit in the five-leg transition", leg.index));
    return false;
  }
  return true;
}

bool KinematicSimulation::place_foot(std::size_t k, const Eigen::Vector3d& p_L) {
  const LegModel& leg = robot_.legs[k];
  JointCoords q;
  if (inverse_kinematics(leg.geometry, p_L, q, q_[k].theta3) != IkStatus::kOk ||
      !within_limits(leg.geometry, q, 1e-6)) {
    stop(leg.index, fmt::format("leg {}: five-leg transition target ({:.4f}, {:.4f}, {:.4f}) m unreachable",
                                leg.index, p_L.x(), p_L.y(), p_L.z()));
    return false;
  }
  if (static_cast<int>(k) + 1 == deg_.leg) {
    // The braked hip: a target off the foot's ray would need it.
    if (std::abs(q.theta3 - deg_.theta3_braked) > 1e-9) {
      stop(leg.index, fmt::format("leg {}: the park path needs the braked hip", leg.index));
      return false;
    }
    q.theta3 = deg_.theta3_braked;
  }
  q_[k] = q;
  if (!forward_kinematics(leg.geometry, q_[k], kin_[k]).converged()) {
    stop(leg.index, fmt::format("leg {}: forward kinematics failed in the five-leg transition", leg.index));
    return false;
  }
  return true;
}

namespace {
/// How far a foot at p (leg frame) can move along u (leg frame, unit) and still end inside
/// the CWV [m]: to where the ray leaves it, less kReachMargin (from outside, through it and
/// to its far side); 0 when the ray never meets it.
double reach(const gait::LegGaitModel& m, const Eigen::Vector2d& p, const Eigen::Vector2d& u) {
  const RayResultTpl<double> r = ray_distance(m.cwv, p, u);
  if (r.status == RayStatus::kExit) return std::max(0.0, r.distance - kReachMargin);
  if (r.status == RayStatus::kEntry) {
    const RayResultTpl<double> through = ray_distance(m.cwv, Eigen::Vector2d(p + u * (r.distance + 1e-9)), u);
    if (through.status == RayStatus::kExit) return std::max(0.0, r.distance + through.distance - kReachMargin);
  }
  return 0.0;
}
/// {B} (x, z) → leg frame direction: R_y(δ)ᵀ.
Eigen::Vector2d to_leg(double delta, const Eigen::Vector2d& v_B) {
  const double c = std::cos(delta), s = std::sin(delta);
  return {c * v_B(0) - s * v_B(1), s * v_B(0) + c * v_B(1)};
}
}  // namespace

bool KinematicSimulation::start_sway(int lifted_leg, DegradedPhase then, bool second) {
  // First toward the centroid of the feet that stay down (every edge of their polygon
  // recedes from the COM on average); when that was not enough, away from the edges too
  // near the COM: the sum of their inward normals, each weighted by the COM's shortfall from
  // the target margin at the lift's start or end (alone, it runs into the lifting foot's CWV
  // boundary sooner than the centroid: docs/gait.md).  Body frame: the COM is its origin.
  std::array<gait::GroundPoint<double>, 6> feet{};
  std::array<bool, 6> on{};
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  int n = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    const Eigen::Vector3d p_B = body_from_leg(robot_.legs[k], robot_.rho, kin_[k].p_LegFoot);
    feet[k] = gait::GroundPoint<double>(p_B.x(), p_B.z());
    on[k] = static_cast<int>(k) + 1 != lifted_leg && in_contact(k);
    if (on[k]) {
      c += feet[k];
      ++n;
    }
  }
  if (n < 3 || !(c.norm() > 0.0)) return false;
  c /= n;
  double left = c.norm();
  if (second) {
    const gait::SupportPolygon<double> poly = gait::support_polygon(feet, on);
    const Eigen::Vector3d travel_B =
        rotate_y(-pose_.yaw, Eigen::Vector3d(deg_.lift_travel.x(), 0.0, deg_.lift_travel.y()));
    const Eigen::Vector2d com_end(travel_B.x(), travel_B.z());
    const double target = (config_.five_leg.margin_threshold + 0.01) * foothold_radius_;
    c = Eigen::Vector2d::Zero();
    for (std::size_t e = 0; e < poly.size; ++e) {
      const Eigen::Vector2d a = poly.vertex[e], b = poly.vertex[(e + 1) % poly.size];
      const Eigen::Vector2d t = (b - a).normalized();
      const Eigen::Vector2d nrm(-t.y(), t.x());  // inward: the polygon is counter-clockwise
      const double d = std::min(nrm.dot(-a), nrm.dot(com_end - a));
      if (d < target) c += (target - d) * nrm;
    }
    if (!(c.norm() > 0.0)) return false;
    left = foothold_radius_;  // bounded by the CWVs below; it stops once the margin is back
  }
  deg_.dir_B = c.normalized();

  // Within the CWVs the feet will walk in: the five-leg ones once walking (a foot swayed out
  // of its CWV would be pulled back in along the ground by its transfer target's clamp).
  const gait::GaitModels& limits =
      then == DegradedPhase::kWalking ? plans_[static_cast<std::size_t>(deg_.leg - 1)].models : models_;
  for (std::size_t k = 0; k < 6; ++k) {
    if (!in_contact(k)) continue;
    const Eigen::Vector2d p(kin_[k].p_LegFoot.x(), kin_[k].p_LegFoot.z());
    // (The lifting foot only within the six-leg CWV: it lifts from where the sway leaves it.)
    const gait::LegGaitModel& lim = static_cast<int>(k) + 1 == lifted_leg ? models_.legs[k] : limits.legs[k];
    left = std::min(left, reach(lim, p, to_leg(robot_.legs[k].delta, -deg_.dir_B)));
  }
  deg_.left = left;
  deg_.after_sway = then;
  deg_.sway_for = lifted_leg;
  deg_.phase = DegradedPhase::kSwaying;
  ++deg_.sways;
  return true;
}

bool KinematicSimulation::start_step() {
  const gait::FiveLegPlan& plan = plans_[static_cast<std::size_t>(deg_.leg - 1)];
  while (deg_.step < 5) {
    const int j = deg_.order[static_cast<std::size_t>(deg_.step)];
    const std::size_t k = static_cast<std::size_t>(j - 1);
    const gait::LegGaitModel& m = plan.models.legs[k];
    const Eigen::Vector2d p(kin_[k].p_LegFoot.x(), kin_[k].p_LegFoot.z());
    // Each foot steps to where the shift still to come will carry it onto its five-leg
    // start foothold c'_j: c'_j plus the body's shift, in the leg frame (the feet move by
    // minus the body's motion).
    const Eigen::Vector2d target = m.centre + to_leg(robot_.legs[k].delta, deg_.shift_B);
    if ((p - target).norm() <= kStepTolerance) {
      ++deg_.step;
      continue;
    }
    deg_.lift_travel = Eigen::Vector2d::Zero();
    const double sm = lift_margin(j);
    if (sm < config_.five_leg.margin_threshold) {
      if (deg_.after_sway == DegradedPhase::kStepping) {  // one sway per step
        stop(j, fmt::format("leg {}: the five-leg transition cannot lift it (S_M {:.3f} < {:.3f} after a sway)", j,
                            sm, config_.five_leg.margin_threshold));
        return false;
      }
      if (!start_sway(j, DegradedPhase::kStepping, false)) {
        stop(j, fmt::format("leg {}: the five-leg transition cannot sway the body", j));
        return false;
      }
      return true;
    }
    deg_.after_sway = DegradedPhase::kNone;
    deg_.min_margin = std::min(deg_.min_margin, sm);
    deg_.stepping = true;
    deg_.from = kin_[k].p_LegFoot;
    deg_.step_to = target;
    deg_.s = 0.0;
    // The three-stage profile's peak speed: 5h/T lifting and lowering, 3.75 D/T across
    // (smoothstep stages of 0.3, 0.4, 0.3 of T): T for a peak of 2.5 U_max, the gait's own
    // transfers' peak (transfer_trajectory.hpp).
    const double h = m.y_clear - m.y_support;
    const double D = (p - target).norm();
    deg_.length = std::max(5.0 * h, 3.75 * D) / (2.5 * models_.brain.u_max);
    return true;
  }
  // Every foot placed: the shift, no further than every planted foot's CWV allows.
  double left = deg_.shift_B.norm();
  deg_.dir_B = left > 0.0 ? Eigen::Vector2d(deg_.shift_B / left) : Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < 6; ++k) {
    if (!in_contact(k)) continue;
    const Eigen::Vector2d p(kin_[k].p_LegFoot.x(), kin_[k].p_LegFoot.z());
    left = std::min(left, reach(models_.legs[k], p, to_leg(robot_.legs[k].delta, -deg_.dir_B)));
  }
  deg_.left = left;
  deg_.phase = DegradedPhase::kShifting;
  return true;
}

void KinematicSimulation::resume_on_five() {
  // The ring's sense for the heading the walk resumes on (five_leg_ring_sense).
  five_models_ = plans_[static_cast<std::size_t>(deg_.leg - 1)].models;
  const int sense = gait::five_leg_ring_sense(brain_.alpha, deg_.leg);
  for (gait::LegGaitModel& m : five_models_.legs) m.parked_sense = sense;
  for (std::size_t k = 0; k < 6; ++k) {
    if (static_cast<int>(k) + 1 == deg_.leg) continue;
    gait::leg_gait_reset(five_models_.legs[k], legs_[k], kin_[k].p_LegFoot);
  }
  // Every leg down: the last of the sequence has just touched down, the first lifts next.
  brain_.phi = std::floor(brain_.phi) + 1.0 + gait::kFiveLegStartPhase;
  // β at once at least the five-leg bound: its rate limit (brain_step) guards transfer legs
  // a rising β would turn into support legs, and here every leg is in support.
  brain_.beta = std::max(brain_.beta, gait::kFiveLegDutyFactorFloor);
  brain_.commanded = gait::BodyInputs{};
  deg_.phase = DegradedPhase::kWalking;
  deg_.resumed = t_;
}

void KinematicSimulation::transition_tick(double dt) {
  const std::size_t g = static_cast<std::size_t>(deg_.leg - 1);
  const gait::FiveLegPlan& plan = plans_[g];
  const double u_max = models_.brain.u_max;
  switch (deg_.phase) {
    case DegradedPhase::kStopping: {
      // The body stops; support feet hold; feet in the air come straight down at U_max (a
      // transfer target is always inside the CWV, so below it is reachable) — the faulty one
      // too: straight down is a motion in its leg plane, the screws' alone.
      bool all_down = true;
      for (std::size_t k = 0; k < 6; ++k) {
        if (in_contact(k)) continue;
        const gait::LegGaitModel& m = models_.legs[k];
        Eigen::Vector3d p = kin_[k].p_LegFoot;
        p.y() = std::max(m.y_support, p.y() - u_max * dt);
        if (!place_foot(k, p)) return;
        if (!in_contact(k)) all_down = false;
      }
      if (!all_down) break;
      // The shift: away from the faulty foot along its own ray (hip → foot), so that foot,
      // if down, moves radially in its leg plane and the braked hip stays still; by the
      // plan's offset projected on that ray.  First, while the faulty foot still bears load
      // (its screws self-lock, its hip is braked), the five others step one at a time to
      // where that shift will carry them onto their five-leg footholds: five feet down at
      // every step (four when the faulty foot was in the air).
      const Eigen::Vector2d plan_dir = plan.body_shift.norm() > 0.0 ? plan.body_shift.normalized()
                                                                     : Eigen::Vector2d::Zero();
      Eigen::Vector2d dir = plan_dir;
      if (in_contact(g)) {
        const Eigen::Vector3d f = body_from_leg(robot_.legs[g], robot_.rho, kin_[g].p_LegFoot);
        const Eigen::Vector3d h = body_from_leg(robot_.legs[g], robot_.rho, Eigen::Vector3d::Zero());
        const Eigen::Vector2d ray(f.x() - h.x(), f.z() - h.z());
        if (ray.norm() > 0.0) dir = -ray.normalized();
      }
      deg_.shift_B = dir * (plan.body_shift.norm() * std::max(0.0, dir.dot(plan_dir)));
      // The gap's neighbours first, then round the ring.
      const int n1 = deg_.leg % 6 + 1, n2 = (deg_.leg + 4) % 6 + 1;
      deg_.order = {n1, n2, (deg_.leg + 1) % 6 + 1, (deg_.leg + 2) % 6 + 1, (deg_.leg + 3) % 6 + 1};
      deg_.step = 0;
      deg_.stepping = false;
      deg_.phase = DegradedPhase::kStepping;
      start_step();
      break;
    }
    case DegradedPhase::kShifting:
    case DegradedPhase::kSwaying: {
      const double step = std::min(config_.transition_speed * dt, deg_.left);
      const gait::BodyInputs I{deg_.dir_B.x() * step / dt, deg_.dir_B.y() * step / dt, 0.0, 0.0};
      for (std::size_t k = 0; k < 6; ++k)
        if (in_contact(k) && !move_support_foot(k, I, dt, k == g)) return;
      pose_ = integrate_body(pose_, I, dt);
      deg_.left -= step;
      const bool swaying = deg_.phase == DegradedPhase::kSwaying;
      const int lifting = deg_.sway_for;
      const bool enough = swaying && lift_margin(lifting) >= config_.five_leg.margin_threshold + 0.01;
      if (deg_.left > 1e-12 && !enough) break;
      if (swaying) {
        deg_.phase = deg_.after_sway;
        if (deg_.phase == DegradedPhase::kStepping) start_step();
        break;
      }
      // Lift the faulty leg: five feet stay down.
      const double sm = margin_without(deg_.leg);
      deg_.min_margin = std::min(deg_.min_margin, sm);
      if (sm < config_.five_leg.margin_threshold) {
        stop(deg_.leg, fmt::format("leg {}: cannot lift it clear (S_M {:.3f} < {:.3f})", deg_.leg, sm,
                                   config_.five_leg.margin_threshold));
        return;
      }
      // Park: straight up to the clearance height, then along its ray to the workspace
      // centre's radius — the screws alone, the hip braked.
      const gait::LegGaitModel& m = models_.legs[g];
      const Eigen::Vector3d p0 = kin_[g].p_LegFoot;
      const Eigen::Vector3d up(p0.x(), std::max(p0.y(), m.y_clear), p0.z());
      const Eigen::Vector2d ray(p0.x(), p0.z());
      const Eigen::Vector2d park = ray.normalized() * m.centre.norm();
      deg_.path = {p0, up, Eigen::Vector3d(park.x(), up.y(), park.y())};
      deg_.length = (up - p0).norm() + (deg_.path[2] - up).norm();
      deg_.s = 0.0;
      deg_.phase = DegradedPhase::kParking;
      break;
    }
    case DegradedPhase::kParking: {
      deg_.s = std::min(deg_.length, deg_.s + u_max * dt);
      const double l0 = (deg_.path[1] - deg_.path[0]).norm();
      Eigen::Vector3d p;
      if (deg_.s <= l0 && l0 > 0.0) {
        p = deg_.path[0] + (deg_.path[1] - deg_.path[0]) * (deg_.s / l0);
      } else {
        const double l1 = (deg_.path[2] - deg_.path[1]).norm();
        p = l1 > 0.0 ? Eigen::Vector3d(deg_.path[1] + (deg_.path[2] - deg_.path[1]) * ((deg_.s - l0) / l1))
                     : deg_.path[2];
      }
      if (!place_foot(g, p)) return;
      if (deg_.s < deg_.length) break;
      resume_on_five();
      break;
    }
    case DegradedPhase::kStepping: {
      if (!deg_.stepping) {
        start_step();
        break;
      }
      const int j = deg_.order[static_cast<std::size_t>(deg_.step)];
      const std::size_t k = static_cast<std::size_t>(j - 1);
      const gait::LegGaitModel& m = plan.models.legs[k];
      deg_.s = std::min(1.0, deg_.s + dt / deg_.length);
      const Eigen::Vector3d p =
          gait::transfer_target(m.transfer, deg_.s, deg_.from, deg_.step_to, m.y_support, m.y_clear);
      if (!place_foot(k, p)) return;
      if (deg_.s < 1.0) break;
      deg_.stepping = false;
      ++deg_.step;
      start_step();
      break;
    }
    case DegradedPhase::kNone:
    case DegradedPhase::kWalking: break;
  }
  for (auto& l : legs_) l.since_broadcast += dt;
  t_ += dt;
}

std::vector<ReportField> KinematicSimulation::report_fields() const {
  std::vector<ReportField> f;
  f.push_back({"world", world_json(WorldOptions{}, WorldSupport{}, WorldDefaults{}, config_.start)});
  const bool five = deg_.phase == DegradedPhase::kWalking;
  f.push_back({"legs_active", five ? "5" : "6"});
  f.push_back({"on_leg_fault", json_string(control::to_string(config_.on_leg_fault))});
  if (deg_.phase == DegradedPhase::kNone) {
    f.push_back({"degraded_since", "null"});
    f.push_back({"degraded_fault", "null"});
  } else {
    f.push_back({"degraded_since", json_number(deg_.since)});
    f.push_back({"degraded_fault", fmt::format("{{\"leg\":{},\"kind\":{},\"time\":{}}}", deg_.leg,
                                               json_string(plant_fault_kind_name(deg_.kind)),
                                               json_number(deg_.since))});
  }
  f.push_back({"five_legs_since", json_number(deg_.resumed)});
  f.push_back({"transition_min_stability_margin",
               std::isfinite(deg_.min_margin) ? json_number(deg_.min_margin) : std::string("null")});
  f.push_back({"five_leg_sways", std::to_string(deg_.sways)});
  f.push_back({"lift_waits", std::to_string(deg_.waits)});
  f.push_back({"five_leg_ring_sense", deg_.phase == DegradedPhase::kWalking ? std::to_string(ring_sense()) : "null"});
  if (!config_.faults.empty()) f.push_back({"injected_faults", plant_faults_json(config_.faults)});
  return f;
}

}  // namespace hexplorer::sim
