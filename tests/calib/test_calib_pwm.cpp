// PWM → velocity fit from open-loop runs recorded on the plant (include/hexplorer/plant/plant.hpp:
// dead band, direction asymmetry, Coulomb + viscous friction, first-order motor dynamics,
// quantized encoders, hip backlash).  The Bullet simulation does not exist yet; the plant is
// the recorder.  Truth: JointParams::steady_speed(u, unloaded).
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib_fixtures.hpp"
#include "hexplorer/calib/pwm_fit.hpp"
#include "hexplorer/calib/report.hpp"
#include "hexplorer/calib/feedforward_file.hpp"

using namespace hexplorer;
using namespace calib_test;
using control::Joint;

namespace {

struct Recorded {
  RobotModel model;
  std::unique_ptr<plant::Plant> plant;
  std::vector<calib::JointRunSample> log;
};

const std::vector<double> kLevels{0.04, 0.08, 0.12, 0.16, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};

Recorded record(LegSlot slot, std::uint64_t seed) {
  Recorded r;
  r.model = load_nominal();
  plant::PlantConfig cfg;
  cfg.seed = seed;
  cfg.initial_pose = plant::InitialPose::kMiddle;
  std::string why;
  r.plant = plant::Plant::create(r.model, cfg, &why);
  if (!r.plant) throw std::runtime_error(why);
  r.plant->set_on_stand();
  for (Joint j : {Joint::kL1, Joint::kL2, Joint::kTheta3}) {
    const bool hip = j == Joint::kTheta3;
    auto l = record_open_loop(*r.plant, slot, j, kLevels, hip ? 0.25 : 0.010, 2.0);
    r.log.insert(r.log.end(), l.begin(), l.end());
  }
  return r;
}

/// Max |map − truth| over u ∈ [−1, 1] as a fraction of the drive's max speed, and the
/// dead-zone edge errors [duty].
struct MapError {
  double max_rel = 0, dead_fwd = 0, dead_rev = 0;
};
MapError map_error(const control::FeedforwardMap& m, const plant::JointParams& p) {
  MapError e;
  for (int i = -1000; i <= 1000; ++i) {
    const double u = i / 1000.0;
    e.max_rel = std::max(e.max_rel, std::abs(control::feedforward_velocity(m, u) - p.steady_speed(u, false)) / p.max_speed);
  }
  e.dead_fwd = m.forward.duty[0] - p.breakaway_duty(+1, false);
  e.dead_rev = m.reverse.duty[0] - p.breakaway_duty(-1, false);
  return e;
}

}  // namespace

TEST(CalibPwm, TraceFitOfOnePlantIsWithinTwiceItsDocumentedErrorAndBeatsTheThesisMethod) {
  const Recorded r = record(LegSlot(0), 21);
  // Through the CSV form, as the app reads it.
  const calib::JointRunResult parsed = calib::parse_joint_run_csv(calib::format_joint_run_csv(r.log), "run.csv");
  ASSERT_TRUE(parsed.ok()) << parsed.error.message();
  double worst[2] = {0, 0};
  for (auto method : {calib::PwmFitMethod::kThesis, calib::PwmFitMethod::kTrace}) {
    calib::PwmFitOptions o;
    o.method = method;
    const auto t0 = std::chrono::steady_clock::now();
    const calib::PwmFitResult fit = calib::fit_pwm_maps(r.model, *parsed.samples, o);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(fit.ok) << fit.error;
    ASSERT_EQ(fit.joints.size(), 3u);
    const int mi = method == calib::PwmFitMethod::kTrace ? 1 : 0;
    std::printf("%s", calib::pwm_summary(fit).c_str());
    for (const auto& j : fit.joints) {
      const plant::JointParams& p = r.plant->params(LegSlot(0), static_cast<hal::Joint>(static_cast<int>(j.joint)));
      const MapError e = map_error(j.map, p);
      std::printf("%s %s: max |map - true| = %.2f %% of max speed; dead-zone edge error fwd %+.4f rev %+.4f duty; "
                  "tau fit %.4f (plant %.4f nominal)\n",
                  mi ? "trace " : "thesis", control::kJointNames[static_cast<std::size_t>(j.joint)], 100 * e.max_rel,
                  e.dead_fwd, e.dead_rev, j.tau, p.tau);
      worst[mi] = std::max(worst[mi], e.max_rel);
      if (mi == 1) {  // about twice docs/calibration.md's figures for this plant (seed 21)
        const std::size_t ji = static_cast<std::size_t>(j.joint);
        constexpr double kBound[3] = {0.009, 0.028, 0.002};  // measured 0.45 %, 1.41 %, 0.09 %
        EXPECT_LT(e.max_rel, kBound[ji]) << control::kJointNames[ji];
        EXPECT_LT(std::abs(e.dead_fwd), 0.0015) << control::kJointNames[ji];  // measured ≤ 0.0007 duty
        EXPECT_LT(std::abs(e.dead_rev), 0.0015) << control::kJointNames[ji];
      }
      std::string why;
      EXPECT_TRUE(control::is_valid_feedforward_map(j.map, &why)) << why;
    }
    std::printf("(%s fit of 3 joints: %.2f s)\n", mi ? "trace" : "thesis", secs);
  }
  EXPECT_LT(worst[1], worst[0]) << "the whole-trace method should beat the thesis's mean velocity";
}

