#pragma once
// One message of every kind the transport carries (control/messages.hpp), for the tests that
// send them all: the brain's five to the legs, a leg's six to the brain (allocation-free).
#include <cstdint>

#include "hexplorer/control/transport.hpp"

namespace hexplorer::test {

/// The brain's messages, through `brain` (GAIT_BROADCAST, SEND_UPDATE, MODE_CHANGE, HOME to
/// `home_leg`, HEARTBEAT).
inline void send_brain_kinds(control::Transport& brain, std::uint32_t round, std::uint8_t home_leg) noexcept {
  using namespace control;
  send_message(brain, kBrainEndpoint, kAllLegs, GaitBroadcastMsg{0.01, 0, 0, 0, 0, 0.6, 0.1 * round, 0.1, 1, round});
  send_message(brain, kBrainEndpoint, kAllLegs, SendUpdateMsg{round});
  send_message(brain, kBrainEndpoint, kAllLegs, ModeChangeMsg{ModeRequest::kWalk, 0, FaultReason::kNone});
  send_message(brain, kBrainEndpoint, leg_endpoint(home_leg), HomeCommandMsg{home_leg});
  send_message(brain, kBrainEndpoint, kAllLegs, HeartbeatMsg{round, kBrainEndpoint, 4, FaultReason::kNone});
}

/// Leg `leg`'s messages, through `legs` (PHASE_ESTIMATE, LEG_STATE, HOME_RESULT, ESTOP, FAULT,
/// HEARTBEAT).
inline void send_leg_kinds(control::Transport& legs, std::uint32_t round, std::uint8_t leg) noexcept {
  using namespace control;
  send_message(legs, leg, kBrainEndpoint, PhaseEstimateMsg{0.1 * round, round, leg, true});
  send_message(legs, leg, kBrainEndpoint,
               LegStateMsg{0.05, 0.05, 0, 0.1, -0.24, 0, 0.5, round, leg, LegMode::kWalking, true, 0, FaultReason::kNone});
  send_message(legs, leg, kBrainEndpoint, HomeResultMsg{20, 1.04, {1, 2, 3}, leg, true, FaultReason::kNone, kNoJoint});
  send_message(legs, leg, kBrainEndpoint, EStopMsg{leg, false, false});
  send_message(legs, leg, kBrainEndpoint, FaultMsg{1.0, 2.0, leg, FaultReason::kEncoder, 1, LegMode::kWalking});
  send_message(legs, leg, kBrainEndpoint, HeartbeatMsg{round, leg, 5, FaultReason::kNone});
}

}  // namespace hexplorer::test
