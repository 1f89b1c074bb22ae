// Body-height loop of the support legs (§5.2.1).
#include <gtest/gtest.h>

#include "hexplorer/control/body_height.hpp"

namespace hexplorer::control {
namespace {

TEST(BodyHeight, SignSaturationAndCorrection) {
  const BodyHeightModel m;
  BodyHeightState st;
  // Foot too high in its leg frame (body sagged): push the foot down.
  EXPECT_LT(body_height_step(m, st, -0.245, -0.240), 0.0);
  body_height_reset(st);
  // Far off: saturated at v_max.
  EXPECT_EQ(body_height_step(m, st, -0.245, -0.200), -m.v_max);
  body_height_reset(st);
  EXPECT_EQ(body_height_step(m, st, -0.245, -0.300), m.v_max);
  const Eigen::Vector3d v = add_height_correction(Eigen::Vector3d(0.01, 0.0, -0.02), 0.003);
  EXPECT_EQ(v, Eigen::Vector3d(0.01, 0.003, -0.02));
  EXPECT_EQ(body_height_step(m, st, std::nan(""), -0.2), 0.0);
}

TEST(BodyHeightLoop, HoldsHeightAgainstASteadySink) {
  // The foot sinks at 2 mm/s relative to its hip (a compressing spring / a slipping screw);
  // PI removes the offset that P alone leaves (2 mm/s ÷ kp = 1 mm).
  for (double ki : {0.0, 0.5}) {
    BodyHeightModel m;
    m.ki = ki;
    BodyHeightState st;
    double y = -0.235;  // starts 1 cm high
    const double y_ref = -0.245, sink = 0.002;
    double max_v = 0.0;
    for (int k = 0; k < 3000; ++k) {  // 30 s
      const double vy = body_height_step(m, st, y_ref, y);
      max_v = std::max(max_v, std::fabs(vy));
      y += (vy + sink) * m.dt;
    }
    EXPECT_LE(max_v, m.v_max);
    if (ki == 0.0) {
      EXPECT_NEAR(y - y_ref, sink / m.kp, 2e-5);
    } else {
      EXPECT_NEAR(y, y_ref, 2e-5);  // ≈ 0 steady-state error
    }
  }
}

TEST(BodyHeightLoop, NoWindupWhileSaturated) {
  BodyHeightModel m;
  BodyHeightState st;
  for (int k = 0; k < 1000; ++k) body_height_step(m, st, -0.245, -0.20);  // 10 s blocked
  EXPECT_LE(std::fabs(st.integral), m.integral_limit);
  EXPECT_EQ(st.integral, 0.0);  // clamping: never integrated while saturated
  // Once the error is small the output is not held in saturation by a wound integral.
  EXPECT_GT(body_height_step(m, st, -0.245, -0.2451), -m.v_max);
}

TEST(BodyHeight, ValidationAndFloat) {
  BodyHeightModel m;
  std::string why;
  EXPECT_TRUE(is_valid_body_height(m, &why));
  m.v_max = 0.0;
  EXPECT_FALSE(is_valid_body_height(m, &why));
  EXPECT_NE(why.find("v_max"), std::string::npos);
  BodyHeightModelTpl<float> mf;
  BodyHeightStateTpl<float> sf;
  EXPECT_LT(body_height_step(mf, sf, -0.245f, -0.244f), 0.0f);
}

}  // namespace
}  // namespace hexplorer::control
