// The apps' numeric options and commands (apps/hexplorer-sim/run_options.hpp,
// sim/command_limits.hpp): each is accepted exactly when it is a finite number inside its
// stated physical range, else refused with its name and exit status 2 before anything runs
// (a property over random and hostile values, through the real binaries); a commands file row
// outside the range is refused with file:line; a command inside it but beyond the gait's
// limit is scaled by the brain and the run says so; the telemetry can be decimated, and a
// large one is announced before the run.
#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "numeric_option_property.hpp"

namespace hexplorer::test {
namespace {

const std::string kSim = HEXPLORER_SIM_APP;
const std::string kKinematics = HEXPLORER_KINEMATICS_APP;

std::vector<NumericOption> numeric_options() {
  const std::vector<std::string> walk = {"--backend", "kinematic", "--duration", "1", "--check"};
  const std::vector<std::string> rec = {"--record-log", kScratch + "/log.csv", "--log-kind", "geometry", "--check"};
  // The world's options (sim/world.hpp) on the backend that honours them all.
  const std::vector<std::string> bullet = {"--backend", "bullet", "--duration", "1", "--check"};
  const double i64 = static_cast<double>(std::numeric_limits<std::int64_t>::max());
  return {
      {kSim, "--vx", -0.5, 0.5, false, walk},          {kSim, "--vz", -0.5, 0.5, false, walk},
      {kSim, "--wy", -1.5, 1.5, false, walk},          {kSim, "--heave", -0.065, 0.065, false, walk},
      {kSim, "--duration", 0.01, 86400, false, {"--backend", "kinematic", "--check"}},
      {kSim, "--cycles", 1, 100000, true, {"--backend", "kinematic", "--check"}},
      {kSim, "--cwv-scale", 0.001, 1, false, walk},    {kSim, "--u-max", 0.001, 0.2, false, walk},
      {kSim, "--step-height", 0.02, 0.04, false, walk},
      {kSim, "--after-halt", 0, 3600, false, walk},    {kSim, "--fps", 1, 240, true, walk},
      {kSim, "--seed", 0, i64, true, walk},            {kSim, "--samples", 1, 1e7, true, rec},
      {kSim, "--noise", 0, 0.01, false, rec},          {kSim, "--outliers", 0, 0.5, false, rec},
      {kSim, "--perturb-mm", 0, 10, false, rec},       {kSim, "--perturb-counts", 0, 1e5, false, rec, true},
      {kSim, "--friction", 0.3, 1.2, false, bullet},  {kSim, "--mass-scale", 0.8, 1.25, false, bullet},
      {kSim, "--drive-spread", 0, 1.5, false, bullet}, {kSim, "--gravity", 9.0, 10.6, false, bullet},
      {kKinematics, "--leg", 1, 6, true, {"--out", kScratch + "/pics"}},
  };
}

TEST(AppOptions, PropertyEachNumericOptionIsAcceptedExactlyWhenFiniteAndInItsRange) {
  expect_each_value_accepted_exactly_when_in_range(numeric_options(), "options", 20260101);
}

TEST(AppOptions, ADryRunWritesNothing) {
  TempDir d("dry");
  std::string out, err;
  ASSERT_EQ(run_app(kSim, {"--record-log", (d / "log.csv").string(), "--log-kind", "geometry", "--check"}, d.dir, out,
                    err), 0) << err;
  EXPECT_FALSE(fs::exists(d / "log.csv"));
}

TEST(AppOptions, TheHelpStatesEveryNumericOptionsRange) { expect_help_states_each_range(numeric_options()); }

TEST(AppOptions, TheOtherFormatsAreCheckedWithTheirOptionsName) {
  TempDir d("formats");
  const std::vector<std::string> walk = {"--backend", "kinematic", "--duration", "1", "--check"};
  struct Case {
    std::string arg;
    bool ok;
  };
  const std::vector<Case> cases = {
      {"--size=1280x720", true},        {"--size=16x16", true},          {"--size=8192x8192", true},
      {"--size=15x16", false},          {"--size=8193x16", false},       {"--size=nanxnan", false},
      {"--size=1280x720x3", false},     {"--size=", false},              {"--snapshot=0:a.png", true},
      {"--snapshot=86400:a.png", true}, {"--snapshot=nan:a.png", false}, {"--snapshot=inf:a.png", false},
      {"--snapshot=-1:a.png", false},   {"--snapshot=1e9:a.png", false}, {"--snapshot=1:", false},
      {"--snapshot=:a.png", false},     {"--telemetry-rate=100", true},  {"--telemetry-rate=25", true},
      {"--telemetry-rate=3", false},    {"--telemetry-rate=0", false},   {"--telemetry-rate=nan", false},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = walk;
    args.push_back(c.arg);
    std::string out, err;
    const int rc = run_app(kSim, args, d.dir, out, err);
    const std::string name = c.arg.substr(0, c.arg.find('='));
    if (c.ok) {
      EXPECT_EQ(rc, 0) << c.arg << ": " << err;
    } else {
      EXPECT_EQ(rc, 2) << c.arg;
      EXPECT_NE(err.find(name), std::string::npos) << c.arg << ": " << err;
    }
  }
}

TEST(AppOptions, ACommandsFileRowBeyondThePhysicalRangeIsRefusedWithFileAndLine) {
  TempDir d("commands");
  const fs::path csv = d / "cmd.csv";
  std::string out, err;
  { std::ofstream(csv) << "t,vx,vz,wy\n0,0.01,0,0\n5,0.7,0,0\n"; }
  EXPECT_EQ(run_app(kSim, {"--backend", "kinematic", "--commands", csv.string(), "--check"}, d.dir, out, err), 2);
  EXPECT_NE(err.find(csv.string() + ":3: vx = 0.7 m/s is outside [-0.5, 0.5] m/s"), std::string::npos) << err;
  { std::ofstream(csv) << "t,vx,vz,wy\n0,0.01,0,1e155\n"; }
  EXPECT_EQ(run_app(kSim, {"--backend", "kinematic", "--commands", csv.string(), "--check"}, d.dir, out, err), 2);
  EXPECT_NE(err.find(csv.string() + ":2: wy = 1e+155 rad/s is outside [-1.5, 1.5] rad/s"), std::string::npos) << err;
  { std::ofstream(csv) << "t,vx,vz,wy\n0,0.01,0,0\n1e9,0,0,0\n"; }
  EXPECT_EQ(run_app(kSim, {"--backend", "kinematic", "--commands", csv.string(), "--check"}, d.dir, out, err), 2);
  EXPECT_NE(err.find(csv.string() + ":3: t = 1000000000 s is later than the longest run (86400 s)"), std::string::npos) << err;
}

TEST(AppOptions, ACommandBeyondTheGaitsLimitIsScaledToItAndTheRunSaysSoOnce) {
  TempDir d("scaled");
  std::string out, err;
  // Ideal joints keep the model's U_max = 5 cm/s: β ≥ ½ allows a support-foot speed of 5 cm/s.
  ASSERT_EQ(run_app(kSim, {"--backend", "kinematic", "--vx", "0.3", "--duration", "10", "--report",
                           (d / "r.json").string(), "--quiet"}, d.dir, out, err), 0) << err;
  std::size_t said = 0;
  for (std::size_t at = err.find("scaled by"); at != std::string::npos; at = err.find("scaled by", at + 1)) ++said;
  EXPECT_EQ(said, 1u) << err;
  EXPECT_NE(err.find("to the gait's limit (β ≥ 0.5"), std::string::npos) << err;
  const nlohmann::json r = nlohmann::json::parse(read_text(d / "r.json"));
  const nlohmann::json& c = r["command_scaled"];
  EXPECT_GT(c["ticks"].get<long>(), 50);
  EXPECT_GE(c["first_t"].get<double>(), 0.0);
  // 0.05 / 0.3 once the input filter has settled (its step overshoots a little).
  EXPECT_GT(c["min_scale"].get<double>(), 0.05 / 0.3 * 0.9);
  EXPECT_LT(c["min_scale"].get<double>(), 0.05 / 0.3 * 1.01);
  EXPECT_DOUBLE_EQ(c["speed_limit_mps"].get<double>(), 0.05);
  // The robot walks at the limit, not at the command, and not standing either.
  EXPECT_GT(r["distance_m"].get<double>(), 0.2);
  EXPECT_LT(r["distance_m"].get<double>(), 0.05 * 10.0 * 1.05);
  // Within the limit: nothing scaled, nothing said.
  ASSERT_EQ(run_app(kSim, {"--backend", "kinematic", "--vx", "0.02", "--duration", "3", "--report",
                           (d / "r.json").string(), "--quiet"}, d.dir, out, err), 0) << err;
  EXPECT_EQ(err.find("scaled"), std::string::npos) << err;
  EXPECT_EQ(nlohmann::json::parse(read_text(d / "r.json"))["command_scaled"]["ticks"], 0);
}

TEST(AppOptions, OnFiveLegsACommandBeyondTheFiveLegLimitIsScaledToThatLimitAndSaidSoApart) {
  TempDir d("scaled5");
  std::string out, err;
  // 2 cm/s is within six legs' limit (5 cm/s) but beyond five legs' (β ≥ 0.82:
  // U_max (1/0.82 − 1) ≈ 1.1 cm/s); leg 5's hip encoder dies at 2 s and it is parked.
  ASSERT_EQ(run_app(kSim, {"--backend", "kinematic", "--vx", "0.02", "--duration", "30", "--inject-fault",
                           "2:5:hip-encoder", "--report", (d / "r.json").string(), "--quiet"},
                    d.dir, out, err),
            0)
      << err;
  EXPECT_EQ(err.find("to the gait's limit"), std::string::npos) << err;
  std::size_t said = 0;
  for (std::size_t at = err.find("scaled by"); at != std::string::npos; at = err.find("scaled by", at + 1)) ++said;
  EXPECT_EQ(said, 1u) << err;
  EXPECT_NE(err.find("on five legs at t = "), std::string::npos) << err;
  EXPECT_NE(err.find("to the five-leg gait's limit (β ≥ 0.82"), std::string::npos) << err;
  const nlohmann::json r = nlohmann::json::parse(read_text(d / "r.json"));
  const nlohmann::json& six = r["command_scaled"];
  EXPECT_EQ(six["ticks"].get<long>(), 0);
  EXPECT_DOUBLE_EQ(six["beta_min"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(six["speed_limit_mps"].get<double>(), 0.05);
  const nlohmann::json& five = six["five_legs"];
  const double limit = 0.05 * (1.0 / 0.82 - 1.0);
  EXPECT_NEAR(five["speed_limit_mps"].get<double>(), limit, 1e-12);
  EXPECT_NEAR(five["beta_min"].get<double>(), 0.82, 1e-12);
  // Scaled from the five-leg walk's start (after the fault and the ≈ 10 s transition) on.
  EXPECT_GT(five["ticks"].get<long>(), 100);
  EXPECT_GT(five["first_t"].get<double>(), 2.0);
  EXPECT_GT(five["min_scale"].get<double>(), limit / 0.02 * 0.9);
  EXPECT_LT(five["min_scale"].get<double>(), limit / 0.02 * 1.01);
}

TEST(AppOptions, TelemetryRateKeepsEveryNthRowAndLeavesTheReportAsItWas) {
  TempDir d("rate");
  std::string out, err;
  const std::vector<std::string> run = {"--backend", "kinematic", "--vx", "0.02", "--vz", "0.01", "--duration", "3",
                                        "--quiet"};
  std::vector<std::string> full = run, tenth = run;
  full.insert(full.end(), {"--telemetry", (d / "100.csv").string(), "--report", (d / "100.json").string()});
  tenth.insert(tenth.end(), {"--telemetry", (d / "10.csv").string(), "--report", (d / "10.json").string(),
                             "--telemetry-rate", "10"});
  ASSERT_EQ(run_app(kSim, full, d.dir, out, err), 0) << err;
  ASSERT_EQ(run_app(kSim, tenth, d.dir, out, err), 0) << err;
  std::istringstream a(read_text(d / "100.csv")), b(read_text(d / "10.csv"));
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  EXPECT_EQ(la, lb);  // the same header
  std::vector<std::string> every_tenth, kept;
  for (long k = 0; std::getline(a, la); ++k)
    if (k % 10 == 0) every_tenth.push_back(la);
  while (std::getline(b, lb)) kept.push_back(lb);
  EXPECT_EQ(kept.size(), 31u);  // t = 0, 0.1, … 3 s
  EXPECT_EQ(kept, every_tenth);
  nlohmann::json ra = nlohmann::json::parse(read_text(d / "100.json")), rb = nlohmann::json::parse(read_text(d / "10.json"));
  EXPECT_EQ(ra["telemetry_rate_hz"], 100);
  EXPECT_EQ(rb["telemetry_rate_hz"], 10);
  ra.erase("telemetry_rate_hz");
  rb.erase("telemetry_rate_hz");
  EXPECT_EQ(ra, rb);
}

TEST(AppOptions, ALargeTelemetryIsAnnouncedBeforeTheRun) {
  TempDir d("large");
  std::string out, err;
  ASSERT_EQ(run_app(kSim, {"--backend", "plant", "--duration", "86400", "--telemetry", (d / "t.csv").string(),
                           "--check"}, d.dir, out, err), 0) << err;
  EXPECT_NE(err.find("the telemetry will take about"), std::string::npos) << err;
  EXPECT_NE(err.find("GB"), std::string::npos) << err;
  EXPECT_NE(err.find("--telemetry-rate lowers it"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "t.csv"));
  ASSERT_EQ(run_app(kSim, {"--backend", "plant", "--duration", "86400", "--telemetry", (d / "t.csv").string(),
                           "--telemetry-rate", "1", "--check"}, d.dir, out, err), 0) << err;
  EXPECT_EQ(err.find("the telemetry will take"), std::string::npos) << err;
}

}  // namespace
}  // namespace hexplorer::test
