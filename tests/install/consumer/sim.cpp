// hexplorer::sim: the kinematic simulation of the installed robot, five gait ticks.
// (A robot model comes from the description loader: hexplorer::description is linked too.)
#include <cstdio>
#include <string>

#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const auto loaded = hexplorer::description::load_robot_model(argv[1]);
  if (!loaded.ok()) return 1;
  hexplorer::sim::KinematicSimulation sim;
  std::string why;
  if (!sim.init(*loaded.model, {}, &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  int rows = 0;
  for (int k = 0; k < 5; ++k)
    sim.gait_tick(hexplorer::gait::BodyInputs{0.02, 0.0, 0.0, 0.0}, [&](const hexplorer::sim::TelemetryRow&) { ++rows; });
  if (sim.halt().halted || rows == 0) return 1;
  std::printf("sim ok: %d telemetry rows, t %.2f s, phi %.4f\n", rows, sim.time(), sim.phi());
  return 0;
}
