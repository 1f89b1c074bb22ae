#pragma once
/// \file gait_plots.hpp
/// The walk's pictures (PNG, via hexplorer::plot), from telemetry rows of any backend:
///  gait_diagram.png      legs × time, support bars (thesis Fig. 3.7)
///  foot1_leg_frame.png   foot 1 in the leg-1 frame against time (Fig. 5.8)
///  body_path.png         the body path with support polygons at a few instants (Fig. 3.6)
///  stability_margin.png  S_M against time
#include <string>
#include <vector>

#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::sim {

/// Writes the four PNGs into `dir` (created if missing); false with `why` on error.
bool write_gait_plots(const std::string& dir, const std::vector<TelemetryRow>& rows,
                      const RobotModel& robot, const std::string& title, std::string* why);

}  // namespace hexplorer::sim
