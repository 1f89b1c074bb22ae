// hexplorer-tables: regenerates docs/results.md — the thesis's Tables 4.3–4.7 (§4.2.2–4.2.3)
// run on our robot with the thesis's inputs, five gait cycles from standing, for the
// first-order, quadratic and exact temporal margins and both foothold methods, our numbers
// beside the thesis's, plus the gait diagnostics that explain the differences.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/gait/brain.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/sim/walk_metrics.hpp"

namespace {

using namespace hexplorer;
using gait::FootholdMethod;
using gait::MarginMethod;

constexpr double kCycles = 5.0;        // φ − φ0 ≥ 5 ends a run
constexpr double kMaxTime = 600.0;     // safety cap on simulated time [s]
constexpr double kClearly = 0.10;      // "clearly further": at least +10 %

/// The four distinct inputs of Tables 4.3–4.7 (4.3 and 4.6 share one).
struct Input {
  const char* key;
  gait::BodyInputs I;
  const char* label;
};
const std::array<Input, 4> kInputs = {{
    {"rot", {0.0, 0.0, 0.15, 0.0}, "v_x = 0, v_z = 0, ω_y = 0.15 rad/s"},
    {"little", {-0.01, -0.01, 0.05, 0.0}, "v_x = −0.01 m/s, v_z = −0.01 m/s, ω_y = 0.05 rad/s"},
    {"trans", {0.02, 0.0, 0.0, 0.0}, "v_x = 0.02 m/s, v_z = 0, ω_y = 0"},
    {"rottrans", {-0.01, -0.01, 0.15, 0.0}, "v_x = −0.01 m/s, v_z = −0.01 m/s, ω_y = 0.15 rad/s"},
}};

constexpr std::array<MarginMethod, 3> kMargins = {MarginMethod::kFirstOrder, MarginMethod::kQuadratic,
                                                  MarginMethod::kExact};
constexpr std::array<FootholdMethod, 2> kFootholds = {FootholdMethod::kCircle, FootholdMethod::kMargin};

/// Per-leg gait diagnostics of one run.
struct LegDiag {
  int boundary_phases = 0;   ///< support phases ended by the leg reaching its CWV boundary
  long limiting_ticks = 0;   ///< gait ticks at which this leg set the phase rate (min τ_i)
  int strokes = 0;           ///< completed support strokes (touch-down seen, then lift-off)
  double stroke_sum = 0.0;   ///< sum of their chord lengths in {L_i} [m]
  std::array<int, 4> exit_edge{};  ///< lift-offs nearest: radial θ3_max, outer, radial θ3_min, inner
};

struct RunResult {
  sim::WalkMetrics m;
  sim::Halt halt;
  double min_scale = 1.0;    ///< smallest brain input scale during the run
  double final_scale = 1.0;  ///< the scale at the end (filter settled)
  double final_beta = 1.0;   ///< β at the end
  long ticks = 0;
  double drag_m = 0.0;       ///< largest move of a foot on the ground in one control tick [m]
  double drag_t = 0.0;       ///< when
  int drag_leg = 0;
  int jumps = 0;             ///< gait ticks at which a support leg was at its boundary
  double jump_phi = 0.0;     ///< φ advanced on those ticks [cycles]
  std::array<LegDiag, 6> legs{};
};

int edge_class(const gait::LegGaitModel& m, const Vec2<double>& p) {
  constexpr int N = gait::kWorkspaceVertices;
  int best = 0;
  double best_d = 1e300;
  for (int k = 0; k < N; ++k) {
    const Vec2<double> a = m.cwv.vertex.col(k), b = m.cwv.vertex.col((k + 1) % N);
    const Vec2<double> e = b - a;
    double t = (p - a).dot(e) / e.squaredNorm();
    t = std::clamp(t, 0.0, 1.0);
    const double d = (a + t * e - p).norm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  // Edges: 0 radial at θ3_max, 1 … N−3 outer chords, N−2 radial at θ3_min, N−1 inner.
  if (best == 0) return 0;
  if (best == N - 2) return 2;
  if (best == N - 1) return 3;
  return 1;
}

bool run_case(const RobotModel& robot, const gait::BodyInputs& raw, MarginMethod margin,
              FootholdMethod foothold, RunResult& out, std::string* why) {
  sim::KinematicSimulationConfig config;
  config.gait.margin = margin;
  config.gait.foothold = foothold;
  sim::KinematicSimulation s;
  if (!s.init(robot, config, why)) return false;
  out = RunResult{};
  // A shadow brain fed the same raw command exposes the input scale (BrainState::input_scale)
  // that the simulation's own brain applies; brain_step is deterministic.
  const gait::BrainModel& bm = s.gait_models().brain;
  gait::BrainState shadow;
  gait::brain_reset(bm, shadow);
  sim::WalkMetricsAccumulator acc;
  acc.add(s.last_row());
  sim::TelemetryRow prev = s.last_row();
  const auto sink = [&](const sim::TelemetryRow& r) {
    acc.add(r);
    for (std::size_t k = 0; k < 6; ++k) {
      if (!(r.legs[k].contact && prev.legs[k].contact)) continue;
      const double d = std::hypot(r.legs[k].foot_W.x() - prev.legs[k].foot_W.x(),
                                  r.legs[k].foot_W.z() - prev.legs[k].foot_W.z());
      if (d > out.drag_m) {
        out.drag_m = d;
        out.drag_t = r.t;
        out.drag_leg = static_cast<int>(k) + 1;
      }
    }
    prev = r;
  };
  std::array<bool, 6> was_support{};
  std::array<bool, 6> have_td{};
  std::array<bool, 6> hit{};
  std::array<Vec2<double>, 6> td{};
  for (int i = 0; i < 6; ++i) was_support[static_cast<std::size_t>(i)] = true;
  while (s.time() < kMaxTime && !s.halt().halted && s.phi() - s.start_phi() < kCycles) {
    gait::brain_step(bm, shadow, raw);
    out.min_scale = std::min(out.min_scale, shadow.input_scale);
    const double phi_before = s.phi();
    s.gait_tick(raw, sink);
    ++out.ticks;
    bool any_boundary = false;
    for (int i = 0; i < 6; ++i)
      if (s.leg_state(i).phase.support && s.leg_state(i).at_boundary) any_boundary = true;
    if (any_boundary) {
      ++out.jumps;
      out.jump_phi += s.phi() - phi_before;
    }
    int limiting = -1;
    double tau_min = 1e300;
    for (int i = 0; i < 6; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const gait::LegGaitState& st = s.leg_state(i);
      const gait::LegGaitModel& lm = s.gait_models().legs[k];
      LegDiag& d = out.legs[k];
      const bool sup = st.phase.support;
      if (sup) {
        if (st.at_boundary) hit[k] = true;
        if (st.at_boundary || (st.tau > 0.0 && st.tau < lm.horizon)) {
          const double tau = st.at_boundary ? 0.0 : st.tau;
          if (tau < tau_min) {
            tau_min = tau;
            limiting = i;
          }
        }
      }
      if (sup && !was_support[k]) {  // new support phase: its foot in {L_i}
        const Eigen::Vector3d pW = s.last_row().legs[k].foot_W;
        const Eigen::Vector3d pL = sim::leg_from_body(robot.legs[k], robot.rho, sim::body_from_world(s.pose(), pW));
        td[k] = Vec2<double>(pL.x(), pL.z());
        have_td[k] = true;
        hit[k] = false;
      } else if (!sup && was_support[k]) {  // lift-off
        const Vec2<double> lo(st.p_liftoff.x(), st.p_liftoff.z());
        if (have_td[k]) {
          ++d.strokes;
          d.stroke_sum += (lo - td[k]).norm();
          ++d.exit_edge[static_cast<std::size_t>(edge_class(lm, lo))];
          if (hit[k]) ++d.boundary_phases;
        }
        have_td[k] = false;
        hit[k] = false;
      }
      was_support[k] = sup;
    }
    if (limiting >= 0) ++out.legs[static_cast<std::size_t>(limiting)].limiting_ticks;
  }
  out.final_scale = shadow.input_scale;
  out.final_beta = shadow.beta;
  out.m = acc.result();
  out.halt = s.halt();
  return true;
}

/// The thesis's numbers: distance, rotation, min S_M, mean S_M; NaN = not given / N/A.
struct Thesis {
  double d, r, smin, smean;
};
constexpr double kNA = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, int prec = 3) {
  if (std::isnan(v)) return "N/A";
  return fmt::format("{:.{}f}", v, prec);
}
std::string pct(double ours, double base) {
  if (!(std::abs(base) > 1e-12)) return "n/a";
  return fmt::format("{:+.1f} %", 100.0 * (ours / base - 1.0));
}

const char* margin_title(MarginMethod m) {
  switch (m) {
    case MarginMethod::kFirstOrder: return "first-order";
    case MarginMethod::kQuadratic: return "quadratic";
    case MarginMethod::kExact: return "exact";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Regenerates docs/results.md: thesis Tables 4.3-4.7 on the Hexplorer model"};
  std::string model_path = HEXPLORER_DEFAULT_MODEL;
  std::string out_path;
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "write the Markdown here (default: stdout)");
  CLI11_PARSE(app, argc, argv);

  const description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) {
    std::fprintf(stderr, "hexplorer-tables: %s\n", loaded.error.message().c_str());
    return 2;
  }
  const RobotModel& robot = *loaded.model;

