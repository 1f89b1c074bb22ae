// The brain node with six leg nodes on the plant (body on a stand: the legs swim):
// homing one leg at a time, standing, walking, and the safe halt — the thesis's leg-5 hip
// encoder failure (§5.4) must halt the whole robot within 100 ms, never deadlock it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "fault_rig.hpp"
#include "node_fixture.hpp"

namespace hexplorer::control {
namespace {

using test::all_braked;
using test::Rig;

plant::PlantConfig stand_plant(std::uint64_t seed = 1) {
  plant::PlantConfig c;
  c.seed = seed;
  return c;  // random power-on pose
}

TEST(BrainNode, HomesLegsOneAtATimeThenStandsAndWalks) {
  Rig rig;
  std::string why;
  ASSERT_TRUE(rig.init(stand_plant(), {}, &why)) << why;
  rig.input = gait::BodyInputs{0.01, 0.0, 0.0, 0.0};
  brain_node_request_home(rig.brain);
  brain_node_request_walk(rig.brain);
  int max_homing = 0;
  const bool walking = rig.run_until(
      [&] {
        int homing = 0;
        for (const auto& l : rig.legs) homing += l->state().mode == LegMode::kHoming;
        max_homing = std::max(max_homing, homing);
        return rig.brain.mode == BrainMode::kWalking || rig.brain.mode == BrainMode::kHalted;
      },
      300.0);
  ASSERT_TRUE(walking) << to_string(rig.brain.mode);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking)
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason) << " joint "
      << fault_joint_name(rig.brain.halt.joint);
  EXPECT_EQ(max_homing, 1);
  double total = 0;
  for (LegNumber n : kLegNumbers) {
    const HomeResultMsg& r = rig.brain.home_results[n.slot().index()];
    EXPECT_TRUE(r.ok);
    total += r.duration;
    std::printf("leg %d homed in %.2f s, hip span %.4f rad\n", n.value(), r.duration, r.hip_span);
  }
  std::printf("walking after %.2f s (homing total %.2f s)\n", rig.now(), total);
  // Walk 4 s swimming: no fault, every round answered.  (Longer walks on the plant drift
  // into the phase run-away of §5.4 — short transfers from slow joints — see the report.)
  const double t0 = rig.now();
  const double phi0 = rig.brain.gait.phi;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 4.0);
  EXPECT_EQ(rig.brain.mode, BrainMode::kWalking)
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason) << " joint "
      << fault_joint_name(rig.brain.halt.joint) << " value " << rig.brain.halt.value << " after "
      << rig.now() - t0 << " s";
  EXPECT_EQ(rig.brain.estimates_missed, 0u);
  EXPECT_GT(rig.brain.gait.phi, phi0);
  std::printf("phi %.4f -> %.4f in %.1f s\n", phi0, rig.brain.gait.phi, rig.now() - t0);
}


/// Brings the rig up walking at v_x = 0.01 m/s on the stand.
void walking_rig(Rig& rig) {
  std::string why;
  ASSERT_TRUE(rig.init(stand_plant(), {}, &why)) << why;
  ASSERT_TRUE(test::bring_up_walking(rig, 0.01))
      << "halted: leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.reason);
}

