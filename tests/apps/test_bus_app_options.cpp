// The numeric options of hexplorer-robot, hexplorer-legnode and hexplorer-calibrate: each is
// accepted exactly when it is a finite number inside its stated range, else refused with its
// name and exit status 2 before anything runs (the property of numeric_option_property.hpp,
// over hostile, edge and random values, through the real binaries), and each range is in the
// help.  The robot and the leg boards stop at --check, before the bus: no CAN needed.  The
// calibration is given a log without rows, so a run that accepted its options ends on that
// (exit status 1, "no data rows").
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "numeric_option_property.hpp"

namespace hexplorer::test {
namespace {

const std::string kRobot = HEXPLORER_ROBOT_APP;
const std::string kLegnode = HEXPLORER_LEGNODE_APP;
const std::string kCalibrate = HEXPLORER_CALIBRATE_APP;
const std::string kModel = std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf";

/// Logs with a header and no rows, in a folder of their own.
struct EmptyLogs {
  TempDir dir{"emptylogs"};
  std::string geometry = (dir / "geometry.csv").string(), pwm = (dir / "pwm.csv").string();
  EmptyLogs() {
    std::ofstream(geometry) << "t,leg,L1,L2,theta3,foot_x,foot_y,foot_z\n";
    std::ofstream(pwm) << "t,leg,joint,pwm,count\n";
  }
};

std::vector<NumericOption> numeric_options(const EmptyLogs& logs) {
  const std::vector<std::string> robot = {"--can", "vcan0", "--duration", "1", "--check", "--quiet"};
  const std::vector<std::string> legnode = {"--can", "vcan0", "--check", "--quiet"};
  const std::vector<std::string> pwm = {"pwm-map", logs.pwm, "-o", kScratch + "/ff.yaml"};
  const std::vector<std::string> geo = {"geometry", logs.geometry, "--model", kModel, "-o", kScratch + "/cal.urdf"};
  const double i64 = static_cast<double>(std::numeric_limits<std::int64_t>::max());
  std::vector<NumericOption> o = {
      {kRobot, "--vx", -0.5, 0.5, false, robot},
      {kRobot, "--vz", -0.5, 0.5, false, robot},
      {kRobot, "--wy", -1.5, 1.5, false, robot},
      {kRobot, "--heave", -0.065, 0.065, false, robot},
      {kRobot, "--duration", 0.01, 86400, false, {"--can", "vcan0", "--check", "--quiet"}},
      {kRobot, "--bring-up-timeout", 1, 3600, false, robot},
      {kRobot, "--u-max", 0.001, 0.2, false, robot},
      {kRobot, "--time-scale", 1, 20, false, robot},
      {kRobot, "--priority", 1, 99, true, robot},
      {kLegnode, "--seed", 0, i64, true, legnode},
      {kLegnode, "--u-max", 0.001, 0.2, false, legnode},
      {kLegnode, "--duration", 0, 86400, false, legnode},
      {kLegnode, "--exit-after-halt", 0, 3600, false, legnode},
      {kLegnode, "--time-scale", 1, 20, false, legnode},
      {kLegnode, "--priority", 1, 99, true, legnode},
      {kCalibrate, "--knots", 2, 16, true, pwm},
      {kCalibrate, "--noise", 1e-7, 0.01, false, geo},
      {kCalibrate, "--max-samples", 30, 1e7, true, geo},
  };
  for (NumericOption& n : o)
    if (n.app == kCalibrate) {
      n.accepted_status = 1;  // the log has no rows
      n.help = {n.base.front(), "--help"};
    }
  return o;
}

TEST(BusAppOptions, PropertyEachNumericOptionIsAcceptedExactlyWhenFiniteAndInItsRange) {
  const EmptyLogs logs;
  expect_each_value_accepted_exactly_when_in_range(numeric_options(logs), "busoptions", 20261224);
}

TEST(BusAppOptions, TheHelpStatesEveryNumericOptionsRange) {
  const EmptyLogs logs;
  expect_help_states_each_range(numeric_options(logs));
}

TEST(BusAppOptions, AnOutputThatCannotBeWrittenIsRefusedBeforeTheBusNamingTheOption) {
  TempDir d("busout");
  std::string out, err;
  const std::string missing = (d / "no-such-folder" / "x").string();
  EXPECT_EQ(run_app(kRobot, {"--can", "vcan0", "--duration", "1", "--check", "--record", missing}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--record '" + missing + "': the folder"), std::string::npos) << err;
  EXPECT_EQ(run_app(kRobot, {"--can", "vcan0", "--duration", "1", "--check", "--report", d.dir.string()}, d.dir, out,
                    err), 2);
  EXPECT_NE(err.find("--report '" + d.dir.string() + "'"), std::string::npos) << err;
  const EmptyLogs logs;
  EXPECT_EQ(run_app(kCalibrate, {"pwm-map", logs.pwm, "-o", missing}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--output '" + missing + "': the folder"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "no-such-folder"));
}

}  // namespace
}  // namespace hexplorer::test
