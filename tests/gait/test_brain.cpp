// The brain's step and collect (brain.hpp): the heading limiter, α from standstill, the
// β rise limit and the speed governor, on a model built by hand (no robot description).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "hexplorer/gait/brain.hpp"

namespace {

using hexplorer::gait::BodyInputs;
using hexplorer::gait::BrainModel;
using hexplorer::gait::BrainState;
constexpr double kPi = 3.14159265358979323846;

BrainModel model() {
  // 10 Hz, U_max 5 cm/s, r_max 0.31 m, the thesis's 0.6 Hz filter.
  return hexplorer::gait::make_brain_model(0.1, 0.05, 0.31, 0.6);
}

double heading_of(const BodyInputs& I) { return std::atan2(I.vz, I.vx); }

double angle_between(double a, double b) {
  double d = std::fmod(a - b, 2 * kPi);
  if (d > kPi) d -= 2 * kPi;
  if (d < -kPi) d += 2 * kPi;
  return std::abs(d);
}

const std::array<bool, 6> kAll{true, true, true, true, true, true};

/// A collect in which every leg reports no advance.
void idle_collect(const BrainModel& m, BrainState& st) {
  std::array<double, 6> est{};
  est.fill(st.phi);
  hexplorer::gait::brain_collect(m, st, est, kAll);
}

TEST(Brain, StartingFromRestTakesTheHeadingAsItComes) {
  // From standstill toward −135°: α and the commanded heading are the command's at once
  // (a held α of 0 is no heading to turn from).
  const BrainModel m = model();
  BrainState st;
  hexplorer::gait::brain_reset(m, st);
  const BodyInputs raw{-0.01, -0.01, 0.0, 0.0};
  for (int k = 0; k < 5; ++k) {
    const auto b = hexplorer::gait::brain_step(m, st, raw);
    if (std::hypot(b.I.vx, b.I.vz) > m.speed_deadband) {
      EXPECT_LT(angle_between(heading_of(b.I), -3 * kPi / 4), 1e-9) << "tick " << k;
      EXPECT_LT(angle_between(b.alpha, -3 * kPi / 4), 1e-9) << "tick " << k;
    }
    idle_collect(m, st);
  }
}

TEST(Brain, HeadingTurnsNoFasterThanTheAlphaLimit) {
  // A 120° step at 2 cm/s: each tick the commanded translation turns by at most
  // max_alpha_rate·Δt, keeps the filtered speed, and α equals its heading.
  const BrainModel m = model();
  BrainState st;
  hexplorer::gait::brain_reset(m, st, BodyInputs{0.02 * std::cos(kPi / 6), 0.02 * std::sin(kPi / 6), 0, 0});
  const BodyInputs raw{0.02 * std::cos(5 * kPi / 6), 0.02 * std::sin(5 * kPi / 6), 0, 0};
  double last = kPi / 6;
  double worst_turn = 0.0;
  for (int k = 0; k < 80; ++k) {
    const auto b = hexplorer::gait::brain_step(m, st, raw);
    const double h = heading_of(b.I);
    if (k > 0) worst_turn = std::max(worst_turn, angle_between(h, last));
    EXPECT_NEAR(std::hypot(b.I.vx, b.I.vz), std::hypot(st.filtered.vx, st.filtered.vz), 1e-12);
    EXPECT_LT(angle_between(b.alpha, h), 1e-9);
    last = h;
    idle_collect(m, st);
  }
  EXPECT_LE(worst_turn, m.max_alpha_rate * m.dt + 1e-12);
  EXPECT_GT(worst_turn, 0.5 * m.max_alpha_rate * m.dt) << "the step did not turn the heading";
  EXPECT_LT(angle_between(last, 5 * kPi / 6), 1e-6) << "8 s after the step the heading is the new one";
}

/// A collect in which φ advances by `dphi` (the legs walking).
void walking_collect(const BrainModel& m, BrainState& st, double dphi) {
  std::array<double, 6> est{};
  est.fill(st.phi + dphi);
  hexplorer::gait::brain_collect(m, st, est, kAll);
}

/// The brain after 10 s of walking at 2.6 cm/s toward −90° (β ≈ 0.66, φ advancing).
BrainState walking_south(const BrainModel& m) {
  BrainState st;
  const BodyInputs walk{0.0, -0.026, 0.0, 0.0};
  hexplorer::gait::brain_reset(m, st, walk);
  for (int k = 0; k < 100; ++k) {
    hexplorer::gait::brain_step(m, st, walk);
    walking_collect(m, st, 0.013);
  }
  return st;
}

TEST(Brain, AStopWithLegsMidCycleKeepsTheirSequenceThroughTheFiltersOvershoot) {
  // Walking at 2.6 cm/s toward −90° (β ≈ 0.66, φ advancing), then a stop: the filter's
  // ≈ 4 % overshoot carries the command through zero and backwards, which from rest would
  // give α the opposite heading at once.  With legs mid-transfer α turns no faster than
  // its limit, every tick of the stop, and a leg is in transfer throughout.
  const BrainModel m = model();
  BrainState st = walking_south(m);
  ASSERT_LT(angle_between(st.alpha, -kPi / 2), 1e-9);
  ASSERT_LT(st.beta, 0.7);
  double last = st.alpha, worst = 0.0, least_speed = 1.0, reverse = 0.0;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(hexplorer::gait::leg_in_transfer(st.phi, st.alpha, st.beta)) << "tick " << k;
    const auto b = hexplorer::gait::brain_step(m, st, BodyInputs{});
    worst = std::max(worst, angle_between(b.alpha, last));
    last = b.alpha;
    least_speed = std::min(least_speed, std::hypot(b.I.vx, b.I.vz));
    reverse = std::max(reverse, st.filtered.vz);  // the filter's overshoot past the stop
    walking_collect(m, st, 0.0005);
  }
  EXPECT_GT(reverse, m.speed_deadband) << "the filter's overshoot does not pass the deadband: no case";
  EXPECT_LE(worst, m.max_alpha_rate * m.dt + 1e-12);
}