// §5.4: leg 5's hip encoder dies during support while the robot swims at v_x = 0.01 m/s.
TEST(BrainNode, LegFiveHipEncoderDiesInSupportSafeHaltWithin100ms) {
  Rig rig;
  walking_rig(rig);
  if (HasFatalFailure()) return;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 1.5);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  // Wait for leg 5 to be a support leg well inside its support phase.
  ASSERT_TRUE(rig.run_until(
      [&] {
        const LegNodeState& s = rig.leg(LegNumber(5)).state();
        return s.gait.phase.support && s.motion.support && s.gait.phase.phi_S > 0.2 && s.gait.phase.phi_S < 0.6;
      },
      10.0));
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  const double t_inject = rig.now();
  const double v_hip = rig.leg(LegNumber(5)).state().v_reference[2];
  rig.plant->inject_encoder_stuck(LegNumber(5).slot(), hal::Joint::kHip, true);
  // Step until every leg's brake holds.
  double t_fault = -1, t_halt = -1, t_braked = -1;
  const bool done = rig.run_until(
      [&] {
        if (t_fault < 0 && rig.leg(LegNumber(5)).state().mode == LegMode::kFaulted) t_fault = rig.now();
        if (t_halt < 0 && rig.brain.mode == BrainMode::kHalted) t_halt = rig.now();
        if (t_fault >= 0 && t_braked < 0 && all_braked(rig)) t_braked = rig.now();
        return t_braked >= 0;
      },
      5.0);
  ASSERT_TRUE(done) << "no safe halt within 5 s of the encoder failure";
  EXPECT_TRUE(rig.leg(LegNumber(5)).state().gait.phase.support) << "leg 5 was expected to fail in support";
  const HaltReport& h = rig.brain.halt;
  EXPECT_TRUE(h.halted);
  EXPECT_EQ(h.leg, 5);
  EXPECT_EQ(h.reason, FaultReason::kEncoder);
  EXPECT_EQ(h.joint, 2);  // the hip
  EXPECT_STREQ(fault_joint_name(h.joint), "hip");
  // Every motor braked within 100 ms of the encoder's death (the requirement,
  // counted from the failure itself, not from its detection).
  EXPECT_LE(t_braked - t_inject, 0.100 + 1e-9);
  EXPECT_LE(t_braked - t_fault, 0.010 + 1e-9);  // the halt: one brain tick after the report
  std::printf("encoder frozen at %.2f s (hip at %.3f rad/s); leg 5 faulted after %.0f ms (%s, figure %.4f); brain "
              "halted %.0f ms later; all 18 motors braked %.0f ms after the encoder died\n",
              t_inject, v_hip, 1e3 * (t_fault - t_inject), to_string(h.reason), h.value, 1e3 * (t_halt - t_fault),
              1e3 * (t_braked - t_inject));
  // No deadlock: the nodes keep running, the legs stay braked, the other legs are halted
  // (not faulted, not waiting), and the support feet hold.
  std::array<double, 6> L1{};
  for (LegSlot s : kLegSlots) L1[s.index()] = rig.plant->truth(s, hal::Joint::kL1).position;
  const std::uint64_t ticks = rig.brain.ticks;
  for (int k = 0; k < 200; ++k) rig.step();
  EXPECT_EQ(rig.brain.ticks, ticks + 200);
  EXPECT_TRUE(all_braked(rig));
  for (LegNumber n : kLegNumbers) {
    if (n == LegNumber(5)) continue;
    EXPECT_EQ(rig.leg(n).state().mode, LegMode::kHalted) << "leg " << n.value();
    EXPECT_EQ(rig.plant->truth(n.slot(), hal::Joint::kL1).position, L1[n.slot().index()]);
  }
  EXPECT_EQ(rig.leg(LegNumber(5)).state().mode, LegMode::kFaulted);
}

// The encoder watch's physics (encoder_watch.hpp, the edge watch (a)): a dead encoder is told
// from a live one only once the joint must have crossed a count boundary, i.e. after
// n·res/|v| of motion with no edge (n = edge_watch_counts, 1.2) — after a reversal also the
// backlash gap and the deceleration.  The halt follows one brain tick later and the
// detection runs at the 10 ms ticks, so the bound on the halt is
//     n·res/|v| + 20 ms              (the hip past its backlash: an edge since the reversal),
//     (b + n·res)/|v| + τ_m + 20 ms  (still crossing the gap after a reversal).
// For the hip (res 3.1 mrad) that is ≤ 100 ms at |v| ≥ 0.047 rad/s; below, no rule on the
// edges can meet 100 ms (a live encoder is silent for res/|v| = 66 ms at 0.047 rad/s).
// Swept here over the support phase of leg 5 for the three swimming commands, two plants
// (seeds), the hip and the inner screw.
struct DeathCase {
  const char* name;
  gait::BodyInputs cmd;
};