  // All 4 inputs × 3 margins × 2 footholds.
  std::array<std::array<std::array<RunResult, 2>, 3>, 4> R{};
  std::string why;
  for (std::size_t i = 0; i < kInputs.size(); ++i)
    for (std::size_t mi = 0; mi < kMargins.size(); ++mi)
      for (std::size_t fi = 0; fi < kFootholds.size(); ++fi)
        if (!run_case(robot, kInputs[i].I, kMargins[mi], kFootholds[fi], R[i][mi][fi], &why)) {
          std::fprintf(stderr, "hexplorer-tables: %s\n", why.c_str());
          return 2;
        }

  // Parameters of the gait as built (one model; they do not depend on margin/foothold).
  gait::GaitConfig gc;
  gait::GaitModels gm;
  if (!gait::make_gait_models(robot, gc, gm, &why)) {
    std::fprintf(stderr, "hexplorer-tables: %s\n", why.c_str());
    return 2;
  }

  // Pure rotation, leg 1: footholds and the true strokes from them (see the document).
  struct Geo {
    bool circle;
    std::size_t mi;
    Vec2<double> F;
    double radius, t_true, t_pred, stroke, implied, simulated;
  };
  std::vector<Geo> geo;
  double centre_radius = 0.0, cwv_depth = 0.0, cwv_width = 0.0;
  {
    const gait::LegGaitModel& l = gm.legs[0];
    const gait::BodyInputs I = kInputs[0].I;
    const gait::FootMotion mo = gait::foot_motion(I, l.delta, l.rho);
    const double beta = gait::duty_factor(I.vx, I.vz, I.wy, gm.r_max, robot.u_max);
    centre_radius = std::hypot(l.rho + l.centre(0), l.centre(1));
    cwv_depth = l.cwv.vertex.row(0).maxCoeff() - l.cwv.vertex.row(0).minCoeff();
    cwv_width = l.cwv.vertex.row(1).maxCoeff() - l.cwv.vertex.row(1).minCoeff();
    const std::array<std::pair<bool, std::size_t>, 4> which = {{{true, 0}, {false, 0}, {false, 1}, {false, 2}}};
    for (const auto& [circle, mi] : which) {
      Geo g{};
      g.circle = circle;
      g.mi = mi;
      g.F = gait::select_foothold(circle ? FootholdMethod::kCircle : FootholdMethod::kMargin, kMargins[mi], mo,
                                  l.cwv, l.centre, l.circle_radius, l.horizon);
      g.t_true = gait::temporal_margin(MarginMethod::kExact, mo, l.cwv, g.F, l.horizon, 1e-6).t;
      g.t_pred = gait::temporal_margin(kMargins[mi], mo, l.cwv, g.F, l.horizon, 1e-6).t;
      g.radius = std::hypot(l.rho + g.F(0), g.F(1));
      g.stroke = std::abs(I.wy) * g.t_true;
      g.implied = kCycles * g.stroke / beta;
      g.simulated = R[0][mi][circle ? 0 : 1].m.rotation_rad;
      geo.push_back(g);
    }
  }

