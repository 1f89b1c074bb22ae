// hexplorer::hexplorer, the real-time core: one leg's forward kinematics at the home pose.
#include <cstdio>

#include "hexplorer/hexplorer.hpp"
#include "leg_geometry.hpp"

int main() {
  hexplorer::LegGeometry g = consumer::shipped_leg_geometry();
  if (!hexplorer::assemble_home(g)) return 1;
  hexplorer::LegKinematicState st;
  hexplorer::reset_to_home(g, st);
  const auto r = hexplorer::forward_kinematics(g, {g.L1_min, g.L2_min, 0.0}, st);
  if (!r.converged()) return 1;
  std::printf("hexplorer ok: home foot %.4f %.4f %.4f\n", st.p_LegFoot.x(), st.p_LegFoot.y(), st.p_LegFoot.z());
  return 0;
}
