// Log readers: both CSV forms, any column order, and every malformed-input error names
// file:line and the reason.
#include <gtest/gtest.h>

#include "hexplorer/calib/logs.hpp"

using namespace hexplorer::calib;
using hexplorer::control::Joint;

TEST(CalibLogs, JointRunAnyColumnOrderAndComments) {
  const std::string text =
      "# open-loop run\n"
      "joint, count ,t,pwm,leg,extra\n"
      "L1,10,0.00,0.5,3,x\n"
      "\n"
      "theta3,-4,0.01,-0.25,3,y\r\n"
      "L2,+7,0.02,1,6,z\n";
  const JointRunResult r = parse_joint_run_csv(text, "run.csv");
  ASSERT_TRUE(r.ok()) << r.error.message();
  ASSERT_EQ(r.samples->size(), 3u);
  const auto& s = *r.samples;
  EXPECT_EQ(s[0].joint, Joint::kL1);
  EXPECT_EQ(s[0].count, 10);
  EXPECT_EQ(s[0].leg, 3);
  EXPECT_DOUBLE_EQ(s[0].pwm, 0.5);
  EXPECT_EQ(s[0].line, 3);
  EXPECT_EQ(s[1].joint, Joint::kTheta3);
  EXPECT_EQ(s[1].count, -4);
  EXPECT_DOUBLE_EQ(s[1].t, 0.01);
  EXPECT_EQ(s[2].joint, Joint::kL2);
  EXPECT_EQ(s[2].count, 7);
  EXPECT_EQ(s[2].leg, 6);
}

TEST(CalibLogs, JointRunRoundTrip) {
  std::vector<JointRunSample> v{{0.0, 1, Joint::kL1, 0.1, 5, 0}, {0.01, 2, Joint::kTheta3, -0.3, -12, 0}};
  const JointRunResult r = parse_joint_run_csv(format_joint_run_csv(v), "x");
  ASSERT_TRUE(r.ok()) << r.error.message();
  ASSERT_EQ(r.samples->size(), 2u);
  EXPECT_EQ((*r.samples)[1].count, -12);
  EXPECT_EQ((*r.samples)[1].pwm, -0.3);
  EXPECT_EQ((*r.samples)[1].joint, Joint::kTheta3);
}

struct BadCase {
  const char* text;
  const char* message;  // the exact "file:line: reason"
};

TEST(CalibLogs, JointRunErrors) {
  const BadCase cases[] = {
      {"", "r.csv: empty log: no header line"},
      {"t,leg,pwm,count\n0,1,0,0\n", "r.csv:1: header: missing column joint (required: t,leg,pwm,count,joint)"},
      {"t,leg,count\n", "r.csv:1: header: missing columns pwm, joint (required: t,leg,pwm,count,joint)"},
      {"t,leg,pwm,count,joint,t\n", "r.csv:1: header: column 't' appears twice"},
      {"t,leg,pwm,count,joint\n", "r.csv: no data rows after the header"},
      {"t,leg,pwm,count,joint\n0,1,0.1,3,L1\n0.01,7,0.1,3,L1\n", "r.csv:3: field 'leg': unknown leg '7' (legs are 1..6)"},
      {"t,leg,pwm,count,joint\n0,0,0.1,3,L1\n", "r.csv:2: field 'leg': unknown leg '0' (legs are 1..6)"},
      {"t,leg,pwm,count,joint\n0,1,0.1,3,hip\n", "r.csv:2: field 'joint': unknown joint 'hip' (expected L1, L2 or theta3)"},
      {"t,leg,pwm,count,joint\n0,1,1.5,3,L1\n", "r.csv:2: field 'pwm': duty 1.5 outside [-1, 1]"},
      {"t,leg,pwm,count,joint\n0,1,abc,3,L1\n", "r.csv:2: field 'pwm': not a number: 'abc'"},
      {"t,leg,pwm,count,joint\nnan,1,0,3,L1\n", "r.csv:2: field 't': not finite: 'nan'"},
      {"t,leg,pwm,count,joint\n0,1,0,3.5,L1\n", "r.csv:2: field 'count': not an integer encoder count: '3.5'"},
      {"t,leg,pwm,count,joint\n0,1,0,3\n", "r.csv:2: expected 5 fields as in the header, got 4"},
      {"t,leg,pwm,count,joint\n1,1,0,3,L1\n0.5,1,0,3,L1\n",
       "r.csv:3: field 't': time goes backwards for leg 1 L1 (0.5 after 1)"},
      {"t,leg,pwm,count,joint\n0,1,,3,L1\n", "r.csv:2: field 'pwm': not a number: ''"},
  };
  for (const auto& c : cases) {
    const JointRunResult r = parse_joint_run_csv(c.text, "r.csv");
    EXPECT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error.message(), c.message) << c.text;
  }
}

