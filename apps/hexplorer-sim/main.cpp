// hexplorer-sim: walks the simulated robot headless and writes telemetry, a report and
// plots.  Backends: `kinematic` (ideal joints, thesis §4.2).
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include "command_schedule.hpp"
#include "gait_plots.hpp"
#include "hexplorer/io/gait_builder.hpp"
#include "hexplorer/io/robot_description.hpp"
#include "kinematic_simulation.hpp"
#include "walk_metrics.hpp"

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "hexplorer-sim: %s\n", msg.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hexplorer;
  CLI::App app{"Hexplorer walking simulation: telemetry, report and plots"};
  std::string model_path = HEXPLORER_DEFAULT_MODEL;
  std::string backend = "kinematic";
  double vx = 0.0, vz = 0.0, wy = 0.0, heave = 0.0;
  std::string commands_path, telemetry_path, report_path, plots_dir;
  double duration = 0.0;
  int cycles = 0;
  std::string margin = "exact", foothold = "margin";
  double cwv_scale = 0.95;
  bool signed_period = false, quiet = false;
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--backend", backend, "simulation backend")->check(CLI::IsMember({"kinematic"}));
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
  for (auto* o : {app.get_option("--vx"), app.get_option("--vz"), app.get_option("--wy")})
    o->excludes(cmd_opt);
  CLI11_PARSE(app, argc, argv);
  if (duration <= 0.0 && cycles <= 0 && commands_path.empty())
    return fail("give --duration S, --cycles N, or --commands FILE (which ends at its last row)");

  const LoadResult loaded = load_robot_model(model_path);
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

  sim::KinematicSimulationConfig config;
  gait::parse_margin_method(margin, config.gait.margin);
  gait::parse_foothold_method(foothold, config.gait.foothold);
  config.gait.cwv_scale = cwv_scale;
  config.gait.signed_period = signed_period;
  sim::KinematicSimulation simulation;
  if (!simulation.init(*loaded.model, config, &why)) return fail(why);

  sim::TelemetryWriter telemetry;
  if (!telemetry_path.empty() && !telemetry.open(telemetry_path, false, &why)) return fail(why);
  std::vector<sim::TelemetryRow> rows;
  sim::WalkMetricsAccumulator metrics;
  metrics.add(simulation.last_row());
  rows.push_back(simulation.last_row());
  const auto sink = [&](const sim::TelemetryRow& r) {
    metrics.add(r);
    if (!plots_dir.empty()) rows.push_back(r);
    if (telemetry.is_open()) telemetry.write(r);
  };
  const bool tty = !quiet && isatty(fileno(stderr));
  // A run with --cycles and no --duration is capped at an hour of simulated time.
  const double t_end = duration > 0.0 ? duration : 3600.0;
  int last_pct = -1;
  while (simulation.time() + 1e-9 < t_end && !simulation.halt().halted) {
    if (cycles > 0 && simulation.phi() - simulation.start_phi() >= cycles) break;
    simulation.gait_tick(schedule.at(simulation.time()), sink);
    if (tty) {
      const int pct = static_cast<int>(100.0 * simulation.time() / t_end);
      if (pct != last_pct) {
        std::fprintf(stderr, "\r[%-40s] %3d%%  t = %.1f s", std::string(static_cast<std::size_t>(pct * 40 / 100), '#').c_str(), pct, simulation.time());
        last_pct = pct;
      }
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const sim::WalkMetrics m = metrics.result();
  const sim::Halt& h = simulation.halt();
  if (!telemetry_path.empty() && !telemetry.close(&why)) return fail(why);
  if (!report_path.empty()) {
    const std::string extra = fmt::format(
        R"({{"backend":"{}","margin":"{}","foothold":"{}","cwv_scale":{},"signed_period":{}}})",
        backend, margin, foothold, cwv_scale, signed_period ? "true" : "false");
    if (!sim::write_report(report_path, m, false, h.halted, h.time, h.reason, h.leg, extra, &why))
      return fail(why);
  }
  if (!plots_dir.empty()) {
    const std::string title = fmt::format("{} backend, margin {}, foothold {}", backend, margin, foothold);
    if (!sim::write_gait_plots(plots_dir, rows, *loaded.model, title, &why)) return fail(why);
  }
  if (!quiet)
    std::printf("t = %.2f s  distance %.4f m  rotation %.4f rad  cycles %.2f  S_M min %.3f mean %.3f%s\n",
                m.duration, m.distance_m, m.rotation_rad, m.cycles, m.min_stability_margin,
                m.mean_stability_margin, h.halted ? ("  HALTED: " + h.reason).c_str() : "");
  return h.halted ? 1 : 0;
}
