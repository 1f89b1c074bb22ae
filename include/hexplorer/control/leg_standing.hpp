#pragma once
/// \file leg_standing.hpp
/// The leg node's STANDING mode: position control of the three joints to the start pose
/// (the CWV centre at the support height), then READY.  Real-time safe, but for
/// `leg_node_assume_standing` (a start-up step).
#include "hexplorer/control/leg_homing.hpp"
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_reports.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/leg_position_control.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::control {
namespace detail_node {

inline void start_standing(const LegNodeModel& m, LegNodeState& st) noexcept {
  enter(st, LegMode::kStanding);
  position_pi_reset(st.ppi[0], st.q.L1);
  position_pi_reset(st.ppi[1], st.q.L2);
  position_pi_reset(st.ppi[2], st.q.theta3);
  (void)m;
}

/// One standing tick: toward the start pose; on arrival READY (braked, its state reported).
inline hal::LegCommands standing_step(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                      Transport& tx) noexcept {
  hal::LegCommands cmd = braked();
  cmd.brake = false;
  if (position_step(m, st, m.q_start, cmd)) {
    enter(st, LegMode::kReady);
    cmd = braked();
    send_state(m, st, s, 0, tx);
  }
  return cmd;
}

}  // namespace detail_node

/// Puts a leg node that has not ticked yet into the state a bring-up leaves it in, for a leg
/// that already stands at its start pose `m.q_start` with sensors `s` at `now`: HOMED at
/// zero homing time, with the encoder zeros homing would have found there (each joint's
/// count such that joints_from_counts(s) = q_start: the count at L_min, L_min, θ3_max a
/// switch would have marked, §2.2.4), forward kinematics on the robot's assembly branch,
/// then READY, braked.  The first broadcast starts the walk.  Not real-time (the assembly
/// by continuation from home, forward_kinematics.hpp `assemble`); false if the start pose
/// does not assemble.
inline bool leg_node_assume_standing(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                     hal::Time now) noexcept {
  using namespace detail_node;
  const LegGeometry& g = m.geometry;
  const JointCoords& q = m.q_start;
  const double zero[3] = {g.L1_min, g.L2_min, g.theta3_max};
  const double at[3] = {q.L1, q.L2, q.theta3};
  for (std::size_t j = 0; j < 3; ++j)
    st.home_count[j] = static_cast<double>(s.counts[j]) - (at[j] - zero[j]) / m.resolution[j];
  st.hip_under_count = st.home_count[2] - (g.theta3_max - g.theta3_min) / m.resolution[2];
  st.hip_span = g.theta3_max - g.theta3_min;
  st.homing_duration = 0.0;
  st.screw_done = {true, true};
  st.stage = HomingStage::kHipProtract;
  st.homed = true;
  st.now = now;
  st.started = true;
  st.t_heartbeat = now;
  st.prev_switches = 0;
  joints_from_counts(m, st, s);
  NaturalCoords n;
  if (!assemble(g, st.q.L1, st.q.L2, n)) return false;
  st.kin.natural = n;
  st.kin.valid = true;
  st.kin.has_previous = false;
  if (!forward_kinematics(g, st.q, st.kin, m.config.fk).converged()) return false;
  for (auto& v : st.vpi) velocity_pi_reset(v);
  position_pi_reset(st.ppi[0], st.q.L1);
  position_pi_reset(st.ppi[1], st.q.L2);
  position_pi_reset(st.ppi[2], st.q.theta3);
  enter(st, LegMode::kReady);
  st.commands = braked();
  return true;
}

}  // namespace hexplorer::control
