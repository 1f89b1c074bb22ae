// The encoder watch (encoder_watch.hpp) alone: a model made by hand (screws of 1.1 µm a
// count, a hip of 3.1 mrad a count with 10 mrad of backlash, linear feed-forward maps) with
// the default allowances of EncoderWatchConfig, and the counts made by the test.  Every
// expected tick and figure below follows from the rules as documented in the header — the
// edge allowance n·res past the last edge (b + n·res against it), the velocity bounds'
// first-order lag τ_m, the load allowance load × max_speed / max_force, the stall time
// and travel — and from the numbers of the model, not from runs of the watch.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <random>
#include <string>

#include "hexplorer/control/encoder_watch.hpp"

namespace hexplorer::control {
namespace {

constexpr double kDt = 0.01;       // the control period [s]
constexpr double kTau = 0.05;      // τ_m, the slowest drive lag [s]
constexpr double kScrewRes = 1.1e-6;   // [m/count] (thesis §2.2.4: 0.0011 mm a count)
constexpr double kHipRes = 0.0031;     // [rad/count] (§2.2.4)
constexpr double kHipBacklash = 0.01;  // [rad]
constexpr std::size_t kL1 = 0, kHip = 2;

/// A linear map: dead zone up to |duty| 0.1, then `gain` [unit/s per duty] up to duty 1.
FeedforwardMap linear_map(double gain) {
  FeedforwardMap m;
  for (FeedforwardBranch* b : {&m.forward, &m.reverse}) {
    b->n = 2;
    b->duty[0] = 0.1;
    b->speed[0] = 0.0;
    b->duty[1] = 1.0;
    b->speed[1] = gain * 0.9;
  }
  return m;
}

/// Screws: 80 mm/s, 400 N stall force (so the default 80 N allowance is 16 mm/s); hip:
/// 0.8 rad/s, 16 N m (2 N m is 0.1 rad/s).
EncoderWatchModel make_model(const EncoderWatchConfig& cfg = {}) {
  const ActuatorModel screw{.counts_per_unit = 1.0 / kScrewRes, .max_speed = 0.08, .max_force = 400.0};
  const ActuatorModel hip{.counts_per_unit = 1.0 / kHipRes, .max_speed = 0.8, .max_force = 16.0,
                          .backlash = kHipBacklash};
  LegFeedforward ff;
  ff.joint = {linear_map(0.1), linear_map(0.1), linear_map(1.0)};
  EncoderWatchModel m;
  std::string why;
  EXPECT_TRUE(make_encoder_watch_model(cfg, {screw, screw, hip}, ff, kTau, m, &why)) << why;
  return m;
}

/// The watch and what it is fed: counts, contact, the applied commands, the references.
struct Bench {
  EncoderWatchModel m = make_model();
  EncoderWatchState st;
  hal::LegSensors s;
  hal::LegCommands applied;
  std::array<double, 3> v_ref{};
  bool armed = true;
  bool position_controlled = false;  ///< the commands came from a position loop (the breakaway band applies)
  Bench() {
    s.estop_latched = false;
    s.estop_line = false;
    applied.brake = false;
  }
  /// Drives joint j at the PWM whose map speed is v, asking for v.
  void drive(std::size_t j, double v) {
    applied.pwm[j] = feedforward_pwm(m.feedforward[j], v);
    v_ref[j] = v;
  }
  double map_speed(std::size_t j) const { return feedforward_velocity(m.feedforward[j], applied.pwm[j]); }
  EncoderVerdict step() { return encoder_watch_step(m, st, s, applied, v_ref, position_controlled, kDt, armed); }
};

/// The travel of a first-order lag with time constant τ that starts at rest toward the
/// speed v, after t: v (t − τ (1 − e^(−t/τ))).
double lag_travel(double v, double t) { return v * (t - kTau * (1.0 - std::exp(-t / kTau))); }

/// The first tick k ≥ 1 at which `exceeds(k)`, or −1 within `limit` ticks.
template <typename F>
int first_tick(F exceeds, int limit = 10000) {
  for (int k = 1; k <= limit; ++k)
    if (exceeds(k)) return k;
  return -1;
}

/// A drive the watch should accept: the steady speed is the map's (less what a load takes
/// off, at most the allowance), reached through a lag faster than τ_m, with the hip's
/// backlash between its motor and its axle and the encoder on the axle.  Integrated at
/// 1 ms with the lag's exact solution.
struct LiveJoint {
  double res = kScrewRes, backlash = 0.0;
  double tau = 0.03;  // < τ_m
  double v = 0.0, motor = 0.0, axle = 0.0;
  void advance(double v_steady, bool braked, double duration) {
    const int n = static_cast<int>(std::lround(duration / 1e-3));
    for (int i = 0; i < n; ++i) {
      if (braked) {
        v = 0.0;
        continue;
      }
      const double e = std::exp(-1e-3 / tau);
      motor += v_steady * 1e-3 + (v - v_steady) * tau * (1.0 - e);
      v = v_steady + (v - v_steady) * e;
      // The axle follows the motor across the gap: it moves only when pushed.
      if (motor > axle) axle = motor;
      if (motor < axle - backlash) axle = motor + backlash;
    }
  }
  std::int32_t count() const { return static_cast<std::int32_t>(std::floor(axle / res)); }
};

/// Readings of a live joint jittered by up to ±J counts before they are counted: uniform
/// in [−J, J] or, `extreme`, ±J at random (the most toggling at an edge).
struct Jitter {
  double J = 0.0;
  bool extreme = false;
  std::mt19937_64 rng{1};
  std::int32_t read(const LiveJoint& joint) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double x = u(rng);
    const double eta = extreme ? (x < 0.0 ? -J : J) : J * x;
    return static_cast<std::int32_t>(std::floor(joint.axle / joint.res + eta));
  }
};

struct Segment {
  std::array<double, 3> v;       // map speeds [unit/s]
  std::array<double, 3> ask;     // v_ref = ask × v
  std::array<double, 3> loaded;  // true speed = v less this × the load allowance (toward 0)
  bool braked;
  bool contact;
};

/// Runs the three live joints through `segments` (0.8 s each); false at the first verdict.
bool run_live(Bench& b, const Segment* segments, std::size_t n, std::string* verdict) {
  std::array<LiveJoint, 3> joints;
  joints[kHip].res = kHipRes;
  joints[kHip].backlash = kHipBacklash;
  for (LiveJoint& j : joints) j.motor = j.axle = 0.5 * j.res;  // mid-cell
  for (std::size_t j = 0; j < 3; ++j) b.s.counts[j] = joints[j].count();
  b.step();  // primes the counts
  for (std::size_t k = 0; k < n; ++k) {
    const Segment& g = segments[k];
    b.applied.brake = g.braked;
    b.s.foot_contact = g.contact;
    for (std::size_t j = 0; j < 3; ++j) {
      b.drive(j, g.v[j]);
      b.v_ref[j] = g.braked ? 0.0 : g.ask[j] * g.v[j];
    }
    for (int t = 0; t < 80; ++t) {
      for (std::size_t j = 0; j < 3; ++j) {
        const double v_map = b.map_speed(j);
        const double slow = g.loaded[j] * b.m.load_speed[j];
        const double v_true = v_map > 0.0 ? std::fmax(v_map - slow, 0.0) : std::fmin(v_map + slow, 0.0);
        joints[j].advance(v_true, g.braked, kDt);
        b.s.counts[j] = joints[j].count();
      }
      const EncoderVerdict v = b.step();
      if (v.dead()) {
        *verdict = "segment " + std::to_string(k) + " tick " + std::to_string(t) + ": joint " +
                   std::to_string(v.joint) + " rule " + std::to_string(static_cast<int>(v.rule));
        return false;
      }
    }
  }
  return true;
}

TEST(EncoderWatch, ModelTakesTheLoadAllowanceFromTheSpeedTorqueLine) {
  const EncoderWatchModel m = make_model();
  const EncoderWatchConfig c;
  // load × max_speed / max_force: 80 N × 0.08 / 400 N = 16 mm/s; 2 N m × 0.8 / 16 N m = 0.1 rad/s.
  EXPECT_DOUBLE_EQ(m.load_speed[kL1], c.load[kL1] * 0.08 / 400.0);
  EXPECT_DOUBLE_EQ(m.load_speed[kHip], c.load[kHip] * 0.8 / 16.0);
  EncoderWatchConfig bad;
  bad.load[1] = -1.0;
  EncoderWatchModel out;
  std::string why;
  EXPECT_FALSE(make_encoder_watch_model(bad, {ActuatorModel{.counts_per_unit = 1.0}, ActuatorModel{.counts_per_unit = 1.0},
                                              ActuatorModel{.counts_per_unit = 1.0}},
                                        LegFeedforward{{linear_map(1.0), linear_map(1.0), linear_map(1.0)}}, kTau, out,
                                        &why));
  EXPECT_NE(why.find("L2"), std::string::npos) << why;
  EXPECT_NE(why.find("load"), std::string::npos) << why;
}

TEST(EncoderWatch, LiveJointsDrivenThroughReversalsAndStopsNeverFault) {
  // Forward, reverse, slow (the hip at 0.02 rad/s: 155 ms between its edges), braked, fast,
  // reversed again; references at, below and above the map's speed.
  const Segment segments[] = {
      {{0.03, -0.02, 0.15}, {1.0, 1.0, 1.0}, {}, false, false},
      {{-0.04, 0.05, -0.2}, {0.9, 1.1, 0.9}, {}, false, false},
      {{0.005, -0.005, 0.02}, {1.1, 0.9, 1.0}, {}, false, false},
      {{0.02, 0.02, 0.1}, {1.0, 1.0, 1.0}, {}, true, false},
      {{0.08, 0.08, 0.5}, {1.0, 1.0, 1.0}, {}, false, false},
      {{-0.08, -0.015, -0.5}, {1.0, 0.9, 1.1}, {}, false, false},
      {{0.02, 0.02, 0.1}, {1.0, 1.0, 1.0}, {}, false, false},
  };
  Bench b;
  std::string verdict;
  EXPECT_TRUE(run_live(b, segments, std::size(segments), &verdict)) << verdict;
  // With bounds that hold, a live encoder's reach stays below one count (the screws, with
  // an edge every period at these speeds, are never between edges at a tick).
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(b.st.edge_reach_peak[j], 1.0) << kJointNames[j];
  EXPECT_GT(b.st.edge_reach_peak[kHip], 0.5);
}

TEST(EncoderWatch, LoadedLiveJointsSlowedByUpToTheirAllowanceNeverFault) {
  // Feet on the ground: each drive runs slower than its map by up to its whole allowance
  // (the screws by up to 16 mm/s, down to a standstill; the hip by up to 0.1 rad/s).
  const Segment segments[] = {
      {{0.03, 0.02, 0.15}, {1.0, 1.0, 1.0}, {0.5, 1.0, 0.9}, false, true},
      {{-0.03, 0.016, -0.2}, {1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, false, true},  // L2 held by its load
      {{0.01, -0.05, 0.3}, {1.0, 1.0, 1.0}, {1.0, 0.2, 0.5}, false, true},    // L1 held by its load
  };
  Bench b;
  std::string verdict;
  EXPECT_TRUE(run_live(b, segments, std::size(segments), &verdict)) << verdict;
}

TEST(EncoderWatch, FrozenHipCountWhileDrivenFaultsWithinItsEdgeAllowance) {
  // The hip at 0.09 rad/s (edges every 34 ms), then its encoder freezes mid-cell.  The watch
  // allows n·res = 1.2 × 3.1 mrad of motion past the last edge: n·res/v = 41 ms, judged at
  // the 10 ms ticks: the verdict comes at the first tick past that.
  Bench b;
  LiveJoint hip;
  hip.res = kHipRes;
  hip.backlash = kHipBacklash;
  hip.motor = hip.axle = 0.5 * kHipRes;
  const double v = 0.09;
  b.drive(kHip, v);
  b.s.counts[kHip] = hip.count();
  b.step();
  int tick = 0, last_edge = 0;
  std::int32_t frozen = 0;
  bool dead = false;
  EncoderVerdict verdict;
  for (; tick < 400 && !verdict.dead(); ++tick) {
    hip.advance(b.map_speed(kHip), false, kDt);
    if (tick == 200) {
      dead = true;
      frozen = b.s.counts[kHip];
    }
    const std::int32_t c = dead ? frozen : hip.count();
    if (c != b.s.counts[kHip]) last_edge = tick;
    b.s.counts[kHip] = c;
    verdict = b.step();
    ASSERT_TRUE(dead || !verdict.dead()) << "a live hip faulted at tick " << tick;
  }
  ASSERT_TRUE(verdict.dead());
  EXPECT_EQ(verdict.rule, EncoderRule::kEdge);
  EXPECT_EQ(verdict.joint, kHip);
  const double n = EncoderWatchConfig{}.edge_counts[kHip];
  const double allowed = n * kHipRes / v;  // 41.3 ms
  const int expected = static_cast<int>(std::floor(allowed / kDt)) + 1;  // ticks after the last edge
  EXPECT_EQ(tick - 1 - last_edge, expected);
  // The figure: the least travel since the last edge, past the allowance by under a period's.
  EXPECT_GT(verdict.value, n * kHipRes);
  EXPECT_LE(verdict.value, n * kHipRes + v * kDt + 1e-12);
}

TEST(EncoderWatch, FrozenScrewCountFaultsAtTheFirstSilentTick) {
  // A screw at 10 mm/s crosses 91 counts a period: one period without an edge is past the
  // allowance of 20.
  Bench b;
  const double v = 0.01;
  b.drive(kL1, v);
  b.step();
  for (int t = 0; t < 300; ++t) {
    b.s.counts[kL1] += 91;
    ASSERT_FALSE(b.step().dead()) << t;
  }
  const EncoderVerdict verdict = b.step();  // no edge
  ASSERT_TRUE(verdict.dead());
  EXPECT_EQ(verdict.rule, EncoderRule::kEdge);
  EXPECT_EQ(verdict.joint, kL1);
  EXPECT_NEAR(verdict.value, v * kDt, 1e-12);
}

TEST(EncoderWatch, DeadFromThePowerOnTheHipIsAllowedItsBacklashFirst) {
  // No edge yet: the allowance is b + n·res of the least travel, which rises from rest
  // through the lag τ_m.  The first tick k with lag_travel(v, k dt) > b + n·res judges it.
  Bench b;
  const double v = 0.2;
  b.drive(kHip, v);
  b.step();
  const double allowance = kHipBacklash + EncoderWatchConfig{}.edge_counts[kHip] * kHipRes;
  const int expected = first_tick([&](int k) { return lag_travel(v, k * kDt) > allowance; });
  ASSERT_GT(expected, 1);
  for (int k = 1; k < expected; ++k) ASSERT_FALSE(b.step().dead()) << k;
  const EncoderVerdict verdict = b.step();
  ASSERT_TRUE(verdict.dead());
  EXPECT_EQ(verdict.rule, EncoderRule::kEdge);
  EXPECT_NEAR(verdict.value, lag_travel(v, expected * kDt) - kHipBacklash, 1e-9);
}

/// Warms joint j up at map speed v with an edge every tick (the bounds settle on v), then
/// leaves `silent` ticks without an edge; the verdict of the last of them.
EncoderVerdict silence_after_edges(Bench& b, std::size_t j, double v, int silent) {
  b.drive(j, v);
  b.step();
  for (int t = 0; t < 300; ++t) {
    b.s.counts[j] += v > 0.0 ? 1 : -1;
    EXPECT_FALSE(b.step().dead());
  }
  EncoderVerdict last;
  for (int t = 1; t <= silent; ++t) {
    last = b.step();
    if (last.dead() && t < silent) {
      ADD_FAILURE() << "judged after " << t << " of " << silent << " silent ticks";
      return last;
    }
  }
  return last;
}

TEST(EncoderWatch, EdgeAllowanceBoundaryJustUnderAndJustOver) {
  // Four silent periods at speed v past the last edge are 4 v dt of travel; the allowance
  // is n·res.  The speeds that put those four periods 1 % under and 1 % over it (the
  // screw's, 0.55 mm/s, lie inside its breakaway band: the band is set to 0 here, its own
  // rule is tested below):
  EncoderWatchConfig c;
  c.edge_duty_margin = {0.0, 0.0, 0.0};
  for (std::size_t j : {kL1, kHip}) {
    const double res = j == kHip ? kHipRes : kScrewRes;
    const double v_edge = c.edge_counts[j] * res / (4.0 * kDt);
    {
      Bench b;
      b.m = make_model(c);
      const EncoderVerdict v = silence_after_edges(b, j, 0.99 * v_edge, 4);
      EXPECT_FALSE(v.dead()) << kJointNames[j] << ": 1 % under the allowance";
      EXPECT_NEAR(b.st.edge_reach_peak[j], 0.99 * c.edge_counts[j], 1e-6);
      b.s.counts[j] += 1;  // the edge arrives: the next silence starts afresh
      EXPECT_FALSE(b.step().dead());
      EXPECT_FALSE(b.step().dead());
    }
    {
      Bench b;
      b.m = make_model(c);
      const EncoderVerdict v = silence_after_edges(b, j, 1.01 * v_edge, 4);
      ASSERT_TRUE(v.dead()) << kJointNames[j] << ": 1 % over the allowance";
      EXPECT_EQ(v.rule, EncoderRule::kEdge);
      EXPECT_EQ(v.joint, j);
      EXPECT_NEAR(v.value, 4.0 * 1.01 * v_edge * kDt, 1e-9 * res);
    }
  }
}

TEST(EncoderWatch, AScrewStandingStillInsideItsBreakawayBandIsNotJudgedDeadPastItItIs) {
  // A screw driven by its position loop at a PWM 0.05 past its map's dead-zone edge (inside
  // a 0.10 band; the map says 5 mm/s) that stops, live — its own breakaway above the map's —
  // is not judged, however long it stands; the stall rule counts that PWM as not driven
  // either.  With the band at 0 the same stop is judged at the first silent tick past the
  // allowance, at a PWM 0.15 past the edge it is judged with the band too, and so it is
  // under velocity control (a support stroke), where the band does not apply.
  auto stands = [](double pwm_past_edge, double band, bool position_loop = true) {
    EncoderWatchConfig c;
    c.edge_duty_margin = {band, band, 0.0};
    Bench b;
    b.m = make_model(c);
    b.position_controlled = position_loop;
    b.applied.pwm[kL1] = 0.1 + pwm_past_edge;
    b.v_ref[kL1] = b.map_speed(kL1);
    b.step();
    for (int t = 0; t < 50; ++t) {  // creeping: an edge every tick
      b.s.counts[kL1] += 1;
      if (b.step().dead()) return -1;
    }
    for (int t = 1; t <= 200; ++t)  // then still for 2 s, PWM unchanged
      if (b.step().dead()) return t;
    return 0;
  };
  EXPECT_EQ(stands(0.05, 0.10), 0);
  // 5 mm/s is 45 counts a period: past the 20-count allowance in the first silent one.
  EXPECT_EQ(stands(0.05, 0.0), 1);
  EXPECT_EQ(stands(0.15, 0.10), 1);
  EXPECT_EQ(stands(0.05, 0.10, false), 1);
}

TEST(EncoderWatch, ABreakawayBandOutsideZeroToOneDutyIsRefused) {
  for (double band : {-0.01, 1.5, std::nan("")}) {
    EncoderWatchConfig c;
    c.edge_duty_margin[1] = band;
    EncoderWatchModel m;
    std::string why;
    const ActuatorModel screw{.counts_per_unit = 1.0 / kScrewRes, .max_speed = 0.08, .max_force = 400.0};
    LegFeedforward ff;
    ff.joint = {linear_map(0.1), linear_map(0.1), linear_map(1.0)};
    EXPECT_FALSE(make_encoder_watch_model(c, {screw, screw, screw}, ff, kTau, m, &why)) << band;
    EXPECT_NE(why.find("L2: edge_duty_margin must be in [0, 1] duty"), std::string::npos) << why;
  }
}

TEST(EncoderWatch, AReversalIsAllowedTheBacklashAndTheDeceleration) {
  // The hip at +v with an edge every tick, then driven at −v with no edge.  The upper
  // bound runs at v_a = u·v_nl, the speed of the +v PWM u without friction (a joint with a
  // backlash gap may cross it that fast), and falls from there toward −v through τ_m; from
  // the last edge (where it starts one period's travel, v_a dt, past the boundary) its
  // travel after k periods is
  //     s_hi(k) = v_a dt − v k dt + (v_a + v) τ (1 − e^(−k dt/τ)),
  // and the watch allows −s_hi up to b + n·res.  (At 0.09 rad/s the PWM, 0.19, is under the
  // dead zone + duty margin: the stall time does not run, and the stall travel, 1.5 G,
  // would take longer.)
  Bench b;
  const double v = 0.09;
  b.drive(kHip, v);
  b.step();
  for (int t = 0; t < 100; ++t) {
    b.s.counts[kHip] += 1;
    ASSERT_FALSE(b.step().dead());
  }
  const double v_a = std::fmax(v, b.applied.pwm[kHip] * 0.8);  // make_model: the hip's v_nl 0.8 rad/s
  b.drive(kHip, -v);
  const double allowance = kHipBacklash + EncoderWatchConfig{}.edge_counts[kHip] * kHipRes;
  const auto s_hi = [&](int k) {
    return v_a * kDt - v * k * kDt + (v_a + v) * kTau * (1.0 - std::exp(-k * kDt / kTau));
  };
  const int expected = first_tick([&](int k) { return -s_hi(k) > allowance; });
  ASSERT_GT(expected, 1);
  for (int k = 1; k < expected; ++k) ASSERT_FALSE(b.step().dead()) << k << " of " << expected;
  const EncoderVerdict verdict = b.step();
  ASSERT_TRUE(verdict.dead());
  EXPECT_EQ(verdict.rule, EncoderRule::kEdge);
  EXPECT_NEAR(verdict.value, -s_hi(expected) - kHipBacklash, 1e-9);
}

TEST(EncoderWatch, LoadedStalledScrewWithinTheLoadAllowanceNeverFaults) {
  // Foot loaded, L1 held by its load (no edge for 10 s) at a PWM whose map speed is 2 %
  // under the load allowance, 16 mm/s: the least speed is zero, so neither rule has motion
  // to count — although that PWM is above the dead zone + duty margin for the stall time.
  Bench b;
  b.s.foot_contact = true;
  const double allowance = b.m.load_speed[kL1];
  b.drive(kL1, 0.98 * allowance);
  ASSERT_GE(std::fabs(b.applied.pwm[kL1]), 0.1 + EncoderWatchConfig{}.duty_margin);
  b.step();
  for (int t = 0; t < 1000; ++t) ASSERT_FALSE(b.step().dead()) << t;
  EXPECT_EQ(b.st.driven_time[kL1], 0.0);
  EXPECT_EQ(b.st.edge_reach_peak[kL1], 0.0);
}

TEST(EncoderWatch, LoadedStalledScrewPastTheLoadAllowanceFaults) {
  // 2 % over the allowance the least speed is 0.02 × 16 mm/s, reached through τ_m: the
  // verdict comes at the first tick whose least travel exceeds n·res (no edge yet, no
  // backlash on the screw).
  Bench b;
  b.s.foot_contact = true;
  const double allowance = b.m.load_speed[kL1];
  b.drive(kL1, 1.02 * allowance);
  const double v_least = b.map_speed(kL1) - allowance;
  b.step();
  const double n_res = EncoderWatchConfig{}.edge_counts[kL1] * kScrewRes;
  const int expected = first_tick([&](int k) { return lag_travel(v_least, k * kDt) > n_res; });
  ASSERT_GT(expected, 1);
  for (int k = 1; k < expected; ++k) ASSERT_FALSE(b.step().dead()) << k;
  const EncoderVerdict verdict = b.step();
  ASSERT_TRUE(verdict.dead());
  EXPECT_EQ(verdict.rule, EncoderRule::kEdge);
  EXPECT_EQ(verdict.joint, kL1);
  // Unloaded, the same stalled screw is judged at once: its least speed is the map's.
  Bench u;
  u.drive(kL1, 1.02 * allowance);
  u.step();
  const int unloaded = first_tick([&](int k) { return lag_travel(u.map_speed(kL1), k * kDt) > n_res; });
  EXPECT_LT(unloaded, expected);
  for (int k = 1; k < unloaded; ++k) ASSERT_FALSE(u.step().dead()) << k;
  EXPECT_TRUE(u.step().dead());
}

/// A loaded joint held back by a load that takes `deficit(t)` off its map speed `v_map`
/// (more than its allowance), the PWM fixed for 2 s, then wound up to the map speed
/// `v_wound` (what a PI does when its joint lags); the encoder frozen at the wind-up when
/// `dead`.  The ticks from the wind-up to the verdict, −1 for none within 1 s.
struct LoadedCrawl {
  std::size_t j = kHip;
  double v_map = 0.3, load_end = 0.25, v_wound = 0.6;  // [unit/s]
  bool dead = false;
  int run(Bench& b, std::string* fault) const {
    LiveJoint joint;
    if (j == kHip) {
      joint.res = kHipRes;
      joint.backlash = kHipBacklash;
    }
    joint.motor = joint.axle = 0.5 * joint.res;
    b.s.foot_contact = true;
    b.drive(j, v_map);
    b.s.counts[j] = joint.count();
    b.step();
    std::int32_t frozen = 0;
    for (int t = 1; t <= 300; ++t) {
      const bool wound = t > 200;
      if (t == 201) {
        b.drive(j, v_wound);
        frozen = b.s.counts[j];
      }
      // The load builds up over the first second (a 60th of the allowance per hip edge at
      // the crawl), then holds.
      const double load = load_end * std::fmin(t * kDt, 1.0);
      joint.advance(std::fmax(b.map_speed(j) - load, 0.0), false, kDt);
      b.s.counts[j] = dead && wound ? frozen : joint.count();
      const EncoderVerdict v = b.step();
      if (v.dead()) {
        if (fault != nullptr)
          *fault = "tick " + std::to_string(t) + ": joint " + std::to_string(v.joint) + " rule " +
                   std::to_string(static_cast<int>(v.rule));
        return wound ? t - 200 : -(1000 + t);
      }
    }
    return -1;
  }
};

TEST(EncoderWatch, LoadedJointCrawlingUnderALoadPastItsAllowanceIsNotFlagged) {
  // The hip's load takes 0.25 rad/s off its 0.3 rad/s map speed: it crawls at 0.05 rad/s
  // (an edge every 62 ms), 2.5 × past its 0.1 rad/s allowance; then its PI winds the PWM up
  // to a map speed of 0.6 rad/s and it runs at 0.35.  L1 likewise at 30 mm/s, 29.95 mm/s
  // off (crawling at 0.05 mm/s, an edge every 22 ms, 1.9 × past its 16 mm/s allowance),
  // then 60 mm/s.  The load observer
  // takes what the load was seen to take off the map between the edges; the allowance
  // covers only its growth before the next.
  Bench b;
  ASSERT_GT(0.25, 2.0 * b.m.load_speed[kHip]);
  ASSERT_GT(0.02995, 1.5 * b.m.load_speed[kL1]);
  for (const LoadedCrawl c : {LoadedCrawl{}, LoadedCrawl{kL1, 0.03, 0.02995, 0.06}}) {
    Bench fresh;
    std::string fault;
    EXPECT_EQ(c.run(fresh, &fault), -1) << kJointNames[c.j] << ": " << fault;
  }
}

TEST(EncoderWatch, DeadEncoderUnderTheSameLoadedDriveIsFlagged) {
  // The crawls above, the encoder frozen as the PI winds up.  The least speed is then the
  // wound map speed less the observed deficit (≈ the load's 0.25 rad/s, 30 mm/s) and the
  // allowance: about 0.25 rad/s (the hip), 14 mm/s (L1), approached through τ_m = 50 ms from
  // the crawl, so the hip's 1.2 counts (3.7 mrad) take some 50 ms, L1's 20 counts (22 µm)
  // some 20 ms: told within the thesis's 100 ms for both, and not before the least speed
  // with no load at all (the wound map's less the allowance) could have run the allowance.
  const std::size_t joints[] = {kHip, kL1};
  const LoadedCrawl crawls[] = {LoadedCrawl{kHip, 0.3, 0.25, 0.6, true}, LoadedCrawl{kL1, 0.03, 0.02995, 0.06, true}};
  for (std::size_t k = 0; k < 2; ++k) {
    Bench b;
    std::string fault;
    const int ticks = crawls[k].run(b, &fault);
    const std::size_t j = joints[k];
    const double n_res = EncoderWatchConfig{}.edge_counts[j] * b.m.resolution[j];
    const int earliest =
        first_tick([&](int t) { return lag_travel(crawls[k].v_wound - b.m.load_speed[j], t * kDt) > n_res; });
    EXPECT_GE(ticks, earliest) << kJointNames[j] << ": " << fault;
    EXPECT_LE(ticks, 10) << kJointNames[j] << ": " << fault;
    std::printf("%s: told %d ms after the freeze (earliest possible %d ms)\n", kJointNames[j], 10 * ticks,
                10 * earliest);
    EXPECT_NE(fault.find("joint " + std::to_string(j) + " rule 1"), std::string::npos) << fault;
  }
}

/// The stall rule's predicted travel after k driven periods at map speed v: the speed
/// follows v through τ_m (backward Euler, a = dt/(τ_m + dt)), the travel its sum × dt:
///     P(k) = v dt (k − (1 − a)(1 − (1 − a)^k)/a).
double predicted_travel(double v, int k) {
  const double a = kDt / (kTau + kDt);
  return v * kDt * (k - (1.0 - a) * (1.0 - std::pow(1.0 - a, k)) / a);
}

TEST(EncoderWatch, StallRuleJudgesAHipDrivenWhileAskedToHoldAfterTheStallTime) {
  // The controller asks the hip to hold (v_ref 0: the edge watch's least speed is zero)
  // while its PWM drives it at 0.2 rad/s.  G = b + 2 counts = 16.2 mrad; P passes G before
  // the stall time 0.15 s and stays under 1.5 G until after it, so the stall time decides.
  Bench b;
  const EncoderWatchConfig c;
  b.drive(kHip, 0.2);
  b.v_ref[kHip] = 0.0;
  const double G = kHipBacklash + c.margin_counts[kHip] * kHipRes;
  ASSERT_GT(predicted_travel(0.2, 14), G);
  ASSERT_LT(predicted_travel(0.2, 16), c.travel_factor * G);
  b.step();
  int k = 1;
  EncoderVerdict verdict;
  for (; k <= 100 && !(verdict = b.step()).dead(); ++k) {
  }
  ASSERT_TRUE(verdict.dead());
  EXPECT_EQ(verdict.rule, EncoderRule::kStallTime);
  EXPECT_EQ(verdict.joint, kHip);
  // Judged at the first period whose driven time exceeds 0.15 s: 15 or 16 periods of 10 ms
  // (0.15 is not a sum of 0.01 s in binary), never before.
  EXPECT_GT(verdict.value, c.stall_time);
  EXPECT_LE(verdict.value, c.stall_time + kDt + 1e-9);
  EXPECT_GE(k, 15);
  EXPECT_LE(k, 16);
}

TEST(EncoderWatch, StallRuleJudgesByTravelAloneBelowTheDutyMargin) {
  // At |PWM| 0.19, under the dead zone + duty margin (0.2), the driven time never starts;
  // P > 1.5 G alone judges it, at the first period k with P(k) > 1.5 G.
  Bench b;
  const EncoderWatchConfig c;
  b.applied.pwm[kHip] = 0.19;  // 0.09 rad/s on the map
  b.v_ref[kHip] = 0.0;
  const double v = b.map_speed(kHip);
  const double limit = c.travel_factor * (kHipBacklash + c.margin_counts[kHip] * kHipRes);
  const int expected = first_tick([&](int k) { return predicted_travel(v, k) > limit; });
  ASSERT_GT(expected, 1);
  b.step();
  for (int k = 1; k < expected; ++k) ASSERT_FALSE(b.step().dead()) << k << " of " << expected;
  const EncoderVerdict verdict = b.step();
  ASSERT_TRUE(verdict.dead());
  EXPECT_EQ(verdict.rule, EncoderRule::kStallTravel);
  EXPECT_NEAR(verdict.value, predicted_travel(v, expected), 1e-12);
  EXPECT_EQ(b.st.driven_time[kHip], 0.0);
}

TEST(EncoderWatch, BrakedOrEStoppedJointsAreNotJudged) {
  Bench b;
  b.drive(kL1, 0.05);
  b.drive(kHip, 0.3);
  b.step();
  b.applied.brake = true;  // frozen counts, braked: no motion to count
  for (int t = 0; t < 500; ++t) ASSERT_FALSE(b.step().dead()) << t;
  b.applied.brake = false;
  b.s.estop_latched = true;  // the latch brakes whatever the command says
  for (int t = 0; t < 500; ++t) ASSERT_FALSE(b.step().dead()) << t;
  EXPECT_EQ(b.st.travel_lo[kL1], 0.0);
  EXPECT_EQ(b.st.driven_time[kHip], 0.0);
}

TEST(EncoderWatch, UnarmedItKeepsItsPeakButJudgesNothing) {
  Bench b;
  b.armed = false;
  b.drive(kHip, 0.3);
  b.step();
  for (int t = 0; t < 500; ++t) ASSERT_FALSE(b.step().dead()) << t;
  EXPECT_GT(b.st.edge_reach_peak[kHip], EncoderWatchConfig{}.edge_counts[kHip]);
}

/// The default configuration with a reading jitter of J counts on every joint.
EncoderWatchConfig with_jitter(double J) {
  EncoderWatchConfig c;
  c.jitter_counts = {J, J, J};
  return c;
}

/// Drives the three live joints, jittered readings, from rest on a cell boundary: held
/// (PWM 0) for 0.3 s, at +v for 1 s, at −v for 1 s, held again; false at a verdict.
bool run_jittered(Bench& b, Jitter& jitter, const std::array<double, 3>& v, std::string* verdict) {
  std::array<LiveJoint, 3> joints;
  joints[kHip].res = kHipRes;
  joints[kHip].backlash = kHipBacklash;
  for (std::size_t j = 0; j < 3; ++j) b.s.counts[j] = jitter.read(joints[j]);
  b.step();
  const std::array<double, 4> sign{0.0, 1.0, -1.0, 0.0};
  const std::array<int, 4> ticks{30, 100, 100, 30};
  for (std::size_t k = 0; k < sign.size(); ++k) {
    for (std::size_t j = 0; j < 3; ++j) b.drive(j, sign[k] * v[j]);
    for (int t = 0; t < ticks[k]; ++t) {
      for (std::size_t j = 0; j < 3; ++j) {
        joints[j].advance(b.map_speed(j), false, kDt);
        b.s.counts[j] = jitter.read(joints[j]);
      }
      const EncoderVerdict e = b.step();
      if (e.dead()) {
        *verdict = "phase " + std::to_string(k) + " tick " + std::to_string(t) + ": joint " +
                   std::to_string(e.joint) + " rule " + std::to_string(static_cast<int>(e.rule)) + " figure " +
                   std::to_string(e.value);
        return false;
      }
    }
  }
  return true;
}

TEST(EncoderWatch, JitteringLiveEncodersAtEveryJitterAndSpeedNeverFault) {
  // Readings jittered by J = 0, 0.1, …, 1 count (uniform and ±J at random), the model's J
  // the same, at speeds from a hip silent 155 ms between its edges to full
  // speed; 20 seeds each.  The reach a live encoder may show is 1 + 2J counts (the
  // header): its peak stays below that.
  const std::array<std::array<double, 3>, 5> speeds{{{0.002, 0.002, 0.02},
                                                      {0.005, 0.01, 0.05},
                                                      {0.02, 0.01, 0.1},
                                                      {0.05, 0.05, 0.3},
                                                      {0.08, 0.08, 0.8}}};
  for (int tenth = 0; tenth <= 10; ++tenth)
    for (bool extreme : {false, true})
      for (const std::array<double, 3>& v : speeds)
        for (std::uint64_t seed = 1; seed <= 20; ++seed) {
          Jitter jitter{0.1 * tenth, extreme, std::mt19937_64{seed}};
          Bench b;
          b.m = make_model(with_jitter(jitter.J));
          std::string verdict;
          ASSERT_TRUE(run_jittered(b, jitter, v, &verdict))
              << "J " << jitter.J << (extreme ? " (±J)" : "") << " hip speed " << v[kHip] << " seed " << seed << ": "
              << verdict;
          for (std::size_t j = 0; j < 3; ++j)
            EXPECT_LT(b.st.edge_reach_peak[j], 1.0 + 2.0 * jitter.J) << kJointNames[j] << " J " << jitter.J << (extreme ? " (±J)" : "") << " hip speed " << v[kHip] << " seed " << seed;
        }
}

TEST(EncoderWatch, DeadHipAfterJitteringReadingsFaultsWithinItsAllowance) {
  // The hip's readings jittered by J, then its count freezes at its last reading.  From the
  // last restart of the bounds (settled: the least speed is v) the verdict comes at the
  // first tick whose travel v·k·dt is past A·res, A = n·(1 + 2J) — or, when jitter has left
  // the way the joint was pushed unknown, past b + A·res (the gap allowed either way).  That
  // restart is at or before the last edge (a toggle restarts nothing), so the verdict comes
  // at most that long after the last edge; jitter-free, exactly A·res.
  for (double J : {0.0, 0.3, 0.6, 1.0})
    for (double v : {0.09, 0.2, 0.5})
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const EncoderWatchConfig c = with_jitter(J);
        const double A = c.edge_counts[kHip] * (1.0 + 2.0 * J);
        Bench b;
        b.m = make_model(c);
        Jitter jitter{J, false, std::mt19937_64{seed}};
        LiveJoint hip;
        hip.res = kHipRes;
        hip.backlash = kHipBacklash;
        hip.motor = hip.axle = 0.5 * kHipRes;
        b.drive(kHip, v);
        b.s.counts[kHip] = jitter.read(hip);
        b.step();
        int tick = 0, last_edge = 0;
        bool dead = false;
        EncoderVerdict verdict;
        for (; tick < 600 && !verdict.dead(); ++tick) {
          hip.advance(b.map_speed(kHip), false, kDt);
          if (tick == 200) dead = true;
          const std::int32_t reading = dead ? b.s.counts[kHip] : jitter.read(hip);
          if (reading != b.s.counts[kHip]) last_edge = tick;
          b.s.counts[kHip] = reading;
          verdict = b.step();
          ASSERT_TRUE(dead || !verdict.dead()) << "a live hip faulted at tick " << tick << ", J " << J << " v " << v;
        }
        ASSERT_TRUE(verdict.dead()) << "J " << J << " v " << v << " seed " << seed;
        EXPECT_EQ(verdict.rule, EncoderRule::kEdge);
        EXPECT_EQ(verdict.joint, kHip);
        const int earliest = static_cast<int>(std::floor(A * kHipRes / (v * kDt))) + 1;
        const int latest = static_cast<int>(std::floor((kHipBacklash + A * kHipRes) / (v * kDt))) + 1;
        EXPECT_LE(tick - 1 - last_edge, latest) << "J " << J << " v " << v << " seed " << seed;
        if (J == 0.0) {
          EXPECT_EQ(tick - 1 - last_edge, earliest) << "jitter-free: the way is known, v " << v;
        }
      }
}

TEST(EncoderWatch, DetachedEncoderTogglingAtAnEdgeWhileDrivenFaults) {
  // The hip driven at v while its encoder, come loose from the axle, vibrates on one edge:
  // its readings toggle between two cells at random.  A toggle across the boundary of the last edge is no new edge for the bounds, so from the
  // last edge that was one (the first reading of the upper cell) the verdict comes once
  // the least travel passes b + A·res at the latest.
  for (double J : {0.1, 0.5, 1.0})
    for (double v : {0.09, 0.3})
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const EncoderWatchConfig c = with_jitter(J);
        const double A = c.edge_counts[kHip] * (1.0 + 2.0 * J);
        Bench b;
        b.m = make_model(c);
        b.drive(kHip, v);
        std::mt19937_64 rng{seed};
        std::bernoulli_distribution upper(0.5);
        b.s.counts[kHip] = 0;
        b.step();
        // Settles the bounds on v with an edge every tick, up to cell 100.
        for (int t = 1; t <= 100; ++t) {
          b.s.counts[kHip] = t;
          ASSERT_FALSE(b.step().dead());
        }
        const int latest = static_cast<int>(std::floor((kHipBacklash + A * kHipRes) / (v * kDt))) + 1;
        int tick = 1;
        EncoderVerdict verdict;
        for (; tick <= latest && !verdict.dead(); ++tick) {
          b.s.counts[kHip] = upper(rng) ? 100 : 99;
          verdict = b.step();
        }
        ASSERT_TRUE(verdict.dead()) << "J " << J << " v " << v << " seed " << seed << ": not told in " << latest
                                    << " ticks";
        EXPECT_EQ(verdict.rule, EncoderRule::kEdge);
        EXPECT_EQ(verdict.joint, kHip);
      }
}

}  // namespace
}  // namespace hexplorer::control
