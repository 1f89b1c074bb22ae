// The supervisory input over time (include/hexplorer/sim/command_schedule.hpp): piecewise
// constant from each row's t, the zero command before the first row, and file:line errors
// (malformed rows, and rows outside the physical range of hexplorer/sim/command_limits.hpp).
#include <gtest/gtest.h>

#include <string>

#include "hexplorer/sim/command_schedule.hpp"

namespace hexplorer::sim {
namespace {

CommandSchedule parse(const std::string& text) {
  CommandSchedule s;
  std::string why;
  EXPECT_TRUE(CommandSchedule::parse_csv(text, "cmd.csv", s, &why)) << why;
  return s;
}

TEST(CommandSchedule, EachRowHoldsUntilTheNext) {
  const CommandSchedule s = parse("t,vx,vz,wy\n0,0.01,0,0\n2,0,0.02,0\n5,0,0,0.1\n");
  EXPECT_DOUBLE_EQ(s.at(0.0).vx, 0.01);
  EXPECT_DOUBLE_EQ(s.at(1.999).vx, 0.01);
  EXPECT_DOUBLE_EQ(s.at(2.0).vz, 0.02);
  EXPECT_DOUBLE_EQ(s.at(4.9).vz, 0.02);
  EXPECT_DOUBLE_EQ(s.at(5.0).wy, 0.1);
  EXPECT_DOUBLE_EQ(s.at(1e6).wy, 0.1);
  EXPECT_DOUBLE_EQ(s.last_time(), 5.0);
}

TEST(CommandSchedule, AScheduleStartingLaterHoldsTheRobotStillUntilItsFirstRow) {
  const CommandSchedule s = parse("t,vx,vz,wy,heave\n5,0.02,0.01,0.05,0.003\n");
  for (double t : {0.0, 1.0, 4.999}) {
    const gait::BodyInputs I = s.at(t);
    EXPECT_EQ(I.vx, 0.0) << t;
    EXPECT_EQ(I.vz, 0.0) << t;
    EXPECT_EQ(I.wy, 0.0) << t;
    EXPECT_EQ(I.heave, 0.0) << t;
  }
  EXPECT_DOUBLE_EQ(s.at(5.0).vx, 0.02);
  EXPECT_DOUBLE_EQ(s.at(5.0).heave, 0.003);
}

TEST(CommandSchedule, MalformedRowsNameTheFileAndLine) {
  const auto error = [](const std::string& text) {
    CommandSchedule s;
    std::string why;
    EXPECT_FALSE(CommandSchedule::parse_csv(text, "cmd.csv", s, &why));
    return why;
  };
  EXPECT_EQ(error("t,vx,vz,wy\n0,0.01,0,0\n0,0.02,0,0\n"), "cmd.csv:3: t = 0 does not increase");
  EXPECT_EQ(error("t,vx,vz,wy\n0,nan,0,0\n"), "cmd.csv:2: not a number in '0,nan,0,0'");
  EXPECT_EQ(error("t,vx,vz\n"), "cmd.csv:1: missing column 'wy' (header must be t,vx,vz,wy[,heave])");
  EXPECT_EQ(error("t,vx,vz,wy\n0,1,2\n"), "cmd.csv:2: expected 4 fields, got 3");
  EXPECT_EQ(error("t,vx,vz,wy\n-1,0,0,0\n"), "cmd.csv:2: t must not be negative");
}

TEST(CommandSchedule, RowsOutsideThePhysicalRangeAreRefusedWithFileAndLine) {
  const auto error = [](const std::string& text) {
    CommandSchedule s;
    std::string why;
    EXPECT_FALSE(CommandSchedule::parse_csv(text, "cmd.csv", s, &why));
    return why;
  };
  EXPECT_EQ(error("t,vx,vz,wy\n0,0.01,0,0\n5,0.7,0,0\n"), "cmd.csv:3: vx = 0.7 m/s is outside [-0.5, 0.5] m/s");
  EXPECT_EQ(error("t,vx,vz,wy\n0,0,-1e155,0\n"), "cmd.csv:2: vz = -1e+155 m/s is outside [-0.5, 0.5] m/s");
  EXPECT_EQ(error("t,vx,vz,wy\n0,0,0,2\n"), "cmd.csv:2: wy = 2 rad/s is outside [-1.5, 1.5] rad/s");
  EXPECT_EQ(error("t,vx,vz,wy,heave\n0,0,0,0,0.1\n"), "cmd.csv:2: heave = 0.1 m is outside [-0.065, 0.065] m");
  EXPECT_EQ(error("t,vx,vz,wy\n0,0,0,0\n86400.5,0,0,0\n"),
            "cmd.csv:3: t = 86400.5 s is later than the longest run (86400 s)");
  // At the edges of the range: accepted (the brain scales what exceeds the gait's limit).
  const CommandSchedule edge = parse("t,vx,vz,wy,heave\n0,0.5,-0.5,1.5,-0.065\n86400,0,0,0,0\n");
  EXPECT_DOUBLE_EQ(edge.at(0.0).vx, 0.5);
  EXPECT_DOUBLE_EQ(edge.last_time(), 86400.0);
}

}  // namespace
}  // namespace hexplorer::sim
