#pragma once
// The robot description this repository ships (models/hexplorer.urdf), loaded once per
// test binary.  A description that fails to load throws (GoogleTest reports the test as
// failed with the loader's message) instead of handing out an empty model.
#include <stdexcept>

#include "hexplorer/description/robot_description.hpp"

namespace hexplorer::test {

inline const RobotModel& shipped_robot() {
  static const RobotModel model = [] {
    description::LoadResult r = description::load_robot_model(HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf");
    if (!r) throw std::runtime_error(r.error.message());
    return *r.model;
  }();
  return model;
}

}  // namespace hexplorer::test
