// Simulations of every backend through the one sim::Simulation interface, made with the
// options of hexplorer-sim (the same names, ranges and defaults: apps/hexplorer-sim/
// run_options.hpp), run by the same sim::Run as hexplorer-sim (sim/run.hpp), so the same
// options give the same telemetry and report.  Telemetry comes out as a dict of numpy columns (the CSV header's
// names), the report as a dict, frames as numpy images, the walk as an MP4.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "bindings.hpp"
#include "hexplorer/control/leg_fault_policy.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/sim/backends.hpp"
#include "hexplorer/sim/command_limits.hpp"
#include "hexplorer/sim/command_schedule.hpp"
#include "hexplorer/sim/run.hpp"
#include "hexplorer/sim/run_options.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/telemetry.hpp"
#ifdef HEXPLORER_PY_BULLET
#include "hexplorer/bullet/bullet_simulation.hpp"
#endif
#ifdef HEXPLORER_PY_RENDER
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/render/video_encoder.hpp"
#endif

namespace hexplorer::python {
namespace {

using sim::kControlRateHz;

/// The backends of this build, by name.
std::vector<sim::Backend> backends() {
  std::vector<sim::Backend> b = sim::engine_free_backends();
#ifdef HEXPLORER_PY_BULLET
  b.push_back(bullet::bullet_backend());
#endif
  return b;
}

/// A finite number in [lo, hi] for option `name`, or hexplorer.Error saying so.
double in_range(const std::string& name, double v, double lo, double hi, const char* unit = "") {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s;
    s << name << ": wants a finite number in [" << lo << ", " << hi << "]" << (*unit ? " " : "") << unit << " (got "
      << v << ")";
    throw Error(s.str());
  }
  return v;
}

const char* const kOptionNames =
    "margin, foothold, cwv_scale, signed_period, seed, u_max, no_homing_telemetry, inject_fault, after_halt, "
    "telemetry_rate, friction, mass_scale, payload, drive_spread, sensor_noise, gravity, start, on_leg_fault, step_height, transfer";

/// hexplorer-sim's options that shape a run (the option names without "--", '-' as '_').
sim::RunOptions parse_options(const std::string& backend, const nb::kwargs& kw) {
  sim::RunOptions o;
  o.backend = backend;
  for (auto [key, value] : kw) {
    const std::string k = nb::cast<std::string>(key);
    const std::string opt = "option " + k;
    if (k == "margin") {
      o.margin = nb::cast<std::string>(value);
    } else if (k == "foothold") {
      o.foothold = nb::cast<std::string>(value);
    } else if (k == "cwv_scale") {
      o.cwv_scale = in_range(opt, nb::cast<double>(value), 1e-3, 1.0);
    } else if (k == "signed_period") {
      o.signed_period = nb::cast<bool>(value);
    } else if (k == "no_homing_telemetry") {
      o.no_homing_telemetry = nb::cast<bool>(value);
    } else if (k == "seed") {
      const long long s = nb::cast<long long>(value);
      if (s < 0) throw Error(opt + ": wants an integer in [0, 2^63 - 1] (got " + std::to_string(s) + ")");
      o.seed = static_cast<std::uint64_t>(s);
    } else if (k == "u_max") {
      o.u_max = in_range(opt, nb::cast<double>(value), 1e-3, sim::kMaxTransferSpeed, "m/s");
    } else if (k == "after_halt") {
      o.after_halt = in_range(opt, nb::cast<double>(value), 0.0, 3600.0, "s");
    } else if (k == "telemetry_rate") {
      o.telemetry_rate = nb::cast<int>(value);
      if (o.telemetry_rate < 1 || kControlRateHz % o.telemetry_rate != 0)
        throw Error(opt + ": wants a divisor of the " + std::to_string(kControlRateHz) + " Hz control rate (got " +
                    std::to_string(o.telemetry_rate) + ")");
    } else if (k == "inject_fault") {
      std::vector<std::string> specs = nb::isinstance<nb::str>(value)
                                           ? std::vector<std::string>{nb::cast<std::string>(value)}
                                           : nb::cast<std::vector<std::string>>(value);
      for (const std::string& f : specs) {
        sim::PlantFault pf;
        std::string why;
        if (!sim::parse_plant_fault(f, pf, &why)) throw Error(opt + ": " + why);
        o.faults.push_back(pf);
      }
    } else if (k == "friction") {
      o.world.friction = nb::cast<double>(value);
    } else if (k == "mass_scale") {
      o.world.mass_scale = nb::cast<double>(value);
    } else if (k == "drive_spread") {
      o.world.drive_spread = nb::cast<double>(value);
    } else if (k == "gravity") {
      o.world.gravity = nb::cast<double>(value);
    } else if (k == "payload") {
      // hexplorer-sim's text "KG:X:Z"; the ranges are checked where the backend is made.
      sim::Payload p;
      std::string why;
      if (!sim::parse_payload(nb::cast<std::string>(value), p, &why)) throw Error(opt + ": " + why);
      o.world.payload = p;
    } else if (k == "sensor_noise") {
      // hexplorer-sim's text "JITTER[:BOUNCE_MS]".
      sim::SensorNoise n;
      std::string why;
      if (!sim::parse_sensor_noise(nb::cast<std::string>(value), n, &why)) throw Error(opt + ": " + why);
      o.world.sensor_noise = n;
    } else if (k == "step_height") {
      o.step_height = in_range(opt, nb::cast<double>(value), 0.02, 0.04, "m");
    } else if (k == "transfer") {
      o.transfer = nb::cast<std::string>(value);
      if (o.transfer != "stages" && o.transfer != "overlapped")
        throw Error(opt + ": wants stages or overlapped (got '" + o.transfer + "')");
    } else if (k == "on_leg_fault") {
      const std::string text = nb::cast<std::string>(value);
      if (!control::parse_leg_fault_policy(text, o.on_leg_fault))
        throw Error(opt + ": wants halt or walk-on (got '" + text + "')");
    } else if (k == "start") {
      const std::string text = nb::cast<std::string>(value);
      if (!sim::parse_start(text, o.start)) throw Error(opt + ": wants bringup or standing (got '" + text + "')");
    } else {
      throw Error("unknown option '" + k + "' (the options: " + kOptionNames + ")");
    }
  }
  return o;
}

/// The values of one telemetry row in the CSV header's order (sim/telemetry.hpp).
void row_values(const sim::TelemetryRow& r, bool motors, bool legs_active, std::vector<double>& v) {
  v.assign({r.t, r.phi, r.beta, r.alpha, r.body_x, r.body_y, r.body_z, r.body_yaw, r.stability_margin, r.cmd_vx,
            r.cmd_vz, r.cmd_wy});
  for (const sim::LegTelemetry& l : r.legs)
    v.insert(v.end(), {l.support ? 1.0 : 0.0, l.phase, l.foot_W.x(), l.foot_W.y(), l.foot_W.z(),
                       l.contact ? 1.0 : 0.0, l.L1, l.L2, l.theta3});
  if (motors)
    for (const sim::LegTelemetry& l : r.legs)
      v.insert(v.end(), {l.pwm[0], l.pwm[1], l.pwm[2], l.brake ? 1.0 : 0.0, static_cast<double>(l.fault)});
  if (legs_active) v.insert(v.end(), {static_cast<double>(r.legs_active), static_cast<double>(r.parked_leg)});
}

/// A simulation and what its run recorded: hexplorer-sim's run (sim/run.hpp), its telemetry
/// kept in memory and the walk's rows kept for frames and plots.
class Sim {
 public:
  Sim(const RobotModel& robot, const std::string& backend, const nb::kwargs& kw) {
    std::string why;
    run_ = sim::Run::make(backends(), robot, parse_options(backend, kw), true, &why);
    if (!run_) throw Error(why);
    sim::Run::Hooks hooks;
    hooks.telemetry = [this](const sim::TelemetryRow& r) { telemetry_.push_back(r); };
    run_->set_hooks(std::move(hooks));
    s_ = &run_->simulation();
  }
  Sim(const Sim&) = delete;  // the run's telemetry hook holds `this`
  Sim& operator=(const Sim&) = delete;

