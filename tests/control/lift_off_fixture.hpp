#pragma once
// A leg node walking on the ground whose gait step has just made it a transfer leg: φ = 0.72,
// β = 0.7 (φ_T = 1/15), φ frozen (rate 0), the foot at (0.11, −0.245, 0.02) in {L}.  Shared by
// the lift hold's and the lift-off unload's rule tests.
#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/gait/leg_gait.hpp"

namespace hexplorer::test {

inline void just_lifted_off(control::LegNodeModel& m, control::LegNodeState& st) {
  m.config.expect_ground_contact = true;
  st.mode = control::LegMode::kWalking;
  st.gait.started = st.gait.started_beta = true;
  st.gait.beta = 0.7;
  st.gait.phi = 0.72;
  st.gait.phase = gait::calc_leg_phase_state(0.72, 0.0, 0.7);
  st.kin.p_LegFoot = Vec3<double>(0.11, -0.245, 0.02);
}

}  // namespace hexplorer::test
