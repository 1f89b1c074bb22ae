#pragma once
/// \file feedforward_file.hpp
/// Loader and writer of the robot's feed-forward maps (not real-time; hexplorer::calib,
/// calib/feedforward_file.cpp, yaml-cpp).  The calibration (calib/,
/// hexplorer-calibrate) writes this file; the leg nodes load it at configuration.
///
/// File format (YAML, version 1):
///
///     # comments anywhere
///     format: hexplorer-feedforward     # required, exactly this
///     version: 1                        # required, exactly 1
///     legs:                             # required: six entries, legs 1..6 each once, any order
///       - leg: 1
///         L1:                           # lead screw 1, velocity in m/s
///           forward:                    # PWM > 0 → velocity > 0
///             - [0.12, 0.0]             # knots [|duty|, |velocity|]: knot 0 is the
///             - [0.50, 0.0110]          #   dead-zone edge (velocity exactly 0); then duty
///             - [1.00, 0.0250]          #   and velocity strictly increasing, duty ≤ 1
///           reverse:                    # PWM < 0 → velocity < 0, written as MAGNITUDES
///             - [0.10, 0.0]
///             - [1.00, 0.0240]
///         L2: {forward: [...], reverse: [...]}   # lead screw 2, m/s
///         theta3: {forward: [...], reverse: [...]}   # hip, rad/s
///       - leg: 2
///         ...
///
/// Each branch has 2..16 knots (control::kMaxFeedforwardKnots).  Unknown keys are errors
/// (a typo must not silently drop a map).  Every error names the file, the line and column
/// of the offending node, its field path and the reason, e.g.
///     ff.yaml:14:15: legs[0].L1.forward[2]: duty not strictly increasing
/// The writer emits this layout with the shortest decimal that round-trips each double,
/// so write → load reproduces the maps bit for bit.
#include <array>
#include <string>

#include "hexplorer/control/feedforward_map.hpp"

namespace hexplorer::calib {


/// Loads `path`.  On failure returns false, writes "file:line:col: field: reason" to `why`
/// and leaves `out` unchanged.
bool load_feedforward_file(const std::string& path, control::RobotFeedforward& out, std::string* why);

/// Parses YAML text; `source_name` stands for the file name in messages.
bool parse_feedforward_yaml(const std::string& text, const std::string& source_name,
                            control::RobotFeedforward& out, std::string* why);

/// The file text for `maps` (assumed valid; see write_feedforward_file).
std::string format_feedforward_yaml(const control::RobotFeedforward& maps);

/// Validates every map, then writes `path`; false with the reason (the leg/joint of an
/// invalid map, or the I/O error) in `why`.
bool write_feedforward_file(const std::string& path, const control::RobotFeedforward& maps, std::string* why);

}  // namespace hexplorer::calib
