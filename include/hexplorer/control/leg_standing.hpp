#pragma once
/// \file leg_standing.hpp
/// The leg node's STANDING mode: position control of the three joints to the start pose
/// (the CWV centre at the support height), then READY.  Real-time safe.
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_reports.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/leg_position_control.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/hal/leg_io.hpp"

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
}  // namespace hexplorer::control
