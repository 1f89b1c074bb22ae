// Heading changes through a stop at the gait's top speed on the physics, the two schedules of
// the heading-change campaign (docs/campaigns.md: sched-0077 and sched-0106, hexplorer-sim
// exactly as the campaign runs them: standing start, seed 1, 60 s) whose stops halted the walk
// on an L1 "count frozen while driven" before the encoder watch's breakaway band: a transfer
// screw creeping onto its target at 0.022–0.024 duty past its map's dead-zone edge stops,
// live, below its own breakaway (docs/tuning.md).  Each walk must end its minute without a
// halt or a fall, with S_M > 0 over the grounded feet and at least three of them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_runner.hpp"
#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;

struct Schedule {
  const char* name;
  const char* csv;  ///< t,vx,vz,wy,heave
};

void expect_walks_through_its_stop(const Schedule& sc) {
  const fs::path dir = hexplorer::test::fresh_temp_dir("hexplorer-bullet-stops", sc.name);
  { std::ofstream(dir / "commands.csv") << sc.csv; }
  const std::vector<std::string> args{"--backend=bullet", "--duration=60", "--commands=" + (dir / "commands.csv").string(),
                                      "--seed=1",          "--start=standing", "--report=" + (dir / "report.json").string(),
                                      "--quiet"};
  std::string out, err;
  const int status = hexplorer::test::run_app(HEXPLORER_SIM_APP, args, dir, out, err);
  const nlohmann::json r = nlohmann::json::parse(hexplorer::test::read_text(dir / "report.json"), nullptr, false);
  ASSERT_TRUE(r.is_object()) << sc.name << " (status " << status << ")\n" << err;
  EXPECT_EQ(status, 0) << sc.name << ": " << err;
  EXPECT_FALSE(r.value("halted", true)) << sc.name << ": " << r.value("halt_reason", std::string());
  EXPECT_FALSE(r.value("fell", true)) << sc.name;
  EXPECT_GT(r.value("min_ground_stability_margin", 0.0), 0.0) << sc.name;
  EXPECT_GE(r.value("min_grounded_legs", 0), 3) << sc.name;
  std::printf("%s: %.1f s, min S_M %.3f on >= %d grounded feet%s\n", sc.name, r.value("duration_s", 0.0),
              r.value("min_ground_stability_margin", 0.0), r.value("min_grounded_legs", 0),
              r.value("halted", false) ? "  halted" : "");
}

TEST(BulletStops, AHeadingChangeThroughAStopAtTheGaitsTopSpeedWalksItsMinute) {
  // sched-0077: crab 135° at 5 cm/s, forward at 5 cm/s, a 15 s stop, crab 135° again.
  expect_walks_through_its_stop({"crab135-forward-stop",
                                 "t,vx,vz,wy,heave\n0,-0.035355,0.035355,0,0\n15,0.05,0,0,0\n30,0,0,0,0\n"
                                 "45,-0.035355,0.035355,0,0\n"});
  // sched-0106: crab −45° at 5 cm/s, crab 45°, a 15 s stop, crab −45° again.
  expect_walks_through_its_stop({"crab315-crab45-stop",
                                 "t,vx,vz,wy,heave\n0,0.035355,-0.035355,0,0\n15,0.035355,0.035355,0,0\n"
                                 "30,0,0,0,0\n45,0.035355,-0.035355,0,0\n"});
}

}  // namespace
