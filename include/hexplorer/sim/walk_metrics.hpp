#pragma once
/// \file walk_metrics.hpp
/// What a walk achieved and how well, accumulated from telemetry rows (any backend):
/// the report of SPEC §7 and the measures the tests assert on.
#include <array>
#include <string>

#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::sim {

struct WalkMetrics {
  // --- report (SPEC §7) ---
  double distance_m = 0.0;      ///< path length of the body origin over the ground [m]
  double rotation_rad = 0.0;    ///< total |yaw| turned [rad]
  double cycles = 0.0;          ///< gait cycles completed (φ − φ0)
  double min_stability_margin = 1e9;
  double mean_stability_margin = 0.0;
  /// The least S_M and the fewest feet over the grounded feet (TelemetryRow::ground_margin,
  /// LegTelemetry::grounded): the robot's static stability, whatever its switches read.
  double min_ground_margin = 1e9;
  int min_grounded_legs = 6;
  /// How long the grounded feet left the robot without static support: fewer than 3 of
  /// them, or S_M ≤ 0 over them [s].
  double unsupported_time = 0.0;
  double duration = 0.0;        ///< simulated time [s]
  // --- quality measures ---
  double max_support_slip = 0.0;   ///< worst horizontal drift of a foot in one stance [m]
  double mean_support_slip = 0.0;  ///< mean over stances of each stance's drift [m]
  int support_phases = 0;          ///< completed stances (first contact to lift-off)
  int min_support_legs = 6;        ///< fewest feet on the ground at any row
  std::array<double, 6> support_fraction{};  ///< fraction of rows each leg supported
  double max_switch_foot_speed = 0.0;  ///< foot speed in {W} at support↔transfer switches [m/s]
  double max_transfer_foot_speed = 0.0;
  double net_displacement_m = 0.0;     ///< straight-line body displacement [m]
};

class WalkMetricsAccumulator {
 public:
  /// Feed rows in time order (the first row is the reference).
  void add(const TelemetryRow& row);
  WalkMetrics result() const;

 private:
  bool first_ = true;
  TelemetryRow prev_;
  double phi0_ = 0.0, x0_ = 0.0, z0_ = 0.0;
  double sm_sum_ = 0.0;
  long rows_ = 0;
  std::array<long, 6> support_rows_{};
  std::array<bool, 6> in_support_{};
  std::array<Eigen::Vector3d, 6> touchdown_{};
  std::array<double, 6> phase_slip_{};
  std::array<bool, 6> phase_complete_{};  ///< the support phase started after the first row
  double slip_sum_ = 0.0;
  WalkMetrics m_;
};

/// The report JSON text (two-space indents, a final newline): the metrics, the fall and the
/// halt, with `extra` merged in (e.g. the run's options).
std::string report_json(const WalkMetrics& m, bool fell, bool halted, double halt_time,
                        const std::string& halt_reason, int halt_leg, const std::string& extra_json);

/// Writes the report JSON (report_json) whole or not at all (cli::OutputFile: a regular file through a
/// temporary renamed into place, a link's file under the link, a FIFO, device or "-"
/// directly).  `extra` is merged in (e.g. the run's options).  False with `why` on an I/O
/// error.
bool write_report(const std::string& path, const WalkMetrics& m, bool fell, bool halted,
                  double halt_time, const std::string& halt_reason, int halt_leg,
                  const std::string& extra_json, std::string* why);

}  // namespace hexplorer::sim
