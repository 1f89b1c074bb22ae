#include "slurm_command.hpp"

#include <time.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hexplorer/campaign/manifest.hpp"
#include "hexplorer/campaign/results.hpp"
#include "hexplorer/campaign/slurm.hpp"
#include "hexplorer/campaign/summary.hpp"
#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/cli/stop_signals.hpp"

namespace campaign_app {

namespace {

namespace fs = std::filesystem;
using namespace hexplorer;

int fail(const std::string& why, int code) {
  std::fprintf(stderr, "hexplorer-campaign: %s\n", why.c_str());
  return code;
}

void note(const SlurmCommand& c, const std::string& text) {
  if (!c.quiet) std::fprintf(stderr, "hexplorer-campaign: %s\n", text.c_str());
}

/// The ids with a result in the campaign folder (none when it has no results file yet).
bool done_ids(const std::string& out, std::set<std::string>& ids, campaign::CampaignResults* all, std::string* why) {
  ids.clear();
  std::error_code ec;
  bool any = false;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("results", 0) == 0 && n.size() > 6 && n.substr(n.size() - 6) == ".jsonl") any = true;
  }
  if (!any) return true;
  campaign::CampaignResults r;
  if (!campaign::load_campaign_results(out, r, why)) return false;
  for (const campaign::Result& x : r.results) ids.insert(x.id);
  if (all) *all = std::move(r);
  return true;
}

/// Lists the failed tasks of submission `s`; how many failed.
int list_failed(const SlurmCommand& c, const campaign::SlurmSubmission& s, const std::vector<campaign::Run>& runs,
                const std::set<std::string>& ids, const char* intro) {
  int failed = 0;
  for (const campaign::TaskState& t : campaign::task_states(c.out, s, runs, ids)) {
    if (!t.failed()) continue;
    if (failed++ == 0) std::fprintf(stderr, "hexplorer-campaign: %s\n", intro);
    std::fprintf(stderr, "  %s\n", campaign::failed_task_line(s, t).c_str());
  }
  return failed;
}

void sleep_s(double s) {
  timespec ts{static_cast<time_t>(s), static_cast<long>((s - static_cast<double>(static_cast<time_t>(s))) * 1e9)};
  ::nanosleep(&ts, nullptr);  // a signal ends it early: the loop then sees the stop
}

/// Waits until Slurm lists the job no more; 0, 1 (squeue keeps failing) or 128 + signal.
int wait_for(const SlurmCommand& c, const std::string& job, int runs) {
  cli::StopSignals::install();
  int squeue_failures = 0, last_count = -1;
  auto last_note = std::chrono::steady_clock::now();
  for (;;) {
    if (cli::StopSignals::requested()) {
      note(c, "stopped waiting; job " + job + " goes on (squeue -j " + job + "; hexplorer-campaign summarize " + c.out +
                  " once it ended)");
      return cli::StopSignals::exit_code();
    }
    std::string why;
    const std::optional<bool> active = campaign::slurm_job_active(job, &why);
    if (!active) {
      if (++squeue_failures >= 5) return fail(why, 1);
    } else {
      squeue_failures = 0;
      if (!*active) return 0;
    }
    const auto now = std::chrono::steady_clock::now();
    if (!c.quiet && now - last_note >= std::chrono::seconds(30)) {
      last_note = now;
      std::set<std::string> ids;
      if (done_ids(c.out, ids, nullptr, &why) && static_cast<int>(ids.size()) != last_count) {
        last_count = static_cast<int>(ids.size());
        note(c, "job " + job + ": " + std::to_string(ids.size()) + " runs of the campaign have results (" +
                    std::to_string(runs) + " submitted)");
      }
    }
    sleep_s(c.poll_s);
  }
}

}  // namespace

