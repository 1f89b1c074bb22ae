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
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/gait/five_leg_phase.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/render/png_writer.hpp"
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/render/video_encoder.hpp"
#include "hexplorer/sim/backends.hpp"
#include "hexplorer/sim/command_schedule.hpp"
#include "hexplorer/sim/run.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/telemetry.hpp"
#include "hexplorer/sim/walk_metrics.hpp"
#include "record_log.hpp"
#include "run_options.hpp"

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "hexplorer-sim: %s\n", msg.c_str());
  return 2;
}

/// The backends by --backend name: the engine-free ones and the physics.
std::vector<hexplorer::sim::Backend> backends() {
  std::vector<hexplorer::sim::Backend> b = hexplorer::sim::engine_free_backends();
  b.push_back(hexplorer::bullet::bullet_backend());
  return b;
}

/// Projected telemetry above this many bytes is announced before the run.
constexpr double kLargeTelemetry = 1e9;

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

}  // namespace

int main(int argc, char** argv) {
  using namespace hexplorer;
  cli::StopSignals::install();
  sim_app::SimOptions o;
  o.model_path = HEXPLORER_DEFAULT_MODEL;
  if (const int rc = sim_app::parse_options(argc, argv, o, sim::backend_names(backends())); rc >= 0) return rc;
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

  // The backend's gait unless an option says otherwise (sim/backends.hpp).  The plots keep
  // the walk's rows.
  const std::unique_ptr<sim::Run> run = sim::Run::make(backends(), *loaded.model, o, !o.plots_dir.empty(), &why);
  if (!run) return fail(why);
  sim::Simulation& s = run->simulation();
  // A run with --cycles and no --duration is capped at an hour of simulated time.
  const double t_end = duration > 0.0 ? duration : 3600.0;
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
  const bool tty = !o.quiet && isatty(fileno(stderr));
  int last_pct = -1;
  sim::Run::Hooks hooks;
  // --telemetry-rate: the rows on the control ticks that are multiples of its period.
  hooks.telemetry = [&](const sim::TelemetryRow& r) {
    if (telemetry.is_open()) telemetry.write(r);
  };
  hooks.walk = [&](const sim::TelemetryRow& r) { frame_sink(r, false); };
  hooks.stop = [] { return cli::StopSignals::requested(); };
  hooks.on_tick = [&] {
    if (!tty) return;
    const int pct = static_cast<int>(100.0 * s.time() / t_end);
    if (pct != last_pct) {
      std::fprintf(stderr, "\r[%-40s] %3d%%  t = %.1f s", std::string(static_cast<std::size_t>(std::clamp(pct, 0, 100) * 40 / 100), '#').c_str(), pct, s.time());
      last_pct = pct;
    }
  };
  run->set_hooks(std::move(hooks));
  if (tty && !s.bring_up_plan().empty()) std::fprintf(stderr, "%s\n", s.bring_up_plan().c_str());
  run->bring_up();
  if (!o.quiet && !s.bring_up_summary().empty()) std::fprintf(stderr, "%s\n", s.bring_up_summary().c_str());
  run->run(schedule, t_end, o.cycles);
  if (tty) std::fprintf(stderr, "\n");
  const bool interrupted = cli::StopSignals::requested();
  if (interrupted)
    std::fprintf(stderr, "hexplorer-sim: %s at t = %.2f s: closing the outputs up to here (a second signal "
                 "removes them and ends at once)\n", signal_name(cli::StopSignals::signal()), s.time());
  const gait::BrainModel& brain = s.gait_models().brain;
  // Six legs' scaled ticks and the five-leg walk's, each against its own limit (sim::Run).
  const auto say_scaled = [&brain](const sim::CommandScaling& c, const char* on, const char* gait_name,
                                   double beta_min, double limit) {
    if (c.ticks == 0) return;
    std::fprintf(stderr, "hexplorer-sim: command%s at t = %.2f s scaled by %.3g to the %s limit (β ≥ %g: "
                 "√(vx² + vz²) + |ωy|·%.3f m ≤ %.3g m/s); %ld gait ticks scaled, down to %.3g\n",
                 on, c.first_t, c.first_scale, gait_name, beta_min, brain.r_max, limit, c.ticks, c.min_scale);
  };
  say_scaled(run->scaling(), "", "gait's", run->beta_min(), run->speed_limit());
  say_scaled(run->five_leg_scaling(), " on five legs", "five-leg gait's", gait::kFiveLegDutyFactorFloor,
             run->five_leg_speed_limit());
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
  const sim::WalkMetrics m = run->metrics();
  const sim::Halt& h = s.halt();
  if (!o.telemetry_path.empty() && !telemetry.close(&why)) return fail(why);
  if (!o.report_path.empty()) {
    sim::Interruption stop;
    if (interrupted) stop = {true, s.time(), signal_name(cli::StopSignals::signal())};
    if (!run->write_report(o.report_path, stop, &why)) return fail(why);
  }
  if (!o.plots_dir.empty() && !run->write_plots(o.plots_dir, &why)) return fail(why);
  if (!o.quiet)
    std::fprintf(summary,
                 "t = %.2f s  distance %.4f m  rotation %.4f rad  cycles %.2f  S_M min %.3f mean %.3f over the "
                 "closed switches, min %.3f over the grounded feet (at least %d)%s\n",
                 m.duration, m.distance_m, m.rotation_rad, m.cycles, m.min_stability_margin,
                 m.mean_stability_margin, m.min_ground_margin, m.min_grounded_legs,
                 h.halted ? ("  HALTED: " + h.reason).c_str() : "");
  if (s.fell())
    std::fprintf(stderr, "hexplorer-sim: the robot FELL at t = %.2f s: %s\n", s.fall_time(), s.fall_reason().c_str());
  if (interrupted) return cli::StopSignals::exit_code();
  return h.halted ? 1 : 0;
}
