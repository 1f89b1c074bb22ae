#pragma once
/// \file slurm.hpp
/// A campaign on a Slurm cluster: one `sbatch --array` job whose tasks each run their slice
/// of the runs still without a result, with the local runner's code (`run-slice`), into
/// per-task results files of the shared campaign folder that `summarize` merges
/// (docs/campaigns.md, "On a Slurm cluster"; not real-time; compiled: target
/// hexplorer::campaign, src/campaign/slurm.cpp; POSIX: runs sbatch, squeue, scontrol).
///
/// A submission is the folder <out>/slurm/<n>/ (n = 1, 2, … one a submission):
///   runs.jsonl        the manifest lines of the runs it was given (those without a result)
///   job.sh            the sbatch script
///   submission.json   {"job": id, "tasks": T, "runs_per_task": M, "runs": R}
///   task-K.log        task K's output (Slurm's --output)
///   task-K.exit       task K's exit status, written by the script once run-slice ended
/// and task K appends its results to <out>/results-s<n>-t<K>.jsonl.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hexplorer/campaign/manifest.hpp"

namespace hexplorer::campaign {

struct SlurmOptions {
  std::string campaign;  ///< hexplorer-campaign, absolute: the same path on every node
  std::string sim;       ///< hexplorer-sim, absolute: the same path on every node
  std::string out_dir;   ///< the campaign folder, absolute, on a filesystem the nodes share
  std::string partition;       ///< sbatch --partition; "" for the cluster's default
  int max_parallel = 0;        ///< tasks at a time (the array's %K); 0: as many as fit
  int runs_per_task = 10;      ///< M: runs a task runs one after the other
  double time_limit_s = 3600.0;  ///< a run's wall-clock limit (as `run --time-limit`) [s]
  int mem_mb = 0;                ///< sbatch --mem of a task [MB]; 0: the cluster's default
  bool telemetry = false;        ///< runs write telemetry.csv
  std::vector<std::string> sbatch_options;  ///< more sbatch options, as given (--account=…)
};

/// One submission's numbers.
struct SlurmSubmission {
  int number = 1;  ///< n: the folder <out>/slurm/<n>/
  int tasks = 0;   ///< T: array indices 0 … T−1
  int runs = 0;    ///< R: runs given to it
  int runs_per_task = 1;
  std::string job;  ///< Slurm's job id ("" before sbatch answered)
};

/// <out>/slurm/<n>.
std::string submission_dir(const std::string& out_dir, int number);
/// results-s<n>-t<K>.jsonl, the results file of task K of submission n (in <out>).
std::string task_results_name(int number, int task);
/// The next submission's number: one more than the largest <out>/slurm/<n>/ (1 when none).
int next_submission_number(const std::string& out_dir);

/// sbatch --time of a task: M run time limits and 2 minutes for the task itself, in whole
/// minutes ("D-HH:MM:SS").
std::string task_time_limit(const SlurmOptions& o);

/// The sbatch script of submission `s` (docs/campaigns.md shows one).
std::string slurm_script(const SlurmOptions& o, const SlurmSubmission& s);

/// Writes submission `s`'s folder: runs.jsonl (`runs`, the ones it runs, in order), job.sh and
/// submission.json; false with the reason.
bool write_submission(const SlurmOptions& o, const SlurmSubmission& s, const std::vector<Run>& runs,
                      std::string* why);
/// Reads submission n's submission.json and runs.jsonl; false with the reason.
bool read_submission(const std::string& out_dir, int number, SlurmSubmission& s, std::vector<Run>& runs,
                     std::string* why);
/// Records Slurm's job id in submission.json.
bool record_job_id(const std::string& out_dir, SlurmSubmission& s, const std::string& job, std::string* why);

/// How a task of a submission ended, as its folder and the results show it.
struct TaskState {
  int task = 0;
  std::optional<int> exit;  ///< task-K.exit; none when the script never recorded one
  int runs = 0;             ///< runs of its slice
  int missing = 0;          ///< of them without a result
  std::string log;          ///< task-K.log, absolute
  bool failed() const { return !exit || *exit != 0 || missing > 0; }
};
/// Every task of submission `s` (its runs `runs`) against the ids that have a result.
std::vector<TaskState> task_states(const std::string& out_dir, const SlurmSubmission& s, const std::vector<Run>& runs,
                                   const std::set<std::string>& done_ids);
/// One line a failed task: "task 3 (Slurm job 12_3): no exit recorded (...); 4 of its 10 runs
/// have no result; log <path>".
std::string failed_task_line(const SlurmSubmission& s, const TaskState& t);

/// A program's exit status (−1 when it could not be started) and what it printed.
struct ProgramOutput {
  int status = -1;
  std::string out, err;
};
/// Runs `argv` (argv[0] looked up on PATH), standard input /dev/null, and collects its output.
ProgramOutput run_program(const std::vector<std::string>& argv);

/// The job id in `sbatch --parsable`'s answer ("12" or "12;cluster"); "" when it has none.
std::string parse_sbatch_job_id(const std::string& out);
/// Whether Slurm still lists `job` (any of its tasks pending or running): `squeue -h -j`.
/// nullopt with the reason when squeue fails otherwise than for an id it has forgotten.
std::optional<bool> slurm_job_active(const std::string& job, std::string* why);
/// The cluster's MaxArraySize (`scontrol show config`); nullopt when it cannot be read.
std::optional<int> slurm_max_array_size();

}  // namespace hexplorer::campaign
