#pragma once
/// \file leg_walking.hpp
/// The leg node's WALKING mode (thesis §5.1, §5.2): at each broadcast (10 Hz) the gait step
/// and the phase estimate back; at each control tick (100 Hz) the foot's motion in one of
/// three regimes:
///  - support (or planted): eq. 3.26 at the reference foot (eq. 3.26 integrated from the
///    foot at the start of support) plus `support_position_gain` × the horizontal error
///    (position feedback: the thesis had none), and the gait's body-height loop (§5.2.1, its
///    vertical foot velocity) → joint velocities through the Jacobian (eq. 4.20), each rate
///    toward the nearer end of its range at most (distance to `target_clearance` inside it)
///    / τ_m (a foot put down outside the workspace at the support height is held there
///    instead of driving a screw onto its switch) → velocity PI + feed-forward per joint;
///    a foot there whose contact switch is open searches down for the ground
///    (leg_ground_search.hpp);
///  - late touch-down: a support that begins with the foot in the air (a squeezed transfer)
///    first puts it on its foothold at the support height under position control — the
///    foothold carried with the ground from the tick the support began (eq. 3.26), its rate
///    fed to the joints' position loops — until it is down (contact, or at that height);
///  - lift-off unload: a lift-off whose foot's switch is closed first rises under the
///    support step, moving with the ground, until the switch opens (leg_lift_unload.hpp);
///  - lift hold: a leg due to lift off without the brain's permit keeps its foot in support
///    (leg_lift_hold.hpp), a bounded wait for the feet that must carry the body without it;
///  - transfer: the foot target → closed-form IK (kept `target_clearance` inside the joint
///    range) → position PI per joint, its command range-guarded (a joint stops inside its
///    range whatever its target does: leg_position_control.hpp).  At each broadcast the gait's transfer re-anchoring is
///    moved from the measured foot to the target this node was commanding (see
///    walking_broadcast_step), so a trailing foot does not pull its own target back.
/// Real-time safe.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hexplorer/control/leg_faults.hpp"
#include "hexplorer/control/leg_ground_search.hpp"
#include "hexplorer/control/leg_lift_hold.hpp"
#include "hexplorer/control/leg_lift_unload.hpp"
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/leg_position_control.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/control/velocity_pi.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/kinematics/inverse_kinematics.hpp"
#include "hexplorer/kinematics/jacobian.hpp"

