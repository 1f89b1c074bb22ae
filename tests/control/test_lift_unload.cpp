// The lift-off unload (leg_lift_unload.hpp), rule by rule: a lift-off on schedule with its
// switch closed unloads — a support tick rising at the unload rate — until the switch opens,
// then the transfer starts from the foot at the phase φ has reached; the time and phase
// bounds end it the same way; no unload on a stand, switched off, with the switch already
// open, mid-transfer, reversed, while the lift hold holds, or below the ground-carry β (that of
// the command's translation: a turn keeps it); a
// broadcast back in support ends it without a lift; none on five legs; its settings are
// refused out of range, naming the field.  And in the leg node: an unloading leg is under velocity control, its
// foot commanded up at the rate and along eq. 3.26; the late touch-down's target moves with
// the ground only at the ground-carry β (the position loops track a moving target:
// test_position_pi.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "hexplorer/control/leg_lift_unload.hpp"
#include "hexplorer/control/leg_walking.hpp"
#include "lift_off_fixture.hpp"
#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using namespace detail_node;

/// A leg node on the ground (unload at 50 mm/s, 0.3 s, φ_T 0.3, β ≥ 0.65) whose gait step
/// has just made it a transfer leg at φ = 0.72, β = 0.7 (φ_T = 1/15), φ frozen (rate 0).
struct LiftingLeg {
  LegNodeModel m;
  LegNodeState st;
  LiftingLeg() {
    test::just_lifted_off(m, st);
    m.config.lift_unload_rate = 0.05;
    m.config.lift_unload_time = 0.3;
    m.config.lift_unload_phase = 0.3;
    m.config.ground_carry_min_beta = 0.65;
  }
};

TEST(LiftUnload, ALiftOffOnTheGroundRisesUntilItsSwitchOpensThenTransfersFromTheFoot) {
  LiftingLeg h;
  h.st.search_depth = 0.004;  // the stance had searched for the ground
  lift_unload_at_broadcast(h.m, h.st, /*was_support=*/true, /*contact=*/true);
  ASSERT_TRUE(h.st.unloading);
  for (int k = 0; k < 15; ++k) {
    ASSERT_TRUE(lift_unload_step(h.m, h.st, 0.01 * k, 0.01, true)) << "tick " << k;
    EXPECT_EQ(h.st.motion.v_LegFoot, Vec3<double>(0.0, 0.05, 0.0));
    EXPECT_TRUE(h.st.motion.support);  // a support tick (the five-leg pause counts it down)
    EXPECT_EQ(h.st.search_depth, 0.0);
  }
  EXPECT_NEAR(h.st.unload_elapsed, 0.15, 1e-12);
  // The foot moved with the ground and rose meanwhile; its switch opens.
  h.st.kin.p_LegFoot = Vec3<double>(0.103, -0.236, 0.018);
  EXPECT_FALSE(lift_unload_step(h.m, h.st, 0.15, 0.01, false));
  EXPECT_FALSE(h.st.unloading);
  EXPECT_EQ(h.st.gait.p_liftoff, h.st.kin.p_LegFoot);
  EXPECT_NEAR(h.st.gait.phi_T_start, 0.02 / 0.3, 1e-12);  // φ frozen: the phase it lifted at
  EXPECT_FALSE(lift_unload_step(h.m, h.st, 0.16, 0.01, true));  // over: a later closure is not
}

TEST(LiftUnload, TheTimeBoundEndsIt) {
  LiftingLeg h;
  lift_unload_at_broadcast(h.m, h.st, true, true);
  int ticks = 0;
  while (lift_unload_step(h.m, h.st, 0.0, 0.01, true) && ticks < 1000) ++ticks;
  EXPECT_EQ(ticks, 30);  // lift_unload_time 0.3 s at 10 ms
  EXPECT_FALSE(h.st.unloading);
  EXPECT_EQ(h.st.gait.p_liftoff, h.st.kin.p_LegFoot);
}

TEST(LiftUnload, ThePhaseBoundEndsIt) {
  // φ running at 0.3 cycles/s: φ_T = (0.02 + 0.3 t)/0.3 passes 0.3 at t = 0.233 s.
  LiftingLeg h;
  h.st.gait.phi_rate = 0.3;
  lift_unload_at_broadcast(h.m, h.st, true, true);
  int ticks = 0;
  while (lift_unload_step(h.m, h.st, 0.01 * ticks, 0.01, true) && ticks < 1000) ++ticks;
  EXPECT_EQ(ticks, 24);
  EXPECT_LE(h.st.gait.phi_T_start, h.m.config.lift_unload_phase + 0.3 * 0.01 / 0.3 + 1e-12);
}

