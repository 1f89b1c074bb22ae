#pragma once
/// \file calib_logs.hpp
/// Readers (and writers) of the two CSV log forms the calibration fits (hexplorer::calib,
/// calib/logs.cpp; docs/calibration.md).  Not real-time: these allocate and read files.
///
/// Both forms: one header line naming the columns, in any order (extra columns are
/// ignored, a repeated or missing required column is an error), then one row per sample,
/// comma-separated, with as many fields as the header.  Blank lines and lines starting with
/// `#` are skipped.  Numbers are plain decimals (no locale, no thousands separators).
///
/// Open-loop joint runs (thesis §5.2.1) come as CSV or as candump logs of the CAN protocol
/// (JOINT_RUN frames; see parse_joint_run_candump).  CSV, required columns `t,leg,pwm,count,joint`:
///   t      time [s], non-decreasing within each (leg, joint) series
///   leg    1..6 (the thesis's numbering)
///   joint  `L1`, `L2` or `theta3` (as in the telemetry)
///   pwm    the duty commanded at t, in [−1, 1]; it is applied from this row's t to the
///          next row's (rows are read → write: `count` is read *before* `pwm` is applied)
///   count  the raw encoder count (an integer, any zero)
///
/// Geometry runs, required columns `t,leg,L1,L2,theta3,foot_x,foot_y,foot_z`:
///   L1, L2 [m], theta3 [rad]     the joint readings (the robot's homed encoder readings)
///   foot_x, foot_y, foot_z [m]   the externally measured foot position in the leg frame
///                                {L} (thesis axes: x radial, y up; touch probe or mocap)
///
/// Every error names the file and line: "run.csv:17: field 'leg': unknown leg '7' (legs
/// are 1..6)".  No function here throws.
///
/// Memory: files are read a line at a time (never held whole) into the samples below, 64
/// bytes a geometry row and 40 a joint-run row; a log of more than kMaxLogRows data rows is
/// refused, so reading one costs at most 640 MB (docs/calibration.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::calib {

/// The most data rows (CSV) or JOINT_RUN frames (candump) one log may hold.
inline constexpr std::size_t kMaxLogRows = 10'000'000;

/// How much faster than its no-load speed (ActuatorModel::max_speed) a drive is taken to be
/// able to move: the supply above nominal, the motor's tolerance and a log's time stamps off
/// by a tenth of an interval (≈ 10 % each), with room to spare.
inline constexpr double kDriveSpeedMargin = 1.5;

/// Why a log was rejected: "file:line: reason" (line 0: the file as a whole).
struct LogError {
  std::string file;
  int line = 0;
  std::string reason;
  std::string message() const;
};

/// One row of an open-loop joint run.
struct JointRunSample {
  double t = 0.0;            ///< [s]
  int leg = 1;               ///< 1..6
  control::Joint joint = control::Joint::kL1;
  double pwm = 0.0;          ///< duty in [−1, 1]
  std::int64_t count = 0;    ///< raw encoder count
  int line = 0;              ///< source line (for messages)
};

/// One row of a geometry run (the two ints last: 64 bytes a row).
struct GeometrySample {
  double t = 0.0;                                    ///< [s]
  double L1 = 0.0, L2 = 0.0, theta3 = 0.0;           ///< joint readings [m, m, rad]
  Eigen::Vector3d p_LegFoot = Eigen::Vector3d::Zero();  ///< measured foot in {L} [m]
  int leg = 1;                                       ///< 1..6
  int line = 0;                                      ///< source line (for messages)
};

template <typename Sample>
struct LogResult {
  std::optional<std::vector<Sample>> samples;  ///< set on success (in file order)
  LogError error;                              ///< meaningful only when `samples` is empty
  bool ok() const { return samples.has_value(); }
  explicit operator bool() const { return ok(); }
};
using JointRunResult = LogResult<JointRunSample>;
using GeometryLogResult = LogResult<GeometrySample>;

