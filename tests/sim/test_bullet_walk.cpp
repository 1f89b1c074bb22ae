// The Bullet backend (sim/bullet/bullet_simulation.hpp): the brain and six leg nodes run
// unchanged on the physics (BulletLegHardware over the plant's drive models and the
// btMultiBody).  Physics 1 kHz, legs 100 Hz, brain 10 Hz.
//  (a) after homing on the stand, lowering and settling, the robot stands at the height
//      the commanded support height and the foot springs predict;
//  (b) a short forward walk moves the body forward at the filtered command without a fall;
//  (c) the same seed gives bit-identical runs (and another seed does not);
//  (d) a foot pushed off the ground opens its contact switch and its leg searches down
//      for the ground; the push rolls the robot onto three feet and the brain halts on
//      the lost support;
//  (f) a robot tipped over by a hand is detected as fallen: when and why;
//  (e) the thesis's failure (§5.4): leg 5's hip encoder dies in support mid-walk → the
//      brain halts naming leg 5, every motor brakes, and the robot stays standing; the
//      same for its L1 encoder;
//  (g) the reference walk: forward at 0.01 m/s for 60 s (three seeds): within 10 % of the
//      command, no fall, no halt, support-foot slip ≤ 2 mm per step on average;
//  (h) pure rotation (0.15 rad/s asked) for 30 s and crab walks on six headings for 20 s:
//      no fall, no halt, S_M > 0 throughout.
// (b) walks 3 s and also asserts that transfer feet leave the ground (step, not shuffle).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bullet_fixture.hpp"
#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/sim/walk_metrics.hpp"
#include "shipped_model.hpp"
#include "app_runner.hpp"
#include "temp_files.hpp"

namespace {

using hexplorer::kLegSlots;
using hexplorer::LegNumber;
using hexplorer::LegSlot;
using hexplorer::RobotModel;
using hexplorer::gait::BodyInputs;
using hexplorer::bullet::BulletSimulation;
using hexplorer::bullet::BulletSimulationConfig;
using hexplorer::sim::TelemetryRow;
namespace control = hexplorer::control;

const RobotModel& robot() { return hexplorer::test::shipped_robot(); }

/// The walks below are the thesis's gait at U_max = 2.5 cm/s: the three stages and a 40 mm
/// step (GaitConfig's defaults), not the physics defaults (U_max 5 cm/s, the overlapped
/// transfer: test_bullet_transfer.cpp).  At 5 cm/s their 1 cm/s commands have β = 0.83,
/// whose 5-leg phases leave the foot opposite the transfer leg below its contact switch's
/// load mid-support ("foot contact lost in support"; docs/simulation.md, "Limits").
BulletSimulationConfig config(std::uint64_t seed = 1) {
  BulletSimulationConfig c;
  c.gait = hexplorer::gait::GaitConfig{};
  c.u_max = 0.025;
  c.plant.seed = seed;
  c.homing_telemetry = false;
  return c;
}

/// Runs the walk for `seconds` with a constant command; every row to `rows`.
void walk(BulletSimulation& sim, const BodyInputs& cmd, double seconds, std::vector<TelemetryRow>& rows) {
  while (sim.time() < seconds - 1e-9 && !sim.halt().halted)
    sim.gait_tick(cmd, [&](const TelemetryRow& r) { rows.push_back(r); });
}

TEST(BulletWalk, StandsAtTheCommandedHeightAfterHoming) {
  BulletSimulation sim;
  ASSERT_TRUE(hexplorer::test::brought_up(sim, config()));  // random power-on pose: full homing
  EXPECT_GT(sim.homing_time(), 6 * 10.0);  // six legs, each ≥ two hip sweeps of 60° at 0.1 rad/s
  std::vector<TelemetryRow> rows;
  walk(sim, BodyInputs{}, 2.0, rows);
  ASSERT_FALSE(sim.halt().halted) << sim.halt().reason;
  ASSERT_FALSE(rows.empty());
  const TelemetryRow& first = rows.front();
  const TelemetryRow& last = rows.back();
  // The height loop holds each foot at y_support in its leg frame (FK of the drives); the
  // body then sits higher by the foot radius and the spring's extension under its share of
  // the weight.  1.5 mm: ±0.8 mm of spring for a ±15 % unequal share of six statically
  // indeterminate legs (2.5 N/mm), plus the contact's sub-millimetre penetration.
  const double expected = sim.expected_standing_height();
  std::printf("standing: body %.4f m, expected %.4f m (-y_support %.4f)\n", last.body_y, expected,
              -hexplorer::gait::GaitConfig{}.y_support);
  EXPECT_NEAR(last.body_y, expected, 1.5e-3);
  EXPECT_LT(sim.world().body().tilt, 0.5 * 3.14159265358979 / 180.0);
  for (LegSlot i : kLegSlots) EXPECT_TRUE(last.legs[i.index()].contact) << "leg " << i.number().value();
  // Standing still: no creep (friction anchors) and no sinking.
  EXPECT_LT(std::hypot(last.body_x - first.body_x, last.body_z - first.body_z), 1e-3);
  EXPECT_NEAR(last.body_y, first.body_y, 1e-3);
  EXPECT_FALSE(sim.fell());
}

// Homing on the stand without dynamics (the default) is a shortcut: it must stand the
// robot where homing with the dynamics running does.  0.5 mm: the hanging legs' weight
// loads the drives only in the dynamic run (a few newtons against 12–40 N of friction).
TEST(BulletWalk, KinematicStandShortcutStandsLikeTheDynamicStand) {
  TelemetryRow rows[2];
  double bring_up[2];
  for (int k = 0; k < 2; ++k) {
    BulletSimulation sim;
    BulletSimulationConfig c = hexplorer::test::from_home(config());
    c.kinematic_stand = k == 0;
    ASSERT_TRUE(hexplorer::test::brought_up(sim, c));
    rows[k] = sim.last_row();
    bring_up[k] = sim.bring_up_time();
  }
  EXPECT_NEAR(rows[0].body_y, rows[1].body_y, 5e-4);
  EXPECT_NEAR(rows[0].body_x, rows[1].body_x, 5e-4);
  EXPECT_NEAR(rows[0].body_z, rows[1].body_z, 5e-4);
  EXPECT_NEAR(bring_up[0], bring_up[1], 1.0);  // homing takes as long (within a second)
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(rows[0].legs[i].L1, rows[1].legs[i].L1, 5e-4) << "leg " << i + 1;
    EXPECT_NEAR(rows[0].legs[i].L2, rows[1].legs[i].L2, 5e-4) << "leg " << i + 1;
    EXPECT_NEAR(rows[0].legs[i].theta3, rows[1].legs[i].theta3, 0.01) << "leg " << i + 1;
  }
}

