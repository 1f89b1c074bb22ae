// The ground search of a foot that should be down (leg_ground_search.hpp) and the brain's
// support watch (brain_support_watch.hpp), rule by rule: the depth grows at the rate while
// the switch is open and is held once it closes, never past the configured depth; a search
// is exhausted only at that depth; a searching foot is not reported down; on five legs a foot
// that bore load and goes light holds and counts as down for its hold; S_M over the feet
// reported down, and a halt only once the support has been lost for the debounce.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "hexplorer/control/brain_support_watch.hpp"
#include "hexplorer/control/leg_ground_search.hpp"
#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using namespace detail_node;

/// The rules at 20 mm/s, 10 mm (the defaults, docs/tuning.md; set here so the numbers below
/// follow from them).
LegNodeConfig searching() {
  LegNodeConfig c;
  c.expect_ground_contact = true;
  c.contact_search_rate = 0.02;
  c.contact_search_depth = 0.01;
  return c;
}

TEST(GroundSearch, DepthGrowsAtTheRateWhileTheSwitchIsOpenUpToTheDepth) {
  const LegNodeConfig c = searching();
  double d = 0.0;
  for (int k = 1; k <= 30; ++k) {
    d = ground_search_step(c, d, false, 0.01);
    EXPECT_NEAR(d, std::fmin(0.01, 0.0002 * k), 1e-12) << "tick " << k;
  }
  for (int k = 0; k < 100; ++k) d = ground_search_step(c, d, false, 0.01);
  EXPECT_EQ(d, c.contact_search_depth);
}

TEST(GroundSearch, DepthIsHeldWhileTheSwitchIsClosed) {
  const LegNodeConfig c = searching();
  double d = 0.0;
  for (int k = 0; k < 7; ++k) d = ground_search_step(c, d, false, 0.01);
  const double found = d;
  EXPECT_NEAR(found, 0.0014, 1e-12);
  for (int k = 0; k < 50; ++k) d = ground_search_step(c, d, true, 0.01);
  EXPECT_EQ(d, found);
  d = ground_search_step(c, d, false, 0.01);  // open again: on from where it was
  EXPECT_NEAR(d, found + 0.0002, 1e-12);
}

TEST(GroundSearch, NoSearchOnAStandOrWithoutDepth) {
  LegNodeConfig stand = searching();
  stand.expect_ground_contact = false;
  LegNodeConfig none = searching();
  none.contact_search_depth = 0.0;
  for (const LegNodeConfig& c : {stand, none}) {
    EXPECT_FALSE(ground_search_enabled(c));
    EXPECT_EQ(ground_search_step(c, 0.0, false, 0.01), 0.0);
    // Without a search an open switch is a lost foot at once (the debounce follows).
    EXPECT_TRUE(ground_search_exhausted(c, 0.0, false));
    EXPECT_FALSE(ground_search_exhausted(c, 0.0, true));
  }
}

TEST(GroundSearch, ExhaustedOnlyAtTheFullDepthWithTheSwitchOpen) {
  const LegNodeConfig c = searching();
  EXPECT_FALSE(ground_search_exhausted(c, 0.0, false));
  EXPECT_FALSE(ground_search_exhausted(c, 0.0099, false));
  EXPECT_TRUE(ground_search_exhausted(c, 0.01, false));
  EXPECT_FALSE(ground_search_exhausted(c, 0.01, true));  // found at the last millimetre
}

TEST(GroundSearch, HeightRateDrivesTheFootToTheLoweredTargetWithinItsSaturation) {
  // Foot at the support height, 2 mm to search: 50/s × 2 mm = 0.1 m/s, saturated at 0.05.
  EXPECT_DOUBLE_EQ(ground_search_height_rate(50.0, 0.05, -0.245, 0.002, -0.245), -0.05);
  // 0.2 mm above the lowered target: k × 0.2 mm down.
  EXPECT_NEAR(ground_search_height_rate(50.0, 0.05, -0.245, 0.002, -0.2468), -0.01, 1e-12);
  // On it: still.
  EXPECT_NEAR(ground_search_height_rate(50.0, 0.05, -0.245, 0.002, -0.247), 0.0, 1e-12);
}

