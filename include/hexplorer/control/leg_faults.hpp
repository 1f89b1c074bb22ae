#pragma once
/// \file leg_faults.hpp
/// How a leg node faults (`leg_node_fault`: brake, report, stop the phase estimates) and the
/// checks that fault or halt it outside the modes' own logic: implausible joint readings,
/// the E-stop latch and the limit switches, a silent brain.  Real-time safe.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_reports.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/hal/clock.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::control {

/// Faults the leg: brakes from this tick on, reports at once (and again every
/// `fault_repeat`), stops the phase estimates.  A second fault does not overwrite the first.
inline void leg_node_fault(const LegNodeModel& m, LegNodeState& st, Transport& tx, FaultReason reason,
                           std::uint8_t joint = kNoJoint, double value = 0.0,
                           FaultDetail detail = FaultDetail::kNone) noexcept {
  if (st.mode == LegMode::kFaulted) return;
  st.fault_detail = detail;
  const bool homing = st.mode == LegMode::kHoming;
  st.mode_at_fault = st.mode;
  st.fault = reason;
  st.fault_joint = joint;
  st.fault_value = value;
  st.fault_time = st.now;
  detail_node::enter(st, LegMode::kFaulted);
  st.commands = detail_node::braked();
  if (homing) {
    st.homing_duration = detail_node::seconds_between(st.t_stage, st.now);
    detail_node::send_home_result(m, st, tx, false);
  }
  detail_node::send_fault(m, st, tx);
  st.t_fault_sent = st.now;
}

namespace detail_node {

/// The joint readings (homed) against the mechanical range: false, and a fault when they
/// are `used`, for a reading more than `reading_margin` outside it.
inline bool readings_plausible(const LegNodeModel& m, LegNodeState& st, bool used, Transport& tx) noexcept {
  const LegNodeConfig& c = m.config;
  const LegGeometry& g = m.geometry;
  const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
  const std::array<double, 3> lo = joint_lower_limits(g), hi = joint_upper_limits(g);
  bool plausible = true;
  for (std::size_t j = 0; j < 3 && plausible; ++j) {
    const double excess = std::fmax(lo[j] - q[j], q[j] - hi[j]);
    if (used && excess > c.reading_margin[j]) {
      plausible = false;
      leg_node_fault(m, st, tx, FaultReason::kKinematics, static_cast<std::uint8_t>(j), excess,
                     FaultDetail::kReadingOutOfRange);
    }
  }
  return plausible;
}

/// The fault of a limit switch reached (`bits`: the first joint among them).  The switches
/// sit at the range ends (an under-travel switch at the lower, the hip's over-travel one at the upper),
/// so a count further than `switch_count_tolerance` from that end is the encoder's fault
/// (kEncoder, kCountAwayFromSwitch, the distance as the figure), not the joint's: a frozen hip
/// count whose live hip ran onto its switch must not read as a limit-switch fault.
inline void limit_switch_fault(const LegNodeModel& m, LegNodeState& st, Transport& tx, std::uint8_t bits) noexcept {
  const std::uint8_t j = joint_of_switches(bits);
  if (j == kNoJoint) return;
  const LegGeometry& g = m.geometry;
  const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
  const std::array<double, 3> lo = joint_lower_limits(g), hi = joint_upper_limits(g);
  const bool upper = j == 2 && (bits & kSwitchHipOver) != 0;
  const double away = std::fabs(q[j] - (upper ? hi[j] : lo[j]));
  if (st.homed && away > m.config.switch_count_tolerance[j])
    leg_node_fault(m, st, tx, FaultReason::kEncoder, j, away, FaultDetail::kCountAwayFromSwitch);
  else
    leg_node_fault(m, st, tx, FaultReason::kLimitSwitch, j);
}

/// The switches: the E-stop latch (reported on its rising edge; a fault outside the reset
/// that starts homing) and the limit switches (any in READY/WALKING, one newly reached while
/// STANDING).
inline void check_switches(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s, Transport& tx) noexcept {
  const std::uint8_t sw = switch_bits(s);
  const std::uint8_t limits = sw & (kSwitchL1Under | kSwitchL2Under | kSwitchHipUnder | kSwitchHipOver);
  if (st.mode != LegMode::kFaulted) {
    if (s.estop_latched && !st.estop_seen) {
      EStopMsg e{};
      e.leg = static_cast<std::uint8_t>(m.index);
      e.line = s.estop_line;
      e.latched = true;
      send_message(tx, leg_endpoint(m.index), kBrainEndpoint, e);
    }
    const bool resetting = st.mode == LegMode::kHoming && st.stage == HomingStage::kEStopReset;
    if (s.estop_latched && st.mode != LegMode::kUnhomed && !resetting)
      leg_node_fault(m, st, tx, FaultReason::kEStopLatched);
    else if ((st.mode == LegMode::kReady || st.mode == LegMode::kWalking) && limits != 0)
      limit_switch_fault(m, st, tx, limits);
    else if (st.mode == LegMode::kStanding && (limits & ~st.prev_switches) != 0)
      limit_switch_fault(m, st, tx, limits & ~st.prev_switches);
  }
  st.estop_seen = s.estop_latched;
  st.prev_switches = limits;
}

/// The brain link: a walking leg with no broadcast for `brain_timeout` halts itself
/// (kBrainSilent) and reports it.
inline void check_brain_link(const LegNodeModel& m, LegNodeState& st, hal::Time now, Transport& tx) noexcept {
  const LegNodeConfig& c = m.config;
  if (st.mode == LegMode::kWalking && seconds_between(st.t_broadcast, now) > c.brain_timeout) {
    st.fault = FaultReason::kBrainSilent;
    st.fault_time = now;
    st.mode_at_fault = LegMode::kWalking;
    enter(st, LegMode::kHalted);
    send_fault(m, st, tx);
  }
}

}  // namespace detail_node

}  // namespace hexplorer::control