TEST(BulletWalk, ShortForwardWalkMovesTheBodyForwardWithoutFalling) {
  BulletSimulation sim;
  ASSERT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home(config())));  // shorter homing
  const double h0 = sim.last_row().body_y;
  std::vector<TelemetryRow> rows;
  walk(sim, BodyInputs{0.01, 0.0, 0.0, 0.0}, 3.0, rows);
  ASSERT_FALSE(sim.halt().halted) << sim.halt().reason;
  ASSERT_FALSE(sim.fell()) << sim.fall_reason();
  // The brain's filtered command integrated over the walk: where an ideal body would be.
  double ideal = 0.0, h_min = 1.0, h_max = 0.0;
  int min_contacts = 6, transfers = 0;
  double lift = 0.0;  // the highest a transfer foot's sphere rose off the ground [m]
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ideal += rows[k].cmd_vx * (rows[k].t - rows[k - 1].t);
    h_min = std::min(h_min, rows[k].body_y);
    h_max = std::max(h_max, rows[k].body_y);
    int n = 0;
    for (const auto& l : rows[k].legs) n += l.contact ? 1 : 0;
    min_contacts = std::min(min_contacts, n);
    for (std::size_t i = 0; i < 6; ++i) {
      transfers += rows[k - 1].legs[i].support && !rows[k].legs[i].support;
      if (!rows[k].legs[i].support) lift = std::max(lift, rows[k].legs[i].foot_W.y());
    }
  }
  const TelemetryRow& a = rows.front();
  const TelemetryRow& b = rows.back();
  const double dx = b.body_x - a.body_x;
  std::printf("walk: dx %.4f m, ideal %.4f m, dz %.4f m, yaw %.4f rad, height %.4f..%.4f, min contacts %d, "
              "lift-offs %d, highest transfer foot %.1f mm\n",
              dx, ideal, b.body_z - a.body_z, b.body_yaw - a.body_yaw, h_min, h_max, min_contacts, transfers,
              1e3 * lift);
  ASSERT_GT(ideal, 0.01);  // the command did get through the filter
  EXPECT_GT(transfers, 3);  // the legs stepped
  // The feet step, not shuffle: 10 mm is 3.5× the highest foot of a transfer re-anchored
  // on the measured foot (2.8 mm, docs/tuning.md) and a third of the 28 mm measured (the
  // plan lifts the kinematic foot 40 mm, of which ≈ 3.6 mm only extends the loaded spring).
  EXPECT_GT(lift, 0.010);
  // Forward within 20 % of the ideal (feet slip a little, the height loop bobs); sideways
  // and yaw drift small; the body stays within 5 mm of its standing height.
  EXPECT_NEAR(dx, ideal, 0.2 * ideal);
  EXPECT_LT(std::abs(b.body_z - a.body_z), 3e-3);
  EXPECT_LT(std::abs(b.body_yaw - a.body_yaw), 0.01);
  EXPECT_GT(h_min, h0 - 5e-3);
  EXPECT_LT(h_max, h0 + 5e-3);
  EXPECT_GE(min_contacts, 3);
}

std::vector<TelemetryRow> run(std::uint64_t seed) {
  BulletSimulation sim;
  EXPECT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home(config(seed))));
  std::vector<TelemetryRow> rows;
  walk(sim, BodyInputs{0.01, 0.0, 0.0, 0.0}, 1.5, rows);
  return rows;
}

