#pragma once
// The shipped robot and its gait models, for tests that run the gait steps directly.
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/kinematics/kinematics.hpp"
#include "shipped_model.hpp"

namespace hexplorer::test {

inline gait::GaitModels shipped_gait(const gait::GaitConfig& c = {}) {
  gait::GaitModels g;
  std::string why;
  if (!gait::make_gait_models(shipped_robot(), c, g, &why)) throw std::runtime_error(why);
  return g;
}

/// The shipped gait walked kinematically: the brain in double and six legs on ideal feet —
/// a support foot moves with its commanded velocity, a transfer foot is where its target is
/// — starting at their workspace centres at the support height.
struct IdealFeetGait {
  gait::GaitModels g = shipped_gait();
  gait::BrainState brain;
  std::array<gait::LegGaitState, 6> st{};
  std::array<Vec3<double>, 6> foot{};

  IdealFeetGait() {
    for (std::size_t k = 0; k < 6; ++k) {
      foot[k] = Vec3<double>(g.legs[k].centre(0), g.legs[k].y_support, g.legs[k].centre(1));
      gait::leg_gait_reset(g.legs[k], st[k], foot[k]);
    }
  }
  /// A foot is down within 0.1 mm of the support height.
  static bool contact(double y, double y_support) { return y <= y_support + 1e-4; }
  bool contact(std::size_t k) const { return contact(foot[k](1), g.legs[k].y_support); }
  /// One 100 Hz tick, `t` seconds after the last broadcast: every foot moved by its command.
  void move_feet(double t) {
    for (std::size_t k = 0; k < 6; ++k) {
      const gait::LegMotionCommand mc = gait::leg_motion_command(g.legs[k], st[k], foot[k], t, contact(k));
      foot[k] = mc.support ? Vec3<double>(foot[k] + 0.01 * mc.v_LegFoot) : mc.p_target;
    }
  }
};

}  // namespace hexplorer::test
