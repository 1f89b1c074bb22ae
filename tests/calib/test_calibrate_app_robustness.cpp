// hexplorer-calibrate on the logs a careless user gives: feet all the same point, in
// millimetres or random; an encoder jump of millions of counts; a run without the fast PWM
// levels.  Each: exit status 1, the reason on stderr, and no output (no file at the output
// path, no temporary, no plot).  A log above the fit's ceiling is fitted on an evenly spaced
// subset, with a note.
#include <random>

#include <gtest/gtest.h>

#include "calib_app.hpp"
#include "calib_fixtures.hpp"

using namespace hexplorer;
using namespace calib_test;

namespace {

/// Nothing but the test's input logs is left in `d` (run_app removes its capture of the app's
/// output).
std::vector<std::string> written(const fs::path& d) {
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().extension() != ".csv") left.push_back(e.path().filename().string());
  return left;
}

std::vector<calib::GeometrySample> good_geometry(std::uint64_t seed) {
  const RobotModel nominal = load_nominal();
  std::mt19937_64 rng(seed);
  const LegTruth t = perturb(nominal.legs[0], rng);
  GeometryLogSpec spec;
  spec.samples = 1000;
  return geometry_log(nominal.legs[0], t, 1, rng, spec);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(CalibrateAppRobustness, GeometryThatDoesNotFitWritesNothing) {
  const fs::path d = temp_dir("geo-bad");
  const auto good = good_geometry(61);
  auto same = good, mm = good, random = good;
  for (auto& s : same) s.p_LegFoot = good.front().p_LegFoot;
  for (auto& s : mm) s.p_LegFoot *= 1000.0;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (auto& s : random) s.p_LegFoot = good.front().p_LegFoot + Eigen::Vector3d(u(rng), u(rng), u(rng));
  const std::pair<const char*, const std::vector<calib::GeometrySample>*> logs[] = {
      {"same.csv", &same}, {"mm.csv", &mm}, {"random.csv", &random}};
  for (const auto& [name, log] : logs) {
    write(d / name, calib::format_geometry_csv(*log));
    std::string out;
    EXPECT_EQ(run({"geometry", (d / name).string(), "--model", kModel, "-o", (d / "cal.urdf").string()}, out, d), 1)
        << name << "\n" << out;
    EXPECT_TRUE(has(out, "hexplorer-calibrate: error: leg 1: the fit is refused")) << name << "\n" << out;
    EXPECT_TRUE(has(out, "foot RMS ")) << name << "\n" << out;
    EXPECT_FALSE(fs::exists(d / "cal.urdf")) << name;
    const auto left = written(d);
    EXPECT_TRUE(left.empty()) << name << ": " << left.front();
  }
  // The good log from which they were made is accepted.
  write(d / "good.csv", calib::format_geometry_csv(good));
  std::string out;
  EXPECT_EQ(run({"geometry", (d / "good.csv").string(), "--model", kModel, "-o", (d / "cal.urdf").string(),
                 "--no-plots"}, out, d), 0) << out;
  EXPECT_TRUE(fs::exists(d / "cal.urdf"));
  fs::remove_all(d);
}

TEST(CalibrateAppRobustness, ANoiseStatedTenTimesTooSmallRefusesTheFitAndTheHelpStatesTheLimits) {
  const fs::path d = temp_dir("geo-noise");
  write(d / "good.csv", calib::format_geometry_csv(good_geometry(62)));
  std::string out;
  // Stated ten times too small, the log's 0.1 mm noise is no fit.
  EXPECT_EQ(run({"geometry", (d / "good.csv").string(), "--model", kModel, "-o", (d / "cal.urdf").string(), "--noise",
                 "1e-5"}, out, d), 1) << out;
  EXPECT_TRUE(has(out, "the most that 0.0100 mm of measurement noise per axis (--noise)")) << out;
  EXPECT_FALSE(fs::exists(d / "cal.urdf"));
  EXPECT_EQ(run({"geometry", "--help"}, out, d), 0);
  EXPECT_TRUE(has(out, "--noise")) << out;
  EXPECT_TRUE(has(out, "--max-samples")) << out;
  EXPECT_TRUE(has(out, "a log holds at most 10000000 rows")) << out;
  fs::remove_all(d);
}

TEST(CalibrateAppRobustness, AboveTheCeilingANoteAndAnEvenlySpacedFit) {
  const fs::path d = temp_dir("geo-ceiling");
  write(d / "good.csv", calib::format_geometry_csv(good_geometry(63)));
  std::string out;
  EXPECT_EQ(run({"geometry", (d / "good.csv").string(), "--model", kModel, "-o", (d / "cal.urdf").string(),
                 "--no-plots", "--max-samples", "500"}, out, d), 0) << out;
  EXPECT_TRUE(has(out, "hexplorer-calibrate: note: leg 1: 1000 samples, above the ceiling of 500 a leg: fitting an "
                       "evenly spaced 500 of them (--max-samples)")) << out;
  EXPECT_TRUE(fs::exists(d / "cal.urdf"));
  fs::remove_all(d);
}

TEST(CalibrateAppRobustness, EncoderJumpIsAMalformedRowAndWritesNothing) {
  const fs::path d = temp_dir("pwm-jump");
  auto log = record_on_stand(load_nominal(), LegNumber(2).slot(), control::Joint::kL2, {0.1, 0.2, 0.4, 0.6, 0.8, 1.0}, 0.01);
  const std::size_t k = log.size() / 3;
  log[k].count += 2000000;  // one row's count two million off
  write(d / "run.csv", calib::format_joint_run_csv(log));
  std::string out;
  EXPECT_EQ(run({"pwm-map", (d / "run.csv").string(), "-o", (d / "ff.yaml").string()}, out, d), 1) << out;
  const std::string where = (d / "run.csv").string() + ":" + std::to_string(k + 2) + ": field 'count': encoder step of ";
  EXPECT_TRUE(has(out, where)) << out;
  EXPECT_TRUE(has(out, "counts in 0.01 s since line " + std::to_string(k + 1) + " (leg 2 L2): more than the drive can "
                       "move, at most 1091 counts")) << out;
  EXPECT_FALSE(fs::exists(d / "ff.yaml"));
  // The same run as a candump log.
  std::string text, why;
  ASSERT_TRUE(calib::format_joint_run_candump(log, text, &why)) << why;
  write(d / "run.log.csv", text);  // (.csv: kept out of written())
  EXPECT_EQ(run({"pwm-map", (d / "run.log.csv").string(), "-o", (d / "ff.yaml").string()}, out, d), 1) << out;
  EXPECT_TRUE(has(out, (d / "run.log.csv").string() + ":" + std::to_string(k + 1) +
                           ": JOINT_RUN_LEG2: encoder step of ")) << out;
  EXPECT_FALSE(fs::exists(d / "ff.yaml"));
  const auto left = written(d);
  EXPECT_TRUE(left.empty()) << left.front();
  fs::remove_all(d);
}

TEST(CalibrateAppRobustness, KnotWithoutDataWritesNothing) {
  const fs::path d = temp_dir("pwm-knot");
  write(d / "run.csv", calib::format_joint_run_csv(
                           record_on_stand(load_nominal(), LegNumber(2).slot(), control::Joint::kL2, {0.1, 0.2, 0.3, 0.4, 0.5}, 0.01)));
  std::string out;
  EXPECT_EQ(run({"pwm-map", (d / "run.csv").string(), "-o", (d / "ff.yaml").string()}, out, d), 1) << out;
  EXPECT_TRUE(has(out, "hexplorer-calibrate: error: leg 2 L2: the map is refused")) << out;
  EXPECT_TRUE(has(out, "forward knot 5 (|duty| 1): support 0 observations, at least 0.5 needed")) << out;
  EXPECT_FALSE(fs::exists(d / "ff.yaml"));
  const auto left = written(d);
  EXPECT_TRUE(left.empty()) << left.front();
  fs::remove_all(d);
}
