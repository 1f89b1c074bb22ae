// Kinematic phase and leg states, eqs. 3.19–3.23 (phase.hpp).
#include "hexplorer/gait/phase.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "hexplorer/gait/relative_phase.hpp"

namespace {

using namespace hexplorer::gait;  // NOLINT: test brevity
constexpr double kPi = hexplorer::kPi<double>;

TEST(Phase, IntegratesOnePeriodPerTau) {
  // 10 Hz gait loop, τ = 4 s: 40 ticks make one cycle (eq. 3.19).
  double phi = 0.3;
  for (int k = 0; k < 40; ++k) phi = advance_kinematic_phase(phi, 0.1, 4.0);
  EXPECT_LT(phase_distance(phi, 0.3), 1e-12);
  for (int k = 0; k < 10; ++k) phi = advance_kinematic_phase(phi, 0.1, 4.0);
  EXPECT_LT(phase_distance(phi, 0.55), 1e-12);
  EXPECT_GE(phi, 0.0);
  EXPECT_LT(phi, 1.0);
}

TEST(Phase, WrapsAndHandlesSignedAndInfinitePeriods) {
  EXPECT_NEAR(advance_kinematic_phase(0.95, 0.1, 1.0), 0.05, 1e-15);
  EXPECT_NEAR(advance_kinematic_phase(0.05, 0.1, -1.0), 0.95, 1e-15);  // signed τ (§3.2)
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(advance_kinematic_phase(0.4, 0.1, inf), 0.4);     // no margin limit
  EXPECT_DOUBLE_EQ(advance_kinematic_phase(0.4, 0.1, 0.0), 0.4);     // τ = 0: no NaN
  EXPECT_DOUBLE_EQ(advance_kinematic_phase(1.4, 0.1, 0.0), 0.4);
}

TEST(Phase, LegPhaseIsMathematicalModulo) {
  EXPECT_NEAR(leg_phase(0.1, 0.25), 0.85, 1e-15);  // (3.20) with a negative difference
  EXPECT_NEAR(leg_phase(0.9, 0.25), 0.65, 1e-15);
  EXPECT_DOUBLE_EQ(leg_phase(0.25, 0.25), 0.0);
  EXPECT_LT(leg_phase(0.25 - 1e-17, 0.25), 1.0);
}

TEST(Phase, SupportAndTransferBoundaries) {
  const double beta = 0.6;
  // Touch-down: φ_L = 0, support, φ_S = 0.
  LegPhaseState<double> s = calc_leg_phase_state(0.3, 0.3, beta);
  EXPECT_TRUE(s.support);
  EXPECT_DOUBLE_EQ(s.phi_S, 0.0);
  EXPECT_DOUBLE_EQ(s.phi_T, 0.0);
  // Lift-off: φ_L = β is still support (3.21), φ_S = 1.
  EXPECT_TRUE(is_support(0.6, beta));
  EXPECT_DOUBLE_EQ(support_phase(0.6, beta), 1.0);
  // Just after lift-off: transfer, φ_T ≈ 0.
  s = calc_leg_phase_state(0.3 + 0.6 + 1e-9, 0.3, beta);
  EXPECT_FALSE(s.support);
  EXPECT_NEAR(s.phi_T, 0.0, 1e-8);
  EXPECT_DOUBLE_EQ(s.phi_S, 1.0);
  // Just before the next touch-down: φ_T → 1.
  s = calc_leg_phase_state(0.3 - 1e-9, 0.3, beta);
  EXPECT_FALSE(s.support);
  EXPECT_NEAR(s.phi_T, 1.0, 1e-8);
  // Middle of transfer.
  EXPECT_NEAR(transfer_phase(0.8, beta), 0.5, 1e-15);
}

TEST(Phase, TransferPhaseFollowsTheDefinitionNotEq323AsPrinted) {
  // §3.1.1: φ_T is 0 at lift-off and 1 at touch-down.  Eq. 3.23 as printed,
  // (1 − φ_L)/(1 − β), runs the other way: it is 1 − φ_T.
  const double beta = 2.0 / 3.0;
  double prev = -1.0;
  for (double phi_L = beta + 1e-6; phi_L < 1.0; phi_L += 1e-3) {
    const double phi_T = transfer_phase(phi_L, beta);
    EXPECT_GT(phi_T, prev);  // increasing through the transfer
    EXPECT_GE(phi_T, 0.0);
    EXPECT_LT(phi_T, 1.0);
    EXPECT_NEAR(phi_T, 1.0 - (1.0 - phi_L) / (1.0 - beta), 1e-12);  // complement of printed
    prev = phi_T;
  }
}

TEST(Phase, SupportFractionOfACycleIsBeta) {
  for (const double beta : {0.5, 0.6, 2.0 / 3.0, 0.9}) {
    int support = 0;
    constexpr int n = 100000;
    for (int k = 0; k < n; ++k)
      support += calc_leg_phase_state((k + 0.5) / n, 0.37, beta).support ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(support) / n, beta, 2.0 / n);
  }
}