TEST(LiftUnload, NoUnloadOffTheGroundSwitchedOffMidTransferReversedHeldOrNearTheGaitsLimit) {
  const auto starts = [](LiftingLeg h, bool was_support, bool contact) {
    lift_unload_at_broadcast(h.m, h.st, was_support, contact);
    return h.st.unloading;
  };
  ASSERT_TRUE(starts(LiftingLeg{}, true, true));
  LiftingLeg stand;
  stand.m.config.expect_ground_contact = false;
  EXPECT_FALSE(starts(stand, true, true));
  LiftingLeg off;
  off.m.config.lift_unload_rate = 0.0;
  EXPECT_FALSE(starts(off, true, true));
  LiftingLeg unbounded;
  unbounded.m.config.lift_unload_time = 0.0;
  EXPECT_FALSE(starts(unbounded, true, true));
  EXPECT_FALSE(starts(LiftingLeg{}, true, false));  // the switch already open: nothing to unload
  EXPECT_FALSE(starts(LiftingLeg{}, false, true));  // a transfer leg before this broadcast
  LiftingLeg reversed;
  reversed.st.gait.direction = -1;
  EXPECT_FALSE(starts(reversed, true, true));
  LiftingLeg held;
  held.st.lift_hold = true;  // the lift hold keeps it in support and restarts it itself
  EXPECT_FALSE(starts(held, true, true));
  LiftingLeg fast;  // β 0.6 < 0.65: the transfer has no time to spare
  fast.st.gait.beta = 0.6;
  fast.st.gait.phase = gait::calc_leg_phase_state(0.62, 0.0, 0.6);
  EXPECT_FALSE(starts(fast, true, true));
  EXPECT_FALSE(lift_unload_step(fast.m, fast.st, 0.0, 0.01, true));
}

TEST(LiftUnload, ABroadcastBackInSupportEndsItWithoutALift) {
  LiftingLeg h;
  lift_unload_at_broadcast(h.m, h.st, true, true);
  ASSERT_TRUE(lift_unload_step(h.m, h.st, 0.0, 0.01, true));
  const Vec3<double> liftoff = h.st.gait.p_liftoff;
  h.st.gait.phase = gait::calc_leg_phase_state(0.69, 0.0, 0.7);  // β rose past φ_L
  lift_unload_at_broadcast(h.m, h.st, false, true);
  EXPECT_FALSE(h.st.unloading);
  EXPECT_FALSE(lift_unload_step(h.m, h.st, 0.01, 0.01, true));
  EXPECT_EQ(h.st.gait.p_liftoff, liftoff);
}

TEST(LiftUnload, GroundCarryOnlyWalkingOnTheGroundOnSixLegsFromItsBeta) {
  LiftingLeg h;
  h.st.gait.beta = 0.65;
  EXPECT_TRUE(ground_carry(h.m, h.st));
  h.st.gait.beta = 0.6499;
  EXPECT_FALSE(ground_carry(h.m, h.st));
  h.st.gait.beta = 1.0;
  EXPECT_TRUE(ground_carry(h.m, h.st));
  h.m.gait.parked_leg = 4;  // the five-leg walk's model
  EXPECT_FALSE(ground_carry(h.m, h.st));
  h.m.gait.parked_leg = 0;
  h.m.config.expect_ground_contact = false;
  EXPECT_FALSE(ground_carry(h.m, h.st));
}

