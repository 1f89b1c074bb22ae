// hexplorer-sim: walks the simulated robot headless and writes telemetry, a report and
// plots.  Backends: `kinematic` (ideal joints, thesis §4.2); `plant` (the brain and leg
// nodes on the plant's motor models, body on a stand: the thesis's "swimming", §5.4; the
// legs are homed first, and the walk's time line starts after homing — see
// sim/plant_simulation.hpp, which also lists the telemetry's fault codes); `bullet` (the
// same nodes on the plant's drive models inside a Bullet multibody on the ground: homed on a
// stand, lowered onto its feet, then walking; falls end the run — sim/bullet/).
// The default backend is bullet.
// `--video FILE.mp4` renders the walk off-screen (OSMesa, sim/render/) and encodes it H.264
// (sim/render/, on the encoder's worker thread while the next frame renders): duration × fps
// frames, frame k showing the telemetry row nearest k/fps;
// `--snapshot T:FILE.png` writes the frame at time T.  `--record-log FILE` records a
// calibration log of the simulated robot instead of walking (record_log.hpp).
#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/sim/command_schedule.hpp"
#include "hexplorer/sim/gait_plots.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/sim/plant_simulation.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "record_log.hpp"
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/render/png_writer.hpp"
#include "hexplorer/render/video_encoder.hpp"
#include "hexplorer/sim/walk_metrics.hpp"

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "hexplorer-sim: %s\n", msg.c_str());
  return 2;
}

/// The backends by --backend name.
struct Backend {
  const char* name;
  hexplorer::sim::SimulationFactory make;
};
constexpr Backend kBackends[] = {
    {"kinematic", &hexplorer::sim::make_kinematic_simulation},
    {"plant", &hexplorer::sim::make_plant_simulation},
    {"bullet", &hexplorer::bullet::make_bullet_simulation},
};

std::vector<std::string> backend_names() {
  std::vector<std::string> names;
  for (const Backend& b : kBackends) names.emplace_back(b.name);
  return names;
}

