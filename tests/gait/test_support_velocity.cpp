// Support-foot velocity (eq. 3.26) and the exact relative foot path (eqs. 4.24–4.25, 4.28):
// support_velocity.hpp.
#include "hexplorer/gait/support_velocity.hpp"

#include <cmath>
#include <random>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "hexplorer/gait/leg_numbering.hpp"

namespace {

using hexplorer::Vec2;
using hexplorer::Vec3;
using namespace hexplorer::gait;  // NOLINT: test brevity

constexpr double kRho = 0.2;  // hip radius [m]; any value will do, the law is general in ρ

/// Right-handed rotation about +y: x ↦ (cos θ, 0, −sin θ), the leg-frame convention.
Eigen::Matrix3d rot_y(double th) {
  Eigen::Matrix3d R;
  R << std::cos(th), 0.0, std::sin(th), 0.0, 1.0, 0.0, -std::sin(th), 0.0, std::cos(th);
  return R;
}

/// Body origin in {W} after time t of the constant body twist (v_x, v_z in {B}, ω about y),
/// starting at the world origin with {B} = {W}: P(t) = ∫₀ᵗ R_y(ω τ) v dτ in closed form.
Eigen::Vector3d body_position(double vx, double vz, double w, double t) {
  const Eigen::Vector3d v(vx, 0.0, vz);
  if (w == 0.0) return t * v;
  Eigen::Matrix3d I;
  const double s = std::sin(w * t) / w, c = (1.0 - std::cos(w * t)) / w;
  I << s, 0.0, c, 0.0, t, 0.0, -c, 0.0, s;
  return I * v;
}

/// A world-fixed point seen from leg frame {L} (angle δ, radius ρ) of the moving body.
Eigen::Vector3d foot_in_leg(const Eigen::Vector3d& p_W, double vx, double vz, double w,
                            double delta, double rho, double t) {
  const Eigen::Matrix3d R_WB = rot_y(w * t);
  const Eigen::Vector3d p_B = R_WB.transpose() * (p_W - body_position(vx, vz, w, t));
  const Eigen::Vector3d o_BL = rho * Eigen::Vector3d(std::cos(delta), 0.0, -std::sin(delta));
  return rot_y(delta).transpose() * (p_B - o_BL);
}

TEST(SupportVelocity, Eq326MatchesFiniteDifferenceOfWorldFixedFoot) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uv(-0.05, 0.05), uw(-0.4, 0.4), ux(0.05, 0.16),
      uz(-0.08, 0.08), uy(-0.26, -0.2);
  // Central difference, h = 1e-4 s: truncation h²|p'''|/6 ≤ 1e-8 · (ω²|v| + |ω|³|p|) ≈ 1e-10,
  // rounding ε|p|/h ≈ 1e-12; 1e-9 m/s is far above both and far below any sign error.
  const double h = 1e-4;
  for (int i = 1; i <= kNumGaitLegs; ++i) {
    const double delta = leg_delta<double>(i);
    for (int trial = 0; trial < 50; ++trial) {
      BodyInputs I{uv(rng), uv(rng), uw(rng), 0.0};
      if (trial == 0) I.wy = 0.0;
      const Vec3<double> p_L(ux(rng), uy(rng), uz(rng));
      const Eigen::Vector3d o_BL = kRho * Eigen::Vector3d(std::cos(delta), 0.0, -std::sin(delta));
      const Eigen::Vector3d p_W = rot_y(delta) * p_L + o_BL;  // body at the origin at t = 0
      const Eigen::Vector3d fd = (foot_in_leg(p_W, I.vx, I.vz, I.wy, delta, kRho, h) -
                                  foot_in_leg(p_W, I.vx, I.vz, I.wy, delta, kRho, -h)) /
                                 (2.0 * h);
      const Vec3<double> v = support_foot_velocity(I, delta, kRho, p_L);
      EXPECT_NEAR(v(0), fd(0), 1e-9) << "leg " << i;
      EXPECT_EQ(v(1), 0.0);
      EXPECT_NEAR(fd(1), 0.0, 1e-9);
      EXPECT_NEAR(v(2), fd(2), 1e-9) << "leg " << i;
      // The planar motion of eq. 4.24 is the same law.
      const Vec2<double> v2 =
          foot_velocity_at(foot_motion(I, delta, kRho), Vec2<double>(p_L(0), p_L(2)));
      EXPECT_DOUBLE_EQ(v2(0), v(0));
      EXPECT_DOUBLE_EQ(v2(1), v(2));
    }
  }
}

