// The plant backend of the simulation (sim/plant_simulation.hpp): the brain and six leg
// nodes on the plant's motor models, the body on a stand — the thesis's "swimming" (§5.4).
//  (a) foot 1 in the leg-1 frame follows the kinematic simulation's trajectory (thesis
//      Fig. 5.8, the real robot swimming, vs Fig. 5.9, the kinematic simulation) for the
//      three swimming commands; a PNG of both is written into the test's binary dir;
//  (b) the thesis's failure: leg 5's hip encoder dies during support mid-walk → safe halt
//      within 100 ms of the encoder's death, the halt names leg 5 and the encoder, every
//      motor stays braked afterwards (telemetry), the app's report says so;
//  (c) `--inject-fault` syntax errors, in the parser and through the app.
//
// The gait is asked for U_max = 2.5 cm/s (the drives reach 5 cm/s at the foot, but the
// gait's three-stage transfer peaks at ≈ 2.5 U_max; at 5 cm/s transfers fall short and the
// phase runs away, §5.4).  The comparison window is t ∈ [kT0, kT1] of the walk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/plot/plot.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/sim/plant_simulation.hpp"
#include "app_runner.hpp"
#include "shipped_model.hpp"
#include "temp_files.hpp"

namespace {

using hexplorer::kLegSlots;
using hexplorer::LegNumber;
using hexplorer::LegSlot;
using hexplorer::RobotModel;
using hexplorer::gait::BodyInputs;
using hexplorer::sim::PlantFault;
using hexplorer::sim::PlantFaultKind;
using hexplorer::sim::PlantSimulation;
using hexplorer::sim::PlantSimulationConfig;
using hexplorer::sim::TelemetryRow;
namespace fs = std::filesystem;
namespace control = hexplorer::control;

constexpr double kUMax = 0.025;
constexpr double kInf = std::numeric_limits<double>::infinity();

const RobotModel& robot() { return hexplorer::test::shipped_robot(); }

std::string fmt_name(const char* name) { return std::string("plant_swim_foot1_") + name + ".png"; }

fs::path binary_dir();
#ifdef HEXPLORER_SIM_APP
std::vector<std::string> fault_args(double t_inject, const fs::path& dir) {
  char t[32];
  std::snprintf(t, sizeof t, "%.2f", t_inject);
  // --on-leg-fault halt: the library's default, which the simulation above runs on (the app's
  // default, walk-on, parks the leg instead).
  return {"--backend", "plant", "--vx", "0.01", "--duration", std::to_string(t_inject + 3.0), "--inject-fault",
          std::string(t) + ":5:hip-encoder", "--on-leg-fault", "halt", "--telemetry", (dir / "telemetry.csv").string(),
          "--report", (dir / "report.json").string(), "--quiet"};
}
#endif

fs::path binary_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

/// Foot 1 in the leg-1 frame from a telemetry row (any backend: undoes the body pose).
Eigen::Vector3d foot1_leg_frame(const TelemetryRow& r) {
  hexplorer::sim::BodyPose X;
  X.x = r.body_x;
  X.z = r.body_z;
  X.yaw = r.body_yaw;
  X.height = r.body_y;
  return hexplorer::sim::leg_from_body(robot().legs[0], robot().rho,
                                       hexplorer::sim::body_from_world(X, r.legs[0].foot_W));
}

struct Trace {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  std::vector<bool> support;
  std::vector<BodyInputs> cmd;  ///< the brain's filtered command (the legs' I)
};

Trace kinematic_trace(const BodyInputs& cmd, double duration) {
  RobotModel rm = robot();
  rm.u_max = kUMax;  // the same gait as the plant run's
  hexplorer::sim::KinematicSimulation sim;
  std::string why;
  Trace tr;
  if (!sim.init(rm, {}, &why)) {
    ADD_FAILURE() << why;
    return tr;
  }
  const auto sink = [&](const TelemetryRow& r) {
    tr.t.push_back(r.t);
    tr.p.push_back(foot1_leg_frame(r));
    tr.support.push_back(r.legs[0].support);
  };
  sink(sim.last_row());
  while (sim.time() + 1e-9 < duration && !sim.halt().halted) sim.gait_tick(cmd, sink);
  EXPECT_FALSE(sim.halt().halted) << sim.halt().reason;
  return tr;
}

struct PlantRun {
  Trace trace;
  std::vector<TelemetryRow> rows;
  double homing_time = 0, bring_up_time = 0;
  hexplorer::sim::Halt halt;
};

PlantRun plant_trace(const BodyInputs& cmd, double duration) {
  PlantSimulationConfig pc;
  pc.homing_telemetry = false;
  PlantSimulation sim;
  std::string why;
  PlantRun run;
  if (!sim.init(robot(), pc, &why)) {
    ADD_FAILURE() << why;
    return run;
  }
  const auto sink = [&](const TelemetryRow& r) {
    run.trace.t.push_back(r.t);
    run.trace.p.push_back(foot1_leg_frame(r));
    run.trace.support.push_back(r.legs[0].support);
    run.trace.cmd.push_back(BodyInputs{r.cmd_vx, r.cmd_vz, r.cmd_wy, 0.0});
  };
  EXPECT_TRUE(sim.bring_up(nullptr)) << sim.halt().reason;
  sink(sim.last_row());
  while (sim.time() + 1e-9 < duration && !sim.halt().halted) sim.gait_tick(cmd, sink);
  run.homing_time = sim.homing_time();
  run.bring_up_time = sim.bring_up_time();
  run.halt = sim.halt();
  return run;
}

/// RMS of |p_plant(t) − p_kin(t − lag)| over plant times t ∈ [t0, t1] (rows at 100 Hz on
/// both, t = 0 at the first broadcast), on the axes selected by `axes` (1 or 0 each).
double rms_error(const Trace& plant, const Trace& kin, double t0, double t1, double lag,
                 const Eigen::Vector3d& axes = Eigen::Vector3d::Ones()) {
  double sum = 0;
  int n = 0;
  const long shift = std::lround(lag / 0.01);
  for (std::size_t j = 0; j < plant.t.size(); ++j) {
    if (plant.t[j] < t0 - 1e-9 || plant.t[j] > t1 + 1e-9) continue;
    const long k = std::lround(plant.t[j] / 0.01) - shift;
    if (k < 0 || k >= static_cast<long>(kin.t.size())) return kInf;
    sum += (plant.p[j] - kin.p[static_cast<std::size_t>(k)]).cwiseProduct(axes).squaredNorm();
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : kInf;
}

/// The support strokes compared as shapes: over the rows of t ∈ [t0, t1] where BOTH feet
/// are in support (maximal common runs of at least `min_len` s after `settle` s), the
/// displacement of each foot from the run's start `settle` s after it began (the plant foot
/// lands with a transient: the hip reverses through its backlash and the height loop takes
/// the landing); RMS of the difference (plant − kinematic) [m].
struct StrokeError {
  double rms = kInf;
  double covered = 0.0;  ///< seconds of common support compared
  int runs = 0;
};
StrokeError stroke_error(const Trace& plant, const Trace& kin, double t0, double t1, double min_len = 0.3,
                         double settle = 0.0) {
  StrokeError out;
  double sum = 0;
  int n = 0;
  const std::size_t m = std::min(plant.t.size(), kin.t.size());
  std::size_t k = 0;
  while (k < m) {
    if (plant.t[k] < t0 - 1e-9 || plant.t[k] > t1 + 1e-9 || !plant.support[k] || !kin.support[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e + 1 < m && plant.support[e + 1] && kin.support[e + 1] && plant.t[e + 1] <= t1 + 1e-9) ++e;
    const std::size_t k0 = k;
    while (k < e && plant.t[k] < plant.t[k0] + settle - 1e-9) ++k;
    if (plant.t[e] - plant.t[k] >= min_len) {
      for (std::size_t j = k; j <= e; ++j)
        sum += ((plant.p[j] - plant.p[k]) - (kin.p[j] - kin.p[k])).squaredNorm();
      n += static_cast<int>(e - k + 1);
      out.covered += plant.t[e] - plant.t[k];
      ++out.runs;
    }
    k = e + 1;
  }
  if (n > 0) out.rms = std::sqrt(sum / n);
  return out;
}

/// How well the plant's support strokes follow eq. 3.26's integral (the thesis's support
/// control has no position feedback, §5.2.1): for each support run of the plant foot in
/// t ∈ [t0, t1], from `settle` s after touch-down, the foot's path against eq. 3.26
/// integrated (midpoint rule, 100 Hz) from the foot's own position then, under the same
/// filtered command; RMS of the horizontal (x, z) difference [m] and the largest end drift.
constexpr double kSupportHeight = -0.245;  ///< y_support in {L} [m]
constexpr double kDownHeight = 0.003;      ///< the gait's early_touchdown_height [m]
struct Tracking {
  double rms = kInf, worst_end = 0.0;
  int runs = 0;
};
Tracking support_tracking(const Trace& plant, double t0, double t1, double settle) {
  Tracking out;
  const hexplorer::LegModel& leg = robot().legs[0];
  double sum = 0;
  int n = 0;
  std::size_t k = 0;
  while (k < plant.t.size()) {
    if (!plant.support[k] || plant.t[k] < t0 - 1e-9 || plant.t[k] > t1 + 1e-9) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e + 1 < plant.t.size() && plant.support[e + 1] && plant.t[e + 1] <= t1 + 1e-9) ++e;
    // Touch-down: the first row of the run with the foot down — within the gait's early
    // touch-down height (3 mm) of the support height.  A support that begins with the foot
    // still in the air (start-up transfers squeezed beyond the drives) finishes its transfer
    // under position control first (leg_walking.hpp); the ground point exists from there.
    std::size_t td = k;
    while (td < e && plant.p[td].y() > kSupportHeight + kDownHeight) ++td;
    std::size_t a = td;
    while (a < e && plant.t[a] < plant.t[td] + settle - 1e-9) ++a;
    if (plant.t[e] - plant.t[a] >= 0.5 && e + 1 < plant.t.size()) {  // complete runs only
      Eigen::Vector3d p = plant.p[a];
      double err = 0;
      for (std::size_t j = a + 1; j <= e; ++j) {
        const double dt = plant.t[j] - plant.t[j - 1];
        const BodyInputs& I = plant.cmd[j];
        const Eigen::Vector3d v0 = hexplorer::gait::support_foot_velocity(I, leg.delta, robot().rho, p);
        p += dt * hexplorer::gait::support_foot_velocity(I, leg.delta, robot().rho, Eigen::Vector3d(p + 0.5 * dt * v0));
        const Eigen::Vector3d d = plant.p[j] - p;
        err = std::hypot(d.x(), d.z());
        sum += err * err;
        ++n;
      }
      out.worst_end = std::max(out.worst_end, err);
      ++out.runs;
    }
    k = e + 1;
  }
  if (n > 0) out.rms = std::sqrt(sum / n);
  return out;
}

}  // namespace

// ------------------------------------------------------------------ (a) swimming

struct SwimCase {
  const char* name;
  BodyInputs cmd;
  double stroke_tolerance;  ///< [m], see kStrokeTolerance
};

class Swimming : public ::testing::TestWithParam<SwimCase> {};

// Window t ∈ [kT0, kT1] of the walk: from 0.5 s (the first broadcast's transients: the
// legs leave the braked start pose) to 40 s (≈ 5 kinematic cycles at v_x = 0.01).  The plant
// walk must run clean through it.
constexpr double kT0 = 0.5, kT1 = 40.0;
// Tolerance of the stroke shapes: 2 mm ≈ twice the hip's backlash at the foot (0.01 rad at
// ≈ 0.1 m, which the velocity loop on the axle encoder sees but cannot remove) plus a few
// hip encoder counts (0.0031 rad ≈ 0.3 mm each).  Measured 0.43–1.02 mm (translation, 0.5 s after touch-down; 2.5–3.4 mm from touch-down).
constexpr double kStrokeTolerance = 0.002;
// In pure rotation the support stroke is an arc about the body axis whose radial part
// depends on where the foot landed: the plant's foot touches down ≈ 5 mm (in z) from the
// kinematic one, which bends the x-arc by up to ≈ 3 mm over a stroke (measured 1.6 mm).
// The support control itself is judged by the tracking below (eq. 3.26 from the plant's
// own touch-down), which does not depend on the landing point.
constexpr double kStrokeToleranceRotation = 0.004;
// The touch-down transient left out of the stroke comparison [s] (both runs' strokes last
// 2–8 s here).  With it the RMS is printed too ("from touch-down").
constexpr double kSettle = 0.5;
// Absolute RMS (no alignment): what is left is the phase offset of the plant's gait
// against the kinematic one (its transfers land a few tenths of a second early or late, so
// φ drifts) — measured 20.0, 24.9 and 18.6 mm over 40 s (v_x, v_x = v_z, ω_y); 30 mm
// bounds it.  The lift must reach 90 % of the
// kinematic one (measured 40.3–40.7 mm of 39.6–40.0 mm).
constexpr double kAbsoluteTolerance = 0.030;
// Support tracking against eq. 3.26's own integral from the plant foot at touch-down (where
// a foot on the ground would stay): the position loop (leg_walking.hpp, 4/s) holds it within
// a few hip counts at the foot (0.0031 rad ≈ 0.3 mm at 0.1 m each) and below the backlash
// the axle encoder cannot see (0.01 rad ≈ 1 mm): 1 mm, RMS and at the end of every stroke.
// Measured from touch-down 0.17–0.39 mm RMS, end ≤ 0.39 mm (without the loop: docs/tuning.md).
constexpr double kTrackingTolerance = 0.001;

TEST_P(Swimming, FootOneFollowsTheKinematicTrajectory) {
  const SwimCase& c = GetParam();
  const double duration = kT1 + 1.0;
  const Trace kin = kinematic_trace(c.cmd, duration);
  const PlantRun pr = plant_trace(c.cmd, duration);
  ASSERT_FALSE(pr.trace.t.empty());
  ASSERT_GT(pr.trace.t.back(), kT1) << "the plant walk halted inside the window: " << pr.halt.reason;
  const StrokeError se = stroke_error(pr.trace, kin, kT0, kT1, 0.3, kSettle);
  const StrokeError se_all = stroke_error(pr.trace, kin, kT0, kT1);
  const Tracking tr = support_tracking(pr.trace, kT0, kT1, kSettle);
  const Tracking tr0 = support_tracking(pr.trace, kT0, kT1, 0.0);
  const double abs3d = rms_error(pr.trace, kin, kT0, kT1, 0.0);
  const double abs_h = rms_error(pr.trace, kin, kT0, kT1, 0.0, {1, 0, 1});
  double lift_plant = 0, lift_kin = 0;
  for (std::size_t k = 0; k < pr.trace.t.size(); ++k)
    if (pr.trace.t[k] >= kT0 && pr.trace.t[k] <= kT1) lift_plant = std::max(lift_plant, pr.trace.p[k].y() + 0.245);
  for (std::size_t k = 0; k < kin.t.size(); ++k)
    if (kin.t[k] >= kT0 && kin.t[k] <= kT1) lift_kin = std::max(lift_kin, kin.p[k].y() + 0.245);
  std::printf("[%s] homing %.2f s (bring-up %.2f s); walk %s at %.2f s%s%s\n"
              "  support strokes in [%.1f, %.1f] s, %.1f s after touch-down: RMS %.3f mm over %.2f s of common support (%d runs)\n"
              "  absolute (no alignment beyond t = 0 at the first broadcast): RMS 3D %.1f mm, horizontal %.1f mm;"
              " highest lift plant %.1f mm vs kinematic %.1f mm\n",
              c.name, pr.homing_time, pr.bring_up_time, pr.halt.halted ? "halted" : "still running",
              pr.halt.halted ? pr.halt.time : pr.trace.t.back(), pr.halt.halted ? ": " : "", pr.halt.reason.c_str(),
              kT0, kT1, kSettle, 1e3 * se.rms, se.covered, se.runs, 1e3 * abs3d, 1e3 * abs_h, 1e3 * lift_plant, 1e3 * lift_kin);
  EXPECT_GE(se.covered, 10.0) << "too little common support to compare";
  EXPECT_LE(se.rms, c.stroke_tolerance);
  EXPECT_LE(abs3d, kAbsoluteTolerance);
  EXPECT_GE(lift_plant, 0.9 * lift_kin);
  std::printf("  support strokes from touch-down (no settling): RMS %.3f mm\n"
              "  support vs eq. 3.26 integrated from the plant foot (%d runs, %.1f s after touch-down): RMS %.3f mm, "
              "worst end drift %.3f mm; from touch-down: RMS %.3f mm, worst end drift %.3f mm\n",
              1e3 * se_all.rms, tr.runs, kSettle, 1e3 * tr.rms, 1e3 * tr.worst_end, 1e3 * tr0.rms, 1e3 * tr0.worst_end);
  EXPECT_GE(tr0.runs, 3);
  EXPECT_LE(tr0.rms, kTrackingTolerance);
  EXPECT_LE(tr0.worst_end, kTrackingTolerance);

  // The picture: both traces, x, y, z against t.
  const fs::path png = binary_dir() / fmt_name(c.name);
  hexplorer::plot::Figure fig(1100, 850, 3, 1);
  const char* axis[3] = {"x [m]", "y [m]", "z [m]"};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> tk, vk, tp, vp;
    for (std::size_t k = 0; k < kin.t.size(); ++k) {
      tk.push_back(kin.t[k]);
      vk.push_back(kin.p[k](a));
    }
    for (std::size_t k = 0; k < pr.trace.t.size(); ++k) {
      tp.push_back(pr.trace.t[k]);
      vp.push_back(pr.trace.p[k](a));
    }
    hexplorer::plot::Axes& ax = fig.axes(a);
    if (a == 0) ax.title(std::string("Foot 1 in the leg-1 frame, swimming (") + c.name + "): kinematic vs plant");
    ax.ylabel(axis[a]);
    if (a == 2) ax.xlabel("t [s] (0 = first broadcast, after homing)");
    ax.line(tk, vk, {.color = hexplorer::plot::kBlue, .label = "kinematic (Fig. 5.9)"});
    ax.line(tp, vp, {.color = hexplorer::plot::kRed, .label = "plant, on a stand (Fig. 5.8)"});
    ax.vline(kT0, {.color = hexplorer::plot::kGrey, .dash = hexplorer::plot::Dash::kDotted});
    ax.vline(kT1, {.color = hexplorer::plot::kGrey, .dash = hexplorer::plot::Dash::kDotted});
  }
  std::string why;
  ASSERT_TRUE(fig.save_png(png.string(), &why)) << why;
  std::printf("  plot: %s\n", png.string().c_str());
}