  bool bring_up() { return run_->bring_up(); }
  /// One gait period with command I (hexplorer-sim's loop body).
  void gait_tick(const gait::BodyInputs& I) { run_->gait_tick(I); }
  /// Runs until t_end [s] or `cycles` gait cycles, with hexplorer-sim's stopping rules.
  void run(const sim::CommandSchedule& schedule, double t_end, int cycles) { run_->run(schedule, t_end, cycles); }

  nb::dict telemetry() const {
    const bool motors = s_->motor_telemetry(), legs_active = s_->legs_active_telemetry();
    std::vector<std::string> names;
    std::stringstream hs(sim::telemetry_header(motors, legs_active));
    for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
    const std::size_t rows = telemetry_.size(), cols = names.size();
    std::vector<std::vector<double>> c(cols, std::vector<double>(rows));
    std::vector<double> v;
    for (std::size_t k = 0; k < rows; ++k) {
      row_values(telemetry_[k], motors, legs_active, v);
      for (std::size_t j = 0; j < cols; ++j) c[j][k] = v[j];
    }
    nb::dict d;
    for (std::size_t j = 0; j < cols; ++j) d[names[j].c_str()] = owned(std::move(c[j]), {rows});
    return d;
  }

  std::string telemetry_csv() const {
    const bool motors = s_->motor_telemetry(), legs_active = s_->legs_active_telemetry();
    std::string s = sim::telemetry_header(motors, legs_active) + "\n";
    for (const sim::TelemetryRow& r : telemetry_) s += sim::telemetry_csv_row(r, motors, legs_active) + "\n";
    return s;
  }

