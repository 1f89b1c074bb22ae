#include "hexplorer/sim/backends.hpp"

#include "hexplorer/gait/transfer_trajectory.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/sim/plant_simulation.hpp"

namespace hexplorer::sim {

std::vector<Backend> engine_free_backends() {
  const double u_max = PlantSimulationConfig{}.u_max;
  return {Backend{"kinematic", &make_kinematic_simulation, gait::GaitConfig{}, u_max},
          Backend{"plant", &make_plant_simulation, gait::GaitConfig{}, u_max}};
}

std::vector<std::string> backend_names(const std::vector<Backend>& backends) {
  std::vector<std::string> names;
  for (const Backend& b : backends) names.push_back(b.name);
  return names;
}

bool simulation_options(const Backend& backend, const RunOptions& o, SimulationOptions& out, std::string* why) {
  out = SimulationOptions{};
  out.gait = backend.gait;
  out.u_max = o.u_max > 0.0 ? o.u_max : backend.u_max;
  if (o.step_height > 0.0) out.gait.step_height = o.step_height;
  if (o.transfer == "stages") out.gait.transfer = gait::TransferPlan{};
  if (o.transfer == "overlapped") out.gait.transfer = gait::overlapped_plan<double>();
  if (!gait::parse_margin_method(o.margin, out.gait.margin)) {
    *why = "option margin: wants first, quadratic or exact (got '" + o.margin + "')";
    return false;
  }
  if (!gait::parse_foothold_method(o.foothold, out.gait.foothold)) {
    *why = "option foothold: wants circle or margin (got '" + o.foothold + "')";
    return false;
  }
  out.gait.cwv_scale = o.cwv_scale;
  out.gait.signed_period = o.signed_period;
  out.seed = o.seed;
  out.homing_telemetry = !o.no_homing_telemetry;
  out.faults = o.faults;
  out.on_leg_fault = o.on_leg_fault;
  out.world = o.world;
  out.start = o.start;
  return true;
}

const Backend* find_backend(const std::vector<Backend>& backends, const std::string& name, std::string* why) {
  for (const Backend& b : backends)
    if (b.name == name) return &b;
  std::string names;
  for (const Backend& b : backends) names += (names.empty() ? "" : ", ") + b.name;
  *why = "unknown backend '" + name + "' (this build has: " + names + ")";
  return nullptr;
}

}  // namespace hexplorer::sim