// The trace fit on eight plants (seeds 1-8: drives, friction and dead bands differ): each
// joint's map within about twice the worst error over seeds 1-24 (docs/calibration.md: L1
// 3.70 %, L2 3.98 %, θ3 0.61 % of max speed, dead-zone edges 0.0070 duty).
TEST(CalibPwm, TraceFitOfEightPlantsIsWithinTwiceTheWorstMeasuredError) {
  constexpr double kBound[3] = {0.075, 0.08, 0.012};
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Recorded r = record(LegSlot(0), seed);
    const calib::PwmFitResult fit = calib::fit_pwm_maps(r.model, r.log);
    ASSERT_TRUE(fit.ok) << "seed " << seed << ": " << fit.error;
    for (const auto& j : fit.joints) {
      const std::size_t ji = static_cast<std::size_t>(j.joint);
      const MapError e = map_error(j.map, r.plant->params(LegSlot(0), static_cast<hal::Joint>(static_cast<int>(j.joint))));
      EXPECT_LT(e.max_rel, kBound[ji]) << "seed " << seed << " " << control::kJointNames[ji];
      EXPECT_LT(std::abs(e.dead_fwd), 0.014) << "seed " << seed << " " << control::kJointNames[ji];
      EXPECT_LT(std::abs(e.dead_rev), 0.014) << "seed " << seed << " " << control::kJointNames[ji];
    }
  }
}

TEST(CalibPwm, FeedforwardFileWithResidualsLoads) {
  const Recorded r = record(LegSlot(3), 5);
  const calib::PwmFitResult fit = calib::fit_pwm_maps(r.model, r.log);
  ASSERT_TRUE(fit.ok) << fit.error;
  const control::RobotFeedforward ff = calib::merge_fits(calib::nominal_feedforward(r.model), fit.joints);
  const std::string text = calib::format_feedforward_with_residuals(ff, fit.joints);
  EXPECT_NE(text.find("# residual rms"), std::string::npos);
  EXPECT_NE(text.find("fitted (trace method"), std::string::npos);
  control::RobotFeedforward back{};
  std::string why;
  ASSERT_TRUE(calib::parse_feedforward_yaml(text, "ff.yaml", back, &why)) << why;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto& a = back[3].joint[j].forward;
    const auto& b = fit.joints[j].map.forward;
    ASSERT_EQ(a.n, b.n);
    for (std::size_t k = 0; k < a.n; ++k) EXPECT_EQ(a.speed[k], b.speed[k]);
  }
}

TEST(CalibPwm, TooLittleExcitationAndDeadEncoder) {
  RobotModel model = load_nominal();
  std::vector<calib::JointRunSample> log;
  // Only forward motion.
  for (int i = 0; i < 300; ++i)
    log.push_back({0.01 * i, 2, Joint::kL1, i < 100 ? 0.5 : (i < 200 ? 0.8 : 0.0), 100 * i, i + 2});
  calib::PwmFitResult fit = calib::fit_pwm_maps(model, log);
  EXPECT_FALSE(fit.ok);
  EXPECT_EQ(fit.error,
            "leg 2 L1: 0 segment(s) with the joint moving in reverse (PWM < 0), at least 2 needed: run it open "
            "loop at several fixed PWM levels in both directions");
  for (auto& s : log) s.count = 7;
  fit = calib::fit_pwm_maps(model, log);
  EXPECT_FALSE(fit.ok);
  EXPECT_EQ(fit.error, "leg 2 L1: the encoder count never changes (300 rows from line 2): the joint did not move, "
                       "or its encoder is dead");
  calib::PwmFitOptions o;
  o.knots = 17;
  EXPECT_EQ(calib::fit_pwm_maps(model, log, o).error, "knots per branch must be in 2..16 (got 17)");
}
