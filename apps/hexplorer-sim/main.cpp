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
// The options and their ranges: run_options.hpp.
//
// Signals (cli/stop_signals.hpp): the first SIGINT or SIGTERM stops the walk at the next
// gait tick; the outputs are closed whole — the telemetry up to that tick, the video up to
// its frame, the plots of what ran, the report with "interrupted": true and the time reached
// — and the exit status is 130 or 143.  A second signal removes the files not yet in place
// and ends the process at once.
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/render/png_writer.hpp"
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/render/video_encoder.hpp"
#include "hexplorer/sim/command_schedule.hpp"
#include "hexplorer/sim/gait_plots.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/sim/plant_simulation.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/walk_metrics.hpp"
#include "record_log.hpp"
#include "run_options.hpp"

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

/// Projected telemetry above this many bytes is announced before the run.
constexpr double kLargeTelemetry = 1e9;

/// The gait ticks at which the brain scaled the command down to the gait's limit
/// (BrainState::input_scale < 1: β would have fallen below β_min, eq. 3.12).
struct CommandScaling {
  long ticks = 0;
  double first_t = std::numeric_limits<double>::quiet_NaN();
  double first_scale = 1.0;
  double min_scale = 1.0;

  void add(double t, double scale) {
    if (!(scale < 1.0)) return;
    if (ticks++ == 0) first_t = t, first_scale = scale;
    min_scale = std::min(min_scale, scale);
  }
};

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

}  // namespace

