// hexplorer-sim: walks the simulated robot headless and writes telemetry, a report and
// plots.  Backends: `kinematic` (ideal joints, thesis §4.2); `plant` (the brain and leg
// nodes on the plant's motor models, body on a stand: the thesis's "swimming", §5.4; the
// legs are homed first, and the walk's time line starts after homing — see
// sim/plant_simulation.hpp, which also lists the telemetry's fault codes).
#include <algorithm>
#include <cmath>
#include <cstdint>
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
#include "plant_simulation.hpp"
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
  std::vector<std::string> fault_specs;
  std::uint64_t seed = 1;
  double u_max = 0.025, after_halt = 0.5;
  bool no_homing_telemetry = false;
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--backend", backend, "simulation backend")->check(CLI::IsMember({"kinematic", "plant"}));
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
  app.add_option("--u-max", u_max, "plant: transfer-foot speed U_max of the gait [m/s] (the screws "
                 "reach ≈ 22 mm/s)")->check(CLI::Range(1e-3, 1.0));
  app.add_option("--after-halt", after_halt, "plant: keep simulating (braked) this long after a halt [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-homing-telemetry", no_homing_telemetry,
               "plant: leave the bring-up rows (homing, standing; t < 0) out of the telemetry");
  for (auto* o : {app.get_option("--vx"), app.get_option("--vz"), app.get_option("--wy")})
    o->excludes(cmd_opt);
  CLI11_PARSE(app, argc, argv);
  std::vector<sim::PlantFault> faults;
  for (const std::string& f : fault_specs) {
    sim::PlantFault pf;
    std::string err;
    if (!sim::parse_plant_fault(f, pf, &err)) return fail(err);
    faults.push_back(pf);
  }
  if (!faults.empty() && backend != "plant") return fail("--inject-fault needs --backend plant");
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
  const bool plant_backend = backend == "plant";
  sim::KinematicSimulation kinematic;
  sim::PlantSimulation plant;
  if (plant_backend) {
    sim::PlantSimulationConfig pc;
    pc.gait = config.gait;
    pc.plant.seed = seed;
    pc.u_max = u_max;
    pc.homing_telemetry = !no_homing_telemetry;
    pc.faults = faults;
    if (!plant.init(*loaded.model, pc, &why)) return fail(why);
  } else if (!kinematic.init(*loaded.model, config, &why)) {
    return fail(why);
  }
  const auto sim_time = [&] { return plant_backend ? plant.time() : kinematic.time(); };
  const auto sim_phi = [&] { return plant_backend ? plant.phi() : kinematic.phi(); };
  const auto sim_halt = [&]() -> const sim::Halt& { return plant_backend ? plant.halt() : kinematic.halt(); };

  sim::TelemetryWriter telemetry;
  if (!telemetry_path.empty() && !telemetry.open(telemetry_path, plant_backend, &why)) return fail(why);
  std::vector<sim::TelemetryRow> rows;
  sim::WalkMetricsAccumulator metrics;
  bool metrics_started = false;
  const auto sink = [&](const sim::TelemetryRow& r) {
    if (telemetry.is_open()) telemetry.write(r);
    if (r.t < -1e-9) return;  // the plant's bring-up: not part of the walk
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
  if (plant_backend) {
    if (tty) std::fprintf(stderr, "homing the legs one at a time, then standing...\n");
    plant.bring_up(sink);
    if (!quiet)
      std::fprintf(stderr, "bring-up: homing %.2f s (sum over the legs), walking after %.2f s of simulated time\n",
                   plant.homing_time(), plant.bring_up_time());
    if (!metrics_started) sink(plant.last_row());
  } else {
    sink(kinematic.last_row());
  }
  // A run with --cycles and no --duration is capped at an hour of simulated time.
  const double t_end = duration > 0.0 ? duration : 3600.0;
  int last_pct = -1;
  while (sim_time() + 1e-9 < t_end) {
    if (sim_halt().halted) {
      // The plant's nodes keep running braked after a halt: show it for --after-halt.
      if (!plant_backend || plant.bring_up_time() <= 0.0 || !plant.walking() ||
          sim_time() + 1e-9 >= sim_halt().time + after_halt)
        break;
    } else if (cycles > 0 && sim_phi() - (plant_backend ? plant.start_phi() : kinematic.start_phi()) >= cycles) {
      break;
    }
    const gait::BodyInputs in = schedule.at(sim_time());
    if (plant_backend) plant.gait_tick(in, sink);
    else kinematic.gait_tick(in, sink);
    if (tty) {
      const int pct = static_cast<int>(100.0 * sim_time() / t_end);
      if (pct != last_pct) {
        std::fprintf(stderr, "\r[%-40s] %3d%%  t = %.1f s", std::string(static_cast<std::size_t>(std::clamp(pct, 0, 100) * 40 / 100), '#').c_str(), pct, sim_time());
        last_pct = pct;
      }
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const sim::WalkMetrics m = metrics.result();
  const sim::Halt& h = sim_halt();
  if (!telemetry_path.empty() && !telemetry.close(&why)) return fail(why);
  if (!report_path.empty()) {
    std::string extra = fmt::format(
        R"({{"backend":"{}","margin":"{}","foothold":"{}","cwv_scale":{},"signed_period":{})",
        backend, margin, foothold, cwv_scale, signed_period ? "true" : "false");
    if (plant_backend) {
      const auto num = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("null"); };
      std::string fl;
      for (const sim::PlantFault& f : faults)
        fl += fmt::format(R"({}{{"time":{},"leg":{},"kind":"{}"}})", fl.empty() ? "" : ",", f.time, f.leg,
                          sim::plant_fault_kind_name(f.kind));
      extra += fmt::format(
          R"(,"seed":{},"u_max":{},"homing_time":{},"bring_up_time":{},"first_fault_time":{},)"
          R"("all_braked_time":{},"injected_faults":[{}])",
          seed, u_max, plant.homing_time(), plant.bring_up_time(), num(plant.first_fault_time()),
          num(plant.all_braked_time()), fl);
    }
    extra += "}";
    if (!sim::write_report(report_path, m, false, h.halted, h.time, h.reason, h.leg, extra, &why))
      return fail(why);
  }
  if (!plots_dir.empty()) {
    const std::string title = fmt::format("{} backend, margin {}, foothold {}", backend, margin, foothold);
    if (!sim::write_gait_plots(plots_dir, rows, plant_backend ? plant.robot() : *loaded.model, title, &why))
      return fail(why);
  }
  if (!quiet)
    std::printf("t = %.2f s  distance %.4f m  rotation %.4f rad  cycles %.2f  S_M min %.3f mean %.3f%s\n",
                m.duration, m.distance_m, m.rotation_rad, m.cycles, m.min_stability_margin,
                m.mean_stability_margin, h.halted ? ("  HALTED: " + h.reason).c_str() : "");
  return h.halted ? 1 : 0;
}