TEST(Brain, AfterAStopLongEnoughForEveryLegToStandAHeadingIsTakenAsItComes) {
  // The same stop held until β reaches 1 (every leg in support): a new heading at +90° is
  // α's at once, as from the reset.
  const BrainModel m = model();
  BrainState st = walking_south(m);
  int ticks = 0;
  while (st.beta < 1.0 && ticks < 1000) {
    hexplorer::gait::brain_step(m, st, BodyInputs{});
    idle_collect(m, st);
    ++ticks;
  }
  ASSERT_EQ(st.beta, 1.0) << "β did not reach 1 in " << ticks << " ticks";
  EXPECT_FALSE(hexplorer::gait::leg_in_transfer(st.phi, st.alpha, st.beta));
  for (int k = 0; k < 100; ++k) {  // the filter's residue dies out
    hexplorer::gait::brain_step(m, st, BodyInputs{});
    idle_collect(m, st);
  }
  const BodyInputs raw{0.0, 0.01, 0.0, 0.0};
  for (int k = 0; k < 5; ++k) {
    const auto b = hexplorer::gait::brain_step(m, st, raw);
    if (std::hypot(b.I.vx, b.I.vz) > m.speed_deadband) {
      EXPECT_LT(angle_between(b.alpha, kPi / 2), 1e-9) << "tick " << k;
      EXPECT_LT(angle_between(heading_of(b.I), kPi / 2), 1e-9) << "tick " << k;
    }
    idle_collect(m, st);
  }
}

