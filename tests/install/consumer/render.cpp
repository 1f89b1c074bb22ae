// hexplorer::render: one 64 x 64 off-screen frame of the installed robot standing.
// (A robot model comes from the description loader: hexplorer::description is linked too.)
#include <cstdio>
#include <string>

#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const auto loaded = hexplorer::description::load_robot_model(argv[1]);
  if (!loaded.ok()) return 1;
  std::string why;
  hexplorer::sim::KinematicSimulation sim;
  if (!sim.init(*loaded.model, {}, &why)) return 1;
  hexplorer::render::RenderOptions o;
  o.width = 64;
  o.height = 64;
  hexplorer::render::Renderer r;
  if (!r.init(*loaded.model, o, &why) || !r.render(sim.last_row(), "", &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  std::printf("render ok: %dx%d frame (%s)\n", r.frame().width, r.frame().height, r.gl_renderer().c_str());
  return 0;
}