int main(int argc, char** argv) {
  using namespace hexplorer;
  cli::StopSignals::install();
  sim_app::SimOptions o;
  o.model_path = HEXPLORER_DEFAULT_MODEL;
  if (const int rc = sim_app::parse_options(argc, argv, o, backend_names()); rc >= 0) return rc;
  if (!o.rec.path.empty()) {
    const description::LoadResult m = description::load_robot_model(o.model_path);
    if (!m) return fail(m.error.message());
    if (o.check) return 0;
    o.rec.backend = o.backend_given ? o.backend : "plant";
    o.rec.seed = o.seed;
    o.rec.quiet = o.quiet;
    return sim_app::record_log(*m.model, o.model_path, o.rec);
  }

  const description::LoadResult loaded = description::load_robot_model(o.model_path);
  if (!loaded) return fail(loaded.error.message());
  sim::CommandSchedule schedule;
  std::string why;
  if (!o.commands_path.empty()) {
    if (!sim::CommandSchedule::load_csv(o.commands_path, schedule, &why)) return fail(why);
  } else {
    schedule = sim::CommandSchedule::constant(gait::BodyInputs{o.vx, o.vz, o.wy, o.heave});
  }
  double duration = o.duration;
  if (duration <= 0.0 && o.cycles <= 0) duration = schedule.last_time();
  if (duration <= 0.0 && o.cycles <= 0) return fail("the commands file ends at t = 0: give --duration");

  // The backend's gait unless an option says otherwise: the physics walks at U_max = 5 cm/s
  // with the overlapped transfer (bullet::physics_gait_config), the others the thesis's stages.
  sim::SimulationOptions options;
  const bool physics = o.backend == "bullet";
  if (physics) options.gait = bullet::physics_gait_config();
  options.u_max = physics ? bullet::BulletSimulationConfig{}.u_max : sim::PlantSimulationConfig{}.u_max;
  if (o.u_max > 0.0) options.u_max = o.u_max;
  if (o.step_height > 0.0) options.gait.step_height = o.step_height;
  if (o.transfer == "stages") options.gait.transfer = gait::TransferPlan{};
  if (o.transfer == "overlapped") options.gait.transfer = gait::overlapped_plan<double>();
  gait::parse_margin_method(o.margin, options.gait.margin);
  gait::parse_foothold_method(o.foothold, options.gait.foothold);
  options.gait.cwv_scale = o.cwv_scale;
  options.gait.signed_period = o.signed_period;
  options.seed = o.seed;
  options.homing_telemetry = !o.no_homing_telemetry;
  options.faults = o.faults;
  options.world = o.world;
  options.start = o.start;
  options.on_leg_fault = o.on_leg_fault;
  const std::unique_ptr<sim::Simulation> simulation = make_simulation(o.backend, *loaded.model, options, &why);
  if (!simulation) return fail(why);
  sim::Simulation& s = *simulation;
  // A run with --cycles and no --duration is capped at an hour of simulated time.
  const double t_end = duration > 0.0 ? duration : 3600.0;
  // --telemetry-rate: every `every`-th control tick, on the ticks that are multiples of it.
  const long every = sim_app::kControlRateHz / o.telemetry_rate;
  if (!o.telemetry_path.empty()) {
    const double row_bytes =
        static_cast<double>(sim::telemetry_csv_row(s.last_row(), s.motor_telemetry(), s.legs_active_telemetry()).size() + 1);
    const double bytes = t_end * o.telemetry_rate * row_bytes;
    if (bytes > kLargeTelemetry)
      std::fprintf(stderr, "hexplorer-sim: the telemetry will take %s%.1f GB (%.0f s of walking at %d Hz, ≈ %.0f bytes "
                   "a row, plus the bring-up); --telemetry-rate lowers it\n",
                   duration > 0.0 ? "about " : "up to ", bytes / 1e9, t_end, o.telemetry_rate, row_bytes);
  }
  if (o.check) {
    std::printf("hexplorer-sim: would run the %s backend for %s; the options, the model%s and the output paths "
                "are fine\n", o.backend.c_str(),
                duration > 0.0 ? fmt::format("{} s", duration).c_str() : fmt::format("{} cycles", o.cycles).c_str(),
                o.commands_path.empty() ? "" : ", the commands");
    return 0;
  }

  sim::TelemetryWriter telemetry;
  if (!o.telemetry_path.empty() && !telemetry.open(o.telemetry_path, s.motor_telemetry(), s.legs_active_telemetry(), &why)) return fail(why);

  // Video and snapshots: frame k shows the row nearest k/fps (rows come at the control rate).
  std::vector<sim_app::Snapshot>& snapshots = o.snapshots;
  const int fps = o.fps, width = o.width, height = o.height;
  const bool rendering = !o.video_path.empty() || !snapshots.empty();
  render::Renderer renderer;
  render::VideoEncoder encoder;
  if (rendering) {
    render::RenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.title = fmt::format("Hexplorer  {} backend", o.backend);
    // Feet and polygon from contact where the backend has a ground; on a stand (plant) there
    // is no contact, so they follow the gait phase, as that backend's S_M does.
    ro.feet = s.has_ground() ? render::FootMarking::kContact : render::FootMarking::kGaitPhase;
    if (!renderer.init(s.robot(), ro, &why)) return fail(why);
  }
  if (!o.video_path.empty() && !encoder.open(o.video_path, width, height, fps, &why)) return fail(why);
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
  const auto emit_snapshot = [&](sim_app::Snapshot& sn, const sim::TelemetryRow& r) {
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
    for (sim_app::Snapshot& sn : snapshots)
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
    if (telemetry.is_open() && (every == 1 || std::llround(r.t * sim_app::kControlRateHz) % every == 0))
      telemetry.write(r);
    if (r.t < -1e-9) return;  // the plant's bring-up: not part of the walk
    frame_sink(r, false);
    if (!metrics_started) {  // the walk's first row is the reference
      metrics_started = true;
      metrics.add(r);
      rows.push_back(r);
      return;
    }
    metrics.add(r);
    if (!o.plots_dir.empty()) rows.push_back(r);
  };
  const bool tty = !o.quiet && isatty(fileno(stderr));
  if (tty && !s.bring_up_plan().empty()) std::fprintf(stderr, "%s\n", s.bring_up_plan().c_str());
  s.bring_up(sink);
  if (!o.quiet && !s.bring_up_summary().empty()) std::fprintf(stderr, "%s\n", s.bring_up_summary().c_str());
  if (!metrics_started) sink(s.last_row());
  CommandScaling scaling;
  int last_pct = -1;
  while (s.time() + 1e-9 < t_end) {
    if (cli::StopSignals::requested()) break;
    if (s.halt().halted) {
      // The nodes keep running braked after a halt: show it for --after-halt.
      // (Bullet: also after a fall, the robot lying where it fell.)
      if (!s.runs_after_halt() || s.time() + 1e-9 >= s.halt().time + o.after_halt) break;
    } else if (o.cycles > 0 && s.phi() - s.start_phi() >= o.cycles) {
      break;
    }
    const double t_tick = s.time();
    const bool walking = !s.halt().halted;  // a halted brain broadcasts no more commands
    s.gait_tick(schedule.at(t_tick), sink);
    if (walking) scaling.add(t_tick, s.gait_state().input_scale);
    if (tty) {
      const int pct = static_cast<int>(100.0 * s.time() / t_end);
      if (pct != last_pct) {
        std::fprintf(stderr, "\r[%-40s] %3d%%  t = %.1f s", std::string(static_cast<std::size_t>(std::clamp(pct, 0, 100) * 40 / 100), '#').c_str(), pct, s.time());
        last_pct = pct;
      }
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const bool interrupted = cli::StopSignals::requested();
  if (interrupted)
    std::fprintf(stderr, "hexplorer-sim: %s at t = %.2f s: closing the outputs up to here (a second signal "
                 "removes them and ends at once)\n", signal_name(cli::StopSignals::signal()), s.time());
  const gait::BrainModel& brain = s.gait_models().brain;
  // The gait's limit: β ≥ β_min (3.12) ⇔ √(v_x² + v_z²) + |ω_y| r_max ≤ U_max (1/β_min − 1).
  const double speed_limit = brain.u_max * (1.0 / brain.beta_min - 1.0);
  if (scaling.ticks > 0)
    std::fprintf(stderr, "hexplorer-sim: command at t = %.2f s scaled by %.3g to the gait's limit (β ≥ %g: "
                 "√(vx² + vz²) + |ωy|·%.3f m ≤ %.3g m/s); %ld gait ticks scaled, down to %.3g\n",
                 scaling.first_t, scaling.first_scale, brain.beta_min, brain.r_max, speed_limit, scaling.ticks,
                 scaling.min_scale);
  if (rendering && have_prev) frame_sink(prev_row, true);
  if (!render_error.empty()) return fail("video: " + render_error);
  for (const sim_app::Snapshot& sn : snapshots) {
    if (sn.done) continue;
    if (!interrupted)
      return fail(fmt::format("--snapshot at t = {} s: the run ended at t = {:.2f} s", sn.t, s.time()));
    std::fprintf(stderr, "hexplorer-sim: --snapshot at t = %g s not written: interrupted at t = %.2f s\n", sn.t,
                 s.time());
  }
  // With an output on standard output, the summary goes to stderr.
  std::FILE* summary = o.telemetry_path == "-" || o.report_path == "-" || o.video_path == "-" ? stderr : stdout;
  for (const sim_app::Snapshot& sn : snapshots)
    if (sn.path == "-") summary = stderr;
  if (encoder.is_open()) {
    if (!encoder.close(&why)) return fail("video: " + why);
    if (!o.quiet) {
      const double nf = static_cast<double>(std::max(1L, next_frame));
      // The encoder works on its own thread: "encode" is the colour conversion and any
      // wait for the encoder's queue, the rest of its work overlaps the rendering.
      std::fprintf(stderr, "video: %s, %ld frames %dx%d at %d fps (%s); per frame: render %.2f ms, encode "
                   "(conversion, queue) %.2f ms; renderer %s\n", o.video_path.c_str(), next_frame, width, height,
                   fps, encoder.encoder_name().c_str(), 1e3 * render_s / nf, 1e3 * encode_s / nf,
                   renderer.gl_renderer().c_str());
    }
  }
  const sim::WalkMetrics m = metrics.result();
  const sim::Halt& h = s.halt();
  if (!o.telemetry_path.empty() && !telemetry.close(&why)) return fail(why);
  if (!o.report_path.empty()) {
    std::string extra = fmt::format(
        R"({{"backend":"{}","margin":"{}","foothold":"{}","cwv_scale":{},"step_height":{},"transfer":"{}","signed_period":{})",
        o.backend, o.margin, o.foothold, o.cwv_scale, options.gait.step_height,
        options.gait.transfer.shape == gait::TransferShape::kStages ? "stages" : "overlapped",
        o.signed_period ? "true" : "false");
    for (const sim::ReportField& f : s.report_fields()) extra += fmt::format(R"(,"{}":{})", f.key, f.json);
    extra += fmt::format(R"(,"telemetry_rate_hz":{})", o.telemetry_rate);
    extra += fmt::format(R"(,"interrupted":{},"interrupted_at":{},"interrupted_by":{})", interrupted ? "true" : "false",
                         interrupted ? sim::json_number(s.time()) : "null",
                         interrupted ? sim::json_string(signal_name(cli::StopSignals::signal())) : "null");
    extra += fmt::format(R"(,"command_scaled":{{"ticks":{},"first_t":{},"first_scale":{},"min_scale":{},)"
                         R"("beta_min":{},"speed_limit_mps":{}}})",
                         scaling.ticks, sim::json_number(scaling.first_t), sim::json_number(scaling.first_scale),
                         sim::json_number(scaling.min_scale), sim::json_number(brain.beta_min),
                         sim::json_number(speed_limit));
    extra += "}";
    if (!sim::write_report(o.report_path, m, s.fell(), h.halted, h.time, h.reason, h.leg, extra, &why))
      return fail(why);
  }
  if (!o.plots_dir.empty()) {
    const std::string title = fmt::format("{} backend, margin {}, foothold {}", o.backend, o.margin, o.foothold);
    if (!sim::write_gait_plots(o.plots_dir, rows, s.robot(), title, &why)) return fail(why);
  }
  if (!o.quiet)
    std::fprintf(summary, "t = %.2f s  distance %.4f m  rotation %.4f rad  cycles %.2f  S_M min %.3f mean %.3f%s\n",
                 m.duration, m.distance_m, m.rotation_rad, m.cycles, m.min_stability_margin,
                 m.mean_stability_margin, h.halted ? ("  HALTED: " + h.reason).c_str() : "");
  if (s.fell())
    std::fprintf(stderr, "hexplorer-sim: the robot FELL at t = %.2f s: %s\n", s.fall_time(), s.fall_reason().c_str());
  if (interrupted) return cli::StopSignals::exit_code();
  return h.halted ? 1 : 0;
}
