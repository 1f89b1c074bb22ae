// hexplorer-sim's command line (run_options.hpp).
#include "run_options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "hexplorer/cli/options.hpp"
#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/sim/command_limits.hpp"

namespace hexplorer::sim_app {
namespace {

using cli::finite_in;
using cli::integer_in;

constexpr int kMinSide = 16, kMaxSide = 8192;  // video and snapshot size [px]

/// "WxH" with both sides in [kMinSide, kMaxSide]; false if not.
bool parse_size(const std::string& spec, int& w, int& h) {
  char tail = 0;
  return std::sscanf(spec.c_str(), "%dx%d%c", &w, &h, &tail) == 2 && w >= kMinSide && h >= kMinSide &&
         w <= kMaxSide && h <= kMaxSide;
}

/// "T:FILE" with T a finite time in [0, kMaxRunTime] s and FILE not empty; false if not.
bool parse_snapshot(const std::string& spec, Snapshot& sn) {
  const std::size_t colon = spec.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= spec.size()) return false;
  char* end = nullptr;
  sn.t = std::strtod(spec.c_str(), &end);
  if (end != spec.c_str() + colon || !std::isfinite(sn.t) || sn.t < 0.0 || sn.t > sim::kMaxRunTime) return false;
  sn.path = spec.substr(colon + 1);
  return true;
}

/// The telemetry rates: the divisors of the control rate, so rows stay on control ticks.
std::vector<int> telemetry_rates() {
  std::vector<int> r;
  for (int hz = 1; hz <= kControlRateHz; ++hz)
    if (kControlRateHz % hz == 0) r.push_back(hz);
  return r;
}

/// A validator that accepts what `parse` accepts, with parse's reason when not.
template <class T>
CLI::Validator parsed_by(bool (*parse)(const std::string&, T&, std::string*), const std::string& form) {
  return CLI::Validator(
      [parse](std::string& v) {
        T value;
        std::string why;
        return parse(v, value, &why) ? std::string() : why;
      },
      form);
}

}  // namespace

