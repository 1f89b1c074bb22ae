#pragma once
// The shipped leg's geometry (models/hexplorer.urdf, <leg_defaults>) for the consumers that
// link a part without the description loader.
#include "hexplorer/kinematics/leg_geometry.hpp"

namespace consumer {

inline hexplorer::LegGeometry shipped_leg_geometry() {
  hexplorer::LegGeometry g;
  g.R1 = 0.222; g.R2 = 0.276; g.R3 = 0.075; g.R4 = 0.157; g.R5 = 0.183; g.R6 = 0.053;
  g.R7 = -0.109;
  g.L1_min = 0.059; g.L1_max = 0.102; g.L2_min = 0.048; g.L2_max = 0.091;
  g.theta3_min = -0.5235987756; g.theta3_max = 0.5235987756;
  return g;
}

}  // namespace consumer