TEST(CalibLogs, GeometryReadAndErrors) {
  const std::string ok =
      "foot_z,foot_y,foot_x,theta3,L2,L1,leg,t\n"
      "0.01,-0.24,0.15,0.1,0.06,0.07,2,0\n";
  const GeometryLogResult r = parse_geometry_csv(ok, "g.csv");
  ASSERT_TRUE(r.ok()) << r.error.message();
  const GeometrySample& s = r.samples->at(0);
  EXPECT_EQ(s.leg, 2);
  EXPECT_DOUBLE_EQ(s.L1, 0.07);
  EXPECT_DOUBLE_EQ(s.L2, 0.06);
  EXPECT_DOUBLE_EQ(s.theta3, 0.1);
  EXPECT_DOUBLE_EQ(s.p_LegFoot.x(), 0.15);
  EXPECT_DOUBLE_EQ(s.p_LegFoot.y(), -0.24);
  EXPECT_DOUBLE_EQ(s.p_LegFoot.z(), 0.01);

  const BadCase cases[] = {
      {"t,leg,L1,L2,theta3,foot_x,foot_y\n",
       "g.csv:1: header: missing column foot_z (required: t,leg,L1,L2,theta3,foot_x,foot_y,foot_z)"},
      {"t,leg,L1,L2,theta3,foot_x,foot_y,foot_z\n0,9,0.07,0.06,0,0.1,-0.2,0\n",
       "g.csv:2: field 'leg': unknown leg '9' (legs are 1..6)"},
      {"t,leg,L1,L2,theta3,foot_x,foot_y,foot_z\n0,1,0.07,0.06,0,0.1,-0.2,1e\n",
       "g.csv:2: field 'foot_z': not a number: '1e'"},
      {"t,leg,L1,L2,theta3,foot_x,foot_y,foot_z\n0,1,70,-60,0,0.1,-0.2,0\n",
       "g.csv:2: fields 'L1', 'L2': screw lengths must be positive (got 70, -60; they are in metres)"},
  };
  for (const auto& c : cases) {
    const GeometryLogResult b = parse_geometry_csv(c.text, "g.csv");
    EXPECT_FALSE(b.ok()) << c.text;
    EXPECT_EQ(b.error.message(), c.message) << c.text;
  }
  const GeometryLogResult missing = read_geometry_csv("/nonexistent/g.csv");
  EXPECT_EQ(missing.error.message(), "/nonexistent/g.csv: cannot open the file");
}

// ------------------------------------------------------------------ candump form
// Joint runs as candump logs of JOINT_RUN frames (can/hexplorer.dbc, 0x341..0x346).