TEST(BulletWalk, DeterministicForAFixedSeed) {
  const std::vector<TelemetryRow> a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  bool differs_from_other_seed = c.size() != a.size();
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t, b[k].t);
    EXPECT_EQ(a[k].body_x, b[k].body_x) << "row " << k;
    EXPECT_EQ(a[k].body_y, b[k].body_y) << "row " << k;
    EXPECT_EQ(a[k].body_yaw, b[k].body_yaw) << "row " << k;
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(a[k].legs[i].foot_W, b[k].legs[i].foot_W) << "row " << k << " leg " << i + 1;
      EXPECT_EQ(a[k].legs[i].pwm, b[k].legs[i].pwm) << "row " << k << " leg " << i + 1;
    }
    if (!differs_from_other_seed && k < c.size())
      differs_from_other_seed = a[k].body_x != c[k].body_x || a[k].legs[0].pwm != c[k].legs[0].pwm;
  }
  // The comparison can fail: another seed (other drive parameters) gives another run.
  EXPECT_TRUE(differs_from_other_seed);
}

TEST(BulletWalk, FootPushedOffItsSupportSearchesThenTheBrainHaltsOnTheLostSupport) {
  BulletSimulation sim;
  ASSERT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home(config())));
  std::vector<TelemetryRow> rows;
  walk(sim, BodyInputs{}, 0.5, rows);
  ASSERT_FALSE(sim.halt().halted) << sim.halt().reason;
  for (const auto& l : sim.last_row().legs) ASSERT_TRUE(l.contact);
  // A hand lifts leg 1 by its shank with 40 N: its foot's share of the weight is ≈ 14 N,
  // so the foot unloads, its spring extends and its contact switch opens; held on, the
  // hand rolls the robot about the edge of feet 3 and 5 (feet 2 and 6 leave the ground).
  const LegSlot leg1 = LegNumber(1).slot();
  const double t_push = sim.time();
  sim.world().set_leg_push(leg1, Eigen::Vector3d(0.0, 40.0, 0.0));
  double t_open = -1.0;
  walk(sim, BodyInputs{}, t_push + 1.0, rows);
  for (const TelemetryRow& r : rows)
    if (r.t > t_push && t_open < 0.0 && !r.legs[leg1.index()].contact) t_open = r.t;
  const double depth = sim.leg(LegNumber(1)).state().search_depth;
  std::printf("contact opened %.3f s after the push; leg 1 searched %.1f mm; halt %.3f s after the push: %s\n",
              t_open - t_push, 1e3 * depth, sim.halt().time - t_push, sim.halt().reason.c_str());
  ASSERT_GT(t_open, 0.0) << "foot 1's contact switch never opened";
  EXPECT_LT(t_open - t_push, 0.05);  // the spring extends its last millimetre within a few steps
  EXPECT_LT(sim.world().spring_force(leg1), 1.0 + robot().legs[leg1.index()].foot.preload);  // unloaded: spring at its stop
  // Leg 1 searches down for the ground (leg_ground_search.hpp) — its foot is not down
  // meanwhile — and the brain halts on the lost support (feet 3, 4, 5 alone, the body axis
  // outside them), naming no leg, before leg 1's search runs out.
  EXPECT_GT(depth, 0.0);
  EXPECT_LT(depth, control::LegNodeConfig{}.contact_search_depth);
  ASSERT_TRUE(sim.halt().halted);
  EXPECT_EQ(sim.halt().leg, 0) << sim.halt().reason;
  EXPECT_NE(sim.halt().reason.find(control::to_string(control::FaultReason::kSupportLost)), std::string::npos)
      << sim.halt().reason;
  EXPECT_FALSE(sim.fell()) << sim.fall_reason();
}

TEST(BulletWalk, TippedOverRobotIsDetectedAsFallen) {
  BulletSimulation sim;
  const BulletSimulationConfig c = hexplorer::test::from_home(config());
  ASSERT_TRUE(hexplorer::test::brought_up(sim, c));
  std::vector<TelemetryRow> rows;
  walk(sim, BodyInputs{}, 0.5, rows);
  ASSERT_FALSE(sim.fell());
  // Lifting leg 1 with 150 N tips the robot over the edge between feet 2 and 6 (≈ 90 N
  // would balance it).
  const double t_push = sim.time();
  sim.world().set_leg_push(LegNumber(1).slot(), Eigen::Vector3d(0.0, 150.0, 0.0));
  while (sim.time() < t_push + 2.0 && !sim.fell())
    sim.gait_tick(BodyInputs{}, [&](const TelemetryRow& r) { rows.push_back(r); });
  ASSERT_TRUE(sim.fell()) << "tilt " << sim.world().body().tilt;
  std::printf("fell %.3f s after the push: %s\n", sim.fall_time() - t_push, sim.fall_reason().c_str());
  EXPECT_GT(sim.fall_time(), t_push);
  EXPECT_LT(sim.fall_time(), t_push + 1.0);
  EXPECT_NE(sim.fall_reason().find("tilt"), std::string::npos) << sim.fall_reason();
  // The run is halted; its first cause may be leg 1's lost contact (the brain's halt comes
  // first when the tipping leg's contact opens before the tilt passes 20°).  The fall is
  // reported on its own either way.
  EXPECT_TRUE(sim.halt().halted);
  EXPECT_GT(sim.world().body().tilt, c.fall_tilt);
}

