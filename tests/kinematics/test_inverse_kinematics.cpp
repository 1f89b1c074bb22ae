// Closed-form inverse kinematics (thesis §4.1.2, eqs. 4.15–4.19).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "leg_fixture.hpp"

namespace hexplorer {
namespace {

using test::nominal_geometry;

TEST(InverseKinematics, InvertsForwardKinematicsOverTheJointBox) {
  // IK(FK(q)) = q and FK(IK(p)) = p on a dense grid (15³ poses) of every assembling pose.
  for (unsigned seed : {0u, 3u}) {
    const LegGeometry g = seed == 0 ? nominal_geometry() : test::perturbed_geometry(seed);
    int checked = 0;
    test::for_joint_grid(g, 15, [&](const JointCoords& q) {
      NaturalCoords n;
      if (!assemble(g, q.L1, q.L2, n)) return;
      LegKinematicState st;
      st.natural = n;
      st.valid = true;
      ASSERT_TRUE(forward_kinematics(g, q, st).converged());
      const Eigen::Vector3d p = st.p_LegFoot;
      JointCoords qi;
      ASSERT_EQ(inverse_kinematics(g, p, qi), IkStatus::kOk) << q.L1 << " " << q.L2;
      EXPECT_NEAR(qi.L1, q.L1, 1e-9);
      EXPECT_NEAR(qi.L2, q.L2, 1e-9);
      EXPECT_NEAR(qi.theta3, q.theta3, 1e-9);
      LegKinematicState st2 = st;
      ASSERT_TRUE(forward_kinematics(g, qi, st2).converged());
      EXPECT_LT((st2.p_LegFoot - p).norm(), 1e-9);
      ++checked;
    });
    EXPECT_GT(checked, 15 * 15 * 15 * 9 / 10);
  }
}

TEST(InverseKinematics, RandomReachablePointsRoundTrip) {
  const LegGeometry g = nominal_geometry();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-0.05, 0.25), uy(-0.28, -0.19), uz(-0.15, 0.15);
  int ok = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    JointCoords q;
    const IkStatus s = inverse_kinematics(g, p, q);
    if (s != IkStatus::kOk) continue;
    ++ok;
    NaturalCoords n;
    ASSERT_TRUE(assemble(g, q.L1, q.L2, n));
    LegKinematicState st;
    st.natural = n;
    st.valid = true;
    ASSERT_TRUE(forward_kinematics(g, q, st).converged());
    EXPECT_LT((st.p_LegFoot - p).norm(), 1e-9)
        << "p " << p.transpose() << " fk " << st.p_LegFoot.transpose() << " q " << q.L1 << " "
        << q.L2 << " nat " << n.vc << " " << n.ve << " " << n.wc << " " << n.we;
  }
  EXPECT_GT(ok, 500);
}

TEST(InverseKinematics, UnreachableTargetsReturnAnErrorAndNoNaN) {
  const LegGeometry g = nominal_geometry();
  JointCoords q{1.0, 2.0, 3.0};
  EXPECT_EQ(inverse_kinematics(g, Eigen::Vector3d(0.1, -1.0, 0.0), q), IkStatus::kUnreachable);
  EXPECT_EQ(inverse_kinematics(g, Eigen::Vector3d(0.6, 0.0, 0.05), q),
            IkStatus::kUnreachable);  // beyond R1 + R2 from the pivot
  EXPECT_EQ(inverse_kinematics(g, Eigen::Vector3d(std::nan(""), -0.2, 0.0), q),
            IkStatus::kInvalidInput);
  EXPECT_EQ(q.L1, 1.0);  // untouched
  EXPECT_EQ(q.L2, 2.0);
  // Reachable by the linkage on the robot's branch but beyond the screws' travel: the
  // corners of the branch's (θ1, θ2) box lie outside the (curved) image of the joint box.
  int outside = 0;
  for (double t1 : {g.theta1_lo, g.theta1_hi})
    for (double t2 : {g.theta2_lo, g.theta2_hi}) {
      const Eigen::Vector3d p = foot_from_modelling(g, ModellingCoords{t1, t2, 0.0});
      const IkStatus s = inverse_kinematics(g, p, q);
      if (s != IkStatus::kOutsideLimits) continue;
      ++outside;
      EXPECT_TRUE(std::isfinite(q.L1) && std::isfinite(q.L2));  // values kept
      EXPECT_FALSE(within_limits(g, q));
    }
  EXPECT_GE(outside, 1);
  // Above the workspace: only another assembly of the closure has these lengths.
  EXPECT_EQ(inverse_kinematics(g, Eigen::Vector3d(0.10, -0.185, 0.0), q),
            IkStatus::kUnreachable);
  // Beyond the hip range.
  EXPECT_EQ(inverse_kinematics(g, Eigen::Vector3d(0.0, -0.24, 0.12), q),
            IkStatus::kOutsideLimits);
}

TEST(InverseKinematics, FootDirectlyUnderTheRings) {
  // A geometry whose pivot is outboard (R7 > 0) puts reachable feet at r = √(x²+z²) − R7 < 0,
  // the case the thesis adds to eqs. 4.15–4.16: atan2 handles it without a branch.
  LegGeometry g = nominal_geometry();
  g.R7 = 0.03;
  g.assembly_sign = 0;  // a made-up leg: no assembly branch to check
  const ModellingCoords m{-0.2, -1.0, 0.1};  // shank swung inward past the pivot
  const Eigen::Vector3d p = foot_from_modelling(g, m);
  const double r = std::hypot(p(0), p(2)) - g.R7;
  ASSERT_LT(r, 0.0);
  ModellingCoords mi;
  ASSERT_EQ(modelling_from_cartesian(g, p, mi), IkStatus::kOk);
  EXPECT_NEAR(mi.theta1, m.theta1, 1e-12);
  EXPECT_NEAR(mi.theta2, m.theta2, 1e-12);
  EXPECT_NEAR(mi.theta3, m.theta3, 1e-12);
  // On the hip axis θ3 is undefined: the hint is kept.
  const Eigen::Vector3d on_axis(0.0, p(1), 0.0);
  ASSERT_EQ(modelling_from_cartesian(g, on_axis, mi, 0.25), IkStatus::kOk);
  EXPECT_EQ(mi.theta3, 0.25);
  EXPECT_NEAR((foot_from_modelling(g, ModellingCoords{mi.theta1, mi.theta2, 0.0}) - on_axis)
                  .norm(), 0.0, 1e-12);
}

TEST(InverseKinematics, ModellingAndNaturalCoordinatesAreConsistent) {
  const LegGeometry g = nominal_geometry();
  const ModellingCoords m{-0.2, 0.1, 0.3};
  const NaturalCoords n = natural_from_modelling(g, m);
  const ModellingCoords back = modelling_from_natural(g, n, m.theta3);
  EXPECT_NEAR(back.theta1, m.theta1, 1e-14);
  EXPECT_NEAR(back.theta2, m.theta2, 1e-14);
  const Eigen::Vector2d vw = planar_foot_from_natural(g, n);
  const Eigen::Vector3d p = foot_from_modelling(g, m);
  EXPECT_NEAR((leg_frame_from_planar<double>(vw, m.theta3) - p).norm(), 0.0, 1e-14);
  const JointCoords a = joint_from_modelling(g, m), b = joint_from_natural(g, n, m.theta3);
  EXPECT_NEAR(a.L1, b.L1, 1e-15);
  EXPECT_NEAR(a.L2, b.L2, 1e-15);
}

}  // namespace
}  // namespace hexplorer