TEST(SupportVelocity, PureTranslationTowardLegOneMovesItsFootInward) {
  // Body moving along x_B (toward leg 1, δ₁ = 0): leg 1's support foot slides toward the
  // body, −x_L, at the body speed; leg 4 (δ = −π) sees it move outward.
  const BodyInputs I{0.02, 0.0, 0.0, 0.0};
  const Vec3<double> p(0.11, -0.24, 0.0);
  const Vec3<double> v1 = support_foot_velocity(I, leg_delta<double>(1), kRho, p);
  const Vec3<double> v4 = support_foot_velocity(I, leg_delta<double>(4), kRho, p);
  EXPECT_NEAR(v1(0), -0.02, 1e-15);
  EXPECT_NEAR(v1(2), 0.0, 1e-15);
  EXPECT_NEAR(v4(0), 0.02, 1e-15);
  EXPECT_NEAR(v4(2), 0.0, 1e-15);
}

/// RK4 integration of eq. 4.24.
Vec2<double> rk4(const FootMotion& m, Vec2<double> p, double t, int steps) {
  const double dt = t / steps;
  for (int k = 0; k < steps; ++k) {
    const Vec2<double> k1 = foot_velocity_at(m, p);
    const Vec2<double> k2 = foot_velocity_at(m, Vec2<double>(p + 0.5 * dt * k1));
    const Vec2<double> k3 = foot_velocity_at(m, Vec2<double>(p + 0.5 * dt * k2));
    const Vec2<double> k4 = foot_velocity_at(m, Vec2<double>(p + dt * k3));
    p += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return p;
}

TEST(SupportVelocity, ExactSolutionMatchesRk4) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uv(-0.05, 0.05), uw(-0.5, 0.5), ux(0.05, 0.16),
      uz(-0.08, 0.08), ut(0.1, 4.0);
  // RK4 with dt ≤ 1e-3 s (|ω| dt ≤ 5e-4 rad): global error ~ t dt⁴ |ω|⁵ |p − C| / 120
  // < 1e-15 m; rounding over 4e3 steps ≈ 1e-14 m.  Tolerance 1e-11 m.
  for (int trial = 0; trial < 60; ++trial) {
    const double delta = leg_delta<double>(1 + trial % 6);
    BodyInputs I{uv(rng), uv(rng), uw(rng), 0.0};
    if (trial % 10 == 0) I.wy = 0.0;          // the line of eq. 4.28
    if (trial % 10 == 1) I.wy = 1e-7;         // nearly a line: no 1/ω blow-up
    if (trial % 10 == 2) I.wy = -2e-4;        // small negative yaw rate (series branch)
    const FootMotion m = foot_motion(I, delta, kRho);
    const Vec2<double> p0(ux(rng), uz(rng));
    const double t = ut(rng);
    const int steps = static_cast<int>(std::ceil(t / 1e-3));
    const Vec2<double> exact = foot_position_after(m, p0, t);
    const Vec2<double> num = rk4(m, p0, t, steps);
    EXPECT_NEAR(exact(0), num(0), 1e-11) << trial;
    EXPECT_NEAR(exact(1), num(1), 1e-11) << trial;
  }
}

TEST(SupportVelocity, ExactSolutionIsARotationAboutTheFixedPoint) {
  const FootMotion m = foot_motion(BodyInputs{0.01, -0.02, 0.3, 0.0}, leg_delta<double>(2), kRho);
  const Vec2<double> C(-m.rho - m.b / m.omega, m.a / m.omega);
  EXPECT_NEAR(foot_velocity_at(m, C).norm(), 0.0, 1e-15);  // the fixed point
  const Vec2<double> p0(0.12, 0.03);
  for (double t : {0.5, 2.0, 7.0, 20.0}) {
    const Vec2<double> p = foot_position_after(m, p0, t);
    const double th = m.omega * t;
    const Eigen::Matrix2d R = (Eigen::Matrix2d() << std::cos(th), -std::sin(th), std::sin(th),
                               std::cos(th)).finished();
    const Vec2<double> expected = C + R * (p0 - C);
    EXPECT_NEAR((p - expected).norm(), 0.0, 1e-13) << t;  // |C| ≈ 0.3 m: rounding ≈ 1e-16
  }
}