TEST(GroundSearch, ASearchingFootIsNotReportedDown) {
  LegNodeModel m;
  m.config = searching();
  LegNodeState st;
  st.mode = LegMode::kWalking;
  st.gait.phase.support = true;
  EXPECT_FALSE(reported_support(m, st, false));
  EXPECT_TRUE(reported_support(m, st, true));
  st.gait.phase.support = false;  // a transfer foot not yet lifted off still bears
  EXPECT_TRUE(reported_support(m, st, true));
  // On a stand: the gait's phase, whatever the switch.
  m.config.expect_ground_contact = false;
  st.gait.phase.support = true;
  EXPECT_TRUE(reported_support(m, st, false));
}

// ------------------------------------------------- a light foot of the five-leg walk

/// A walking support leg of the five-leg gait (leg `parked` out; 0: six legs), its hold 1 s.
struct LightFootLeg {
  LegNodeModel m;
  LegNodeState st;
  explicit LightFootLeg(int parked) {
    m.config = searching();
    m.config.light_foot_hold = 1.0;
    m.gait.parked_leg = parked;
    st.mode = LegMode::kWalking;
    st.gait.phase.support = true;
  }
  /// One 10 ms tick of the support step's rule (support_ground_step); whether the foot is light.
  bool tick(bool contact) {
    support_ground_step(m, st, contact, 0.01);
    return st.light_foot;
  }
};

TEST(LightFoot, OnFiveLegsAFootThatBoreLoadHoldsItsHeightAndCountsAsDownForTheHold) {
  LightFootLeg leg(5);
  for (int k = 0; k < 20; ++k) leg.tick(true);  // landed and loaded
  for (int k = 1; k <= 100; ++k) {
    EXPECT_TRUE(leg.tick(false)) << "tick " << k;
    EXPECT_EQ(leg.st.search_depth, 0.0) << "tick " << k;
    EXPECT_TRUE(reported_support(leg.m, leg.st, false)) << "tick " << k;
  }
  // Past the hold: it searches as on six legs, and a searching foot is not down.
  EXPECT_FALSE(leg.tick(false));
  EXPECT_GT(leg.st.search_depth, 0.0);
  EXPECT_FALSE(reported_support(leg.m, leg.st, false));
}

TEST(LightFoot, EachClosingOfTheSwitchStartsTheHoldAfresh) {
  LightFootLeg leg(2);
  leg.tick(true);
  for (int k = 0; k < 90; ++k) EXPECT_TRUE(leg.tick(false));
  leg.tick(true);
  for (int k = 0; k < 90; ++k) EXPECT_TRUE(leg.tick(false));
  EXPECT_EQ(leg.st.search_depth, 0.0);
}

TEST(LightFoot, AFootThatHasNotBorneLoadInThisStanceSearchesAtOnce) {
  // A late touch-down or a hole: the switch never closed since the foot came down.
  LightFootLeg leg(5);
  EXPECT_FALSE(leg.tick(false));
  EXPECT_NEAR(leg.st.search_depth, 0.0002, 1e-12);
  EXPECT_FALSE(reported_support(leg.m, leg.st, false));
}

TEST(LightFoot, OnSixLegsAnOpenSwitchSearchesAtOnce) {
  LightFootLeg leg(0);
  leg.tick(true);
  EXPECT_FALSE(leg.tick(false));
  EXPECT_NEAR(leg.st.search_depth, 0.0002, 1e-12);
  EXPECT_FALSE(reported_support(leg.m, leg.st, false));
}

TEST(LightFoot, AHoldOfZeroSearchesAtOnceAndATransferFootIsNeverLight) {
  LightFootLeg leg(5);
  leg.m.config.light_foot_hold = 0.0;
  leg.tick(true);
  EXPECT_FALSE(leg.tick(false));
  EXPECT_GT(leg.st.search_depth, 0.0);
  LightFootLeg air(5);
  air.tick(true);
  air.st.gait.phase.support = false;  // lifted off: its switch opening is the lift
  EXPECT_FALSE(reported_support(air.m, air.st, false));
}

TEST(LightFoot, AHoldOutsideItsRangeIsRefusedNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double hold : {-0.01, 5.01, nan, 0.0, 5.0}) {
    test::Rig rig;
    LegNodeConfig lc;
    lc.light_foot_hold = hold;
    std::string why;
    const bool ok = hold >= 0.0 && hold <= kMaxLightFootHold;
    EXPECT_EQ(rig.init({}, lc, &why), ok) << hold << ": " << why;
    if (!ok) {
      EXPECT_NE(why.find("light_foot_hold"), std::string::npos) << why;
    }
  }
}

