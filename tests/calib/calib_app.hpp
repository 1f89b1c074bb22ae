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

/// hexplorer-calibrate, and hexplorer-sim, with `args` (scratch files in `dir`, removed after):
/// the exit status (run_app's), the standard output followed by the standard error in `out`.
inline int run(const std::vector<std::string>& args, std::string& out, const fs::path& dir) {
  return hexplorer::test::run_app(HEXPLORER_CALIBRATE_EXE, args, dir, out);
}
inline int run_sim(const std::vector<std::string>& args, std::string& out, const fs::path& dir) {
  return hexplorer::test::run_app(HEXPLORER_SIM_EXE, args, dir, out);
}

inline const std::string kModel = std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf";

}  // namespace calib_test
