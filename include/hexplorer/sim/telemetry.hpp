#pragma once
/// \file telemetry.hpp
/// The telemetry contract of SPEC §7: one CSV header line, one row per control tick, SI
/// units, world frame {W} with thesis axes (y up).  Columns, in this order:
///   t, phi, beta, alpha, body_x, body_y, body_z, body_yaw, stability_margin,
///   cmd_vx, cmd_vz, cmd_wy,
///   for i in 1..6: leg{i}_support, leg{i}_phase, foot{i}_x, foot{i}_y, foot{i}_z,
///                  foot{i}_contact, leg{i}_L1, leg{i}_L2, leg{i}_theta3
///   and, with a backend that drives motors (plant, Bullet, CAN), for i in 1..6:
///                  leg{i}_pwm1, leg{i}_pwm2, leg{i}_pwm3, leg{i}_brake, leg{i}_fault,
///   and, with a backend that can walk on five legs and faults injected (kinematic):
///                  legs_active (6, or 5 once the five-leg gait walks), parked_leg (0, or 1..6
///                  from the fault on: the leg the degraded mode parks).
/// Fault codes (leg{i}_fault): 0 none; documented beside the backend that sets them.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hexplorer/cli/output_file.hpp"

namespace hexplorer::sim {

struct LegTelemetry {
  bool support = true;
  double phase = 0.0;                          ///< φ_Li
  Eigen::Vector3d foot_W = Eigen::Vector3d::Zero();
  bool contact = true;
  double L1 = 0.0, L2 = 0.0, theta3 = 0.0;
  std::array<double, 3> pwm{};                 ///< motor duties in [−1, 1]
  bool brake = false;
  int fault = 0;
  /// The foot on the ground, from the backend's truth rather than the switch (Bullet: the
  /// ground pushes it up by more than twice the foot's own weight); the kinematic and plant
  /// backends, whose feet are where their switches say, copy `contact`.  Not a CSV column.
  bool grounded = true;
};

struct TelemetryRow {
  double t = 0.0, phi = 0.0, beta = 1.0, alpha = 0.0;
  double body_x = 0.0, body_y = 0.0, body_z = 0.0, body_yaw = 0.0;
  double stability_margin = 0.0;
  /// S_M over the grounded feet (LegTelemetry::grounded) about the true centre of mass;
  /// the backends without a truth apart from their switches copy `stability_margin`.
  /// Not a CSV column.
  double ground_margin = 0.0;
  double cmd_vx = 0.0, cmd_vz = 0.0, cmd_wy = 0.0;  ///< filtered command
  std::array<LegTelemetry, 6> legs{};
  int legs_active = 6;  ///< legs the gait walks on (5 in the five-leg gait)
  int parked_leg = 0;   ///< the leg the degraded mode parks (from its fault on), 0 if none
};

/// The CSV header (no newline).
std::string telemetry_header(bool with_motors, bool with_legs_active = false);
/// One CSV row (no newline).
std::string telemetry_csv_row(const TelemetryRow& row, bool with_motors, bool with_legs_active = false);

/// Writes telemetry rows to a file whole or not at all (cli::OutputFile): to a regular file
/// through a temporary beside it, renamed on `close()`, so an interrupted run never leaves
/// a file that looks complete; to a FIFO, a device or "-" (standard output) directly.
/// Rows are whole lines: `close()` after any row leaves a CSV every line of which parses.
class TelemetryWriter {
 public:
  TelemetryWriter() = default;
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;
  /// Opens `path` and writes the header; false with `why` (naming the path) on error.
  bool open(const std::string& path, bool with_motors, std::string* why) {
    return open(path, with_motors, false, why);
  }
  bool open(const std::string& path, bool with_motors, bool with_legs_active, std::string* why);
  void write(const TelemetryRow& row);
  /// Flushes and puts the file in place; false with `why` on an I/O error (no file then).
  bool close(std::string* why);
  /// Removes what was written (a temporary; a FIFO or device keeps what it was sent).
  void abandon() { out_.abandon(); }
  bool is_open() const { return out_.is_open(); }

 private:
  cli::OutputFile out_;
  std::string line_;
  bool with_motors_ = false;
  bool with_legs_active_ = false;
  bool failed_ = false;
  std::string error_;
};

}  // namespace hexplorer::sim
