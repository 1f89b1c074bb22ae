#include "hexplorer/campaign/runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>

#include "hexplorer/campaign/command_line.hpp"
#include "json_text.hpp"

namespace hexplorer::campaign {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string errno_text() { return std::strerror(errno); }

struct Descriptor {
  explicit Descriptor(int f) : fd(f) {}
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int fd;
};

/// A run's process and what it needs until it is reaped.
struct Child {
  const Run* run = nullptr;
  pid_t pid = -1;
  Clock::time_point started;
  bool timed_out = false;
  bool killed = false;
  Clock::time_point kill_at;
};

/// Everything the forked child touches, made before fork (the child only makes system calls).
struct Launch {
  std::string program, dir;
  std::vector<std::string> args;
  std::vector<char*> argv;
  int out = -1, err = -1, in = -1;
  ~Launch() {
    for (int fd : {out, err, in})
      if (fd >= 0) ::close(fd);
  }
};

bool write_file(const fs::path& p, const std::string& text, std::string* why) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) {
    if (why) *why = p.string() + ": cannot write: " + errno_text();
    return false;
  }
  return true;
}

bool write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return std::string();
  return buf;
}

void sleep_ms(long ms) {
  timespec ts{0, ms * 1000000L};
  ::nanosleep(&ts, nullptr);  // a signal ends it early: the loop then sees the stop
}

/// Prepares `run`'s folder and its process's arguments; false with the reason.
bool prepare(const Run& run, const RunnerOptions& o, const std::string& sim, Launch& l, std::string* why) {
  const fs::path dir = fs::path(o.out_dir) / run.id;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    if (why) *why = dir.string() + ": cannot make the run's folder: " + ec.message();
    return false;
  }
  // What an earlier, unfinished attempt left would be taken for this run's output.
  for (const char* f : {files::kCommand, files::kCommands, files::kReport, files::kTelemetry, files::kStdout,
                        files::kStderr})
    fs::remove(dir / f, ec);
  l.program = sim;
  l.dir = dir.string();
  l.args = sim_arguments(run, o.telemetry);
  if (!write_file(dir / files::kCommand, shell_line(sim, l.args) + "\n", why)) return false;
  if (run.schedule && !write_file(dir / files::kCommands, commands_csv(run), why)) return false;
  l.argv.push_back(l.program.data());
  for (std::string& a : l.args) l.argv.push_back(a.data());
  l.argv.push_back(nullptr);
  const int flags = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
  l.out = ::open((dir / files::kStdout).c_str(), flags, 0644);
  l.err = ::open((dir / files::kStderr).c_str(), flags, 0644);
  l.in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (l.out < 0 || l.err < 0 || l.in < 0) {
    if (why) *why = dir.string() + ": cannot open the run's output files: " + errno_text();
    return false;
  }
  return true;
}

/// fork + exec; the child never returns.  -1 with the reason when fork fails.
pid_t start(const Launch& l, std::string* why) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    if (why) *why = "fork: " + errno_text();
    return -1;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the campaign ended before prctl took hold
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    if (::dup2(l.in, 0) < 0 || ::dup2(l.out, 1) < 0 || ::dup2(l.err, 2) < 0) ::_exit(127);
    ::close_range(3, ~0U, 0);
    if (::chdir(l.dir.c_str()) != 0) {
      const char msg[] = "hexplorer-campaign: cannot enter the run's folder\n";
      [[maybe_unused]] const ssize_t n = ::write(2, msg, sizeof msg - 1);
      ::_exit(127);
    }
    ::execv(l.program.c_str(), l.argv.data());
    const char msg[] = "hexplorer-campaign: cannot execute the simulation: ";
    [[maybe_unused]] ssize_t n = ::write(2, msg, sizeof msg - 1);
    const char* e = std::strerror(errno);
    n = ::write(2, e, std::strlen(e));
    n = ::write(2, "\n", 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: a signal to the group must find it from the start
  return pid;
}

/// A run that a stop signal reached along with the campaign: the one exit statuses a
/// SIGINT or SIGTERM gives (hexplorer-sim's cli::StopSignals exits 130 or 143, another
/// program may die of the signal).
bool ended_by_stop_signal(int status) {
  if (WIFSIGNALED(status)) return WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM;
  return WIFEXITED(status) && (WEXITSTATUS(status) == 128 + SIGINT || WEXITSTATUS(status) == 128 + SIGTERM);
}

Result collect(const Child& c, int status, const rusage& ru, const RunnerOptions& o, const std::string& sim) {
  const Run& run = *c.run;
  Result r;
  r.id = run.id;
  r.run = run;
  if (c.timed_out) r.exit = {Exit::Kind::kTimeout, 0};
  else if (WIFSIGNALED(status)) r.exit = {Exit::Kind::kSignal, WTERMSIG(status)};
  else r.exit = {Exit::Kind::kCode, WEXITSTATUS(status)};
  r.wall_s = std::chrono::duration<double>(Clock::now() - c.started).count();
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  r.cpu_s = seconds(ru.ru_utime) + seconds(ru.ru_stime);
  r.dir = run.id;
  r.command = shell_line(sim, sim_arguments(run, o.telemetry));
  r.host = host_name();
  const fs::path dir = fs::path(o.out_dir) / run.id;
  std::error_code ec;
  const std::pair<const char*, const char*> named[] = {{"command", files::kCommand}, {"commands", files::kCommands},
                                                       {"report", files::kReport},   {"telemetry", files::kTelemetry},
                                                       {"stdout", files::kStdout},   {"stderr", files::kStderr}};
  for (const auto& [name, file] : named)
    if (fs::exists(dir / file, ec)) r.files.emplace_back(name, run.id + "/" + file);
  if (fs::exists(dir / files::kReport, ec)) {
    std::string text, err;
    nlohmann::ordered_json j;
    if (!read_text_file((dir / files::kReport).string(), text, &err)) r.report_error = err;
    else if (!parse_json(text, j, &err)) r.report_error = std::string(files::kReport) + " is not JSON: " + err;
    else if (!j.is_object()) r.report_error = std::string(files::kReport) + " is not a JSON object";
    else r.report_json = j.dump();
  }
  r.report = report_facts(r.report_json);
  return r;
}

}  // namespace

