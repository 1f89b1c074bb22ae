#pragma once
// Running hexplorer-calibrate and hexplorer-sim from the app tests: a scratch directory, file
// helpers, and the exit status with the captured stdout+stderr.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "temp_files.hpp"

namespace calib_test {

namespace fs = std::filesystem;

inline fs::path temp_dir(const char* name) { return hexplorer::test::fresh_temp_dir("hexplorer-calib", name); }

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

inline std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Runs `exe args`; returns the exit status, stdout+stderr in `out` (kept in dir/`capture`).
inline int run_exe(const char* exe, const std::string& args, std::string& out, const fs::path& dir,
                   const char* capture) {
  const fs::path log = dir / capture;
  const std::string cmd = std::string(exe) + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  out = read(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// hexplorer-calibrate, and hexplorer-sim.
inline int run(const std::string& args, std::string& out, const fs::path& dir) {
  return run_exe(HEXPLORER_CALIBRATE_EXE, args, out, dir, "app.out");
}
inline int run_sim(const std::string& args, std::string& out, const fs::path& dir) {
  return run_exe(HEXPLORER_SIM_EXE, args, out, dir, "sim.out");
}

inline const std::string kModel = std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf";

}  // namespace calib_test