/// Leg 5's `kind` encoder dies while leg 5 supports at φ_S in (lo, hi), reached by
/// `by` seconds, walking forward at 1 cm/s from the home pose; then 3 s more (after a halt
/// the nodes brake and the physics runs on).
struct EncoderDeath {
  BulletSimulation sim;
  std::vector<TelemetryRow> rows;
  double t_inject = 0.0, h_before = 0.0;
};
void kill_leg5_encoder_in_support(EncoderDeath& d, hexplorer::sim::PlantFaultKind kind, double lo, double hi,
                                  double by) {
  ASSERT_TRUE(hexplorer::test::brought_up(d.sim, hexplorer::test::from_home(config())));
  const BodyInputs cmd{0.01, 0.0, 0.0, 0.0};
  const auto sink = [&](const TelemetryRow& r) { d.rows.push_back(r); };
  walk(d.sim, cmd, 1.0, d.rows);
  const auto in_support = [&] {
    const control::LegNodeState& s = d.sim.leg(LegNumber(5)).state();
    return s.gait.phase.support && s.motion.support && s.gait.phase.phi_S > lo && s.gait.phase.phi_S < hi;
  };
  while (!in_support() && d.sim.time() < by && !d.sim.halt().halted) d.sim.gait_tick(cmd, sink);
  ASSERT_FALSE(d.sim.halt().halted) << d.sim.halt().reason;
  ASSERT_TRUE(in_support()) << "leg 5 never in mid-support by " << by << " s";
  d.t_inject = d.sim.time();
  d.h_before = d.sim.last_row().body_y;
  d.sim.inject(hexplorer::sim::PlantFault{d.t_inject, LegNumber(5), kind});
  walk(d.sim, cmd, d.t_inject + 3.0, d.rows);
  while (d.sim.time() < d.t_inject + 3.0) d.sim.gait_tick(cmd, sink);
}

/// What both dead-encoder walks must end in: halted by leg 5's encoder fault, not fallen,
/// every motor braked, standing where it stopped (within 5 mm of the height before the
/// fault, level).
void expect_leg5_encoder_halt_standing(const EncoderDeath& d) {
  const BulletSimulation& sim = d.sim;
  ASSERT_TRUE(sim.halt().halted);
  EXPECT_EQ(sim.halt().leg, 5) << sim.halt().reason;
  EXPECT_NE(sim.halt().reason.find("encoder"), std::string::npos) << sim.halt().reason;
  EXPECT_FALSE(sim.fell()) << sim.fall_reason();
  for (const auto& l : d.rows.back().legs) EXPECT_TRUE(l.brake);
  EXPECT_NEAR(d.rows.back().body_y, d.h_before, 5e-3);
  EXPECT_LT(sim.world().body().tilt, 2.0 * 3.14159265358979 / 180.0);
}

TEST(BulletWalk, LegFiveHipEncoderDiesInSupportRobotHaltsAndStaysStanding) {
  EncoderDeath d;
  kill_leg5_encoder_in_support(d, hexplorer::sim::PlantFaultKind::kHipEncoder, 0.1, 0.6, 3.5);
  if (HasFatalFailure()) return;
  expect_leg5_encoder_halt_standing(d);
  if (HasFatalFailure()) return;
  BulletSimulation& sim = d.sim;
  const TelemetryRow& last = d.rows.back();
  const double t_inject = d.t_inject, h_before = d.h_before;
  int contacts = 0;
  for (const auto& l : last.legs) contacts += l.contact ? 1 : 0;
  EXPECT_GE(contacts, 3);
  std::printf("halt %.2f s after the fault, all braked %.2f s after it: %s; height %.4f -> %.4f, %d feet down\n",
              sim.halt().time - t_inject, sim.all_braked_time() - t_inject, sim.halt().reason.c_str(), h_before,
              last.body_y, contacts);
  // Latency.  Leg 5 is loaded (its foot on the ground), so its watch allows for the largest
  // load the hip may carry (LegNodeConfig::edge_watch_load: a loaded self-locking hip
  // stalls with a live encoder at a PWM its map says moves it) and tells the dead encoder
  // once the PI has wound the PWM past that: measured 100–130 ms to the halt over faults
  // at 1.9–3.5 s and two seeds (the other allowances tried: docs/tuning.md).  The plant's
  // ≤ 100 ms (test_brain_node, legs swimming) is for an unloaded leg.
  EXPECT_LE(sim.all_braked_time() - t_inject, 0.15);
}

// A dead screw encoder in a loaded support leg is still told, later than a hip's: leg 5's
// L1 encoder freezes in mid-support.  A support screw runs at ≤ 2 mm/s, and the watch of a
// loaded leg waits until the PWM beats the largest load the screw may carry (80 N, 16 mm/s
// of map speed): measured 240–570 ms from the freeze to all 18 motors braked (φ_S
// 0.05–0.8, seeds 1 and 2; this case 0.48 s, the edge watch), against 80–150 ms with the
// 100-count allowance this backend used before, which also faulted live screws.  The
// robot stays standing.
TEST(BulletWalk, LegFiveScrewEncoderDiesInSupportRobotHaltsAndStaysStanding) {
  EncoderDeath d;
  kill_leg5_encoder_in_support(d, hexplorer::sim::PlantFaultKind::kScrewEncoder, 0.3, 0.6, 6.0);
  if (HasFatalFailure()) return;
  expect_leg5_encoder_halt_standing(d);
  if (HasFatalFailure()) return;
  const BulletSimulation& sim = d.sim;
  EXPECT_NE(sim.halt().reason.find("L1"), std::string::npos) << sim.halt().reason;
  const double braked = sim.all_braked_time() - d.t_inject;
  std::printf("L1 encoder frozen at %.2f s: all braked %.2f s later: %s; height %.4f -> %.4f\n", d.t_inject, braked,
              sim.halt().reason.c_str(), d.h_before, d.rows.back().body_y);
  EXPECT_LE(braked, 0.8);
}

