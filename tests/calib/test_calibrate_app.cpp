// hexplorer-calibrate end to end: logs written to CSV, the app run, its outputs loaded by the
// library's own loaders; bad input gets a clear error, exit status 1 and no output file.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "calib_app.hpp"
#include "calib_fixtures.hpp"
#include "hexplorer/calib/feedforward_file.hpp"

namespace fs = std::filesystem;
using namespace hexplorer;
using namespace calib_test;

TEST(CalibrateApp, GeometryEndToEnd) {
  const fs::path d = temp_dir("geo");
  const RobotModel nominal = load_nominal();
  std::mt19937_64 rng(9);
  const LegTruth t = perturb(nominal.legs[0], rng);
  GeometryLogSpec spec;
  spec.samples = 3000;
  write(d / "geo.csv", calib::format_geometry_csv(geometry_log(nominal.legs[0], t, 1, rng, spec)));
  std::string out;
  ASSERT_EQ(run({"geometry", (d / "geo.csv").string(), "--model", kModel, "-o", (d / "cal.urdf").string()}, out, d), 0)
      << out;
  EXPECT_NE(out.find("parameter       before        after"), std::string::npos) << out;
  const description::LoadResult back = description::load_robot_model((d / "cal.urdf").string());
  ASSERT_TRUE(back) << back.error.message();
  EXPECT_NEAR(back.model->legs[0].geometry.R2, nominal.legs[0].geometry.R2 + t.dR[1], 0.1e-3);
  EXPECT_EQ(back.model->legs[1].geometry.R2, nominal.legs[1].geometry.R2);
  // The hip offset is in the description: leg 1's hip range moved by it (within a count).
  const double hip_count = 1.0 / nominal.legs[0].hip.counts_per_unit;
  EXPECT_NEAR(back.model->legs[0].geometry.theta3_max, nominal.legs[0].geometry.theta3_max + t.offset[2], hip_count);
  EXPECT_NEAR(back.model->legs[0].geometry.theta3_min, nominal.legs[0].geometry.theta3_min + t.offset[2], hip_count);
  EXPECT_EQ(back.model->legs[1].geometry.theta3_max, nominal.legs[1].geometry.theta3_max);
  EXPECT_TRUE(fs::exists(d / "cal-leg1.png"));
  fs::remove_all(d);
}

TEST(CalibrateApp, PwmMapEndToEnd) {
  const fs::path d = temp_dir("pwm");
  RobotModel model = load_nominal();
  plant::PlantConfig cfg;
  cfg.initial_pose = plant::InitialPose::kMiddle;
  auto p = plant::Plant::create(model, cfg);
  ASSERT_TRUE(p);
  p->set_on_stand();
  const auto log = record_open_loop(*p, LegNumber(2).slot(), control::Joint::kL2, {0.1, 0.2, 0.4, 0.6, 0.8, 1.0}, 0.01, 2.0);
  write(d / "run.csv", calib::format_joint_run_csv(log));
  std::string out;
  ASSERT_EQ(run({"pwm-map", (d / "run.csv").string(), "-o", (d / "ff.yaml").string()}, out, d), 0) << out;
  EXPECT_NE(out.find("leg 2 L2 (trace)"), std::string::npos) << out;
  control::RobotFeedforward ff{};
  std::string why;
  ASSERT_TRUE(calib::load_feedforward_file((d / "ff.yaml").string(), ff, &why)) << why;
  EXPECT_GT(ff[1].joint[1].forward.duty[0], 0.0);  // a dead zone was fitted
  EXPECT_TRUE(fs::exists(d / "ff-leg2-L2.png"));
  fs::remove_all(d);
}

TEST(CalibrateApp, BadInputClearErrorNoOutput) {
  const fs::path d = temp_dir("bad");
  write(d / "bad.csv", "t,leg,pwm,count,joint\n0,1,0.5,0,L1\n0.01,8,0.5,3,L1\n");
  std::string out;
  EXPECT_EQ(run({"pwm-map", (d / "bad.csv").string(), "-o", (d / "ff.yaml").string()}, out, d), 1);
  EXPECT_NE(out.find((d / "bad.csv").string() + ":3: field 'leg': unknown leg '8' (legs are 1..6)"), std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(d / "ff.yaml"));

  write(d / "geo.csv", "t,leg,L1,L2,theta3,foot_x\n");
  EXPECT_EQ(run({"geometry", (d / "geo.csv").string(), "--model", kModel, "-o", (d / "o.urdf").string()}, out, d), 1);
  EXPECT_NE(out.find("missing columns foot_y, foot_z"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d / "o.urdf"));

  // Too little excitation: L2 never moves.
  const RobotModel nominal = load_nominal();
  std::mt19937_64 rng(2);
  const LegTruth t = perturb(nominal.legs[0], rng);
  GeometryLogSpec spec;
  spec.samples = 300;
  spec.move_L2 = false;
  spec.include_home = false;
  write(d / "flat.csv", calib::format_geometry_csv(geometry_log(nominal.legs[0], t, 1, rng, spec)));
  EXPECT_EQ(run({"geometry", (d / "flat.csv").string(), "--model", kModel, "-o", (d / "o.urdf").string()}, out, d), 1);
  EXPECT_NE(out.find("too little excitation"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d / "o.urdf"));
  EXPECT_EQ(run({"geometry", (d / "flat.csv").string(), "--model", kModel, "--fix", "R9", "-o",
                 (d / "o.urdf").string()}, out, d), 1);
  EXPECT_NE(out.find("--fix: unknown parameter 'R9'"), std::string::npos) << out;
  fs::remove_all(d);
}

// ------------------------------------------------------------------ hexplorer-sim --record-log
// The logs the simulated robot records, fitted by hexplorer-calibrate, against the truth the
// simulator reports (--truth for geometry; the plant's own drive curve for the PWM map).

