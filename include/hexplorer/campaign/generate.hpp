#pragma once
/// \file generate.hpp
/// Manifests made from a few numbers: a grid of headings × speeds × yaw rates (× frictions ×
/// mass scales), a grid of abrupt changes between those headings with a stop, or runs drawn
/// at random in the documented ranges from one seed (not real-time; compiled: target
/// hexplorer::campaign, src/campaign/generate.cpp).
///
/// The random draws use std::mt19937_64 (its output is fixed by the C++ standard) and turn its
/// 64-bit words into numbers with this file's own arithmetic, so one seed gives the same
/// manifest with every compiler and standard library.
#include <cstdint>
#include <string>
#include <vector>

#include "hexplorer/campaign/manifest.hpp"

namespace hexplorer::campaign {

/// What every generated run shares.
struct RunDefaults {
  std::string backend = "bullet";
  double duration = 30.0;  ///< [s]
  Start start = Start::kBringUp;
  std::vector<std::string> faults;  ///< given to every run (T:LEG:KIND)
  std::string id_prefix;            ///< ids are <prefix><index>, the index zero-padded
};

/// Heading α = atan2(v_z, v_x) (thesis eq. 3.2) every `heading_step_deg` from 0 up to (not
/// including) 360°, for each speed √(v_x² + v_z²) (a speed of 0 gives one run, heading 0),
/// each yaw rate, and each friction and mass scale when given (absent: the default world).
/// Every run has seed `seed`: runs differ in their command and world only.
struct GridOptions {
  RunDefaults run{.id_prefix = "grid-"};
  std::uint64_t seed = 1;
  double heading_step_deg = 30.0;
  std::vector<double> speeds{0.01};     ///< [m/s]
  std::vector<double> yaw_rates{0.0};   ///< [rad/s]
  double heave = 0.0;                   ///< [m]
  std::vector<double> frictions;        ///< empty: not in the world
  std::vector<double> mass_scales;      ///< empty: not in the world
};

/// The grid's runs; false with the reason (an option outside its range, a bad fault).
bool generate_grid(const GridOptions& options, std::vector<Run>& out, std::string* why);

/// Abrupt heading changes and stops, as a grid (`--kind schedule`): for each speed (> 0),
/// each ordered pair of headings (α, α') of the grid's headings with α ≠ α', each yaw rate,
/// friction and mass scale, a schedule of four equal segments: α, then α' (the change), a
/// stop, α again (the start from a stop).  The grid's options otherwise, seed included.
bool generate_schedule_grid(const GridOptions& options, std::vector<Run>& out, std::string* why);

/// The world fields a random manifest may vary (docs/campaigns.md), in manifest order.
const std::vector<std::string>& world_field_names();

/// The fault kinds a random manifest may draw: hexplorer-sim's --inject-fault kinds
/// (sim::PlantFaultKind, in its order).
const std::vector<std::string>& fault_kind_names();

/// `runs` runs drawn from `seed`.  Each run: its own seed (1..10⁶); a schedule with
/// probability `schedule_share` (2–5 segments of about equal length, each a stop with
/// probability ¼ or a new heading and speed — abrupt changes, as a joystick gives), else one
/// constant command; headings uniform in whole degrees, speeds uniform in [speed_min,
/// speed_max], a yaw rate uniform in ±yaw_rate_max with probability `rotation_share`; the
/// world fields named in `world` that the backend honours, uniform in their manifest ranges
/// (sensor noise present with probability ½); one random fault with probability `fault_share`,
/// its kind one of `fault_kinds` (each equally likely).  Every value is drawn for every run
/// whether it is used or not, so changing a share, the world list or the fault kinds changes
/// nothing else (a fault's time and leg included).
struct RandomOptions {
  RunDefaults run{.id_prefix = "random-"};
  std::uint64_t seed = 1;
  int runs = 100;
  double speed_min = 0.0, speed_max = 0.02;  ///< [m/s]
  double yaw_rate_max = 0.1;                 ///< [rad/s]
  double rotation_share = 0.3, schedule_share = 0.5, fault_share = 0.0;
  std::vector<std::string> world{"friction", "mass_scale", "payload", "drive_spread", "sensor_noise", "gravity"};
  /// The kinds a drawn fault may be (default every kind).
  std::vector<std::string> fault_kinds = fault_kind_names();
};

/// The random runs; false with the reason.
bool generate_random(const RandomOptions& options, std::vector<Run>& out, std::string* why);

/// The manifest text: one run_to_json line each, newline-terminated.
std::string manifest_text(const std::vector<Run>& runs);

}  // namespace hexplorer::campaign
