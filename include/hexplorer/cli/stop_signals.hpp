#pragma once
/// \file stop_signals.hpp
/// The apps' rule for SIGINT and SIGTERM (compiled: target hexplorer::cli,
/// src/cli/stop_signals.cpp):
///  - the first signal asks the run to stop: `requested()` turns true and stays true; the
///    app stops at its next tick, closes its outputs whole (telemetry in whole lines, the
///    report saying `"interrupted": true` and the time reached, the video finalized up to
///    the last frame) and exits with `exit_code()` (128 + the signal: 130 for SIGINT, 143
///    for SIGTERM);
///  - a second signal ends the process at once: every registered temporary output file
///    (OutputFile's `.partial` files) is removed first, then the process exits with
///    128 + that signal, without unwinding.
/// The handler is async-signal-safe: it sets a flag, or unlinks fixed buffers and _exits.
#include <csignal>
#include <string>

namespace hexplorer::cli {

class StopSignals {
 public:
  /// Installs the handlers for SIGINT and SIGTERM (once per process; again is harmless).
  static void install();
  /// True once a stop was asked for (also readable from a signal handler's point of view:
  /// it is a lock-free atomic flag).
  static bool requested() noexcept;
  /// The signal that asked for the stop (0 if none).
  static int signal() noexcept;
  /// 128 + signal() (0 if none): the exit status of an interrupted run.
  static int exit_code() noexcept;
  /// Registers a temporary file to remove on the second signal; the slot to release, or
  /// −1 when all slots are taken (the file is then merely not removed on abort).
  static int register_temporary(const std::string& path) noexcept;
  static void release_temporary(int slot) noexcept;
  /// Tests: forget a request (the handlers stay installed).
  static void reset_for_test() noexcept;
};

}  // namespace hexplorer::cli
