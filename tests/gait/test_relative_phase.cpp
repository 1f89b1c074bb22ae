// Relative leg phases ψ_i(α, β), eqs. 3.15–3.18, against Table 3.2 and the wave-gait
// rules of §3.1.4; and the leg numbering / δ_i convention of leg_numbering.hpp.
#include "hexplorer/gait/relative_phase.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace {

using hexplorer::kLegNumbers;
using hexplorer::kPi;
using hexplorer::LegNumber;
using hexplorer::gait::leg_delta;
using hexplorer::gait::leg_heading_angle;
using hexplorer::gait::mod1;
using hexplorer::gait::phase_distance;
using hexplorer::gait::relative_phase;
using hexplorer::gait::relative_phases;

constexpr double kPiD = kPi<double>;

// ---------------------------------------------------------------------------------------
// Table 3.2 of the thesis, transcribed from the text (the thesis's data, not this code's):
// rows α = π/6, 3π/6, …, 11π/6; columns ψ_1 … ψ_6.
// β = 1/2 (in quarters) and β = 2/3 (in sixths).
constexpr std::array<std::array<int, 6>, 6> kTable32Half = {{
    {1, 3, 1, 3, 1, 3},  // π/6
    {1, 3, 1, 3, 1, 3},  // 3π/6
    {1, 3, 1, 3, 1, 3},  // 5π/6
    {1, 3, 1, 3, 1, 3},  // 7π/6
    {1, 3, 1, 3, 1, 3},  // 9π/6
    {1, 3, 1, 3, 1, 3},  // 11π/6
}};
constexpr std::array<std::array<int, 6>, 6> kTable32TwoThirds = {{
    {0, 3, 1, 5, 2, 4},  // π/6
    {1, 3, 0, 4, 2, 5},  // 3π/6
    {2, 4, 0, 3, 1, 5},  // 5π/6
    {2, 5, 1, 3, 0, 4},  // 7π/6
    {1, 5, 2, 4, 0, 3},  // 9π/6
    {0, 4, 2, 5, 1, 3},  // 11π/6
}};

double table_alpha(int row) { return (2.0 * row + 1.0) * kPiD / 6.0; }  // row 0 → π/6

// "Exactly": to rounding of the angle arithmetic, 4 ulp of 1 (the worst entry is 1.5 ulp).
constexpr double kExact = 4.0 * std::numeric_limits<double>::epsilon();

TEST(RelativePhase, ReproducesAll72EntriesOfTable32) {
  int checked = 0;
  for (int row = 0; row < 6; ++row) {
    const double alpha = table_alpha(row);
    for (int i = 1; i <= 6; ++i) {
      const std::size_t col = LegNumber(i).slot().index();
      const double half = kTable32Half[static_cast<std::size_t>(row)][col] / 4.0;
      const double two_thirds = kTable32TwoThirds[static_cast<std::size_t>(row)][col] / 6.0;
      const double psi_half = relative_phase(alpha, 0.5, i);
      const double psi_23 = relative_phase(alpha, 2.0 / 3.0, i);
      EXPECT_LT(phase_distance(psi_half, half), kExact) << "alpha row " << row << " leg " << i;
      EXPECT_LT(phase_distance(psi_23, two_thirds), kExact) << "alpha row " << row << " leg " << i;
      EXPECT_GE(psi_half, 0.0);
      EXPECT_LT(psi_half, 1.0);
      EXPECT_GE(psi_23, 0.0);
      EXPECT_LT(psi_23, 1.0);
      checked += 2;
    }
  }
  EXPECT_EQ(checked, 72);
}

TEST(RelativePhase, ComponentLawsMatchTable32) {
  // Eq. 3.15 and eqs. 3.16–3.17 alone (the β = ½ and β = ⅔ families).
  for (int row = 0; row < 6; ++row) {
    for (int i = 1; i <= 6; ++i) {
      const std::size_t col = LegNumber(i).slot().index();
      EXPECT_DOUBLE_EQ(hexplorer::gait::relative_phase_tripod<double>(i),
                       kTable32Half[static_cast<std::size_t>(row)][col] / 4.0);
      EXPECT_LT(phase_distance(hexplorer::gait::relative_phase_two_thirds(table_alpha(row), i),
                               kTable32TwoThirds[static_cast<std::size_t>(row)][col] / 6.0),
                kExact);
    }
  }
}