/// What a walk on the physics did, from its telemetry.
struct WalkSummary {
  double ideal_x = 0.0, ideal_z = 0.0, ideal_yaw = 0.0;  ///< the filtered command integrated
  double dx = 0.0, dz = 0.0, dyaw = 0.0;                 ///< the body's displacement in {W}
  double min_margin = 1e9;                               ///< S_M over every row
  double slip_sum = 0.0, slip_max = 0.0;                 ///< per support phase [m]
  int steps = 0;                                         ///< completed support phases
  double mean_slip() const { return steps > 0 ? slip_sum / steps : 0.0; }
};

/// Support-foot slip: for each support phase of each leg that ends within the run, the
/// largest horizontal drift in {W} of the foot's lowest point, over the rows of the phase
/// with the contact switch closed, from the first of them.  (It includes the 15 mm sphere's
/// rolling as the strut tilts over the stroke, so it over-states the slip a little.)  The
/// report's `mean_support_slip_m` (walk_metrics.hpp) counts a stance from touch-down to the
/// switch opening whatever the gait calls the leg, so it also holds the drag of the lift's
/// first millimetres, while the transfer holds x, z in {L} and the spring still touches.
WalkSummary summarize(const std::vector<TelemetryRow>& rows) {
  WalkSummary w;
  std::array<bool, 6> in{};
  std::array<bool, 6> down{};
  std::array<Eigen::Vector3d, 6> first{};
  std::array<double, 6> drift{};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const TelemetryRow& r = rows[k];
    w.min_margin = std::min(w.min_margin, r.stability_margin);
    if (k > 0) {
      const double dt = r.t - rows[k - 1].t;
      w.ideal_yaw += r.cmd_wy * dt;
      // The command is in {B}: integrate it along the body's heading.
      const double c = std::cos(r.body_yaw), sn = std::sin(r.body_yaw);
      w.ideal_x += (c * r.cmd_vx + sn * r.cmd_vz) * dt;
      w.ideal_z += (-sn * r.cmd_vx + c * r.cmd_vz) * dt;
    }
    for (std::size_t i = 0; i < 6; ++i) {
      const hexplorer::sim::LegTelemetry& l = r.legs[i];
      if (l.support && !in[i]) down[i] = false;
      if (l.support && l.contact) {
        if (!down[i]) {
          first[i] = l.foot_W;
          drift[i] = 0.0;
        }
        down[i] = true;
        drift[i] = std::max(drift[i], std::hypot(l.foot_W.x() - first[i].x(), l.foot_W.z() - first[i].z()));
      }
      if (!l.support && in[i] && down[i]) {
        const double h = drift[i];
        w.slip_sum += h;
        w.slip_max = std::max(w.slip_max, h);
        ++w.steps;
      }
      in[i] = l.support;
    }
  }
  if (!rows.empty()) {
    w.dx = rows.back().body_x - rows.front().body_x;
    w.dz = rows.back().body_z - rows.front().body_z;
    w.dyaw = rows.back().body_yaw - rows.front().body_yaw;
  }
  return w;
}

