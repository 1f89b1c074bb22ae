// hexplorer::kinematics: the vertical workspace of the shipped leg (compiled part).
#include <cstdio>
#include <string>

#include "hexplorer/kinematics/workspace_builder.hpp"
#include "leg_geometry.hpp"

int main() {
  hexplorer::LegGeometry g = consumer::shipped_leg_geometry();
  if (!hexplorer::assemble_home(g)) return 1;
  hexplorer::VerticalWorkspace vw;
  std::string why;
  if (!hexplorer::compute_vertical_workspace(g, vw, &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  std::printf("kinematics ok: foot height %.4f..%.4f m over %zu boundary points\n", vw.w_min, vw.w_max,
              vw.boundary.size());
  return 0;
}