  /// The report hexplorer-sim writes (--report), as JSON text.
  std::string report_json() const { return run_->report_json(sim::Interruption{}); }

  void write_plots(const std::string& dir) const {
    std::string why;
    if (!run_->write_plots(dir, &why)) throw Error("plots: " + why);
  }

#ifdef HEXPLORER_PY_RENDER
  render::Renderer& renderer(int width, int height) {
    if (!renderer_ || renderer_->options().width != width || renderer_->options().height != height) {
      renderer_ = std::make_unique<render::Renderer>();
      render::RenderOptions ro;
      ro.width = width;
      ro.height = height;
      ro.title = "Hexplorer  " + options().backend + " backend";
      ro.feet = s_->has_ground() ? render::FootMarking::kContact : render::FootMarking::kGaitPhase;
      std::string why;
      if (!renderer_->init(s_->robot(), ro, &why)) {
        renderer_.reset();
        throw Error("render: " + why);
      }
    }
    return *renderer_;
  }

  const std::vector<sim::TelemetryRow>& walk() const { return run_->rows(); }

  /// The walk's row nearest t (the rows come at the control rate).
  const sim::TelemetryRow& row_at(double t) const {
    if (walk().empty()) throw Error("render: nothing has run yet (bring_up or run first)");
    auto it = std::lower_bound(walk().begin(), walk().end(), t,
                               [](const sim::TelemetryRow& r, double x) { return r.t < x; });
    if (it == walk().end()) return walk().back();
    if (it != walk().begin() && std::abs(std::prev(it)->t - t) <= std::abs(it->t - t)) return *std::prev(it);
    return *it;
  }

  nb::ndarray<nb::numpy, std::uint8_t> snapshot(double t, int width, int height) {
    check_size(width, height, false);
    std::string why;
    std::vector<std::uint8_t> rgb;
    {
      nb::gil_scoped_release unlocked;
      render::Renderer& r = renderer(width, height);
      if (!r.render(row_at(std::isnan(t) ? walk().back().t : t), "", &why)) why = "render: " + why;
      else rgb = r.frame().to_rgb();
    }
    if (rgb.empty()) throw Error(why);
    return owned(std::move(rgb), {static_cast<std::size_t>(height), static_cast<std::size_t>(width), 3});
  }

