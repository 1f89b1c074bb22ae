// Leg faults other than the encoder watch's, end to end on the plant rig (brain + six leg nodes,
// legs swimming): the leg detects the fault, reports it with its reason, the brain halts
// the robot and every motor brakes.
//  - contact lost in support (with `expect_ground_contact`: the ground is emulated by a
//    sensor hook — the contact switch closes while the leg's gait is in support — and then
//    taken away under one leg): the leg searches down for it and faults once its search is
//    exhausted; taken away under three neighbours, the brain halts on the lost support
//    before their searches run out;
//  - kinematics: the joint readings stop assembling (a burst of spurious encoder counts:
//    Newton does not converge), a transfer target beyond a joint limit and one outside the
//    workspace (a heave the clearance height cannot take), a non-finite target;
//  - limit switches: the joint's fault with its count at the switch, the encoder's with the
//    count away from it (a live hip run onto its switch on a frozen count halts as the hip's
//    encoder, not walked on).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "fault_rig.hpp"
#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using test::Rig;
using test::run_until_all_braked;
using test::SensorHook;

void expect_halted_by(Rig& rig, LegNumber leg, FaultReason reason, FaultDetail detail) {
  const HaltReport& h = rig.brain.halt;
  EXPECT_TRUE(h.halted);
  EXPECT_EQ(h.leg, leg.value());
  EXPECT_EQ(h.reason, reason) << to_string(h.reason);
  EXPECT_EQ(h.detail, detail) << to_string(h.detail);
  EXPECT_EQ(rig.leg(leg).state().mode, LegMode::kFaulted);
  // The others halted on the brain's order — or faulted on their own account in the same
  // tick (two transfer legs chasing the same unreachable height): braked either way.
  for (LegNumber n : kLegNumbers)
    if (n != leg) {
      const LegNodeState& s = rig.leg(n).state();
      EXPECT_TRUE(s.mode == LegMode::kHalted || (s.mode == LegMode::kFaulted && s.fault == reason)) << "leg " << n.value();
    }
}

// ------------------------------------------------------------------ contact lost in support

TEST(FaultPaths, ContactLostInSupportHaltsTheRobot) {
  Rig rig;
  std::array<bool, 6> ground{true, true, true, true, true, true};
  test::emulate_ground(rig, ground);
  const LegNodeConfig lc = test::expecting_ground();
  ASSERT_TRUE(test::walking(rig, lc));
  // With the ground under every foot the walk runs clean (the check is quiet: 30 s, ≈ 4
  // support phases of every leg)...
  const double t_walk = rig.now();
  ASSERT_TRUE(test::walks_on(rig, 30.0));
  // ...until leg 3's foot loses the ground in mid-support.
  ASSERT_TRUE(rig.run_until([&] {
    const LegNodeState& s = rig.leg(LegNumber(3)).state();
    return rig.brain.mode != BrainMode::kWalking ||
           (s.gait.phase.support && s.motion.support && s.gait.phase.phi_S > 0.3 && s.gait.phase.phi_S < 0.6);
  }, 20.0));
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  const double t_clean = rig.now() - t_walk;
  ground[LegNumber(3).slot().index()] = false;
  const double t_lost = rig.now();
  const double t_braked = run_until_all_braked(rig, 2.0);
  ASSERT_GE(t_braked, 0.0) << "no halt after the contact was lost";
  expect_halted_by(rig, LegNumber(3), FaultReason::kContactLost, FaultDetail::kNone);
  EXPECT_EQ(rig.leg(LegNumber(3)).state().mode_at_fault, LegMode::kWalking);
  // The search first (depth / rate: 0.5 s), then the debounce (50 ms: 5 ticks at the full
  // depth without contact), then one brain tick to halt everyone.
  EXPECT_EQ(rig.leg(LegNumber(3)).state().search_depth, lc.contact_search_depth);
  const double search = lc.contact_search_depth / lc.contact_search_rate;
  EXPECT_GE(t_braked - t_lost, search + lc.contact_debounce);
  EXPECT_LE(t_braked - t_lost, search + lc.contact_debounce + 0.03 + 1e-9);
  std::printf("walked %.1f s on the emulated ground; leg 3's contact lost at phi_S %.2f: all braked %.0f ms later\n",
              t_clean, rig.leg(LegNumber(3)).state().gait.phase.phi_S, 1e3 * (t_braked - t_lost));
}