TEST(BrainNode, DeadEncoderInSupportHaltsWithinItsCountBound) {
  const DeathCase cmds[] = {{"vx", {0.01, 0.0, 0.0, 0.0}},
                            {"vx_vz", {-0.01, -0.01, 0.0, 0.0}},
                            {"wy", {0.0, 0.0, 0.15, 0.0}}};
  const LegNodeConfig lc;
  double worst_fast = 0.0;  // the worst halt among hips at ≥ 0.047 rad/s past their backlash
  double worst_screw = 0.0;
  int cases = 0, fast = 0;
  for (const DeathCase& c : cmds)
    for (std::uint64_t seed : {1u, 2u})
      for (std::size_t joint : {std::size_t{2}, std::size_t{0}})
        for (double phi : {0.05, 0.2, 0.35, 0.5, 0.65, 0.8}) {
          Rig rig;
          std::string why;
          ASSERT_TRUE(rig.init(stand_plant(seed), lc, &why)) << why;
          ASSERT_TRUE(test::bring_up_walking(rig, c.cmd.vx));
          rig.input = c.cmd;
          rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 1.0);
          const auto in_window = [&] {
            const LegNodeState& s = rig.leg(LegNumber(5)).state();
            return rig.brain.mode != BrainMode::kWalking ||
                   (s.gait.phase.support && s.motion.support && !s.motion.planted && s.gait.phase.phi_S >= phi &&
                    s.gait.phase.phi_S < phi + 0.1);
          };
          if (!rig.run_until(in_window, 20.0) || rig.brain.mode != BrainMode::kWalking) continue;  // walk ended first
          const LegNodeState& s5 = rig.leg(LegNumber(5)).state();
          const double v = s5.v_reference[joint];
          const double v_true = rig.plant->truth(LegNumber(5).slot(), static_cast<hal::Joint>(joint)).velocity;
          const bool past_gap = s5.edge_dir[joint] * v > 0.0;
          const double t_inject = rig.now();
          rig.plant->inject_encoder_stuck(LegNumber(5).slot(), static_cast<hal::Joint>(joint), true);
          double t_braked = -1;
          ASSERT_TRUE(rig.run_until(
              [&] {
                if (t_braked < 0 && all_braked(rig)) t_braked = rig.now();
                return t_braked >= 0;
              },
              3.0))
              << c.name << " seed " << seed << " " << fault_joint_name(static_cast<std::uint8_t>(joint));
          ++cases;
          const HaltReport& h = rig.brain.halt;
          EXPECT_EQ(h.leg, 5);
          EXPECT_EQ(h.reason, FaultReason::kEncoder);
          EXPECT_EQ(h.joint, joint);
          const LegNodeModel& m = rig.leg_models[4];
          const double res = m.resolution[joint], n = lc.edge_watch_counts[joint];
          // |v| with 5 % for the PI's tracking error over the window.
          const double speed = 0.95 * std::fabs(v);
          // In the first tenth of support the drive is still accelerating out of the transfer's
          // reversal, and the watch's lower bound rises with the slowest lag τ_m.
          const double start = phi < 0.1 ? lc.motor_tau : 0.0;
          const double bound = past_gap ? n * res / speed + start + 0.02
                                        : (m.backlash[joint] + n * res) / speed + lc.motor_tau + 0.02;
          const double latency = t_braked - t_inject;
          // The screw of a leg whose foot barely moves along it (pure rotation) sticks and
          // slips around 0.1–1 mm/s, and at the start of support its rate is still settling:
          // no speed to judge it by.  So the bound is for the hip, and for a screw that truly
          // runs at ≥ 1 mm/s as asked, past the first fifth of support (20 counts ≤ 22 ms).
          // "As asked": the true speed within 0.9–1.5 × |v|.  Slower, the joint is held (a slow
          // hip in its Coulomb friction: asked 0.03 rad/s, at rest when the encoder died —
          // measured, vx_vz seed 1, φ_S 0.35): there is no travel to count (the stall rule judges
          // it).  Faster, the joint is being braked onto a lower ask (a stroke that began from a
          // faster transfer, or the support command stepping down: measured 2.7× and 3.6× for
          // L1 at φ_S 0.2), and while its PI brakes the watch's lower bound is the braking PWM's
          // map speed, not |v|.  The 100 ms check below keeps every hip at ≥ 0.047 rad/s past
          // its backlash whatever its true speed.
          const auto as_asked = [&] { return v * v_true >= 0.9 * v * v && v * v_true <= 1.5 * v * v; };
          const bool steady_screw = joint == 0 && phi >= 0.2 && std::fabs(v) >= 1e-3 && as_asked();
          const bool moving_hip = joint == 2 && as_asked();
          if (moving_hip || steady_screw) {
            EXPECT_LE(latency, bound + 1e-9) << c.name << " seed " << seed << " joint " << joint << " phi_S " << phi
                                             << " v " << v << (past_gap ? "" : " (crossing the backlash)");
          }
          if (joint == 2 && past_gap && std::fabs(v) >= 0.047) {
            ++fast;
            worst_fast = std::max(worst_fast, latency);
            EXPECT_LE(latency, 0.100 + 1e-9) << c.name << " seed " << seed << " phi_S " << phi << " v " << v;
          }
          if (steady_screw) {
            worst_screw = std::max(worst_screw, latency);
            EXPECT_LE(latency, 0.100 + 1e-9) << c.name << " seed " << seed << " phi_S " << phi << " v " << v;
          }
          std::printf("%-6s seed %d %-3s phi_S %.2f v_ref %+.4f (true %+.4f)%s: all braked %4.0f ms after the encoder "
                      "died (bound %4.0f ms)\n",
                      c.name, static_cast<int>(seed), fault_joint_name(static_cast<std::uint8_t>(joint)), phi, v, v_true,
                      past_gap ? "" : " (in the gap)", 1e3 * latency, moving_hip || steady_screw ? 1e3 * bound : 0.0);
        }
  EXPECT_GE(cases, 50);
  EXPECT_GE(fast, 25);
  std::printf("%d cases; hips at >= 0.047 rad/s past their backlash: %d, worst halt %.0f ms; steady screws: worst "
              "%.0f ms\n", cases, fast, 1e3 * worst_fast, 1e3 * worst_screw);
}

