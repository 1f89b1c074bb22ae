// PWM map acceptance (docs/calibration.md, Acceptance): a map that does not fit is refused
// with each failed check's measured value and bound — a knot without data, a knot faster than
// the drive, observations that scatter about the map (an encoder jump the readers were not
// asked to catch).  Logs recorded on the plant (calib_fixtures.hpp).
#include <gtest/gtest.h>

#include "calib_fixtures.hpp"
#include "hexplorer/calib/pwm_fit.hpp"

using namespace hexplorer;
using namespace calib_test;
using control::Joint;

namespace {

std::vector<calib::JointRunSample> run(const RobotModel& model, LegSlot slot, Joint joint, const std::vector<double>& levels) {
  return record_on_stand(model, slot, joint, levels, joint == Joint::kTheta3 ? 0.25 : 0.010, 3);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const std::vector<double> kLevels{0.1, 0.2, 0.4, 0.6, 0.8, 1.0};

}  // namespace

TEST(CalibPwmAcceptance, KnotWithoutDataIsRefused) {
  const RobotModel model = load_nominal();
  // Levels up to half duty (and the recorder's 0.6 re-centring moves): the knots near full
  // duty see no segment.
  const auto log = run(model, LegSlot(0), Joint::kL1, {0.1, 0.2, 0.3, 0.4, 0.5});
  for (auto method : {calib::PwmFitMethod::kTrace, calib::PwmFitMethod::kThesis}) {
    calib::PwmFitOptions o;
    o.method = method;
    const calib::PwmFitResult fit = calib::fit_pwm_maps(model, log, o);
    ASSERT_FALSE(fit.ok);
    std::printf("%s\n", fit.error.c_str());
    EXPECT_TRUE(fit.joints.empty());
    EXPECT_TRUE(has(fit.error, "leg 1 L1: the map is refused")) << fit.error;
    EXPECT_TRUE(has(fit.error, "forward knot 5 (|duty| 1): support 0 observations, at least 0.5 needed")) << fit.error;
    EXPECT_TRUE(has(fit.error, "reverse knot 5 (|duty| 1): support 0 observations")) << fit.error;
  }
}

TEST(CalibPwmAcceptance, KnotFasterThanTheDriveIsRefused) {
  const RobotModel model = load_nominal();
  const auto log = run(model, LegSlot(0), Joint::kL1, kLevels);
  ASSERT_TRUE(calib::fit_pwm_maps(model, log).ok);
  // A description that says the drive tops out at 20 mm/s, for a run that reached 65 mm/s.
  RobotModel slow = model;
  slow.legs[0].screw1.max_speed = 0.02;
  const calib::PwmFitResult fit = calib::fit_pwm_maps(slow, log);
  ASSERT_FALSE(fit.ok);
  EXPECT_TRUE(has(fit.error, "forward knot 5 (|duty| 1): speed 0.06")) << fit.error;
  EXPECT_TRUE(has(fit.error, "m/s, above 1.5 x the drive's no-load speed 0.02 m/s (the robot description)"))
      << fit.error;
}

TEST(CalibPwmAcceptance, EncoderJumpScatteringTheObservationsIsRefused) {
  const RobotModel model = load_nominal();
  auto log = run(model, LegSlot(1), Joint::kL2, kLevels);
  // Three million counts (3.3 m) added from a third of the way on, as a glitching counter
  // would; handed to the fit directly, without the readers' step check.
  for (std::size_t i = log.size() / 3; i < log.size(); ++i) log[i].count += 3000000;
  for (auto method : {calib::PwmFitMethod::kTrace, calib::PwmFitMethod::kThesis}) {
    calib::PwmFitOptions o;
    o.method = method;
    const calib::PwmFitResult fit = calib::fit_pwm_maps(model, log, o);
    ASSERT_FALSE(fit.ok);
    std::printf("%s\n", fit.error.c_str());
    EXPECT_TRUE(has(fit.error, "leg 2 L2: the map is refused")) << fit.error;
    EXPECT_TRUE(has(fit.error, "above 5 % of the no-load speed (0.004 m/s)")) << fit.error;
  }
}
