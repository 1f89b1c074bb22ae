#pragma once
/// \file leg_node_reports.hpp
/// What a leg node tells the brain (messages.hpp): its fault (FaultMsg), the result of its
/// homing (HomeResultMsg) and its state (LegStateMsg, with the switch bits).  Real-time safe.
#include <cmath>
#include <cstdint>

#include "hexplorer/control/leg_ground_search.hpp"
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/hal/leg_io.hpp"

namespace hexplorer::control {
namespace detail_node {

inline std::uint8_t switch_bits(const hal::LegSensors& s) noexcept {
  std::uint8_t b = 0;
  if (s.screw_under_travel[0]) b |= kSwitchL1Under;
  if (s.screw_under_travel[1]) b |= kSwitchL2Under;
  if (s.hip_under_travel) b |= kSwitchHipUnder;
  if (s.hip_over_travel) b |= kSwitchHipOver;
  if (s.estop_line) b |= kSwitchEStopLine;
  if (s.estop_latched) b |= kSwitchEStopLatched;
  if (s.foot_contact) b |= kSwitchContact;
  return b;
}

/// The joint named by a limit-switch bit set (first of L1, L2, hip).
inline std::uint8_t joint_of_switches(std::uint8_t bits) noexcept {
  if (bits & kSwitchL1Under) return 0;
  if (bits & kSwitchL2Under) return 1;
  if (bits & (kSwitchHipUnder | kSwitchHipOver)) return 2;
  return kNoJoint;
}

inline void send_fault(const LegNodeModel& m, const LegNodeState& st, Transport& tx) noexcept {
  FaultMsg f{};
  f.time = hal::to_seconds(st.fault_time);
  f.value = st.fault_value;
  f.leg = static_cast<std::uint8_t>(m.index);
  f.reason = st.fault;
  f.joint = st.fault_joint;
  f.mode = st.mode_at_fault;
  f.detail = st.fault_detail;
  send_message(tx, leg_endpoint(m.index), kBrainEndpoint, f);
}

inline void send_home_result(const LegNodeModel& m, const LegNodeState& st, Transport& tx, bool ok) noexcept {
  HomeResultMsg r{};
  r.duration = st.homing_duration;
  r.hip_span = st.hip_span;
  for (std::size_t j = 0; j < 3; ++j) r.counts_at_home[j] = static_cast<std::int32_t>(std::lround(st.home_count[j]));
  r.leg = static_cast<std::uint8_t>(m.index);
  r.ok = ok;
  r.reason = ok ? FaultReason::kNone : st.fault;
  r.joint = ok ? kNoJoint : st.fault_joint;
  send_message(tx, leg_endpoint(m.index), kBrainEndpoint, r);
}

inline void send_state(const LegNodeModel& m, const LegNodeState& st, const hal::LegSensors& s,
                       std::uint32_t tick, Transport& tx) noexcept {
  LegStateMsg r{};
  const double nan = std::nan("");
  r.L1 = st.homed ? st.q.L1 : nan;
  r.L2 = st.homed ? st.q.L2 : nan;
  r.theta3 = st.homed ? st.q.theta3 : nan;
  r.x = st.kin.p_LegFoot(0);
  r.y = st.kin.p_LegFoot(1);
  r.z = st.kin.p_LegFoot(2);
  r.phi_L = st.gait.phase.phi_L;
  r.tick = tick;
  r.leg = static_cast<std::uint8_t>(m.index);
  r.mode = st.mode;
  r.support = reported_support(m, st, s.foot_contact);
  r.switches = switch_bits(s);
  r.fault = st.fault;
  send_message(tx, leg_endpoint(m.index), kBrainEndpoint, r);
}

}  // namespace detail_node
}  // namespace hexplorer::control
