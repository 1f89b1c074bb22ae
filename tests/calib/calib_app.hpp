#pragma once
// Running hexplorer-calibrate and hexplorer-sim from the app tests: a scratch directory, file
// helpers, and the exit status with the captured stdout+stderr.  The apps run through
// hexplorer::test::run_app (tests/support/app_runner.hpp): their own argv, no shell.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app_runner.hpp"
#include "temp_files.hpp"

namespace calib_test {

namespace fs = std::filesystem;

inline fs::path temp_dir(const char* name) { return hexplorer::test::fresh_temp_dir("hexplorer-calib", name); }

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

inline std::string read(const fs::path& p) { return hexplorer::test::slurp(p); }

/// Runs `exe` with `args` (scratch files in `dir`, removed after); returns its exit status
/// (1000 + a signal that ended it, -1 if it did not start or end), its stdout followed by its
/// stderr in `out`.
inline int run_exe(const char* exe, const std::vector<std::string>& args, std::string& out, const fs::path& dir) {
  std::string err;
  const int rc = hexplorer::test::run_app(exe, args, dir, out, err);
  out += err;
  return rc;
}

/// hexplorer-calibrate, and hexplorer-sim.
inline int run(const std::vector<std::string>& args, std::string& out, const fs::path& dir) {
  return run_exe(HEXPLORER_CALIBRATE_EXE, args, out, dir);
}
inline int run_sim(const std::vector<std::string>& args, std::string& out, const fs::path& dir) {
  return run_exe(HEXPLORER_SIM_EXE, args, out, dir);
}

inline const std::string kModel = std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf";

}  // namespace calib_test
