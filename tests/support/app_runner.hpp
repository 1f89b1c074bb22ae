#pragma once
// Running an app of this build as a user would: a child process with its own argv (no
// shell), its standard output and error captured in files, its exit status or the signal
// that ended it, and a bound on how long it may take.
#include <fcntl.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "temp_files.hpp"

extern char** environ;

namespace hexplorer::test {

namespace fs = std::filesystem;

/// A fresh directory under the temporary folder (fresh_temp_dir: removed when the program
/// ends, kept if a test failed).
struct TempDir {
  fs::path dir;
  explicit TempDir(const std::string& tag) : dir(fresh_temp_dir("hexplorer-app", tag)) {}
  fs::path operator/(const std::string& name) const { return dir / name; }
};

/// The files in `dir` whose names end in `suffix`.
inline std::vector<std::string> files_ending(const fs::path& dir, const std::string& suffix) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path().string());
  }
  return out;
}

/// A started app.  `status()` waits for it.
class Child {
 public:
  /// Starts `exe` with `args`, stdout to `out`, stderr to `err` (files).
  Child(const std::string& exe, const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      int st = 0;
      waitpid(pid_, &st, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  void signal(int sig) const { kill(pid_, sig); }
  /// Sends `sig` to the process's main thread only (tgkill).  A standard signal sent while
  /// the same one is pending merges with it, unless one is thread-directed and the other
  /// process-directed: they wait in different queues, and both are delivered.
  void signal_main_thread(int sig) const { syscall(SYS_tgkill, pid_, pid_, sig); }
  /// Stops the process (SIGSTOP) and waits until it is stopped: what is sent meanwhile stays
  /// pending until `resume()`.
  bool stop() const {
    kill(pid_, SIGSTOP);
    int st = 0;
    return waitpid(pid_, &st, WUNTRACED) == pid_ && WIFSTOPPED(st);
  }
  void resume() const { kill(pid_, SIGCONT); }
  /// Its exit status, 1000 + the signal that killed it, or −1 if it did not end within
  /// `timeout_s` (it is killed then).
  int status(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int st = 0;
    for (;;) {
      const pid_t r = waitpid(pid_, &st, WNOHANG);
      if (r == pid_) break;
      if (r < 0) return -1;
      if (std::chrono::steady_clock::now() > end) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &st, 0);
        done_ = true;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    done_ = true;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + WTERMSIG(st);
  }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
};

/// Runs an app to its end (at most `timeout_s`); its status as Child::status, with its
/// standard output and error.
inline int run_app(const std::string& exe, const std::vector<std::string>& args, const fs::path& scratch,
                   std::string& out, std::string& err, double timeout_s = 300.0) {
  const fs::path o = scratch / ".stdout", e = scratch / ".stderr";
  int rc = -1;
  {
    Child c(exe, args, o, e);
    rc = c.started() ? c.status(timeout_s) : -1;
  }
  out = read_text(o);
  err = read_text(e);
  fs::remove(o);
  fs::remove(e);
  return rc;
}

/// run_app with its standard output followed by its standard error in `out` (the tests that
/// look for a message wherever the app printed it).
inline int run_app(const std::string& exe, const std::vector<std::string>& args, const fs::path& scratch,
                   std::string& out, double timeout_s = 300.0) {
  std::string err;
  const int rc = run_app(exe, args, scratch, out, err, timeout_s);
  out += err;
  return rc;
}

}  // namespace hexplorer::test
