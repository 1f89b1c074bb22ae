// Joint velocity PI + feed-forward (§5.2.1): terms, saturation, clamping anti-windup, and a
// closed loop on the joint model with a mis-calibrated map.
#include <gtest/gtest.h>

#include "control_fixture.hpp"
#include "hexplorer/control/velocity_pi.hpp"

namespace hexplorer::control {
namespace {

VelocityPiModel model() {
  VelocityPiModel m;
  m.feedforward = make_linear_feedforward_map(0.1, 0.025, 0.1, 0.025);
  m.kp = 10.0;   // PWM per m/s
  m.ki = 100.0;  // PWM per m
  m.integral_limit = 0.3;
  m.dt = 0.01;
  return m;
}

TEST(VelocityPi, TermsAddUp) {
  const VelocityPiModel m = model();
  std::string why;
  ASSERT_TRUE(is_valid_velocity_pi(m, &why)) << why;
  VelocityPiState st;
  // No error: feed-forward alone.
  VelocityPiOutput o = velocity_pi_step(m, st, 0.01, 0.01);
  EXPECT_NEAR(o.pwm, 0.1 + 0.9 * 0.4, 1e-15);
  EXPECT_EQ(o.integral, 0.0);
  // Error 0.002 m/s: P = 0.02, I = 100 · 0.002 · 0.01 = 0.002.
  o = velocity_pi_step(m, st, 0.01, 0.008);
  EXPECT_NEAR(o.proportional, 0.02, 1e-15);
  EXPECT_NEAR(o.integral, 0.002, 1e-15);
  EXPECT_NEAR(o.pwm, 0.46 + 0.022, 1e-14);
  velocity_pi_reset(st);
  EXPECT_EQ(st.integral, 0.0);
}

TEST(VelocityPi, SaturatesAndDoesNotWindUp) {
  const VelocityPiModel m = model();
  VelocityPiState st;
  // A stalled joint (v_meas = 0) at full speed command: output saturates at +1.
  for (int k = 0; k < 500; ++k) {
    const VelocityPiOutput o = velocity_pi_step(m, st, 0.025, 0.0);
    EXPECT_LE(o.pwm, 1.0);
  }
  EXPECT_TRUE(st.saturated);
  // Clamping: the integral stopped growing once u passed 1 (ff 1 already), so it is 0 here.
  EXPECT_LT(st.integral, 0.3);
  const double wound = st.integral;
  // The joint frees and overshoots: as soon as the error is negative the output drops.
  const VelocityPiOutput o = velocity_pi_step(m, st, 0.025, 0.03);
  EXPECT_LT(o.pwm, 1.0);
  EXPECT_LE(st.integral, wound);
  // And the reverse direction saturates at −1.
  VelocityPiState s2;
  EXPECT_EQ(velocity_pi_step(m, s2, -0.05, 0.02).pwm, -1.0);
  // Non-finite inputs: measurement → feed-forward alone; reference → 0.
  VelocityPiState s3;
  EXPECT_NEAR(velocity_pi_step(m, s3, 0.01, std::nan("")).pwm, 0.46, 1e-15);
  EXPECT_EQ(velocity_pi_step(m, s3, std::nan(""), 0.0).pwm, 0.0);
}

TEST(VelocityPi, ClosedLoopRemovesMapError) {
  // The map thinks the screw is 20 % faster and its dead zone 30 % smaller than it is; the
  // PI (on the true velocity) brings it to the reference.
  test::JointPlant p = test::screw_plant();
  VelocityPiModel m = model();
  m.feedforward = test::mis_calibrated(p, 0.20, -0.30);
  VelocityPiState st;
  double v_ff_only = 0.0;
  {
    test::JointPlant q = p;
    const double u = feedforward_pwm(m.feedforward, 0.01);
    for (int k = 0; k < 3000; ++k) q.step(u, 0.001);
    v_ff_only = q.v;
  }
  for (int k = 0; k < 300; ++k) {
    const VelocityPiOutput o = velocity_pi_step(m, st, 0.01, p.v);
    for (int s = 0; s < 10; ++s) p.step(o.pwm, 0.001);
  }
  // Open loop misses by > 15 %; closed loop within 1 % after 3 s (time constant of the
  // PI loop ≈ 0.15 s here).
  EXPECT_GT(std::fabs(v_ff_only - 0.01), 0.0015);
  EXPECT_NEAR(p.v, 0.01, 1e-4);
}

TEST(VelocityPi, ValidationAndFloat) {
  VelocityPiModel m = model();
  std::string why;
  m.ki = -1.0;
  EXPECT_FALSE(is_valid_velocity_pi(m, &why));
  EXPECT_NE(why.find("ki"), std::string::npos);
  m = model();
  m.dt = 0.0;
  EXPECT_FALSE(is_valid_velocity_pi(m, &why));
  VelocityPiModelTpl<float> mf;
  mf.feedforward = make_linear_feedforward_map(0.1f, 0.3f, 0.1f, 0.3f);
  mf.kp = 0.5f;
  VelocityPiStateTpl<float> sf;
  const VelocityPiOutputTpl<float> o = velocity_pi_step(mf, sf, 0.15f, 0.1f);
  EXPECT_NEAR(o.pwm, 0.55f + 0.025f, 1e-5f);
}

}  // namespace
}  // namespace hexplorer::control
