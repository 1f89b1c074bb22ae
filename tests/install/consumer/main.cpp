// Links the installed library and solves one leg's forward kinematics at the home pose.
#include <cstdio>

#include "hexplorer/hexplorer.hpp"
#ifdef CONSUMER_HAS_URDF
#include "hexplorer/description/robot_description.hpp"
#endif

int main(int argc, char** argv) {
  hexplorer::LegGeometry g;
#ifdef CONSUMER_HAS_URDF
  if (argc < 2) return 2;
  const auto loaded = hexplorer::description::load_robot_model(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error.message().c_str());
    return 1;
  }
  g = loaded.model->legs[0].geometry;
#else
  (void)argc;
  (void)argv;
  g.R1 = 0.222; g.R2 = 0.276; g.R3 = 0.075; g.R4 = 0.157; g.R5 = 0.183; g.R6 = 0.053;
  g.R7 = -0.109;
  g.L1_min = 0.059; g.L1_max = 0.102; g.L2_min = 0.048; g.L2_max = 0.091;
  g.theta3_min = -0.5236; g.theta3_max = 0.5236;
  if (!hexplorer::assemble_home(g)) return 1;
#endif
  hexplorer::LegKinematicState st;
  hexplorer::reset_to_home(g, st);
  const auto r = hexplorer::forward_kinematics(g, {g.L1_min, g.L2_min, 0.0}, st);
  if (!r.converged()) return 1;
  std::printf("home foot %.4f %.4f %.4f\n", st.p_LegFoot.x(), st.p_LegFoot.y(), st.p_LegFoot.z());
  return 0;
}
