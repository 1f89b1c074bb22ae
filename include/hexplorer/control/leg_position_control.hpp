#pragma once
/// \file leg_position_control.hpp
/// Position control of a leg's three joints toward a joint target (standing, transfer, a
/// late touch-down; thesis §5.2.2), the target kept inside the joint ranges.  Real-time safe.
#include <array>
#include <cmath>
#include <cstddef>

#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::control {
namespace detail_node {

/// A joint target kept `target_clearance` inside each joint's range (the switches sit on the
/// range ends: a target on an end would trip one however well the joint arrives).
inline JointCoords inside_clearance(const LegNodeModel& m, JointCoords q) noexcept {
  const LegGeometry& g = m.geometry;
  const std::array<double, 3>& cl = m.config.target_clearance;
  q.L1 = std::fmin(std::fmax(q.L1, g.L1_min + cl[0]), g.L1_max - cl[0]);
  q.L2 = std::fmin(std::fmax(q.L2, g.L2_min + cl[1]), g.L2_max - cl[1]);
  q.theta3 = std::fmin(std::fmax(q.theta3, g.theta3_min + cl[2]), g.theta3_max - cl[2]);
  return q;
}

/// Position control of the three joints toward `target`, moving at `target_rate` [unit/s]
/// (position_pi_step; zero for a fixed target); true when all have arrived.
inline bool position_step(const LegNodeModel& m, LegNodeState& st, const JointCoords& target,
                          hal::LegCommands& cmd, const std::array<double, 3>& target_rate = {}) noexcept {
  const double t[3] = {target.L1, target.L2, target.theta3};
  const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
  bool arrived = true;
  for (std::size_t j = 0; j < 3; ++j) {
    const PositionPiOutput o = position_pi_step(m.position[j], st.ppi[j], t[j], q[j], target_rate[j]);
    cmd.pwm[j] = o.pwm;
    st.v_reference[j] = o.v_command;
    arrived = arrived && o.arrived;
  }
  return arrived;
}

}  // namespace detail_node
}  // namespace hexplorer::control