TEST(CalibLogs, JointRunCandumpRoundTripSkipsOtherTraffic) {
  std::vector<JointRunSample> v;
  for (int i = 0; i < 300; ++i)  // 300 ticks: the 8-bit tick counter wraps once
    v.push_back({0.01 * i, 4, Joint::kL2, i < 150 ? 0.43217 : -1.0, 1000 + 37 * i, 0});
  v.push_back({3.0, 1, Joint::kTheta3, 0.2, -2147483647 - 1, 0});
  std::string text, why;
  ASSERT_TRUE(format_joint_run_candump(v, text, &why)) << why;
  // A capture of the whole bus: a heartbeat, LEG_JOINTS and a foreign identifier between.
  const std::size_t second = text.find('\n') + 1;
  text.insert(second, "(1700000000.005000) can0 701#01000500\n\n(1700000000.006000) can0 7FF#DEADBEEF\n");
  const JointRunResult r = parse_joint_run_candump(text, "run.log");
  ASSERT_TRUE(r.ok()) << r.error.message();
  ASSERT_EQ(r.samples->size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const JointRunSample& a = v[i];
    const JointRunSample& b = (*r.samples)[i];
    EXPECT_EQ(b.leg, a.leg);
    EXPECT_EQ(b.joint, a.joint);
    EXPECT_EQ(b.count, a.count);
    EXPECT_NEAR(b.t, a.t, 1e-6);           // candump keeps microseconds
    EXPECT_NEAR(b.pwm, a.pwm, 2.5e-5);     // JOINT_RUN carries the duty in 5e-5 steps
  }
  EXPECT_EQ((*r.samples)[1].line, 5);  // after the two inserted frames and the blank line
}

TEST(CalibLogs, JointRunCandumpErrorsNameTheLine) {
  const std::string ok1 = "(1700000000.000000) can0 342#0A00000010270200\n";
  const std::string ok2 = "(1700000000.010000) can0 342#0B00000010270201\n";
  const BadCase cases[] = {
      {"(1700000000.000000) can0 342#0A000000102702\n", "r.log:1: JOINT_RUN_LEG2: 7 data bytes, the DBC says 8"},
      {"(1700000000.000000) can0 342#0A00000010270300\n", "r.log:1: JOINT_RUN_LEG2: joint outside 0..2 (L1, L2, hip)"},
      {"(1700000000.000000) can0 342#0A00000030750200\n", "r.log:1: JOINT_RUN_LEG2: duty 1.5 outside [-1, 1]"},
      {"(1700000000.000000) can0 342#zz\n", nullptr},
      {"(1700000000.000000) can0 701#01000500\n",
       "r.log: no JOINT_RUN frames (identifiers 0x341..0x346) in the candump log"},
  };
  for (const BadCase& c : cases) {
    const JointRunResult r = parse_joint_run_candump(c.text, "r.log");
    ASSERT_FALSE(r.ok()) << c.text;
    if (c.message) {
      EXPECT_EQ(r.error.message(), c.message);
    } else {
      EXPECT_EQ(r.error.line, 1);
      EXPECT_EQ(r.error.message().rfind("r.log:1: ", 0), 0u) << r.error.message();
    }
  }
  // A lost frame: the tick jumps 0 → 2.
  JointRunResult r = parse_joint_run_candump(ok1 + "(1700000000.020000) can0 342#0C00000010270202\n", "r.log");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.message(), "r.log:2: JOINT_RUN_LEG2: tick 2 after 0: 1 frame(s) lost (the PWM between them is "
                               "unknown; record again)");
  // Time going backwards within one joint's series.
  r = parse_joint_run_candump(ok2 + "(1700000000.000000) can0 342#0C00000010270202\n", "r.log");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 2);
  EXPECT_NE(r.error.reason.find("time goes backwards"), std::string::npos) << r.error.reason;
  // Good frames decode: count 10, duty 0.5, hip.
  r = parse_joint_run_candump(ok1 + ok2, "r.log");
  ASSERT_TRUE(r.ok()) << r.error.message();
  EXPECT_EQ((*r.samples)[0].count, 10);
  EXPECT_EQ((*r.samples)[0].joint, Joint::kTheta3);
  EXPECT_NEAR((*r.samples)[1].t, 0.01, 1e-9);
}