TEST(LiftUnload, GroundCarryTakesTheTranslationsDutyFactorSoATurnNearTheLimitKeepsIt) {
  // Eq. 3.12 with U_max 5 cm/s and this leg's workspace centre as the turn's radius: a
  // command of 2 cm/s and 0.1 rad/s has β = U/(U + |v| + |ω| r) < 0.65, its translation alone
  // U/(U + |v|) = 0.714 ≥ 0.65: the foot is carried; the same β from a translation is not.
  LiftingLeg h;
  // A leg whose workspace centre is 0.28 m from the body axis (the shipped foothold circle's
  // radius): the hip ρ = 0.12 m out, the centre 0.16 m beyond it on the leg's axis.
  h.m.gait.rho = 0.12;
  h.m.gait.centre = Vec2<double>(0.16, 0.0);
  const double U = 0.05, v = 0.02, w = 0.1, r = 0.28;
  h.st.gait.I = gait::BodyInputs{v, 0.0, w, 0.0};
  h.st.gait.beta = U / (U + v + w * r);
  ASSERT_LT(h.st.gait.beta, 0.65);
  EXPECT_NEAR(translation_duty_factor(h.m, h.st), U / (U + v), 1e-12);
  EXPECT_TRUE(ground_carry(h.m, h.st));
  h.st.gait.I = gait::BodyInputs{0.0, v + w * r, 0.0, 0.0};  // a translation, the same β
  EXPECT_DOUBLE_EQ(translation_duty_factor(h.m, h.st), h.st.gait.beta);
  EXPECT_FALSE(ground_carry(h.m, h.st));
  h.st.gait.I = gait::BodyInputs{0.0, 0.0, -0.15, 0.0};  // a turn in place at β 0.55
  h.st.gait.beta = 0.55;
  EXPECT_DOUBLE_EQ(translation_duty_factor(h.m, h.st), 1.0);
  EXPECT_TRUE(ground_carry(h.m, h.st));
  h.st.gait.I = gait::BodyInputs{0.04, 0.0, -0.15, 0.0};  // its translation alone 0.556 < 0.65
  h.st.gait.beta = U / (U + 0.04 + 0.15 * r);
  EXPECT_NEAR(translation_duty_factor(h.m, h.st), U / (U + 0.04), 1e-12);
  EXPECT_FALSE(ground_carry(h.m, h.st));
}

// Its settings outside their ranges (rate [0, 0.05] m/s, time [0, 1] s, phase [0, 0.5],
// ground-carry β [0.5, 1]) are refused when the leg models are built, naming the field; the
// ends are accepted.
TEST(LiftUnload, SettingsOutsideTheirRangesAreRefusedNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Try {
    double rate, time, phase, beta;
    bool ok;
    const char* field;
  };
  const Try tries[] = {
      {-0.001, 0.3, 0.3, 0.65, false, "lift_unload_rate"}, {0.051, 0.3, 0.3, 0.65, false, "lift_unload_rate"},
      {nan, 0.3, 0.3, 0.65, false, "lift_unload_rate"},    {0.05, -0.1, 0.3, 0.65, false, "lift_unload_time"},
      {0.05, 1.01, 0.3, 0.65, false, "lift_unload_time"},  {0.05, nan, 0.3, 0.65, false, "lift_unload_time"},
      {0.05, 0.3, -0.1, 0.65, false, "lift_unload_phase"}, {0.05, 0.3, 0.51, 0.65, false, "lift_unload_phase"},
      {0.05, 0.3, 0.3, 0.49, false, "ground_carry_min_beta"}, {0.05, 0.3, 0.3, 1.01, false, "ground_carry_min_beta"},
      {0.05, 0.3, 0.3, nan, false, "ground_carry_min_beta"}, {0.0, 0.0, 0.0, 0.5, true, ""},
      {0.05, 1.0, 0.5, 1.0, true, ""}};
  for (const Try& t : tries) {
    test::Rig rig;
    LegNodeConfig lc;
    lc.lift_unload_rate = t.rate;
    lc.lift_unload_time = t.time;
    lc.lift_unload_phase = t.phase;
    lc.ground_carry_min_beta = t.beta;
    std::string why;
    EXPECT_EQ(rig.init({}, lc, &why), t.ok) << t.rate << ", " << t.time << ", " << t.phase << ", " << t.beta << ": " << why;
    if (!t.ok) {
      EXPECT_NE(why.find(t.field), std::string::npos) << why;
    }
  }
}

// The lift-off lead's setting [0, 1] s (the unload time's own range) is refused outside it,
// naming the field; the ends are accepted.
TEST(LiftUnload, ALeadOutsideItsRangeIsRefusedNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double lead : {-0.01, 1.01, nan, 0.0, 1.0}) {
    test::Rig rig;
    LegNodeConfig lc;
    lc.lift_unload_lead = lead;
    std::string why;
    const bool ok = lead >= 0.0 && lead <= 1.0;
    EXPECT_EQ(rig.init({}, lc, &why), ok) << lead << ": " << why;
    if (!ok) {
      EXPECT_NE(why.find("lift_unload_lead"), std::string::npos) << why;
    }
  }
}

