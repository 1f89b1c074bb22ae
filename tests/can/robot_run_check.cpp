// robot_run_check: judges a hexplorer-robot run from its report and its candump recording.
//
//   robot_run_check --report robot.json --log robot.log [--min-walk S] [--expected OUT]
//
// Passes (exit 0) only when the robot walked at least S seconds and stopped at the end of
// its walk (not on a fault), every line of the log parses and every frame decodes with
// our DBC codec, all six legs homed (HOME_RESULT ok) and answered gait rounds
// (PHASE_EST), and the log holds at least as many GAIT_PHASE frames as the report's
// gait rounds.  Prints per-message counts and the measured bus load of the walk.
// --expected writes what our decoder read from each frame, in can_capture's format, for
// check_with_cantools.py (a real client decodes the live capture too).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/protocol.hpp"

namespace can = hexplorer::can;

namespace {
int failures = 0;
void check(bool ok, const std::string& what) {
  if (!ok) {
    std::printf("FAIL: %s\n", what.c_str());
    ++failures;
  }
}
}  // namespace

int main(int argc, char** argv) {
  std::string report_path, log_path, expected_path;
  double min_walk = 1.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--report") == 0) report_path = argv[i + 1];
    else if (std::strcmp(argv[i], "--log") == 0) log_path = argv[i + 1];
    else if (std::strcmp(argv[i], "--min-walk") == 0) min_walk = std::stod(argv[i + 1]);
    else if (std::strcmp(argv[i], "--expected") == 0) expected_path = argv[i + 1];
    else {
      std::fprintf(stderr, "robot_run_check: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (report_path.empty() || log_path.empty()) {
    std::fprintf(stderr, "usage: robot_run_check --report FILE.json --log FILE.log [--min-walk S]\n");
    return 2;
  }

  std::ifstream rin(report_path);
  if (!rin) {
    std::printf("FAIL: %s: cannot open (the robot wrote no report)\n", report_path.c_str());
    return 1;
  }
  nlohmann::json r;
  try {
    rin >> r;
  } catch (const std::exception& e) {
    std::printf("FAIL: %s: %s\n", report_path.c_str(), e.what());
    return 1;
  }
  const double walked = r.value("walking_time_s", 0.0);
  std::printf("report: walked %.2f s after a %.2f s bring-up (robot time), phi %.4f -> %.4f, %d rounds, %d estimates "
              "missed, stopped: %s\n",
              walked, r.value("bring_up_time_s", -1.0), r.value("phi_start", 0.0), r.value("phi_end", 0.0),
              r.value("gait_rounds", 0), r.value("estimates_missed", 0), r.value("halt_reason", std::string("?")).c_str());
  std::printf("report: loop (real time) period %.3f ms, jitter p50 %.1f us, p99 %.1f us, max %.1f us, %d overruns, SCHED_FIFO %s\n",
              1e3 * r.value("period_s", 0.0), r["jitter_us"].value("p50", 0.0), r["jitter_us"].value("p99", 0.0),
              r["jitter_us"].value("max", 0.0), r.value("overruns", 0), r.value("sched_fifo", false) ? "yes" : "no");
  check(r.value("walk_completed", false), "the walk did not complete");
  check(!r.value("halted_by_fault", true), "halted by a fault: " + r.value("halt_reason", std::string("?")));
  check(walked >= min_walk, "walked less than the minimum");
  check(r.value("phi_end", 0.0) > r.value("phi_start", 0.0), "the kinematic phase did not advance");
  check(r.value("decode_failures", 1) == 0, "the brain could not decode some frames");

  const auto log = can::read_candump_file(log_path);
  if (!log.ok()) {
    std::printf("FAIL: %s\n", log.error.c_str());
    return 1;
  }
  std::ofstream expected;
  if (!expected_path.empty()) {
    expected.open(expected_path, std::ios::trunc);
    check(static_cast<bool>(expected), expected_path + ": cannot open for writing");
  }
  std::map<std::string, int> per_message;
  std::array<int, 7> estimates{}, homed{};
  double first_phase = -1, last_phase = -1, bits = 0;
  std::array<double, 256> broadcast_at{};  // wall time of GAIT_PHASE by its 8-bit tick
  std::vector<double> estimate_delay;      // PHASE_EST after the GAIT_PHASE of its tick [s]
  for (std::size_t i = 0; i < log.records.size(); ++i) {
    const can::Frame& f = log.records[i].frame;
    const can::MessageSpec* m = nullptr;
    std::uint8_t node = 0;
    double v[can::kMaxSignals];
    const can::Status s = can::decode_values(f, m, node, v);
    if (s != can::Status::kOk) {
      check(false, log_path + ":" + std::to_string(i + 1) + ": " + can::to_string(s));
      continue;
    }
    ++per_message[m->name];
    const double t = can::timestamp(log.records[i]);
    if (expected) {  // can_capture's format: line, stamp, DBC name (per node), DLC, signals
      char line[1024];
      int n = std::snprintf(line, sizeof line, "%zu %lld.%06u %s%s %d", i + 1,
                            static_cast<long long>(log.records[i].seconds), log.records[i].microseconds, m->name,
                            m->first_node == m->last_node ? ""
                            : node == 0                   ? "_BRAIN"
                                                          : ("_LEG" + std::to_string(node)).c_str(),
                            int{m->dlc});
      for (int k = 0; k < m->num_signals && n > 0 && n < static_cast<int>(sizeof line); ++k)
        n += std::isnan(v[k]) ? std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), " %s=nan", m->signals[k].name)
                              : std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), " %s=%.17g",
                                              m->signals[k].name, v[k]);
      expected << line << '\n';
    }
    if (m->message == can::MessageId::kPhaseEstimate) {
      ++estimates[node];
      const double sent = broadcast_at[static_cast<std::size_t>(v[0])];
      if (sent > 0) estimate_delay.push_back(t - sent);
    }
    if (m->message == can::MessageId::kHomeResult && v[0] != 0) homed[node] = 1;
    if (m->message == can::MessageId::kGaitPhase) {
      broadcast_at[static_cast<std::size_t>(v[0])] = t;
      if (first_phase < 0) first_phase = t;
      last_phase = t;
    }
    if (first_phase >= 0) bits += can::frame_bits_worst(f.dlc);
  }
  std::printf("log: %zu frames:", log.records.size());
  for (const auto& [name, n] : per_message) std::printf(" %s %d", name.c_str(), n);
  std::printf("\n");
  for (int leg = 1; leg <= 6; ++leg) {
    check(homed[static_cast<std::size_t>(leg)] != 0, "no successful HOME_RESULT from leg " + std::to_string(leg));
    check(estimates[static_cast<std::size_t>(leg)] > 0, "no PHASE_EST from leg " + std::to_string(leg));
  }
  check(per_message["GAIT_PHASE"] >= r.value("gait_rounds", 0), "fewer GAIT_PHASE frames than gait rounds");
  check(per_message["MODE_CHANGE"] > 0, "no MODE_CHANGE (stand, halt) recorded");
  if (last_phase > first_phase) {  // the walk runs in real time (the time scale is for the bring-up)
    const double wall = last_phase - first_phase;
    std::printf("log: walking traffic %.0f bit in %.3f s = %.2f %% of 1 Mbit/s (worst-case stuffing)\n", bits, wall,
                100.0 * bits / wall / can::kBitrate);
  }
  if (!estimate_delay.empty()) {
    std::sort(estimate_delay.begin(), estimate_delay.end());
    const std::size_t n = estimate_delay.size();
    std::printf("log: phase estimate after its broadcast: p50 %.2f ms, p99 %.2f ms, max %.2f ms over %zu"
                " (the brain's deadline: 50 ms)\n",
                1e3 * estimate_delay[n / 2], 1e3 * estimate_delay[std::min(n - 1, n * 99 / 100)],
                1e3 * estimate_delay.back(), n);
  }
  if (failures == 0) std::printf("robot_run_check: PASS\n");
  return failures == 0 ? 0 : 1;
}
