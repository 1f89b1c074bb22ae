#pragma once
// The shipped robot description (models/hexplorer.urdf, HEXPLORER_MODEL), loaded once for
// the benchmarks; an empty model if it does not load (each benchmark then fails or skips
// when it builds on it).
#include "hexplorer/description/robot_description.hpp"

namespace hexplorer::bench {

inline const RobotModel& shipped_robot() {
  static const RobotModel m = [] {
    const description::LoadResult r = description::load_robot_model(HEXPLORER_MODEL);
    return r ? *r.model : RobotModel{};
  }();
  return m;
}

}  // namespace hexplorer::bench