bool run_campaign(const std::vector<Run>& runs, const RunnerOptions& o, const RunnerHooks& hooks,
                  RunnerSummary& summary, std::string* why) {
  summary = RunnerSummary{};
  const auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::error_code ec;
  // The children work in their own folders: the program is named absolutely.
  const std::string sim = fs::absolute(o.sim, ec).lexically_normal().string();
  if (ec || ::access(sim.c_str(), X_OK) != 0) return fail(o.sim + ": not an executable file (--sim)");
  if (o.jobs < 1) return fail("--jobs must be at least 1");
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) return fail(o.out_dir + ": cannot make the campaign folder: " + ec.message());

  std::vector<Result> done;
  std::string err;
  if (!load_results(o.results_path, done, &summary.torn_bytes, &err)) return fail(err);
  if (summary.torn_bytes > 0) {
    const auto size = fs::file_size(o.results_path, ec);
    if (ec || ::truncate(o.results_path.c_str(), static_cast<off_t>(size - summary.torn_bytes)) != 0)
      return fail(o.results_path + ": cannot cut off its torn last line: " + errno_text());
  }
  std::map<std::string, const Result*> by_id;
  for (const Result& r : done) by_id.emplace(r.id, &r);
  std::deque<const Run*> queue;
  for (const Run& r : runs) {
    const auto it = by_id.find(r.id);
    if (it == by_id.end()) {
      queue.push_back(&r);
      continue;
    }
    ++summary.skipped;
    if (!(it->second->run == r)) summary.changed.push_back(r.id);
  }
  if (hooks.planned) hooks.planned(static_cast<int>(queue.size()), summary.skipped);
  if (queue.empty()) return true;

  const Descriptor results(::open(o.results_path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644));
  if (results.fd < 0) return fail(o.results_path + ": cannot open for appending: " + errno_text());

  std::vector<Child> running;
  std::string failure;
  const auto stop_asked = [&] { return hooks.stop && hooks.stop(); };
  while (!queue.empty() || !running.empty()) {
    if (!queue.empty() && (stop_asked() || !failure.empty())) {
      summary.stopped = true;
      queue.clear();
    }
    while (!queue.empty() && static_cast<int>(running.size()) < o.jobs) {
      const Run* run = queue.front();
      queue.pop_front();
      Launch l;
      if (!prepare(*run, o, sim, l, &err)) {
        failure = err;
        break;
      }
      Child c;
      c.run = run;
      c.started = Clock::now();
      c.pid = start(l, &err);
      if (c.pid < 0) {
        failure = err;
        break;
      }
      running.push_back(c);
      ++summary.launched;
      if (hooks.started) hooks.started(*run);
    }
    bool reaped = false;
    for (std::size_t k = 0; k < running.size();) {
      Child& c = running[k];
      int status = 0;
      rusage ru{};
      const pid_t p = ::wait4(c.pid, &status, WNOHANG, &ru);
      if (p == c.pid) {
        if (c.timed_out) ::kill(-c.pid, SIGKILL);  // what the run started and left behind
        // A batch system stops a job by signalling all its processes at once (scancel, the
        // job's time limit): a run the campaign's own stop signal came with was cut short
        // from outside, not by what it simulated, so it gets no result and runs again on
        // resume.  The signals are sent one process after the other: a run that ends so
        // before the campaign has seen its own gets 50 ms for it to arrive.
        if (!c.timed_out && ended_by_stop_signal(status)) {
          bool stopped = stop_asked();
          if (!stopped) {
            sleep_ms(50);
            stopped = stop_asked();
          }
          if (stopped) {
            ++summary.interrupted;
            if (hooks.interrupted) hooks.interrupted(*c.run);
            running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
            reaped = true;
            continue;
          }
        }
        const Result r = collect(c, status, ru, o, sim);
        if (!write_all(results.fd, result_to_json(r) + "\n") && failure.empty())
          failure = o.results_path + ": cannot append a result: " + errno_text();
        else ++summary.finished;
        if (hooks.finished) hooks.finished(r);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        reaped = true;
        continue;
      }
      const Clock::time_point now = Clock::now();
      if (!c.timed_out && o.time_limit_s > 0.0 &&
          now - c.started >= std::chrono::duration<double>(o.time_limit_s)) {
        c.timed_out = true;
        c.kill_at = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.kill_grace_s));
        ::kill(-c.pid, SIGTERM);
      } else if (c.timed_out && !c.killed && now >= c.kill_at) {
        c.killed = true;
        ::kill(-c.pid, SIGKILL);
      }
      ++k;
    }
    if (hooks.tick) hooks.tick();
    if (!reaped && !running.empty()) sleep_ms(10);
  }
  if (!failure.empty()) return fail(failure);
  return true;
}

}  // namespace hexplorer::campaign
