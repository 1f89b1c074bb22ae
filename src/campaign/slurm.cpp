#include "hexplorer/campaign/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hexplorer/campaign/command_line.hpp"
#include "hexplorer/campaign/generate.hpp"
#include "json_text.hpp"

extern char** environ;

namespace hexplorer::campaign {

namespace {

namespace fs = std::filesystem;

bool write_text(const fs::path& p, const std::string& text, std::string* why) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) {
    if (why) *why = p.string() + ": cannot write: " + std::strerror(errno);
    return false;
  }
  return true;
}

std::string submission_json(const SlurmSubmission& s) {
  nlohmann::ordered_json j;
  j["job"] = s.job;
  j["tasks"] = s.tasks;
  j["runs_per_task"] = s.runs_per_task;
  j["runs"] = s.runs;
  return j.dump() + "\n";
}

/// Slurm's job states that end a job or task (squeue's %T).
bool final_state(const std::string& s) {
  for (const char* f : {"COMPLETED", "CANCELLED", "FAILED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "OUT_OF_MEMORY",
                        "BOOT_FAIL", "DEADLINE", "REVOKED", "SPECIAL_EXIT"})
    if (s == f) return true;
  return false;
}

}  // namespace

std::string submission_dir(const std::string& out_dir, int number) {
  return (fs::path(out_dir) / "slurm" / std::to_string(number)).string();
}

std::string task_results_name(int number, int task) {
  return "results-s" + std::to_string(number) + "-t" + std::to_string(task) + ".jsonl";
}

int next_submission_number(const std::string& out_dir) {
  int largest = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(out_dir) / "slurm", ec)) {
    const std::string n = e.path().filename().string();
    if (!e.is_directory() || n.empty() || n.size() > 9 ||
        !std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    largest = std::max(largest, std::stoi(n));
  }
  return largest + 1;
}

std::string task_time_limit(const SlurmOptions& o) {
  const double seconds = o.runs_per_task * o.time_limit_s + 120.0;
  const long minutes = static_cast<long>(std::ceil(seconds / 60.0));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%ld-%02ld:%02ld:00", minutes / 1440, minutes / 60 % 24, minutes % 60);
  return buf;
}

std::string slurm_script(const SlurmOptions& o, const SlurmSubmission& s) {
  const std::string dir = submission_dir(o.out_dir, s.number);
  const std::string results_prefix = (fs::path(o.out_dir) / ("results-s" + std::to_string(s.number) + "-t")).string();
  std::ostringstream t;
  t << "#!/bin/bash\n"
    << "# hexplorer-campaign slurm: submission " << s.number << " of the campaign " << o.out_dir << ",\n"
    << "# " << s.runs << " runs in " << s.tasks << " tasks of up to " << s.runs_per_task << " (runs.jsonl beside this file).\n"
    << "#SBATCH --job-name=hexplorer-campaign\n"
    << "#SBATCH --array=0-" << (s.tasks - 1);
  if (o.max_parallel > 0) t << "%" << o.max_parallel;
  t << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --time=" << task_time_limit(o) << "\n";
  if (o.mem_mb > 0) t << "#SBATCH --mem=" << o.mem_mb << "M\n";
  if (!o.partition.empty()) t << "#SBATCH --partition=" << o.partition << "\n";
  for (const std::string& a : o.sbatch_options) t << "#SBATCH " << a << "\n";
  t << "#SBATCH --chdir=" << o.out_dir << "\n"
    << "#SBATCH --output=" << dir << "/task-%a.log\n"
    << "#SBATCH --open-mode=append\n"
    << "set -u\n"
    << "task=${SLURM_ARRAY_TASK_ID:?not a job array task: submit this script with sbatch --array}\n"
    << "dir=" << shell_quote(dir) << "\n"
    << "campaign=" << shell_quote(o.campaign) << "\n"
    << "sim=" << shell_quote(o.sim) << "\n"
    << "echo \"hexplorer-campaign: task $task of job ${SLURM_ARRAY_JOB_ID:-?}_$task on $(hostname) at $(date -u +%FT%TZ)\"\n"
    << "for p in \"$campaign\" \"$sim\"; do\n"
    << "  if [ ! -x \"$p\" ]; then\n"
    << "    echo \"hexplorer-campaign: $p is not an executable file on $(hostname): the nodes need the programs at the "
       "same path (an install prefix on every node, or a build tree on a shared filesystem)\" >&2\n"
    << "    echo 127 >\"$dir/task-$task.exit\"\n"
    << "    exit 127\n"
    << "  fi\n"
    << "done\n"
    << "# scancel and the job's time limit signal every process of the task at once: run-slice lets\n"
    << "# its runs end and records none of them (they run again on resubmission); this shell waits\n"
    << "# for it (a trapped signal waits for the command in the foreground) to record its exit.\n"
    << "trap : TERM INT\n"
    << "\"$campaign\" run-slice \"$dir/runs.jsonl\" --index \"$task\" --count " << s.runs_per_task
    << " --out " << shell_quote(o.out_dir) << " --results " << shell_quote(results_prefix) << "\"$task.jsonl\""
    << " --sim \"$sim\" --time-limit " << shell_quote(format_number(o.time_limit_s)) << " --jobs 1"
    << (o.telemetry ? " --telemetry" : "") << "\n"
    << "rc=$?\n"
    << "echo \"$rc\" >\"$dir/task-$task.exit\"\n"
    << "exit \"$rc\"\n";
  return t.str();
}