// The reference walk: forward at 0.01 m/s for 60 s simulated on the physics, three plants
// (seeds), each from its bring-up from the home pose.  Measured, seeds 1–10
// (docs/simulation.md): every walk the whole 60 s, 0.6115–0.6273 m (the command: 0.6 m;
// 1.027–1.053 of its filtered form), |dz| ≤ 6.4 mm, |yaw| ≤ 0.013 rad, S_M 0.382–0.416,
// 50–52 steps, support-foot slip 1.58–1.99 mm per step on average (seeds 1–3: 1.58–1.76 mm).
// Bounds: the measured range widened by about its spread; the slip's 2 mm is the aim
// (docs/tuning.md).  What the leg node's support range guard and late touch-down are for:
// docs/tuning.md.  Wall time ≈ 4 s a seed on this machine.
TEST(BulletWalk, SixtySecondsForwardWalksItsMeasuredDistanceStraightWithMarginAndLittleSlip) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    BulletSimulation sim;
    ASSERT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home(config(seed))));  // shorter homing
    std::vector<TelemetryRow> rows;
    walk(sim, BodyInputs{0.01, 0.0, 0.0, 0.0}, 60.0, rows);
    const WalkSummary w = summarize(rows);
    hexplorer::sim::WalkMetricsAccumulator report;  // the app's figures, for comparison
    for (const TelemetryRow& r : rows) report.add(r);
    const hexplorer::sim::WalkMetrics rm = report.result();
    std::printf("seed %d: %.1f s, dx %.4f m (command 0.6000, filtered %.4f), dz %.4f, yaw %.4f rad, min S_M %.3f, "
                "%d steps, slip mean %.2f mm, max %.2f mm (report, touch-down to switch open: %d stances, mean "
                "%.2f mm)%s%s\n",
                static_cast<int>(seed), sim.time(), w.dx, w.ideal_x, w.dz, w.dyaw, w.min_margin, w.steps,
                1e3 * w.mean_slip(), 1e3 * w.slip_max, rm.support_phases, 1e3 * rm.mean_support_slip,
                sim.halt().halted ? "; halted: " : "", sim.halt().reason.c_str());
    ASSERT_FALSE(sim.fell()) << "seed " << seed << ": " << sim.fall_reason();
    ASSERT_FALSE(sim.halt().halted) << "seed " << seed << ": " << sim.halt().reason;
    EXPECT_NEAR(sim.time(), 60.0, 1e-6);
    EXPECT_NEAR(w.dx, 0.6195, 0.016) << "seed " << seed;              // 0.6115–0.6273 m
    EXPECT_NEAR(w.dx / w.ideal_x, 1.040, 0.026) << "seed " << seed;   // 1.027–1.053
    EXPECT_LT(std::abs(w.dz), 0.013) << "seed " << seed;              // ≤ 6.4 mm
    EXPECT_LT(std::abs(w.dyaw), 0.027) << "seed " << seed;            // ≤ 0.0132 rad
    EXPECT_GT(w.min_margin, 0.31) << "seed " << seed;                 // 0.382–0.416
    EXPECT_GE(w.steps, 48) << "seed " << seed;                        // 50–52: every leg 8–9 times
    EXPECT_LE(w.mean_slip(), 2e-3) << "seed " << seed;                // 1.58–1.99 mm
  }
}

// Pure rotation at 0.15 rad/s (the brain scales it to what U_max allows: |ω| r_max ≤ U_max)
// for 30 s, and crab walks at 1 cm/s on six headings (0°, 60°, …, 300° from x_B) for 20 s:
// no fall, no halt, the body turning / moving the way it was told.  Measured (rotation:
// seeds 1–6; crab: seeds 1–3, each heading; docs/simulation.md): rotation 0.977–0.985 of the
// filtered command, drift ≤ 1.7 mm, S_M 0.399–0.404; crab 1.014–1.055 of the filtered
// distance, heading within 0.63°, S_M 0.370–0.412.  Bounds: about twice the spread.
TEST(BulletWalk, RotationInPlaceTurnsItsMeasuredShareOfTheCommandWithoutDrift) {
  for (std::uint64_t seed : {1u, 2u}) {
    BulletSimulation sim;
    ASSERT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home(config(seed))));
    std::vector<TelemetryRow> rows;
    walk(sim, BodyInputs{0.0, 0.0, 0.15, 0.0}, 30.0, rows);
    const WalkSummary w = summarize(rows);
    std::printf("seed %d rotation: %.1f s, yaw %.4f rad (filtered command %.4f), drift %.4f m, min S_M %.3f, %d steps, "
                "slip mean %.2f mm%s%s\n",
                static_cast<int>(seed), sim.time(), w.dyaw, w.ideal_yaw, std::hypot(w.dx, w.dz), w.min_margin,
                w.steps, 1e3 * w.mean_slip(), sim.halt().halted ? "; halted: " : "", sim.halt().reason.c_str());
    ASSERT_FALSE(sim.fell()) << sim.fall_reason();
    ASSERT_FALSE(sim.halt().halted) << sim.halt().reason;
    EXPECT_GT(w.min_margin, 0.389);  // 0.399–0.404
    ASSERT_GT(w.ideal_yaw, 0.5);
    EXPECT_NEAR(w.dyaw / w.ideal_yaw, 1.004, 0.004);  // 1.0040–1.0045
    EXPECT_LT(std::hypot(w.dx, w.dz), 0.0035);         // in place: ≤ 1.7 mm
  }
}

TEST(BulletWalk, CrabAtSixHeadingsWalksItsMeasuredDistanceOnItsHeading) {
  for (int k = 0; k < 6; ++k) {
    const double heading = k * 3.14159265358979 / 3.0;
    const BodyInputs cmd{0.01 * std::cos(heading), 0.01 * std::sin(heading), 0.0, 0.0};
    BulletSimulation sim;
    ASSERT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home(config(1))));
    std::vector<TelemetryRow> rows;
    walk(sim, cmd, 20.0, rows);
    const WalkSummary w = summarize(rows);
    const double moved = std::hypot(w.dx, w.dz), ideal = std::hypot(w.ideal_x, w.ideal_z);
    // Heading of the displacement against the command's, in {W} (the body barely turns).
    const double err = std::remainder(std::atan2(w.dz, w.dx) - std::atan2(w.ideal_z, w.ideal_x), 2.0 * 3.14159265358979);
    std::printf("crab %3d deg: %.1f s, moved %.4f m (filtered command %.4f) at %+.1f deg off, yaw %.4f, min S_M %.3f, "
                "slip mean %.2f mm%s%s\n",
                60 * k, sim.time(), moved, ideal, err * 180.0 / 3.14159265358979, w.dyaw, w.min_margin,
                1e3 * w.mean_slip(), sim.halt().halted ? "; halted: " : "", sim.halt().reason.c_str());
    ASSERT_FALSE(sim.fell()) << 60 * k << " deg: " << sim.fall_reason();
    ASSERT_FALSE(sim.halt().halted) << 60 * k << " deg: " << sim.halt().reason;
    EXPECT_GT(w.min_margin, 0.29) << 60 * k << " deg";  // 0.370–0.412
    ASSERT_GT(ideal, 0.1);
    EXPECT_NEAR(moved / ideal, 1.035, 0.041) << 60 * k << " deg";                   // 1.014–1.055
    EXPECT_LT(std::abs(err), 1.3 * 3.14159265358979 / 180.0) << 60 * k << " deg";  // ≤ 0.63°
  }
}