// ------------------------------------------------------------------ in the leg node

/// Leg 1's node model from the shipped robot (the rig's), walking on the ground, its gait
/// state at φ = 0.72 for a forward walk at 1 cm/s with β 0.7; the foot at its CWV centre at
/// the support height.
struct WalkingLeg {
  test::Rig rig;
  LegNodeModel m;
  LegNodeState st;
  InProcessTransport tx;
  WalkingLeg() {
    LegNodeConfig lc;
    lc.expect_ground_contact = true;
    std::string why;
    EXPECT_TRUE(rig.init({}, lc, &why)) << why;
    m = rig.leg_models[0];
    st.mode = LegMode::kWalking;
    st.gait.started = st.gait.started_beta = true;
    st.gait.I = gait::BodyInputs{0.01, 0.0, 0.0, 0.0};
    st.gait.beta = 0.7;
    st.gait.phi = 0.72;
    st.gait.phase = gait::calc_leg_phase_state(0.72, 0.0, 0.7);
    st.q = m.q_start;
    EXPECT_TRUE(forward_kinematics(m.geometry, st.q, st.kin, m.config.fk).converged());
    st.velocity_controlled = true;  // it was a support leg
    st.p_support_ref = st.kin.p_LegFoot;
  }
};

// The lead a leg's gait step is given: the setting times the share of the support motion
// (eq. 3.26 at the workspace centre) across the leg's plane, z in {L}, times the turn's share
// of the foot speed — nearly the whole setting in a turn on the spot, half of it where a turn
// and a translation move the foot equally fast, none in a translation — and 0 where lift-offs
// do not unload (below the ground-carry β, on a stand, or the lead set to 0).
TEST(LiftUnload, TheLiftOffLeadIsTheLeadTimesTheShareAcrossTheLegsPlaneAndTheTurnsShare) {
  const auto share_across = [](const WalkingLeg& w) {
    const Vec3<double> c(w.m.gait.centre(0), w.m.gait.y_support, w.m.gait.centre(1));
    const Vec3<double> v = gait::support_foot_velocity(w.st.gait.I, w.m.gait.delta, w.m.gait.rho, c);
    return std::fabs(v(2)) / std::hypot(v(0), v(2));
  };
  WalkingLeg turn;
  turn.st.gait.I = gait::BodyInputs{0.0, 0.0, 0.1, 0.0};
  EXPECT_NEAR(turn.m.config.lift_unload_lead, 0.2, 1e-12);  // the shipped setting
  EXPECT_GT(share_across(turn), 0.95);
  EXPECT_NEAR(liftoff_lead(turn.m, turn.st), 0.2 * share_across(turn), 1e-12);
  // A turn and a translation with equal foot speeds at the centre: the turn's share is ½.
  WalkingLeg both;
  const double r = std::hypot(both.m.gait.rho + both.m.gait.centre(0), both.m.gait.centre(1));
  both.st.gait.I = gait::BodyInputs{0.1 * r, 0.0, 0.1, 0.0};
  EXPECT_NEAR(liftoff_lead(both.m, both.st), 0.2 * share_across(both) * 0.5, 1e-12);
  // A translation, even one moving the foot straight across the leg's plane: no lead.
  WalkingLeg across;
  const Vec3<double> c(across.m.gait.centre(0), across.m.gait.y_support, across.m.gait.centre(1));
  const Vec3<double> v1 = gait::support_foot_velocity(gait::BodyInputs{0.01, 0.0, 0.0, 0.0}, across.m.gait.delta,
                                                      across.m.gait.rho, c);
  const Vec3<double> v2 = gait::support_foot_velocity(gait::BodyInputs{0.0, 0.01, 0.0, 0.0}, across.m.gait.delta,
                                                      across.m.gait.rho, c);
  // The body translation whose foot velocity has no x in {L}: a v1 + b v2 with a v1(0) + b v2(0) = 0.
  const double a = v2(0), b = -v1(0), n = std::hypot(a, b);
  across.st.gait.I = gait::BodyInputs{0.01 * a / n, 0.01 * b / n, 0.0, 0.0};
  EXPECT_NEAR(share_across(across), 1.0, 1e-9);
  EXPECT_EQ(liftoff_lead(across.m, across.st), 0.0);
  // Where lift-offs do not unload, no lead.
  WalkingLeg fast;
  fast.st.gait.I = gait::BodyInputs{0.01, 0.0, 0.05, 0.0};
  fast.st.gait.beta = 0.2;  // the translation's duty factor below the ground-carry β (0.65)
  ASSERT_LT(translation_duty_factor(fast.m, fast.st), 0.65);
  EXPECT_EQ(liftoff_lead(fast.m, fast.st), 0.0);
  WalkingLeg stand;
  stand.st.gait.I = turn.st.gait.I;
  stand.m.config.expect_ground_contact = false;
  EXPECT_EQ(liftoff_lead(stand.m, stand.st), 0.0);
  WalkingLeg off;
  off.st.gait.I = turn.st.gait.I;
  off.m.config.lift_unload_lead = 0.0;
  EXPECT_EQ(liftoff_lead(off.m, off.st), 0.0);
}

