#pragma once
/// \file leg_homing.hpp
/// The leg node's HOMING mode (thesis §2.2.4, §5.1), one tick at a time, and the joint
/// coordinates it defines (the counts at the switches are the zeros).
///
/// Homing (§2.2.4), velocity-controlled at the homing speeds, each stage with a timeout:
///  1. both screws retract until their under-travel switches (L = L_min);
///  2. the hip retracts until its under-travel IR limit (θ3_min, the span check);
///  3. the hip protracts until its over-travel IR limit, which defines θ3_max.
/// The count at each switch is taken where the switch was crossed (the sampled count
/// corrected by half a period of the estimated velocity).  A switch not reached within
/// its stage's timeout is a fault (kHomingTimeout), never a hang; a measured hip span
/// more than `hip_span_tolerance` off the model's is kHomingInconsistent.
/// Real-time safe.
#include <cmath>
#include <cstddef>

#include "hexplorer/control/leg_faults.hpp"
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_reports.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/control/velocity_pi.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::control {
namespace detail_node {

inline void start_homing(const LegNodeModel& m, LegNodeState& st) noexcept {
  enter(st, LegMode::kHoming);
  st.stage = HomingStage::kEStopReset;
  st.t_stage = st.now;
  st.screw_done = {false, false};
  st.homed = false;
  for (auto& v : st.vpi) velocity_pi_reset(v);
  (void)m;
}

inline void start_stage(LegNodeState& st, HomingStage s) noexcept {
  st.stage = s;
  st.t_stage = st.now;
  for (auto& v : st.vpi) velocity_pi_reset(v);
}

/// The count where the switch was crossed: the sample corrected by half a period of motion.
inline double crossing_count(const LegNodeModel& m, const LegNodeState& st, const hal::LegSensors& s,
                             std::size_t j) noexcept {
  return static_cast<double>(s.counts[j]) - st.v_meas[j] * 0.5 * m.config.dt / m.resolution[j];
}

inline void joints_from_counts(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s) noexcept {
  const LegGeometry& g = m.geometry;
  st.q.L1 = g.L1_min + (static_cast<double>(s.counts[0]) - st.home_count[0]) * m.resolution[0];
  st.q.L2 = g.L2_min + (static_cast<double>(s.counts[1]) - st.home_count[1]) * m.resolution[1];
  st.q.theta3 = g.theta3_max + (static_cast<double>(s.counts[2]) - st.home_count[2]) * m.resolution[2];
}

/// Homing, one tick: returns the commands.
inline hal::LegCommands homing_step(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                    Transport& tx) noexcept {
  const LegNodeConfig& c = m.config;
  hal::LegCommands cmd;
  cmd.brake = false;
  const double t_stage = seconds_between(st.t_stage, st.now);
  switch (st.stage) {
    case HomingStage::kEStopReset:
      if (s.estop_latched) {
        if (s.estop_line) {
          leg_node_fault(m, st, tx, FaultReason::kEStopLatched);
          return braked();
        }
        cmd = braked();
        cmd.estop_reset = true;
        if (t_stage > 0.1) {  // the latch did not clear
          leg_node_fault(m, st, tx, FaultReason::kEStopLatched);
          return braked();
        }
        return cmd;
      }
      start_stage(st, HomingStage::kScrews);
      st.t_mode = st.now;
      return braked();
    case HomingStage::kScrews: {
      for (std::size_t j = 0; j < 2; ++j) {
        if (!st.screw_done[j] && s.screw_under_travel[j]) {
          st.screw_done[j] = true;
          st.home_count[j] = crossing_count(m, st, s, j);
        }
        if (!st.screw_done[j]) {
          cmd.pwm[j] = velocity_pi_step(m.velocity[j], st.vpi[j], -c.screw_home_speed, st.v_meas[j]).pwm;
          st.v_reference[j] = -c.screw_home_speed;
        }
      }
      if (st.screw_done[0] && st.screw_done[1]) {
        start_stage(st, HomingStage::kHipRetract);
        return braked();
      }
      if (t_stage > c.screw_home_timeout) {
        leg_node_fault(m, st, tx, FaultReason::kHomingTimeout, st.screw_done[0] ? 1 : 0, t_stage);
        return braked();
      }
      return cmd;
    }
    case HomingStage::kHipRetract:
      if (s.hip_under_travel) {
        st.hip_under_count = crossing_count(m, st, s, 2);
        start_stage(st, HomingStage::kHipProtract);
        return braked();
      }
      if (t_stage > c.hip_home_timeout) {
        leg_node_fault(m, st, tx, FaultReason::kHomingTimeout, 2, t_stage);
        return braked();
      }
      cmd.pwm[2] = velocity_pi_step(m.velocity[2], st.vpi[2], -c.hip_home_speed, st.v_meas[2]).pwm;
      st.v_reference[2] = -c.hip_home_speed;
      return cmd;
    case HomingStage::kHipProtract:
      if (s.hip_over_travel) {
        st.home_count[2] = crossing_count(m, st, s, 2);
        st.hip_span = (st.home_count[2] - st.hip_under_count) * m.resolution[2];
        st.homing_duration = seconds_between(st.t_mode, st.now);
        const double span_model = m.geometry.theta3_max - m.geometry.theta3_min;
        if (std::fabs(st.hip_span - span_model) > c.hip_span_tolerance) {
          leg_node_fault(m, st, tx, FaultReason::kHomingInconsistent, 2, st.hip_span);
          return braked();
        }
        st.homed = true;
        joints_from_counts(m, st, s);
        reset_to_home(m.geometry, st.kin);
        forward_kinematics(m.geometry, st.q, st.kin, c.fk);
        enter(st, LegMode::kHomed);
        send_home_result(m, st, tx, true);
        return braked();
      }
      if (t_stage > c.hip_home_timeout) {
        leg_node_fault(m, st, tx, FaultReason::kHomingTimeout, 2, t_stage);
        return braked();
      }
      cmd.pwm[2] = velocity_pi_step(m.velocity[2], st.vpi[2], c.hip_home_speed, st.v_meas[2]).pwm;
      st.v_reference[2] = c.hip_home_speed;
      return cmd;
  }
  return braked();
}

}  // namespace detail_node
}  // namespace hexplorer::control
