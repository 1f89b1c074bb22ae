// Joint-run readers against the robot description: an encoder step larger than the drive
// could move in the row's interval is a malformed row ("file:line: ..." with the step, the
// interval and the limit), in the CSV and the candump form; the fastest real motion is not.
// Files are read a line at a time to the same samples as their text.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "hexplorer/calib/logs.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "temp_files.hpp"

using namespace hexplorer;
using namespace hexplorer::calib;
using control::Joint;

namespace {

RobotModel model() {
  const description::LoadResult r =
      description::load_robot_model(std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf");
  if (!r) throw std::runtime_error(r.error.message());
  return *r.model;
}

/// Leg 1 L1 at 100 Hz moving `per_tick` counts a tick, a jump of `jump` counts at row `at`.
std::vector<JointRunSample> screw_run(std::int64_t per_tick, int at, std::int64_t jump) {
  std::vector<JointRunSample> v;
  std::int64_t c = 0;
  for (int i = 0; i < 100; ++i) {
    if (i == at) c += jump;
    v.push_back({0.01 * i, 1, Joint::kL1, 1.0, c, 0});
    c += per_tick;
  }
  return v;
}

}  // namespace

TEST(CalibLogRobustness, CsvEncoderJumpIsAMalformedRowNamingStepIntervalAndLimit) {
  const EncoderStepLimits limits = encoder_step_limits(model());
  // L1: 0.08 m/s no-load at 909,091 counts/m = 727 counts a tick; 1.5 × that + 1 count = 1091.
  const std::string text = format_joint_run_csv(screw_run(700, 40, 1000000));
  const JointRunResult r = parse_joint_run_csv(text, "run.csv", limits);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.message(),
            "run.csv:42: field 'count': encoder step of 1000700 counts in 0.01 s since line 41 (leg 1 L1): more than "
            "the drive can move, at most 1091 counts (1.5 x its no-load speed 0.08 m/s x 909091 counts/m x the "
            "interval, + 1.0 counts of backlash and quantization)");
  // Without a description there is nothing to check against.
  EXPECT_TRUE(parse_joint_run_csv(text, "run.csv").ok());
  // The drive at 1.4 × its no-load speed (a high supply) is a motion, not a fault.
  const JointRunResult fast = parse_joint_run_csv(format_joint_run_csv(screw_run(1018, -1, 0)), "run.csv", limits);
  EXPECT_TRUE(fast.ok()) << fast.error.message();
}

TEST(CalibLogRobustness, HipLimitCountsItsBacklash) {
  const RobotModel m = model();
  const EncoderStepLimits limits = encoder_step_limits(m);
  // 0.8 rad/s at 322.6 counts/rad over 0.01 s × 1.5 = 3.9 counts, + 0.01 rad backlash (3.2
  // counts) + 1: at most 8 counts a tick; 9 is a glitch.
  EXPECT_NEAR(limits.max_step(LegNumber(1), Joint::kTheta3, 0.01), 1.5 * 0.8 * m.legs[0].hip.counts_per_unit * 0.01 +
                                                            0.01 * m.legs[0].hip.counts_per_unit + 1.0, 1e-9);
  std::vector<JointRunSample> v{{0.0, 3, Joint::kTheta3, 0.5, 0, 0}, {0.01, 3, Joint::kTheta3, 0.5, 8, 0},
                                {0.02, 3, Joint::kTheta3, 0.5, 17, 0}};
  const JointRunResult r = parse_joint_run_csv(format_joint_run_csv(v), "hip.csv", limits);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 4);
  EXPECT_NE(r.error.reason.find("encoder step of 9 counts in 0.01 s since line 3 (leg 3 theta3)"), std::string::npos)
      << r.error.reason;
}

TEST(CalibLogRobustness, CandumpEncoderJumpIsAMalformedFrame) {
  const EncoderStepLimits limits = encoder_step_limits(model());
  std::string text, why;
  ASSERT_TRUE(format_joint_run_candump(screw_run(700, 60, -3000000), text, &why)) << why;
  const JointRunResult r = parse_joint_run_candump(text, "run.log", limits);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 61);
  EXPECT_EQ(r.error.message().rfind("run.log:61: JOINT_RUN_LEG1: encoder step of 2999300 counts in 0.01 s since line "
                                    "60 (leg 1 L1): more than the drive can move, at most 1091 counts",
                                    0),
            0u)
      << r.error.message();
  EXPECT_TRUE(parse_joint_run_candump(text, "run.log").ok());
}

TEST(CalibLogRobustness, CandumpFramesStampedTogetherAreATickApart) {
  // An adapter that stamps a burst of frames with one time: the leg still sent them a tick
  // apart, so a tick's worth of motion between them is no fault.
  const EncoderStepLimits limits = encoder_step_limits(model());
  const std::string text =
      "(1700000000.000000) can0 341#0000000010270000\n"   // count 0, tick 0
      "(1700000000.000000) can0 341#BC02000010270001\n";  // count 700, tick 1, same stamp
  const JointRunResult r = parse_joint_run_candump(text, "burst.log", limits);
  ASSERT_TRUE(r.ok()) << r.error.message();
  EXPECT_EQ((*r.samples)[1].count, 700);
}

TEST(CalibLogRobustness, FilesReadLineByLineGiveTheTextsSamples) {
  const std::filesystem::path d = hexplorer::test::fresh_temp_dir("hexplorer-calib", "lines");
  // CRLF, comments, blank lines and no newline at the end.
  const std::string geo =
      "# probe run\r\nt,leg,L1,L2,theta3,foot_x,foot_y,foot_z\r\n0,2,0.07,0.06,0.1,0.15,-0.24,0.01\r\n\r\n"
      "0.1,2,0.071,0.061,0.1,0.151,-0.241,0.011";
  std::ofstream(d / "g.csv", std::ios::binary) << geo;
  const GeometryLogResult a = read_geometry_csv((d / "g.csv").string());
  const GeometryLogResult b = parse_geometry_csv(geo, (d / "g.csv").string());
  ASSERT_TRUE(a.ok()) << a.error.message();
  ASSERT_TRUE(b.ok()) << b.error.message();
  ASSERT_EQ(a.samples->size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ((*a.samples)[i].line, (*b.samples)[i].line);
    EXPECT_EQ((*a.samples)[i].p_LegFoot, (*b.samples)[i].p_LegFoot);
    EXPECT_EQ((*a.samples)[i].L2, (*b.samples)[i].L2);
  }
  EXPECT_EQ((*a.samples)[1].line, 5);
  EXPECT_EQ(sizeof(GeometrySample), 64u);
  // The form is told by the first character that is not white space.
  std::ofstream(d / "r.log", std::ios::binary) << "\n  (1700000000.000000) can0 341#0000000010270000\n";
  const JointRunResult c = read_joint_run_log((d / "r.log").string());
  ASSERT_TRUE(c.ok()) << c.error.message();
  EXPECT_EQ((*c.samples)[0].line, 2);
  std::filesystem::remove_all(d);
}