INSTANTIATE_TEST_SUITE_P(
    Plant, Swimming,
    ::testing::Values(SwimCase{"vx", BodyInputs{0.01, 0.0, 0.0, 0.0}, kStrokeTolerance},
                      SwimCase{"vx_vz", BodyInputs{-0.01, -0.01, 0.0, 0.0}, kStrokeTolerance},
                      SwimCase{"wy", BodyInputs{0.0, 0.0, 0.15, 0.0}, kStrokeToleranceRotation}),
    [](const ::testing::TestParamInfo<SwimCase>& i) { return std::string(i.param.name); });

// ------------------------------------------------------------------ (b) leg 5's hip encoder

namespace {

/// Path of the hexplorer-sim binary of this build tree (tests/sim → apps/hexplorer-sim).
/// The hexplorer-sim binary of this build tree (a build dependency of this test when the
/// apps are built; without them the app checks below are not compiled).
#ifdef HEXPLORER_SIM_APP
fs::path sim_app() { return fs::path(HEXPLORER_SIM_APP); }
#endif

#ifdef HEXPLORER_SIM_APP
/// Runs the app with `args` (run_app, scratch files in a fresh folder); its exit status
/// and its stdout followed by its stderr.
int run(const std::vector<std::string>& args, std::string& output) {
  return hexplorer::test::run_app(HEXPLORER_SIM_APP, args, hexplorer::test::fresh_temp_dir("hexplorer-plant", "app"),
                                  output);
}
#endif

}  // namespace