// No false encoder fault on clean runs: homing, standing and walking on several plants and
// commands with the watch on.  The bounds of the edge watch are bounds of the plant (its
// map is the plant's own, τ_m ≥ every drive's lag), so a live encoder never reaches one
// count beyond them: the peak reach stays below 1 count; the margin is edge_watch_counts /
// peak.  (What ends a walk here is the walk itself — see the report — never the watch.)
TEST(BrainNode, CleanRunsRaiseNoEncoderOrKinematicsFault) {
  const gait::BodyInputs cmds[] = {{0.01, 0.0, 0.0, 0.0}, {-0.01, -0.01, 0.0, 0.0}, {0.0, 0.0, 0.15, 0.0}};
  const LegNodeConfig lc;
  double watched = 0.0, walked = 0.0;
  std::array<double, 3> peak{};
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
    for (const gait::BodyInputs& cmd : cmds) {
      Rig rig;
      std::string why;
      ASSERT_TRUE(rig.init(stand_plant(seed), lc, &why)) << why;
      ASSERT_TRUE(test::bring_up_walking(rig, cmd.vx)) << "seed " << seed << ": " << to_string(rig.brain.halt.reason);
      rig.input = cmd;
      const double t0 = rig.now();
      rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 60.0);
      walked += rig.now() - t0;
      watched += rig.now();
      EXPECT_NE(rig.brain.halt.reason, FaultReason::kEncoder)
          << "seed " << seed << " cmd " << cmd.vx << "," << cmd.vz << "," << cmd.wy << ": leg " << rig.brain.halt.leg
          << " joint " << fault_joint_name(rig.brain.halt.joint) << " after " << rig.now() - t0 << " s of walking";
      // Nor a kinematics fault (the IK joint-limit tolerance, the reading range check).
      EXPECT_NE(rig.brain.halt.reason, FaultReason::kKinematics)
          << "seed " << seed << ": leg " << rig.brain.halt.leg << " " << to_string(rig.brain.halt.detail);
      for (const auto& l : rig.legs)
        for (std::size_t j = 0; j < 3; ++j) peak[j] = std::max(peak[j], l->state().edge_reach_peak[j]);
    }
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(peak[j], 1.0) << kJointNames[j];
  std::printf("watched %.0f s of leg time x 6 legs (%.0f s walking); peak reach L1 %.2f, L2 %.2f, hip %.2f counts "
              "(allowance %.1f / %.1f / %.1f)\n",
              watched, walked, peak[0], peak[1], peak[2], lc.edge_watch_counts[0], lc.edge_watch_counts[1],
              lc.edge_watch_counts[2]);
}

// Clean walking on the plant (body on a stand): 6 plants × the three swimming commands,
// two minutes each (the runs behind the transfer re-anchoring on the command and the
// support position loop: docs/tuning.md).  What still ends a walk early is listed (the
// report): a phase run-away of the gait when a leg starts its support on its CWV boundary.
TEST(BrainNode, PlantWalksStayCleanForTwoMinutes) {
  const gait::BodyInputs cmds[] = {{0.01, 0.0, 0.0, 0.0}, {-0.01, -0.01, 0.0, 0.0}, {0.0, 0.0, 0.15, 0.0}};
  const char* names[] = {"vx", "vx_vz", "wy"};
  const double T = 120.0;
  int complete = 0, runs = 0;
  double total = 0.0;
  for (int c = 0; c < 3; ++c)
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      Rig rig;
      std::string why;
      ASSERT_TRUE(rig.init(stand_plant(seed), {}, &why)) << why;
      ASSERT_TRUE(test::bring_up_walking(rig, cmds[c].vx));
      rig.input = cmds[c];
      const double t0 = rig.now();
      rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, T);
      const double walked = rig.now() - t0;
      ++runs;
      total += walked;
      if (rig.brain.mode == BrainMode::kWalking) ++complete;
      std::printf("%-6s seed %d: clean for %6.1f s%s%s leg %d %s\n", names[c], static_cast<int>(seed), walked,
                  rig.brain.mode == BrainMode::kWalking ? " (still walking)" : ", then ",
                  rig.brain.mode == BrainMode::kWalking ? "" : to_string(rig.brain.halt.reason), rig.brain.halt.leg,
                  fault_joint_name(rig.brain.halt.joint));
    }
  std::printf("%d of %d walks clean for %.0f s; %.0f s of clean walking in all\n", complete, runs, T, total);
  EXPECT_GE(complete, 15);
  EXPECT_GE(total, 0.85 * runs * T);
}