TEST(FaultPaths, GroundLostUnderThreeNeighboursHaltsOnTheSupportBeforeTheSearchesRunOut) {
  Rig rig;
  std::array<bool, 6> ground{true, true, true, true, true, true};
  test::emulate_ground(rig, ground);
  const LegNodeConfig lc = test::expecting_ground();
  ASSERT_TRUE(test::walking(rig, lc));
  rig.runtime.brain_model().config.expect_ground_contact = true;
  ASSERT_TRUE(test::walks_on(rig, 10.0));
  // Legs 1, 2, 3 lose the ground at once (a ledge under one side): the body axis is
  // outside the triangle of 4, 5, 6 whatever their stroke.
  for (int n : {1, 2, 3}) ground[LegNumber(n).slot().index()] = false;
  const double t_lost = rig.now();
  const double t_braked = run_until_all_braked(rig, 2.0);
  ASSERT_GE(t_braked, 0.0) << "no halt after the ground was lost";
  const HaltReport& h = rig.brain.halt;
  EXPECT_EQ(h.reason, FaultReason::kSupportLost) << rig.runtime.halt_reason();
  EXPECT_EQ(h.leg, 0);
  EXPECT_LE(h.feet_down, 3);
  if (h.feet_down == 3) {
    EXPECT_LT(h.value, 0.0);
  }
  // The debounce (100 ms), a tick for the reports to arrive, one for the legs to brake;
  // well before any search is exhausted (0.5 s and the 50 ms debounce).
  const double debounce = rig.brain_model.config.support_debounce;
  EXPECT_GE(t_braked - t_lost, debounce);
  EXPECT_LE(t_braked - t_lost, debounce + 0.04 + 1e-9);
  for (LegNumber n : kLegNumbers) EXPECT_NE(rig.leg(n).state().mode, LegMode::kFaulted) << "leg " << n.value();
  std::printf("%s: all braked %.0f ms after the ground went\n", rig.runtime.halt_reason().c_str(),
              1e3 * (t_braked - t_lost));
}

// A ground search outside its physical range (LegNodeConfig: rate in (0, 0.05] m/s, depth in
// [0, 0.03] m) is refused when the leg models are built, naming the field; the ends are accepted.
TEST(FaultPaths, GroundSearchOutsideItsRangeIsRefusedNamingTheField) {
  const double nan = std::nan("");
  struct Try {
    double rate, depth;
    bool ok;
    const char* field;
  };
  const Try tries[] = {{0.0, 0.01, false, "contact_search_rate"},   {-0.01, 0.01, false, "contact_search_rate"},
                       {0.051, 0.01, false, "contact_search_rate"}, {nan, 0.01, false, "contact_search_rate"},
                       {0.02, -0.001, false, "contact_search_depth"}, {0.02, 0.031, false, "contact_search_depth"},
                       {0.02, nan, false, "contact_search_depth"},  {0.05, 0.03, true, ""},
                       {1e-4, 0.0, true, ""}};
  for (const Try& t : tries) {
    Rig rig;
    LegNodeConfig lc;
    lc.contact_search_rate = t.rate;
    lc.contact_search_depth = t.depth;
    std::string why;
    EXPECT_EQ(rig.init({}, lc, &why), t.ok) << t.rate << " m/s, " << t.depth << " m: " << why;
    if (!t.ok) {
      EXPECT_NE(why.find(t.field), std::string::npos) << why;
    }
  }
}