/// The largest step of a drive's encoder count between two consecutive rows of its series
/// that a log may hold: the drive at `speed_margin` × its no-load speed over the interval,
/// plus its backlash (the joint side may cross the gap at once) and one count (two quantized
/// readings differ by less than one count more than the motion).  A larger step is not a
/// motion but a malformed row (an encoder glitch, a logger or file fault): the readers refuse
/// it with "file:line: ..." naming the step, the interval and the limit.
struct EncoderStepLimits {
  bool enabled = false;  ///< false: no check (a reader given no robot description)
  /// Per leg (index `leg.slot().index()`) and joint {L1, L2, θ3}, from the description; a drive without
  /// a positive speed or resolution is not checked.
  std::array<std::array<double, 3>, kNumLegs> max_speed{};        ///< [m/s | rad/s]
  std::array<std::array<double, 3>, kNumLegs> counts_per_unit{};  ///< [counts/m | counts/rad]
  std::array<std::array<double, 3>, kNumLegs> backlash{};         ///< [m | rad]
  double speed_margin = kDriveSpeedMargin;
  /// A leg sends one JOINT_RUN frame a control tick (100 Hz): in a candump log consecutive
  /// frames of a joint are at least this apart whatever the capture stamped (an adapter may
  /// stamp frames in batches) [s].
  double frame_period = 0.01;

  bool checks(LegNumber leg, control::Joint joint) const noexcept;
  double slack_counts(LegNumber leg, control::Joint joint) const noexcept;  ///< backlash + 1 [counts]
  double max_step(LegNumber leg, control::Joint joint, double dt) const noexcept;  ///< [counts] over dt [s]
};
/// The limits of `model`'s drives.
EncoderStepLimits encoder_step_limits(const RobotModel& model, double speed_margin = kDriveSpeedMargin);

/// Reads an open-loop joint run from `path` / from CSV text (`name` stands for the file);
/// encoder steps checked against `limits` (default: none).
JointRunResult read_joint_run_csv(const std::string& path, const EncoderStepLimits& limits = {});
JointRunResult parse_joint_run_csv(const std::string& text, const std::string& name,
                                   const EncoderStepLimits& limits = {});

/// Reads an open-loop joint run from a candump log of the CAN protocol (can/hexplorer.dbc):
/// the JOINT_RUN_LEGn frames (0x341..0x346), decoded with the protocol's codec; every other
/// frame of the protocol is skipped (a capture of the whole bus is fine), and so are
/// identifiers the protocol does not use (other devices on the bus).  t is the capture's
/// timestamp minus the first frame's.  Errors name the log line: a malformed line, a JOINT_RUN
/// frame of the wrong length or with a joint outside 0..2, a |pwm| above 1, time going
/// backwards, a lost frame (the tick counter skips), an encoder step beyond `limits`, or no
/// JOINT_RUN frame at all.
JointRunResult parse_joint_run_candump(const std::string& text, const std::string& name,
                                       const EncoderStepLimits& limits = {});
/// Reads a joint run in either form: a file whose first non-blank line starts with '(' is a
/// candump log, anything else CSV.
JointRunResult read_joint_run_log(const std::string& path, const EncoderStepLimits& limits = {});
/// The candump form of `samples` (JOINT_RUN frames on `interface`, timestamps
/// `epoch_s` + t, each (leg, joint) series' tick counting from 0); false with `error` when a
/// sample cannot be carried (|pwm| > 1.6384 or a count beyond 32 bits).
bool format_joint_run_candump(const std::vector<JointRunSample>& samples, std::string& out, std::string* error,
                              double epoch_s = 1.7e9, const std::string& interface = "can0");

/// Reads a geometry run from `path` / from CSV text.
GeometryLogResult read_geometry_csv(const std::string& path);
GeometryLogResult parse_geometry_csv(const std::string& text, const std::string& name);

/// CSV text of a log in the documented column order (shortest round-trip numbers), so
/// write → parse reproduces the samples exactly.  Used by recorders and tests.
std::string format_joint_run_csv(const std::vector<JointRunSample>& samples);
std::string format_geometry_csv(const std::vector<GeometrySample>& samples);

/// The joint's name in logs ("L1", "L2", "theta3").
const char* joint_log_name(control::Joint j) noexcept;

}  // namespace hexplorer::calib
