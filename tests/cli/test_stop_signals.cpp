// The apps' signal rule (include/hexplorer/cli/stop_signals.hpp), in child processes: the
// first SIGINT/SIGTERM asks for a stop (exit code 130/143), a second one removes the
// registered partial files and ends the process at once with 128 + that signal.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "temp_files.hpp"

namespace hexplorer::cli {
namespace {

namespace fs = std::filesystem;

/// Runs `child` in a fork; its exit status (or 1000 + signal if a signal killed it).
template <typename F>
int in_child(F&& child) {
  const pid_t pid = fork();
  if (pid == 0) _exit(child());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

TEST(StopSignals, TheFirstSignalAsksForAStopWithItsExitCode) {
  for (int sig : {SIGINT, SIGTERM}) {
    const int rc = in_child([sig] {
      StopSignals::install();
      if (StopSignals::requested()) return 2;
      raise(sig);
      if (!StopSignals::requested() || StopSignals::signal() != sig) return 3;
      return StopSignals::exit_code();
    });
    EXPECT_EQ(rc, 128 + sig) << sig;
  }
  EXPECT_EQ(128 + SIGINT, 130);
  EXPECT_EQ(128 + SIGTERM, 143);
}

TEST(StopSignals, ASecondSignalRemovesThePartialFilesAndExitsAtOnce) {
  const fs::path dir = hexplorer::test::fresh_temp_dir("hexplorer-signal", "partial");
  const fs::path out = dir / "walk.csv";
  const int rc = in_child([&] {
    StopSignals::install();
    OutputFile f;
    std::string why;
    if (!f.open(out.string(), "--telemetry", &why)) return 2;
    if (!f.write("t,phi\n0,0\n", &why)) return 3;
    std::fflush(f.stream());
    if (!fs::exists(f.writing_path())) return 4;
    raise(SIGINT);   // the first: a stop is requested, the run would close its files
    raise(SIGTERM);  // the second: abort now
    return 5;        // not reached
  });
  EXPECT_EQ(rc, 128 + SIGTERM);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hexplorer::cli
