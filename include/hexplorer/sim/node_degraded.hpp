#pragma once
/// \file node_degraded.hpp
/// The five-leg degraded mode of the backends that run the nodes (plant, Bullet) in their
/// telemetry and report, with the kinematic backend's columns and keys (telemetry.hpp,
/// KinematicSimulation::report_fields): legs_active, parked_leg; a leg in the brain's
/// transition (control/leg_transition.hpp) in support while its foot is down.
#include <string>
#include <vector>

#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/control/leg_fault_policy.hpp"
#include "hexplorer/control/leg_node_state.hpp"
#include "hexplorer/sim/fault_injection.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::sim {

/// Whether a run has the legs_active and parked_leg columns: walk-on with a fault that lets
/// the leg lift (a hip encoder).
bool node_legs_active_telemetry(const std::vector<PlantFault>& faults, control::LegFaultPolicy policy);

/// Whether a run's report has the degraded mode's fields (node_degraded_report_fields): the
/// runs with those columns, and any run in which the brain parked a leg — a fault it was told
/// of, injected or not, is never left out of the report.
bool node_degraded_reported(const std::vector<PlantFault>& faults, control::LegFaultPolicy policy,
                            const control::BrainNodeState& brain);

/// A leg node's support for the telemetry: the gait's support phase while walking, its foot
/// down in the transition (paused, stepping), never once parking or parked.
bool node_leg_support(const control::LegNodeState& st);

/// legs_active (5 once the five-leg gait walks) and parked_leg (from the fault on).
void node_degraded_row(const control::BrainNodeState& brain, TelemetryRow& row);

/// legs_active, on_leg_fault, degraded_since, degraded_fault ({leg, kind, time}),
/// five_legs_since, transition_min_stability_margin — times on the walk's line (brain time
/// less `walk_start` [s]).
std::vector<ReportField> node_degraded_report_fields(const control::BrainNodeState& brain,
                                                     control::LegFaultPolicy policy, double walk_start);

}  // namespace hexplorer::sim