  std::string md;
  auto w = [&md](const std::string& s) { md += s; };
  w("# Results: thesis Tables 4.3–4.7 on the Hexplorer model\n\n");
  w("Generated by `hexplorer-tables`; do not edit by hand. Regenerate with\n\n");
  w("```sh\ncmake -S . -B build-tables -G Ninja -DHEXPLORER_BUILD_BENCH=OFF && "
    "ninja -C build-tables hexplorer-tables && "
    "build-tables/apps/hexplorer-tables/hexplorer-tables --out docs/results.md\n```\n\n");
  w(fmt::format("Model: `{}` (robot `{}`).\n\n", "models/hexplorer.urdf", robot.name));

  w("## How the numbers are made\n\n");
  w("Backend: the kinematic simulation (`sim/kinematic_simulation.hpp`, thesis §4.2): the "
    "brain and the six leg nodes of the gait on ideal joints, 10 Hz gait ticks, 100 Hz "
    "control ticks (RK4 on the support legs' joint rates). Each run starts from standing "
    "(every foot at its workspace centre at the support height, φ = φ0 = 0, input filter at "
    "rest) with the constant raw command of the table, which passes through the brain's "
    "0.6 Hz Butterworth filter, and stops at the first gait tick with φ − φ0 ≥ 5.\n\n");
  w("- **Distance (m)**: path length of the body origin over the ground "
    "(`WalkMetrics::distance_m`, sum of |Δ(x, z)| per control tick), as the thesis's "
    "\"total distance travelled\".\n"
    "- **Rotation (rad)**: total |yaw| turned (`WalkMetrics::rotation_rad`).\n"
    "- **S_M**: signed distance from the projected COM (the body origin) to the nearest "
    "edge of the polygon of the feet in contact, divided by the nominal foothold radius R_f "
    "(mean over legs of the horizontal distance body axis → workspace centre); a tripod on "
    "its nominal footholds gives 0.5 (`gait/stability_margin.hpp`). Minimum and mean over "
    "every control tick of the run.\n"
    "- \"Higher-order t_Si\" of the thesis is our **quadratic** margin (eqs. 4.25–4.27, "
    "fit on 0 ≤ ωt ≤ 0.6 rad); the **exact** margin (closed-form arc) is beyond the thesis "
    "and has no thesis column. \"Yoneda\" is the circle foothold (`FootholdMethod::kCircle`, "
    "radius = CWV scale × the inscribed circle of the workspace); \"Proposed\" the margin "
    "foothold under −I(t) from the workspace centre (`kMargin`).\n"
    "- Table 4.5's input is printed \"v_x = 0.02 cm/s\" in the thesis: a unit slip "
    "(SPEC §3), run as 0.02 m/s.\n\n");

  w("## Robot and gait parameters\n\n");
  w(fmt::format("| parameter | value |\n|---|---|\n"));
  w(fmt::format("| ρ (hip radius) | {:.4f} m |\n", robot.rho));
  w(fmt::format("| r_max (eq. 3.12: ρ + outer workspace radius at the support height) | {:.4f} m |\n", gm.r_max));
  w(fmt::format("| U_max (transfer-foot speed) | {:.3f} m/s |\n", robot.u_max));
  w(fmt::format("| CWV scale | {} |\n", gc.cwv_scale));
  w(fmt::format("| support height y_support (leg frame) | {:.3f} m |\n", gc.y_support));
  w(fmt::format("| clearance height y_clear | {:.3f} m |\n", gc.y_clear));
  w(fmt::format("| gait rate / control rate | {} Hz / 100 Hz |\n", gc.gait_rate));
  w(fmt::format("| input filter cut-off | {} Hz |\n", gc.input_cutoff));
  w(fmt::format("| ε (transfer-leg phase increment) | {} |\n", gc.epsilon));
  w(fmt::format("| smallest β let through (brain guard) | {} |\n", gm.brain.beta_min));
  {
    const gait::LegGaitModel& l = gm.legs[0];
    double xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9;
    for (int k = 0; k < gait::kWorkspaceVertices; ++k) {
      xmin = std::min(xmin, l.cwv.vertex(0, k));
      xmax = std::max(xmax, l.cwv.vertex(0, k));
      zmin = std::min(zmin, l.cwv.vertex(1, k));
      zmax = std::max(zmax, l.cwv.vertex(1, k));
    }
    w(fmt::format("| workspace centre, leg 1 (x, z) in {{L}} | ({:.4f}, {:.4f}) m |\n", l.centre(0), l.centre(1)));
    w(fmt::format("| CWV extent, leg 1: radial x ∈ [{:.4f}, {:.4f}], lateral z ∈ [{:.4f}, {:.4f}] | {:.1f} mm × {:.1f} mm |\n",
                  xmin, xmax, zmin, zmax, 1e3 * (xmax - xmin), 1e3 * (zmax - zmin)));
    w(fmt::format("| Yoneda circle radius, leg 1 | {:.4f} m |\n", l.circle_radius));
  }
  w("\nβ and the brain's input scale (BrainState::input_scale, applied when eq. 3.12 would "
    "give β < ½) at the end of each run (filter settled), per input:\n\n");
  w("| input | √(v_x²+v_z²) + \\|ω_y\\| r_max | β (3.12) of the raw input | input scale used | β used |\n|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < kInputs.size(); ++i) {
    const gait::BodyInputs& I = kInputs[i].I;
    const double vav = gait::support_foot_speed_bound(I.vx, I.vz, I.wy, gm.r_max);
    const double beta_raw = gait::duty_factor(I.vx, I.vz, I.wy, gm.r_max, robot.u_max);
    const RunResult& r = R[i][0][1];
    w(fmt::format("| {} | {:.4f} m/s | {:.3f} | {:.4f}{} | {:.3f} |\n", kInputs[i].label, vav, beta_raw,
                  r.final_scale, r.final_scale < 1.0 ? " (**scaled**)" : " (none)", r.final_beta));
  }
  w("\n");

