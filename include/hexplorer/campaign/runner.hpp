#pragma once
/// \file runner.hpp
/// The local runner: one hexplorer-sim process per run, at most `jobs` at a time, each in its
/// run's folder, killed at its time limit; each result appended to the results file as its
/// run ends (not real-time; compiled: target hexplorer::campaign, src/campaign/runner.cpp;
/// Linux: fork/exec, wait4, PR_SET_PDEATHSIG).
///
/// A run's process:
///  - runs in <out>/<id>/ with the arguments of sim_arguments(), standard input /dev/null,
///    standard output and error in stdout.txt and stderr.txt there, no other descriptor;
///  - leads its own process group, so a terminal's Ctrl-C reaches the campaign only (it
///    decides what the runs do), and a time limit ends the run's whole group;
///  - dies with the campaign (PR_SET_PDEATHSIG, SIGKILL): a campaign that ends at once (a
///    second Ctrl-C, cli::StopSignals) leaves no run behind;
///  - at its time limit gets SIGTERM, then SIGKILL after `kill_grace_s`; its result says
///    "timeout" however it then ended;
///  - when it ends by SIGINT or SIGTERM (or exits 130 or 143) after the campaign was asked to
///    stop (`stop`), the signal came to both from outside (a batch system ends a job by
///    signalling all its processes): no result is written, `interrupted` counts it, and a
///    resumed campaign runs it again.
/// The results file is opened for appending and each result is one write() of one line, so
/// a campaign that ends at any moment leaves whole lines (a torn last line, from a crash or
/// a full disk, is cut off when the next campaign opens the file: the run is done again).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "hexplorer/campaign/manifest.hpp"
#include "hexplorer/campaign/results.hpp"

namespace hexplorer::campaign {

struct RunnerOptions {
  std::string sim;           ///< the hexplorer-sim binary (any executable taking its arguments)
  std::string out_dir;       ///< the campaign folder; made when missing
  std::string results_path;  ///< the results file appended to
  int jobs = 1;              ///< processes at a time
  double time_limit_s = 3600.0;  ///< wall-clock limit of one run [s]; ≤ 0: none
  double kill_grace_s = 2.0;     ///< from SIGTERM to SIGKILL at the time limit [s]
  bool telemetry = false;        ///< runs write telemetry.csv
};

/// What the caller hears while the runs go.  `tick` and `stop` are called at least every
/// 20 ms; once `stop` returns true no run is launched, the running ones finish.
struct RunnerHooks {
  std::function<void(int to_run, int skipped)> planned;  ///< once the results file is read
  std::function<void(const Run&)> started;
  std::function<void(const Result&)> finished;
  std::function<void(const Run&)> interrupted;  ///< a run stopped with the campaign: no result
  std::function<void()> tick;  ///< e.g. to redraw a progress bar
  std::function<bool()> stop;
};

struct RunnerSummary {
  int skipped = 0;   ///< runs already in the results file
  int launched = 0;
  int finished = 0;  ///< results written
  int interrupted = 0;  ///< runs stopped by the campaign's stop signal: no result, run again on resume
  bool stopped = false;       ///< `stop` held back runs
  std::size_t torn_bytes = 0; ///< a torn last line cut off the results file
  /// Skipped ids whose result ran another run than the manifest's line now says (the
  /// manifest was edited): kept as they are, not run again.
  std::vector<std::string> changed;
};

/// Runs `runs` (skipping the ids the results file holds: a rerun resumes), in order; false with the reason
/// when the runner itself fails (the folder or the results file cannot be written, the sim
/// cannot be started at all).  A run that fails, hangs or crashes is a result, not a failure.
bool run_campaign(const std::vector<Run>& runs, const RunnerOptions& options, const RunnerHooks& hooks,
                  RunnerSummary& summary, std::string* why);

}  // namespace hexplorer::campaign
