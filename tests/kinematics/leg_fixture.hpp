#pragma once
// A leg geometry for the kinematics unit tests.  The kinematics is geometry-agnostic, so
// these tests run on a fixed set and on perturbed copies of it, independent of the file
// the robot description happens to carry.  The fixed set is the project's nominal leg
// (docs/geometry.md); the feasibility study's set of SPEC §4 is not used: its home pose
// sits 2 mm from a fold of the assembly (screw 1 nearly horizontal, w_c = 3.9 mm), so
// the mechanism changes branch within the first 2 mm of screw-1 travel.
#include <random>

#include "hexplorer/kinematics/kinematics.hpp"

namespace hexplorer::test {

inline LegGeometry nominal_geometry() {
  LegGeometry g;
  g.R1 = 0.222; g.R2 = 0.276; g.R3 = 0.075; g.R4 = 0.157; g.R5 = 0.183; g.R6 = 0.053;
  g.R7 = -0.109;
  g.L1_min = 0.059; g.L1_max = 0.102; g.L2_min = 0.048; g.L2_max = 0.091;
  g.theta3_min = -kPi<double> / 6; g.theta3_max = kPi<double> / 6;
  assemble_home(g);
  return g;
}

/// Older name of nominal_geometry().
inline LegGeometry study_geometry() { return nominal_geometry(); }

/// The nominal geometry with every length perturbed by up to ±2 mm (as calibration sees).
inline LegGeometry perturbed_geometry(unsigned seed) {
  LegGeometry g = nominal_geometry();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.002, 0.002);
  for (double* p : {&g.R1, &g.R2, &g.R3, &g.R4, &g.R5, &g.R6, &g.R7}) *p += u(rng);
  assemble_home(g);
  return g;
}

/// Joint coordinates on a uniform grid over the joint box; n points per axis.
template <typename F>
void for_joint_grid(const LegGeometry& g, int n, F&& f) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double L1 = g.L1_min + (g.L1_max - g.L1_min) * i / (n - 1);
        const double L2 = g.L2_min + (g.L2_max - g.L2_min) * j / (n - 1);
        const double t3 = g.theta3_min + (g.theta3_max - g.theta3_min) * k / (n - 1);
        f(JointCoords{L1, L2, t3});
      }
}

}  // namespace hexplorer::test