TEST(PlantFault, LegFiveHipEncoderDiesInSupportSafeHaltWithin100ms) {
  PlantSimulationConfig pc;
  pc.homing_telemetry = false;
  PlantSimulation sim;
  std::string why;
  ASSERT_TRUE(sim.init(robot(), pc, &why)) << why;
  ASSERT_TRUE(sim.bring_up(nullptr)) << sim.halt().reason;
  const BodyInputs cmd{0.01, 0.0, 0.0, 0.0};
  std::vector<TelemetryRow> rows;
  const auto sink = [&](const TelemetryRow& r) { rows.push_back(r); };
  // Mid-walk (after 3 s), leg 5 well inside a support phase, as in the thesis.
  while (sim.time() < 3.0 && !sim.halt().halted) sim.gait_tick(cmd, sink);
  const auto in_support = [&] {
    const control::LegNodeState& s = sim.leg(LegNumber(5)).state();
    return s.gait.phase.support && s.motion.support && s.gait.phase.phi_S > 0.1 && s.gait.phase.phi_S < 0.6;
  };
  while (!in_support() && sim.time() < 10.0 && !sim.halt().halted) sim.gait_tick(cmd, sink);
  ASSERT_FALSE(sim.halt().halted) << sim.halt().reason;
  ASSERT_TRUE(in_support()) << "leg 5 never in mid-support by 10 s";
  const double t_inject = sim.time();
  sim.inject(PlantFault{t_inject, LegNumber(5), PlantFaultKind::kHipEncoder});
  while (sim.time() < t_inject + 3.0) sim.gait_tick(cmd, sink);

  const hexplorer::sim::Halt& h = sim.halt();
  ASSERT_TRUE(h.halted);
  EXPECT_EQ(h.leg, 5);
  EXPECT_NE(h.reason.find("leg 5"), std::string::npos) << h.reason;
  EXPECT_NE(h.reason.find("encoder"), std::string::npos) << h.reason;
  EXPECT_NE(h.reason.find("hip"), std::string::npos) << h.reason;
  EXPECT_EQ(sim.brain().halt.reason, control::FaultReason::kEncoder);
  const double t_fault = sim.first_fault_time(), t_braked = sim.all_braked_time();
  ASSERT_TRUE(std::isfinite(t_fault));
  ASSERT_TRUE(std::isfinite(t_braked)) << "some motor still runs at the end";
  // Within 100 ms of the encoder's death (the requirement), the halt itself one
  // control tick after the detection.
  EXPECT_LE(t_braked - t_inject, 0.100 + 1e-9);
  EXPECT_LE(t_braked - t_fault, 0.010 + 1e-9);
  // Telemetry: from the halt on, every motor braked in every row, leg 5 with code 3.
  int after = 0;
  for (const TelemetryRow& r : rows) {
    if (r.t < t_braked - 1e-9) continue;
    ++after;
    for (LegSlot s : kLegSlots) {
      EXPECT_TRUE(r.legs[s.index()].brake) << "leg " << s.number().value() << " at t = " << r.t;
      EXPECT_EQ(r.legs[s.index()].pwm[2], 0.0);
    }
    EXPECT_EQ(r.legs[LegNumber(5).slot().index()].fault, static_cast<int>(control::FaultReason::kEncoder));
  }
  EXPECT_GT(after, 250);
  std::printf("hip encoder of leg 5 frozen at t = %.2f s (phi_S in support); detected at %.2f s (+%.0f ms); brain "
              "halted at %.2f s; all 18 motors braked at %.2f s = %.0f ms after the encoder died; reason: %s\n",
              t_inject, t_fault, 1e3 * (t_fault - t_inject), h.time, t_braked, 1e3 * (t_braked - t_inject),
              h.reason.c_str());

#ifdef HEXPLORER_SIM_APP
  // The same failure through the app (the simulation is deterministic for a seed).
  const fs::path app = sim_app();
  ASSERT_TRUE(fs::exists(app)) << app;
  const fs::path dir = binary_dir() / "plant_fault_leg5";
  fs::create_directories(dir);
  std::string out;
  const int rc = run(fault_args(t_inject, dir), out);
  EXPECT_EQ(rc, 1) << out;
  const std::string report = hexplorer::test::read_text(dir / "report.json");
  EXPECT_NE(report.find("\"halted\": true"), std::string::npos) << report;
  EXPECT_NE(report.find("\"halt_time\""), std::string::npos);
  EXPECT_NE(report.find("leg 5: encoder"), std::string::npos) << report;
  EXPECT_NE(report.find("joint hip"), std::string::npos) << report;
  // The telemetry: header with the motor columns; the last row all braked.
  std::ifstream tf(dir / "telemetry.csv");
  std::string header, line, last;
  std::getline(tf, header);
  EXPECT_NE(header.find("leg6_fault"), std::string::npos);
  while (std::getline(tf, line))
    if (!line.empty()) last = line;
  std::vector<std::string> cols;
  std::stringstream ls(last);
  for (std::string c; std::getline(ls, c, ',');) cols.push_back(c);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  ASSERT_EQ(cols.size(), names.size());
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k].size() > 6 && names[k].compare(names[k].size() - 6, 6, "_brake") == 0) {
      EXPECT_EQ(cols[k], "1") << names[k];
    }
  std::printf("app: %s\n", dir.string().c_str());