// The fault report itself is lost: the faulted leg's silence still halts the robot.
bool drop_faults(const Message& m, Endpoint, void*) { return m.kind == MessageKind::kFault; }

TEST(BrainNode, LostFaultReportStillHaltsThroughSilence) {
  Rig rig;
  walking_rig(rig);
  if (HasFatalFailure()) return;
  rig.run_until([&] { return rig.brain.mode != BrainMode::kWalking; }, 1.0);
  ASSERT_EQ(rig.brain.mode, BrainMode::kWalking);
  rig.tx->set_drop_filter(drop_faults);
  rig.plant->inject_estop_pressed(LegNumber(2).slot(), true);  // the leg faults at once
  double t_fault = -1;
  ASSERT_TRUE(rig.run_until(
      [&] {
        if (t_fault < 0 && rig.leg(LegNumber(2)).state().mode == LegMode::kFaulted) t_fault = rig.now();
        return rig.brain.mode == BrainMode::kHalted;
      },
      2.0));
  EXPECT_EQ(rig.leg(LegNumber(2)).state().fault, FaultReason::kEStopLatched);
  EXPECT_EQ(rig.brain.halt.leg, 2);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kLegSilent);
  // Bound: 2 missed rounds + the deadline after its last estimate (250 ms), +1 tick.
  EXPECT_LE(rig.now() - t_fault, 0.27);
  rig.step();
  rig.step();
  EXPECT_TRUE(all_braked(rig));
  std::printf("fault report lost: halted on silence %.0f ms after the fault\n", 1e3 * (rig.now() - t_fault));
}

// A homing failure (a screw that cannot reach its switch in time) halts the robot, naming the leg.
TEST(BrainNode, HomingTimeoutHaltsTheRobotAndNamesTheLeg) {
  Rig rig;
  std::string why;
  plant::PlantConfig pc = stand_plant();
  pc.initial_pose = plant::InitialPose::kMiddle;
  LegNodeConfig lc;
  lc.screw_home_timeout = 3.0;
  ASSERT_TRUE(rig.init(pc, lc, &why)) << why;
  // Leg 1's L1 is held back by a load that leaves it creeping at ≈ 0.5 mm/s under the
  // feed-forward duty of the homing speed (up to the 5 mm/s homing speed once the PI has
  // wound up): it moves (so the encoder watch is quiet) but cannot cover the 21.5 mm to its
  // switch within the 3 s stage timeout configured here (≤ 15 mm at 5 mm/s).
  const LegSlot leg1 = LegNumber(1).slot();
  const plant::JointParams& p = rig.plant->params(leg1, hal::Joint::kL1);
  const LegNodeModel& lm = rig.leg_models[leg1.index()];
  const double v_creep = 0.0005;
  const double u = std::fabs(feedforward_pwm(lm.velocity[0].feedforward, -lm.config.screw_home_speed));
  const double ue = p.gain_reverse * (u - p.dead_band_reverse) / (1.0 - p.dead_band_reverse);
  const double load = p.max_force * ue - p.coulomb[0] - v_creep * (p.max_force / p.max_speed + p.viscous[0]);
  rig.plant->set_joint_load(leg1, hal::Joint::kL1, load);
  brain_node_request_home(rig.brain);
  ASSERT_TRUE(rig.run_until([&] { return rig.brain.mode == BrainMode::kHalted; }, 30.0));
  EXPECT_EQ(rig.brain.halt.leg, 1);
  EXPECT_EQ(rig.brain.halt.reason, FaultReason::kHomingTimeout);
  EXPECT_EQ(rig.brain.halt.joint, 0);
  EXPECT_NEAR(rig.now(), 3.0, 0.1);
  EXPECT_GT(rig.plant->truth(leg1, hal::Joint::kL1).position, rig.robot.legs[leg1.index()].geometry.L1_min + 0.002);
  for (int i = 2; i <= 6; ++i) EXPECT_EQ(rig.leg(LegNumber(i)).state().mode, LegMode::kHalted);
  std::printf("homing timeout reported at %.2f s\n", rig.now());
}

}  // namespace
}  // namespace hexplorer::control