// ------------------------------------------------------------------ the brain's watch

/// Six legs on a regular hexagon, δ_i = −(i − 1) π/3, feet at the radial distance `r` in
/// {L_i} (x radial), reported down where `down`.
std::array<LegStateMsg, 6> hexagon(double r, const std::array<bool, 6>& down) {
  std::array<LegStateMsg, 6> s{};
  for (std::size_t k = 0; k < 6; ++k) {
    s[k].x = r;
    s[k].y = -0.245;
    s[k].z = 0.0;
    s[k].support = down[k];
    s[k].mode = LegMode::kWalking;
  }
  return s;
}

BrainLegFrames frames(double rho, double r_max) {
  BrainLegFrames f;
  for (std::size_t k = 0; k < 6; ++k) f.delta[k] = -static_cast<double>(k) * std::numbers::pi / 3.0;
  f.rho = rho;
  f.normalizing_length = r_max;
  return f;
}

TEST(SupportWatch, SixFeetOnAHexagonGiveTheInradiusOverRmax) {
  const BrainLegFrames f = frames(0.15, 0.30);
  const SupportView v = support_view(f, hexagon(0.15, {true, true, true, true, true, true}));
  EXPECT_EQ(v.feet_down, 6);
  EXPECT_TRUE(v.polygon);
  // Circumradius 0.30 = r_max: S_M = cos(π/6).
  EXPECT_NEAR(v.margin, std::cos(std::numbers::pi / 6.0), 1e-9);
}

TEST(SupportWatch, ALightFootLeavesTheFourOthersAndAPositiveMargin) {
  // Legs 3 (transfer) and 6 (opposite, searching) not down: the parallelogram {1, 2, 4, 5}.
  const BrainLegFrames f = frames(0.15, 0.30);
  const SupportView v = support_view(f, hexagon(0.15, {true, true, false, true, true, false}));
  EXPECT_EQ(v.feet_down, 4);
  EXPECT_TRUE(v.polygon);
  // Vertices 0°, 60°, 180°, 240° round the 0.30 circle: the chords 1–2 and 4–5 (60° apart)
  // lie 0.30 cos 30° from the centre, 2–4 and 5–1 (120° apart) 0.30 cos 60° = 0.15.
  EXPECT_NEAR(v.margin, 0.5, 1e-9);
}

TEST(SupportWatch, TwoFeetAreNoPolygonAndACentreOutsideIsNegative) {
  const BrainLegFrames f = frames(0.15, 0.30);
  const SupportView two = support_view(f, hexagon(0.15, {true, false, false, true, false, false}));
  EXPECT_EQ(two.feet_down, 2);
  EXPECT_FALSE(two.polygon);
  // Three adjacent feet 1, 2, 3: the body axis lies outside their triangle.
  const SupportView three = support_view(f, hexagon(0.15, {true, true, true, false, false, false}));
  EXPECT_TRUE(three.polygon);
  EXPECT_LT(three.margin, 0.0);
  // The distance from the centre to chord 1–3 is 0.30 cos(60°) = 0.15, outside by that.
  EXPECT_NEAR(three.margin, -0.5, 1e-9);
}

TEST(SupportWatch, HaltsOnlyWhenTheLossLastsLongerThanTheDebounce) {
  const BrainLegFrames f = frames(0.15, 0.30);
  const SupportView good = support_view(f, hexagon(0.15, {true, true, false, true, true, false}));
  const SupportView bad = support_view(f, hexagon(0.15, {true, true, true, false, false, false}));
  const double dt = 0.01, debounce = 0.1;
  SupportWatchState w;
  // A flicker of 3 ticks, then support again: no halt, the clock restarts.
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(support_watch_step(w, bad, dt, debounce));
  EXPECT_FALSE(support_watch_step(w, good, dt, debounce));
  EXPECT_EQ(w.lost_time, 0.0);
  // Lost for good: the halt on the first tick past the debounce (11 ticks of 10 ms).
  int ticks = 0;
  while (!support_watch_step(w, bad, dt, debounce) && ticks < 100) ++ticks;
  EXPECT_EQ(ticks + 1, 11);
  EXPECT_NEAR(w.min_margin, -0.5, 1e-9);
  EXPECT_EQ(w.min_feet, 3);
}

}  // namespace
}  // namespace hexplorer::control