  /// Frame k shows the row nearest k/fps, k < round(duration · fps) (hexplorer-sim --video).
  void write_video(const std::string& path, int fps, int width, int height) {
    check_size(width, height, true);
    if (fps < 1 || fps > 240) throw Error("write_video: fps wants 1..240 (got " + std::to_string(fps) + ")");
    if (walk().empty()) throw Error("write_video: nothing has run yet");
    std::string why;
    {
      nb::gil_scoped_release unlocked;
      render::Renderer& r = renderer(width, height);
      render::VideoEncoder enc;
      const long frames = std::lround(walk().back().t * fps);
      if (enc.open(path, width, height, fps, &why)) {
        for (long k = 0; k < frames && why.empty(); ++k)
          if (!r.render(row_at(static_cast<double>(k) / fps), "", &why) || !enc.write(r.frame(), &why)) break;
        if (why.empty()) enc.close(&why);
      }
    }
    if (!why.empty()) throw Error("write_video: " + why);
  }

  static void check_size(int w, int h, bool video) {
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
      throw Error("size wants 16..8192 each side (got " + std::to_string(w) + "x" + std::to_string(h) + ")");
    if (video && (w % 2 || h % 2)) throw Error("write_video: the video needs an even width and height (H.264 4:2:0)");
  }
#endif

  sim::Simulation& s() { return *s_; }
  const sim::RunOptions& options() const { return run_->options(); }
  std::size_t rows() const { return telemetry_.size(); }

 private:
  std::unique_ptr<sim::Run> run_;
  sim::Simulation* s_ = nullptr;
  std::vector<sim::TelemetryRow> telemetry_;
#ifdef HEXPLORER_PY_RENDER
  std::unique_ptr<render::Renderer> renderer_;
#endif
};

/// A schedule from a CSV path, an (N, 4|5) array of rows t, vx, vz, wy[, heave], or a
/// constant BodyInputs.
sim::CommandSchedule schedule_of(nb::handle commands) {
  sim::CommandSchedule s;
  std::string why;
  if (nb::isinstance<nb::str>(commands)) {
    if (!sim::CommandSchedule::load_csv(nb::cast<std::string>(commands), s, &why)) throw Error(why);
    return s;
  }
  if (nb::isinstance<gait::BodyInputs>(commands)) return sim::CommandSchedule::constant(nb::cast<gait::BodyInputs>(commands));
  const auto a = nb::cast<Rows>(commands);
  if (a.shape(1) != 4 && a.shape(1) != 5) throw Error("commands: wants rows (t, vx, vz, wy[, heave])");
  std::string text = a.shape(1) == 4 ? "t,vx,vz,wy\n" : "t,vx,vz,wy,heave\n";
  char buf[64];
  for (std::size_t i = 0; i < a.shape(0); ++i) {
    for (std::size_t j = 0; j < a.shape(1); ++j) {
      std::snprintf(buf, sizeof buf, "%s%.17g", j ? "," : "", a.data()[i * a.shape(1) + j]);
      text += buf;
    }
    text += "\n";
  }
  if (!sim::CommandSchedule::parse_csv(text, "<commands array>", s, &why)) throw Error(why);
  return s;
}

}  // namespace