void add_options(CLI::App& app, SimOptions& o, const std::vector<std::string>& backends) {
  using sim::kMaxCommandHeave, sim::kMaxCommandSpeed, sim::kMaxCommandYawRate, sim::kMaxRunTime;
  app.add_option("--model", o.model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--backend", o.backend, "simulation backend: bullet (physics, the default), plant (motor models, on a stand) or kinematic (ideal joints)")->check(CLI::IsMember(backends));
  // The command's physical range (command_limits.hpp); within it, the gait's limit (β ≥ β_min)
  // is kept by the brain, which scales a faster command down and the run says so.
  const std::string beyond = " (faster than the gait allows is scaled down to its limit, and said)";
  app.add_option("--vx", o.vx, "constant body velocity along x_B [m/s]" + beyond)
      ->check(finite_in(-kMaxCommandSpeed, kMaxCommandSpeed, "m/s"));
  app.add_option("--vz", o.vz, "constant body velocity along z_B [m/s]" + beyond)
      ->check(finite_in(-kMaxCommandSpeed, kMaxCommandSpeed, "m/s"));
  app.add_option("--wy", o.wy, "constant yaw rate [rad/s]" + beyond)
      ->check(finite_in(-kMaxCommandYawRate, kMaxCommandYawRate, "rad/s"));
  app.add_option("--heave", o.heave, "constant body heave [m]")->check(finite_in(-kMaxCommandHeave, kMaxCommandHeave, "m"));
  auto* cmd_opt = app.add_option("--commands", o.commands_path,
                                 "commands CSV (t,vx,vz,wy[,heave]; piecewise constant; each row within the "
                                 "ranges of --vx, --vz, --wy, --heave, t within those of --duration)")
                      ->check(CLI::ExistingFile);
  app.add_option("--duration", o.duration, "simulated time [s]")->check(finite_in(0.01, kMaxRunTime, "s"));
  app.add_option("--cycles", o.cycles, "stop after N gait cycles (at most an hour of simulated time without --duration)")
      ->check(integer_in(1, 100000));
  app.add_option("--margin", o.margin, "temporal kinematic margin")
      ->check(CLI::IsMember({"first", "quadratic", "exact"}));
  app.add_option("--foothold", o.foothold, "foothold selection")->check(CLI::IsMember({"circle", "margin"}));
  app.add_option("--cwv-scale", o.cwv_scale, "constrained working volume scale")->check(finite_in(1e-3, 1.0));
  app.add_option("--step-height", o.step_height,
                 "transfer step height: the foot's apex above the support height [m] (the foot clears the "
                 "ground by it less its spring's travel; the lift's drive speed grows with it; at most 0.04 m, "
                 "what the shipped legs reach over their whole constrained working volume; default: the "
                 "backend's, 0.035 on Bullet, 0.04 otherwise)")
      ->check(finite_in(0.02, 0.04, "m"));
  app.add_option("--transfer", o.transfer,
                 "transfer trajectory: stages (the thesis's lift, move, lower) or overlapped (lift and move "
                 "overlapping; docs/gait.md); default: the backend's, overlapped on Bullet, stages otherwise")
      ->check(CLI::IsMember({"stages", "overlapped"}));
  app.add_flag("--signed-period", o.signed_period, "Orin's signed kinematic period");
  app.add_option("--telemetry", o.telemetry_path, "telemetry CSV output (a file, a link to one, a FIFO, a device, or - for stdout)");
  app.add_option("--telemetry-rate", o.telemetry_rate,
                 fmt::format("telemetry rows per second [Hz]: the divisors of the {} Hz control rate (the "
                             "report, video and plots use every control tick)",
                             kControlRateHz))
      ->check(CLI::IsMember(telemetry_rates()));
  app.add_option("--report", o.report_path, "report JSON output (a file, a link to one, a FIFO, a device, or -)");
  app.add_option("--plots", o.plots_dir, "directory for the PNG plots (created if missing)");
  app.add_flag("--quiet", o.quiet, "no progress output");
  app.add_flag("--check", o.check, "check the options, the model, the commands file and the output paths, "
                                   "then exit (0: the run would start) without simulating or writing anything");
  app.add_option("--inject-fault", o.fault_specs,
                 "T:LEG:KIND, T seconds after the walk starts, LEG 1..6, KIND hip-encoder, "
                 "screw-encoder, l2-encoder, estop, estop-wire or silent (repeatable)");
  app.add_option("--on-leg-fault", o.on_leg_fault_spec,
                 "a fault that leaves the leg able to lift (hip-encoder) parks the leg and walks on five legs "
                 "(walk-on, the default) or halts (halt); every other fault halts (kinematic: its own transition; "
                 "plant, bullet: the brain's, docs/gait.md)")
      ->check(CLI::IsMember({"halt", "walk-on"}));
  app.add_option("--seed", o.seed, "plant: seed of the drive parameters and the power-on pose")
      ->check(integer_in(0, std::numeric_limits<std::int64_t>::max()));
  app.add_option("--u-max", o.u_max, fmt::format("plant: transfer-foot speed U_max of the gait [m/s] (default: the backend's, "
                 "0.05 on Bullet, 0.025 on the plant; a transfer foot peaks at ≈ 4 U_max with the stages, ≈ 2.6 "
                 "U_max overlapped, and no foot moves faster than {} m/s at full drive)",
                 sim::kMaxFootSpeed))
      ->check(finite_in(1e-3, sim::kMaxTransferSpeed, "m/s"));
  app.add_option("--after-halt", o.after_halt, "plant: keep simulating (braked) this long after a halt [s]")
      ->check(finite_in(0.0, 3600.0, "s"));
  app.add_flag("--no-homing-telemetry", o.no_homing_telemetry,
               "plant: leave the bring-up rows (homing, standing; t < 0) out of the telemetry");
  // The world (hexplorer/sim/world.hpp): absent, the backend's default; a backend refuses
  // what it cannot honour.
  namespace wr = sim::world_ranges;
  app.add_option("--friction", o.friction, "bullet: foot–ground friction coefficient (default 0.8)")
      ->check(finite_in(wr::kFriction.lo, wr::kFriction.hi));
  app.add_option("--mass-scale", o.mass_scale, "bullet: every link's mass and inertia × S (default 1)")
      ->check(finite_in(wr::kMassScale.lo, wr::kMassScale.hi));
  app.add_option("--payload", o.payload_spec,
                 fmt::format("bullet: KG:X:Z, a point mass of KG in [{}, {}] kg on the body at (X, Z) in {{B}} [m], "
                             "at most {} m from the body axis (and inside its rings), at the height of the body's "
                             "centre of mass",
                             wr::kPayloadKg.lo, wr::kPayloadKg.hi, wr::kPayloadOffset.hi))
      ->check(parsed_by(&sim::parse_payload, "KG:X:Z"));
  app.add_option("--drive-spread", o.drive_spread,
                 "plant, bullet: the drive parameters' spread between drives × F (each range the seed draws from, "
                 "about its middle; 0: identical drives, 1: the default)")
      ->check(finite_in(wr::kDriveSpread.lo, wr::kDriveSpread.hi));
  app.add_option("--sensor-noise", o.sensor_noise_spec,
                 fmt::format("plant, bullet: JITTER[:BOUNCE_MS]: every encoder's position jittered by up to "
                             "± JITTER counts in [{}, {}] (uniform, at every read, before the count is taken: a count "
                             "one off near a cell boundary) and each foot contact switch bouncing (reading at random) "
                             "for BOUNCE_MS in [{}, {}] ms after each change (default 0); drawn from --seed",
                             wr::kJitter.lo, wr::kJitter.hi, wr::kBounceMs.lo, wr::kBounceMs.hi))
      ->check(parsed_by(&sim::parse_sensor_noise, "JITTER[:BOUNCE_MS]"));
  app.add_option("--gravity", o.gravity, "bullet: gravity [m/s²] (default 9.81)")
      ->check(finite_in(wr::kGravity.lo, wr::kGravity.hi, "m/s²"));
  app.add_option("--start", o.start_spec,
                 "bringup (the default: homing one leg at a time, standing up; Bullet: on a stand, then lowered) or "
                 "standing (plant, bullet: the homed, standing robot set directly: the plant walks at once, Bullet "
                 "after its second of settling on the ground; kinematic: either starts standing)")
      ->check(CLI::IsMember({"bringup", "standing"}));
  app.add_option("--video", o.video_path, "render the walk to an H.264 MP4 (OSMesa, off-screen)");
  app.add_option("--size", o.size_spec, fmt::format("video and snapshot size WxH [px], each side in [{}, {}] "
                 "(even numbers for the video)", kMinSide, kMaxSide))
      ->check(CLI::Validator(
          [](std::string& s) {
            int w = 0, h = 0;
            return parse_size(s, w, h) ? std::string()
                                       : fmt::format("wants WxH, {}..{} each, e.g. 1280x720 (got {})", kMinSide,
                                                     kMaxSide, s);
          },
          "WxH"));
  app.add_option("--fps", o.fps, "video frame rate [1/s]")->check(integer_in(1, 240));
  app.add_option("--snapshot", o.snapshot_specs,
                 fmt::format("T:FILE.png, the frame at time T [s], T in [0, {}] (repeatable)", kMaxRunTime))
      ->check(CLI::Validator(
          [](std::string& s) {
            Snapshot sn;
            return parse_snapshot(s, sn) ? std::string()
                                         : fmt::format("wants T:FILE.png with T in [0, {}] s (got {})", sim::kMaxRunTime, s);
          },
          "T:FILE"));
  for (auto* opt : {app.get_option("--vx"), app.get_option("--vz"), app.get_option("--wy")}) opt->excludes(cmd_opt);
  // Calibration logs instead of a walk (record_log.hpp, docs/calibration.md).
  RecordLogOptions& rec = o.rec;
  auto* rec_opt = app.add_option("--record-log", rec.path,
                                 "record a calibration log instead of walking: FILE.csv, or FILE.log (candump)");
  app.add_option("--log-kind", rec.kind, "joint-run (open-loop runs, plant) or geometry (poses + measured feet)")
      ->check(CLI::IsMember({"joint-run", "geometry"}))->needs(rec_opt);
  app.add_option("--legs", rec.legs, "record-log: legs 1..6 (default all)")->delimiter(',')->needs(rec_opt);
  app.add_option("--joints", rec.joints, "record-log joint-run: L1,L2,theta3 (default all)")->delimiter(',')->needs(rec_opt);
  app.add_option("--perturb-mm", rec.perturb_mm, "record-log: simulate a robot whose R1..R7 differ by up to ± this [mm]")
      ->check(finite_in(0.0, 10.0, "mm"))->needs(rec_opt);
  app.add_option("--perturb-counts", rec.perturb_counts, "record-log: ... and whose encoder zeros differ by up to "
                                                          "± L1,L2,hip counts")
      ->check(finite_in(0.0, 1e5, "counts"))->delimiter(',')->needs(rec_opt);
  app.add_option("--truth", rec.truth_path, "record-log: write the simulated robot's description (URDF) here")
      ->needs(rec_opt);
  app.add_option("--samples", rec.samples, "record-log geometry: poses per leg")
      ->check(integer_in(1, 10000000))->needs(rec_opt);
  app.add_option("--noise", rec.noise, "record-log geometry: per-axis measurement sigma [m]")
      ->check(finite_in(0.0, 0.01, "m"))->needs(rec_opt);
  app.add_option("--outliers", rec.outliers, "record-log geometry: fraction of gross measurement errors")
      ->check(finite_in(0.0, 0.5))->needs(rec_opt);
}

bool finish_options(const CLI::App& app, SimOptions& o, std::string* why) {
  const auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  o.backend_given = app.get_option("--backend")->count() > 0;
  // Every output path, before anything runs: a run must not end in a path it cannot write.
  std::vector<std::pair<std::string, std::string>> outputs;  // option, path
  if (!o.rec.path.empty()) {
    outputs.emplace_back("--record-log", o.rec.path);
    if (!o.rec.truth_path.empty()) outputs.emplace_back("--truth", o.rec.truth_path);
  } else {
    if (app.get_option("--telemetry")->count() > 0) outputs.emplace_back("--telemetry", o.telemetry_path);
    if (app.get_option("--report")->count() > 0) outputs.emplace_back("--report", o.report_path);
    if (app.get_option("--video")->count() > 0) outputs.emplace_back("--video", o.video_path);
  }
  o.snapshots.clear();
  for (const std::string& spec : o.snapshot_specs) {
    Snapshot sn;
    if (!parse_snapshot(spec, sn))
      return fail(fmt::format("--snapshot wants T:FILE.png with T in [0, {}] s (got {})", sim::kMaxRunTime, spec));
    o.snapshots.push_back(sn);
    outputs.emplace_back("--snapshot", sn.path);
  }
  int stdout_outputs = 0;
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const auto& [option, path] = outputs[k];
    std::string reason;
    if (!cli::check_output_path(path, option, &reason)) return fail(reason);
    if (path == "-" && ++stdout_outputs > 1) return fail(option + " -: only one output can go to standard output");
    std::error_code ec;
    for (std::size_t m = 0; m < k; ++m)
      if (path != "-" && outputs[m].second != "-" &&
          std::filesystem::weakly_canonical(path, ec) == std::filesystem::weakly_canonical(outputs[m].second, ec))
        return fail(option + " '" + path + "': " + outputs[m].first + " writes the same file");
  }
  if (app.get_option("--plots")->count() > 0) {
    std::error_code ec;
    if (o.plots_dir.empty()) return fail("--plots '': an empty path names no directory");
    if (std::filesystem::exists(o.plots_dir, ec) && !std::filesystem::is_directory(o.plots_dir, ec))
      return fail("--plots '" + o.plots_dir + "': exists and is not a directory");
  }
  const char* world_options[] = {"--friction", "--mass-scale", "--payload", "--drive-spread", "--sensor-noise",
                                 "--gravity", "--start"};
  if (!o.rec.path.empty()) {
    for (const char* name : world_options)
      if (app.get_option(name)->count() > 0) return fail(std::string(name) + ": not with --record-log (a walk's option)");
    return true;  // the rest is the walk's
  }
  o.world = sim::WorldOptions{};
  const auto given = [&](const char* name) { return app.get_option(name)->count() > 0; };
  if (given("--friction")) o.world.friction = o.friction;
  if (given("--mass-scale")) o.world.mass_scale = o.mass_scale;
  if (given("--drive-spread")) o.world.drive_spread = o.drive_spread;
  if (given("--gravity")) o.world.gravity = o.gravity;
  std::string err;
  if (given("--payload")) {
    sim::Payload p;
    if (!sim::parse_payload(o.payload_spec, p, &err)) return fail(err);
    o.world.payload = p;
  }
  if (given("--sensor-noise")) {
    sim::SensorNoise n;
    if (!sim::parse_sensor_noise(o.sensor_noise_spec, n, &err)) return fail(err);
    o.world.sensor_noise = n;
  }
  if (!sim::parse_start(o.start_spec, o.start)) return fail("--start wants bringup or standing (got " + o.start_spec + ")");
  if (!parse_size(o.size_spec, o.width, o.height))
    return fail(fmt::format("--size wants WxH, {}..{} each, e.g. 1280x720 (got {})", kMinSide, kMaxSide, o.size_spec));
  if (!o.video_path.empty() && (o.width % 2 != 0 || o.height % 2 != 0))
    return fail("--size: the video needs an even width and height (H.264 4:2:0)");
  if (!control::parse_leg_fault_policy(o.on_leg_fault_spec, o.on_leg_fault))
    return fail("--on-leg-fault wants halt or walk-on (got '" + o.on_leg_fault_spec + "')");
  o.faults.clear();
  for (const std::string& f : o.fault_specs) {
    sim::PlantFault pf;
    if (!sim::parse_plant_fault(f, pf, &err)) return fail(err);
    o.faults.push_back(pf);
  }
  if (o.duration <= 0.0 && o.cycles <= 0 && o.commands_path.empty())
    return fail("give --duration S, --cycles N, or --commands FILE (which ends at its last row)");
  return true;
}

int parse_options(int argc, char** argv, SimOptions& o, const std::vector<std::string>& backends) {
  CLI::App app{"Hexplorer walking simulation: telemetry, report and plots"};
  add_options(app, o, backends);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    std::fprintf(stderr, "hexplorer-sim: %s\nRun with --help for the options and their ranges.\n", e.what());
    return 2;
  }
  std::string why;
  if (!finish_options(app, o, &why)) {
    std::fprintf(stderr, "hexplorer-sim: %s\n", why.c_str());
    return 2;
  }
  return -1;
}

}  // namespace hexplorer::sim_app
