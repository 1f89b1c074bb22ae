// hexplorer-campaign: many simulations and how the controller fares over them
// (docs/campaigns.md).
//
//   hexplorer-campaign generate --kind random|grid|schedule [options] -o runs.jsonl
//   hexplorer-campaign run runs.jsonl --out DIR [--jobs N] [--time-limit S] [--telemetry] [--sim PATH]
//   hexplorer-campaign run-one runs.jsonl --id ID --out DIR [--results FILE]
//   hexplorer-campaign run-slice runs.jsonl --index K --count M --out DIR --results FILE
//   hexplorer-campaign slurm runs.jsonl --out DIR [--partition P] [--max-parallel K] [--runs-per-task M]
//                      [--time-limit S] [--mem MB] [--wait] [--dry-run]
//   hexplorer-campaign summarize DIR [-o SUMMARY.md] [--plots DIR] [--worst N] [--max-slip MM]
//                      [--margin-over grounded|switches] [--require-clean FRACTION]
//   hexplorer-campaign compare DIR1 DIR2
//
// Exit status: 0 done (runs that fail are results, not errors); 1 the runner or a file
// failed; 2 bad options or a bad manifest; 3 summarize: fewer clean runs than
// --require-clean asks; 128 + signal when stopped by SIGINT/SIGTERM.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "hexplorer/campaign/command_line.hpp"
#include "hexplorer/campaign/compare.hpp"
#include "hexplorer/campaign/generate.hpp"
#include "hexplorer/campaign/manifest.hpp"
#include "hexplorer/campaign/results.hpp"
#include "hexplorer/campaign/runner.hpp"
#include "hexplorer/campaign/summary.hpp"
#include "hexplorer/campaign/summary_plots.hpp"
#include "hexplorer/cli/options.hpp"
#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "progress.hpp"
#include "slurm_command.hpp"

namespace fs = std::filesystem;
using namespace hexplorer;

namespace {

int fail(const std::string& why, int code) {
  std::fprintf(stderr, "hexplorer-campaign: %s\n", why.c_str());
  return code;
}

/// hexplorer-sim beside this program: bin/ of an install prefix, or apps/hexplorer-sim/ of
/// the build tree; "" when neither has it.
std::string find_sim() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::string();
  const fs::path here = self.parent_path();
  for (const fs::path& p : {here / "hexplorer-sim", here / ".." / "hexplorer-sim" / "hexplorer-sim"})
    if (fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0) return p.lexically_normal().string();
  return std::string();
}

/// An absolute folder path without a trailing separator.
std::string absolute_dir(const std::string& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p.string();
}

bool write_output(const std::string& path, const std::string& option, const std::string& text, std::string* why) {
  cli::OutputFile out;
  return out.open(path, option, why) && out.write(text, why) && out.commit(why);
}

struct RunCommand {
  std::string manifest, out, sim, results, id;
  int jobs = 1;
  std::int64_t index = 0, count = 1;
  double time_limit = 3600.0;
  bool telemetry = false, quiet = false;
};

