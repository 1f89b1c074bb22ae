#pragma once
/// \file compare.hpp
/// Whether two campaigns of one manifest came out the same, wherever they ran (the local
/// runner, Slurm tasks on other hosts): not real-time; compiled: target hexplorer::campaign,
/// src/campaign/compare.cpp.
///
/// Two campaigns are the same when their merged results (every results*.jsonl of each
/// folder, summary.hpp's load_campaign_results) hold the same ids and each id's result is
/// the same JSON once the fields that measure the machine are left out: `wall_s`, `cpu_s`
/// and `host`.  The order of the lines and of the files is not compared (runs finish in any
/// order, tasks write their own files); everything a run determines is — its exit, its
/// report number for number, its files, its command line (the simulation named
/// absolutely: both campaigns ran the same hexplorer-sim) and its manifest run.
#include <string>
#include <vector>

#include "hexplorer/campaign/results.hpp"

namespace hexplorer::campaign {

/// `r` as JSON without wall_s, cpu_s and host (keys sorted).
std::string comparable_result(const Result& r);

struct Comparison {
  int same = 0;                           ///< ids whose results are the same
  std::vector<std::string> only_first;    ///< ids only the first campaign has
  std::vector<std::string> only_second;
  std::vector<std::string> different;     ///< ids whose results differ
  bool identical() const { return only_first.empty() && only_second.empty() && different.empty(); }
};
Comparison compare_results(const std::vector<Result>& first, const std::vector<Result>& second);

/// What differs between the comparable forms of `a` and `b`: the first differing fields as
/// "report.distance_m: 0.1 vs 0.2" ("" when none differs).
std::string result_difference(const Result& a, const Result& b);

}  // namespace hexplorer::campaign