/// The simulation `backend` names, made from `options`; null with `why`.
std::unique_ptr<hexplorer::sim::Simulation> make_simulation(const std::string& backend,
                                                            const hexplorer::RobotModel& robot,
                                                            const hexplorer::sim::SimulationOptions& options,
                                                            std::string* why) {
  for (const Backend& b : kBackends)
    if (backend == b.name) return b.make(robot, options, why);
  *why = "unknown backend '" + backend + "'";
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hexplorer;
  CLI::App app{"Hexplorer walking simulation: telemetry, report and plots"};
  std::string model_path = HEXPLORER_DEFAULT_MODEL;
  std::string backend = "bullet";
  double vx = 0.0, vz = 0.0, wy = 0.0, heave = 0.0;
  std::string commands_path, telemetry_path, report_path, plots_dir;
  double duration = 0.0;
  int cycles = 0;
  std::string margin = "exact", foothold = "margin";
  double cwv_scale = 0.95;
  bool signed_period = false, quiet = false;
  std::vector<std::string> fault_specs;
  std::uint64_t seed = 1;
  double u_max = 0.025, after_halt = 0.5;
  bool no_homing_telemetry = false;
  std::string video_path, size_spec = "1280x720";
  int fps = 30;
  std::vector<std::string> snapshot_specs;
  sim_app::RecordLogOptions rec;
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--backend", backend, "simulation backend: bullet (physics, the default), plant (motor models, on a stand) or kinematic (ideal joints)")->check(CLI::IsMember(backend_names()));
  app.add_option("--vx", vx, "constant body velocity along x_B [m/s]");
  app.add_option("--vz", vz, "constant body velocity along z_B [m/s]");
  app.add_option("--wy", wy, "constant yaw rate [rad/s]");
  app.add_option("--heave", heave, "constant body heave [m]");
  auto* cmd_opt = app.add_option("--commands", commands_path,
                                 "commands CSV (t,vx,vz,wy[,heave]; piecewise constant)")
                      ->check(CLI::ExistingFile);
  app.add_option("--duration", duration, "simulated time [s]")->check(CLI::PositiveNumber);
  app.add_option("--cycles", cycles, "stop after N gait cycles")->check(CLI::PositiveNumber);
  app.add_option("--margin", margin, "temporal kinematic margin")
      ->check(CLI::IsMember({"first", "quadratic", "exact"}));
  app.add_option("--foothold", foothold, "foothold selection")->check(CLI::IsMember({"circle", "margin"}));
  app.add_option("--cwv-scale", cwv_scale, "constrained working volume scale (0, 1]")
      ->check(CLI::Range(1e-3, 1.0));
  app.add_flag("--signed-period", signed_period, "Orin's signed kinematic period");
  app.add_option("--telemetry", telemetry_path, "telemetry CSV output");
  app.add_option("--report", report_path, "report JSON output");
  app.add_option("--plots", plots_dir, "directory for the PNG plots");
  app.add_flag("--quiet", quiet, "no progress output");
  app.add_option("--inject-fault", fault_specs,
                 "plant: T:LEG:KIND, T seconds after the walk starts, LEG 1..6, KIND hip-encoder, "
                 "screw-encoder, l2-encoder, estop, estop-wire or silent (repeatable)");
  app.add_option("--seed", seed, "plant: seed of the drive parameters and the power-on pose");
  app.add_option("--u-max", u_max, "plant: transfer-foot speed U_max of the gait [m/s] (the three-stage "
                 "transfer peaks at ≈ 2.5 U_max)")->check(CLI::Range(1e-3, 1.0));
  app.add_option("--after-halt", after_halt, "plant: keep simulating (braked) this long after a halt [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-homing-telemetry", no_homing_telemetry,
               "plant: leave the bring-up rows (homing, standing; t < 0) out of the telemetry");
  app.add_option("--video", video_path, "render the walk to an H.264 MP4 (OSMesa, off-screen)");
  app.add_option("--size", size_spec, "video and snapshot size WxH (even numbers for the video)");
  app.add_option("--fps", fps, "video frame rate")->check(CLI::Range(1, 240));
  app.add_option("--snapshot", snapshot_specs, "T:FILE.png, the frame at time T [s] (repeatable)");
  for (auto* o : {app.get_option("--vx"), app.get_option("--vz"), app.get_option("--wy")})
    o->excludes(cmd_opt);
  // Calibration logs instead of a walk (record_log.hpp, docs/calibration.md).
  auto* rec_opt = app.add_option("--record-log", rec.path,
                                 "record a calibration log instead of walking: FILE.csv, or FILE.log (candump)");
  app.add_option("--log-kind", rec.kind, "joint-run (open-loop runs, plant) or geometry (poses + measured feet)")
      ->check(CLI::IsMember({"joint-run", "geometry"}))->needs(rec_opt);
  app.add_option("--legs", rec.legs, "record-log: legs 1..6 (default all)")->delimiter(',')->needs(rec_opt);
  app.add_option("--joints", rec.joints, "record-log joint-run: L1,L2,theta3 (default all)")->delimiter(',')->needs(rec_opt);
  app.add_option("--perturb-mm", rec.perturb_mm, "record-log: simulate a robot whose R1..R7 differ by up to ± this [mm]")
      ->needs(rec_opt);
  app.add_option("--perturb-counts", rec.perturb_counts, "record-log: ... and whose encoder zeros differ by up to "
                                                          "± L1,L2,hip counts")->delimiter(',')->needs(rec_opt);
  app.add_option("--truth", rec.truth_path, "record-log: write the simulated robot's description (URDF) here")
      ->needs(rec_opt);
  app.add_option("--samples", rec.samples, "record-log geometry: poses per leg")->needs(rec_opt);
  app.add_option("--noise", rec.noise, "record-log geometry: per-axis measurement sigma [m]")->needs(rec_opt);
  app.add_option("--outliers", rec.outliers, "record-log geometry: fraction of gross measurement errors")->needs(rec_opt);
  CLI11_PARSE(app, argc, argv);
  if (!rec.path.empty()) {
    const description::LoadResult m = description::load_robot_model(model_path);
    if (!m) return fail(m.error.message());
    rec.backend = app.get_option("--backend")->count() == 0 ? "plant" : backend;
    rec.seed = seed;
    rec.quiet = quiet;
    return sim_app::record_log(*m.model, model_path, rec);
  }
  std::vector<sim::PlantFault> faults;
  for (const std::string& f : fault_specs) {
    sim::PlantFault pf;
    std::string err;
    if (!sim::parse_plant_fault(f, pf, &err)) return fail(err);
    faults.push_back(pf);
  }
  int width = 0, height = 0;
  {
    char tail = 0;
    if (std::sscanf(size_spec.c_str(), "%dx%d%c", &width, &height, &tail) != 2 || width < 16 ||
        height < 16 || width > 8192 || height > 8192)
      return fail("--size wants WxH, 16..8192 each, e.g. 1280x720 (got " + size_spec + ")");
    if (!video_path.empty() && (width % 2 != 0 || height % 2 != 0))
      return fail("--size: the video needs an even width and height (H.264 4:2:0)");
  }
  struct Snapshot {
    double t = 0.0;
    std::string path;
    bool done = false;
  };
  std::vector<Snapshot> snapshots;
  for (const std::string& spec : snapshot_specs) {
    const std::size_t colon = spec.find(':');
    Snapshot sn;
    char* end = nullptr;
    if (colon != std::string::npos) sn.t = std::strtod(spec.c_str(), &end);
    if (colon == std::string::npos || end != spec.c_str() + colon || colon + 1 >= spec.size() ||
        !std::isfinite(sn.t) || sn.t < 0.0)
      return fail("--snapshot wants T:FILE.png with T >= 0 seconds (got " + spec + ")");
    sn.path = spec.substr(colon + 1);
    snapshots.push_back(sn);
  }
  if (duration <= 0.0 && cycles <= 0 && commands_path.empty())
    return fail("give --duration S, --cycles N, or --commands FILE (which ends at its last row)");

  const description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) return fail(loaded.error.message());
  sim::CommandSchedule schedule;
  std::string why;
  if (!commands_path.empty()) {
    if (!sim::CommandSchedule::load_csv(commands_path, schedule, &why)) return fail(why);
  } else {
    schedule = sim::CommandSchedule::constant(gait::BodyInputs{vx, vz, wy, heave});
  }
  if (duration <= 0.0 && cycles <= 0) duration = schedule.last_time();
  if (duration <= 0.0 && cycles <= 0) return fail("the commands file ends at t = 0: give --duration");

  sim::SimulationOptions options;
  gait::parse_margin_method(margin, options.gait.margin);
  gait::parse_foothold_method(foothold, options.gait.foothold);
  options.gait.cwv_scale = cwv_scale;
  options.gait.signed_period = signed_period;
  options.seed = seed;
  options.u_max = u_max;
  options.homing_telemetry = !no_homing_telemetry;
  options.faults = faults;
  const std::unique_ptr<sim::Simulation> simulation = make_simulation(backend, *loaded.model, options, &why);
  if (!simulation) return fail(why);
  sim::Simulation& s = *simulation;

  sim::TelemetryWriter telemetry;
  if (!telemetry_path.empty() && !telemetry.open(telemetry_path, s.motor_telemetry(), &why)) return fail(why);

  // Video and snapshots: frame k shows the row nearest k/fps (rows come at the control rate).
  const bool rendering = !video_path.empty() || !snapshots.empty();
  render::Renderer renderer;
  render::VideoEncoder encoder;
  if (rendering) {
    render::RenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.title = fmt::format("Hexplorer  {} backend", backend);
    // Feet and polygon from contact where the backend has a ground; on a stand (plant) there
    // is no contact, so they follow the gait phase, as that backend's S_M does.
    ro.feet = s.has_ground() ? render::FootMarking::kContact : render::FootMarking::kGaitPhase;
    if (!renderer.init(s.robot(), ro, &why)) return fail(why);
  }
  if (!video_path.empty() && !encoder.open(video_path, width, height, fps, &why)) return fail(why);
  const long n_frames = duration > 0.0 ? std::lround(duration * fps) : LONG_MAX;
  long next_frame = 0;
  std::string render_error;
  double render_s = 0.0, encode_s = 0.0;
  sim::TelemetryRow prev_row;
  bool have_prev = false;
  const auto command_text = [&](double t) {
    const gait::BodyInputs c = schedule.at(t);
    return fmt::format("vx {:+.3f} m/s  vz {:+.3f} m/s  \u03c9y {:+.3f} rad/s", c.vx, c.vz, c.wy);
  };
  const auto draw = [&](const sim::TelemetryRow& r) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = renderer.render(r, command_text(r.t), &why);
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok) render_error = why;
    return ok;
  };
  const auto emit_frame = [&](const sim::TelemetryRow& r) {
    if (!draw(r)) return;
    const auto t0 = std::chrono::steady_clock::now();
    if (!encoder.write(renderer.frame(), &why)) render_error = why;
    encode_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++next_frame;
  };
  const auto emit_snapshot = [&](Snapshot& sn, const sim::TelemetryRow& r) {
    sn.done = true;
    if (draw(r) && !render::write_png(sn.path, renderer.frame(), &why)) render_error = why;
  };
  // `last`: no row comes after r; frames and snapshots up to half a row period past it go.
  const auto frame_sink = [&](const sim::TelemetryRow& r, bool last) {
    if (!rendering || !render_error.empty()) return;
    const auto nearest = [&](double tf) -> const sim::TelemetryRow& {
      return have_prev && std::abs(prev_row.t - tf) <= std::abs(r.t - tf) ? prev_row : r;
    };
    const double slack = last ? 0.5 / fps : 0.0;
    for (Snapshot& sn : snapshots)
      if (!sn.done && r.t + 1e-9 + slack >= sn.t) emit_snapshot(sn, nearest(sn.t));
    while (encoder.is_open() && render_error.empty() && next_frame < n_frames) {
      const double tf = static_cast<double>(next_frame) / fps;
      if (r.t + 1e-9 + slack < tf) break;
      emit_frame(nearest(tf));
    }
    prev_row = r;
    have_prev = true;
  };
  std::vector<sim::TelemetryRow> rows;
  sim::WalkMetricsAccumulator metrics;
  bool metrics_started = false;
  const auto sink = [&](const sim::TelemetryRow& r) {
    if (telemetry.is_open()) telemetry.write(r);
    if (r.t < -1e-9) return;  // the plant's bring-up: not part of the walk
    frame_sink(r, false);
    if (!metrics_started) {  // the walk's first row is the reference
      metrics_started = true;
      metrics.add(r);
      rows.push_back(r);
      return;
    }
    metrics.add(r);
    if (!plots_dir.empty()) rows.push_back(r);
  };
  const bool tty = !quiet && isatty(fileno(stderr));
  if (tty && !s.bring_up_plan().empty()) std::fprintf(stderr, "%s\n", s.bring_up_plan().c_str());
  s.bring_up(sink);
  if (!quiet && !s.bring_up_summary().empty()) std::fprintf(stderr, "%s\n", s.bring_up_summary().c_str());
  if (!metrics_started) sink(s.last_row());
  // A run with --cycles and no --duration is capped at an hour of simulated time.
  const double t_end = duration > 0.0 ? duration : 3600.0;
  int last_pct = -1;
  while (s.time() + 1e-9 < t_end) {
    if (s.halt().halted) {
      // The nodes keep running braked after a halt: show it for --after-halt.
      // (Bullet: also after a fall, the robot lying where it fell.)
      if (!s.runs_after_halt() || s.time() + 1e-9 >= s.halt().time + after_halt) break;
    } else if (cycles > 0 && s.phi() - s.start_phi() >= cycles) {
      break;
    }
    s.gait_tick(schedule.at(s.time()), sink);
    if (tty) {
      const int pct = static_cast<int>(100.0 * s.time() / t_end);
      if (pct != last_pct) {
        std::fprintf(stderr, "\r[%-40s] %3d%%  t = %.1f s", std::string(static_cast<std::size_t>(std::clamp(pct, 0, 100) * 40 / 100), '#').c_str(), pct, s.time());
        last_pct = pct;
      }
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  if (rendering && have_prev) frame_sink(prev_row, true);
  if (!render_error.empty()) return fail("video: " + render_error);
  for (const Snapshot& sn : snapshots)
    if (!sn.done) return fail(fmt::format("--snapshot at t = {} s: the run ended at t = {:.2f} s", sn.t, s.time()));
  if (encoder.is_open()) {
    if (!encoder.close(&why)) return fail("video: " + why);
    if (!quiet) {
      const double nf = static_cast<double>(std::max(1L, next_frame));
      // The encoder works on its own thread: "encode" is the colour conversion and any
      // wait for the encoder's queue, the rest of its work overlaps the rendering.
      std::fprintf(stderr, "video: %s, %ld frames %dx%d at %d fps (%s); per frame: render %.2f ms, encode "
                   "(conversion, queue) %.2f ms; renderer %s\n", video_path.c_str(), next_frame, width, height,
                   fps, encoder.encoder_name().c_str(), 1e3 * render_s / nf, 1e3 * encode_s / nf,
                   renderer.gl_renderer().c_str());
    }
  }
  const sim::WalkMetrics m = metrics.result();
  const sim::Halt& h = s.halt();
  if (!telemetry_path.empty() && !telemetry.close(&why)) return fail(why);
  if (!report_path.empty()) {
    std::string extra = fmt::format(
        R"({{"backend":"{}","margin":"{}","foothold":"{}","cwv_scale":{},"signed_period":{})",
        backend, margin, foothold, cwv_scale, signed_period ? "true" : "false");
    for (const sim::ReportField& f : s.report_fields()) extra += fmt::format(R"(,"{}":{})", f.key, f.json);
    extra += "}";
    if (!sim::write_report(report_path, m, s.fell(), h.halted, h.time, h.reason, h.leg, extra, &why))
      return fail(why);
  }
  if (!plots_dir.empty()) {
    const std::string title = fmt::format("{} backend, margin {}, foothold {}", backend, margin, foothold);
    if (!sim::write_gait_plots(plots_dir, rows, s.robot(), title, &why))
      return fail(why);
  }
  if (!quiet)
    std::printf("t = %.2f s  distance %.4f m  rotation %.4f rad  cycles %.2f  S_M min %.3f mean %.3f%s\n",
                m.duration, m.distance_m, m.rotation_rad, m.cycles, m.min_stability_margin,
                m.mean_stability_margin, h.halted ? ("  HALTED: " + h.reason).c_str() : "");
  if (s.fell())
    std::fprintf(stderr, "hexplorer-sim: the robot FELL at t = %.2f s: %s\n", s.fall_time(), s.fall_reason().c_str());
  return h.halted ? 1 : 0;
}
