#pragma once
/// \file leg_transition.hpp
/// The leg node's part of the five-leg transition (docs/gait.md "Walking on five legs", the
/// node backends): the brain stops the gait, steps the five healthy feet one at a time onto
/// their five-leg start footholds, parks the faulty leg, and walks on with the five-leg
/// gait.  The leg's modes:
///
///     WALKING --pause(g)--> PAUSED (foot down, braked) --step--> STEPPING --landed--> PAUSED
///     PAUSED --broadcast--> WALKING (the five-leg gait of g)
///     FAULTED (hip encoder) --park--> PARKING --clear--> PARKED (braked)
///
///  - pause: a support foot holds braked (the lead screws self-lock); a transfer foot goes
///    straight down from its target to the support height under position control (below the
///    target is reachable: a transfer target is inside the CWV), then brakes.  The request
///    names the faulty leg g: from it on the node runs on the five-leg models of g with the
///    ring sense σ of the last broadcast's heading (five_leg_ring_sense), which the brain
///    derives from the same heading (LegNode picks the model: leg_node.hpp);
///  - step: the three-stage transfer profile (transfer_trajectory.hpp) from the foot to the
///    five-leg workspace centre c'_j at the support height, its peak 2.5 × the transition
///    speed (as the gait's own transfers peak at 2.5 U_max), over
///    T = max(5 h, 3.75 D) / (2.5 U): 5h/T lifting and lowering, 3.75 D/T across;
///  - park (the faulty leg, a dead hip encoder: the hip can neither be measured nor held
///    under control, the screws can): straight up to the clearance height, then along the
///    foot's ray from the hip to the workspace centre's radius — both in the leg's plane, so
///    the screws alone move the foot with the hip still (no hip duty: unloaded, its gearbox
///    friction holds it) — at the transition speed, then braked.
/// Real-time safe.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hexplorer/control/leg_faults.hpp"
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/leg_position_control.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/gait/five_leg_phase.hpp"
#include "hexplorer/gait/transfer_trajectory.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/gait/support_velocity.hpp"
#include "hexplorer/kinematics/inverse_kinematics.hpp"
#include "hexplorer/kinematics/workspace.hpp"