TEST(Phase, SupportPhaseRunsZeroToOne) {
  const double beta = 0.75;
  double prev = -1.0;
  for (double phi_L = 0.0; phi_L <= beta; phi_L += 1e-3) {
    const double phi_S = support_phase(phi_L, beta);
    EXPECT_GT(phi_S, prev);
    EXPECT_LE(phi_S, 1.0);
    prev = phi_S;
  }
}

TEST(Phase, LegsInSupportOverAGaitCycle) {
  // At the tabulated crab angles the touch-downs are spread evenly: β = ½ keeps exactly
  // three feet down (tripod), β = ⅔ exactly four; and for any α, β ∈ [½, 1) at least three.
  for (int row = 0; row < 6; ++row) {
    const double alpha = (2 * row + 1) * kPi / 6;
    for (const auto& [beta, expected] : {std::pair{0.5, 3}, std::pair{2.0 / 3.0, 4}}) {
      const auto psi = relative_phases(alpha, beta);
      for (double phi = 0.001; phi < 1.0; phi += 1.0 / 97) {
        int n = 0;
        for (const double p : psi) n += calc_leg_phase_state(phi, p, beta).support ? 1 : 0;
        EXPECT_EQ(n, expected) << "alpha " << alpha << " phi " << phi;
      }
    }
  }
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> a(0.0, 2 * kPi), b(0.5, 1.0), f(0.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double alpha = a(rng), beta = b(rng), phi = f(rng);
    const auto psi = relative_phases(alpha, beta);
    int n = 0;
    for (const double p : psi) n += calc_leg_phase_state(phi, p, beta).support ? 1 : 0;
    EXPECT_GE(n, 3) << alpha << " " << beta << " " << phi;
  }
}

TEST(Phase, TouchDownAndLiftOffPhases) {
  const double psi = 0.8, beta = 0.7;
  EXPECT_DOUBLE_EQ(touch_down_phase(psi), 0.8);
  EXPECT_NEAR(lift_off_phase(psi, beta), 0.5, 1e-15);
  EXPECT_TRUE(calc_leg_phase_state(touch_down_phase(psi), psi, beta).support);
  EXPECT_TRUE(calc_leg_phase_state(lift_off_phase(psi, beta), psi, beta).support);
  EXPECT_FALSE(calc_leg_phase_state(lift_off_phase(psi, beta) + 0.005, psi, beta).support);
}

TEST(Phase, FloatScalar) {
  const LegPhaseState<float> s = calc_leg_phase_state(0.9f, 0.1f, 0.5f);
  EXPECT_FALSE(s.support);
  EXPECT_NEAR(s.phi_T, 0.6f, 1e-6f);
  EXPECT_NEAR(advance_kinematic_phase(0.95f, 0.1f, 1.0f), 0.05f, 1e-6f);
}

}  // namespace
