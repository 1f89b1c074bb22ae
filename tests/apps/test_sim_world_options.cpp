// hexplorer-sim's world and start options (sim/world.hpp, run_options.hpp) through the real
// binary: --payload KG:X:Z and --sensor-noise JITTER[:BOUNCE_MS] are accepted exactly in
// their stated forms and ranges, else refused with exit 2 and the option's name; a backend
// refuses what it cannot honour, naming the option and the backend; the report's `world`
// says the settings the run used (its defaults where none was given).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_runner.hpp"

namespace hexplorer::test {
namespace {

const std::string kSim = HEXPLORER_SIM_APP;

struct Case {
  std::string arg;
  bool ok;
};

void expect_cases(const std::vector<std::string>& base, const std::vector<Case>& cases, const fs::path& dir) {
  for (const Case& c : cases) {
    std::vector<std::string> args = base;
    args.push_back(c.arg);
    std::string out, err;
    const int rc = run_app(kSim, args, dir, out, err);
    const std::string name = c.arg.substr(0, c.arg.find('='));
    if (c.ok) {
      EXPECT_EQ(rc, 0) << c.arg << ": " << err;
    } else {
      EXPECT_EQ(rc, 2) << c.arg << ": " << err;
      EXPECT_NE(err.find(name), std::string::npos) << c.arg << ": " << err;
    }
  }
}

TEST(SimWorldOptions, PayloadAndSensorNoiseFormatsAreCheckedWithTheirOptionsName) {
  TempDir d("world_formats");
  const std::vector<std::string> bullet = {"--backend", "bullet", "--duration", "1", "--check"};
  expect_cases(bullet,
               {
                   {"--payload=0:0:0", true},        {"--payload=5:0.1:0", true},      {"--payload=1.5:0.06:-0.07", true},
                   {"--payload=5.01:0:0", false},    {"--payload=-0.1:0:0", false},    {"--payload=1:0.08:0.08", false},
                   {"--payload=1:0.11:0", false},    {"--payload=1:0", false},         {"--payload=1:0:0:0", false},
                   {"--payload=nan:0:0", false},     {"--payload=1:inf:0", false},     {"--payload=1::0", false},
                   {"--payload=", false},            {"--payload=a:b:c", false},       {"--sensor-noise=0", true},
                   {"--sensor-noise=1", true},       {"--sensor-noise=1:30", true},    {"--sensor-noise=0.2:0.5", true},
                   {"--sensor-noise=1.01", false},   {"--sensor-noise=-1", false},     {"--sensor-noise=inf", false},
                   {"--sensor-noise=1:31", false},   {"--sensor-noise=1:-1", false},   {"--sensor-noise=1:nan", false},
                   {"--sensor-noise=1:2:3", false},  {"--sensor-noise=", false},       {"--sensor-noise=:5", false},
                   {"--start=standing", true},       {"--start=bringup", true},        {"--start=bring-up", false},
                   {"--start=", false},              {"--payload=0x1:0:0", false},     {"--payload= 1:0:0", false},
                   {"--sensor-noise=0.5:1e1", true},
               },
               d.dir);
}

TEST(SimWorldOptions, ABackendRefusesWhatItCannotHonourNamingTheOptionAndItself) {
  TempDir d("world_backends");
  const std::vector<std::string> ground = {"--friction=0.5", "--mass-scale=1.1", "--payload=1:0:0", "--gravity=9.5"};
  const std::vector<std::string> drives = {"--drive-spread=0.5", "--sensor-noise=0.5:5"};
  for (const std::string backend : {"kinematic", "plant", "bullet"}) {
    for (const std::string& arg : ground) {
      std::string out, err;
      const int rc = run_app(kSim, {"--backend", backend, "--duration", "1", "--check", arg}, d.dir, out, err);
      const std::string name = arg.substr(0, arg.find('='));
      if (backend == "bullet") {
        EXPECT_EQ(rc, 0) << arg << ": " << err;
      } else {
        EXPECT_EQ(rc, 2) << backend << " " << arg;
        EXPECT_NE(err.find(name + ": the " + backend + " backend cannot honour it"), std::string::npos) << err;
        EXPECT_NE(err.find("--backend bullet"), std::string::npos) << err;
      }
    }
    for (const std::string& arg : drives) {
      std::string out, err;
      const int rc = run_app(kSim, {"--backend", backend, "--duration", "1", "--check", arg}, d.dir, out, err);
      if (backend != "kinematic") {
        EXPECT_EQ(rc, 0) << backend << " " << arg << ": " << err;
      } else {
        EXPECT_EQ(rc, 2) << arg;
        EXPECT_NE(err.find(arg.substr(0, arg.find('=')) + ": the kinematic backend cannot honour it"),
                  std::string::npos) << err;
      }
    }
  }
  std::string out, err;
  EXPECT_EQ(run_app(kSim, {"--record-log", (d / "l.csv").string(), "--check", "--start=standing"}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--start: not with --record-log"), std::string::npos) << err;
}

TEST(SimWorldOptions, TheReportSaysTheWorldTheRunUsed) {
  TempDir d("world_report");
  std::string out, err;
  // Standing starts: a second of simulated walk each.
  ASSERT_EQ(run_app(kSim, {"--backend", "bullet", "--start", "standing", "--duration", "0.5", "--friction", "0.55",
                           "--payload", "1.25:0.02:-0.03", "--sensor-noise", "0.25:10", "--report",
                           (d / "b.json").string(), "--quiet"},
                    d.dir, out, err, 300.0),
            0)
      << err;
  const nlohmann::json b = nlohmann::json::parse(read_text(d / "b.json"))["world"];
  EXPECT_EQ(b["friction"], 0.55);
  EXPECT_EQ(b["mass_scale"], 1.0);  // the defaults where none was given
  EXPECT_EQ(b["payload"], nlohmann::json::parse("[1.25,0.02,-0.03]"));
  EXPECT_EQ(b["drive_spread"], 1.0);
  EXPECT_EQ(b["sensor_noise"], nlohmann::json::parse("[0.25,10]"));
  EXPECT_EQ(b["gravity"], 9.81);
  EXPECT_EQ(b["start"], "standing");
  ASSERT_EQ(run_app(kSim, {"--backend", "plant", "--start", "standing", "--duration", "0.5", "--drive-spread", "0",
                           "--report", (d / "p.json").string(), "--quiet"},
                    d.dir, out, err, 300.0),
            0)
      << err;
  const nlohmann::json p = nlohmann::json::parse(read_text(d / "p.json"))["world"];
  EXPECT_TRUE(p["friction"].is_null() && p["mass_scale"].is_null() && p["payload"].is_null() && p["gravity"].is_null())
      << p.dump();
  EXPECT_EQ(p["drive_spread"], 0.0);
  EXPECT_EQ(p["sensor_noise"], nlohmann::json::parse("[0,0]"));
  EXPECT_EQ(p["start"], "standing");
  ASSERT_EQ(run_app(kSim, {"--backend", "kinematic", "--duration", "0.5", "--report", (d / "k.json").string(),
                           "--quiet"},
                    d.dir, out, err),
            0)
      << err;
  const nlohmann::json k = nlohmann::json::parse(read_text(d / "k.json"))["world"];
  EXPECT_TRUE(k["drive_spread"].is_null() && k["friction"].is_null()) << k.dump();
  EXPECT_EQ(k["start"], "bringup");
}

}  // namespace
}  // namespace hexplorer::test