#endif
}

// ------------------------------------------------------------------ (c) --inject-fault syntax

TEST(PlantFault, InjectFaultSpecParses) {
  PlantFault f;
  std::string why;
  ASSERT_TRUE(hexplorer::sim::parse_plant_fault("5.5:5:hip-encoder", f, &why)) << why;
  EXPECT_DOUBLE_EQ(f.time, 5.5);
  EXPECT_EQ(f.leg, LegNumber(5));
  EXPECT_EQ(f.kind, PlantFaultKind::kHipEncoder);
  ASSERT_TRUE(hexplorer::sim::parse_plant_fault("0:1:silent", f, &why)) << why;
  EXPECT_EQ(f.kind, PlantFaultKind::kSilent);
  for (const char* k : {"screw-encoder", "l2-encoder", "estop", "estop-wire"})
    EXPECT_TRUE(hexplorer::sim::parse_plant_fault(std::string("1:2:") + k, f, &why)) << k << ": " << why;
}

TEST(PlantFault, InjectFaultSyntaxErrorsAreClear) {
  struct Case {
    const char* spec;
    const char* message;
  };
  const Case cases[] = {
      {"5:hip-encoder", "three fields"},    {"1:2:3:estop", "three fields"},
      {":5:estop", "time T is missing"},    {"abc:5:estop", "not a number of seconds"},
      {"-1:5:estop", "negative"},           {"nan:5:estop", "not a number of seconds"},
      {"1::estop", "leg is missing"},       {"1:x:estop", "not a number"},
      {"1:7:estop", "not in 1..6"},         {"1:0:estop", "not in 1..6"},
      {"1:5:hip", "unknown kind 'hip'"},    {"1:5:", "unknown kind ''"},
  };
  for (const Case& c : cases) {
    PlantFault f;
    std::string why;
    EXPECT_FALSE(hexplorer::sim::parse_plant_fault(c.spec, f, &why)) << c.spec;
    EXPECT_NE(why.find(c.message), std::string::npos) << c.spec << " -> " << why;
    EXPECT_NE(why.find("T:LEG:KIND"), std::string::npos) << why;
  }
#ifdef HEXPLORER_SIM_APP
  // Through the app: exit code 2 and the message, before any simulation runs.
  const fs::path app = sim_app();
  ASSERT_TRUE(fs::exists(app)) << app;
  std::string out;
  EXPECT_EQ(run({"--backend", "plant", "--duration", "1", "--inject-fault", "1:9:estop"}, out), 2) << out;
  EXPECT_NE(out.find("not in 1..6"), std::string::npos) << out;
  EXPECT_EQ(run({"--backend", "plant", "--duration", "1", "--inject-fault", "1:5:wheel"}, out), 2) << out;
  EXPECT_NE(out.find("unknown kind 'wheel'"), std::string::npos) << out;
  EXPECT_EQ(run({"--backend", "kinematic", "--duration", "1", "--on-leg-fault", "sideways"}, out), 2) << out;
  EXPECT_NE(out.find("--on-leg-fault: sideways not in {halt,walk-on}"), std::string::npos) << out;
#endif
}
