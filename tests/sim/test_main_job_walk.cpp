// The README's main job over seeds and worlds: hexplorer-sim's 60 s scripted walk
// (examples/scripted_walk.csv: forward, crab, turn in place, translation with rotation, an
// abrupt heading change) on Bullet's defaults, as scripts/main-job.sh runs it, on seeds 1–32,
// each in the default world and with gravity and foot friction 1 % lower and higher.  Each run
// must be clean by the campaigns' clean rule (campaign::classify: no halt, no fall, S_M > 0,
// three feet down, mean support slip ≤ 2 mm a step), travel the documented distance and turn
// what the script asks, within ±10 %.  One run a test (label slow: 160 runs of ≈ 2 s of CPU
// and 5–6 s of wall time each; docs/campaigns.md, "The campaigns as tests").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <ostream>
#include <vector>

#include "hexplorer/bullet/bullet_world.hpp"
#include "hexplorer/campaign/results.hpp"
#include "hexplorer/campaign/summary.hpp"
#include "hexplorer/sim/command_schedule.hpp"
#include "app_runner.hpp"
#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hexplorer;

/// The distance the walk travels on the defaults (`distance_m`, the body's path length)
/// and the yaw it turns (`rotation_rad`), over the 160 walks below: docs/simulation.md,
/// "Where it does not walk yet".  The turn at 0.15 rad/s comes out short of the script's
/// (its feet unload at lift-off, which the speed governor pays for).
constexpr double kDocumentedDistanceLo = 1.42, kDocumentedDistanceHi = 1.62;  // [m]
constexpr double kDocumentedRotationLo = 1.26, kDocumentedRotationHi = 1.89;  // [rad]
constexpr double kTolerance = 0.10;

const std::string kScript = std::string(HEXPLORER_SOURCE_DIR) + "/examples/scripted_walk.csv";

/// ∫|ω_y| dt of the script over the walk's 60 s [rad]: what `rotation_rad` (total |yaw|
/// turned) may come to at most, within the tolerance.
double asked_rotation(double duration) {
  sim::CommandSchedule s;
  std::string why;
  if (!sim::CommandSchedule::load_csv(kScript, s, &why)) {
    ADD_FAILURE() << why;
    return 0.0;
  }
  double turned = 0.0;
  const auto& rows = s.samples();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double end = k + 1 < rows.size() ? rows[k + 1].t : duration;
    turned += std::abs(rows[k].I.wy) * (end - rows[k].t);
  }
  return turned;
}

enum class World { kDefault, kGravityLow, kGravityHigh, kFrictionLow, kFrictionHigh };

std::string world_name(World w) {
  switch (w) {
    case World::kDefault: return "DefaultWorld";
    case World::kGravityLow: return "Gravity1PercentLower";
    case World::kGravityHigh: return "Gravity1PercentHigher";
    case World::kFrictionLow: return "Friction1PercentLower";
    case World::kFrictionHigh: return "Friction1PercentHigher";
  }
  return "?";
}

/// hexplorer-sim's world options for `w`: ±1 % of Bullet's default gravity and foot friction.
std::vector<std::string> world_options(World w) {
  const bullet::BulletWorldConfig d;
  const auto option = [](const char* name, double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", value);
    return std::vector<std::string>{name, buf};
  };
  switch (w) {
    case World::kDefault: break;
    case World::kGravityLow: return option("--gravity", 0.99 * d.gravity);
    case World::kGravityHigh: return option("--gravity", 1.01 * d.gravity);
    case World::kFrictionLow: return option("--friction", 0.99 * d.foot_friction);
    case World::kFrictionHigh: return option("--friction", 1.01 * d.foot_friction);
  }
  return {};
}

struct Walk {
  int seed;
  World world;
};

/// The run's name in ctest (gtest_discover_tests puts the printed parameter in it).
void PrintTo(const Walk& w, std::ostream* os) { *os << "Seed" << w.seed << "_" << world_name(w.world); }

std::vector<Walk> walks() {
  std::vector<Walk> out;
  for (int seed = 1; seed <= 32; ++seed)
    for (World w : {World::kDefault, World::kGravityLow, World::kGravityHigh, World::kFrictionLow, World::kFrictionHigh})
      out.push_back({seed, w});
  return out;
}

class MainJobWalk : public ::testing::TestWithParam<Walk> {};

TEST_P(MainJobWalk, IsCleanAndTravelsAndTurnsItsDocumentedFigures) {
  const auto [seed, world] = GetParam();
  const fs::path dir = test::fresh_temp_dir("hexplorer-main-job-walk", std::to_string(seed) + world_name(world));
  std::vector<std::string> args{"--commands", kScript, "--duration", "60", "--seed", std::to_string(seed)};
  const std::vector<std::string> world_args = world_options(world);
  args.insert(args.end(), world_args.begin(), world_args.end());
  args.insert(args.end(), {"--report", (dir / "report.json").string(), "--quiet"});
  std::string cmd = HEXPLORER_SIM_APP;
  for (const std::string& a : args) cmd += " " + a;
  std::string out, err;
  const int status = test::run_app(HEXPLORER_SIM_APP, args, dir, out, err);
  ASSERT_TRUE(status >= 0 && status < 1000) << cmd << "\n" << err;

  campaign::Result r;
  r.id = "seed " + std::to_string(seed) + ", " + world_name(world);
  r.run.backend = "bullet";
  r.exit.value = status;
  r.report_json = test::read_text(dir / "report.json");
  r.report = campaign::report_facts(r.report_json);
  ASSERT_TRUE(r.report.present) << cmd << "\n" << err;
  std::string why;
  EXPECT_STREQ(campaign::outcome_name(campaign::classify(r, &why)), "clean") << r.id << ": " << why << "\n" << cmd;

  ASSERT_TRUE(r.report.distance_m && r.report.rotation_rad);
  EXPECT_GE(*r.report.distance_m, (1.0 - kTolerance) * kDocumentedDistanceLo) << r.id;
  EXPECT_LE(*r.report.distance_m, (1.0 + kTolerance) * kDocumentedDistanceHi) << r.id;
  const double asked = asked_rotation(60.0);
  EXPECT_GE(*r.report.rotation_rad, (1.0 - kTolerance) * kDocumentedRotationLo) << r.id;
  EXPECT_LE(*r.report.rotation_rad, std::min((1.0 + kTolerance) * kDocumentedRotationHi, asked * (1.0 + kTolerance)))
      << r.id;
  std::printf("%s: %s, %.3f m, %.3f rad (asked %.3f), min S_M %.3f, min feet %d, mean slip %.2f mm\n", r.id.c_str(),
              why.empty() ? "clean" : why.c_str(), *r.report.distance_m, *r.report.rotation_rad, asked,
              r.report.min_stability_margin.value_or(std::nan("")), r.report.min_support_legs.value_or(-1),
              1e3 * r.report.mean_support_slip_m.value_or(std::nan("")));
}

INSTANTIATE_TEST_SUITE_P(SeedsAndWorlds, MainJobWalk, ::testing::ValuesIn(walks()));

}  // namespace
