// hexplorer-calibrate: fits the feed-forward PWM→velocity maps and the leg geometry from
// robot logs (docs/calibration.md).
//
//   hexplorer-calibrate pwm-map LOG... -o FILE      (LOG: CSV or a candump log of JOINT_RUN frames)
//       [--model URDF] [--base FF.yaml] [--method trace|thesis]
//   hexplorer-calibrate geometry LOG... --model URDF -o URDF [--fix R5,dtheta3] [--hold-unobservable]
//       [--noise SIGMA] [--max-samples N]
//
// A summary table goes to stdout, a PNG of each fit next to the output (or into --plots DIR).
// Bad input — a malformed line ("file:line: reason"), or a fit that does not fit (the
// acceptance checks of docs/calibration.md) — a message on stderr, exit status 1, and no
// output file.  An option outside its range (shown in --help) or an output path that cannot
// be written: the option named on stderr, exit status 2, before any log is read.
//
// Every output (the YAML or URDF, each PNG) is written whole or not at all (cli::OutputFile:
// beside the target, renamed over it).  A SIGINT or SIGTERM before the output is written
// stops the run and writes nothing (exit 130 or 143; an existing output stays as it was);
// one while the plots are written leaves the output and the plots already written, all
// whole; a second signal removes a file being written and ends at once (cli::StopSignals).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hexplorer/calib/geometry_fit.hpp"
#include "hexplorer/calib/logs.hpp"
#include "hexplorer/calib/pwm_fit.hpp"
#include "hexplorer/calib/report.hpp"
#include "hexplorer/calib/feedforward_file.hpp"
#include "hexplorer/cli/options.hpp"
#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/description/robot_description.hpp"

namespace fs = std::filesystem;
using namespace hexplorer;

namespace {

int fail(const std::string& why) {
  std::cerr << "hexplorer-calibrate: error: " << why << "\n";
  return 1;
}

std::string plot_path(const std::string& out, const std::string& dir, const std::string& suffix) {
  const fs::path o(out);
  const fs::path d = dir.empty() ? (o.has_parent_path() ? o.parent_path() : fs::path(".")) : fs::path(dir);
  return (d / (o.stem().string() + "-" + suffix + ".png")).string();
}

/// Writes `text` to `path` whole or not at all (`option` names it in messages).
bool write_output(const std::string& path, const std::string& option, const std::string& text, std::string* why) {
  cli::OutputFile f;
  return f.open(path, option, why) && f.write(text, why) && f.commit(why);
}

/// A PNG by a plotting function that writes by path, whole or not at all.
template <class Plot>
bool write_plot(const std::string& path, Plot plot, std::string* why) {
  cli::OutputFile f;
  if (!f.open(path, "--plots", why, false)) return false;
  if (!plot(f.writing_path(), why)) return false;  // the destructor removes the temporary
  return f.commit(why);
}

int interrupted() {
  std::cerr << "hexplorer-calibrate: interrupted: nothing written\n";
  return cli::StopSignals::exit_code();
}

bool read_file(const std::string& path, std::string& text) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  text = s.str();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using cli::finite_in;
  using cli::integer_in;
  cli::StopSignals::install();
  CLI::App app{"Hexplorer calibration: feed-forward PWM maps and leg geometry from robot logs"};
  app.require_subcommand(1);

  std::vector<std::string> logs;
  std::string out, model_path = HEXPLORER_DEFAULT_MODEL, base, method = "trace", plots_dir;
  int knots = 6;
  calib::GeometryFitOptions geo_options;
  bool no_plots = false, hold = false, quiet = false;
  std::vector<std::string> fix;