namespace hexplorer::control {

/// Whether a fault leaves the leg able to lift and walk on: a dead hip encoder (the hip
/// braked, the screws position-controlled from their own encoders).  Not one told by the
/// hip's limit switch (kCountAwayFromSwitch): that hip stands at its range's end, where the
/// five-leg plans leave the neighbours no room from it.  Every other fault halts.
constexpr bool liftable_fault(FaultReason reason, std::uint8_t joint, FaultDetail detail) noexcept {
  return reason == FaultReason::kEncoder && joint == 2 && detail != FaultDetail::kCountAwayFromSwitch;
}

/// The transition modes (leg_transition.hpp).
constexpr bool transition_mode(LegMode m) noexcept {
  return m == LegMode::kPaused || m == LegMode::kStepping || m == LegMode::kParking || m == LegMode::kParked;
}

namespace detail_node {

inline void reset_position_loops(LegNodeState& st) noexcept {
  position_pi_reset(st.ppi[0], st.q.L1);
  position_pi_reset(st.ppi[1], st.q.L2);
  position_pi_reset(st.ppi[2], st.q.theta3);
}

/// Whether this leg is the faulty one of the transition: its hip gets no duty.
inline bool hip_dead(const LegNodeModel& m, const LegNodeState& st) noexcept { return st.parked_leg == m.index; }

/// A walking leg (or the faulty one, FAULTED) told to pause for faulty leg `g` (1..6) by a
/// request whose next broadcast is `tick`.
inline void start_pause(const LegNodeModel& m, LegNodeState& st, int g, std::uint32_t tick) noexcept {
  st.parked_leg = g;
  st.pause_tick = tick;
  st.parked_sense = gait::five_leg_ring_sense(st.last_alpha, g);
  const bool faulty = g == m.index;
  const bool down = st.motion.support && (st.velocity_controlled || !st.transfer_target_valid);
  // A healthy transfer foot comes down below its target — a late touch-down's is its landing
  // point, the support command carrying no transfer target — the faulty one below where it
  // is (a vertical move keeps the foot in the leg's plane: the hip stays still).
  const Vec3<double> above = faulty ? st.kin.p_LegFoot : st.late_touchdown_active ? st.p_late : st.motion.p_target;
  st.transition_from = st.kin.p_LegFoot;
  st.transition_to = down ? st.kin.p_LegFoot : Vec3<double>(above(0), m.gait.y_support - st.gait.I.heave, above(2));
  st.transition_down = down;
  st.transition_contact_time = 0.0;
  reset_position_loops(st);
  enter(st, LegMode::kPaused);
}

/// The five-leg start foothold (x, z) in {L}: where the foot is in its support stroke at the
/// five-leg walk's start phase (gait::kFiveLegStartPhase, β at least the five-leg floor),
/// along the support motion of the last command (eq. 3.26 at the CWV' centre) — the chord of
/// CWV' through c'_j, from its front end (touch-down, φ_S = 0) to its rear one (lift-off,
/// φ_S = 1), 10 % in from each end.  A foot on the centre instead would reach its rear
/// boundary long before its lift (the last legs of the sequence have most of a stroke to
/// go) and pull φ ahead: measured on Bullet, the governor then held the body at its floor.
/// With no command: c'_j.
inline Vec2<double> five_leg_start_foothold(const LegNodeModel& m, const LegNodeState& st) noexcept {
  const Vec2<double> c = m.gait.centre;
  const Vec3<double> v = gait::support_foot_velocity(st.gait.I, m.gait.delta, m.gait.rho,
                                                     Vec3<double>(c(0), m.gait.y_support, c(1)));
  const Vec2<double> u(v(0), v(2));
  if (!(u.norm() > 1e-9) || m.gait.parked_leg < 1) return c;
  const Vec2<double> uh = u / u.norm();
  const RayResultTpl<double> fwd = ray_distance(m.gait.cwv, c, uh);
  const RayResultTpl<double> back = ray_distance(m.gait.cwv, c, Vec2<double>(-uh));
  if (fwd.status != RayStatus::kExit || back.status != RayStatus::kExit) return c;
  const double beta = std::fmax(st.gait.beta, gait::kFiveLegDutyFactorFloor);
  const double psi = gait::five_leg_relative_phase<double>(m.index, m.gait.parked_leg, m.gait.parked_sense);
  const double phi_L = std::fmod(gait::kFiveLegStartPhase + psi, 1.0);
  const double phi_S = phi_L <= beta ? phi_L / beta : 1.0;
  const double f = 0.1 + 0.8 * phi_S;
  return c + uh * (-back.distance + f * (back.distance + fwd.distance));
}

/// A broadcast sent before the pause (its tick earlier than the pause's; the difference read
/// modulo 2³², as the ticks wrap): a leg in the transition walks on none.  A bus orders frames
/// per kind only, so one sent before the pause can reach the leg after it, and would start a
/// paused leg — the faulty one too — walking on the six-leg gait.
inline bool stale_broadcast(const LegNodeState& st, const GaitBroadcastMsg& b) noexcept {
  return transition_mode(st.mode) && static_cast<std::int32_t>(b.tick - st.pause_tick) < 0;
}

/// A paused leg told to step onto its five-leg start foothold.
inline void start_step(const LegNodeModel& m, LegNodeState& st) noexcept {
  st.transition_from = st.kin.p_LegFoot;
  const Vec2<double> to = five_leg_start_foothold(m, st);
  st.transition_to = Vec3<double>(to(0), m.gait.y_support - st.gait.I.heave, to(1));
  const double h = std::fmax(0.0, m.gait.y_clear - m.gait.y_support);
  const double D = std::hypot(st.transition_to(0) - st.transition_from(0), st.transition_to(2) - st.transition_from(2));
  const double u = std::fmax(1e-3, m.config.transition_speed);
  st.transition_duration = std::fmax(5.0 * h, 3.75 * D) / (2.5 * u);
  st.transition_s = 0.0;
  st.transition_down = false;
  st.transition_contact_time = 0.0;
  reset_position_loops(st);
  enter(st, LegMode::kStepping);
}

/// The faulty leg (FAULTED, a liftable fault) told to park.
inline void start_park(const LegNodeModel& m, LegNodeState& st) noexcept {
  const Vec3<double> p0 = st.kin.p_LegFoot;
  const double y_up = std::fmax(p0(1), m.gait.y_clear - st.gait.I.heave);
  const double r = std::hypot(p0(0), p0(2));
  const double rc = m.gait.centre.norm();
  st.transition_from = p0;
  st.transition_via = Vec3<double>(p0(0), y_up, p0(2));
  st.transition_to = r > 0.0 ? Vec3<double>(p0(0) * rc / r, y_up, p0(2) * rc / r) : st.transition_via;
  st.transition_s = 0.0;  // the distance covered along the path [m]
  st.transition_down = false;
  reset_position_loops(st);
  enter(st, LegMode::kParking);
}

/// Position control of the foot toward `p` (closed-form IK, kept inside the joint ranges);
/// with `hip_still` the hip gets no duty (its encoder is dead) and the IK keeps θ3.
inline bool transition_move(const LegNodeModel& m, LegNodeState& st, const Vec3<double>& p, bool hip_still,
                            hal::LegCommands& cmd) noexcept {
  cmd.brake = false;
  JointCoords qt = st.q_target;
  const IkStatus ik = inverse_kinematics(m.geometry, p, qt, st.q.theta3);
  if (ik == IkStatus::kOk || ik == IkStatus::kOutsideLimits) st.q_target = inside_clearance(m, qt);
  if (hip_still) st.q_target.theta3 = st.q.theta3;
  const bool arrived = position_step(m, st, st.q_target, cmd);
  if (hip_still) {
    cmd.pwm[2] = 0.0;
    st.v_reference[2] = 0.0;
  }
  return arrived;
}

/// A foot coming down has landed once its contact switch has stayed closed this long [s]: a
/// foot braked at the first closing can bounce off its spring (measured on Bullet).
inline constexpr double kTransitionContactTime = 0.05;

/// One tick of a transition mode.
inline hal::LegCommands transition_step(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                        double dt) noexcept {
  hal::LegCommands cmd = braked();
  const bool ground = m.config.expect_ground_contact;
  st.transition_contact_time = s.foot_contact ? st.transition_contact_time + dt : 0.0;
  const bool landed = ground && st.transition_contact_time >= kTransitionContactTime - 1e-9;
  switch (st.mode) {
    case LegMode::kPaused: {
      if (st.transition_down) break;
      const bool arrived = transition_move(m, st, st.transition_to, hip_dead(m, st), cmd);
      if (landed || (!ground && arrived) || seconds_between(st.t_mode, st.now) > m.config.transition_timeout) {
        st.transition_down = true;
        cmd = braked();
      }
      break;
    }
    case LegMode::kStepping: {
      st.transition_s = std::fmin(1.0, st.transition_s + dt / st.transition_duration);
      const Vec2<double> to(st.transition_to(0), st.transition_to(2));
      const Vec3<double> p = gait::transfer_target(m.gait.transfer, st.transition_s, st.transition_from, to,
                                                   st.transition_to(1), m.gait.y_clear - st.gait.I.heave);
      const bool arrived = transition_move(m, st, p, false, cmd);
      const bool down = ground ? landed && st.transition_s > 0.5 : arrived && st.transition_s >= 1.0;
      if (down || (st.transition_s >= 1.0 && seconds_between(st.t_mode, st.now) >
                                                   st.transition_duration + m.config.transition_timeout)) {
        st.transition_down = true;
        cmd = braked();
        enter(st, LegMode::kPaused);
      }
      break;
    }
    case LegMode::kParking: {
      st.transition_s += std::fmax(1e-3, m.config.transition_speed) * dt;
      const double l0 = (st.transition_via - st.transition_from).norm();
      const double l1 = (st.transition_to - st.transition_via).norm();
      Vec3<double> p = st.transition_to;
      if (st.transition_s < l0) p = st.transition_from + (st.transition_via - st.transition_from) * (st.transition_s / l0);
      else if (st.transition_s < l0 + l1) p = st.transition_via + (st.transition_to - st.transition_via) * ((st.transition_s - l0) / l1);
      const bool arrived = transition_move(m, st, p, true, cmd);
      if ((arrived && st.transition_s >= l0 + l1) ||
          seconds_between(st.t_mode, st.now) > (l0 + l1) / std::fmax(1e-3, m.config.transition_speed) +
                                                   m.config.transition_timeout) {
        cmd = braked();
        enter(st, LegMode::kParked);
      }
      break;
    }
    default: break;  // parked: braked (the screws self-lock, the hip is held by its brake)
  }
  return cmd;
}

/// A mode change of the transition for this leg (`me`) in any mode but FAULTED.
inline void transition_request(const LegNodeModel& m, LegNodeState& st, const ModeChangeMsg& mc) noexcept {
  const int g = mc.leg;
  if (g < 1 || g > 6) return;
  switch (mc.request) {
    case ModeRequest::kPause:
      if (st.mode == LegMode::kWalking) start_pause(m, st, g, mc.tick);
      break;
    case ModeRequest::kStep:
      if (g == m.index && st.mode == LegMode::kPaused && st.transition_down && !hip_dead(m, st)) start_step(m, st);
      break;
    case ModeRequest::kPark:
      if (g == m.index && st.mode == LegMode::kPaused && hip_dead(m, st)) start_park(m, st);
      break;
    default: break;
  }
}

/// The messages a FAULTED leg still takes: with a fault that leaves it able to lift, the
/// brain's pause (its foot comes down, the screws alone) and park orders (the rest waits in
/// its queues as before).
inline void faulted_messages(const LegNodeModel& m, LegNodeState& st, Transport& tx) noexcept {
  if (!liftable_fault(st.fault, st.fault_joint, st.fault_detail)) return;
  const Endpoint me = leg_endpoint(m.index);
  constexpr int kMaxDrain = 16;
  for (int k = 0; k < kMaxDrain; ++k) {
    ModeChangeMsg mc{};
    if (!receive_message(tx, me, mc)) break;
    if (mc.leg != m.index) continue;
    if (mc.request == ModeRequest::kPause) {
      // The broadcasts queued while it was FAULTED were sent before the pause: stale.
      start_pause(m, st, m.index, mc.tick);
      return;
    }
    if (mc.request == ModeRequest::kPark) {
      st.parked_leg = m.index;
      start_park(m, st);
      return;
    }
  }
}

}  // namespace detail_node
}  // namespace hexplorer::control