TEST(CalibrateApp, SimRecordedGeometryRunRecoversTheTruth) {
  const fs::path d = temp_dir("simgeo");
  std::string out;
  ASSERT_EQ(run_sim({"--record-log", (d / "geo.csv").string(), "--log-kind", "geometry", "--legs", "2", "--perturb-mm",
                     "2", "--perturb-counts", "80,80,5", "--samples", "20000", "--seed", "5", "--truth",
                     (d / "truth.urdf").string()},
                    out, d),
            0) << out;
  ASSERT_EQ(run({"geometry", (d / "geo.csv").string(), "--model", kModel, "-o", (d / "cal.urdf").string(),
                 "--no-plots"}, out, d), 0) << out;
  const description::LoadResult truth = description::load_robot_model((d / "truth.urdf").string());
  const description::LoadResult cal = description::load_robot_model((d / "cal.urdf").string());
  const RobotModel nominal = load_nominal();
  ASSERT_TRUE(truth) << truth.error.message();
  ASSERT_TRUE(cal) << cal.error.message();
  const LegGeometry& gt = truth.model->legs[1].geometry;
  const LegGeometry& gc = cal.model->legs[1].geometry;
  const LegGeometry& gn = nominal.legs[1].geometry;
  // The simulated robot really differs from the description ...
  EXPECT_GT(std::abs(gt.R2 - gn.R2) + std::abs(gt.R3 - gn.R3) + std::abs(gt.R4 - gn.R4), 0.5e-3);
  // ... and the fit finds it: R2..R4 (observable from foot positions, sigma ≤ 0.025 mm at
  // 20,000 samples: docs/calibration.md) within 0.05 mm, the hip zero within one count.
  EXPECT_NEAR(gc.R2, gt.R2, 0.05e-3);
  EXPECT_NEAR(gc.R3, gt.R3, 0.05e-3);
  EXPECT_NEAR(gc.R4, gt.R4, 0.05e-3);
  const double hip_count = 1.0 / nominal.legs[1].hip.counts_per_unit;
  EXPECT_GT(std::abs(gt.theta3_max - gn.theta3_max), 0.2 * hip_count);
  EXPECT_NEAR(gc.theta3_max, gt.theta3_max, hip_count);
  // Legs not in the log keep the description.
  EXPECT_EQ(cal.model->legs[0].geometry.R2, gn.R2);
  fs::remove_all(d);
}

TEST(CalibrateApp, SimRecordedCandumpJointRunGivesThePlantsMap) {
  const fs::path d = temp_dir("simpwm");
  std::string out;
  ASSERT_EQ(run_sim({"--record-log", (d / "runs.log").string(), "--legs", "4", "--joints", "L2", "--seed", "8"}, out,
                    d), 0) << out;
  EXPECT_NE(out.find("candump"), std::string::npos) << out;
  {
    std::ifstream f(d / "runs.log");
    std::string first;
    std::getline(f, first);
    EXPECT_NE(first.find(" can0 344#"), std::string::npos) << first;  // JOINT_RUN_LEG4
  }
  ASSERT_EQ(run({"pwm-map", (d / "runs.log").string(), "-o", (d / "ff.yaml").string(), "--no-plots"}, out, d), 0)
      << out;
  control::RobotFeedforward ff{};
  std::string why;
  ASSERT_TRUE(calib::load_feedforward_file((d / "ff.yaml").string(), ff, &why)) << why;
  // The plant the simulator ran (same seed: every drive parameter is drawn from it).
  const RobotModel model = load_nominal();
  plant::PlantConfig cfg;
  cfg.seed = 8;
  cfg.initial_pose = plant::InitialPose::kMiddle;
  const auto p = plant::Plant::create(model, cfg, &why);
  ASSERT_TRUE(p) << why;
  const LegSlot leg4 = LegNumber(4).slot();
  const plant::JointParams& truth = p->params(leg4, hal::Joint::kL2);
  double worst = 0;
  for (int i = -100; i <= 100; ++i) {
    const double u = i / 100.0;
    worst = std::max(worst, std::abs(control::feedforward_velocity(ff[leg4.index()].joint[1], u) - truth.steady_speed(u, false)));
  }
  EXPECT_LT(worst, 0.02 * truth.max_speed) << "max |map - plant| " << worst << " m/s";
  fs::remove_all(d);
}

TEST(CalibrateApp, SimRecordLogBadRequestsWriteNothing) {
  const fs::path d = temp_dir("simbad");
  std::string out;
  EXPECT_EQ(run_sim({"--record-log", (d / "geo.log").string(), "--log-kind", "geometry"}, out, d), 2);
  EXPECT_NE(out.find("not on the CAN bus; write it as CSV"), std::string::npos) << out;
  EXPECT_EQ(run_sim({"--record-log", (d / "r.csv").string(), "--legs", "7"}, out, d), 2);
  EXPECT_NE(out.find("--legs: unknown leg 7 (legs are 1..6)"), std::string::npos) << out;
  EXPECT_EQ(run_sim({"--record-log", (d / "r.csv").string(), "--backend", "bullet"}, out, d), 2);
  EXPECT_NE(out.find("records on the plant backend"), std::string::npos) << out;
  EXPECT_EQ(run_sim({"--record-log", (d / "r.csv").string(), "--joints", "L3"}, out, d), 2);
  EXPECT_NE(out.find("--joints: unknown joint 'L3'"), std::string::npos) << out;
  // Nothing is left in the directory (run_app removes its capture of the app's output).
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(d)) left.push_back(e.path().filename().string());
  EXPECT_TRUE(left.empty()) << left.front();
  fs::remove_all(d);
}