int run_runs(const std::vector<campaign::Run>& runs, const RunCommand& c, const std::string& results_path) {
  campaign::RunnerOptions o;
  o.sim = c.sim.empty() ? find_sim() : c.sim;
  if (o.sim.empty())
    return fail("cannot find hexplorer-sim beside this program (bin/ of the install, or the build tree's "
                "apps/hexplorer-sim/): give --sim PATH", 2);
  o.out_dir = c.out;
  o.results_path = results_path;
  o.jobs = c.jobs;
  o.time_limit_s = c.time_limit;
  o.telemetry = c.telemetry;
  cli::StopSignals::install();
  campaign_app::Progress progress(isatty(fileno(stderr)) != 0, c.quiet);
  bool announced = false;
  campaign::RunnerHooks hooks;
  hooks.planned = [&](int to_run, int skipped) { progress.planned(to_run, skipped); };
  hooks.started = [&](const campaign::Run& r) { progress.started(r); };
  hooks.finished = [&](const campaign::Result& r) { progress.finished(r); };
  hooks.interrupted = [&](const campaign::Run& r) { progress.interrupted(r); };
  hooks.tick = [&] { progress.tick(); };
  hooks.stop = [&] {
    if (!cli::StopSignals::requested()) return false;
    if (!announced) {
      announced = true;
      progress.note("stopping: no more runs are started; the running ones finish (a second signal ends them)");
    }
    return true;
  };
  campaign::RunnerSummary s;
  std::string why;
  const bool ok = campaign::run_campaign(runs, o, hooks, s, &why);
  progress.done(s);
  if (s.torn_bytes > 0)
    std::fprintf(stderr, "hexplorer-campaign: %s: cut off a torn last line (%zu bytes); its run was done again\n",
                 results_path.c_str(), s.torn_bytes);
  if (!s.changed.empty())
    std::fprintf(stderr, "hexplorer-campaign: %s: %zu results ran other settings than the manifest now gives for "
                 "their id (first: %s); they are kept and not run again (remove their lines to run them again)\n",
                 results_path.c_str(), s.changed.size(), s.changed.front().c_str());
  if (!ok) return fail(why, 1);
  return cli::StopSignals::requested() ? cli::StopSignals::exit_code() : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Hexplorer campaigns: many hexplorer-sim runs from a manifest, and how the controller fared"};
  app.require_subcommand(1);

  // ------------------------------------------------------------------ generate
  std::string kind, output, start = "bring-up";
  campaign::GridOptions grid;
  campaign::RandomOptions random;
  campaign::RunDefaults defaults;
  std::uint64_t seed = 1;
  std::vector<std::string> world{"friction", "mass_scale", "payload", "drive_spread", "sensor_noise", "gravity"};
  std::string id_prefix;
  auto* gen = app.add_subcommand("generate", "write a manifest: a grid of headings x speeds x yaw rates, a grid of "
                                             "heading changes and stops, or runs drawn at random from --seed "
                                             "(docs/campaigns.md)");
  gen->add_option("--kind", kind, "grid, schedule (every ordered pair of the grid's headings: the first, the "
                                  "second, a stop, the first again, a quarter of the run each) or random")
      ->required()->check(CLI::IsMember({"grid", "schedule", "random"}));
  gen->add_option("-o,--output", output, "the manifest to write (JSON Lines; - for standard output)")->required();
  gen->add_option("--backend", defaults.backend, "simulation backend of every run")
      ->capture_default_str()->check(CLI::IsMember(campaign::backends()));
  gen->add_option("--duration", defaults.duration, "simulated time of every run")
      ->capture_default_str()->check(cli::finite_in(campaign::ranges::kDuration.lo, campaign::ranges::kDuration.hi, "s"));
  gen->add_option("--start", start, "bring-up (homing, then standing up) or standing")
      ->capture_default_str()->check(CLI::IsMember({"bring-up", "standing"}));
  gen->add_option("--fault", defaults.faults, "T:LEG:KIND given to every run (repeatable; plant and bullet)");
  gen->add_option("--seed", seed, "grid, schedule: the seed of every run; random: the seed of the draws")
      ->capture_default_str()->check(cli::integer_in(0, std::numeric_limits<std::int64_t>::max()));
  gen->add_option("--id-prefix", id_prefix, "ids are PREFIX + a zero-padded index (default the kind and -)");
  gen->add_option("--heading-step", grid.heading_step_deg, "grid, schedule: a heading every H degrees from 0")
      ->capture_default_str()->check(cli::finite_in(1.0, 360.0, "deg"));
  gen->add_option("--speeds", grid.speeds, "grid, schedule: speeds, comma-separated")
      ->delimiter(',')->capture_default_str()->check(cli::finite_in(0.0, campaign::ranges::kSpeed.hi, "m/s"));
  gen->add_option("--yaw-rates", grid.yaw_rates, "grid, schedule: yaw rates, comma-separated")
      ->delimiter(',')->capture_default_str()
      ->check(cli::finite_in(campaign::ranges::kYawRate.lo, campaign::ranges::kYawRate.hi, "rad/s"));
  gen->add_option("--heave", grid.heave, "grid, schedule: body heave of every run")
      ->capture_default_str()->check(cli::finite_in(campaign::ranges::kHeave.lo, campaign::ranges::kHeave.hi, "m"));
  gen->add_option("--frictions", grid.frictions, "grid, schedule: world.friction values (default: not set)")
      ->delimiter(',')->check(cli::finite_in(campaign::ranges::kFriction.lo, campaign::ranges::kFriction.hi));
  gen->add_option("--mass-scales", grid.mass_scales, "grid, schedule: world.mass_scale values (default: not set)")
      ->delimiter(',')->check(cli::finite_in(campaign::ranges::kMassScale.lo, campaign::ranges::kMassScale.hi));
  gen->add_option("--runs", random.runs, "random: how many runs")
      ->capture_default_str()->check(cli::integer_in(1, 1000000));
  gen->add_option("--speed-min", random.speed_min, "random: the smallest speed")
      ->capture_default_str()->check(cli::finite_in(0.0, campaign::ranges::kSpeed.hi, "m/s"));
  gen->add_option("--speed-max", random.speed_max, "random: the largest speed")
      ->capture_default_str()->check(cli::finite_in(0.0, campaign::ranges::kSpeed.hi, "m/s"));
  gen->add_option("--yaw-rate-max", random.yaw_rate_max, "random: the largest |yaw rate|")
      ->capture_default_str()->check(cli::finite_in(0.0, campaign::ranges::kYawRate.hi, "rad/s"));
  gen->add_option("--rotation-share", random.rotation_share, "random: share of commands that also turn")
      ->capture_default_str()->check(cli::finite_in(0.0, 1.0));
  gen->add_option("--schedule-share", random.schedule_share,
                  "random: share of runs with a schedule (heading changes and stops) instead of one command")
      ->capture_default_str()->check(cli::finite_in(0.0, 1.0));
  gen->add_option("--fault-share", random.fault_share, "random: share of runs with one random fault (plant, bullet)")
      ->capture_default_str()->check(cli::finite_in(0.0, 1.0));
  gen->add_option("--fault-kinds", random.fault_kinds,
                  "random: the kinds a drawn fault may be, each equally likely (hexplorer-sim's --inject-fault "
                  "kinds), comma-separated")
      ->delimiter(',')->capture_default_str()->check(CLI::IsMember(campaign::fault_kind_names()));
  gen->add_option("--world", world,
                  "random: the world fields drawn (in hexplorer-sim's ranges, only those the backend honours: "
                  "plant drive_spread and sensor_noise, kinematic none), comma-separated, or none")
      ->delimiter(',')->capture_default_str();

  // ------------------------------------------------------------------ run, run-one, run-slice
  RunCommand rc;
  auto* run = app.add_subcommand("run", "run every run of a manifest not yet in DIR/results.jsonl, --jobs at a time");
  auto* one = app.add_subcommand("run-one", "run one run of a manifest (the same runner; for batch systems)");
  auto* slice = app.add_subcommand("run-slice", "run the manifest's runs K*M .. K*M+M-1 (0-based; for job arrays)");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  for (auto* sc : {run, one, slice}) {
    sc->add_option("MANIFEST", rc.manifest, "the manifest (JSON Lines)")->required()->check(CLI::ExistingFile);
    sc->add_option("--out", rc.out, "the campaign folder: one folder a run, results.jsonl")->required();
    sc->add_option("--time-limit", rc.time_limit, "wall-clock limit of one run; then SIGTERM, SIGKILL 2 s later")
        ->capture_default_str()->check(cli::finite_in(0.1, 7 * 86400.0, "s"));
    sc->add_flag("--telemetry", rc.telemetry, "each run also writes telemetry.csv");
    sc->add_option("--sim", rc.sim, "the hexplorer-sim to run (default: the one beside this program)")
        ->check(CLI::ExistingFile);
    sc->add_flag("-q,--quiet", rc.quiet, "no progress output");
  }
  run->add_option("--jobs", rc.jobs, "runs at a time (default: the number of cores, " + std::to_string(cores) + ")")
      ->check(cli::integer_in(1, 1024));
  slice->add_option("--jobs", rc.jobs, "runs at a time")->capture_default_str()->check(cli::integer_in(1, 1024));
  one->add_option("--id", rc.id, "the run's id")->required();
  for (auto* sc : {one, slice})
    sc->add_option("--results", rc.results, "the results file to append to (default: DIR/results.jsonl)");
  slice->get_option("--results")->required();
  slice->add_option("--index", rc.index, "K, the slice")->required()->check(cli::integer_in(0, 1000000000));
  slice->add_option("--count", rc.count, "M, runs a slice")->required()->check(cli::integer_in(1, 1000000000));

  // ------------------------------------------------------------------ slurm
  campaign_app::SlurmCommand sc;
  auto* slurm = app.add_subcommand("slurm", "submit the runs without a result as one sbatch --array job whose tasks "
                                            "run-slice their share into DIR/results-s<n>-t<K>.jsonl");
  slurm->add_option("MANIFEST", sc.manifest, "the manifest (JSON Lines)")->required()->check(CLI::ExistingFile);
  slurm->add_option("--out", sc.out, "the campaign folder, on a filesystem every node shares")->required();
  slurm->add_option("--partition", sc.partition, "sbatch --partition (default: the cluster's default partition)")
      ->check(CLI::Validator(
          [](std::string& v) {
            if (v.empty() || v.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-,") !=
                                 std::string::npos)
              return std::string("'" + v + "' is not a partition name (letters, digits, _ . - and , between names)");
            return std::string();
          },
          "NAME", "partition"));
  slurm->add_option("--max-parallel", sc.max_parallel, "tasks running at a time (the array's %K; default: no limit)")
      ->check(cli::integer_in(1, 1000000));
  slurm->add_option("--runs-per-task", sc.runs_per_task, "runs a task runs one after the other")
      ->capture_default_str()->check(cli::integer_in(1, 1000000));
  slurm->add_option("--time-limit", sc.time_limit_s, "wall-clock limit of one run (as run's); a task's Slurm time "
                                                     "limit is runs-per-task of them and 2 minutes")
      ->capture_default_str()->check(cli::finite_in(0.1, 7 * 86400.0, "s"));
  slurm->add_option("--mem", sc.mem_mb, "sbatch --mem of a task (default: the cluster's)")
      ->check(cli::integer_in(1, 100000000));
  slurm->add_option("--sbatch-option", sc.sbatch_options, "another sbatch option for the script, e.g. --account=A "
                                                         "(repeatable)")
      ->check(CLI::Validator(
          [](std::string& v) {
            if (v.rfind("--", 0) != 0 || v.size() < 3 || v.find_first_of("\n\r") != std::string::npos)
              return std::string("'" + v + "' is not one long sbatch option (--name or --name=value, one line)");
            return std::string();
          },
          "--OPTION[=VALUE]", "sbatch option"));
  slurm->add_option("--poll", sc.poll_s, "--wait: seconds between two squeue calls")
      ->capture_default_str()->check(cli::finite_in(0.2, 3600.0, "s"));
  slurm->add_option("--sim", rc.sim, "the hexplorer-sim the tasks run (default: the one beside this program)")
      ->check(CLI::ExistingFile);
  slurm->add_flag("--telemetry", sc.telemetry, "each run also writes telemetry.csv");
  slurm->add_flag("--wait", sc.wait, "wait for the job to end (squeue), list its failed tasks, write DIR/summary.md");
  slurm->add_flag("--dry-run", sc.dry_run, "print the sbatch script; write and submit nothing");
  slurm->add_flag("-q,--quiet", sc.quiet, "no progress output");

  // ------------------------------------------------------------------ compare
  std::string first_dir, second_dir;
  auto* cmp = app.add_subcommand("compare", "whether two campaign folders hold the same results, wall_s, cpu_s and "
                                            "host left out (exit 0 the same, 1 not)");
  cmp->add_option("DIR1", first_dir, "a campaign folder")->required()->check(CLI::ExistingDirectory);
  cmp->add_option("DIR2", second_dir, "another")->required()->check(CLI::ExistingDirectory);

  // ------------------------------------------------------------------ summarize
  std::string dir, summary_path = "-", plots_dir;
  int worst = 10;
  auto* sum = app.add_subcommand("summarize", "read DIR/results*.jsonl: a Markdown table of outcomes, the worst runs "
                                              "with their replay lines, PNG plots");
  sum->add_option("DIR", dir, "the campaign folder")->required()->check(CLI::ExistingDirectory);
  sum->add_option("-o,--output", summary_path, "the Markdown summary (default: standard output)");
  sum->add_option("--plots", plots_dir, "folder for the PNG plots");
  sum->add_option("--worst", worst, "rows of each worst-runs list")->capture_default_str()->check(cli::integer_in(0, 10000));
  double max_slip_mm = 2.0;
  sum->add_option("--max-slip", max_slip_mm, "the clean rule's bound on the report's mean slip per step")
      ->capture_default_str()->check(cli::finite_in(0.0, 1000.0, "mm"));
  std::string margin_over = "grounded";
  sum->add_option("--margin-over", margin_over,
                  "the feet the clean rule's S_M and feet-down count: grounded (those the ground carries, where the "
                  "report has them; else the switches') or switches (the closed contact switches)")
      ->capture_default_str()->check(CLI::IsMember({"grounded", "switches"}));

  double require_clean = 0.0;
  sum->add_option("--require-clean", require_clean,
                  "exit 3, listing the runs that are not clean, when fewer than this share of the runs are clean "
                  "(1: every run; a folder without results never meets it)")
      ->check(cli::finite_in(0.0, 1.0));

  CLI11_PARSE(app, argc, argv);
  std::string why;

  if (gen->parsed()) {
    defaults.start = start == "standing" ? campaign::Start::kStanding : campaign::Start::kBringUp;
    std::vector<campaign::Run> runs;
    bool ok = false;
    if (kind == "grid" || kind == "schedule") {
      grid.run = defaults;
      grid.run.id_prefix = id_prefix.empty() ? kind + "-" : id_prefix;
      grid.seed = seed;
      ok = kind == "grid" ? campaign::generate_grid(grid, runs, &why) : campaign::generate_schedule_grid(grid, runs, &why);
    } else {
      random.run = defaults;
      random.run.id_prefix = id_prefix.empty() ? "random-" : id_prefix;
      random.seed = seed;
      random.world = world.size() == 1 && world[0] == "none" ? std::vector<std::string>{} : world;
      ok = campaign::generate_random(random, runs, &why);
    }
    if (!ok) return fail(why, 2);
    if (!write_output(output, "--output", campaign::manifest_text(runs), &why)) return fail(why, 1);
    if (output != "-") std::fprintf(stderr, "%s: %zu runs\n", output.c_str(), runs.size());
    return 0;
  }

  if (run->parsed() || one->parsed() || slice->parsed()) {
    if (run->parsed() && run->get_option("--jobs")->count() == 0) rc.jobs = static_cast<int>(cores);
    std::vector<campaign::Run> runs;
    if (!campaign::load_manifest(rc.manifest, runs, &why)) return fail(why, 2);
    const std::string results = rc.results.empty() ? (fs::path(rc.out) / "results.jsonl").string() : rc.results;
    if (one->parsed()) {
      std::vector<campaign::Run> picked;
      for (const campaign::Run& r : runs)
        if (r.id == rc.id) picked.push_back(r);
      if (picked.empty()) return fail(rc.manifest + ": no run has the id '" + rc.id + "'", 2);
      return run_runs(picked, rc, results);
    }
    if (slice->parsed()) {
      const std::int64_t first = rc.index * rc.count, n = static_cast<std::int64_t>(runs.size());
      if (first >= n) {
        if (!rc.quiet)
          std::fprintf(stderr, "hexplorer-campaign: slice %lld of %lld runs starts past the manifest's %lld runs: "
                       "nothing to run\n", static_cast<long long>(rc.index), static_cast<long long>(rc.count),
                       static_cast<long long>(n));
        return 0;
      }
      const std::int64_t last = std::min(n, first + rc.count);
      return run_runs(std::vector<campaign::Run>(runs.begin() + first, runs.begin() + last), rc, results);
    }
    return run_runs(runs, rc, results);
  }

  if (slurm->parsed()) {
    sc.out = absolute_dir(sc.out);
    sc.sim = rc.sim.empty() ? find_sim() : fs::absolute(rc.sim).lexically_normal().string();
    if (sc.sim.empty())
      return fail("cannot find hexplorer-sim beside this program (bin/ of the install, or the build tree's "
                  "apps/hexplorer-sim/): give --sim PATH", 2);
    std::error_code ec;
    sc.campaign = fs::read_symlink("/proc/self/exe", ec).string();
    if (ec) return fail("cannot tell where this program is (/proc/self/exe): " + ec.message(), 1);
    return campaign_app::slurm_command(sc);
  }

  if (cmp->parsed()) {
    campaign::CampaignResults a, b;
    if (!campaign::load_campaign_results(first_dir, a, &why) || !campaign::load_campaign_results(second_dir, b, &why))
      return fail(why, 2);
    const campaign::Comparison c = campaign::compare_results(a.results, b.results);
    std::map<std::string, const campaign::Result*> in_a, in_b;
    for (const campaign::Result& r : a.results) in_a.emplace(r.id, &r);
    for (const campaign::Result& r : b.results) in_b.emplace(r.id, &r);
    std::size_t shown = 0;
    for (const std::string& id : c.different)
      if (shown++ < 10) std::printf("differ: %s: %s\n", id.c_str(), campaign::result_difference(*in_a[id], *in_b[id]).c_str());
    for (const std::string& id : c.only_first)
      if (shown++ < 20) std::printf("only in %s: %s\n", first_dir.c_str(), id.c_str());
    for (const std::string& id : c.only_second)
      if (shown++ < 30) std::printf("only in %s: %s\n", second_dir.c_str(), id.c_str());
    std::printf("%d the same, %zu differ, %zu only in %s, %zu only in %s (wall_s, cpu_s, host not compared)\n", c.same,
                c.different.size(), c.only_first.size(), first_dir.c_str(), c.only_second.size(), second_dir.c_str());
    return c.identical() ? 0 : 1;
  }

  // summarize
  campaign::CampaignResults results;
  if (!campaign::load_campaign_results(dir, results, &why)) return fail(why, 2);
  campaign::SummaryOptions so;
  so.campaign_dir = absolute_dir(dir);
  so.worst = worst;
  so.rule.max_mean_slip_m = max_slip_mm * 1e-3;
  so.rule.over_switches = margin_over == "switches";
  if (!plots_dir.empty()) {
    std::vector<campaign::PlotLink> plots;
    if (!campaign::write_summary_plots(results.results, plots_dir, plots, &why, so.rule)) return fail(why, 1);
    // Links relative to where the summary is read from.
    const fs::path base = summary_path == "-" ? fs::current_path() : fs::absolute(summary_path).parent_path();
    for (campaign::PlotLink& p : plots) p.path = fs::relative(fs::absolute(p.path), base).string();
    so.plots = plots;
  }
  if (!write_output(summary_path, "--output", campaign::summary_markdown(results, so), &why)) return fail(why, 1);
  if (sum->get_option("--require-clean")->count() == 0) return 0;
  const campaign::CleanCount clean = campaign::count_clean(results.results, so.rule);
  const bool met = clean.meets(require_clean);
  std::fprintf(stderr, "hexplorer-campaign: %s: %d of %d runs clean (%.1f %%), %d asked (--require-clean %s)%s\n",
               dir.c_str(), clean.clean, clean.runs, clean.runs > 0 ? 100.0 * clean.clean / clean.runs : 0.0,
               clean.required(require_clean), campaign::format_number(require_clean).c_str(),
               met ? "" : ": not met; the runs that are not clean:");
  if (met) return 0;
  for (const auto& [id, detail] : clean.not_clean) std::fprintf(stderr, "  %s: %s\n", id.c_str(), detail.c_str());
  return 3;
}
