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

#include "app_runner.hpp"

namespace hexplorer::test {
namespace {

const std::string kSim = HEXPLORER_SIM_APP;
const std::string kKinematics = HEXPLORER_KINEMATICS_APP;

/// One numeric option, its range, and the arguments that make a run it belongs to.
struct NumericOption {
  std::string app, name;
  double lo, hi;
  bool integer;
  std::vector<std::string> base;  ///< the rest of a run's command line (a dry run: --check)
  bool list = false;              ///< comma-separated values, each in the range
};

/// "{scratch}" in a base argument: the runner's own folder.
const std::string kScratch = "{scratch}";

std::vector<NumericOption> numeric_options() {
  const std::vector<std::string> walk = {"--backend", "kinematic", "--duration", "1", "--check"};
  const std::vector<std::string> rec = {"--record-log", kScratch + "/log.csv", "--log-kind", "geometry", "--check"};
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
      {kKinematics, "--leg", 1, 6, true, {"--out", kScratch + "/pics"}},
  };
}

/// What the option should do with `text`: accept it exactly when it is a number (all of the
/// text; for a whole number, decimal digits with no leading zero) that is finite and inside.
bool acceptable(const NumericOption& o, const std::string& text) {
  if (o.list && text.find(',') != std::string::npos) {
    NumericOption one = o;
    one.list = false;
    std::istringstream parts(text);
    std::string part;
    bool all = true;
    while (std::getline(parts, part, ',')) all = all && acceptable(one, part);
    return all && text.back() != ',';
  }
  if (text.empty()) return false;
  if (o.integer) {
    const std::size_t sign = text[0] == '+' || text[0] == '-' ? 1 : 0;
    if (text.size() == sign || (text[sign] == '0' && text.size() > sign + 1)) return false;
    for (std::size_t k = sign; k < text.size(); ++k)
      if (text[k] < '0' || text[k] > '9') return false;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), nullptr, 10);
    return errno != ERANGE && static_cast<double>(v) >= o.lo && static_cast<double>(v) <= o.hi;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(v) && v >= o.lo && v <= o.hi;
}

std::string print(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

/// Hostile values for every option, the edges of its range, and random ones.
std::vector<std::string> values_for(const NumericOption& o, std::mt19937_64& rng) {
  std::vector<std::string> v = {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e308", "-1e308", "1e155",
                                "1e400", "", "fast", "0.1.2", "1e", "0x", "--", "1,5", "5 "};
  const double span = o.hi - o.lo;
  for (double x : {o.lo, o.hi, o.lo + 0.5 * span, o.lo - std::max(1e-6, 1e-6 * span), o.hi + std::max(1e-6, 1e-6 * span)})
    v.push_back(o.integer ? print("%.0f", std::round(x)) : print("%.17g", x));
  if (o.integer) v.insert(v.end(), {"1.5", "1e3", "010", "0x10", "18446744073709551615", "-1"});
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_real_distribution<double> near(o.lo - span, o.hi + span);
  for (int k = 0; k < 8; ++k) {
    double d = 0.0;
    if (k % 2 == 0) {
      const std::uint64_t b = bits(rng);
      std::memcpy(&d, &b, sizeof d);  // any exponent, any sign, NaN and infinities among them
    } else {
      d = near(rng);
    }
    v.push_back(o.integer && k % 4 == 1 ? print("%.0f", std::round(d)) : print(k % 3 ? "%.17g" : "%g", d));
  }
  return v;
}

TEST(AppOptions, PropertyEachNumericOptionIsAcceptedExactlyWhenFiniteAndInItsRange) {
  TempDir d("options");
  std::mt19937_64 rng(20260101);
  struct Case {
    const NumericOption* o;
    std::string value;
  };
  const std::vector<NumericOption> options = numeric_options();
  std::vector<Case> cases;
  for (const NumericOption& o : options)
    for (const std::string& v : values_for(o, rng)) cases.push_back({&o, v});
  // Two runners at a time (each case is its own process).
  std::mutex mu;
  std::vector<std::string> failures;
  int accepted = 0, refused = 0;
  const auto worker = [&](int which) {
    const fs::path scratch = d / (which == 0 ? "w0" : "w1");
    fs::create_directories(scratch);
    for (std::size_t k = static_cast<std::size_t>(which); k < cases.size(); k += 2) {
      const Case& c = cases[k];
      std::vector<std::string> args;
      for (std::string a : c.o->base) {
        if (a.rfind(kScratch, 0) == 0) a = scratch.string() + a.substr(kScratch.size());
        args.push_back(a);
      }
      args.push_back(c.o->name + "=" + c.value);  // one token: the value is never read as an option
      std::string out, err;
      const int rc = run_app(c.o->app, args, scratch, out, err, 120.0);
      const bool want = acceptable(*c.o, c.value);
      std::lock_guard lock(mu);
      (rc == 0 ? accepted : refused)++;
      if (want && rc != 0)
        failures.push_back(c.o->name + "=" + c.value + " refused (" + std::to_string(rc) + "): " + err);
      if (!want && (rc != 2 || err.find(c.o->name) == std::string::npos))
        failures.push_back(c.o->name + "=" + c.value + " not refused with exit 2 and its name (" + std::to_string(rc) +
                           "): " + err);
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  std::ostringstream all;
  for (const std::string& f : failures) all << "\n  " << f;
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << cases.size() << all.str();
  EXPECT_GE(accepted, static_cast<int>(3 * options.size()));  // both sides exercised
  EXPECT_GE(refused, static_cast<int>(15 * options.size()));
  for (const char* w : {"w0", "w1"}) EXPECT_FALSE(fs::exists(d / w / "log.csv"));  // a dry run writes nothing
}

TEST(AppOptions, TheHelpStatesEveryNumericOptionsRange) {
  TempDir d("help");
  for (const char* app : {HEXPLORER_SIM_APP, HEXPLORER_KINEMATICS_APP}) {
    std::string help, err;
    ASSERT_EQ(run_app(app, {"--help"}, d.dir, help, err), 0) << err;
    for (const NumericOption& o : numeric_options()) {
      if (o.app != app) continue;
      const std::size_t at = help.find("  " + o.name + " ");
      ASSERT_NE(at, std::string::npos) << o.name;
      const char* f = o.integer ? "%.0f" : "%g";
      const std::string hi = o.hi > 1e15 ? std::string("9223372036854775807") : print(f, o.hi);
      const std::string range = "in [" + print(f, o.lo) + ", " + hi + "]";
      const std::string line = help.substr(at, help.find('\n', at) - at);
      EXPECT_NE(line.find(range), std::string::npos) << range << " not in: " << line;
    }
  }
}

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
  const nlohmann::json r = nlohmann::json::parse(slurp(d / "r.json"));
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
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "r.json"))["command_scaled"]["ticks"], 0);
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
  std::istringstream a(slurp(d / "100.csv")), b(slurp(d / "10.csv"));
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
  nlohmann::json ra = nlohmann::json::parse(slurp(d / "100.json")), rb = nlohmann::json::parse(slurp(d / "10.json"));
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
