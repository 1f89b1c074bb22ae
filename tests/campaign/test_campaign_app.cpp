// hexplorer-campaign as users run it: the real hexplorer-sim on the kinematic backend (cheap)
// and small fake simulations (shell scripts given with --sim) that hang, crash or sleep.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

fs::path temp_dir(const std::string& name) { return hexplorer::test::fresh_temp_dir("hexplorer-campaign", name); }

std::string read(const fs::path& p) { return hexplorer::test::read_text(p); }

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

fs::path script(const fs::path& dir, const std::string& name, const std::string& body) {
  const fs::path p = dir / name;
  write(p, "#!/bin/sh\n" + body);
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

/// Starts `args` with standard output and error into `log`.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f == nullptr || ::dup2(::fileno(stdout), 2) < 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// The exit status (128 + signal when killed); -1 if it had not ended within `limit_s`.
int wait_for(pid_t pid, double limit_s = 60.0) {
  const auto end = Clock::now() + std::chrono::duration<double>(limit_s);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (Clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// hexplorer-campaign `args`; its exit status, its output in `out`.
int campaign(const std::vector<std::string>& args, std::string& out, const fs::path& dir) {
  std::vector<std::string> a{HEXPLORER_CAMPAIGN_APP};
  a.insert(a.end(), args.begin(), args.end());
  const fs::path log = dir / "campaign.out";
  const int rc = wait_for(spawn(a, log));
  out = read(log);
  return rc;
}

std::vector<json> lines_of(const fs::path& p) {
  std::vector<json> out;
  std::istringstream in(read(p));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

std::string run_line(const std::string& id, const std::string& backend = "kinematic", double duration = 3.0,
                     int seed = 1) {
  return R"({"id":")" + id + R"(","backend":")" + backend + R"(","duration":)" + std::to_string(duration) +
         R"(,"start":"bring-up","commands":{"vx":0.01,"vz":0,"wy":0,"heave":0},"world":{},"faults":[],"seed":)" +
         std::to_string(seed) + "}\n";
}

/// A kinematic manifest of `n` random runs, constant commands and schedules both.
fs::path kinematic_manifest(const fs::path& dir, int n, std::string& out) {
  const fs::path m = dir / "runs.jsonl";
  EXPECT_EQ(campaign({"generate", "--kind", "random", "--runs", std::to_string(n), "--seed", "3", "--backend",
                      "kinematic", "--duration", "3", "--world", "none", "-o", m.string()},
                     out, dir),
            0)
      << out;
  int schedules = 0;
  for (const json& r : lines_of(m)) schedules += r["commands"].is_array();
  EXPECT_GT(schedules, 0);
  EXPECT_LT(schedules, n);
  return m;
}

// A fault-tolerance campaign: every drawn fault of the kinds named; a kind that is none, or
// one named twice, refused with the option's name and no manifest written.
TEST(CampaignApp, TheDrawnFaultsAreOfTheKindsNamedAndABadKindIsRefusedByName) {
  const fs::path d = temp_dir("fault-kinds");
  const fs::path m = d / "runs.jsonl";
  std::string out;
  ASSERT_EQ(campaign({"generate", "--kind", "random", "--runs", "20", "--fault-share", "1", "--fault-kinds",
                      "hip-encoder,silent", "-o", m.string()},
                     out, d),
            0)
      << out;
  int hip = 0, silent = 0;
  for (const json& r : lines_of(m)) {
    ASSERT_EQ(r["faults"].size(), 1u) << r.dump();
    const std::string f = r["faults"][0].get<std::string>();
    hip += f.ends_with(":hip-encoder");
    silent += f.ends_with(":silent");
  }
  EXPECT_EQ(hip + silent, 20);
  EXPECT_GT(hip, 0);
  EXPECT_GT(silent, 0);
  for (const char* bad : {"hip-encoder,hip", "estop,estop", ""}) {
    SCOPED_TRACE(bad);
    const fs::path m2 = d / "bad.jsonl";
    EXPECT_NE(campaign({"generate", "--kind", "random", "--runs", "3", std::string("--fault-kinds=") + bad, "-o", m2.string()}, out, d),
              0);
    EXPECT_TRUE(out.find("--fault-kinds") != std::string::npos || out.find("fault kinds") != std::string::npos) << out;
    EXPECT_FALSE(fs::exists(m2));
  }
}

TEST(CampaignApp, SixKinematicRunsTwoAtATimeGiveSixResultsAndARerunSkipsThemAll) {
  const fs::path dir = temp_dir("six");
  std::string out;
  const fs::path m = kinematic_manifest(dir, 6, out);
  const fs::path o = dir / "out";
  ASSERT_EQ(campaign({"run", m.string(), "--out", o.string(), "--jobs", "2"}, out, dir), 0) << out;
  const std::vector<json> results = lines_of(o / "results.jsonl");
  ASSERT_EQ(results.size(), 6u) << out;
  std::set<std::string> ids;
  for (const json& r : results) {
    const std::string id = r["id"];
    ids.insert(id);
    EXPECT_EQ(r["exit"], 0) << id << ": " << read(o / id / "stderr.txt");
    ASSERT_TRUE(r["report"].is_object()) << id;
    EXPECT_EQ(r["report"], json::parse(read(o / id / "report.json"))) << id;
    EXPECT_GT(r["report"]["distance_m"].get<double>(), 0.0) << id;
    EXPECT_GT(r["wall_s"].get<double>(), 0.0);
    EXPECT_GE(r["cpu_s"].get<double>(), 0.0);
    EXPECT_EQ(read(o / id / "command.txt"), r["command"].get<std::string>() + "\n");
    EXPECT_EQ(r["files"]["report"], id + "/report.json");
    EXPECT_EQ(r["files"]["stderr"], id + "/stderr.txt");
    EXPECT_EQ(r["run"]["commands"].is_array(), fs::exists(o / id / "commands.csv")) << id;
  }
  for (const json& r : lines_of(m)) EXPECT_TRUE(ids.count(r["id"])) << r["id"];

  const auto stamp = fs::last_write_time(o / results[0]["id"].get<std::string>() / "report.json");
  ASSERT_EQ(campaign({"run", m.string(), "--out", o.string(), "--jobs", "2"}, out, dir), 0) << out;
  EXPECT_EQ(lines_of(o / "results.jsonl").size(), 6u);
  EXPECT_NE(out.find("6 runs already in the results, 0 to run"), std::string::npos) << out;
  EXPECT_EQ(fs::last_write_time(o / results[0]["id"].get<std::string>() / "report.json"), stamp);
  // An edited manifest line is not run again under its old id, and the campaign says so.
  std::string text = read(m);
  text.replace(text.find("\"duration\":3.0"), 14, "\"duration\":4.0");
  write(m, text);
  ASSERT_EQ(campaign({"run", m.string(), "--out", o.string()}, out, dir), 0) << out;
  EXPECT_EQ(lines_of(o / "results.jsonl").size(), 6u);
  EXPECT_NE(out.find("1 results ran other settings than the manifest now gives"), std::string::npos) << out;
}

/// One run "x" on the fake simulation `body` (a shell script) with `extra` options: its result.
json fake_run(const fs::path& dir, const std::string& body, const std::vector<std::string>& extra = {}) {
  const fs::path fake = script(dir, "fake.sh", body);
  write(dir / "runs.jsonl", run_line("x"));
  std::vector<std::string> args{"run", (dir / "runs.jsonl").string(), "--out", (dir / "out").string(), "--sim",
                                fake.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::string out;
  EXPECT_EQ(campaign(args, out, dir), 0) << out;
  const std::vector<json> results = lines_of(dir / "out" / "results.jsonl");
  EXPECT_EQ(results.size(), 1u) << out;
  return results.empty() ? json() : results[0];
}

TEST(CampaignApp, AHungRunIsKilledAtItsTimeLimitAndRecordedAsTimeout) {
  const fs::path dir = temp_dir("hang");
  const auto t0 = Clock::now();
  const json r = fake_run(dir, "echo started >&2\nexec sleep 30\n", {"--time-limit", "0.5"});
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
  EXPECT_EQ(r["exit"], "timeout");
  EXPECT_GE(r["wall_s"].get<double>(), 0.5);
  EXPECT_TRUE(r["report"].is_null());
  EXPECT_EQ(read(dir / "out" / "x" / "stderr.txt"), "started\n");
}

TEST(CampaignApp, ARunThatIgnoresSigtermIsKilledTwoSecondsLater) {
  const fs::path dir = temp_dir("stubborn");
  const json r = fake_run(dir, "trap '' TERM\nexec sleep 30\n", {"--time-limit", "0.2"});
  EXPECT_EQ(r["exit"], "timeout");
  EXPECT_GE(r["wall_s"].get<double>(), 2.2);
  EXPECT_LT(r["wall_s"].get<double>(), 4.0);
}

TEST(CampaignApp, ACrashingRunIsRecordedWithItsSignal) {
  const fs::path dir = temp_dir("crash");
  const json r = fake_run(dir, "echo 'about to crash' >&2\nkill -SEGV $$\n");
  EXPECT_EQ(r["exit"], "signal 11");
  EXPECT_TRUE(r["report"].is_null());
  EXPECT_EQ(read(dir / "out" / "x" / "stderr.txt"), "about to crash\n");
}

TEST(CampaignApp, RunSliceAndRunOneRunTheirRunsWithTheManifestsArguments) {
  const fs::path dir = temp_dir("slice");
  // The fake records its arguments and leaves a report.
  const fs::path fake = script(dir, "ok.sh",
                               "printf '%s\\n' \"$@\" > args.txt\n"
                               "echo '{\"min_stability_margin\":0.3,\"fell\":false,\"halted\":false}' > report.json\n");
  std::string manifest;
  for (int k = 0; k < 5; ++k) manifest += run_line(std::string(1, 'r').append(std::to_string(k)), "plant", 2.0 + k);
  write(dir / "runs.jsonl", manifest);
  const fs::path o = dir / "out";
  std::string out;
  ASSERT_EQ(campaign({"run-slice", (dir / "runs.jsonl").string(), "--index", "1", "--count", "2", "--out", o.string(),
                      "--results", (o / "results-1.jsonl").string(), "--sim", fake.string()},
                     out, dir),
            0)
      << out;
  std::vector<json> rs = lines_of(o / "results-1.jsonl");
  ASSERT_EQ(rs.size(), 2u);
  std::set<std::string> ids{rs[0]["id"], rs[1]["id"]};
  EXPECT_EQ(ids, (std::set<std::string>{"r2", "r3"}));
  EXPECT_EQ(read(o / "r3" / "args.txt"),
            "--backend=plant\n--duration=5\n--vx=0.01\n--vz=0\n--wy=0\n--heave=0\n--seed=1\n--report=report.json\n");
  EXPECT_EQ(read(o / "r3" / "command.txt"), fs::absolute(fake).lexically_normal().string() +
                                                " --backend=plant --duration=5 --vx=0.01 --vz=0 --wy=0 --heave=0 "
                                                "--seed=1 --report=report.json\n");
  // The last slice is short; one past it has nothing to run.
  ASSERT_EQ(campaign({"run-slice", (dir / "runs.jsonl").string(), "--index", "2", "--count", "2", "--out", o.string(),
                      "--results", (o / "results-2.jsonl").string(), "--sim", fake.string()},
                     out, dir),
            0)
      << out;
  EXPECT_EQ(lines_of(o / "results-2.jsonl").size(), 1u);
  ASSERT_EQ(campaign({"run-slice", (dir / "runs.jsonl").string(), "--index", "3", "--count", "2", "--out", o.string(),
                      "--results", (o / "results-3.jsonl").string(), "--sim", fake.string()},
                     out, dir),
            0)
      << out;
  EXPECT_FALSE(fs::exists(o / "results-3.jsonl"));
  ASSERT_EQ(campaign({"run-one", (dir / "runs.jsonl").string(), "--id", "r0", "--out", o.string(), "--sim",
                      fake.string()},
                     out, dir),
            0)
      << out;
  rs = lines_of(o / "results.jsonl");
  ASSERT_EQ(rs.size(), 1u);
  EXPECT_EQ(rs[0]["id"], "r0");
  EXPECT_EQ(campaign({"run-one", (dir / "runs.jsonl").string(), "--id", "nope", "--out", o.string()}, out, dir), 2);
  EXPECT_NE(out.find("no run has the id 'nope'"), std::string::npos) << out;
  // A bad manifest: its file and line, and nothing is run.
  write(dir / "bad.jsonl", run_line("x") + R"({"id":"y","backend":"kinematic","duration":3,"start":"bring-up",)"
                                           R"("commands":{"vx":0,"vz":0,"wy":0,"heave":0},"world":{"friction":1.5},"faults":[],"seed":1})" "\n");
  EXPECT_EQ(campaign({"run", (dir / "bad.jsonl").string(), "--out", (dir / "bad").string()}, out, dir), 2);
  EXPECT_NE(out.find("bad.jsonl:2: field 'world.friction': 1.5 is outside [0.3, 1.2]"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(CampaignApp, SummaryHasTheTableThePlotsAndReplayLinesThatReproduceTheReports) {
  const fs::path dir = temp_dir("summary");
  std::string out;
  const fs::path m = kinematic_manifest(dir, 4, out);
  const fs::path o = dir / "out";
  ASSERT_EQ(campaign({"run", m.string(), "--out", o.string(), "--jobs", "2"}, out, dir), 0) << out;
  // A crash in a second results file: the summary merges results*.jsonl.
  write(dir / "crash.jsonl", run_line("crash-0"));
  const fs::path fake = script(dir, "crash.sh", "echo 'segmentation fault in the fake' >&2\nkill -SEGV $$\n");
  ASSERT_EQ(campaign({"run-slice", (dir / "crash.jsonl").string(), "--index", "0", "--count", "1", "--out", o.string(),
                      "--results", (o / "results-crash.jsonl").string(), "--sim", fake.string()},
                     out, dir),
            0)
      << out;
  ASSERT_EQ(campaign({"summarize", o.string(), "-o", (o / "summary.md").string(), "--plots", (o / "plots").string()},
                     out, dir),
            0)
      << out;
  const std::string md = read(o / "summary.md");
  EXPECT_NE(md.find("| all runs | 5 | 4 | 0 | 0 | 0 | 0 | 1 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("A run is **clean** when"), std::string::npos);
  EXPECT_NE(md.find("| crash-0 | crash | ended by signal 11: segmentation fault in the fake |"), std::string::npos) << md;
  for (const char* png : {"outcome_heading_speed.png", "outcome_world.png"}) {
    const std::string bytes = read(o / "plots" / png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
    EXPECT_NE(md.find(std::string("(plots/") + png + ")"), std::string::npos) << png;
  }
  // Every replay line of a kinematic run writes the report the campaign recorded.
  std::map<std::string, json> reports;
  for (const json& r : lines_of(o / "results.jsonl")) reports[r["id"]] = r["report"];
  std::istringstream in(md.substr(md.find("```sh")));
  std::string line, id;
  int replayed = 0;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0) id = line.substr(2, line.find(':') - 2);
    if (line.rfind("(cd ", 0) != 0 || !reports.count(id)) continue;
    const fs::path report = o / id / "report.json";
    fs::remove(report);
    ASSERT_EQ(std::system((line + " > /dev/null 2>&1").c_str()), 0) << line;
    EXPECT_EQ(json::parse(read(report)), reports[id]) << line;
    ++replayed;
  }
  EXPECT_EQ(replayed, 4) << md;
}

// A fake whose report is clean for seeds 1 and 2 and below the margin bound for seed 3.
TEST(CampaignApp, RequireCleanExitsThreeWithTheRunsThatAreNotCleanWhenTheShareIsNotMet) {
  const fs::path dir = temp_dir("require-clean");
  const fs::path fake = script(dir, "walk.sh",
                               "margin=0.2\n"
                               "for a; do case $a in --seed=3) margin=-0.1;; esac; done\n"
                               "for a; do case $a in --report=*) echo \"{\\\"min_stability_margin\\\":$margin,"
                               "\\\"fell\\\":false,\\\"halted\\\":false}\" > \"${a#--report=}\";; esac; done\n");
  std::string m;
  const char* const ids[] = {"r1", "r2", "r3"};
  for (int k = 0; k < 3; ++k) m += run_line(ids[k], "kinematic", 3.0, k + 1);
  write(dir / "runs.jsonl", m);
  const fs::path o = dir / "out";
  std::string out;
  ASSERT_EQ(campaign({"run", (dir / "runs.jsonl").string(), "--out", o.string(), "--jobs", "1", "--sim", fake.string()},
                     out, dir),
            0)
      << out;
  const auto summarize = [&](const std::string& share) {
    return campaign({"summarize", o.string(), "-o", (dir / "summary.md").string(), "--require-clean", share}, out, dir);
  };
  EXPECT_EQ(summarize("0.66"), 0) << out;
  EXPECT_NE(out.find("2 of 3 runs clean (66.7 %), 2 asked (--require-clean 0.66)\n"), std::string::npos) << out;
  EXPECT_EQ(summarize("0.67"), 3) << out;
  EXPECT_NE(out.find("  r3: marginal: min S_M -0.100 <= 0 (closed switches)\n"), std::string::npos) << out;
  EXPECT_EQ(out.find("  r1:"), std::string::npos) << out;
  EXPECT_EQ(summarize("1"), 3) << out;
  const int refused = summarize("1.5");  // CLI11's code for a refused value
  EXPECT_TRUE(refused != 0 && refused != 3) << refused;
  EXPECT_NE(out.find("--require-clean: 1.5 is outside [0, 1]"), std::string::npos) << out;
  // The feet the rule counts: grounded (the default) or switches; nothing else.
  EXPECT_EQ(campaign({"summarize", o.string(), "-o", (dir / "summary.md").string(), "--margin-over", "switches",
                      "--require-clean", "0.66"},
                     out, dir),
            0)
      << out;
  const int unknown = campaign({"summarize", o.string(), "--margin-over", "feet"}, out, dir);
  EXPECT_TRUE(unknown != 0 && unknown != 3) << unknown;
  EXPECT_NE(out.find("--margin-over: feet not in {grounded,switches}"), std::string::npos) << out;
  // A campaign without results meets no share.
  fs::create_directories(dir / "empty");
  write(dir / "empty" / "results.jsonl", "");
  EXPECT_EQ(campaign({"summarize", (dir / "empty").string(), "-o", (dir / "e.md").string(), "--require-clean", "0"},
                     out, dir),
            3)
      << out;
}

TEST(CampaignApp, SigintStopsLaunchingAndLetsTheRunningRunFinish) {
  const fs::path dir = temp_dir("sigint");
  const fs::path fake = script(dir, "slow.sh",
                               "sleep 0.6\necho '{\"min_stability_margin\":0.3,\"fell\":false,\"halted\":false}' > report.json\n");
  std::string manifest;
  for (int k = 0; k < 4; ++k) manifest += run_line(std::string(1, 's').append(std::to_string(k)));
  write(dir / "runs.jsonl", manifest);
  const pid_t pid = spawn({HEXPLORER_CAMPAIGN_APP, "run", (dir / "runs.jsonl").string(), "--out", (dir / "out").string(),
                           "--jobs", "1", "--sim", fake.string()},
                          dir / "campaign.out");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_for(pid, 10.0), 130) << read(dir / "campaign.out");
  const std::vector<json> results = lines_of(dir / "out" / "results.jsonl");
  ASSERT_EQ(results.size(), 1u) << read(dir / "campaign.out");
  EXPECT_EQ(results[0]["id"], "s0");
  EXPECT_EQ(results[0]["exit"], 0);
  EXPECT_TRUE(results[0]["report"].is_object());
  EXPECT_FALSE(fs::exists(dir / "out" / "s1"));
}

TEST(CampaignApp, ASecondSignalEndsTheRunningRunsAtOnce) {
  const fs::path dir = temp_dir("sigint2");
  const fs::path fake = script(dir, "sleepy.sh", "echo $$ > pid.txt\nexec sleep 30\n");
  write(dir / "runs.jsonl", run_line("a") + run_line("b") + run_line("c"));
  const pid_t pid = spawn({HEXPLORER_CAMPAIGN_APP, "run", (dir / "runs.jsonl").string(), "--out", (dir / "out").string(),
                           "--jobs", "2", "--sim", fake.string()},
                          dir / "campaign.out");
  const auto until = Clock::now() + std::chrono::seconds(10);
  while ((!fs::exists(dir / "out" / "a" / "pid.txt") || !fs::exists(dir / "out" / "b" / "pid.txt") ||
          read(dir / "out" / "b" / "pid.txt").empty()) &&
         Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::vector<pid_t> runs;
  for (const char* id : {"a", "b"}) runs.push_back(std::stoi(read(dir / "out" / id / "pid.txt")));
  ::kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_for(pid, 5.0), 130) << read(dir / "campaign.out");
  // The runs die with the campaign (a zombie waiting for whoever inherited it is dead too).
  const auto alive = [](pid_t p) {
    std::ifstream f("/proc/" + std::to_string(p) + "/stat");
    std::string pid_text, comm, state;
    if (!(f >> pid_text >> comm >> state)) return false;
    return state != "Z" && state != "X";
  };
  for (const pid_t p : runs) {
    const auto end = Clock::now() + std::chrono::seconds(2);
    while (alive(p) && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_FALSE(alive(p)) << "run process " << p << " still alive";
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "c"));
  const std::string results = fs::exists(dir / "out" / "results.jsonl") ? read(dir / "out" / "results.jsonl") : "";
  EXPECT_TRUE(results.empty()) << results;
}

TEST(CampaignApp, ARunSignalledAlongWithTheCampaignGetsNoResultAndRunsAgainOnResume) {
  // What a batch system does to a job it cancels: SIGTERM to the campaign and to its runs.
  const fs::path dir = temp_dir("sigterm-all");
  const fs::path sleepy = script(dir, "sleepy.sh", "echo $$ > pid.tmp\nmv pid.tmp pid.txt\nexec sleep 30\n");
  write(dir / "runs.jsonl", run_line("a") + run_line("b"));
  const fs::path out = dir / "out";
  const pid_t pid = spawn({HEXPLORER_CAMPAIGN_APP, "run-slice", (dir / "runs.jsonl").string(), "--index", "0", "--count",
                           "2", "--out", out.string(), "--results", (out / "results-t0.jsonl").string(), "--sim",
                           sleepy.string()},
                          dir / "campaign.out");
  const auto until = Clock::now() + std::chrono::seconds(10);
  while (!fs::exists(out / "a" / "pid.txt") && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(out / "a" / "pid.txt")) << read(dir / "campaign.out");
  ::kill(std::stoi(read(out / "a" / "pid.txt")), SIGTERM);
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait_for(pid, 10.0), 143) << read(dir / "campaign.out");
  EXPECT_NE(read(dir / "campaign.out").find("a: stopped with the campaign; no result"), std::string::npos)
      << read(dir / "campaign.out");
  const std::string left = fs::exists(out / "results-t0.jsonl") ? read(out / "results-t0.jsonl") : "";
  EXPECT_TRUE(left.empty()) << left;

  const fs::path ok = script(dir, "ok.sh", "echo '{\"min_stability_margin\":0.3,\"fell\":false,\"halted\":false}' > report.json\n");
  std::string text;
  ASSERT_EQ(campaign({"run-slice", (dir / "runs.jsonl").string(), "--index", "0", "--count", "2", "--out", out.string(),
                      "--results", (out / "results-t0.jsonl").string(), "--sim", ok.string(), "-q"},
                     text, dir),
            0)
      << text;
  std::set<std::string> ids;
  for (const json& r : lines_of(out / "results-t0.jsonl")) {
    ids.insert(r["id"].get<std::string>());
    EXPECT_EQ(r["exit"], 0) << r.dump();
  }
  EXPECT_EQ(ids, (std::set<std::string>{"a", "b"}));
}

TEST(CampaignApp, ARunThatEndsWithASignalsStatusOnItsOwnIsARecordedResult) {
  const fs::path dir = temp_dir("own-143");
  const json r = fake_run(dir, "exit 143\n");
  EXPECT_EQ(r["exit"], 143) << r.dump();
}

}  // namespace
