// Log readers: both CSV forms, any column order, and every malformed-input error names
// file:line and the reason.
#include <gtest/gtest.h>

#include "hexplorer/io/calib_logs.hpp"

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
