// The lift hold, rule by rule: the brain's permit (brain_lift_permit.hpp) — a leg due to
// lift is refused while the feet down without it (and without the others about to lift)
// leave S_M at or below the threshold, and granted once the late foot is down; legs lifting
// together are judged together — and the leg node's hold (leg_lift_hold.hpp): a lift-off
// without the permit holds, the permit releases it and restarts the transfer from the
// foot, the time and phase bounds release it and count it as run out, a late touch-down
// asks φ to wait too, and the brain's round holds φ at a holding leg's estimate.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "hexplorer/control/brain_lift_permit.hpp"
#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/control/leg_lift_hold.hpp"
#include "lift_off_fixture.hpp"

namespace hexplorer::control {
namespace {

using namespace detail_node;

// ------------------------------------------------------------------ the brain's permit

/// Six legs on a regular hexagon, δ_i = −(i − 1) π/3: foot i at the angle δ_i on the circle
/// of radius ρ + r = r_max, reported down where `down`, at leg phase `phi_L`.
std::array<LegStateMsg, 6> hexagon(const std::array<bool, 6>& down, const std::array<double, 6>& phi_L) {
  std::array<LegStateMsg, 6> s{};
  for (std::size_t k = 0; k < 6; ++k) {
    s[k].x = 0.15;
    s[k].y = -0.245;
    s[k].z = 0.0;
    s[k].support = down[k];
    s[k].phi_L = phi_L[k];
    s[k].mode = LegMode::kWalking;
  }
  return s;
}

BrainLegFrames frames() {
  BrainLegFrames f;
  for (std::size_t k = 0; k < 6; ++k) f.delta[k] = -static_cast<double>(k) * std::numbers::pi / 3.0;
  f.rho = 0.15;
  f.normalizing_length = 0.30;
  return f;
}

constexpr std::uint8_t bit(int leg) { return static_cast<std::uint8_t>(1u << (leg - 1)); }

TEST(LiftPermit, ALateFootHoldsTheLiftThatNeedsIt) {
  // β = 0.7: leg 1 just past its lift-off, leg 3 in mid-transfer, leg 4's support has begun
  // but its foot is still coming down (late touch-down).  Without legs 1, 3, 4 the feet
  // {2, 5, 6} have the body axis on the chord 2–5: S_M = 0, not above a threshold of 0.01.
  const double beta = 0.7, w = lift_window(beta, 0.2, 0.01);
  const std::array<double, 6> phi{0.705, 0.55, 0.9, 0.02, 0.25, 0.4};
  const std::uint8_t late = lift_permit_mask(frames(), hexagon({true, true, false, false, true, true}, phi), beta, w, 0.01);
  EXPECT_EQ(late & bit(1), 0) << "leg 1 lifts off a polygon without leg 4";
  EXPECT_NE(late & bit(3), 0) << "a foot in the air takes nothing from the polygon";
  EXPECT_NE(late & bit(4), 0);
  // Leg 4 down: {2, 4, 5, 6} has the axis 0.15 m inside its nearest chords: S_M = 0.5.
  const std::uint8_t landed = lift_permit_mask(frames(), hexagon({true, true, false, true, true, true}, phi), beta, w, 0.01);
  EXPECT_NE(landed & bit(1), 0);
  // A support leg not about to lift is judged alone: leg 2 would leave {4, 5, 6}, three
  // neighbours with the axis outside.
  EXPECT_EQ(landed & bit(2), 0);
  // ... and leg 1 not above a threshold of 0.6.
  EXPECT_EQ(lift_permit_mask(frames(), hexagon({true, true, false, true, true, true}, phi), beta, w, 0.6) & bit(1), 0);
}

TEST(LiftPermit, LegsAboutToLiftAreJudgedTogether) {
  // A tripod, β = 0.5: legs 1, 3, 5 a little before their lift-off (inside the window of
  // one round's advance), legs 2, 4, 6 landing, 4 late.  Each lift alone would leave four
  // or five feet; together they leave {2, 6}, no polygon: all three wait.
  const double beta = 0.5, w = lift_window(beta, 0.2, 0.01);
  ASSERT_NEAR(w, 0.1, 1e-12);
  const std::array<double, 6> phi{0.47, 0.01, 0.47, 0.01, 0.47, 0.01};
  const std::uint8_t late = lift_permit_mask(frames(), hexagon({true, true, true, false, true, true}, phi), beta, w, 0.0);
  for (int leg : {1, 3, 5}) EXPECT_EQ(late & bit(leg), 0) << "leg " << leg;
  // Leg 4 down: the triangle {2, 4, 6}, S_M = 0.5: all three may go.
  const std::uint8_t landed = lift_permit_mask(frames(), hexagon({true, true, true, true, true, true}, phi), beta, w, 0.0);
  for (int leg : {1, 3, 5}) EXPECT_NE(landed & bit(leg), 0) << "leg " << leg;
  // Outside the window (a whole round's advance before β) a leg stays in the polygon.
  EXPECT_FALSE(about_to_lift(0.35, beta, w));
  EXPECT_TRUE(about_to_lift(0.41, beta, w));
  // A foot down in the second half of its transfer is landing, not lifting.
  EXPECT_TRUE(about_to_lift(0.74, beta, w));
  EXPECT_FALSE(about_to_lift(0.76, beta, w));
}

TEST(LiftPermit, TheWindowIsOneRoundsLargestAdvance) {
  EXPECT_NEAR(lift_window(0.7, 0.2, 0.01), 0.06, 1e-12);  // the governor's cap f (1 − β)
  EXPECT_NEAR(lift_window(0.99, 0.2, 0.01), 0.01, 1e-12);  // at least min_phase_cap
  EXPECT_NEAR(lift_window(0.7, 0.0, 0.01), 0.01, 1e-12);  // no governor: min_phase_cap
}

// ------------------------------------------------------------------ the leg's hold

/// A leg node on the ground, holds enabled (0.3 s, φ_T 0.3), whose gait step has just made
/// it a transfer leg at φ = 0.72, β = 0.7 (φ_T = 1/15), φ frozen (rate 0).
struct HeldLeg {
  LegNodeModel m;
  LegNodeState st;
  HeldLeg() {
    test::just_lifted_off(m, st);
    m.config.lift_hold_time = 0.3;
    m.config.lift_hold_phase = 0.3;
    st.lift_permitted = false;
  }
};

TEST(LiftHold, ALiftWithoutThePermitHoldsUntilThePermitComes) {
  HeldLeg h;
  lift_hold_at_broadcast(h.m, h.st, /*was_support=*/true);
  ASSERT_TRUE(h.st.lift_hold);
  for (int k = 0; k < 12; ++k) EXPECT_TRUE(lift_hold_step(h.m, h.st, 0.01 * k, 0.01, true)) << "tick " << k;
  EXPECT_NEAR(h.st.lift_hold_elapsed, 0.12, 1e-12);
  // The foot moved on in support meanwhile; the permit comes: the transfer starts from it.
  h.st.kin.p_LegFoot = Vec3<double>(0.105, -0.245, 0.018);
  h.st.lift_permitted = true;
  EXPECT_FALSE(lift_hold_step(h.m, h.st, 0.02, 0.01, true));
  EXPECT_FALSE(h.st.lift_hold);
  EXPECT_EQ(h.st.gait.p_liftoff, h.st.kin.p_LegFoot);
  EXPECT_NEAR(h.st.gait.phi_T_start, 0.02 / 0.3, 1e-12);
  // Tallied once the foot has left the ground.
  EXPECT_EQ(h.st.lift_holds.count, 0u);
  EXPECT_FALSE(lift_hold_step(h.m, h.st, 0.03, 0.01, false));
  EXPECT_FALSE(h.st.lift_armed);
  EXPECT_EQ(h.st.lift_holds.count, 1u);
  EXPECT_EQ(h.st.lift_holds.expired, 0u);
  EXPECT_NEAR(h.st.lift_holds.total, 0.12, 1e-12);
  EXPECT_EQ(h.st.lift_holds.bins[4], 1u);  // in (0.1, 0.2] s
}

TEST(LiftHold, APermittedLiftStillOnTheGroundHoldsAgainWhenThePermitGoes) {
  HeldLeg h;
  h.st.lift_permitted = true;
  lift_hold_at_broadcast(h.m, h.st, true);
  EXPECT_FALSE(h.st.lift_hold);
  EXPECT_FALSE(lift_hold_step(h.m, h.st, 0.0, 0.01, true));  // lifting, the switch still closed
  h.st.lift_permitted = false;                                // a foot it needs went light
  EXPECT_TRUE(lift_hold_step(h.m, h.st, 0.01, 0.01, true));
  h.st.lift_permitted = true;
  EXPECT_FALSE(lift_hold_step(h.m, h.st, 0.02, 0.01, true));
  EXPECT_FALSE(lift_hold_step(h.m, h.st, 0.03, 0.01, false));  // off the ground
  h.st.lift_permitted = false;                                 // too late to matter: no hold
  EXPECT_FALSE(lift_hold_step(h.m, h.st, 0.04, 0.01, true));
  EXPECT_EQ(h.st.lift_holds.count, 1u);
  EXPECT_NEAR(h.st.lift_holds.total, 0.01, 1e-12);
}

TEST(LiftHold, TheTimeBoundReleasesItAsRunOut) {
  HeldLeg h;
  lift_hold_at_broadcast(h.m, h.st, true);
  int held = 0;
  while (lift_hold_step(h.m, h.st, 0.0, 0.01, true) && held < 1000) ++held;
  EXPECT_EQ(held, 30);  // lift_hold_time 0.3 s at 10 ms
  EXPECT_FALSE(h.st.lift_hold);
  // Run out, it lifts and does not hold again although the permit is still clear.
  EXPECT_FALSE(lift_hold_step(h.m, h.st, 0.0, 0.01, true));
  lift_hold_step(h.m, h.st, 0.0, 0.01, false);
  EXPECT_EQ(h.st.lift_holds.expired, 1u);
  EXPECT_NEAR(h.st.lift_holds.longest, 0.3, 1e-9);
}

TEST(LiftHold, ThePhaseBoundReleasesItAsRunOut) {
  // φ running at 0.3 cycles/s: φ_T = (0.02 + 0.3 t)/0.3 passes 0.3 at t = 0.233 s.
  HeldLeg h;
  h.st.gait.phi_rate = 0.3;
  lift_hold_at_broadcast(h.m, h.st, true);
  int held = 0;
  while (lift_hold_step(h.m, h.st, 0.01 * held, 0.01, true) && held < 1000) ++held;
  EXPECT_EQ(held, 24);
  EXPECT_LE(h.st.gait.phi_T_start, h.m.config.lift_hold_phase + 0.3 * 0.01 / 0.3 + 1e-12);
  lift_hold_step(h.m, h.st, 0.25, 0.01, false);
  EXPECT_EQ(h.st.lift_holds.expired, 1u);
}

TEST(LiftHold, NoHoldWithThePermitOnAStandWithoutABoundOrMidTransfer) {
  HeldLeg permitted;
  permitted.st.lift_permitted = true;
  lift_hold_at_broadcast(permitted.m, permitted.st, true);
  EXPECT_FALSE(permitted.st.lift_hold);
  HeldLeg stand;
  stand.m.config.expect_ground_contact = false;
  lift_hold_at_broadcast(stand.m, stand.st, true);
  EXPECT_FALSE(stand.st.lift_armed);
  HeldLeg unbounded;
  unbounded.m.config.lift_hold_time = 0.0;
  lift_hold_at_broadcast(unbounded.m, unbounded.st, true);
  EXPECT_FALSE(unbounded.st.lift_armed);
  HeldLeg transfer;  // already a transfer leg before this broadcast: no lift-off now
  lift_hold_at_broadcast(transfer.m, transfer.st, false);
  EXPECT_FALSE(transfer.st.lift_armed);
  EXPECT_FALSE(lift_hold_step(transfer.m, transfer.st, 0.0, 0.01, true));
  HeldLeg reversed;
  reversed.st.gait.direction = -1;
  lift_hold_at_broadcast(reversed.m, reversed.st, true);
  EXPECT_FALSE(reversed.st.lift_armed);
}

TEST(LiftHold, ABroadcastBackInSupportEndsTheHoldWithoutALift) {
  HeldLeg h;
  lift_hold_at_broadcast(h.m, h.st, true);
  ASSERT_TRUE(lift_hold_step(h.m, h.st, 0.0, 0.01, true));
  const Vec3<double> liftoff = h.st.gait.p_liftoff;
  h.st.gait.phase = gait::calc_leg_phase_state(0.69, 0.0, 0.7);  // β rose past φ_L
  lift_hold_at_broadcast(h.m, h.st, false);
  EXPECT_FALSE(h.st.lift_hold);
  EXPECT_FALSE(h.st.lift_armed);
  EXPECT_EQ(h.st.lift_holds.count, 1u);
  EXPECT_EQ(h.st.lift_holds.expired, 0u);
  EXPECT_EQ(h.st.gait.p_liftoff, liftoff);
}

TEST(LiftHold, ALateTouchDownAsksPhiToWaitUntilItsFootIsDown) {
  LegNodeModel m;
  m.config.expect_ground_contact = true;
  m.config.lift_hold_time = 0.3;
  LegNodeState st;
  st.mode = LegMode::kWalking;
  st.gait.phase = gait::calc_leg_phase_state(0.02, 0.0, 0.7);  // support has begun
  st.transfer_target_valid = true;                            // ... after a transfer
  st.kin.p_LegFoot = Vec3<double>(0.11, m.gait.y_support + 0.01, 0.02);  // 10 mm up
  EXPECT_TRUE(landing_late(m, st, false));
  EXPECT_FALSE(landing_late(m, st, true));  // its switch closed: down
  st.kin.p_LegFoot(1) = m.gait.y_support + 0.5 * m.gait.early_touchdown_height;
  EXPECT_FALSE(landing_late(m, st, false));  // at the support height: down (searching, if light)
  st.kin.p_LegFoot(1) = m.gait.y_support + 0.01;
  st.velocity_controlled = true;  // already a support foot: the ground search's, not late
  EXPECT_FALSE(landing_late(m, st, false));
  st.velocity_controlled = false;
  st.gait.phase = gait::calc_leg_phase_state(0.96, 0.0, 0.7);  // φ_T 0.87: on its trajectory
  EXPECT_FALSE(landing_late(m, st, false));
  st.gait.phase = gait::calc_leg_phase_state(0.98, 0.0, 0.7);  // φ_T 0.93: its trajectory ended
  EXPECT_TRUE(landing_late(m, st, false));
  st.gait.arrived = true;  // ... on the foothold: planted, it moves with the ground
  EXPECT_FALSE(landing_late(m, st, false));
  st.gait.arrived = false;
  st.gait.phase = gait::calc_leg_phase_state(0.02, 0.0, 0.7);
  m.config.expect_ground_contact = false;  // on a stand
  EXPECT_FALSE(landing_late(m, st, false));
  m.config.expect_ground_contact = true;
  m.config.lift_hold_time = 0.0;  // the hold off (the default)
  EXPECT_FALSE(landing_late(m, st, false));
}

// ------------------------------------------------------------------ the brain's round

TEST(LiftHold, TheRoundHoldsPhiAtAHoldingLegsEstimate) {
  BrainNodeState st;
  st.gait.phi = 1.40;  // what brain_collect made of the estimates: the max
  st.got.fill(true);
  st.estimate = {1.40, 1.38, 1.36, 1.35, 1.37, 1.39};
  detail_brain::hold_phase(st);
  EXPECT_EQ(st.gait.phi, 1.40);  // nobody holding: the max stands
  st.holding[3] = true;  // leg 4 holds: its estimate is the φ it was given
  detail_brain::hold_phase(st);
  EXPECT_EQ(st.gait.phi, 1.35);
  BrainNodeState lost = st;  // a holding flag without its estimate this round counts for nothing
  lost.gait.phi = 1.40;
  lost.got[3] = false;
  detail_brain::hold_phase(lost);
  EXPECT_EQ(lost.gait.phi, 1.40);
}

}  // namespace
}  // namespace hexplorer::control
