// hexplorer-calibrate under SIGINT and SIGTERM (apps/hexplorer-calibrate/main.cpp,
// cli/stop_signals.hpp), as a child process reading its log from a FIFO: a signal while a log
// is read ends the run with 128 + the signal, says so, and writes nothing — no output, no
// temporary, no plot, and an output already there stays as it was — however much of the log
// had come (a log cut short by the signal is no log to fit).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <string>
#include <vector>

#include "app_runner.hpp"

namespace hexplorer::test {
namespace {

const std::string kCalibrate = HEXPLORER_CALIBRATE_APP;
const std::string kModel = std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf";

struct Case {
  std::string name;
  std::vector<std::string> args;  ///< {scratch}/log is the FIFO, {scratch}/out the output
  std::string head;               ///< the part of the log sent before the signal
  int signal;
};

std::string replace_scratch(std::string a, const fs::path& d) {
  const std::string tag = "{scratch}";
  if (a.rfind(tag, 0) == 0) a = d.string() + a.substr(tag.size());
  return a;
}

TEST(CalibrateAppSignals, ASignalWhileALogIsReadEndsWith128PlusItAndWritesNothing) {
  std::string geometry_rows = "t,leg,L1,L2,theta3,foot_x,foot_y,foot_z\n";
  for (int k = 0; k < 200; ++k)
    geometry_rows += std::to_string(0.01 * k) + ",1,0.2,0.2,0.1,0.3,-0.1,0.2\n";
  std::string pwm_rows = "t,leg,joint,pwm,count\n";
  for (int k = 0; k < 200; ++k) pwm_rows += std::to_string(0.01 * k) + ",2,L2,0.5," + std::to_string(10 * k) + "\n";
  const std::vector<Case> cases = {
      {"geometry, SIGTERM", {"geometry", "{scratch}/log", "--model", kModel, "-o", "{scratch}/out"}, geometry_rows,
       SIGTERM},
      {"geometry, SIGINT, the header only", {"geometry", "{scratch}/log", "--model", kModel, "-o", "{scratch}/out"},
       "t,leg,L1,L2,theta3,foot_x,foot_y,foot_z\n", SIGINT},
      {"pwm-map, SIGINT", {"pwm-map", "{scratch}/log", "-o", "{scratch}/out"}, pwm_rows, SIGINT},
      {"pwm-map, SIGTERM, nothing yet", {"pwm-map", "{scratch}/log", "-o", "{scratch}/out"}, "", SIGTERM},
  };
  for (const Case& c : cases) {
    for (bool existing : {false, true}) {
      TempDir d("calsig");
      ASSERT_EQ(mkfifo((d / "log").c_str(), 0600), 0);
      if (existing) std::ofstream(d / "out") << "the output of an earlier run\n";
      std::vector<std::string> args;
      for (const std::string& a : c.args) args.push_back(replace_scratch(a, d.dir));
      Child app(kCalibrate, args, d / ".stdout", d / ".stderr");
      ASSERT_TRUE(app.started());
      // The app has opened the FIFO once this open returns: its handlers are installed
      // (before any log is read), and it is reading.
      const int fd = ::open((d / "log").c_str(), O_WRONLY);
      ASSERT_GE(fd, 0);
      ASSERT_EQ(::write(fd, c.head.data(), c.head.size()), static_cast<ssize_t>(c.head.size()));
      app.signal(c.signal);  // pending before the end of the log can be seen
      ::close(fd);
      EXPECT_EQ(app.status(60.0), 128 + c.signal) << c.name << ": " << read_text(d / ".stderr");
      const std::string err = read_text(d / ".stderr");
      EXPECT_NE(err.find("hexplorer-calibrate: interrupted: nothing written"), std::string::npos) << c.name << ": " << err;
      std::vector<std::string> left;
      for (const auto& e : fs::directory_iterator(d.dir)) {
        const std::string n = e.path().filename().string();
        if (n != "log" && n != ".stdout" && n != ".stderr" && !(existing && n == "out")) left.push_back(n);
      }
      EXPECT_TRUE(left.empty()) << c.name << ": " << left.front();
      if (existing) {
        EXPECT_EQ(read_text(d / "out"), "the output of an earlier run\n") << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace hexplorer::test
