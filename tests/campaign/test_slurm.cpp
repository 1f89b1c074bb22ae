// The Slurm submission's pieces without a cluster: the sbatch script, run as Slurm runs a
// task (bash, SLURM_ARRAY_TASK_ID set) with a fake hexplorer-campaign that records its
// arguments; the task limit; the failed-task listing; sbatch's answer; the comparison.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hexplorer/campaign/compare.hpp"
#include "hexplorer/campaign/manifest.hpp"
#include "hexplorer/campaign/slurm.hpp"
#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hexplorer::campaign;

fs::path temp_dir(const std::string& name) { return hexplorer::test::fresh_temp_dir("hexplorer-slurm", name); }

std::string read(const fs::path& p) { return hexplorer::test::read_text(p); }

std::vector<Run> runs(int n) {
  std::vector<Run> out;
  for (int k = 0; k < n; ++k) {
    Run r;
    r.id = "r" + std::to_string(k);
    r.backend = "kinematic";
    r.duration = 1.0;
    r.seed = static_cast<std::uint64_t>(k);
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

TEST(Slurm, TaskTimeLimitIsItsRunsLimitsAndTwoMinutesInWholeMinutes) {
  SlurmOptions o;
  o.runs_per_task = 10;
  o.time_limit_s = 60.0;  // 600 s + 120 s = 12 min
  EXPECT_EQ(task_time_limit(o), "0-00:12:00");
  o.time_limit_s = 61.0;  // 730 s: 12 min 10 s, rounded up
  EXPECT_EQ(task_time_limit(o), "0-00:13:00");
  o.runs_per_task = 100;
  o.time_limit_s = 3600.0;  // 360,120 s = 6002 min = 4 days 4 h 2 min
  EXPECT_EQ(task_time_limit(o), "4-04:02:00");
}

TEST(Slurm, TheScriptAsksForTheArrayAndTheOptionsGivenAndNoOthers) {
  SlurmOptions o;
  o.campaign = "/opt/h/bin/hexplorer-campaign";
  o.sim = "/opt/h/bin/hexplorer-sim";
  o.out_dir = "/shared/camp";
  SlurmSubmission s;
  s.number = 2;
  s.tasks = 4;
  s.runs = 37;
  s.runs_per_task = 10;
  std::string text = slurm_script(o, s);
  EXPECT_NE(text.find("\n#SBATCH --array=0-3\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("--partition"), std::string::npos) << text;
  EXPECT_EQ(text.find("--mem"), std::string::npos) << text;
  EXPECT_NE(text.find("\n#SBATCH --output=/shared/camp/slurm/2/task-%a.log\n"), std::string::npos) << text;
  o.max_parallel = 3;
  o.partition = "short";
  o.mem_mb = 512;
  o.sbatch_options = {"--account=robots", "--qos=low"};
  text = slurm_script(o, s);
  for (const char* line : {"#SBATCH --array=0-3%3", "#SBATCH --partition=short", "#SBATCH --mem=512M",
                           "#SBATCH --account=robots", "#SBATCH --qos=low"})
    EXPECT_NE(text.find(std::string("\n") + line + "\n"), std::string::npos) << line << "\n" << text;
  // Every directive comes before the first command (sbatch reads no #SBATCH after it).
  bool command_seen = false;
  for (const std::string& l : lines(text)) {
    if (l.rfind("#SBATCH", 0) == 0) EXPECT_FALSE(command_seen) << l;
    else if (!l.empty() && l[0] != '#') command_seen = true;
  }
}

TEST(Slurm, ATaskRunsItsSliceWithTheLocalRunnersCodeAndRecordsItsExit) {
  const fs::path dir = temp_dir("task");
  const fs::path out = dir / "camp 'a' b";  // a space and quotes reach the programs whole
  fs::create_directories(out);
  const fs::path fake = dir / "fake campaign";
  std::ofstream(fake) << "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > \"" << (dir / "args.txt").string()
                      << "\"\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  SlurmOptions o;
  o.campaign = fake.string();
  o.sim = fake.string();
  o.out_dir = out.string();
  o.time_limit_s = 42.5;
  SlurmSubmission s;
  s.number = 1;
  s.runs_per_task = 10;
  s.runs = 25;
  s.tasks = 3;
  std::string why;
  ASSERT_TRUE(write_submission(o, s, runs(25), &why)) << why;
  const fs::path sub = submission_dir(out.string(), 1);
  ::setenv("SLURM_ARRAY_TASK_ID", "2", 1);
  ::setenv("SLURM_ARRAY_JOB_ID", "77", 1);
  const ProgramOutput task = run_program({"bash", (sub / "job.sh").string()});
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("SLURM_ARRAY_JOB_ID");
  EXPECT_EQ(task.status, 3) << task.out << task.err;
  EXPECT_NE(task.out.find("task 2 of job 77_2"), std::string::npos) << task.out;
  const std::vector<std::string> expected{"run-slice", (sub / "runs.jsonl").string(), "--index", "2", "--count", "10",
                                          "--out", out.string(), "--results",
                                          (out / "results-s1-t2.jsonl").string(), "--sim", fake.string(),
                                          "--time-limit", "42.5", "--jobs", "1"};
  EXPECT_EQ(lines(read(dir / "args.txt")), expected);
  EXPECT_EQ(read(sub / "task-2.exit"), "3\n");
  std::vector<hexplorer::campaign::Run> back;
  SlurmSubmission s2;
  ASSERT_TRUE(read_submission(out.string(), 1, s2, back, &why)) << why;
  ASSERT_EQ(back.size(), 25u);
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].id, "r" + std::to_string(k));
    EXPECT_EQ(back[k].seed, k);
  }
  EXPECT_EQ(s2.tasks, 3);
  EXPECT_EQ(s2.runs_per_task, 10);
  EXPECT_EQ(next_submission_number(out.string()), 2);
}

TEST(Slurm, FailedTasksAreTheOnesWithoutExitZeroOrWithRunsLackingAResult) {
  const fs::path dir = temp_dir("failed");
  SlurmOptions o;
  o.campaign = o.sim = "/bin/true";
  o.out_dir = dir.string();
  SlurmSubmission s;
  s.runs_per_task = 10;
  s.runs = 25;
  s.tasks = 3;
  std::string why;
  const std::vector<hexplorer::campaign::Run> rs = runs(25);
  ASSERT_TRUE(write_submission(o, s, rs, &why)) << why;
  ASSERT_TRUE(record_job_id(dir.string(), s, "77", &why)) << why;
  const fs::path sub = submission_dir(dir.string(), 1);
  std::ofstream(sub / "task-0.exit") << "0\n";
  std::ofstream(sub / "task-1.exit") << "143\n";
  std::ofstream(sub / "task-1.log") << "cancelled\n";
  std::set<std::string> done;
  for (int k = 0; k < 14; ++k) done.insert(rs[static_cast<std::size_t>(k)].id);  // task 0's 10, 4 of task 1's
  const std::vector<TaskState> t = task_states(dir.string(), s, rs, done);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_FALSE(t[0].failed());
  EXPECT_TRUE(t[1].failed());
  EXPECT_EQ(t[1].missing, 6);
  EXPECT_EQ(t[2].runs, 5);
  EXPECT_EQ(t[2].missing, 5);
  EXPECT_FALSE(t[2].exit.has_value());
  EXPECT_EQ(failed_task_line(s, t[1]),
            "task 1 (Slurm job 77_1): exit 143; 6 of its 10 runs have no result; log " + (sub / "task-1.log").string());
  EXPECT_NE(failed_task_line(s, t[2]).find("task 2 (Slurm job 77_2): no exit recorded"), std::string::npos);
  EXPECT_NE(failed_task_line(s, t[2]).find("(none written)"), std::string::npos);
}

TEST(Slurm, TheJobIdIsTheLeadingNumberOfSbatchsParsableAnswer) {
  EXPECT_EQ(parse_sbatch_job_id("12\n"), "12");
  EXPECT_EQ(parse_sbatch_job_id("4711;cluster-a\n"), "4711");
  EXPECT_EQ(parse_sbatch_job_id(""), "");
  EXPECT_EQ(parse_sbatch_job_id("sbatch: error\n"), "");
}

TEST(Slurm, ProgramOutputIsCollectedFromBothStreams) {
  const ProgramOutput p = run_program({"sh", "-c", "echo out; echo err >&2; exit 4"});
  EXPECT_EQ(p.status, 4);
  EXPECT_EQ(p.out, "out\n");
  EXPECT_EQ(p.err, "err\n");
  EXPECT_EQ(run_program({"hexplorer-no-such-program"}).status, -1);
}

TEST(Compare, TimingAndHostAreNotComparedEverythingElseIs) {
  Result a;
  a.id = "x";
  a.run = runs(1)[0];
  a.report_json = R"({"distance_m":0.5,"fell":false})";
  a.wall_s = 1.0;
  a.cpu_s = 0.5;
  a.host = "node1";
  Result b = a;
  b.wall_s = 2.0;
  b.cpu_s = 0.7;
  b.host = "node2";
  Comparison c = compare_results({a}, {b});
  EXPECT_TRUE(c.identical());
  EXPECT_EQ(c.same, 1);
  b.report_json = R"({"distance_m":0.50000000001,"fell":false})";
  c = compare_results({a}, {b});
  EXPECT_EQ(c.different, std::vector<std::string>{"x"});
  EXPECT_NE(result_difference(a, b).find("report.distance_m"), std::string::npos) << result_difference(a, b);
  Result other = a;
  other.id = "y";
  c = compare_results({a}, {a, other});
  EXPECT_EQ(c.only_second, std::vector<std::string>{"y"});
  EXPECT_FALSE(c.identical());
}

}  // namespace
