// The node backends' five-leg degraded mode in telemetry and report (node_degraded.hpp).
#include "hexplorer/sim/node_degraded.hpp"

#include <cmath>

#include <fmt/format.h>

#include "hexplorer/control/leg_transition.hpp"

namespace hexplorer::sim {

bool node_legs_active_telemetry(const std::vector<PlantFault>& faults, control::LegFaultPolicy policy) {
  if (policy != control::LegFaultPolicy::kWalkOn) return false;
  for (const PlantFault& f : faults)
    if (f.kind == PlantFaultKind::kHipEncoder) return true;
  return false;
}

bool node_degraded_reported(const std::vector<PlantFault>& faults, control::LegFaultPolicy policy,
                            const control::BrainNodeState& brain) {
  return node_legs_active_telemetry(faults, policy) || brain.parked_leg != 0;
}

bool node_leg_support(const control::LegNodeState& st) {
  if (st.mode == control::LegMode::kPaused || st.mode == control::LegMode::kStepping) return st.transition_down;
  if (st.mode == control::LegMode::kParking || st.mode == control::LegMode::kParked) return false;
  return st.gait.phase.support;
}

void node_degraded_row(const control::BrainNodeState& brain, TelemetryRow& row) {
  row.legs_active = brain.five_legs ? 5 : 6;
  row.parked_leg = brain.parked_leg;
}

std::vector<ReportField> node_degraded_report_fields(const control::BrainNodeState& brain,
                                                     control::LegFaultPolicy policy, double walk_start) {
  std::vector<ReportField> f;
  f.push_back({"legs_active", brain.five_legs ? "5" : "6"});
  f.push_back({"on_leg_fault", json_string(control::to_string(policy))});
  if (brain.parked_leg == 0) {
    f.push_back({"degraded_since", "null"});
    f.push_back({"degraded_fault", "null"});
  } else {
    const double since = brain.degraded_since - walk_start;
    f.push_back({"degraded_since", json_number(since)});
    f.push_back({"degraded_fault", fmt::format("{{\"leg\":{},\"kind\":{},\"time\":{}}}", brain.parked_leg,
                                               json_string(plant_fault_kind_name(PlantFaultKind::kHipEncoder)),
                                               json_number(since))});
  }
  f.push_back({"five_legs_since", json_number(brain.five_legs_since - walk_start)});
  f.push_back({"transition_min_stability_margin", std::isfinite(brain.transition_min_margin)
                                                      ? json_number(brain.transition_min_margin)
                                                      : std::string("null")});
  return f;
}

}  // namespace hexplorer::sim
