#pragma once
/// \file command_schedule.hpp
/// Supervisory input over time: constants, or a CSV file with header `t,vx,vz,wy[,heave]`
/// (any column order; piecewise constant from each row's t).
#include <string>
#include <vector>

#include "hexplorer/gait/support_velocity.hpp"

namespace hexplorer::sim {

struct CommandSample {
  double t = 0.0;
  gait::BodyInputs I{};
};

class CommandSchedule {
 public:
  CommandSchedule() = default;
  static CommandSchedule constant(const gait::BodyInputs& I);
  /// Parses a commands CSV; false with "file:line: reason" on malformed input, on a t
  /// beyond kMaxRunTime, or on a command outside the physical range (command_limits.hpp).
  static bool load_csv(const std::string& path, CommandSchedule& out, std::string* why);
  static bool parse_csv(const std::string& text, const std::string& name, CommandSchedule& out,
                        std::string* why);
  /// The command in force at time t: the last row with t_row ≤ t; before the first row, the
  /// zero command (the robot stands still until the schedule begins).
  gait::BodyInputs at(double t) const;
  /// Time of the last row [s].
  double last_time() const { return samples_.empty() ? 0.0 : samples_.back().t; }
  const std::vector<CommandSample>& samples() const { return samples_; }

 private:
  std::vector<CommandSample> samples_;
};

}  // namespace hexplorer::sim
