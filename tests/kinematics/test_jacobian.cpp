// Jacobian of eq. 4.20 and joint velocities (thesis §4.1.3).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "leg_fixture.hpp"

namespace hexplorer {
namespace {

using test::nominal_geometry;

LegKinematicState solved(const LegGeometry& g, const JointCoords& q) {
  LegKinematicState st;
  NaturalCoords n;
  if (!assemble(g, q.L1, q.L2, n)) return st;
  st.natural = n;
  st.valid = true;
  if (!forward_kinematics(g, q, st).converged()) st.valid = false;
  return st;
}

TEST(Jacobian, MatchesCentralFiniteDifferencesOfForwardKinematics) {
  const LegGeometry g = nominal_geometry();
  int checked = 0;
  test::for_joint_grid(g, 7, [&](const JointCoords& q) {
    const LegKinematicState st = solved(g, q);
    if (!st.valid) return;
    const LegJacobian jac = leg_jacobian(g, st);
    ASSERT_NE(jac.status, JacobianStatus::kSingular);
    const double h[3] = {1e-6, 1e-6, 1e-6};
    for (int j = 0; j < 3; ++j) {
      JointCoords qp = q, qm = q;
      double* cp[] = {&qp.L1, &qp.L2, &qp.theta3};
      double* cm[] = {&qm.L1, &qm.L2, &qm.theta3};
      *cp[j] += h[j];
      *cm[j] -= h[j];
      LegKinematicState sp = st, sm = st;
      ASSERT_TRUE(forward_kinematics(g, qp, sp).converged());
      ASSERT_TRUE(forward_kinematics(g, qm, sm).converged());
      const Eigen::Vector3d fd = (sp.p_LegFoot - sm.p_LegFoot) / (2 * h[j]);
      // Truncation O(h²·|d³p|) ≈ 1e-12·10² and FK tolerance 1e-9/1e-6 = 1e-3 relative
      // noise bound: compare to 2e-3 of the column's size.
      const double scale = std::max(1.0, fd.norm());
      EXPECT_LT((jac.J.col(j) - fd).norm(), 2e-3 * scale) << "column " << j;
    }
    ++checked;
  });
  EXPECT_GT(checked, 300);
}

TEST(Jacobian, JointVelocitiesMatchFiniteDifferencesOfInverseKinematics) {
  const LegGeometry g = nominal_geometry();
  const Eigen::Vector3d p0(0.10, -0.235, -0.02);
  const Eigen::Vector3d v(0.03, 0.004, 0.04);  // 5 cm/s, mostly horizontal
  int checked = 0;
  for (int k = 0; k <= 50; ++k) {
    const Eigen::Vector3d p = p0 + v * (0.02 * k);
    JointCoords q, qp, qm;
    if (inverse_kinematics(g, p, q) != IkStatus::kOk) continue;
    const double h = 1e-4;  // seconds along the path
    ASSERT_NE(inverse_kinematics(g, Eigen::Vector3d(p + v * h), qp), IkStatus::kUnreachable);
    ASSERT_NE(inverse_kinematics(g, Eigen::Vector3d(p - v * h), qm), IkStatus::kUnreachable);
    const Eigen::Vector3d fd((qp.L1 - qm.L1) / (2 * h), (qp.L2 - qm.L2) / (2 * h),
                             (qp.theta3 - qm.theta3) / (2 * h));
    const LegKinematicState st = solved(g, q);
    ASSERT_TRUE(st.valid);
    Eigen::Vector3d qdot;
    ASSERT_NE(joint_velocities(g, st, v, qdot), JacobianStatus::kSingular);
    // IK is analytic: central differences with h = 1e-4 s are exact to ≈ 1e-9 relative.
    EXPECT_LT((qdot - fd).norm(), 1e-7 + 1e-6 * fd.norm()) << "k " << k;
    Eigen::Vector3d back;
    ASSERT_NE(foot_velocity(g, st, qdot, back), JacobianStatus::kSingular);
    EXPECT_LT((back - v).norm(), 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(Jacobian, DetectsLockUpWhenThighAndShankAlign) {
  // θ2 − π/2 = θ1: the foot strut continues the thigh, N is singular (the reach limit).
  const LegGeometry g = nominal_geometry();
  for (double eps : {0.0, 1e-4, 0.05}) {
    const double t1 = -0.3;
    const ModellingCoords m{t1, t1 + kPi<double> / 2 + eps, 0.0};
    LegKinematicState st;
    st.natural = natural_from_modelling(g, m);
    st.valid = true;
    st.cos_theta3 = 1.0;
    st.sin_theta3 = 0.0;
    const LegJacobian jac = leg_jacobian(g, st);
    Eigen::Vector3d qdot;
    const JacobianStatus s = joint_velocities(g, st, Eigen::Vector3d(0.01, 0, 0), qdot);
    if (eps == 0.0) {
      EXPECT_EQ(jac.status, JacobianStatus::kSingular);
      EXPECT_EQ(s, JacobianStatus::kSingular);
      EXPECT_EQ(qdot, Eigen::Vector3d::Zero());
    } else if (eps == 1e-4) {
      EXPECT_EQ(jac.status, JacobianStatus::kIllConditioned);
      EXPECT_GT(jac.condition, kLockupCondition);
    } else {
      EXPECT_EQ(jac.status, JacobianStatus::kOk);
    }
  }
}

TEST(Jacobian, ConditionNumberOfTwoByTwoIsExact) {
  Eigen::Matrix2d A;
  A << 3, 0, 0, 0.5;
  EXPECT_NEAR(detail::condition_2x2(A), 6.0, 1e-12);
  A << 1, 2, 3, 4;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(A);
  EXPECT_NEAR(detail::condition_2x2(A),
              svd.singularValues()(0) / svd.singularValues()(1), 1e-9);
}

TEST(Jacobian, WellConditionedOverTheWorkspace) {
  // The design goal of the geometry: no lock-up anywhere in the joint box.
  const LegGeometry g = nominal_geometry();
  double worst = 0;
  test::for_joint_grid(g, 9, [&](const JointCoords& q) {
    const LegKinematicState st = solved(g, q);
    if (!st.valid) return;
    const LegJacobian jac = leg_jacobian(g, st);
    EXPECT_EQ(jac.status, JacobianStatus::kOk);
    worst = std::max(worst, jac.condition);
  });
  EXPECT_LT(worst, 20.0);
}

}  // namespace
}  // namespace hexplorer
