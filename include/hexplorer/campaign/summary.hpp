#pragma once
/// \file summary.hpp
/// How the controller fared over a campaign: each result's outcome, the statistics of groups
/// of runs, the worst runs with the line that replays each, as Markdown (not real-time;
/// compiled: target hexplorer::campaign, src/campaign/summary.cpp).
///
/// A run is clean when its process exited 0, its report says it neither fell nor halted, its
/// smallest stability margin S_M was above 0, and — where the report carries the keys and
/// the robot walks on a ground (every backend but plant, whose body is on a stand) — at
/// least 3 feet were down at every control tick and the feet slipped at most 2 mm a step on
/// average (`mean_support_slip_m`).  A tripod is the fewest feet a statically stable gait
/// stands on (thesis §3.1.4); a foot that slides further is no longer where the foothold
/// selection put it.  S_M and the feet down are the robot's: over the feet the ground
/// carries (`min_ground_stability_margin`, `min_grounded_legs`), where the report has them;
/// the shipped foot's switch closes only at 7.5 N, so the switches' figures
/// (`min_stability_margin`, `min_support_legs`, CleanRule::over_switches) also drop a foot
/// that carries the robot lightly.  What these bounds make of real runs: docs/campaigns.md.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hexplorer/campaign/results.hpp"

namespace hexplorer::campaign {

/// From best to worst: the order the worst-runs list sorts by.
enum class Outcome { kClean, kMarginal, kHalted, kFell, kTimeout, kCrash, kError };
const char* outcome_name(Outcome o);

/// The clean rule's bounds.
struct CleanRule {
  int min_support_legs = 3;
  /// S_M and the feet down over the closed switches instead of the grounded feet.
  bool over_switches = false;
  double max_mean_slip_m = 0.002;  ///< [m] a step, against the report's mean_support_slip_m
};

/// The least S_M the rule judges a run by: over the grounded feet where the report has it
/// (and the rule does not ask for the switches'), else over the closed switches.
const std::optional<double>& rule_margin(const ReportFacts& f, const CleanRule& rule);

/// The outcome of `r`; `detail` says why it is not clean (the halt reason, the criterion a
/// marginal run missed, the exit) or is "" for a clean run.
Outcome classify(const Result& r, std::string* detail = nullptr, const CleanRule& rule = {});

/// The clean runs of a campaign against a share it must reach (`summarize --require-clean`,
/// the `slow` campaign tests): one rule for the tests and for whoever reads a summary.
struct CleanCount {
  int runs = 0, clean = 0;
  std::vector<std::pair<std::string, std::string>> not_clean;  ///< (id, why not clean), in the results' order
  /// The clean runs `fraction` ∈ [0, 1] of the runs asks for: ⌈fraction · runs⌉.
  int required(double fraction) const;
  /// At least required(fraction) runs clean, and at least one run: a campaign that ran
  /// nothing shows nothing.
  bool meets(double fraction) const;
};
CleanCount count_clean(const std::vector<Result>& results, const CleanRule& rule = {});

/// The command in force longest over the run (the first such row on a tie): what a run is
/// plotted and grouped by.
CommandRow dominant_command(const Run& run);
/// α = atan2(v_z, v_x) in [0, 360) degrees (thesis eq. 3.2), and the speed √(v_x² + v_z²).
double heading_deg(const CommandRow& c);
double speed(const CommandRow& c);

/// The results of a campaign folder: every results*.jsonl in it (by name), merged, one
/// result an id (the first read is kept).
struct CampaignResults {
  std::vector<Result> results;
  std::vector<std::string> sources;  ///< the files read
  int duplicates = 0;                ///< results left out because their id came before
  int torn = 0;                      ///< torn last lines left out
};
bool load_campaign_results(const std::string& dir, CampaignResults& out, std::string* why);

/// Counts and statistics of a group of runs.
struct GroupStats {
  std::string name;
  int runs = 0, clean = 0, marginal = 0, halted = 0, fell = 0, timeout = 0, crash = 0, error = 0;
  std::optional<double> min_stability_margin;  ///< smallest of the rule's S_M over the runs with a report
  std::optional<double> min_switch_margin;     ///< smallest S_M over the closed switches
  std::optional<double> mean_slip_m;           ///< mean over runs of mean_support_slip_m
  std::optional<double> mean_distance_m;
  double wall_s = 0.0, cpu_s = 0.0;            ///< totals
  double wall_max_s = 0.0;
};
GroupStats group_stats(const std::string& name, const std::vector<const Result*>& runs, const CleanRule& rule = {});

/// A figure the summary links to: its title and its path relative to the summary file.
struct PlotLink {
  std::string title, path;
};

struct SummaryOptions {
  std::string campaign_dir;  ///< absolute: the replay lines enter <campaign_dir>/<id>
  int worst = 10;            ///< rows of each worst-runs list
  std::vector<PlotLink> plots;
  CleanRule rule;
};

/// The Markdown summary: the clean rule, the outcome table (all runs, then by backend and by
/// command kind where there is more than one), halts by reason, cost, the worst runs and
/// their replay lines, the plots.
std::string summary_markdown(const CampaignResults& results, const SummaryOptions& options);

/// The shell line that replays `r` in its folder: (cd '<campaign_dir>/<dir>' && <command>).
std::string replay_line(const Result& r, const std::string& campaign_dir);

}  // namespace hexplorer::campaign