TEST(SupportVelocity, ZeroYawRateGivesEq428) {
  const BodyInputs I{0.013, -0.021, 0.0, 0.0};
  const double delta = leg_delta<double>(3);
  const FootMotion m = foot_motion(I, delta, kRho);
  const Vec2<double> p0(0.1, -0.02);
  const double t = 3.0;
  const Vec2<double> p = foot_position_after(m, p0, t);
  // Eq. 4.28 as printed.
  EXPECT_NEAR(p(0), (I.vz * std::sin(delta) - I.vx * std::cos(delta)) * t + p0(0), 1e-15);
  EXPECT_NEAR(p(1), (-I.vz * std::cos(delta) - I.vx * std::sin(delta)) * t + p0(1), 1e-15);
}

TEST(SupportVelocity, Eq425XRowAsPrintedHoldsAndZRowIsAnErratum) {
  const BodyInputs I{0.012, 0.017, 0.2, 0.0};
  const double delta = leg_delta<double>(2), w = I.wy, rho = kRho;
  const FootMotion m = foot_motion(I, delta, rho);
  const double x0 = 0.11, z0 = 0.02, sd = std::sin(delta), cd = std::cos(delta);
  auto printed = [&](double t) {
    const double s = std::sin(w * t), c = std::cos(w * t);
    const double x = -s * z0 + c * (x0 + rho) - rho + I.vx / w * (sd - sd * c - cd * s) +
                     I.vz / w * (cd + sd * s - cd * c);
    const double z = c * z0 + s * (x0 + rho) + I.vx / w * (sd - sd * c - cd * s) +
                     I.vz / w * (cd - sd * s + cd * c);
    return Vec2<double>(x, z);
  };
  auto corrected_z = [&](double t) {  // the z row given in support_velocity.hpp
    const double s = std::sin(w * t), c = std::cos(w * t);
    return c * z0 + s * (x0 + rho) + I.vx / w * (cd * c - sd * s - cd) +
           I.vz / w * (sd - sd * c - cd * s);
  };
  for (double t : {0.0, 0.7, 2.5}) {
    const Vec2<double> p = foot_position_after(m, Vec2<double>(x0, z0), t);
    EXPECT_NEAR(printed(t)(0), p(0), 1e-14) << t;  // x row as printed is right
    EXPECT_NEAR(corrected_z(t), p(1), 1e-14) << t;
  }
  // As printed, z(0) = z₀ + 2 v_z cos δ / ω: the initial condition fails.
  EXPECT_NEAR(printed(0.0)(1) - z0, 2.0 * I.vz * cd / w, 1e-14);
  EXPECT_GT(std::abs(printed(0.0)(1) - z0), 1e-3);
}

TEST(SupportVelocity, FloatInstantiation) {
  const BodyInputsf I{0.01f, 0.02f, 0.1f, 0.0f};
  const FootMotionTpl<float> m = foot_motion(I, leg_delta<float>(2), 0.2f);
  const Vec2<float> p = foot_position_after(m, Vec2<float>(0.1f, 0.0f), 1.5f);
  const Vec2<double> pd = foot_position_after(foot_motion(BodyInputs{0.01, 0.02, 0.1, 0.0},
                                                          leg_delta<double>(2), 0.2),
                                              Vec2<double>(0.1, 0.0), 1.5);
  EXPECT_NEAR(static_cast<double>(p(0)), pd(0), 1e-6);  // float rounding ~1e-7 of 0.1 m
  EXPECT_NEAR(static_cast<double>(p(1)), pd(1), 1e-6);
  const Vec3<float> v = support_foot_velocity(I, 0.0f, 0.2f, Vec3<float>(0.1f, -0.24f, 0.0f));
  EXPECT_NEAR(static_cast<double>(v(0)), -0.01, 1e-7);
}

}  // namespace
