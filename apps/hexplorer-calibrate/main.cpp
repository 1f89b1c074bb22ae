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
// output file.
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
#include "hexplorer/description/robot_description.hpp"
#include "atomic_write.hpp"

namespace fs = std::filesystem;
using namespace hexplorer;
using hexplorer::apps::write_atomically;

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
  pwm->add_option("--knots", knots, "knots per branch, dead-zone edge included (2..16)")->check(CLI::Range(2, 16));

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
      ->capture_default_str()->check(CLI::Range(1e-7, 0.01));
  geo->add_option("--max-samples", geo_options.max_samples_per_leg,
                  "the most samples of a leg fitted (about 2.4 kB each while fitting: 100000 take 250 MB); above "
                  "it an evenly spaced subset")
      ->capture_default_str()->check(CLI::Range(geo_options.min_samples, 10000000));

  for (auto* sc : {pwm, geo}) {
    sc->add_option("--plots", plots_dir, "directory for the PNGs (default: beside the output)");
    sc->add_flag("--no-plots", no_plots, "write no PNGs");
    sc->add_flag("-q,--quiet", quiet, "no summary table");
  }
  CLI11_PARSE(app, argc, argv);

  const description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) return fail(loaded.error.message());
  const RobotModel& model = *loaded.model;

  if (pwm->parsed()) {
    std::vector<calib::JointRunSample> all;
    const calib::EncoderStepLimits limits = calib::encoder_step_limits(model);
    for (const auto& l : logs) {
      calib::JointRunResult r = calib::read_joint_run_log(l, limits);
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
    if (!quiet) std::cout << calib::pwm_summary(fit);
    if (!write_atomically(out, text, why)) return fail(why);
    if (!no_plots)
      for (const auto& j : fit.joints) {
        const std::string p = plot_path(out, plots_dir, "leg" + std::to_string(j.leg) + "-" +
                                                            control::kJointNames[static_cast<std::size_t>(j.joint)]);
        if (!calib::plot_pwm_fit(j, p, &why)) std::cerr << "hexplorer-calibrate: warning: " << p << ": " << why << "\n";
      }
    if (!quiet) std::cout << "wrote " << out << "\n";
    return 0;
  }

  // geometry
  std::vector<calib::GeometrySample> all;
  for (const auto& l : logs) {
    calib::GeometryLogResult r = calib::read_geometry_csv(l);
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
  if (!fit.ok) return fail(fit.error);
  std::string xml;
  if (!read_file(model_path, xml)) return fail(model_path + ": cannot read the file");
  const description::WriteResult w = description::write_robot_model(fit.model, xml, out);
  if (!w) return fail(w.error.message());
  if (!quiet) std::cout << calib::geometry_summary(fit);
  std::string why;
  if (!write_atomically(out, *w.xml, why)) return fail(why);
  if (!no_plots)
    for (const auto& l : fit.legs) {
      const std::string p = plot_path(out, plots_dir, "leg" + std::to_string(l.leg));
      if (!calib::plot_geometry_fit(l, p, &why)) std::cerr << "hexplorer-calibrate: warning: " << p << ": " << why << "\n";
    }
  if (!quiet) {
    std::cout << "wrote " << out << "\n";
  }
  return 0;
}
