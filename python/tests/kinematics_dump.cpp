// The C++ side of test_kinematics.py's bit-for-bit comparison: for each leg of a model, a
// grid of poses over (and beyond) the joint box, cold-started forward kinematics, inverse
// kinematics of the feet, and joint velocities for a fixed foot velocity, every number
// printed as a hexadecimal float (exact).  One line per pose:
//   leg L1 L2 theta3 converged x y z ik_status qL1 qL2 qtheta3 jv_status dL1 dL2 dtheta3
//   kinematics_dump MODEL N   (N poses per leg)
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/kinematics/kinematics.hpp"

int main(int argc, char** argv) {
  using namespace hexplorer;
  if (argc != 3) {
    std::fprintf(stderr, "usage: kinematics_dump MODEL N\n");
    return 2;
  }
  const description::LoadResult loaded = description::load_robot_model(argv[1]);
  if (!loaded) {
    std::fprintf(stderr, "kinematics_dump: %s\n", loaded.error.message().c_str());
    return 2;
  }
  const long n = std::strtol(argv[2], nullptr, 10);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const LegModel& leg : loaded.model->legs) {
    const LegGeometry& g = leg.geometry;
    for (long k = 0; k < n; ++k) {
      // A low-discrepancy sequence over the box widened by 5 % each side: poses inside, at
      // and outside the limits.
      const auto frac = [&](double a) {
        const double x = static_cast<double>(k) * a;
        return x - static_cast<double>(static_cast<long>(x));
      };
      const auto span = [](double lo, double hi, double f) { return lo - 0.05 * (hi - lo) + 1.1 * (hi - lo) * f; };
      const JointCoords q{span(g.L1_min, g.L1_max, frac(0.6180339887498949)),
                          span(g.L2_min, g.L2_max, frac(0.7548776662466927)),
                          span(g.theta3_min, g.theta3_max, frac(0.5698402909980532))};
      LegKinematicState st;
      reset_to_home(g, st);
      const bool ok = forward_kinematics(g, q, st).converged();
      const Vec3<double> foot = ok ? st.p_LegFoot : Vec3<double>(nan, nan, nan);
      JointCoords qi{nan, nan, nan};
      const IkStatus is = ok ? inverse_kinematics(g, foot, qi) : IkStatus::kInvalidInput;
      Vec3<double> qd = Vec3<double>::Zero();
      const JacobianStatus js = ok ? joint_velocities(g, st, Vec3<double>(0.01, -0.02, 0.005), qd)
                                   : JacobianStatus::kSingular;
      std::printf("%d %a %a %a %d %a %a %a %d %a %a %a %d %a %a %a\n", leg.index, q.L1, q.L2, q.theta3, ok ? 1 : 0,
                  foot(0), foot(1), foot(2), static_cast<int>(is), qi.L1, qi.L2, qi.theta3, static_cast<int>(js),
                  qd(0), qd(1), qd(2));
    }
  }
  return 0;
}