// ------------------------------------------------------------------ kinematics

// A burst of spurious counts on leg 2's L1 (noise on the quadrature lines: 100,000 counts =
// 110 mm, beyond the 43 mm stroke and the hard stops): the reading is impossible, the leg
// faults on it before the kinematics use it.  (Within the joint box this geometry always
// assembles — one branch over the whole box — so Newton is the backstop; see the next test.)
TEST(FaultPaths, ImpossibleJointReadingsAreAKinematicsFault) {
  Rig rig;
  bool glitch = false;
  rig.make_hardware = [&](plant::Plant& p, LegSlot slot) -> std::unique_ptr<hal::LegHardware> {
    return std::make_unique<SensorHook>(p, slot, [&](LegSlot k, hal::LegSensors& s) {
      if (glitch && k == LegNumber(2).slot()) s.counts[0] += 100000;
    });
  };
  ASSERT_TRUE(test::walking(rig));
  ASSERT_TRUE(test::walks_on(rig, 2.0));
  glitch = true;
  const double t0 = rig.now();
  const double t_braked = run_until_all_braked(rig, 1.0);
  ASSERT_GE(t_braked, 0.0);
  expect_halted_by(rig, LegNumber(2), FaultReason::kKinematics, FaultDetail::kReadingOutOfRange);
  EXPECT_EQ(rig.brain.halt.joint, 0);
  // The excess: the true L1 (inside its 43 mm stroke) + 110 mm − L1_max.
  EXPECT_GT(rig.brain.halt.value, 0.110 - 0.043 - 1e-3);
  EXPECT_LT(rig.brain.halt.value, 0.110 + 1e-3);
  // The leg's own tick sees it (10 ms), the brain halts the others one tick later.
  EXPECT_LE(t_braked - t0, 0.02 + 1e-9);
  std::printf("L1 count burst on leg 2: %s (%s, %.1f mm beyond the range), all braked %.0f ms later\n",
              to_string(rig.brain.halt.reason), to_string(rig.brain.halt.detail), 1e3 * rig.brain.halt.value,
              1e3 * (t_braked - t0));
}

// ------------------------------------------------------------------ limit switches

// A limit switch sits at its joint's range end.  Reached with the count there, the joint ran
// onto it (a limit-switch fault); reached with the count away from it, the count is wrong
// (a frozen or slipped encoder whose live joint ran on: an encoder fault of that joint, the
// distance as its figure).
TEST(FaultPaths, ALimitSwitchIsTheJointsFaultOrTheEncodersByWhereTheCountIs) {
  Rig rig;
  ASSERT_TRUE(test::walking(rig));
  const LegNodeModel& m = rig.leg_models[2];
  const std::array<double, 3> lo = joint_lower_limits(m.geometry), hi = joint_upper_limits(m.geometry);
  const std::array<double, 3>& tol = m.config.switch_count_tolerance;
  struct Case {
    std::uint8_t bits;
    std::uint8_t joint;
    double at;      ///< the count's value
    bool encoder;   ///< the encoder's fault, else the switch's
  };
  const Case cases[] = {
      {kSwitchHipOver, 2, hi[2] - 0.5 * tol[2], false},  {kSwitchHipOver, 2, hi[2] - 2.0 * tol[2], true},
      {kSwitchHipUnder, 2, lo[2] + 0.5 * tol[2], false}, {kSwitchHipUnder, 2, lo[2] + 2.0 * tol[2], true},
      {kSwitchHipOver, 2, lo[2], true},  // the count at the other end
      {kSwitchL1Under, 0, lo[0] + 0.5 * tol[0], false},  {kSwitchL1Under, 0, lo[0] + 2.0 * tol[0], true},
      {kSwitchL2Under, 1, lo[1] + 0.5 * tol[1], false},  {kSwitchL2Under, 1, lo[1] + 2.0 * tol[1], true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "switches " << int(c.bits) << ", count " << c.at);
    LegNodeState st = rig.leg(LegNumber(3)).state();
    ASSERT_EQ(st.mode, LegMode::kWalking);
    double* q[3] = {&st.q.L1, &st.q.L2, &st.q.theta3};
    *q[c.joint] = c.at;
    InProcessTransport tx;
    detail_node::limit_switch_fault(m, st, tx, c.bits);
    ASSERT_EQ(st.mode, LegMode::kFaulted);
    EXPECT_EQ(st.fault_joint, c.joint);
    if (c.encoder) {
      EXPECT_EQ(st.fault, FaultReason::kEncoder);
      EXPECT_EQ(st.fault_detail, FaultDetail::kCountAwayFromSwitch);
      const double end = c.bits == kSwitchHipOver ? hi[2] : lo[c.joint];
      EXPECT_DOUBLE_EQ(st.fault_value, std::fabs(c.at - end));
    } else {
      EXPECT_EQ(st.fault, FaultReason::kLimitSwitch);
    }
  }
}

