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

/// The joint-range guard of position control: a velocity command toward the nearer end of
/// joint j's range is bounded so that the joint, coasting its motor lag from its measured
/// speed, stops half the target clearance inside that end:
///     v_cmd ≥ (lo + cl/2 − (q + v_meas τ_m)) / τ_m,   v_cmd ≤ (hi − cl/2 − (q + v_meas τ_m)) / τ_m.
/// Why: the position loop brakes onto its TARGET only.  A joint that runs ahead of a moving
/// target (the drive faster than its map says, a setpoint carried past a target that turned
/// back) is past it, moving away, and nothing slows it before the switch on the range end
/// (a fault); a bound on the distance alone (d/τ_m) lets a joint at speed coast past it.
/// Inactive unless the joint's predicted stop is within cl/2 + |v_cmd| τ_m of an end.
inline double range_guarded_velocity(const LegNodeModel& m, const LegNodeState& st, std::size_t j, double q,
                                     double v_cmd) noexcept {
  const LegGeometry& g = m.geometry;
  const std::array<double, 3> lo = joint_lower_limits(g), hi = joint_upper_limits(g);
  const double half = 0.5 * m.config.target_clearance[j];
  const double tau = m.config.motor_tau;
  const double stop = q + st.v_meas[j] * tau;
  return std::fmin(std::fmax(v_cmd, (lo[j] + half - stop) / tau), (hi[j] - half - stop) / tau);
}

/// Position control of the three joints toward `target`, moving at `target_rate` [unit/s]
/// (position_pi_step; zero for a fixed target), each command range-guarded
/// (range_guarded_velocity); true when all have arrived.
inline bool position_step(const LegNodeModel& m, LegNodeState& st, const JointCoords& target,
                          hal::LegCommands& cmd, const std::array<double, 3>& target_rate = {}) noexcept {
  const double t[3] = {target.L1, target.L2, target.theta3};
  const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
  bool arrived = true;
  for (std::size_t j = 0; j < 3; ++j) {
    const PositionPiOutput o = position_pi_step(m.position[j], st.ppi[j], t[j], q[j], target_rate[j]);
    cmd.pwm[j] = o.pwm;
    st.v_reference[j] = o.v_command;
    if (!o.arrived && std::isfinite(st.v_meas[j])) {
      const double v = range_guarded_velocity(m, st, j, q[j], o.v_command);
      if (v != o.v_command) {
        const double v_lim = feedforward_max_speed(m.position[j].feedforward);
        st.v_reference[j] = std::fmin(std::fmax(v, -v_lim), v_lim);
        cmd.pwm[j] = feedforward_pwm(m.position[j].feedforward, st.v_reference[j]);
      }
    }
    arrived = arrived && o.arrived;
  }
  return arrived;
}

}  // namespace detail_node
}  // namespace hexplorer::control
