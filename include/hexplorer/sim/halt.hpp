#pragma once
/// \file halt.hpp
/// `Halt`: why and when a simulated run stopped early, on the walk's time line — the
/// report's halted / halt_time / halt_reason / halt_leg.  The node-running backends (plant,
/// Bullet) take it from the brain's halt through the robot runtime, which words it
/// (control::describe_halt); the kinematic simulation stops on its own checks.
#include <string>

namespace hexplorer::control {
class RobotRuntime;
}

namespace hexplorer::sim {

/// Why a run stopped early.
struct Halt {
  bool halted = false;
  double time = 0.0;  ///< on the walk's time line [s]
  std::string reason;
  int leg = 0;  ///< the leg at fault (1..6), 0 if none
};

/// The brain's halt: the runtime's halt report on the walk's time line (after
/// `RobotRuntime::start_walk`), worded by control::describe_halt.  Not real time.
Halt brain_halt(const control::RobotRuntime& runtime);

/// A bring-up that did not end walking: "bring-up: " and the brain's halt when it halted
/// (leg and words as `brain_halt`), else "bring-up: " + `otherwise`; time 0 (the walk's
/// time line starts where the bring-up gave up).
Halt bring_up_halt(const control::RobotRuntime& runtime, const std::string& otherwise);

}  // namespace hexplorer::sim