TEST(FaultPaths, ASwitchCountToleranceNotFiniteAndPositiveIsRefusedNamingTheJoint) {
  const double nan = std::nan("");
  for (std::size_t j = 0; j < 3; ++j)
    for (double bad : {0.0, -1e-3, nan, std::numeric_limits<double>::infinity()}) {
      Rig rig;
      LegNodeConfig lc;
      lc.switch_count_tolerance[j] = bad;
      std::string why;
      EXPECT_FALSE(rig.init({}, lc, &why)) << j << ": " << bad;
      EXPECT_NE(why.find("switch_count_tolerance of " + std::string(kJointNames[j])), std::string::npos) << why;
    }
  Rig rig;
  LegNodeConfig lc;
  lc.switch_count_tolerance = {1e-6, 0.04, 1.0};
  std::string why;
  EXPECT_TRUE(rig.init({}, lc, &why)) << why;
}

// The five-leg walk's case: a dead hip encoder whose live hip runs onto its switch before
// the encoder watch tells it (in a heavy world on Bullet the watch's load allowance lets a
// slowly driven hip go on for seconds).  Told as the hip's encoder, not as a limit switch —
// and halted, not walked on: the hip stands at its range's end.
TEST(FaultPaths, AHipRunOntoItsSwitchWithItsCountFrozenHaltsAsTheHipEncoder) {
  Rig rig;
  rig.brain_config.on_leg_fault = LegFaultPolicy::kWalkOn;
  bool at_switch = false;
  rig.make_hardware = [&](plant::Plant& p, LegSlot slot) -> std::unique_ptr<hal::LegHardware> {
    return std::make_unique<SensorHook>(p, slot, [&](LegSlot k, hal::LegSensors& s) {
      if (at_switch && k == LegNumber(3).slot()) s.hip_over_travel = true;
    });
  };
  ASSERT_TRUE(test::walking(rig));
  ASSERT_TRUE(test::walks_on(rig, 2.0));
  rig.plant->inject_encoder_stuck(LegNumber(3).slot(), hal::Joint::kHip, true);
  at_switch = true;  // mid-range, the frozen count is far from the over-travel switch
  ASSERT_GE(run_until_all_braked(rig, 1.0), 0.0);
  expect_halted_by(rig, LegNumber(3), FaultReason::kEncoder, FaultDetail::kCountAwayFromSwitch);
  EXPECT_EQ(rig.brain.halt.joint, 2);
  EXPECT_EQ(rig.brain.parked_leg, 0) << "not walked on";
  std::printf("%s\n", rig.runtime.halt_reason().c_str());
}