  const std::string ceiling = "; a log holds at most " + std::to_string(calib::kMaxLogRows) + " rows";
  auto* pwm = app.add_subcommand("pwm-map", "fit per-joint PWM->velocity maps from open-loop runs "
                                            "(CSV t,leg,pwm,count,joint, or candump logs of JOINT_RUN frames) and write the feed-forward YAML" +
                                            ceiling + "; an encoder step faster than the drive can move is an error");
  pwm->add_option("LOG", logs, "open-loop run logs (CSV, or candump: a first line starting with '(')")->required()->check(CLI::ExistingFile);
  pwm->add_option("-o,--output", out, "feed-forward file to write (YAML)")->required();
  pwm->add_option("--model", model_path, "robot description (encoder resolutions, nominal speeds)")
      ->check(CLI::ExistingFile);
  pwm->add_option("--base", base, "feed-forward file whose maps are kept for joints not in the logs "
                                  "(default: the model's nominal linear maps)")->check(CLI::ExistingFile);
  pwm->add_option("--method", method, "trace (whole velocity trace, default) or thesis (5.2.1 mean velocity)")
      ->check(CLI::IsMember({"trace", "thesis"}));
  pwm->add_option("--knots", knots, "knots per branch, dead-zone edge included")->check(integer_in(2, 16))
      ->capture_default_str();

  auto* geo = app.add_subcommand("geometry", "fit R1..R7 and encoder zero offsets per leg from geometry runs "
                                             "(CSV t,leg,L1,L2,theta3,foot_x,foot_y,foot_z) and write the URDF" +
                                             ceiling + " (64 bytes each in memory)");
  geo->add_option("LOG", logs, "geometry run logs (CSV)")->required()->check(CLI::ExistingFile);
  geo->add_option("--model", model_path, "robot description the logs were recorded with (the nominal)")
      ->required()->check(CLI::ExistingFile);
  geo->add_option("-o,--output", out, "updated robot description to write (URDF)")->required();
  geo->add_option("--fix", fix, "parameters to hold at nominal (R1..R7, dL1, dL2, dtheta3)")->delimiter(',');
  geo->add_flag("--hold-unobservable", hold, "hold parameters the log cannot observe instead of failing");
  geo->add_option("--noise", geo_options.measurement_noise,
                  "per-axis standard deviation of the foot measurement [m]; the fit is refused when its foot RMS "
                  "is more than this noise and the readings' quantization can give")
      ->capture_default_str()->check(finite_in(1e-7, 0.01, "m"));
  geo->add_option("--max-samples", geo_options.max_samples_per_leg,
                  "the most samples of a leg fitted (about 2.4 kB each while fitting: 100000 take 250 MB); above "
                  "it an evenly spaced subset")
      ->capture_default_str()->check(integer_in(geo_options.min_samples, 10000000));

  for (auto* sc : {pwm, geo}) {
    sc->add_option("--plots", plots_dir, "directory for the PNGs (default: beside the output)");
    sc->add_flag("--no-plots", no_plots, "write no PNGs");
    sc->add_flag("-q,--quiet", quiet, "no summary table");
  }
  if (const int status = cli::parse_command_line(app, argc, argv, "hexplorer-calibrate"); status >= 0) return status;
  {
    std::string why;
    if (!cli::check_output_path(out, "--output", &why)) {
      std::cerr << "hexplorer-calibrate: " << why << "\n";
      return 2;
    }
    if (out == "-" && !no_plots && plots_dir.empty()) {
      std::cerr << "hexplorer-calibrate: --output -: give --plots DIR or --no-plots (the PNGs go beside a file)\n";
      return 2;
    }
  }
  // With the output on standard output, the summary goes to stderr.
  std::ostream& summary = out == "-" ? std::cerr : std::cout;