TEST(LiftUnload, AnUnloadingLegIsVelocityControlledUpAtTheRateAndAlongTheGround) {
  WalkingLeg w;
  w.st.unloading = true;
  w.st.motion = gait::LegMotionCommand{};
  ASSERT_TRUE(lift_unload_step(w.m, w.st, 0.0, 0.01, true));
  walking_support_step(w.m, w.st, true, 0.01, w.tx);
  EXPECT_TRUE(w.st.velocity_controlled);
  EXPECT_FALSE(w.st.transfer_target_valid);
  EXPECT_NEAR(w.st.v_LegFoot_cmd(1), 0.05, 1e-12);
  const Vec3<double> v = gait::support_foot_velocity(w.st.gait.I, w.m.gait.delta, w.m.gait.rho, w.st.kin.p_LegFoot);
  EXPECT_NEAR(w.st.v_LegFoot_cmd(0), v(0), 1e-9);  // on its reference: no correction
  EXPECT_NEAR(w.st.v_LegFoot_cmd(2), v(2), 1e-9);
}

TEST(LiftUnload, TheLateTouchDownsTargetMovesWithTheGroundOnlyFromTheGroundCarryBeta) {
  // Support has begun (φ_L 0.02 at β 0.7) with the foot 10 mm up after a transfer.
  for (const double beta : {0.7, 0.6}) {
    WalkingLeg w;
    w.st.gait.beta = beta;
    w.st.gait.phase = gait::calc_leg_phase_state(0.02, 0.0, beta);
    w.st.velocity_controlled = false;
    w.st.transfer_target_valid = true;
    w.st.gait.foothold = Vec2<double>(w.m.p_start(0), w.m.p_start(2));
    w.st.kin.p_LegFoot(1) += 0.01;
    ASSERT_TRUE(late_touchdown(w.m, w.st, false));
    walking_late_touchdown_step(w.m, w.st, 0.01);
    ASSERT_TRUE(w.st.late_touchdown_active);
    EXPECT_EQ(w.st.p_late(0), w.st.gait.foothold(0));  // the first tick: on the foothold
    EXPECT_EQ(w.st.p_late(2), w.st.gait.foothold(1));
    for (int k = 0; k < 10; ++k) walking_late_touchdown_step(w.m, w.st, 0.01);
    const Vec3<double> v = gait::support_foot_velocity(w.st.gait.I, w.m.gait.delta, w.m.gait.rho, w.st.p_late);
    if (beta >= w.m.config.ground_carry_min_beta) {
      // 0.1 s of eq. 3.26 (1 cm/s, no rotation: uniform): 1 mm against the body's motion.
      EXPECT_NEAR(w.st.p_late(0) - w.st.gait.foothold(0), 0.1 * v(0), 1e-9);
      EXPECT_NEAR(w.st.p_late(2) - w.st.gait.foothold(1), 0.1 * v(2), 1e-9);
      EXPECT_NEAR(std::hypot(v(0), v(2)), 0.01, 1e-9);
    } else {
      EXPECT_EQ(w.st.p_late(0), w.st.gait.foothold(0));  // held: the transfer has no time to spare
      EXPECT_EQ(w.st.p_late(2), w.st.gait.foothold(1));
    }
  }
}

}  // namespace
}  // namespace hexplorer::control
