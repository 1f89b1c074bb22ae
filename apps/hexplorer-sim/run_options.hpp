#pragma once
// hexplorer-sim's command line: every option, its physical range (shown in --help, NaN and
// infinities refused: cli::finite_in, cli::integer_in; the ranges of a command come from
// hexplorer/sim/command_limits.hpp), and the checks CLI11 cannot make (WxH, T:FILE.png,
// T:LEG:KIND, the output paths).  A refused option names itself; the app exits with 2.
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hexplorer/control/leg_fault_policy.hpp"
#include "hexplorer/sim/run_options.hpp"
#include "record_log.hpp"

namespace hexplorer::sim_app {

/// The control rate of every backend [Hz]: one telemetry row per control tick (SPEC §2).
inline constexpr int kControlRateHz = sim::kControlRateHz;

struct Snapshot {
  double t = 0.0;  ///< [s] on the walk's time line
  std::string path;
  bool done = false;
};

/// The run's options (sim::RunOptions: backend, gait, seed, faults, world, start, telemetry
/// rate, after-halt) and the app's own.
struct SimOptions : sim::RunOptions {
  std::string model_path;
  double vx = 0.0, vz = 0.0, wy = 0.0, heave = 0.0;  ///< constant command [m/s, m/s, rad/s, m]
  std::string commands_path, telemetry_path, report_path, plots_dir, video_path;
  double duration = 0.0;  ///< [s]; 0: not given
  int cycles = 0;         ///< 0: not given
  bool quiet = false;
  /// Check the options, the model, the commands and the output paths, then exit 0 without
  /// simulating or writing anything.
  bool check = false;
  std::vector<std::string> fault_specs;
  std::string on_leg_fault_spec = "walk-on";
  std::string size_spec = "1280x720";
  int fps = 30;
  std::vector<std::string> snapshot_specs;
  RecordLogOptions rec;
  // The world (hexplorer/sim/world.hpp) and the start; given or not, by the option's count.
  double friction = 0.0, mass_scale = 1.0, drive_spread = 1.0, gravity = 0.0;
  std::string payload_spec, sensor_noise_spec, start_spec = "bringup";
  // Made from the above by finish_options: sim::RunOptions' world, start, faults and
  // on_leg_fault, and
  int width = 0, height = 0;
  std::vector<Snapshot> snapshots;
  bool backend_given = false;
};

/// Declares hexplorer-sim's options on `app`, bound to `o`; `backends` are the --backend names.
void add_options(CLI::App& app, SimOptions& o, const std::vector<std::string>& backends);

/// After parsing: the size, snapshots and faults made, what needs what, and every output path
/// checked (cli::check_output_path: nothing is created).  False with the reason, naming the
/// option.
bool finish_options(const CLI::App& app, SimOptions& o, std::string* why);

/// Parses `argv` into `o` (add_options, CLI11, finish_options).  Returns −1 to go on, or the
/// exit status: 0 after --help, 2 after a refused option (the reason on stderr, prefixed
/// "hexplorer-sim: ").
int parse_options(int argc, char** argv, SimOptions& o, const std::vector<std::string>& backends);

}  // namespace hexplorer::sim_app
