#include "hexplorer/sim/halt.hpp"

#include "hexplorer/control/robot_runtime.hpp"

namespace hexplorer::sim {

Halt brain_halt(const control::RobotRuntime& runtime) {
  Halt h;
  h.halted = true;
  h.leg = runtime.halt_report().leg;
  h.time = runtime.halt_time();
  h.reason = runtime.halt_reason();
  return h;
}

Halt bring_up_halt(const control::RobotRuntime& runtime, const std::string& otherwise) {
  const control::HaltReport& r = runtime.halt_report();
  Halt h;
  h.halted = true;
  h.time = 0.0;
  h.leg = r.halted ? r.leg : 0;
  h.reason = "bring-up: " + (r.halted ? runtime.halt_reason() : otherwise);
  return h;
}

}  // namespace hexplorer::sim