// Back and forth on the physics, ±2 cm/s for 0.9 s each way (a quarter gait cycle at that
// speed) for 30 s, with Orin's signed period (GaitConfig::signed_period): the reversed
// cycles retrace their transfers and supports (docs/gait.md).  Measured, seed 1: S_M ≥ 0.368,
// three feet down at least, slip 0.35 mm mean over 6 completed supports (the report's
// touch-down-to-switch-open figure: 1.1 mm); the unsigned gait under the same command, for
// scale: S_M 0.022, report slip 2.5 mm.  Wall time ≈ 3 s.
TEST(BulletWalk, BackAndForthWithTheSignedPeriodRetracesWithoutFallOrHalt) {
  BulletSimulation sim;
  BulletSimulationConfig c = hexplorer::test::from_home(config(1));
  c.gait.signed_period = true;
  ASSERT_TRUE(hexplorer::test::brought_up(sim, c));
  std::vector<TelemetryRow> rows;
  const double t0 = sim.time();
  double phi_min = sim.phi(), phi_max = sim.phi();
  while (sim.time() < t0 + 30.0 - 1e-9 && !sim.halt().halted) {
    const long n = std::lround(std::floor((sim.time() - t0 + 1e-9) / 0.9));
    sim.gait_tick(BodyInputs{n % 2 == 0 ? 0.02 : -0.02, 0.0, 0.0, 0.0},
                  [&](const TelemetryRow& r) { rows.push_back(r); });
    phi_min = std::min(phi_min, sim.phi());
    phi_max = std::max(phi_max, sim.phi());
  }
  const WalkSummary w = summarize(rows);
  int min_feet = 6;
  for (const TelemetryRow& r : rows) {
    int feet = 0;
    for (const auto& l : r.legs) feet += l.contact ? 1 : 0;
    min_feet = std::min(min_feet, feet);
  }
  std::printf("signed back and forth: %.1f s, phi %.3f..%.3f, dx %.4f m, min S_M %.3f, min feet %d, %d steps, slip "
              "mean %.2f mm%s%s\n",
              sim.time() - t0, phi_min, phi_max, w.dx, w.min_margin, min_feet, w.steps, 1e3 * w.mean_slip(),
              sim.halt().halted ? "; halted: " : "", sim.halt().reason.c_str());
  ASSERT_FALSE(sim.fell()) << sim.fall_reason();
  ASSERT_FALSE(sim.halt().halted) << sim.halt().reason;
  EXPECT_GT(w.min_margin, 0.0);
  EXPECT_GE(min_feet, 3);
  // The cycle runs back and forth instead of on: φ stays within one cycle (measured 0.56:
  // the filtered square wave is not quite symmetric; the unsigned gait runs 5.9 cycles).
  EXPECT_LT(phi_max - phi_min, 1.0);
  EXPECT_LT(std::abs(w.dx), 0.05);  // the body goes nowhere much either
  EXPECT_LE(w.mean_slip(), 2e-3);
}

#ifdef HEXPLORER_SIM_APP
/// Runs the app with `args` (run_app, scratch files in `dir`); it must exit 0, and `report`
/// its JSON.
void run_app_for_report(const std::vector<std::string>& args, const std::filesystem::path& dir,
                        const std::filesystem::path& report, nlohmann::json& r) {
  std::string out;
  const int status = hexplorer::test::run_app(HEXPLORER_SIM_APP, args, dir, out);
  ASSERT_TRUE(status >= 0 && status < 1000) << status << "\n" << out;
  EXPECT_EQ(status, 0) << out;
  r = nlohmann::json::parse(hexplorer::test::read_text(report), nullptr, false);
  ASSERT_FALSE(r.is_discarded()) << "report is not JSON";
}