// The Newton backstop: a walking leg whose warm start has been corrupted (NaN natural
// coordinates, as a memory fault would leave them) gets no converged forward kinematics:
// a kinematics fault, reported, braked — not a NaN foot driving the joints.
TEST(FaultPaths, NewtonThatDoesNotConvergeIsAKinematicsFault) {
  Rig rig;
  ASSERT_TRUE(test::walking(rig));
  ASSERT_TRUE(test::walks_on(rig, 1.0));
  LegNodeState& s = rig.leg(LegNumber(4)).state();
  s.kin.natural.vc = s.kin.natural.ve = s.kin.natural.wc = s.kin.natural.we = std::nan("");
  s.kin.has_previous = false;
  const double t0 = rig.now();
  const double t_braked = run_until_all_braked(rig, 1.0);
  ASSERT_GE(t_braked, 0.0);
  expect_halted_by(rig, LegNumber(4), FaultReason::kKinematics, FaultDetail::kFkNotConverged);
  EXPECT_LE(t_braked - t0, 0.02 + 1e-9);
  for (double u : rig.plant->commands(LegNumber(4).slot()).pwm) EXPECT_TRUE(std::isfinite(u));
}

// The operator asks for a heave the transfer clearance cannot take: the feet's heights are
// y − heave in {L} (gait: "heave raises the body"), so a negative heave lifts the clearance
// height y_clear − heave (−0.205 m) toward the top of the workspace (−0.194 m).  A transfer
// target above what the screws reach is beyond a joint limit (a small excess: −0.03 m) or
// outside every assembly (a large one: −0.5 m); a NaN input gives a non-finite target.
// The transfer leg must not chase it.
struct HeaveCase {
  const char* name;
  double heave;  ///< [m]
  FaultDetail detail;
};

class HeaveFault : public ::testing::TestWithParam<HeaveCase> {};

TEST_P(HeaveFault, UnreachableTransferTargetsHaltTheRobot) {
  const HeaveCase& c = GetParam();
  Rig rig;
  ASSERT_TRUE(test::walking(rig));
  ASSERT_TRUE(test::walks_on(rig, 2.0));
  rig.input.heave = c.heave;
  double t_fault = -1;
  std::optional<LegNumber> leg;
  ASSERT_TRUE(rig.run_until([&] {
    for (LegNumber n : kLegNumbers)
      if (t_fault < 0 && rig.leg(n).state().mode == LegMode::kFaulted) {
        t_fault = rig.now();
        leg = n;
      }
    return t_fault >= 0;
  }, 20.0)) << "no leg faulted";
  const LegNodeState& s = rig.leg(*leg).state();
  EXPECT_FALSE(s.gait.phase.support) << "a transfer leg's target";
  const double t_braked = run_until_all_braked(rig, 1.0);
  ASSERT_GE(t_braked, 0.0);
  expect_halted_by(rig, *leg, FaultReason::kKinematics, c.detail);
  EXPECT_LE(t_braked - t_fault, 0.01 + 1e-9);
  if (c.detail == FaultDetail::kIkJointLimit) {
    EXPECT_NE(rig.brain.halt.joint, kNoJoint);
    EXPECT_GT(rig.brain.halt.value, rig.leg_models[0].config.ik_limit_tolerance[rig.brain.halt.joint]);
  }
  std::printf("heave %+.3f m: leg %d faulted (%s, joint %s, excess %.4g), all braked %.0f ms later\n", c.heave, leg->value(),
              to_string(rig.brain.halt.detail), fault_joint_name(rig.brain.halt.joint), rig.brain.halt.value,
              1e3 * (t_braked - t_fault));
}

INSTANTIATE_TEST_SUITE_P(FaultPaths, HeaveFault,
                         ::testing::Values(HeaveCase{"joint_limit", -0.03, FaultDetail::kIkJointLimit},
                                           HeaveCase{"outside_workspace", -0.5, FaultDetail::kIkUnreachable},
                                           HeaveCase{"not_finite", std::nan(""), FaultDetail::kIkInvalidTarget}),
                         [](const ::testing::TestParamInfo<HeaveCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace hexplorer::control
