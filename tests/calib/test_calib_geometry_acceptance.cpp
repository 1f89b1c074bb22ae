// Geometry fit acceptance (docs/calibration.md, Acceptance): a fit that does not fit is refused
// with each failed check's measured value and bound.  The logs a careless user gives — every
// foot the same point, the feet in millimetres, random feet — are refused; a good log, and
// one noisier than the default noise but stated so, are accepted.
#include <gtest/gtest.h>

#include "calib_fixtures.hpp"
#include "hexplorer/calib/geometry_fit.hpp"

using namespace hexplorer;
using namespace calib_test;

namespace {

/// A good log of leg 1: 1,000 poses, lengths perturbed ±2 mm, 0.1 mm noise, 1 % outliers.
std::vector<calib::GeometrySample> good_log(const RobotModel& nominal, std::uint64_t seed, double noise = 1e-4) {
  std::mt19937_64 rng(seed);
  const LegTruth t = perturb(nominal.legs[0], rng);
  GeometryLogSpec spec;
  spec.samples = 1000;
  spec.noise = noise;
  return geometry_log(nominal.legs[0], t, 1, rng, spec);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(CalibGeometryAcceptance, GoodLogPassesEveryCheck) {
  const RobotModel nominal = load_nominal();
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, good_log(nominal, 41));
  ASSERT_TRUE(fit.ok) << fit.error;
  const calib::LegGeometryFit& f = fit.legs[0];
  EXPECT_LT(f.rms_after, f.rms_bound);
  EXPECT_LT(f.robust_cost_after, f.robust_cost_before);
  EXPECT_EQ(f.unconverged, 0);
  // The bound is the stated noise with the readings' quantization, χ² 99.9 % and 25 %:
  // ≈ 1.25 × √(3 (0.1 mm)² + q²), q ≈ 0.095 mm for the shipped leg's hip encoder.
  EXPECT_GT(f.rms_bound, 0.22e-3);
  EXPECT_LT(f.rms_bound, 0.28e-3);
}

TEST(CalibGeometryAcceptance, SamePointFeetAreRefused) {
  const RobotModel nominal = load_nominal();
  auto log = good_log(nominal, 42);
  for (auto& s : log) s.p_LegFoot = log.front().p_LegFoot;
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, log);
  ASSERT_FALSE(fit.ok);
  std::printf("%s\n", fit.error.c_str());
  EXPECT_TRUE(fit.legs.empty());
  EXPECT_TRUE(has(fit.error, "leg 1: the fit is refused")) << fit.error;
  EXPECT_TRUE(has(fit.error, "foot RMS ")) << fit.error;
  EXPECT_TRUE(has(fit.error, " mm above ")) << fit.error;
}

TEST(CalibGeometryAcceptance, MillimetreFeetAreRefused) {
  const RobotModel nominal = load_nominal();
  auto log = good_log(nominal, 43);
  for (auto& s : log) s.p_LegFoot *= 1000.0;  // millimetres instead of metres
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, log);
  ASSERT_FALSE(fit.ok);
  std::printf("%s\n", fit.error.c_str());
  EXPECT_TRUE(has(fit.error, "leg 1: the fit is refused")) << fit.error;
  EXPECT_TRUE(has(fit.error, "foot RMS ")) << fit.error;
  EXPECT_TRUE(has(fit.error, "wrong units (metres)")) << fit.error;
  // Ceres cannot evaluate the trial steps such residuals ask for.
  EXPECT_TRUE(has(fit.error, "residual evaluations failed")) << fit.error;
}

TEST(CalibGeometryAcceptance, RandomFeetAreRefused) {
  const RobotModel nominal = load_nominal();
  auto log = good_log(nominal, 44);
  // Uniform in the box the true feet span: plausible numbers, no relation to the joints.
  Eigen::Vector3d lo = log.front().p_LegFoot, hi = lo;
  for (const auto& s : log) lo = lo.cwiseMin(s.p_LegFoot), hi = hi.cwiseMax(s.p_LegFoot);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& s : log)
    for (int k = 0; k < 3; ++k) s.p_LegFoot(k) = lo(k) + (hi(k) - lo(k)) * u(rng);
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, log);
  ASSERT_FALSE(fit.ok);
  std::printf("%s\n", fit.error.c_str());
  EXPECT_TRUE(has(fit.error, "leg 1: the fit is refused")) << fit.error;
  EXPECT_TRUE(has(fit.error, "foot RMS ")) << fit.error;
}

TEST(CalibGeometryAcceptance, NoisierThanStatedIsRefusedUntilStated) {
  const RobotModel nominal = load_nominal();
  const auto log = good_log(nominal, 45, 0.5e-3);  // a 0.5 mm probe
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, log);  // default: 0.1 mm stated
  ASSERT_FALSE(fit.ok);
  EXPECT_TRUE(has(fit.error, "the most that 0.1000 mm of measurement noise per axis (--noise)")) << fit.error;
  calib::GeometryFitOptions o;
  o.measurement_noise = 0.5e-3;
  const calib::GeometryFitResult stated = calib::fit_geometry(nominal, log, o);
  ASSERT_TRUE(stated.ok) << stated.error;
  EXPECT_LT(stated.legs[0].rms_after, stated.legs[0].rms_bound);
}

TEST(CalibGeometryAcceptance, LengthOutsideItsBoundIsRefused) {
  const RobotModel nominal = load_nominal();
  calib::GeometryFitOptions o;
  o.max_length_change = 0.1e-3;  // the log's lengths differ by up to 2 mm
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, good_log(nominal, 46), o);
  ASSERT_FALSE(fit.ok);
  EXPECT_TRUE(has(fit.error, "outside its bounds (positive, within 0.1 mm of the nominal")) << fit.error;
}

TEST(CalibGeometryAcceptance, AboveTheCeilingAnEvenlySpacedSubsetIsFitted) {
  const RobotModel nominal = load_nominal();
  const auto log = good_log(nominal, 47);
  calib::GeometryFitOptions o;
  o.max_samples_per_leg = 400;
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, log, o);
  ASSERT_TRUE(fit.ok) << fit.error;
  EXPECT_EQ(fit.legs[0].log_samples, 1000);
  EXPECT_EQ(fit.legs[0].samples, 400);
  ASSERT_EQ(fit.notes.size(), 1u);
  EXPECT_EQ(fit.notes[0], "leg 1: 1000 samples, above the ceiling of 400 a leg: fitting an evenly spaced 400 of them "
                          "(--max-samples)");
}