// The app on this backend: telemetry with the motor columns and feet from the physics,
// a report with the fall fields, exit 0 for a clean run.
TEST(BulletApp, HexplorerSimBackendBulletWritesTelemetryAndReport) {
  namespace fs = std::filesystem;
  const fs::path dir = hexplorer::test::fresh_temp_dir("hexplorer-bullet", "app");
  const std::vector<std::string> args{"--backend", "bullet", "--vx", "0.01", "--duration", "2", "--seed", "3",
                                      "--u-max", "0.025", "--transfer", "stages", "--step-height", "0.04",  // as config()
                                      "--no-homing-telemetry", "--telemetry", (dir / "t.csv").string(), "--report",
                                      (dir / "r.json").string(), "--quiet"};
  nlohmann::json r;
  run_app_for_report(args, dir, dir / "r.json", r);
  if (HasFatalFailure()) return;
  EXPECT_EQ(r["backend"], "bullet");
  EXPECT_EQ(r["fell"], false);
  EXPECT_EQ(r["halted"], false);
  EXPECT_TRUE(r["fall_time"].is_null());
  EXPECT_GT(r["distance_m"].get<double>(), 0.005);  // 2 s at ≤ 1 cm/s through the filter
  EXPECT_NEAR(r["standing_height_expected"].get<double>(), 0.2663, 5e-4);
  EXPECT_LT(r["chain_max_foot_error"].get<double>(), 2e-3);
  std::ifstream tf(dir / "t.csv");
  std::string header, row;
  std::getline(tf, header);
  EXPECT_NE(header.find("leg6_fault"), std::string::npos);  // the motor columns
  int rows = 0;
  while (std::getline(tf, row)) ++rows;
  EXPECT_EQ(rows, 201);  // t = 0 and 200 control ticks
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// The README's main job on the physics (the app's default backend): the 60 s scripted walk —
// forward, crab at several headings, turn in place, translation with rotation and the
// abrupt heading change — without a fall or a halt, S_M > 0 and three feet down throughout;
// on the main job's plant (seed 1) and on two others whose drives differ.  The walk that
// chose the hip's load allowance (LegNodeConfig::edge_watch_load, docs/tuning.md): the hips
// carry the yaw in the translation with rotation.  Wall time ≈ 4 s a seed.
/// The longest run of telemetry rows with S_M < 0 in a CSV of the app [s] (rows 10 ms apart).
double longest_negative_margin(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line)) return 1e9;
  std::size_t col = 0, k = 0;
  for (std::size_t p = 0, q; p <= line.size(); p = q + 1, ++k) {
    q = line.find(',', p);
    if (q == std::string::npos) q = line.size();
    if (line.compare(p, q - p, "stability_margin") == 0) col = k;
  }
  int run = 0, worst = 0;
  while (std::getline(in, line)) {
    std::size_t p = 0;
    for (std::size_t c = 0; c < col; ++c) p = line.find(',', p) + 1;
    const double t = std::stod(line.substr(0, line.find(',')));
    const double sm = std::stod(line.substr(p, line.find(',', p) - p));
    run = (t >= 0.0 && sm < 0.0) ? run + 1 : 0;
    worst = std::max(worst, run);
  }
  return 0.01 * worst;
}

TEST(BulletApp, ScriptedWalkWithHeadingChangeAndCombinedMotion) {
  namespace fs = std::filesystem;
  const fs::path dir = hexplorer::test::fresh_temp_dir("hexplorer-bullet", "script");
  for (int seed : {1, 2, 3}) {
    // No --backend: bullet is the default.
    const std::vector<std::string> args{"--commands", std::string(HEXPLORER_SOURCE_DIR) + "/examples/scripted_walk.csv",
                                        "--duration", "60", "--seed", std::to_string(seed),
                                        "--u-max", "0.025", "--transfer", "stages", "--step-height", "0.04",  // as config()
                                        "--report", (dir / "r.json").string(), "--telemetry", (dir / "t.csv").string(),
                                        "--quiet"};
    nlohmann::json r;
    run_app_for_report(args, dir, dir / "r.json", r);
    if (HasFatalFailure()) return;
    EXPECT_EQ(r["backend"], "bullet");
    EXPECT_EQ(r["fell"], false) << "seed " << seed;
    EXPECT_EQ(r["halted"], false) << "seed " << seed << ": " << r["halt_reason"];
    // The robot's support (the grounded feet): S_M > 0 on at least three feet throughout.
    // Over the closed switches a hand-over after the abrupt heading change at 55 s can
    // leave a light foot's switch open for a tick or two (docs/simulation.md, "Limits"):
    // S_M < 0 there is allowed for less than the brain's support debounce, which the brain
    // waits out before it calls a support lost.
    EXPECT_GT(r["min_ground_stability_margin"].get<double>(), 0.0) << "seed " << seed;
    EXPECT_GE(r["min_grounded_legs"].get<int>(), 3) << "seed " << seed;
    const double unstable = longest_negative_margin(dir / "t.csv");
    EXPECT_LT(unstable, control::BrainNodeConfig{}.support_debounce) << "seed " << seed;
    EXPECT_GE(r["min_support_legs"].get<int>(), 3) << "seed " << seed;
    EXPECT_GT(r["distance_m"].get<double>(), 0.5) << "seed " << seed;    // the script asks ≈ 1.2 m of travel
    EXPECT_GT(r["rotation_rad"].get<double>(), 0.5) << "seed " << seed;  // and turns
    std::printf("scripted walk on bullet, seed %d: %.3f m, %.3f rad, min S_M %.3f on %d grounded feet; over the "
                "switches %.3f (below 0 for %.2f s at most) on %d; mean slip %.2f mm\n",
                seed, r["distance_m"].get<double>(), r["rotation_rad"].get<double>(),
                r["min_ground_stability_margin"].get<double>(), r["min_grounded_legs"].get<int>(),
                r["min_stability_margin"].get<double>(), unstable, r["min_support_legs"].get<int>(),
                1e3 * r["mean_support_slip_m"].get<double>());
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}
#endif

}  // namespace