  // ---------------------------------------------------------------------- tables
  auto measures = [](const RunResult& r) {
    return std::array<double, 4>{r.m.distance_m, r.m.rotation_rad, r.m.min_stability_margin,
                                 r.m.mean_stability_margin};
  };
  const std::array<const char*, 4> row_names = {"Distance (m)", "Rotation (rad)", "Minimum S_M", "Mean S_M"};
  auto thesis_arr = [](const Thesis& t) { return std::array<double, 4>{t.d, t.r, t.smin, t.smean}; };
  auto extra_rows = [&](const std::vector<const RunResult*>& runs) {
    std::string s;
    s += "| cycles φ − φ0 |";
    const auto sep = [&](const RunResult* r) { return r == runs.back() ? " |" : " | |"; };
    for (const RunResult* r : runs) s += fmt::format(" {:.3f}{}", r->m.cycles, sep(r));
    s += "\n| duration (s) |";
    for (const RunResult* r : runs) s += fmt::format(" {:.1f}{}", r->m.duration, sep(r));
    s += "\n| halted |";
    for (const RunResult* r : runs) s += fmt::format(" {}{}", r->halt.halted ? "**yes**: " + r->halt.reason : "no", sep(r));
    s += "\n";
    return s;
  };

  // Tables 4.3, 4.4: margins, proposed foothold.
  struct MarginTable {
    const char* title;
    std::size_t input;
    Thesis first, higher;
  };
  const std::array<MarginTable, 2> mtabs = {{
      {"Table 4.3: 5 gait cycles in pure rotation", 0, {0.0, 2.42, 0.33, 0.52}, {0.0, 3.52, 0.32, 0.50}},
      {"Table 4.4: 5 gait cycles with little rotation", 1, {0.37, 1.32, 0.34, 0.50}, {0.38, 1.34, 0.40, 0.50}},
  }};
  // Tables 4.5–4.7: footholds.
  struct FootTable {
    const char* title;
    std::size_t input;
    Thesis yoneda, prop_first, prop_higher;
  };
  const std::array<FootTable, 3> ftabs = {{
      {"Table 4.5: 5 gait cycles in pure translation", 2, {0.32, 0.0, 0.43, 0.48}, {0.33, 0.0, 0.30, 0.46}, {kNA, kNA, kNA, kNA}},
      {"Table 4.6: 5 gait cycles in pure rotation", 0, {0.0, 2.26, 0.40, 0.52}, {0.0, 2.42, 0.33, 0.52}, {0.0, 3.52, 0.32, 0.52}},
      {"Table 4.7: 5 gait cycles with rotation and translation", 3, {0.26, 0.93, 0.40, 0.51}, {0.37, 1.32, 0.34, 0.50}, {0.38, 1.34, 0.40, 0.50}},
  }};