  const description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) return fail(loaded.error.message());
  const RobotModel& model = *loaded.model;

  if (pwm->parsed()) {
    std::vector<calib::JointRunSample> all;
    const calib::EncoderStepLimits limits = calib::encoder_step_limits(model);
    for (const auto& l : logs) {
      calib::JointRunResult r = calib::read_joint_run_log(l, limits);
      if (cli::StopSignals::requested()) return interrupted();  // a log cut short by the signal is no log
      if (!r) return fail(r.error.message());
      if (all.size() + r.samples->size() > calib::kMaxLogRows)
        return fail(l + ": the logs hold more than " + std::to_string(calib::kMaxLogRows) + " rows together");
      if (all.empty()) all = std::move(*r.samples);
      else all.insert(all.end(), r.samples->begin(), r.samples->end());
    }
    calib::PwmFitOptions o;
    o.method = method == "thesis" ? calib::PwmFitMethod::kThesis : calib::PwmFitMethod::kTrace;
    o.knots = knots;
    const calib::PwmFitResult fit = calib::fit_pwm_maps(model, all, o);
    if (cli::StopSignals::requested()) return interrupted();
    if (!fit.ok) return fail(fit.error);
    control::RobotFeedforward ff = calib::nominal_feedforward(model);
    if (!base.empty()) {
      std::string why;
      if (!calib::load_feedforward_file(base, ff, &why)) return fail(why);
    }
    ff = calib::merge_fits(ff, fit.joints);
    const std::string text = calib::format_feedforward_with_residuals(ff, fit.joints);
    control::RobotFeedforward check{};
    std::string why;
    if (!calib::parse_feedforward_yaml(text, out, check, &why))
      return fail("internal: the feed-forward text does not re-load: " + why);
    if (!quiet) summary << calib::pwm_summary(fit);
    if (cli::StopSignals::requested()) return interrupted();
    if (!write_output(out, "--output", text, &why)) return fail(why);
    if (!quiet) summary << "wrote " << out << "\n";
    if (!no_plots)
      for (const auto& j : fit.joints) {
        if (cli::StopSignals::requested()) break;
        const std::string p = plot_path(out, plots_dir, "leg" + std::to_string(j.leg) + "-" +
                                                            control::kJointNames[static_cast<std::size_t>(j.joint)]);
        const auto plot = [&j](const std::string& path, std::string* w) { return calib::plot_pwm_fit(j, path, w); };
        if (!write_plot(p, plot, &why)) std::cerr << "hexplorer-calibrate: warning: " << p << ": " << why << "\n";
      }
    return cli::StopSignals::exit_code();
  }

  // geometry
  std::vector<calib::GeometrySample> all;
  for (const auto& l : logs) {
    calib::GeometryLogResult r = calib::read_geometry_csv(l);
    if (cli::StopSignals::requested()) return interrupted();  // a log cut short by the signal is no log
    if (!r) return fail(r.error.message());
    if (all.size() + r.samples->size() > calib::kMaxLogRows)
      return fail(l + ": the logs hold more than " + std::to_string(calib::kMaxLogRows) + " rows together");
    if (all.empty()) all = std::move(*r.samples);
    else all.insert(all.end(), r.samples->begin(), r.samples->end());
  }
  calib::GeometryFitOptions o = geo_options;
  o.hold_unobservable = hold;
  for (const auto& f : fix) {
    calib::GeometryParam p{};
    if (!calib::geometry_param_from_name(f, p))
      return fail("--fix: unknown parameter '" + f + "' (expected R1..R7, dL1, dL2, dtheta3)");
    o.fixed.push_back(p);
  }
  const calib::GeometryFitResult fit = calib::fit_geometry(model, all, o);
  for (const auto& n : fit.notes) std::cerr << "hexplorer-calibrate: note: " << n << "\n";
  if (cli::StopSignals::requested()) return interrupted();
  if (!fit.ok) return fail(fit.error);
  std::string xml;
  if (!read_file(model_path, xml)) return fail(model_path + ": cannot read the file");
  const description::WriteResult w = description::write_robot_model(fit.model, xml, out);
  if (!w) return fail(w.error.message());
  if (!quiet) summary << calib::geometry_summary(fit);
  std::string why;
  if (cli::StopSignals::requested()) return interrupted();
  if (!write_output(out, "--output", *w.xml, &why)) return fail(why);
  if (!quiet) summary << "wrote " << out << "\n";
  if (!no_plots)
    for (const auto& l : fit.legs) {
      if (cli::StopSignals::requested()) break;
      const std::string p = plot_path(out, plots_dir, "leg" + std::to_string(l.leg));
      const auto plot = [&l](const std::string& path, std::string* w2) { return calib::plot_geometry_fit(l, path, w2); };
      if (!write_plot(p, plot, &why)) std::cerr << "hexplorer-calibrate: warning: " << p << ": " << why << "\n";
    }
  return cli::StopSignals::exit_code();
}
