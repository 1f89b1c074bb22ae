#pragma once
// hexplorer-campaign slurm: the runs of a manifest without a result as one sbatch --array
// job, optionally waited for and summarized (docs/campaigns.md, "On a Slurm cluster").
#include <string>
#include <vector>

namespace campaign_app {

struct SlurmCommand {
  std::string manifest;
  std::string out;        ///< the campaign folder, absolute
  std::string campaign;   ///< this program, absolute
  std::string sim;        ///< hexplorer-sim, absolute
  std::string partition;
  int max_parallel = 0;
  int runs_per_task = 10;
  int mem_mb = 0;
  double time_limit_s = 3600.0;
  double poll_s = 10.0;
  bool telemetry = false, wait = false, dry_run = false, quiet = false;
  std::vector<std::string> sbatch_options;
};

/// Exit status: 0 submitted (with --wait: every run has a result); 1 sbatch or squeue
/// failed, a file could not be written, an earlier job of the folder still runs, or (with
/// --wait) tasks failed (listed); 2 a bad manifest or options the cluster cannot take;
/// 128 + signal when a signal stopped the wait (the job goes on).
int slurm_command(const SlurmCommand& c);

}  // namespace campaign_app