TEST(Brain, PureRotationHoldsAlphaThroughTheFiltersResidue) {
  // After a translation stops and a yaw rate starts, the filter's decaying residue in v_x,
  // v_z is inside the dead band: α does not follow its sign.
  const BrainModel m = model();
  BrainState st;
  hexplorer::gait::brain_reset(m, st, BodyInputs{-0.017, 0.01, 0, 0});
  const double alpha0 = hexplorer::gait::brain_step(m, st, BodyInputs{-0.017, 0.01, 0, 0}).alpha;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const auto b = hexplorer::gait::brain_step(m, st, BodyInputs{0, 0, 0.15, 0});
    if (k > 40) worst = std::max(worst, angle_between(b.alpha, alpha0));
    idle_collect(m, st);
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(Brain, DutyFactorRisesAtMostAtItsLimit) {
  const BrainModel m = model();
  BrainState st;
  hexplorer::gait::brain_reset(m, st, BodyInputs{0.03, 0, 0, 0});
  double beta = hexplorer::gait::brain_step(m, st, BodyInputs{0.03, 0, 0, 0}).beta;
  for (int k = 0; k < 100; ++k) {
    const double b = hexplorer::gait::brain_step(m, st, BodyInputs{0.0, 0, 0, 0}).beta;
    EXPECT_LE(b - beta, m.max_beta_rise * m.dt + 1e-12);
    beta = b;
  }
}

TEST(Brain, GovernorCapsTheAdvanceAndSlowsTheBody) {
  const BrainModel m = model();
  BrainState st;
  const BodyInputs raw{0.02, 0, 0, 0};
  hexplorer::gait::brain_reset(m, st, raw);
  auto b = hexplorer::gait::brain_step(m, st, raw);
  const double cap = m.max_transfer_step * (1.0 - b.beta);
  // One leg asks for four times the cap.
  std::array<double, 6> est{};
  est.fill(b.phi + 0.5 * cap);
  est[2] = b.phi + 4.0 * cap;
  const double phi = hexplorer::gait::brain_collect(m, st, est, kAll);
  EXPECT_NEAR(phi - b.phi, cap, 1e-12) << "the advance is capped";
  EXPECT_NEAR(st.governor_scale, 0.25, 1e-12) << "the body slows by cap / asked";
  b = hexplorer::gait::brain_step(m, st, raw);
  EXPECT_NEAR(b.I.vx, 0.25 * st.filtered.vx, 1e-12) << "the next broadcast carries the slowed command";
  // Requests within the cap: φ takes the maximum and the speed recovers at its rate.
  int ticks = 0;
  while (st.governor_scale < 1.0 && ticks < 100) {
    est.fill(b.phi + 0.5 * cap);
    const double before = st.governor_scale;
    EXPECT_NEAR(hexplorer::gait::brain_collect(m, st, est, kAll), b.phi + 0.5 * cap, 1e-12);
    EXPECT_NEAR(st.governor_scale, std::min(1.0, before + m.governor_recovery * m.dt), 1e-12);
    b = hexplorer::gait::brain_step(m, st, raw);
    ++ticks;
  }
  EXPECT_GE(ticks, 15) << "0.25 → 1 at 0.5/s in 0.1 s ticks";
  EXPECT_LE(ticks, 16) << "0.25 → 1 at 0.5/s in 0.1 s ticks (one more for rounding)";
}

TEST(Brain, GovernorNeverBelowItsFloorNorBelowTheMinimumCap) {
  const BrainModel m = model();
  BrainState st;
  hexplorer::gait::brain_reset(m, st);  // standstill: β = 1, the cap is min_phase_cap
  const auto b = hexplorer::gait::brain_step(m, st, BodyInputs{});
  std::array<double, 6> est{};
  est.fill(b.phi + 0.5 * m.min_phase_cap);  // transfer legs' ε-steps: no race
  hexplorer::gait::brain_collect(m, st, est, kAll);
  EXPECT_EQ(st.governor_scale, 1.0);
  est[0] = b.phi + 1000.0 * m.min_phase_cap;
  hexplorer::gait::brain_collect(m, st, est, kAll);
  EXPECT_EQ(st.governor_scale, m.governor_floor);
}

}  // namespace