  std::vector<std::string> table_md(5);
  for (std::size_t t = 0; t < mtabs.size(); ++t) {
    const MarginTable& T = mtabs[t];
    const RunResult& f = R[T.input][0][1];
    const RunResult& q = R[T.input][1][1];
    const RunResult& e = R[T.input][2][1];
    std::string s = fmt::format("### {}\n\nInput: {} (foothold: proposed, `kMargin`).\n\n", T.title, kInputs[T.input].label);
    s += "| measure | first-order (ours) | first-order (thesis) | quadratic (ours) | higher-order (thesis) | exact (ours) |\n";
    s += "|---|---|---|---|---|---|\n";
    const auto mf = measures(f), mq = measures(q), me = measures(e);
    const auto tf = thesis_arr(T.first), th = thesis_arr(T.higher);
    for (std::size_t k = 0; k < 4; ++k)
      s += fmt::format("| {} | {} | {} | {} | {} | {} |\n", row_names[k], num(mf[k]), num(tf[k], 2),
                       num(mq[k]), num(th[k], 2), num(me[k]));
    s += extra_rows({&f, &q, &e});
    table_md[t] = s;
  }
  for (std::size_t t = 0; t < ftabs.size(); ++t) {
    const FootTable& T = ftabs[t];
    const RunResult& y = R[T.input][0][0];
    const RunResult& pf = R[T.input][0][1];
    const RunResult& pq = R[T.input][1][1];
    const RunResult& pe = R[T.input][2][1];
    std::string s = fmt::format("### {}\n\nInput: {}.\n\n", T.title, kInputs[T.input].label);
    s += "| measure | Yoneda, first-order (ours) | Yoneda (thesis) | proposed, first-order (ours) | proposed 1st (thesis) "
         "| proposed, quadratic (ours) | proposed higher (thesis) | proposed, exact (ours) |\n";
    s += "|---|---|---|---|---|---|---|---|\n";
    const auto my = measures(y), mpf = measures(pf), mpq = measures(pq), mpe = measures(pe);
    const auto ty = thesis_arr(T.yoneda), tpf = thesis_arr(T.prop_first), tph = thesis_arr(T.prop_higher);
    for (std::size_t k = 0; k < 4; ++k)
      s += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", row_names[k], num(my[k]), num(ty[k], 2),
                       num(mpf[k]), num(tpf[k], 2), num(mpq[k]), num(tph[k], 2), num(mpe[k]));
    std::string ex = extra_rows({&y, &pf, &pq, &pe});
    s += ex;
    table_md[2 + t] = s;
  }

  // ---------------------------------------------------------------------- claims
  const RunResult& a_first = R[0][0][1];
  const RunResult& a_quad = R[0][1][1];
  const RunResult& a_exact = R[0][2][1];
  const double ra_q = a_quad.m.rotation_rad / a_first.m.rotation_rad - 1.0;
  const double ra_e = a_exact.m.rotation_rad / a_first.m.rotation_rad - 1.0;
  const bool claim_a = ra_q >= kClearly && ra_e >= kClearly;
  std::array<double, 3> rb{};
  std::array<double, 3> rb_rot{};
  bool claim_b = true;
  for (std::size_t mi = 0; mi < 3; ++mi) {
    rb[mi] = R[3][mi][1].m.distance_m / R[3][mi][0].m.distance_m - 1.0;
    rb_rot[mi] = R[3][mi][1].m.rotation_rad / R[3][mi][0].m.rotation_rad - 1.0;
    if (rb[mi] < kClearly) claim_b = false;
  }

  w("## The shape claims\n\n");
  w(fmt::format("\"Clearly further\" is taken as at least {:+.0f} %.\n\n", 100 * kClearly));
  w(fmt::format(
      "**(a) Pure rotation at 0.15 rad/s: the higher-order margins rotate clearly further than "
      "first-order (thesis: 3.52 vs 2.42 rad, +45 %).** Ours (proposed foothold): first-order "
      "{:.3f} rad, quadratic {:.3f} rad ({}), exact {:.3f} rad ({}). → **{}**.\n\n",
      a_first.m.rotation_rad, a_quad.m.rotation_rad, pct(a_quad.m.rotation_rad, a_first.m.rotation_rad),
      a_exact.m.rotation_rad, pct(a_exact.m.rotation_rad, a_first.m.rotation_rad),
      claim_a ? "holds" : "does not hold"));
  w(fmt::format(
      "**(b) Rotation plus translation (Table 4.7 input): the margin-based foothold travels "
      "clearly further than Yoneda's circle (thesis: 0.37 vs 0.26 m, ≈ +40 %).** Ours, proposed "
      "vs circle with the same margin: first-order {:.3f} vs {:.3f} m ({}), quadratic {:.3f} vs "
      "{:.3f} m ({}), exact {:.3f} vs {:.3f} m ({}); rotation {} / {} / {}. → **{}**.\n\n",
      R[3][0][1].m.distance_m, R[3][0][0].m.distance_m, pct(R[3][0][1].m.distance_m, R[3][0][0].m.distance_m),
      R[3][1][1].m.distance_m, R[3][1][0].m.distance_m, pct(R[3][1][1].m.distance_m, R[3][1][0].m.distance_m),
      R[3][2][1].m.distance_m, R[3][2][0].m.distance_m, pct(R[3][2][1].m.distance_m, R[3][2][0].m.distance_m),
      pct(R[3][0][1].m.rotation_rad, R[3][0][0].m.rotation_rad),
      pct(R[3][1][1].m.rotation_rad, R[3][1][0].m.rotation_rad),
      pct(R[3][2][1].m.rotation_rad, R[3][2][0].m.rotation_rad), claim_b ? "holds" : "does not hold"));

  auto limiting_legs = [](const RunResult& r) {
    std::array<int, 6> idx{0, 1, 2, 3, 4, 5};
    std::sort(idx.begin(), idx.end(), [&](int a, int b) {
      return r.legs[static_cast<std::size_t>(a)].limiting_ticks > r.legs[static_cast<std::size_t>(b)].limiting_ticks;
    });
    std::string out;
    for (int k = 0; k < 3; ++k) {
      const LegDiag& d = r.legs[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
      if (d.limiting_ticks == 0) break;
      out += fmt::format("{}leg {} {:.0f} %", k ? ", " : "", idx[static_cast<std::size_t>(k)] + 1,
                         100.0 * static_cast<double>(d.limiting_ticks) / static_cast<double>(r.ticks));
    }
    return out;
  };
  // Explanation of (a).
  const Geo& gc_ = geo[0];
  const Geo& gf = geo[1];
  const Geo& ge = geo[3];
  if (!claim_a) {
    w("### Why (a) does not hold here\n\n");
    w(fmt::format(
        "1. **The stroke ends where the margin says, so its accuracy shows — in the thesis's "
        "direction.** Each support leg asks for the rate that ends its stroke when its *predicted* "
        "margin runs out (in whole gait ticks), and transfer legs ask for the rate their next "
        "stroke will need from their foothold (include/hexplorer/gait/leg_gait.hpp), so φ runs at "
        "the tightest predicted rate and a leg whose margin is underestimated lifts off early "
        "everywhere, not only at its boundary. Boundary jumps (the true boundary reached before "
        "the predicted one) in pure rotation: first-order {} ticks (Δφ {:.3f}), quadratic {} "
        "({:.3f}), exact {} ({:.3f}). The legs that limit the phase: {} (first-order; see the "
        "diagnostics).\n",
        a_first.jumps, a_first.jump_phi, a_quad.jumps, a_quad.jump_phi, a_exact.jumps, a_exact.jump_phi,
        limiting_legs(a_first)));
    w(fmt::format(
        "2. **On this workspace the first-order margin errs on the safe side, by {}.** From its "
        "foothold the tangent line leaves the CWV after t_S = {:.2f} s, the true arc after "
        "{:.2f} s: the arc about the body axis bends back toward the hip while the line runs "
        "outward into the outer edge. So the first-order gait cycles faster and rotates less in "
        "5 cycles ({} against exact) — the thesis's effect, at the size this workspace's "
        "curvature allows (4).\n",
        pct(gf.t_pred, gf.t_true), gf.t_pred, gf.t_true, pct(a_first.m.rotation_rad, a_exact.m.rotation_rad)));
    w(fmt::format(
        "3. **The first-order foothold is slightly better, which offsets part of (2).** Our CWV is "
        "the 60° hip wedge "
        "(radial edges through the hip, {:.0f} mm deep radially, {:.0f} mm wide laterally, centre "
        "at the inscribed circle), and pure rotation moves the feet laterally, along its long "
        "direction, from one radial edge to the other. The first-order foothold is the reversed "
        "tangent from the centre: it keeps x = {:.1f} mm and lands at ({:.1f}, {:.1f}) mm, on an "
        "arc of radius {:.1f} mm; the quadratic and exact footholds follow the centre's own arc "
        "(radius {:.1f} mm) to ({:.1f}, {:.1f}) mm. The radial edges diverge away from the hip, "
        "so the larger arc is the longer chord across the wedge: a stroke of {:.3f} rad against "
        "{:.3f} rad ({}), worth {} more rotation in 5 cycles at the same β; the simulated "
        "difference first-order vs exact is {}.\n",
        1e3 * cwv_depth, 1e3 * cwv_width, 1e3 * gf.F(0), 1e3 * gf.F(0), 1e3 * gf.F(1), 1e3 * gf.radius,
        1e3 * ge.radius, 1e3 * ge.F(0), 1e3 * ge.F(1), gf.stroke, ge.stroke, pct(gf.stroke, ge.stroke),
        pct(gf.implied, ge.implied), pct(a_first.m.rotation_rad, a_exact.m.rotation_rad)));
    w(fmt::format(
        "4. **The curvature is small.** Over a half-stroke of ≈ {:.0f} mm the arc of radius "
        "{:.0f} mm departs from its tangent by only ≈ {:.1f} mm (sagitta), against a CWV "
        "{:.0f} mm deep: there is little curvature for a higher-order margin to exploit. The "
        "thesis's robot presumably had a workspace (Fig. 4.9b) on which the straight-line "
        "prediction ran into the narrow part early; ours does not, so the difference there was "
        "probably a property of its geometry (and of when its legs re-evaluated the margin), not of the "
        "method (we cannot check the thesis's geometry). Quadratic and exact agree to {} (the fit is accurate for ω t ≤ 0.6 rad; the "
        "strokes here are ≈ {:.2f} rad).\n\n",
        1e3 * 0.5 * ge.stroke * ge.radius, 1e3 * ge.radius,
        1e3 * ge.radius * (1.0 - std::cos(0.5 * ge.stroke)), 1e3 * cwv_depth,
        pct(a_quad.m.rotation_rad, a_exact.m.rotation_rad), ge.stroke));
    w("Nothing in the library was tuned to change this; the table above is the library as it is.\n\n");
  } else {
    w("(a) holds: see Table 4.3 and the stroke geometry below.\n\n");
  }

  // (b): the thesis's Table 4.7 numbers and the input they imply.
  {
    const double v = std::hypot(kInputs[3].I.vx, kInputs[3].I.vz);
    w("### A note on the thesis's Table 4.7\n\n");
    w(fmt::format(
        "With a constant command, distance/rotation = |v|/|ω| whatever the scaling or the gait. "
        "For the printed input, |v|/|ω| = {:.4f}/{:.2f} = {:.3f} m/rad (ours: {:.3f}, {:.3f}, "
        "{:.3f}). The thesis's Table 4.7 gives 0.26/0.93 = {:.3f}, 0.37/1.32 = {:.3f}, "
        "0.38/1.34 = {:.3f} m/rad, i.e. |ω| = 0.05 rad/s — the input of Table 4.4, whose "
        "numbers its two proposed columns repeat exactly. So the thesis's Table 4.7 was "
        "apparently run (or copied) with ω_y = 0.05 rad/s. We run the printed input "
        "(ω_y = 0.15 rad/s), and also check (b) at ω_y = 0.05 rad/s (Table 4.4's input, circle "
        "vs margin): first-order {:.3f} vs {:.3f} m ({}), quadratic {:.3f} vs {:.3f} m ({}), "
        "exact {:.3f} vs {:.3f} m ({}).\n\n",
        v, kInputs[3].I.wy, v / kInputs[3].I.wy, R[3][0][1].m.distance_m / R[3][0][1].m.rotation_rad,
        R[3][1][1].m.distance_m / R[3][1][1].m.rotation_rad, R[3][2][1].m.distance_m / R[3][2][1].m.rotation_rad,
        0.26 / 0.93, 0.37 / 1.32, 0.38 / 1.34,
        R[1][0][1].m.distance_m, R[1][0][0].m.distance_m, pct(R[1][0][1].m.distance_m, R[1][0][0].m.distance_m),
        R[1][1][1].m.distance_m, R[1][1][0].m.distance_m, pct(R[1][1][1].m.distance_m, R[1][1][0].m.distance_m),
        R[1][2][1].m.distance_m, R[1][2][0].m.distance_m, pct(R[1][2][1].m.distance_m, R[1][2][0].m.distance_m)));
  }

  // Per-table paragraphs.
  std::vector<std::string> para(5);
  para[0] = fmt::format(
      "Pure rotation: no distance (the body origin is on the yaw axis). The thesis's higher-order "
      "margin rotated 45 % further; ours rotates {} (quadratic) and {} (exact) relative to "
      "first-order — see (a) above. The S_M are all near the tripod's nominal 0.5 (min {:.3f} / "
      "{:.3f} / {:.3f}), as the thesis's differ by 3 %; our S_M normalization differs from the "
      "thesis's (unstated), so compare S_M between columns, not with the thesis.\n",
      pct(a_quad.m.rotation_rad, a_first.m.rotation_rad), pct(a_exact.m.rotation_rad, a_first.m.rotation_rad),
      a_first.m.min_stability_margin, a_quad.m.min_stability_margin, a_exact.m.min_stability_margin);
  para[1] = fmt::format(
      "Little rotation: the foot paths are nearly straight, so the margins are close, as in the "
      "thesis (+3 % distance). Ours: quadratic {} and exact {} distance over first-order "
      "({:.3f}, {:.3f}, {:.3f} m). Minimum S_M {:.3f} / {:.3f} / {:.3f}: the thesis's +17 % "
      "for the higher-order margin becomes {} here.\n",
      pct(R[1][1][1].m.distance_m, R[1][0][1].m.distance_m), pct(R[1][2][1].m.distance_m, R[1][0][1].m.distance_m),
      R[1][0][1].m.distance_m, R[1][1][1].m.distance_m, R[1][2][1].m.distance_m,
      R[1][0][1].m.min_stability_margin, R[1][1][1].m.min_stability_margin, R[1][2][1].m.min_stability_margin,
      pct(R[1][1][1].m.min_stability_margin, R[1][0][1].m.min_stability_margin));
  para[2] = fmt::format(
      "Pure translation along x_B: all three margins are the same straight line (ω = 0), so "
      "the margin columns are identical (the thesis's \"N/A\"). The proposed foothold travels "
      "{} further than Yoneda's circle ({:.3f} vs {:.3f} m; thesis +3 %), and the circle "
      "balances {} (min S_M {:.3f} vs {:.3f}, mean {:.3f} vs {:.3f}; thesis 0.43 vs 0.30, "
      "0.48 vs 0.46, the circle better: it keeps the side legs' feet near the centre).\n",
      pct(R[2][0][1].m.distance_m, R[2][0][0].m.distance_m), R[2][0][1].m.distance_m, R[2][0][0].m.distance_m,
      R[2][0][0].m.min_stability_margin > R[2][0][1].m.min_stability_margin ? "better, as in the thesis" : "no better, unlike the thesis",
      R[2][0][0].m.min_stability_margin, R[2][0][1].m.min_stability_margin, R[2][0][0].m.mean_stability_margin,
      R[2][0][1].m.mean_stability_margin);
  para[3] = fmt::format(
      "Pure rotation, footholds: the circle (radius {:.1f} mm) wastes the workspace's lateral "
      "length, along which rotation moves the feet: the proposed foothold rotates {} / {} / {} "
      "further (first-order / quadratic / exact; thesis +7 % and +56 %). The circle's stroke "
      "from its foothold is {:.3f} rad against {:.3f} rad (stroke geometry below).\n",
      1e3 * gm.legs[0].circle_radius, pct(R[0][0][1].m.rotation_rad, R[0][0][0].m.rotation_rad),
      pct(R[0][1][1].m.rotation_rad, R[0][0][0].m.rotation_rad), pct(R[0][2][1].m.rotation_rad, R[0][0][0].m.rotation_rad),
      gc_.stroke, ge.stroke);
  para[4] = fmt::format(
      "Rotation plus translation: √(v_x² + v_z²) + |ω_y| r_max = {:.4f} m/s exceeds U_max = "
      "{:.3f} m/s (β = {:.3f} < ½), so the brain scales the whole command by {:.4f} (β = ½; "
      "commanded ({:.4f}, {:.4f}, {:.4f})). The proposed foothold travels {} / {} / {} further "
      "than the circle (first-order / quadratic / exact; thesis ≈ +40 %): claim (b) {}. "
      "Distance and rotation grow together because both are the same scaled command integrated "
      "over a longer 5-cycle time (period {:.2f} s vs {:.2f} s, first-order). Our rotations are "
      "larger than the thesis's (see the note on its Table 4.7 above).\n",
      gait::support_foot_speed_bound(kInputs[3].I.vx, kInputs[3].I.vz, kInputs[3].I.wy, gm.r_max), robot.u_max,
      gait::duty_factor(kInputs[3].I.vx, kInputs[3].I.vz, kInputs[3].I.wy, gm.r_max, robot.u_max),
      R[3][0][1].final_scale, kInputs[3].I.vx * R[3][0][1].final_scale, kInputs[3].I.vz * R[3][0][1].final_scale,
      kInputs[3].I.wy * R[3][0][1].final_scale,
      pct(R[3][0][1].m.distance_m, R[3][0][0].m.distance_m), pct(R[3][1][1].m.distance_m, R[3][1][0].m.distance_m),
      pct(R[3][2][1].m.distance_m, R[3][2][0].m.distance_m), claim_b ? "holds" : "does not hold",
      R[3][0][1].m.duration / R[3][0][1].m.cycles, R[3][0][0].m.duration / R[3][0][0].m.cycles);

  {
    double worst = 0.0;
    std::string where;
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t mi = 0; mi < 3; ++mi)
        for (std::size_t fi = 0; fi < 2; ++fi)
          if (R[i][mi][fi].drag_m > worst) {
            worst = R[i][mi][fi].drag_m;
            where = fmt::format("{}, {} margin, {} foothold: leg {} at t = {:.2f} s", kInputs[i].label,
                                margin_title(kMargins[mi]), fi == 0 ? "circle" : "margin",
                                R[i][mi][fi].drag_leg, R[i][mi][fi].drag_t);
          }
    std::string affected;
    double others = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      bool hit = false;
      for (std::size_t mi = 0; mi < 3; ++mi)
        for (std::size_t fi = 0; fi < 2; ++fi) {
          if (R[i][mi][fi].drag_m > 5e-3) hit = true;
          else others = std::max(others, R[i][mi][fi].drag_m);
        }
      if (hit) affected += (affected.empty() ? "" : "; ") + std::string(kInputs[i].label);
    }
    if (affected.empty()) {
      w("### Start-up drag\n\n");
      w(fmt::format(
          "No foot on the ground moves more than 5 mm in one control tick in any run (worst "
          "{:.2f} mm, {}): the wrap-back of φ_L at start-up that used to drag a foot to its "
          "foothold is handled (a support leg whose φ_L runs back past 0 stays in support).\n\n",
          1e3 * worst, where));
    } else {
    w("### Start-up artefact (a library bug, reported, not fixed here)\n\n");
    w(fmt::format(
        "While the filtered command rises from standing, β falls and ψ_i(β) (eq. 3.18) moves, "
        "so a leg early in its support phase can find φ_L wrapped back into the end of the "
        "previous transfer (φ_T ≥ the trajectory's touch-down phase 0.9). It is then treated as "
        "lifted off with its transfer already finished, and the 100 Hz target goes straight to "
        "the foothold at ground height: the foot is dragged along the ground in one control "
        "tick. Worst case over the 24 runs: {:.1f} mm in 10 ms ({}). It happens within the "
        "first second, in the runs with {} (more than 5 mm in a tick), and lets the leg start "
        "its first stroke on its foothold early. It is confined to the start-up transient and "
        "occurs alike for every margin and foothold method; we have not quantified its effect "
        "on the 5-cycle totals (that needs the fix). In the other runs the largest move per "
        "tick of a foot on the ground is ≤ {:.1f} mm.\n\n",
        1e3 * worst, where, affected, 1e3 * others));
    }
  }

  w("## Tables\n\n");
  for (std::size_t t = 0; t < table_md.size(); ++t) w(table_md[t] + "\n" + para[t] + "\n");

  // ---------------------------------------------------------------------- all runs
  w("## All 24 runs\n\n");
  w("Boundary jumps: gait ticks at which a support leg was at its CWV boundary (§3.2, φ "
    "advanced to its lift-off), and the φ advanced on those ticks; max slip: worst drift of a "
    "support foot in {W} within one support phase (0 for a correct gait); max ground drag: "
    "largest horizontal move in {W} of a foot in contact over one 10 ms control tick, whatever "
    "its phase (see \"Start-up artefact\" below).\n\n");
  w("| input | margin | foothold | distance (m) | rotation (rad) | min S_M | mean S_M | cycles | duration (s) | input scale | boundary jumps (Δφ) | max slip (µm) | max ground drag (mm/tick, leg, t) | halted |\n");
  w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < kInputs.size(); ++i)
    for (std::size_t fi = 0; fi < 2; ++fi)
      for (std::size_t mi = 0; mi < 3; ++mi) {
        const RunResult& r = R[i][mi][fi];
        w(fmt::format("| {} | {} | {} | {:.4f} | {:.4f} | {:.3f} | {:.3f} | {:.3f} | {:.1f} | {:.4f} | {} ({:.3f}) | {:.2f} | {:.1f} (leg {}, {:.2f} s) | {} |\n",
                      kInputs[i].label, margin_title(kMargins[mi]), fi == 0 ? "circle" : "margin",
                      r.m.distance_m, r.m.rotation_rad, r.m.min_stability_margin, r.m.mean_stability_margin,
                      r.m.cycles, r.m.duration, r.final_scale, r.jumps, r.jump_phi, 1e6 * r.m.max_support_slip, 1e3 * r.drag_m, r.drag_leg, r.drag_t,
                      r.halt.halted ? r.halt.reason : "no"));
      }
  w("\n");

  // ---------------------------------------------------------------------- diagnostics
  w("## Gait diagnostics\n\n");
  w("Per leg, over each run: **lim** = share of gait ticks at which the leg set the phase "
    "rate (smallest τ_i, eq. 3.30, or at its boundary); **bnd** = support phases that ended "
    "with the leg at its CWV boundary (§3.2 phase advance); **stroke** = mean chord length "
    "touch-down → lift-off in {L_i} [mm]; **exit** = where the lift-offs were, nearest CWV "
    "edge: r+ radial edge at θ3_max, o outer arc, r− radial edge at θ3_min, i inner edge.\n\n");
  auto diag = [&](std::size_t i, std::size_t mi, std::size_t fi) {
    const RunResult& r = R[i][mi][fi];
    std::string s = fmt::format("**{}; {} margin, {} foothold** (period τ ≈ {:.2f} s)\n\n", kInputs[i].label,
                                margin_title(kMargins[mi]), fi == 0 ? "circle" : "margin",
                                r.m.cycles > 0 ? r.m.duration / r.m.cycles : 0.0);
    s += "| leg | lim | bnd | stroke (mm) | exit r+/o/r−/i |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < 6; ++k) {
      const LegDiag& d = r.legs[k];
      s += fmt::format("| {} | {:.0f} % | {}/{} | {:.1f} | {}/{}/{}/{} |\n", k + 1,
                       r.ticks > 0 ? 100.0 * static_cast<double>(d.limiting_ticks) / static_cast<double>(r.ticks) : 0.0,
                       d.boundary_phases, d.strokes, d.strokes > 0 ? 1e3 * d.stroke_sum / d.strokes : 0.0,
                       d.exit_edge[0], d.exit_edge[1], d.exit_edge[2], d.exit_edge[3]);
    }
    return s + "\n";
  };
  for (std::size_t mi = 0; mi < 3; ++mi) w(diag(0, mi, 1));
  for (std::size_t mi = 0; mi < 3; ++mi) w(diag(3, mi, 0));
  for (std::size_t mi = 0; mi < 3; ++mi) w(diag(3, mi, 1));

  // ---------------------------------------------------------------------- stroke geometry
  w("## Stroke geometry in pure rotation (ω_y = 0.15 rad/s), leg 1\n\n");
  w("In {L_1} a support foot under pure rotation runs on a circle about the body axis, "
    "(x, z) = (−ρ, 0). The foothold is chosen under −I from the workspace centre; the stroke "
    "then runs on the true arc through the foothold until it meets the CWV (a leg at its "
    "boundary advances φ, §3.2, whatever its margin predicted). Columns: the foothold, the "
    "radius of its arc about the body axis, the true time t* to the CWV on that arc (exact "
    "margin from the foothold), the stroke angle ω t*, what the run's own margin method "
    "predicts at touch-down (t_S), and the rotation over 5 cycles this stroke implies, "
    "5 ω t*/β (β = duty factor), beside the simulated one (which loses the last ≈ 2 gait "
    "ticks of each stroke: a leg asks for its lift-off when t_S < 2 Δt).\n\n");
  w("| foothold / margin | foothold (x, z) [mm] | arc radius [mm] | t* [s] | stroke ω t* [rad] | t_S predicted [s] | 5 ω t*/β [rad] | simulated [rad] |\n");
  w("|---|---|---|---|---|---|---|---|\n");
  for (const Geo& g : geo)
    w(fmt::format("| {} / {} | ({:.1f}, {:.1f}) | {:.1f} | {:.2f} | {:.3f} | {:.2f} | {:.3f} | {:.3f} |\n",
                  g.circle ? "circle" : "margin", margin_title(kMargins[g.mi]), 1e3 * g.F(0), 1e3 * g.F(1),
                  1e3 * g.radius, g.t_true, g.stroke, g.t_pred, g.implied, g.simulated));
  w(fmt::format("\nArc of the workspace centre about the body axis: radius {:.1f} mm.\n\n", 1e3 * centre_radius));

  if (out_path.empty()) {
    std::fputs(md.c_str(), stdout);
  } else {
    std::ofstream f(out_path);
    if (!f || !(f << md)) {
      std::fprintf(stderr, "hexplorer-tables: cannot write %s\n", out_path.c_str());
      return 2;
    }
  }
  return 0;
}
