#pragma once
/// \file manifest.hpp
/// A campaign's manifest: JSON Lines, one simulation run an object (SPEC §7, the exact schema
/// in docs/campaigns.md).  Parsing checks every field against its documented type and range
/// and names the file, line and field of the first one that is wrong (not real-time;
/// compiled: target hexplorer::campaign, src/campaign/manifest.cpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hexplorer/sim/world.hpp"

namespace hexplorer::campaign {

/// One supervisory command I(t) = {v_x, v_z, ω_y, heave} (thesis eq. 3.1), in force from t on.
struct CommandRow {
  double t = 0.0;      ///< [s] from the start of the walk
  double vx = 0.0;     ///< body velocity along x_B [m/s]
  double vz = 0.0;     ///< body velocity along z_B [m/s]
  double wy = 0.0;     ///< yaw rate about y_B [rad/s]
  double heave = 0.0;  ///< body height offset [m] (positive raises the body)
  bool operator==(const CommandRow&) const = default;
};

/// The simulated world: hexplorer-sim's world options exactly (hexplorer/sim/world.hpp); an
/// absent field is the simulation's default (no flag is passed).
using Payload = sim::Payload;
using SensorNoise = sim::SensorNoise;
using World = sim::WorldOptions;

enum class Start { kBringUp, kStanding };
const char* start_name(Start s);

/// One run of the manifest.
struct Run {
  std::string id;        ///< unique; [A-Za-z0-9][A-Za-z0-9._-]*, at most 100 characters
  std::string backend;   ///< kinematic, plant or bullet
  double duration = 0.0; ///< simulated walk time [s]
  Start start = Start::kBringUp;
  /// The commands: one constant (`schedule` false, one row at t = 0) or a schedule of rows in
  /// increasing t, piecewise constant from each row's t.
  bool schedule = false;
  std::vector<CommandRow> commands;
  World world;
  std::vector<std::string> faults;  ///< as `--inject-fault` takes them: T:LEG:KIND
  std::uint64_t seed = 1;
  int line = 0;  ///< the manifest line it came from (1-based; 0 when made in memory)
  bool operator==(const Run& o) const {
    return id == o.id && backend == o.backend && duration == o.duration && start == o.start &&
           schedule == o.schedule && commands == o.commands && world == o.world && faults == o.faults &&
           seed == o.seed;
  }
};

/// A documented range [lo, hi] in `unit` ("" for a pure number).
using Range = sim::WorldRange;

/// The ranges a manifest's numbers must lie in (docs/campaigns.md).  The world's are
/// hexplorer-sim's (sim::world_ranges), the ones the random generator draws from.
namespace ranges {
inline constexpr Range kDuration{0.1, 3600.0, "s"};
inline constexpr Range kSpeed{-0.1, 0.1, "m/s"};  ///< vx and vz each
inline constexpr Range kYawRate{-0.5, 0.5, "rad/s"};
inline constexpr Range kHeave{-0.05, 0.05, "m"};
inline constexpr Range kFriction = sim::world_ranges::kFriction;
inline constexpr Range kMassScale = sim::world_ranges::kMassScale;
inline constexpr Range kPayloadKg = sim::world_ranges::kPayloadKg;
inline constexpr Range kPayloadOffset = sim::world_ranges::kPayloadOffset;  ///< √(x² + z²) in {B}
inline constexpr Range kDriveSpread = sim::world_ranges::kDriveSpread;
inline constexpr Range kJitter = sim::world_ranges::kJitter;
inline constexpr Range kBounceMs = sim::world_ranges::kBounceMs;
inline constexpr Range kGravity = sim::world_ranges::kGravity;
inline constexpr std::size_t kMaxScheduleRows = 10000;
inline constexpr std::size_t kMaxIdLength = 100;
}  // namespace ranges

/// The backends a run may name (those of hexplorer-sim --backend).
const std::vector<std::string>& backends();

/// Parses a manifest; false with "name:line: field 'f': reason" at the first bad line.
/// Blank lines are skipped; ids must be unique across the file.
bool parse_manifest(const std::string& text, const std::string& name, std::vector<Run>& out, std::string* why);
/// Reads and parses the manifest at `path` (named by `path` in messages).
bool load_manifest(const std::string& path, std::vector<Run>& out, std::string* why);

/// Parses one manifest line (a JSON object); false with "field 'f': reason" (no file or line).
bool parse_run(const std::string& json_text, Run& out, std::string* why);
/// Checks a run made in memory against the same rules; false with "field 'f': reason".
bool validate_run(const Run& run, std::string* why);

/// The run as one manifest line (JSON, keys in the documented order, no newline);
/// parse_run gives the run back exactly.
std::string run_to_json(const Run& run);

/// A number in the shortest text that reads back as the same double ("0.01", "30", "-0.5").
std::string format_number(double v);

}  // namespace hexplorer::campaign
