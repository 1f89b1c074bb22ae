#pragma once
/// \file backends.hpp
/// The backends by name, each with its factory and its default gait, and the one rule that
/// makes a `Simulation` from a run's options (run_options.hpp): the backend's gait and U_max
/// unless an option says otherwise.  The physics walks at U_max = 5 cm/s with the overlapped
/// transfer and a 35 mm step (bullet::physics_gait_config), the others the thesis's stages at
/// 2.5 cm/s.  The sim part has the backends that need no physics engine; the bullet part adds
/// its own (bullet::bullet_backend) where it is built.
#include <string>
#include <vector>

#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/sim/run_options.hpp"
#include "hexplorer/sim/simulation.hpp"

namespace hexplorer::sim {

struct Backend {
  std::string name;          ///< hexplorer-sim --backend, the binding's `backend`
  SimulationFactory make;
  gait::GaitConfig gait{};   ///< the gait the backend walks unless an option overrides it
  double u_max = 0.025;      ///< [m/s] the backend's transfer-foot speed U_max (eq. 3.12)
};

/// The kinematic and plant backends, in that order.
std::vector<Backend> engine_free_backends();

/// The names of `backends`, in their order.
std::vector<std::string> backend_names(const std::vector<Backend>& backends);

/// The SimulationOptions of a run on `backend`: its gait and U_max, then `o`'s step height,
/// transfer, U_max where given, margin and foothold methods, CWV scale, signed period, seed,
/// homing telemetry, faults, leg-fault policy, world and start.  False with `why` on an
/// unknown margin or foothold method, naming the option.
bool simulation_options(const Backend& backend, const RunOptions& o, SimulationOptions& out, std::string* why);

/// The backend named `name` among `backends`; null with `why` naming the ones there are.
const Backend* find_backend(const std::vector<Backend>& backends, const std::string& name, std::string* why);

}  // namespace hexplorer::sim
