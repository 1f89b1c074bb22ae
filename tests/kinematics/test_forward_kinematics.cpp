// Forward kinematics (thesis §4.1.1): Newton–Raphson on the natural coordinates.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "leg_fixture.hpp"

namespace hexplorer {
namespace {

using test::nominal_geometry;

TEST(ForwardKinematics, HomePoseSolvesInAtMostOneIteration) {
  const LegGeometry g = nominal_geometry();
  LegKinematicState st;
  reset_to_home(g, st);
  const FkResult r = forward_kinematics(g, JointCoords{g.L1_min, g.L2_min, 0.0}, st);
  ASSERT_TRUE(r.converged());
  EXPECT_LE(r.iterations, 1);
  EXPECT_LE(r.residual, 1e-9);
}

TEST(ForwardKinematics, ConstraintJacobianMatchesFiniteDifferencesOfEq46) {
  // Eq. 4.7's first row as printed is not ∂φ0/∂x; the corrected one is.
  const LegGeometry g = nominal_geometry();
  const NaturalCoords x = g.home;
  const Eigen::Matrix4d J = natural_constraint_jacobian(g, x);
  const double h = 1e-7;
  for (int j = 0; j < 4; ++j) {
    NaturalCoords xp = x, xm = x;
    double* cp[] = {&xp.vc, &xp.ve, &xp.wc, &xp.we};
    double* cm[] = {&xm.vc, &xm.ve, &xm.wc, &xm.we};
    *cp[j] += h;
    *cm[j] -= h;
    const Eigen::Vector4d fd = (natural_constraints(g, xp, g.L1_min, g.L2_min) -
                                natural_constraints(g, xm, g.L1_min, g.L2_min)) /
                               (2 * h);
    // Central differences of a quadratic are exact up to rounding: ≈ 1e-16/1e-7.
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(J(i, j), fd(i), 1e-8) << "row " << i << " col " << j;
  }
  // The printed row would be twice the true one minus a constant: it must differ.
  const double printed = x.vc + x.ve - g.R7;
  EXPECT_GT(std::abs(printed - J(0, 0)), 1e-3);
}

// Walk the joint box in a snake so consecutive samples are neighbours (a warm start).
template <typename F>
void snake(const LegGeometry& g, int n, F&& f) {
  // Boustrophedon in all three indices: each step changes one index by one.
  int row = 0;
  for (int k = 0; k < n; ++k)
    for (int ii = 0; ii < n; ++ii, ++row)
      for (int jj = 0; jj < n; ++jj) {
        const int i = (k % 2 == 0) ? ii : n - 1 - ii;
        const int j = (row % 2 == 0) ? jj : n - 1 - jj;
        f(JointCoords{g.L1_min + (g.L1_max - g.L1_min) * i / (n - 1),
                      g.L2_min + (g.L2_max - g.L2_min) * j / (n - 1),
                      g.theta3_min + (g.theta3_max - g.theta3_min) * k / (n - 1)});
      }
}

TEST(ForwardKinematics, WarmStartedSolutionsSatisfyTheConstraints) {
  for (unsigned seed : {0u, 1u, 2u}) {
    const LegGeometry g = seed == 0 ? nominal_geometry() : test::perturbed_geometry(seed);
    LegKinematicState st;
    reset_to_home(g, st);
    int solved = 0;
    snake(g, 25, [&](const JointCoords& q) {
      FkOptions o;
      o.max_iterations = 20;
      const FkResult r = forward_kinematics(g, q, st, o);
      if (!r.converged()) {
        // Only a pose that cannot assemble may fail: check with the robust solver.
        NaturalCoords n;
        EXPECT_FALSE(assemble(g, q.L1, q.L2, n)) << q.L1 << " " << q.L2 << " status " << int(r.status) << " res " << r.residual;
        reset_to_home(g, st);
        return;
      }
      ++solved;
      const Eigen::Vector4d phi = natural_constraints(g, st.natural, q.L1, q.L2);
      EXPECT_LT(phi.cwiseAbs().maxCoeff(), 1e-9 * 2 * 0.3);
      EXPECT_TRUE(st.p_LegFoot.allFinite());
    });
    EXPECT_GT(solved, 25 * 25 * 25 * 9 / 10) << "seed " << seed;
  }
}

TEST(ForwardKinematics, WarmStartAt100HzReachesTenMicronsInTwoIterations) {
  // Support trajectories: straight horizontal lines at the support height, sampled at
  // 100 Hz at foot speeds up to U_max = 5 cm/s (0.5 mm per tick).  Thesis §4.1.1: the
  // warm-started Newton reaches < 1e-5 m in 1–2 iterations.
  const LegGeometry g = nominal_geometry();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> heading(0, 2 * kPi<double>), speed(0.005, 0.05);
  int paths = 0, worst_iterations = 0;
  double worst_error = 0;
  while (paths < 200) {
    const double y = -0.235;
    const Eigen::Vector3d p0(0.12, y, 0.0);
    const double a = heading(rng), u = speed(rng);
    const Eigen::Vector3d v(u * std::cos(a), 0, u * std::sin(a));
    JointCoords q;
    if (inverse_kinematics(g, p0, q) != IkStatus::kOk) continue;
    LegKinematicState st;
    NaturalCoords n;
    ASSERT_TRUE(assemble(g, q.L1, q.L2, n));
    st.natural = n;
    st.valid = true;
    ++paths;
    for (int tick = 1; tick <= 100; ++tick) {
      const Eigen::Vector3d p = p0 + v * (0.01 * tick);
      if (inverse_kinematics(g, p, q) != IkStatus::kOk) break;  // left the workspace
      FkOptions o;
      o.max_iterations = 2;
      o.tolerance = 1e-6;  // residual as a length; the foot error is ≤ ≈ 3× this
      const FkResult r = forward_kinematics(g, q, st, o);
      ASSERT_TRUE(r.converged()) << "path " << paths << " tick " << tick;
      worst_iterations = std::max(worst_iterations, r.iterations);
      worst_error = std::max(worst_error, (st.p_LegFoot - p).norm());
    }
  }
  EXPECT_LE(worst_iterations, 2);
  EXPECT_LT(worst_error, 1e-5);
}

TEST(ForwardKinematics, ColdStartConvergesOrReportsFailureWithinTheCap) {
  const LegGeometry g = nominal_geometry();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int converged = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const JointCoords q{g.L1_min + (g.L1_max - g.L1_min) * u(rng),
                        g.L2_min + (g.L2_max - g.L2_min) * u(rng),
                        g.theta3_min + (g.theta3_max - g.theta3_min) * u(rng)};
    LegKinematicState st;
    reset_to_home(g, st);
    FkOptions o;
    o.max_iterations = 8;
    const FkResult r = forward_kinematics(g, q, st, o);
    EXPECT_LE(r.iterations, o.max_iterations);
    EXPECT_TRUE(std::isfinite(r.residual) || r.status == FkStatus::kInvalidInput);
    EXPECT_TRUE(st.p_LegFoot.allFinite());
    if (r.converged()) {
      ++converged;
      EXPECT_LE(r.residual, 1e-9);
    } else {
      EXPECT_FALSE(st.valid);
    }
  }
  // From the home pose the whole joint box is within Newton's basin in this geometry.
  EXPECT_GT(converged, 1900);
}

TEST(ForwardKinematics, InvalidInputIsReportedAndNoNaNLeaves) {
  const LegGeometry g = nominal_geometry();
  LegKinematicState st;
  reset_to_home(g, st);
  ASSERT_TRUE(forward_kinematics(g, JointCoords{g.L1_min, g.L2_min, 0.0}, st).converged());
  const Eigen::Vector3d good = st.p_LegFoot;
  for (const JointCoords& bad : {JointCoords{std::nan(""), 0.05, 0.0},
                                 JointCoords{0.05, -0.01, 0.0},
                                 JointCoords{0.05, 0.05, std::numeric_limits<double>::infinity()}}) {
    const FkResult r = forward_kinematics(g, bad, st);
    EXPECT_EQ(r.status, FkStatus::kInvalidInput);
    EXPECT_FALSE(st.valid);
    EXPECT_EQ(st.p_LegFoot, good);
  }
  // A pair of lengths no assembly reaches: the cap ends it, the state stays finite.
  const FkResult r = forward_kinematics(g, JointCoords{0.5, 0.001, 0.0}, st);
  EXPECT_FALSE(r.converged());
  EXPECT_TRUE(st.p_LegFoot.allFinite());
}

TEST(ForwardKinematics, FloatAgreesWithDoubleWithinTenMicrons) {
  const LegGeometry g = nominal_geometry();
  const LegGeometryf gf = g.cast<float>();
  LegKinematicState st;
  LegKinematicStateTpl<float> sf;
  reset_to_home(g, st);
  reset_to_home(gf, sf);
  double worst = 0;
  snake(g, 15, [&](const JointCoords& q) {
    FkOptions o;
    o.max_iterations = 20;
    if (!forward_kinematics(g, q, st, o).converged()) {
      reset_to_home(g, st);
      reset_to_home(gf, sf);
      return;
    }
    const auto rf = forward_kinematics(
        gf, JointCoordsTpl<float>{float(q.L1), float(q.L2), float(q.theta3)}, sf, o);
    ASSERT_TRUE(rf.converged()) << q.L1 << " " << q.L2;
    worst = std::max(worst, (sf.p_LegFoot.cast<double>() - st.p_LegFoot).norm());
  });
  EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace hexplorer
