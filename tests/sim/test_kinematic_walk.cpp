// Closed-loop tests of the kinematic backend (sim/kinematic_simulation.hpp): the brain and
// six leg nodes walk the shipped robot on ideal joints, and the telemetry rows (SPEC §7)
// are checked against the gait's claims (SPEC §2, §5; thesis §3.1, §3.2).
//
// Every measurement is taken on the telemetry rows a user would see (100 Hz), after the
// 0.6 Hz Butterworth input filter has settled, over whole gait cycles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "hexplorer/gait/butterworth.hpp"
#include "hexplorer/gait/duty_factor.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "shipped_model.hpp"
#include "hexplorer/sim/walk_metrics.hpp"

namespace {

using hexplorer::RobotModel;
using hexplorer::gait::BodyInputs;
using hexplorer::gait::GaitConfig;
using hexplorer::sim::KinematicSimulation;
using hexplorer::sim::KinematicSimulationConfig;
using hexplorer::sim::TelemetryRow;
using hexplorer::sim::WalkMetrics;
using hexplorer::sim::WalkMetricsAccumulator;

constexpr double kPi = std::numbers::pi;
/// The filter's transient: the 2nd-order Butterworth at 0.6 Hz (ζ = 1/√2, ω_c = 3.77 rad/s)
/// decays as exp(−ζ ω_c t) = exp(−2.67 t): 2e-5 of the step after 4 s, 2e-6 after 5 s.
constexpr double kSettle = 5.0;

const RobotModel& robot() { return hexplorer::test::shipped_robot(); }

using CommandFn = std::function<BodyInputs(double t)>;

struct SimRun {
  std::vector<TelemetryRow> rows;   ///< rows[0]: the standing robot at t = 0
  std::vector<BodyInputs> raw;      ///< the raw command of each row's gait tick
  /// What the brain's filter alone makes of the raw commands (input scale 1), per row.
  std::vector<BodyInputs> filtered;
  hexplorer::sim::Halt halt;
  hexplorer::gait::GaitModels models;
  bool init_ok = false;
  std::string why;
};

/// Walks for `duration` s, or, with `cycles_after_settle` > 0, until φ has advanced that
/// many cycles after kSettle (capped at `duration`).
SimRun simulate(const GaitConfig& gc, const CommandFn& cmd, double duration, double cycles_after_settle = 0.0) {
  SimRun run;
  KinematicSimulationConfig config;
  config.gait = gc;
  KinematicSimulation sim;
  run.init_ok = sim.init(robot(), config, &run.why);
  if (!run.init_ok) return run;
  run.models = sim.gait_models();
  hexplorer::gait::ButterworthBank<double, 4> bank{};
  const auto& filter = run.models.brain.input_filter;
  hexplorer::gait::butterworth_reset(filter, bank, std::array<double, 4>{0, 0, 0, 0});
  run.rows.push_back(sim.last_row());
  run.raw.push_back(BodyInputs{});
  run.filtered.push_back(BodyInputs{});
  double phi_settle = -1.0;
  while (sim.time() + 1e-9 < duration && !sim.halt().halted) {
    if (phi_settle < 0.0 && sim.time() + 1e-9 >= kSettle) phi_settle = sim.phi();
    if (cycles_after_settle > 0.0 && phi_settle >= 0.0 && sim.phi() - phi_settle >= cycles_after_settle) break;
    const BodyInputs raw = cmd(sim.time());
    const std::array<double, 4> y =
        hexplorer::gait::butterworth_step(filter, bank, std::array<double, 4>{raw.vx, raw.vz, raw.wy, raw.heave});
    const BodyInputs f{y[0], y[1], y[2], y[3]};
    sim.gait_tick(raw, [&](const TelemetryRow& r) {
      run.rows.push_back(r);
      run.raw.push_back(raw);
      run.filtered.push_back(f);
    });
  }
  run.halt = sim.halt();
  return run;
}

WalkMetrics metrics(const SimRun& run, std::size_t begin, std::size_t end) {
  WalkMetricsAccumulator acc;
  for (std::size_t i = begin; i < end && i < run.rows.size(); ++i) acc.add(run.rows[i]);
  return acc.result();
}

/// Worst horizontal drift (slip) of a foot in {W} over each interval it is on the ground
/// (contact from its first contact row to its last), whatever its leg's phase: a foot on
/// the ground bears load (it is in the support polygon of S_M), so it must not slide.
/// (Vertical settling within the contact band is the height loop's, not slip.)
double ground_contact_slip(const SimRun& run, std::size_t begin, std::size_t end, int* worst_leg = nullptr,
                           double* worst_t = nullptr) {
  double worst = 0.0;
  for (std::size_t k = 0; k < 6; ++k) {
    bool on = false;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    for (std::size_t i = begin; i < end && i < run.rows.size(); ++i) {
      const auto& l = run.rows[i].legs[k];
      if (l.contact && !on) {
        on = true;
        p0 = l.foot_W;
      } else if (l.contact) {
        const double d = std::hypot(l.foot_W.x() - p0.x(), l.foot_W.z() - p0.z());
        if (d > worst) {
          worst = d;
          if (worst_leg) *worst_leg = static_cast<int>(k) + 1;
          if (worst_t) *worst_t = run.rows[i].t;
        }
      } else {
        on = false;
      }
    }
  }
  return worst;
}

/// The smallest S_M and the fewest feet on the ground over rows [begin, end), with when.
struct Stability {
  double min_sm = 1e9, t_sm = 0.0;
  int min_feet = 6;
  double t_feet = 0.0;
};
Stability stability(const SimRun& run, std::size_t begin, std::size_t end) {
  Stability s;
  for (std::size_t i = begin; i < end && i < run.rows.size(); ++i) {
    const TelemetryRow& r = run.rows[i];
    int feet = 0;
    for (const auto& l : r.legs) feet += l.contact ? 1 : 0;
    if (r.stability_margin < s.min_sm) {
      s.min_sm = r.stability_margin;
      s.t_sm = r.t;
    }
    if (feet < s.min_feet) {
      s.min_feet = feet;
      s.t_feet = r.t;
    }
  }
  return s;
}

std::size_t first_row_at(const SimRun& run, double t) {
  for (std::size_t i = 0; i < run.rows.size(); ++i)
    if (run.rows[i].t + 1e-9 >= t) return i;
  return run.rows.size();
}

int lift_offs(const SimRun& run, std::size_t begin, std::size_t end) {
  int n = 0;
  for (std::size_t i = std::max<std::size_t>(begin, 1); i < end && i < run.rows.size(); ++i)
    for (std::size_t k = 0; k < 6; ++k)
      if (run.rows[i - 1].legs[k].support && !run.rows[i].legs[k].support) ++n;
  return n;
}

/// Distinct footholds over the rows: the world points where the legs' supports began, each
/// leg's merged when within `radius` of one it already had (a retraced transfer returns to
/// the point it lifted from).
int distinct_footholds(const SimRun& run, std::size_t begin, std::size_t end, double radius) {
  int n = 0;
  for (std::size_t k = 0; k < 6; ++k) {
    std::vector<Eigen::Vector2d> seen;
    for (std::size_t i = std::max<std::size_t>(begin, 1); i < end && i < run.rows.size(); ++i) {
      if (run.rows[i - 1].legs[k].support || !run.rows[i].legs[k].support) continue;
      const Eigen::Vector2d p(run.rows[i].legs[k].foot_W.x(), run.rows[i].legs[k].foot_W.z());
      bool known = false;
      for (const auto& q : seen) known = known || (p - q).norm() <= radius;
      if (!known) seen.push_back(p);
    }
    n += static_cast<int>(seen.size());
  }
  return n;
}

/// The smallest distance of any leg's joints to their limits over the rows (negative: out).
double joint_limit_clearance(const SimRun& run, std::string* where) {
  double worst = 1e9;
  for (const TelemetryRow& r : run.rows)
    for (std::size_t k = 0; k < 6; ++k) {
      const auto& g = robot().legs[k].geometry;
      const auto& l = r.legs[k];
      const double c[6] = {l.L1 - g.L1_min, g.L1_max - l.L1, l.L2 - g.L2_min,
                           g.L2_max - l.L2, l.theta3 - g.theta3_min, g.theta3_max - l.theta3};
      for (int j = 0; j < 6; ++j)
        if (c[j] < worst) {
          worst = c[j];
          if (where)
            *where = "leg " + std::to_string(k + 1) + " limit " + std::to_string(j) + " at t = " +
                     std::to_string(r.t);
        }
    }
  return worst;
}

// ----------------------------------------------------------------------------------------
// 1. Constant commands.
// ----------------------------------------------------------------------------------------

struct ConstantCase {
  std::string name;
  BodyInputs I;
};

std::vector<ConstantCase> constant_cases() {
  std::vector<ConstantCase> cases;
  cases.push_back({"forward", {0.02, 0.0, 0.0, 0.0}});
  for (int k = 0; k < 12; ++k) {
    const double a = k * kPi / 6.0;  // α = atan2(v_z, v_x)
    cases.push_back({"crab" + std::to_string(k * 30), {0.02 * std::cos(a), 0.02 * std::sin(a), 0.0, 0.0}});
  }
  // ω_y 0.15 rad/s: β = 0.515 with the shipped r_max (0.314 m): the brain's β ≥ ½ guard
  // does not act, even on the filter's 4 % overshoot (β 0.506).
  cases.push_back({"rotate", {0.0, 0.0, 0.15, 0.0}});
  cases.push_back({"combined_a", {0.01, -0.01, 0.05, 0.0}});
  cases.push_back({"combined_b", {-0.015, 0.005, -0.08, 0.0}});
  return cases;
}

void PrintTo(const ConstantCase& c, std::ostream* os) { *os << c.name; }

class ConstantCommand : public ::testing::TestWithParam<ConstantCase> {};

void check_constant_case(const ConstantCase& c) {
  const BodyInputs I = c.I;
  const SimRun run = simulate(GaitConfig{}, [&](double) { return I; }, 300.0, 5.5);
  ASSERT_TRUE(run.init_ok) << run.why;
  EXPECT_FALSE(run.halt.halted) << "t = " << run.halt.time << ": " << run.halt.reason;
  const double r_max = run.models.r_max, u_max = run.models.brain.u_max;
  const double beta = hexplorer::gait::duty_factor(I.vx, I.vz, I.wy, r_max, u_max);  // (3.12)
  ASSERT_GT(beta, 0.5) << "choose a command the brain's beta >= 1/2 guard leaves alone";

  // Brain scale 1 throughout: each row's command is exactly what the filter alone makes of
  // the raw command (the guard multiplies by its scale; 1e-12 is rounding), and once the
  // filter has settled it equals the raw command (transient < 2e-6 of the step at 5 s).
  double worst_filter = 0.0, worst_settled = 0.0;
  const double scale = std::abs(I.vx) + std::abs(I.vz) + std::abs(I.wy) * r_max;
  for (std::size_t i = 1; i < run.rows.size(); ++i) {
    const TelemetryRow& r = run.rows[i];
    const BodyInputs& f = run.filtered[i];
    worst_filter = std::max({worst_filter, std::abs(r.cmd_vx - f.vx), std::abs(r.cmd_vz - f.vz),
                             std::abs(r.cmd_wy - f.wy) * r_max});
    if (r.t >= kSettle)
      worst_settled = std::max({worst_settled, std::abs(r.cmd_vx - I.vx), std::abs(r.cmd_vz - I.vz),
                                std::abs(r.cmd_wy - I.wy) * r_max});
  }
  EXPECT_LE(worst_filter, 1e-12 * scale + 1e-15) << "the brain scaled the command";
  EXPECT_LE(worst_settled, 1e-4 * scale) << "the command did not settle";

  // The measuring window: whole cycles of φ after settling.
  const std::size_t i_settle = first_row_at(run, kSettle);
  ASSERT_LT(i_settle, run.rows.size());
  const double k0 = std::ceil(run.rows[i_settle].phi);
  std::size_t i0 = run.rows.size(), i1 = run.rows.size();
  for (std::size_t i = i_settle; i < run.rows.size(); ++i) {
    if (i0 == run.rows.size() && run.rows[i].phi >= k0) i0 = i;
    if (run.rows[i].phi >= k0 + 3.0) {
      i1 = i;
      break;
    }
  }
  ASSERT_LT(i1, run.rows.size()) << "fewer than 3 whole gait cycles after settling";

  // Support feet stay put, at least three feet on the ground, S_M > 0: over the whole run,
  // start-up included.
  const WalkMetrics all = metrics(run, 0, run.rows.size());
  int slip_leg = 0;
  double slip_t = 0.0;
  const double ground_slip = ground_contact_slip(run, 0, run.rows.size(), &slip_leg, &slip_t);
  const WalkMetrics win = metrics(run, i0, i1 + 1);
  const double ground_slip_window = ground_contact_slip(run, i0, i1 + 1);
  // Ideal joints integrated with RK4 at 100 Hz: a support foot drifts at most 3.2e-10 m over
  // the 16 commands (docs/gait.md), bounded at 1 nm; a foot on the ground, over the whole run,
  // moves at most 5.6e-5 m, in the start-up's first 0.1 s (the crab headings at odd multiples
  // of 30°), bounded at 0.1 mm; in the measuring window 3.0e-10 m, bounded at 1 nm.
  EXPECT_LT(all.max_support_slip, 1e-9) << "support slip (WalkMetrics)";
  EXPECT_LT(ground_slip, 1e-4) << "a foot on the ground moved in {W} (leg " << slip_leg << " at t = "
                               << slip_t << ")";
  EXPECT_LT(ground_slip_window, 1e-9) << "a foot on the ground moved in {W} in the window";
  EXPECT_GE(all.min_support_legs, 3);
  EXPECT_GT(all.min_stability_margin, 0.0);

  // Body velocity and yaw rate over the window against the command integrated exactly over
  // the same window (an arc), compared in the body frame at the window's start.  The
  // kinematic body integrates the filtered command exactly, so only the filter's residual
  // remains: at most 5.0e-10 (velocity) and 1.4e-10 (yaw) over the 16 commands, bounded at
  // about twice that.
  const TelemetryRow& a = run.rows[i0];
  const TelemetryRow& b = run.rows[i1];
  const double T = b.t - a.t;
  hexplorer::sim::BodyPose p0;
  p0.x = a.body_x;
  p0.z = a.body_z;
  p0.yaw = a.body_yaw;
  const hexplorer::sim::BodyPose pe = hexplorer::sim::integrate_body(p0, I, T);
  const Eigen::Vector3d d_meas = hexplorer::sim::rotate_y(-a.body_yaw, Eigen::Vector3d(b.body_x - a.body_x, 0, b.body_z - a.body_z));
  const Eigen::Vector3d d_exp = hexplorer::sim::rotate_y(-a.body_yaw, Eigen::Vector3d(pe.x - a.body_x, 0, pe.z - a.body_z));
  // Relative to the path length, or, for pure rotation, to the feet's travel (|ω| r_max T).
  const double d_scale = std::max(d_exp.norm(), std::abs(I.wy) * r_max * T);
  const double vel_err = (d_meas - d_exp).norm() / d_scale;
  const double yaw_err = I.wy != 0.0 ? std::abs((b.body_yaw - a.body_yaw) - I.wy * T) / std::abs(I.wy * T)
                                     : std::abs(b.body_yaw - a.body_yaw);
  EXPECT_LT(vel_err, 1e-9);
  EXPECT_LT(yaw_err, 3e-10);

  // Support fraction of each leg's *time* over its whole cycles after settling (lift-off to
  // lift-off), against β.  Legs switch only on the 10 Hz gait broadcasts (§5.1), so each
  // support phase lasts a whole number of ticks: ⌊βT/Δt⌋ or ⌈βT/Δt⌉.  Asserted: each leg
  // within one gait tick per cycle of β (Δt/T: 2.7 % of a 3.7 s cycle), and the six legs'
  // mean within 1.5 % of β (free of that quantization: at most 0.73 % over the 16 commands).
  double worst_frac = 0.0, mean_frac = 0.0, tick_fraction = 1.0;
  std::string frac_report;
  for (std::size_t k = 0; k < 6; ++k) {
    std::vector<std::size_t> lo;
    for (std::size_t i = std::max<std::size_t>(i_settle, 1); i < run.rows.size(); ++i)
      if (run.rows[i - 1].legs[k].support && !run.rows[i].legs[k].support) lo.push_back(i);
    ASSERT_GE(lo.size(), 4u) << "leg " << k + 1 << ": fewer than 3 whole cycles after settling";
    long sup = 0;
    for (std::size_t i = lo.front(); i < lo.back(); ++i) sup += run.rows[i].legs[k].support ? 1 : 0;
    const double frac = static_cast<double>(sup) / static_cast<double>(lo.back() - lo.front());
    // For the report: the same fraction in φ (φ advance while in support / total advance).
    double dphi_sup = 0.0;
    for (std::size_t i = lo.front() + 1; i <= lo.back(); ++i)
      if (run.rows[i - 1].legs[k].support) dphi_sup += run.rows[i].phi - run.rows[i - 1].phi;
    const double frac_phi = dphi_sup / (run.rows[lo.back()].phi - run.rows[lo.front()].phi);
    const double err = std::abs(frac - beta) / beta;
    worst_frac = std::max(worst_frac, err);
    mean_frac += frac / 6.0;
    frac_report += " leg" + std::to_string(k + 1) + " " + std::to_string(frac) + " (phi " + std::to_string(frac_phi) + ")";
    const double cycles = static_cast<double>(lo.size() - 1);
    const double period = (run.rows[lo.back()].t - run.rows[lo.front()].t) / cycles;
    const double tick = run.models.brain.dt / period;  // one gait tick, as a fraction of a cycle
    tick_fraction = std::min(tick_fraction, tick);
    EXPECT_LE(std::abs(frac - beta), tick + 1e-9)
        << "leg " << k + 1 << " supports " << frac << " of the time over " << cycles << " cycles of "
        << period << " s, beta " << beta;
  }
  EXPECT_LT(std::abs(mean_frac - beta) / beta, 0.015) << "the legs support " << mean_frac << " of the time on average";

  // No foot leaves its workspace: no halt (checked above), and the joints stay within the
  // model's limits (exactly: the CWV keeps feet 2-3 mm inside them).
  std::string where;
  const double clearance = joint_limit_clearance(run, &where);
  EXPECT_GE(clearance, 0.0) << where;

  std::printf("[%s] beta %.4f cycles %.2f (window %.1f-%.1f s) | slip WM %.3g m, ground %.3g m (leg %d t %.2f), in window %.3g m | "
              "vel err %.2e yaw err %.2e | min feet %d min S_M %.3f | frac err %.4f (mean %.4f, tick %.4f):%s | limit clearance %.4f | "
              "switch speed %.4f transfer speed %.4f (window)\n",
              c.name.c_str(), beta, run.rows.back().phi - run.rows[i_settle].phi, a.t, b.t,
              all.max_support_slip, ground_slip, slip_leg, slip_t, ground_slip_window, vel_err, yaw_err, all.min_support_legs,
              all.min_stability_margin, worst_frac, std::abs(mean_frac - beta) / beta, tick_fraction, frac_report.c_str(), clearance, win.max_switch_foot_speed,
              win.max_transfer_foot_speed);
}

TEST_P(ConstantCommand, WalksAsCommanded) { check_constant_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(KinematicWalk, ConstantCommand, ::testing::ValuesIn(constant_cases()),
                         [](const ::testing::TestParamInfo<ConstantCase>& p) { return p.param.name; });

// ----------------------------------------------------------------------------------------
// 2. A step in heading through the input filter (§3.2).
// ----------------------------------------------------------------------------------------

/// The worst foot speed in {W} at a support/transfer switch: over the control tick before
/// the switch and the tick of it (the first after the broadcast that switched the leg), over
/// rows [begin, end).  (Later ticks are the transfer's own motion, which the smoothstep
/// stages start from rest.)
double switch_speed(const SimRun& run, std::size_t begin, std::size_t end, int* leg = nullptr, double* t = nullptr) {
  double worst = 0.0;
  for (std::size_t i = std::max<std::size_t>(begin, 2); i + 1 < end && i + 1 < run.rows.size(); ++i)
    for (std::size_t k = 0; k < 6; ++k) {
      if (run.rows[i - 1].legs[k].support == run.rows[i].legs[k].support) continue;
      for (std::size_t j = i - 1; j <= i; ++j) {
        const double dt = run.rows[j].t - run.rows[j - 1].t;
        const double v = (run.rows[j].legs[k].foot_W - run.rows[j - 1].legs[k].foot_W).norm() / dt;
        if (v > worst) {
          worst = v;
          if (leg) *leg = static_cast<int>(k) + 1;
          if (t) *t = run.rows[i].t;
        }
      }
    }
  return worst;
}

BodyInputs heading(double speed, double alpha) { return {speed * std::cos(alpha), speed * std::sin(alpha), 0.0, 0.0}; }

// One step time (12 s): docs/gait.md has the same step at other times, where it is not
// always stable.
TEST(KinematicWalk, APi6To5Pi6StepAt12sStaysStableAndSwitchesBelowUMax) {
  constexpr double t_step = 12.0, t_end = 40.0;  // ≥ 2 cycles at α = π/6 after settling
  const CommandFn cmd = [](double t) { return heading(0.02, t < t_step - 1e-9 ? kPi / 6 : 5 * kPi / 6); };
  const SimRun run = simulate(GaitConfig{}, cmd, t_end);
  ASSERT_TRUE(run.init_ok) << run.why;
  EXPECT_FALSE(run.halt.halted) << "t = " << run.halt.time << ": " << run.halt.reason;
  const double u_max = run.models.brain.u_max;
  const std::size_t i_settle = first_row_at(run, kSettle), i_step = first_row_at(run, t_step);
  const WalkMetrics all = metrics(run, 0, run.rows.size());
  const WalkMetrics before = metrics(run, i_settle, i_step);
  const WalkMetrics after = metrics(run, i_step - 1, run.rows.size());
  int leg_b = 0, leg_a = 0;
  double t_b = 0.0, t_a = 0.0;
  const double around_before = switch_speed(run, i_settle, i_step, &leg_b, &t_b);
  const double around_after = switch_speed(run, i_step - 1, run.rows.size(), &leg_a, &t_a);
  // The same step with the filter all but off (cut-off 4.5 Hz at 10 Hz), for scale.
  GaitConfig fast;
  fast.input_cutoff = 4.5;
  const SimRun raw = simulate(fast, cmd, t_end);
  const std::size_t j_step = first_row_at(raw, t_step);
  const WalkMetrics raw_after = metrics(raw, j_step - 1, raw.rows.size());
  const Stability st = stability(run, 0, run.rows.size());
  std::printf("[heading step] min S_M %.3f at t %.2f, min feet %d at t %.2f\n", st.min_sm, st.t_sm, st.min_feet, st.t_feet);
  std::printf("[heading step] switch speed before the step %.4f m/s (around: %.4f, leg %d t %.2f), "
              "after %.4f m/s (around: %.4f, leg %d t %.2f); transfer speed %.4f; min S_M %.3f, "
              "min feet %d | unfiltered: switch %.4f m/s, min S_M %.3f, min feet %d, halted %d %s\n",
              before.max_switch_foot_speed, around_before, leg_b, t_b, after.max_switch_foot_speed, around_after,
              leg_a, t_a, after.max_transfer_foot_speed, all.min_stability_margin, all.min_support_legs,
              raw_after.max_switch_foot_speed, raw_after.min_stability_margin, raw_after.min_support_legs,
              raw.halt.halted ? 1 : 0, raw.halt.reason.c_str());
  // No switch with the foot faster than U_max (the premise of the filter's tuning, §3.2).
  EXPECT_LE(after.max_switch_foot_speed, u_max) << "WalkMetrics switch speed after the step";
  EXPECT_LE(around_after, u_max) << "leg " << leg_a << " switched at t = " << t_a;
  // Statically stable throughout.
  EXPECT_GT(all.min_stability_margin, 0.0);
  EXPECT_GE(all.min_support_legs, 3);
  // The walk went on toward 5π/6: at the end, the heading is the new one.
  EXPECT_NEAR(run.rows.back().alpha, 5 * kPi / 6, 1e-3);
}

// ----------------------------------------------------------------------------------------
// 3. Signed kinematic period (Orin, §3.2; GaitConfig::signed_period).
// ----------------------------------------------------------------------------------------

// Back and forth at ±2 cm/s, a quarter gait cycle each way, through the 0.6 Hz input filter,
// for 60 s: the signed period against the unsigned one (docs/gait.md).
TEST(KinematicWalk, SignedPeriodRetracesBackAndForth) {
  // The gait period at v_x = 0.02 m/s, measured.
  const SimRun fwd = simulate(GaitConfig{}, [](double) { return BodyInputs{0.02, 0, 0, 0}; }, 300.0, 3.0);
  ASSERT_TRUE(fwd.init_ok) << fwd.why;
  const std::size_t s = first_row_at(fwd, kSettle);
  const double period = (fwd.rows.back().t - fwd.rows[s].t) / (fwd.rows.back().phi - fwd.rows[s].phi);
  // A quarter cycle, in whole gait ticks.
  const double quarter = std::max(0.1, std::round(period / 4.0 / 0.1) * 0.1);
  const CommandFn cmd = [quarter](double t) {
    const long n = std::lround(std::floor((t + 1e-9) / quarter));
    return BodyInputs{n % 2 == 0 ? 0.02 : -0.02, 0, 0, 0};
  };
  constexpr double t_end = 60.0;
  GaitConfig with;
  with.signed_period = true;
  const SimRun a = simulate(GaitConfig{}, cmd, t_end);
  const SimRun b = simulate(with, cmd, t_end);
  ASSERT_TRUE(a.init_ok && b.init_ok);
  EXPECT_FALSE(a.halt.halted) << "unsigned: t = " << a.halt.time << ": " << a.halt.reason;
  EXPECT_FALSE(b.halt.halted) << "signed: t = " << b.halt.time << ": " << b.halt.reason;
  // Over the same window: the whole run, up to the first halt if any (a halt fails below).
  const double t_stop = std::min(a.rows.back().t, b.rows.back().t);
  const int n_unsigned = lift_offs(a, 0, first_row_at(a, t_stop) + 1);
  const int n_signed = lift_offs(b, 0, first_row_at(b, t_stop) + 1);
  const int f_unsigned = distinct_footholds(a, 0, first_row_at(a, t_stop) + 1, 0.003);
  const int f_signed = distinct_footholds(b, 0, first_row_at(b, t_stop) + 1, 0.003);
  std::printf("[signed period] distinct footholds (3 mm): unsigned %d, signed %d\n", f_unsigned, f_signed);
  const Stability sa = stability(a, 0, a.rows.size()), sb = stability(b, 0, b.rows.size());
  std::printf("[signed period] unsigned: min S_M %.3f at t %.2f, min feet %d at t %.2f; signed: min S_M %.3f at t "
              "%.2f, min feet %d at t %.2f; window 0-%.1f s; signed halt: %s\n",
              sa.min_sm, sa.t_sm, sa.min_feet, sa.t_feet, sb.min_sm, sb.t_sm, sb.min_feet, sb.t_feet, t_stop,
              b.halt.halted ? (std::to_string(b.halt.time) + " " + b.halt.reason).c_str() : "none");
  const WalkMetrics ma = metrics(a, 0, a.rows.size()), mb = metrics(b, 0, b.rows.size());
  std::printf("[signed period] period %.2f s, quarter %.1f s; lift-offs until %.1f s: unsigned %d, signed %d; "
              "phi advance unsigned %.2f signed %.2f; min S_M %.3f / %.3f; slip %.3g / %.3g m\n",
              period, quarter, t_stop, n_unsigned, n_signed, a.rows.back().phi, b.rows.back().phi,
              ma.min_stability_margin, mb.min_stability_margin, ma.max_support_slip, mb.max_support_slip);
  // Footholds do not churn: the signed period returns its feet to the points they lifted
  // from, so it uses at most a quarter of the unsigned period's distinct footholds (which
  // walks on, forward and back, placing new ones).  It does not lift less often: the legs
  // whose hand-over falls inside the oscillation retrace it at every reversal.
  EXPECT_LE(4 * f_signed, f_unsigned);
  // Statically stable through every reversal, with no support foot slipping (ideal joints:
  // the 0.1 mm of the constant-command tests).
  EXPECT_GT(mb.min_stability_margin, 0.0);
  EXPECT_GE(mb.min_support_legs, 3);
  EXPECT_LT(mb.max_support_slip, 1e-4);
  // (The unsigned period is the baseline, not the subject: under this command it dips to
  // S_M ≈ −0.005 around 45 s — printed above, not asserted.)
  EXPECT_GE(ma.min_support_legs, 3) << "unsigned";
}

// ----------------------------------------------------------------------------------------
// 4. Determinism.
// ----------------------------------------------------------------------------------------

bool same_row(const TelemetryRow& a, const TelemetryRow& b) {
  bool same = a.t == b.t && a.phi == b.phi && a.beta == b.beta && a.alpha == b.alpha && a.body_x == b.body_x &&
              a.body_y == b.body_y && a.body_z == b.body_z && a.body_yaw == b.body_yaw &&
              a.stability_margin == b.stability_margin && a.cmd_vx == b.cmd_vx && a.cmd_vz == b.cmd_vz &&
              a.cmd_wy == b.cmd_wy;
  for (std::size_t k = 0; k < 6; ++k) {
    const auto& p = a.legs[k];
    const auto& q = b.legs[k];
    same = same && p.support == q.support && p.phase == q.phase && p.foot_W == q.foot_W && p.contact == q.contact &&
           p.L1 == q.L1 && p.L2 == q.L2 && p.theta3 == q.theta3 && p.pwm == q.pwm && p.brake == q.brake &&
           p.fault == q.fault;
  }
  return same;
}

TEST(KinematicWalk, IdenticalRunsGiveIdenticalTelemetry) {
  const CommandFn cmd = [](double t) {
    if (t < 8.0) return BodyInputs{0.02, 0.0, 0.0, 0.0};
    if (t < 16.0) return BodyInputs{0.0, -0.015, 0.06, 0.0};
    return BodyInputs{-0.01, 0.01, -0.05, 0.0};
  };
  const SimRun a = simulate(GaitConfig{}, cmd, 25.0);
  const SimRun b = simulate(GaitConfig{}, cmd, 25.0);
  ASSERT_TRUE(a.init_ok && b.init_ok);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    if (!same_row(a.rows[i], b.rows[i])) ++differ;
  EXPECT_EQ(differ, 0u);
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    EXPECT_EQ(hexplorer::sim::telemetry_csv_row(a.rows[i], false), hexplorer::sim::telemetry_csv_row(b.rows[i], false))
        << "row " << i;
}

}  // namespace