void bind_sim(nb::module_& m) {
  m.attr("backends") = sim::backend_names(backends());
  nb::class_<Sim>(m, "Simulation",
                  "A simulated robot, any backend (sim/simulation.hpp): kinematic (ideal joints, §4.2), plant (the "
                  "nodes on motor models, on a stand, §5.4) or bullet (the nodes on the drives in a Bullet multibody "
                  "on the ground). Options are hexplorer-sim's, named without '--' and with '_' for '-': margin, "
                  "foothold, cwv_scale, signed_period, seed, u_max [m/s], no_homing_telemetry, inject_fault "
                  "('T:LEG:KIND' or a list), after_halt [s], telemetry_rate [Hz]. The same options and commands "
                  "give hexplorer-sim's telemetry and report.")
      .def(nb::init<const RobotModel&, const std::string&, const nb::kwargs&>(), nb::arg("robot"),
           nb::arg("backend") = "bullet", nb::arg("options"))
      .def("bring_up", [](Sim& s) {
             nb::gil_scoped_release unlocked;
             return s.bring_up();
           },
           "Homing and standing (rows with t < 0); True once walking. Idempotent; run and step call it.")
      .def("step", [](Sim& s, const gait::BodyInputs& I) {
             nb::gil_scoped_release unlocked;
             s.gait_tick(I);
           },
           nb::arg("command"), "One gait period (0.1 s) with the raw command I(t).")
      .def(
          "run",
          [](Sim& s, double duration, nb::object commands, int cycles) {
            if (cycles < 0 || cycles > 100000) throw Error("run: cycles wants 0..100000");
            sim::CommandSchedule schedule =
                commands.is_none() ? sim::CommandSchedule::constant(gait::BodyInputs{}) : schedule_of(commands);
            if (duration <= 0.0 && cycles == 0) duration = schedule.last_time();
            if (duration <= 0.0 && cycles == 0) throw Error("run: give duration, cycles, or commands that end after t = 0");
            if (duration > 0.0) in_range("run: duration", duration, 0.01, sim::kMaxRunTime, "s");
            const double t_end = duration > 0.0 ? duration : 3600.0;
            nb::gil_scoped_release unlocked;
            s.run(schedule, t_end, cycles);
          },
          nb::arg("duration") = 0.0, nb::arg("commands") = nb::none(), nb::arg("cycles") = 0,
          "Runs to `duration` [s] on the walk's time line (or `cycles` gait cycles), with hexplorer-sim's rules "
          "(after a halt the nodes run braked for after_halt). commands: a CSV path (t,vx,vz,wy[,heave]), an "
          "(N, 4|5) array of such rows, or a BodyInputs held constant. The GIL is released.")
      .def_prop_ro("time", [](Sim& s) { return s.s().time(); }, "[s] on the walk's time line")
      .def_prop_ro("phi", [](Sim& s) { return s.s().phi(); }, "the brain's gait phase φ")
      .def_prop_ro("walking", [](Sim& s) { return s.s().walking(); })
      .def_prop_ro("halted", [](Sim& s) { return s.s().halt().halted; })
      .def_prop_ro("halt_reason", [](Sim& s) { return s.s().halt().reason; })
      .def_prop_ro("fell", [](Sim& s) { return s.s().fell(); })
      .def_prop_ro("backend", [](Sim& s) { return s.options().backend; })
      .def_prop_ro("rows", &Sim::rows, "telemetry rows so far")
      .def("telemetry", &Sim::telemetry,
           "The telemetry so far as a dict of numpy columns, named as hexplorer-sim's CSV header (t, phi, beta, "
           "alpha, body_x, …, leg{i}_support, foot{i}_x, …; the motor columns with the plant and bullet backends). "
           "SI units, world frame (y up).")
      .def("telemetry_csv", &Sim::telemetry_csv, "The telemetry so far as hexplorer-sim writes it (--telemetry).")
      .def("report_json", &Sim::report_json, "The report as hexplorer-sim writes it (--report), JSON text.")
      .def(
          "report",
          [](const Sim& s) -> nb::dict {
            const std::string text = s.report_json();
            return nb::cast<nb::dict>(nb::module_::import_("json").attr("loads")(text));
          },
          "The report as a dict: hexplorer-sim's --report (SPEC §7: distance_m, rotation_rad, cycles, "
          "min/mean_stability_margin, fell, halted, ... and the backend's fields).")
      .def("write_plots", &Sim::write_plots, nb::arg("dir"), "hexplorer-sim's --plots: the gait diagram and S_M PNGs.")
#ifdef HEXPLORER_PY_RENDER
      .def("snapshot", &Sim::snapshot, nb::arg("t") = std::numeric_limits<double>::quiet_NaN(), nb::arg("width") = 640,
           nb::arg("height") = 480,
           "The frame at time t [s] (default: the last row) as an (height, width, 3) uint8 RGB array (OSMesa).")
      .def("write_video", &Sim::write_video, nb::arg("path"), nb::arg("fps") = 30, nb::arg("width") = 1280,
           nb::arg("height") = 720, "The walk so far as an H.264 MP4 (hexplorer-sim --video).")
#endif
      ;
}

}  // namespace hexplorer::python