bool write_submission(const SlurmOptions& o, const SlurmSubmission& s, const std::vector<Run>& runs,
                      std::string* why) {
  const fs::path dir = submission_dir(o.out_dir, s.number);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (why) *why = dir.string() + ": exists already (another submission is being made in this campaign folder)";
    return false;
  }
  fs::create_directories(dir, ec);
  if (ec) {
    if (why) *why = dir.string() + ": cannot make the submission's folder: " + ec.message();
    return false;
  }
  if (!write_text(dir / "runs.jsonl", manifest_text(runs), why) || !write_text(dir / "job.sh", slurm_script(o, s), why) ||
      !write_text(dir / "submission.json", submission_json(s), why))
    return false;
  fs::permissions(dir / "job.sh", fs::perms::owner_exec, fs::perm_options::add, ec);
  return true;
}

bool read_submission(const std::string& out_dir, int number, SlurmSubmission& s, std::vector<Run>& runs,
                     std::string* why) {
  const fs::path dir = submission_dir(out_dir, number);
  std::string text, err;
  nlohmann::json j;
  if (!read_text_file((dir / "submission.json").string(), text, why)) return false;
  if (!parse_json(text, j, &err) || !j.is_object() || !j.contains("tasks") || !j.contains("runs_per_task") ||
      !j.contains("job") || !j["tasks"].is_number_integer() || !j["runs_per_task"].is_number_integer() ||
      !j["job"].is_string()) {
    if (why) *why = (dir / "submission.json").string() + ": not what hexplorer-campaign slurm writes" +
                    (err.empty() ? std::string() : ": " + err);
    return false;
  }
  s.number = number;
  s.tasks = j["tasks"].get<int>();
  s.runs_per_task = j["runs_per_task"].get<int>();
  s.job = j["job"].get<std::string>();
  if (!load_manifest((dir / "runs.jsonl").string(), runs, why)) return false;
  s.runs = static_cast<int>(runs.size());
  return true;
}

bool record_job_id(const std::string& out_dir, SlurmSubmission& s, const std::string& job, std::string* why) {
  s.job = job;
  return write_text(fs::path(submission_dir(out_dir, s.number)) / "submission.json", submission_json(s), why);
}

std::vector<TaskState> task_states(const std::string& out_dir, const SlurmSubmission& s, const std::vector<Run>& runs,
                                   const std::set<std::string>& done_ids) {
  std::vector<TaskState> out;
  const fs::path dir = fs::absolute(submission_dir(out_dir, s.number)).lexically_normal();
  for (int k = 0; k < s.tasks; ++k) {
    TaskState t;
    t.task = k;
    t.log = (dir / ("task-" + std::to_string(k) + ".log")).string();
    std::ifstream f(dir / ("task-" + std::to_string(k) + ".exit"));
    int code = 0;
    if (f >> code) t.exit = code;
    const std::size_t first = static_cast<std::size_t>(k) * static_cast<std::size_t>(s.runs_per_task);
    for (std::size_t i = first; i < runs.size() && i < first + static_cast<std::size_t>(s.runs_per_task); ++i) {
      ++t.runs;
      if (done_ids.count(runs[i].id) == 0) ++t.missing;
    }
    out.push_back(t);
  }
  return out;
}

std::string failed_task_line(const SlurmSubmission& s, const TaskState& t) {
  std::string line = "task " + std::to_string(t.task) + " (Slurm job " + (s.job.empty() ? "?" : s.job) + "_" +
                     std::to_string(t.task) + "): ";
  if (!t.exit) line += "no exit recorded (cancelled before it started, killed, out of time, or its node failed)";
  else line += "exit " + std::to_string(*t.exit);
  line += "; " + std::to_string(t.missing) + " of its " + std::to_string(t.runs) + " runs have no result";
  std::error_code ec;
  line += "; log " + t.log + (fs::exists(t.log, ec) ? "" : " (none written)");
  return line;
}

ProgramOutput run_program(const std::vector<std::string>& argv) {
  ProgramOutput r;
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) {
    r.err = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  if (::pipe2(err, O_CLOEXEC) != 0) {
    r.err = std::string("pipe: ") + std::strerror(errno);
    ::close(out[0]);
    ::close(out[1]);
    return r;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err[1], 2);
  std::vector<std::string> args = argv;
  std::vector<char*> cargs;
  for (std::string& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = -1;
  const int e = ::posix_spawnp(&pid, cargs[0], &fa, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out[1]);
  ::close(err[1]);
  if (e != 0) {
    r.err = argv[0] + ": cannot run it: " + std::strerror(e);
    ::close(out[0]);
    ::close(err[0]);
    return r;
  }
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      const ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  for (const pollfd& p : fds)
    if (p.fd >= 0) ::close(p.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string parse_sbatch_job_id(const std::string& out) {
  std::string id;
  for (const char c : out) {
    if (c >= '0' && c <= '9') id += c;
    else break;
  }
  return id;
}

std::optional<bool> slurm_job_active(const std::string& job, std::string* why) {
  const ProgramOutput p = run_program({"squeue", "-h", "-j", job, "-t", "all", "-o", "%T"});
  if (p.status != 0) {
    if (p.err.find("Invalid job id") != std::string::npos) return false;  // forgotten: ended long ago
    std::string err = p.err;
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    if (why) *why = "squeue -j " + job + " failed (exit " + std::to_string(p.status) + "): " + err;
    return std::nullopt;
  }
  std::istringstream lines(p.out);
  std::string state;
  while (lines >> state)
    if (!final_state(state)) return true;
  return false;
}

std::optional<int> slurm_max_array_size() {
  const ProgramOutput p = run_program({"scontrol", "show", "config"});
  if (p.status != 0) return std::nullopt;
  std::istringstream lines(p.out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("MaxArraySize", 0) != 0) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) return std::nullopt;
    try {
      return std::stoi(line.substr(eq + 1));
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace hexplorer::campaign