int slurm_command(const SlurmCommand& c) {
  std::string why;
  std::vector<campaign::Run> runs;
  if (!campaign::load_manifest(c.manifest, runs, &why)) return fail(why, 2);
  std::error_code ec;
  if (!c.dry_run) {
    fs::create_directories(c.out, ec);
    if (ec) return fail(c.out + ": cannot make the campaign folder: " + ec.message(), 1);
  }
  std::set<std::string> ids;
  campaign::CampaignResults existing;
  if (!done_ids(c.out, ids, &existing, &why)) return fail(why, 1);

  // An earlier submission of this folder: still running (its runs would run twice), or
  // ended with tasks that failed (their runs are the ones submitted again).
  const int number = campaign::next_submission_number(c.out);
  // --dry-run shows the same, but goes on where squeue cannot tell (no cluster here).
  if (number > 1) {
    campaign::SlurmSubmission prev;
    std::vector<campaign::Run> prev_runs;
    if (!campaign::read_submission(c.out, number - 1, prev, prev_runs, &why)) return fail(why, 1);
    if (!prev.job.empty()) {
      const std::optional<bool> active = campaign::slurm_job_active(prev.job, &why);
      if (!active && !c.dry_run) return fail(why, 1);
      const std::string still = "job " + prev.job + " (" + campaign::submission_dir(c.out, number - 1) +
                                ") is still queued or running";
      if (active && *active && !c.dry_run)
        return fail(still + ": submitting now would run its runs twice; wait for it (squeue -j " + prev.job +
                        ") or cancel it (scancel " + prev.job + ") first", 1);
      if (active && *active) note(c, still);
      else if (active) list_failed(c, prev, prev_runs, ids, ("the last submission's failed tasks (job " + prev.job + "):").c_str());
      else note(c, "cannot tell whether job " + prev.job + " still runs: " + why);
    }
  }

  std::vector<campaign::Run> pending;
  std::vector<std::string> changed;
  std::map<std::string, const campaign::Result*> by_id;
  for (const campaign::Result& r : existing.results) by_id.emplace(r.id, &r);
  for (const campaign::Run& r : runs) {
    const auto it = by_id.find(r.id);
    if (it == by_id.end()) pending.push_back(r);
    else if (!(it->second->run == r)) changed.push_back(r.id);
  }
  if (!changed.empty())
    note(c, std::to_string(changed.size()) + " results ran other settings than the manifest now gives for their id "
                "(first: " + changed.front() + "); they are kept and not run again (remove their lines to run them again)");
  if (pending.empty()) {
    note(c, "every run of " + c.manifest + " has a result in " + c.out + ": nothing to submit");
    return 0;
  }

  campaign::SlurmOptions o;
  o.campaign = c.campaign;
  o.sim = c.sim;
  o.out_dir = c.out;
  o.partition = c.partition;
  o.max_parallel = c.max_parallel;
  o.runs_per_task = c.runs_per_task;
  o.time_limit_s = c.time_limit_s;
  o.mem_mb = c.mem_mb;
  o.telemetry = c.telemetry;
  o.sbatch_options = c.sbatch_options;
  campaign::SlurmSubmission s;
  s.number = number;
  s.runs = static_cast<int>(pending.size());
  s.runs_per_task = c.runs_per_task;
  s.tasks = (s.runs + c.runs_per_task - 1) / c.runs_per_task;
  if (!c.dry_run) {
    // Array indices run 0 … MaxArraySize − 1 (Slurm's default 1001).
    if (const std::optional<int> max = campaign::slurm_max_array_size(); max && s.tasks > *max)
      return fail("--runs-per-task " + std::to_string(c.runs_per_task) + " gives " + std::to_string(s.tasks) +
                      " tasks for " + std::to_string(s.runs) + " runs, more than the cluster's MaxArraySize (" +
                      std::to_string(*max) + ") allows: use --runs-per-task " +
                      std::to_string((s.runs + *max - 1) / *max) + " or more",
                  2);
  }
  if (c.dry_run) {
    std::fputs(campaign::slurm_script(o, s).c_str(), stdout);
    note(c, "dry run: " + std::to_string(s.runs) + " runs without a result would be submitted as " +
                campaign::submission_dir(c.out, number) + "/job.sh (" + std::to_string(s.tasks) +
                " tasks); nothing was written or submitted");
    return 0;
  }
  if (!campaign::write_submission(o, s, pending, &why)) return fail(why, 1);
  const std::string dir = campaign::submission_dir(c.out, number);
  const campaign::ProgramOutput sb = campaign::run_program({"sbatch", "--parsable", dir + "/job.sh"});
  const std::string job = campaign::parse_sbatch_job_id(sb.out);
  if (sb.status != 0 || job.empty()) {
    fs::remove_all(dir, ec);  // nothing was submitted: the next submission takes the number
    return fail("sbatch failed (exit " + std::to_string(sb.status) + "): " + sb.err + sb.out, 1);
  }
  if (!campaign::record_job_id(c.out, s, job, &why)) return fail(why, 1);
  std::printf("%s\n", job.c_str());  // for scripts: job=$(hexplorer-campaign slurm ...)
  std::fflush(stdout);
  note(c, "submitted job " + job + ": " + std::to_string(s.runs) + " runs in " + std::to_string(s.tasks) +
              " tasks of up to " + std::to_string(s.runs_per_task) +
              (c.max_parallel > 0 ? ", at most " + std::to_string(c.max_parallel) + " at a time" : std::string()) +
              "; logs " + dir + "/task-K.log, results " + c.out + "/" + campaign::task_results_name(number, 0) + " …");
  if (!c.wait) return 0;

  if (const int w = wait_for(c, job, s.runs); w != 0) return w;
  campaign::CampaignResults all;
  if (!done_ids(c.out, ids, &all, &why)) return fail(why, 1);
  const int failed = list_failed(c, s, pending, ids, ("job " + job + " ended with failed tasks:").c_str());
  int have = 0;
  for (const campaign::Run& r : runs) have += ids.count(r.id) > 0 ? 1 : 0;
  if (have > 0) {
    campaign::SummaryOptions so;
    so.campaign_dir = c.out;
    cli::OutputFile f;
    const std::string summary = c.out + "/summary.md";
    if (!(f.open(summary, "--out", &why) && f.write(campaign::summary_markdown(all, so), &why) && f.commit(&why)))
      return fail(why, 1);
    note(c, "job " + job + " ended: " + std::to_string(have) + " of the manifest's " + std::to_string(runs.size()) +
                " runs have results; summary " + summary);
  }
  if (failed > 0)
    return fail(std::to_string(failed) + " tasks failed; the same command again submits the runs without a result", 1);
  return 0;
}

}  // namespace campaign_app
