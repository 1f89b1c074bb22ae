#pragma once
// The shipped robot and its gait models, for tests that run the gait steps directly.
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

}  // namespace hexplorer::test