namespace hexplorer::control {
namespace detail_node {

inline void start_walking(const LegNodeModel& m, LegNodeState& st) noexcept {
  enter(st, LegMode::kWalking);
  gait::leg_gait_reset(m.gait, st.gait, st.kin.p_LegFoot);
  st.velocity_controlled = false;
  position_pi_reset(st.ppi[0], st.q.L1);
  position_pi_reset(st.ppi[1], st.q.L2);
  position_pi_reset(st.ppi[2], st.q.theta3);
  st.no_contact_time = 0.0;
  clear_ground_search(st);
  st.lift_armed = st.lift_hold = st.lift_hold_expired = false;
  st.lift_hold_elapsed = 0.0;
  st.unloading = st.late_touchdown_active = false;
}

/// Whether this tick is a late touch-down: a support that begins with the foot still in the
/// air, more than the gait's early-touch-down height above the ground.
inline bool late_touchdown(const LegNodeModel& m, const LegNodeState& st, bool contact) noexcept {
  return st.motion.support && !st.motion.planted && !st.velocity_controlled && st.transfer_target_valid &&
         !contact && st.kin.p_LegFoot(1) > m.gait.y_support - st.gait.I.heave + m.gait.early_touchdown_height;
}

/// Late touch-down, one tick: position control onto the foothold at the support height,
/// the foothold moving with the ground.  A foot that lands at rest in {L} is dragged over the
/// ground until the support step's drives reach the support velocity (their lag τ_m: U τ_m,
/// 1.35 mm at 2.7 cm/s); carried along eq. 3.26 from the tick the support began (midpoint
/// rule), with its rate fed to the position loops so they track it instead of trailing it
/// by 1/k_p, the foot meets the ground already moving with it.  Only where the transfer has time to spare
/// (ground_carry); elsewhere the foothold is held.
inline hal::LegCommands walking_late_touchdown_step(const LegNodeModel& m, LegNodeState& st, double dt) noexcept {
  hal::LegCommands cmd;
  cmd.brake = false;
  st.no_contact_time = 0.0;
  const gait::BodyInputs& I = st.gait.I;
  const bool carried = st.late_touchdown_active && ground_carry(m, st) && dt > 0.0;
  if (!st.late_touchdown_active) {
    st.late_touchdown_active = true;
    st.p_late = Vec3<double>(st.gait.foothold(0), 0.0, st.gait.foothold(1));
  } else if (carried) {
    Vec3<double> v = gait::support_foot_velocity(I, m.gait.delta, m.gait.rho, st.p_late);
    v(1) = 0.0;
    const Vec3<double> p_mid = st.p_late + 0.5 * dt * v;
    Vec3<double> v_mid = gait::support_foot_velocity(I, m.gait.delta, m.gait.rho, p_mid);
    v_mid(1) = 0.0;
    st.p_late += dt * v_mid;
  }
  const Vec3<double> p_end(st.p_late(0), m.gait.y_support - I.heave, st.p_late(2));
  JointCoords qt = st.q_target;
  const IkStatus ik = inverse_kinematics(m.geometry, p_end, qt, st.q.theta3);
  const bool reached = ik == IkStatus::kOk || ik == IkStatus::kOutsideLimits;
  if (reached) st.q_target = inside_clearance(m, qt);
  // The target's rate: J⁻¹ v at the foot (eq. 4.20), v the carried point's (eq. 3.26); none
  // where the Jacobian is singular or the target unreachable (a fixed target then).
  std::array<double, 3> rate{};
  if (carried && reached) {
    Vec3<double> v = gait::support_foot_velocity(I, m.gait.delta, m.gait.rho, st.p_late);
    v(1) = 0.0;
    if (joint_velocities(m.geometry, st.kin, v, st.qdot_ref) != JacobianStatus::kSingular)
      for (std::size_t j = 0; j < 3; ++j) rate[j] = st.qdot_ref(static_cast<Eigen::Index>(j));
  }
  position_step(m, st, st.q_target, cmd, rate);
  return cmd;
}

/// Support, one tick: velocity control of the foot (eq. 3.26 + position feedback + the
/// body-height loop, lowered by the ground search) through the Jacobian (eq. 4.20); the
/// contact check.
inline hal::LegCommands walking_support_step(const LegNodeModel& m, LegNodeState& st, bool contact, double dt,
                                             Transport& tx) noexcept {
  hal::LegCommands cmd;
  cmd.brake = false;
  st.transfer_target_valid = false;
  if (!st.velocity_controlled) {
    for (auto& v : st.vpi) velocity_pi_reset(v);
    st.p_support_ref = st.kin.p_LegFoot;
  }
  st.velocity_controlled = true;
  // Position feedback in support (the thesis has none, §5.2.1): the foot velocity of eq.
  // 3.26 at the REFERENCE foot, plus k_p × the horizontal error (bounded), so joint-rate
  // errors (the coarse hip, its backlash, the PIs' transients) do not add up over a stroke;
  // y keeps the gait's height loop.  The reference advances by the midpoint rule.
  const gait::BodyInputs& I = st.gait.I;
  const Vec3<double> v_ref = gait::support_foot_velocity(I, m.gait.delta, m.gait.rho, st.p_support_ref);
  Vec3<double> corr = m.config.support_position_gain * (st.p_support_ref - st.kin.p_LegFoot);
  corr(1) = 0.0;
  const double cn = corr.norm();
  if (cn > m.config.support_correction_max) corr *= m.config.support_correction_max / cn;
  st.v_LegFoot_cmd = v_ref + corr;
  st.v_LegFoot_cmd(1) = st.motion.v_LegFoot(1);
  // Ground search (§3.2): a foot that should be down — in support, or planted on its
  // foothold before it (late touch-down) — with its switch open has the height loop's
  // target lowered by the depth searched so far; the depth is held once it is loaded.
  support_ground_step(m, st, contact, dt);
  if (st.search_depth > 0.0)
    st.v_LegFoot_cmd(1) = ground_search_height_rate(m.gait.height_gain, m.gait.max_height_rate,
                                                    m.gait.y_support - I.heave, st.search_depth, st.kin.p_LegFoot(1));
  const Vec3<double> p_mid = st.p_support_ref + 0.5 * dt * v_ref;
  st.p_support_ref += dt * gait::support_foot_velocity(I, m.gait.delta, m.gait.rho, p_mid);
  st.p_support_ref(1) = st.kin.p_LegFoot(1);
  if (joint_velocities(m.geometry, st.kin, st.v_LegFoot_cmd, st.qdot_ref) == JacobianStatus::kSingular) {
    leg_node_fault(m, st, tx, FaultReason::kKinematics, kNoJoint, 0.0, FaultDetail::kJacobianSingular);
    return braked();
  }
  // The joint ranges bound the support motion too: a joint rate toward the nearer end of
  // its range is at most (distance to `target_clearance` inside that end) / τ_m, so the
  // joint slows to a stop that far inside — and is pushed back if it is closer — instead
  // of running onto its switch (a fault).  Inactive in the range's interior.  Why: a foot
  // put down outside the workspace at the support height (ground higher than planned)
  // would otherwise have the body-height loop drive a screw below L_min; held, the foot
  // stays a little above the support height until the stroke carries it back inside.
  {
    const LegGeometry& g = m.geometry;
    const std::array<double, 3>& cl = m.config.target_clearance;
    const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
    const std::array<double, 3> lo = joint_lower_limits(g), hi = joint_upper_limits(g);
    const double tau = m.config.motor_tau;
    for (std::size_t j = 0; j < 3; ++j) {
      double& r = st.qdot_ref(static_cast<Eigen::Index>(j));
      r = std::fmax(r, (lo[j] + cl[j] - q[j]) / tau);
      r = std::fmin(r, (hi[j] - cl[j] - q[j]) / tau);
    }
  }
  for (std::size_t j = 0; j < 3; ++j) {
    st.v_reference[j] = st.qdot_ref(static_cast<Eigen::Index>(j));
    cmd.pwm[j] = velocity_pi_step(m.velocity[j], st.vpi[j], st.v_reference[j], st.v_meas[j]).pwm;
  }
  // Contact: only where the gait expects the foot loaded, and only once the ground search
  // (if any) has run to its depth without finding it.
  const double phi_S = st.gait.phase.phi_S;
  if (m.config.expect_ground_contact && !st.motion.planted && st.gait.phase.support &&
      phi_S > m.config.contact_window_lo && phi_S < m.config.contact_window_hi &&
      ground_search_exhausted(m.config, st.search_depth, contact)) {
    st.no_contact_time += dt;
    if (st.no_contact_time > m.config.contact_debounce) {
      leg_node_fault(m, st, tx, FaultReason::kContactLost, kNoJoint, st.no_contact_time);
      return braked();
    }
  } else {
    st.no_contact_time = 0.0;
  }
  return cmd;
}

/// Transfer, one tick: the foot target through the closed-form IK (eqs. 4.15–4.19) to the
/// joints' position control (§5.2.2).
inline hal::LegCommands walking_transfer_step(const LegNodeModel& m, LegNodeState& st, Transport& tx) noexcept {
  hal::LegCommands cmd;
  cmd.brake = false;
  if (st.velocity_controlled) {
    position_pi_reset(st.ppi[0], st.q.L1);
    position_pi_reset(st.ppi[1], st.q.L2);
    position_pi_reset(st.ppi[2], st.q.theta3);
  }
  st.velocity_controlled = false;
  st.no_contact_time = 0.0;
  clear_ground_search(st);  // lifted: the next support searches afresh
  st.transfer_target_valid = true;
  st.late_touchdown_active = false;
  JointCoords qt = st.q_target;
  const IkStatus ik = inverse_kinematics(m.geometry, st.motion.p_target, qt, st.q.theta3);
  if (ik == IkStatus::kUnreachable || ik == IkStatus::kInvalidInput) {
    leg_node_fault(m, st, tx, FaultReason::kKinematics, kNoJoint, 0.0,
                   ik == IkStatus::kUnreachable ? FaultDetail::kIkUnreachable : FaultDetail::kIkInvalidTarget);
    return braked();
  }
  if (ik == IkStatus::kOutsideLimits) {
    // A target on the CWV boundary lands on a limit only to rounding: clamp that.  More
    // than `ik_limit_tolerance` beyond a limit is a target the leg must not chase (it
    // would drive the joint onto its switch): a fault naming the joint and the excess.
    const LegGeometry& g = m.geometry;
    const double q[3] = {qt.L1, qt.L2, qt.theta3};
    const std::array<double, 3> lo = joint_lower_limits(g), hi = joint_upper_limits(g);
    for (std::size_t j = 0; j < 3; ++j) {
      const double excess = std::fmax(lo[j] - q[j], q[j] - hi[j]);
      if (excess > m.config.ik_limit_tolerance[j]) {
        leg_node_fault(m, st, tx, FaultReason::kKinematics, static_cast<std::uint8_t>(j), excess,
                       FaultDetail::kIkJointLimit);
        return braked();
      }
    }
  }
  qt = inside_clearance(m, qt);
  st.q_target = qt;
  position_step(m, st, qt, cmd);
  return cmd;
}

/// One walking control tick: the gait's motion command, then its regime.
inline hal::LegCommands walking_step(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                     double dt, Transport& tx) noexcept {
  const double since = seconds_between(st.t_broadcast, st.now);
  st.gait.since_broadcast = since;
  const bool contact = s.foot_contact;
  // A lift-off held for the brain's permit (leg_lift_hold.hpp): a support tick.
  if (lift_hold_step(m, st, since, dt, contact)) {
    st.motion = gait::LegMotionCommand{};
    st.motion.v_LegFoot = gait::support_motion_velocity(m.gait, st.gait, st.kin.p_LegFoot);
    return walking_support_step(m, st, contact, dt, tx);
  }
  // A lift-off unloading its foot (leg_lift_unload.hpp): a support tick.
  if (lift_unload_step(m, st, since, dt, contact)) return walking_support_step(m, st, contact, dt, tx);
  st.motion = gait::leg_motion_command(m.gait, st.gait, st.kin.p_LegFoot, since, contact);
  // A leg whose support begins while its foot is still in the air — more than the gait's
  // early-touch-down height above the ground — has a transfer to finish, not a ground point
  // to hold (its drives trailed a transfer squeezed by a fast phase): switched to the
  // support velocity there, the height loop would lower it where it is, outside the
  // workspace at the ground.  It keeps position control on the transfer's end — the
  // foothold itself at the support height, inside the joint ranges, not the transfer's
  // last joint target (a broadcast after the trajectory's end re-anchors that on the foot
  // wherever it is) — until it is down (its contact switch closed, or at that height); the
  // support reference then starts where it landed.  Contact ends it too: a foot on ground
  // higher than planned is down, and position control on a fixed joint target would drag
  // it along the ground as the body moves.
  if (late_touchdown(m, st, contact)) return walking_late_touchdown_step(m, st, dt);
  if (st.motion.support) return walking_support_step(m, st, contact, dt, tx);
  return walking_transfer_step(m, st, tx);
}

/// A gait broadcast received while walking: the gait step (eqs. 3.15–3.29), the phase
/// estimate φ_i back to the brain (§5.1).
inline void walking_broadcast_step(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                   const GaitBroadcastMsg& b, Transport& tx) noexcept {
  const Endpoint me = leg_endpoint(m.index);
  gait::GaitBroadcast gb;
  gb.I = gait::BodyInputs{b.vx, b.vz, b.wy, b.heave};
  gb.alpha = b.alpha;
  gb.beta = b.beta;
  gb.phi = b.phi;
  gb.dt = b.dt;
  gb.direction = b.direction;
  gb.tick = b.tick;
  const bool was_transfer = !st.gait.phase.support && st.transfer_target_valid;
  const bool was_support = !st.gait.started || st.gait.phase.support;
  const gait::LegGaitOutput o =
      gait::leg_gait_step(m.gait, st.gait, gb, st.kin.p_LegFoot, s.foot_contact, liftoff_lead(m, st));
  lift_hold_at_broadcast(m, st, was_support);
  lift_unload_at_broadcast(m, st, was_support, s.foot_contact);
  // Transfer re-anchoring on the COMMAND, not on the lagging foot.  The gait re-anchors its
  // transfer target (§5.2.2) at each broadcast to the foot it is given (leg_gait.hpp:
  // transfer_offset = foot − nominal).  With real drives the foot trails the target that
  // moved on since the last broadcast, so anchoring to the measured foot would pull the
  // target back to the foot ten times a second (a sawtooth that eats the lift).
  // Mid-transfer (a transfer leg before and after this broadcast) the anchor is moved to the
  // target this node was commanding, so the target is continuous and the position loop
  // catches up; lift-off and touch-down still use the measured foot.
  if (was_transfer && !o.support) st.gait.transfer_offset += st.motion.p_target - st.kin.p_LegFoot;
  st.t_broadcast = st.now;
  st.phi_estimate = o.phi_estimate;
  st.last_tick = b.tick;
  ++st.broadcasts;
  PhaseEstimateMsg e{};
  e.phi_estimate = o.phi_estimate;
  e.tick = b.tick;
  e.leg = static_cast<std::uint8_t>(m.index);
  e.support = o.support;
  // A held lift-off, and a foot that should be down by now but is not — its trajectory run
  // to the foothold (φ_T ≥ touchdown_phase) or its support begun (late touch-down, §3.2) —
  // ask φ to wait (leg_lift_hold.hpp): the broadcast φ, flagged.
  if (st.lift_hold || landing_late(m, st, s.foot_contact)) {
    e.phi_estimate = b.phi;
    e.lift_hold = true;
  }
  send_message(tx, me, kBrainEndpoint, e);
  ++st.estimates_sent;
}

}  // namespace detail_node
}  // namespace hexplorer::control