TEST(RelativePhase, FloatScalarReproducesTable32) {
  for (int row = 0; row < 6; ++row) {
    const float alpha = static_cast<float>(table_alpha(row));
    for (int i = 1; i <= 6; ++i) {
      const std::size_t col = LegNumber(i).slot().index();
      const float expected =
          static_cast<float>(kTable32TwoThirds[static_cast<std::size_t>(row)][col]) / 6.0f;
      EXPECT_LT(phase_distance(relative_phase(alpha, 2.0f / 3.0f, i), expected), 1e-5f);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Wave-gait geometry.  The heading and "ahead/behind" come from eq. 3.26 (support-foot
// velocity in {L_i}) with ω_y = 0: its x row, v_z sin δ − v_x cos δ, is minus the
// component of the body velocity along leg i's radial direction, so the foremost leg is
// the one whose support foot moves inward fastest; its z row, −v_x sin δ − v_z cos δ,
// tells the side of the heading line a leg is on (the two groups).

struct Eq326 {
  double radial, tangential;  // v_x and v_z rows of eq. 3.26 (ω_y = 0)
};
Eq326 eq_3_26(double v_x, double v_z, double delta) {
  return {v_z * std::sin(delta) - v_x * std::cos(delta),
          -v_x * std::sin(delta) - v_z * std::cos(delta)};
}

struct Groups {
  // legs (1-based) ordered hindmost → foremost
  std::array<int, 3> a{}, b{};
  bool valid = false;
};

// Splits the legs by the heading line and orders each group from hindmost to foremost.
// `delta_of(i)` gives δ_i; legs within `margin` of the heading line make it invalid.
template <typename DeltaOf>
Groups wave_groups(double alpha, DeltaOf delta_of, double margin = 1e-6) {
  const double v_x = std::cos(alpha), v_z = std::sin(alpha);
  std::array<int, 6> left{}, right{};
  std::size_t nl = 0, nr = 0;
  std::array<double, 7> ahead{};
  for (int i = 1; i <= 6; ++i) {
    const Eq326 v = eq_3_26(v_x, v_z, delta_of(i));
    ahead[static_cast<std::size_t>(i)] = -v.radial;
    if (std::abs(v.tangential) < margin) return {};
    if (v.tangential > 0) {
      if (nl < 6) left[nl++] = i;
    } else {
      if (nr < 6) right[nr++] = i;
    }
  }
  if (nl != 3 || nr != 3) return {};
  auto by_ahead = [&](int p, int q) {
    return ahead[static_cast<std::size_t>(p)] < ahead[static_cast<std::size_t>(q)];
  };
  Groups g;
  std::copy_n(left.begin(), 3, g.a.begin());
  std::copy_n(right.begin(), 3, g.b.begin());
  std::sort(g.a.begin(), g.a.end(), by_ahead);
  std::sort(g.b.begin(), g.b.end(), by_ahead);
  g.valid = true;
  return g;
}

double psi_of(const std::array<double, 6>& psi, int leg) {
  return psi[LegNumber(leg).slot().index()];
}

const auto kProjectDelta = [](int i) { return leg_delta<double>(i); };
const auto kMirrorDelta = [](int i) { return -leg_delta<double>(i); };

TEST(RelativePhase, LegNumberingConvention) {
  for (int i = 1; i <= 6; ++i) {
    EXPECT_DOUBLE_EQ(leg_delta<double>(i), -(i - 1) * kPiD / 3.0);
    EXPECT_DOUBLE_EQ(leg_heading_angle<double>(i), -leg_delta<double>(i));
    // R_y(δ) maps x to (cos δ, 0, −sin δ): leg i points at angle θ_i in the α sense.
    const double d = leg_delta<double>(i);
    EXPECT_NEAR(std::atan2(-std::sin(d), std::cos(d)),
                std::remainder(leg_heading_angle<double>(i), 2 * kPiD), 1e-15);
  }
  static_assert(leg_delta<double>(1) == 0.0);
  static_assert(hexplorer::gait::leg_heading_angle<double>(4) > 3.14);
  // At α = π/6 the groups are ⟨5, 6, 1⟩ and ⟨4, 3, 2⟩, hindmost → foremost (thesis §3.1.4).
  const Groups g = wave_groups(kPiD / 6.0, kProjectDelta);
  ASSERT_TRUE(g.valid);
  const std::array<int, 3> g561{5, 6, 1}, g432{4, 3, 2};
  EXPECT_TRUE((g.a == g561 && g.b == g432) || (g.a == g432 && g.b == g561));
}

// Conventional forward wave gait (§3.1.4 conditions 1, 2, 5) at each tabulated crab angle,
// on the thesis's own numbers.
void expect_conventional_wave_gait(const std::array<double, 6>& psi, const Groups& g,
                                   double beta, double tol) {
  for (const auto& grp : {g.a, g.b}) {
    for (std::size_t k = 0; k + 1 < 3; ++k) {
      const double d = mod1(psi_of(psi, grp[k + 1]) - psi_of(psi, grp[k]));
      EXPECT_LT(phase_distance(d, 1.0 - beta), tol)
          << "legs " << grp[k] << "→" << grp[k + 1] << " beta " << beta;
    }
  }
  for (std::size_t k = 0; k < 3; ++k)  // legs of the same rank in the two groups
    EXPECT_LT(phase_distance(psi_of(psi, g.a[k]), psi_of(psi, g.b[k]) + 0.5), tol)
        << "legs " << g.a[k] << ", " << g.b[k];
}

std::array<double, 6> table_row(int row, bool two_thirds) {
  std::array<double, 6> psi{};
  for (std::size_t c = 0; c < 6; ++c)
    psi[c] = two_thirds ? kTable32TwoThirds[static_cast<std::size_t>(row)][c] / 6.0
                        : kTable32Half[static_cast<std::size_t>(row)][c] / 4.0;
  return psi;
}

TEST(RelativePhase, Table32IsAWaveGaitWithTheProjectNumbering) {
  for (int row = 0; row < 6; ++row) {
    const Groups g = wave_groups(table_alpha(row), kProjectDelta);
    ASSERT_TRUE(g.valid);
    expect_conventional_wave_gait(table_row(row, false), g, 0.5, 1e-12);
    expect_conventional_wave_gait(table_row(row, true), g, 2.0 / 3.0, 1e-12);
  }
}

TEST(RelativePhase, Table32IsNotAWaveGaitWithTheMirrorNumbering) {
  // Evidence for δ_i = −(i−1)π/3: with δ_i = +(i−1)π/3 every β = ⅔ row breaks condition 2.
  for (int row = 0; row < 6; ++row) {
    const Groups g = wave_groups(table_alpha(row), kMirrorDelta);
    ASSERT_TRUE(g.valid);
    const std::array<double, 6> psi = table_row(row, true);
    int broken = 0;
    for (const auto& grp : {g.a, g.b})
      for (std::size_t k = 0; k + 1 < 3; ++k)
        if (phase_distance(mod1(psi_of(psi, grp[k + 1]) - psi_of(psi, grp[k])), 1.0 / 3.0) > 1e-9)
          ++broken;
    EXPECT_GT(broken, 0) << "row " << row;
  }
}

TEST(RelativePhase, ConventionalWaveGaitAtTabulatedCrabAnglesForAnyBeta) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> beta_dist(0.5, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double beta = beta_dist(rng);
    for (int row = 0; row < 6; ++row) {
      const double alpha = table_alpha(row);
      const Groups g = wave_groups(alpha, kProjectDelta);
      ASSERT_TRUE(g.valid);
      expect_conventional_wave_gait(relative_phases(alpha, beta), g, beta, 1e-12);
    }
  }
}

TEST(RelativePhase, ForwardWaveGaitForRandomCrabAngleAndDutyFactor) {
  // §3.1.4 conditions 1–2 as eqs. 3.15–3.18 give them at any α, β ∈ [½, 1):
  //  (1) touch-downs in each group propagate hindmost → mid → foremost within one cycle;
  //  (2) adjacent legs of a group differ by d = ψ_front − ψ_back (mod 1) with
  //      1 − β ≤ d ≤ β (the front leg lifts off no earlier than the back one touches
  //      down, and no two adjacent legs of a group are in transfer at once), with
  //      d = 1 − β exactly for at least one adjacent pair of each group.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> alpha_dist(0.0, 2.0 * kPiD);
  std::uniform_real_distribution<double> beta_dist(0.5, 1.0);
  constexpr double tol = 1e-12;
  int tested = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double alpha = alpha_dist(rng), beta = beta_dist(rng);
    const Groups g = wave_groups(alpha, kProjectDelta);
    if (!g.valid) continue;  // a leg on the heading line (measure zero)
    const std::array<double, 6> psi = relative_phases(alpha, beta);
    for (const auto& grp : {g.a, g.b}) {
      const double d1 = mod1(psi_of(psi, grp[1]) - psi_of(psi, grp[0]));
      const double d2 = mod1(psi_of(psi, grp[2]) - psi_of(psi, grp[1]));
      EXPECT_GE(d1, 1.0 - beta - tol) << alpha << " " << beta;
      EXPECT_LE(d1, beta + tol) << alpha << " " << beta;
      EXPECT_GE(d2, 1.0 - beta - tol) << alpha << " " << beta;
      EXPECT_LE(d2, beta + tol) << alpha << " " << beta;
      EXPECT_LE(d1 + d2, 1.0 + tol) << alpha << " " << beta;  // fore after mid after hind
      EXPECT_LT(std::min(std::abs(d1 - (1.0 - beta)), std::abs(d2 - (1.0 - beta))), 1e-9)
          << alpha << " " << beta;
    }
    ++tested;
  }
  EXPECT_GT(tested, 19000);
}

TEST(RelativePhase, InterpolatedCrabAnglesRelaxConditionTwo) {
  // Documented limitation: between tabulated crab angles the pair that changes group
  // does not keep d = 1 − β (α = π/4, β = ⅔: ψ_6 − ψ_5 = 3/8, not 1/3).
  const std::array<double, 6> psi = relative_phases(kPiD / 4.0, 2.0 / 3.0);
  EXPECT_NEAR(mod1(psi_of(psi, 6) - psi_of(psi, 5)), 3.0 / 8.0, 1e-12);
  EXPECT_NEAR(mod1(psi_of(psi, 1) - psi_of(psi, 6)), 1.0 / 3.0, 1e-12);
}

TEST(RelativePhase, TripodAtHalfDutyFactorForAnyCrabAngle) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> alpha_dist(-10.0, 10.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const double alpha = alpha_dist(rng);
    for (int i = 1; i <= 6; ++i)
      EXPECT_LT(phase_distance(relative_phase(alpha, 0.5, i), i % 2 == 1 ? 0.25 : 0.75), 1e-12);
  }
}

TEST(RelativePhase, ContinuousInCrabAngleAndDutyFactor) {
  // |∂ψ/∂α| ≤ 3/(2π) and |∂ψ/∂β| ≤ 1.5 on β ∈ [½, 1) (eq. 3.18); a jump would show as a
  // circular distance far above the step.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> alpha_dist(0.0, 2.0 * kPiD);
  std::uniform_real_distribution<double> beta_dist(0.5, 1.0 - 1e-3);
  constexpr double h = 1e-4;
  for (int trial = 0; trial < 20000; ++trial) {
    const double alpha = alpha_dist(rng), beta = beta_dist(rng);
    for (int i = 1; i <= 6; ++i) {
      const double psi = relative_phase(alpha, beta, i);
      EXPECT_LE(phase_distance(relative_phase(alpha + h, beta, i), psi), 0.5 * h + 1e-12);
      EXPECT_LE(phase_distance(relative_phase(alpha, beta + h, i), psi), 1.5 * h + 1e-12);
    }
  }
  // A dense sweep across the 2π wrap and all piece boundaries.
  for (int i = 1; i <= 6; ++i) {
    double prev = relative_phase(-0.01, 0.8, i);
    for (double alpha = -0.01; alpha < 2.0 * kPiD + 0.01; alpha += 1e-4) {
      const double psi = relative_phase(alpha, 0.8, i);
      EXPECT_LE(phase_distance(psi, prev), 0.5 * 1e-4 + 1e-12) << "leg " << i << " α " << alpha;
      prev = psi;
    }
  }
}

TEST(RelativePhase, PeriodicInCrabAngle) {
  for (int i = 1; i <= 6; ++i)
    for (double alpha = 0.0; alpha < 2 * kPiD; alpha += 0.1)
      EXPECT_LT(phase_distance(relative_phase(alpha + 2 * kPiD, 0.7, i),
                               relative_phase(alpha, 0.7, i)),
                1e-12);
}

TEST(RelativePhase, ArrayFormMatchesPerLeg) {
  const std::array<double, 6> psi = relative_phases(1.234, 0.77);
  for (LegNumber n : kLegNumbers) EXPECT_EQ(psi[n.slot().index()], relative_phase(1.234, 0.77, n.value()));
}

}  // namespace
