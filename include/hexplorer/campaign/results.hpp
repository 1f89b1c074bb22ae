#pragma once
/// \file results.hpp
/// A campaign's results: JSON Lines, one finished run an object (SPEC §7, the exact schema in
/// docs/campaigns.md), appended as runs finish; reading them back, torn last line included
/// (not real-time; compiled: target hexplorer::campaign, src/campaign/results.cpp).
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "hexplorer/campaign/manifest.hpp"

namespace hexplorer::campaign {

/// How a run's process ended.
struct Exit {
  enum class Kind { kCode, kTimeout, kSignal };
  Kind kind = Kind::kCode;
  int value = 0;  ///< the exit code (kCode) or the signal (kSignal)
  /// "0", "timeout", "signal 11".
  std::string text() const;
  bool operator==(const Exit&) const = default;
};

/// What the summary reads from a run's report (report keys of SPEC §7 and the sim's extras;
/// a key the report does not carry stays empty).
struct ReportFacts {
  bool present = false;      ///< the run left a report
  bool fell = false, halted = false, interrupted = false;
  std::string halt_reason;
  std::optional<double> halt_time;           ///< [s]
  std::optional<double> min_stability_margin, mean_stability_margin;
  std::optional<double> distance_m, rotation_rad, cycles;
  std::optional<double> mean_support_slip_m, max_support_slip_m;
  std::optional<int> min_support_legs;
  /// The same over the feet the ground carries, whatever their switches read (Bullet's
  /// truth; the other backends' reports copy the switches').
  std::optional<double> min_ground_stability_margin;
  std::optional<int> min_grounded_legs;
  /// When the brain was first told of a leg fault [s] (`first_fault_time`; none: no fault),
  /// and how many faults the run injected (the length of `injected_faults`; none: no key).
  std::optional<double> first_fault_time;
  std::optional<int> injected_faults;
};

/// Reads the facts from a report's JSON text; `present` false when it is not a JSON object.
ReportFacts report_facts(const std::string& report_json);

/// One finished run.
struct Result {
  std::string id;
  Exit exit;
  double wall_s = 0.0;  ///< from start to exit [s]
  double cpu_s = 0.0;   ///< user + system time of the process and its children (wait4) [s]
  std::string report_json = "null";  ///< the report object, or null when it left none
  std::string report_error;          ///< why a report file that exists was not taken ("" if none)
  ReportFacts report;
  std::string command;  ///< the shell line it ran, in `dir`
  std::string dir;      ///< its folder, relative to the campaign folder
  /// Its files that exist, as (name, path relative to the campaign folder): "command",
  /// "commands", "report", "telemetry", "stdout", "stderr".
  std::vector<std::pair<std::string, std::string>> files;
  std::string host;  ///< where it ran
  Run run;           ///< its manifest run
};

/// The result as one line of JSON (no newline).
std::string result_to_json(const Result& r);
/// Parses one results line; false with "field 'f': reason".
bool parse_result(const std::string& line, Result& out, std::string* why);

/// Parses a results file.  A last line without its newline that does not parse is a write
/// the process did not finish (a crash, a full disk): it is left out and its length put in
/// `torn_bytes` (0 when there is none).  Any other bad line: false with "name:line: reason".
bool parse_results(const std::string& text, const std::string& name, std::vector<Result>& out,
                   std::size_t* torn_bytes, std::string* why);
/// Reads `path` (a missing file has no results).
bool load_results(const std::string& path, std::vector<Result>& out, std::size_t* torn_bytes, std::string* why);

/// The ids of `results`.
std::set<std::string> result_ids(const std::vector<Result>& results);

}  // namespace hexplorer::campaign
