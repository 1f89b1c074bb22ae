// Geometry fit: logs generated from a description whose lengths are perturbed by up to ±2 mm
// and whose encoder offsets are shifted, read as quantized encoder readings, with 0.1 mm
// measurement noise and 1 % gross outliers (5–20 mm); the fit from the nominal description
// recovers every observable length within 0.05 mm and the hip offset within one count; the
// updated model carries the lengths and the shifted joint ranges.
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib_fixtures.hpp"
#include "hexplorer/calib/geometry_fit.hpp"
#include "hexplorer/calib/report.hpp"

using namespace hexplorer;
using namespace calib_test;
using calib::GeometryParam;

namespace {

double nominal_R(const LegModel& leg, int i) {
  const LegGeometry& g = leg.geometry;
  const double R[7] = {g.R1, g.R2, g.R3, g.R4, g.R5, g.R6, g.R7};
  return R[i];
}

}  // namespace

TEST(CalibGeometry, RecoversPerturbedLengthsAndOffsets) {
  const RobotModel nominal = load_nominal();
  std::mt19937_64 rng(7);
  std::vector<calib::GeometrySample> log;
  std::vector<LegTruth> truth;
  const LegNumber legs[] = {LegNumber(2), LegNumber(5)};
  GeometryLogSpec spec;
  spec.samples = 20000;
  for (LegNumber leg : legs) {
    const LegModel& believed = nominal.legs[leg.slot().index()];
    truth.push_back(perturb(believed, rng));
    auto l = geometry_log(believed, truth.back(), leg.value(), rng, spec);
    log.insert(log.end(), l.begin(), l.end());
  }
  // Through the CSV form, as the app reads it.
  const calib::GeometryLogResult parsed = calib::parse_geometry_csv(calib::format_geometry_csv(log), "geo.csv");
  ASSERT_TRUE(parsed.ok()) << parsed.error.message();

  calib::GeometryFitOptions opt;  // "observable": sigma <= 0.025 mm, i.e. 0.05 mm at 2 sigma
  const auto t0 = std::chrono::steady_clock::now();
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, *parsed.samples, opt);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(fit.ok) << fit.error;
  std::printf("%s(fit of 2 x %d samples: %.2f s)\n", calib::geometry_summary(fit).c_str(), spec.samples, secs);
  ASSERT_EQ(fit.legs.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& f = fit.legs[k];
    const LegModel& leg = nominal.legs[LegNumber(f.leg).slot().index()];
    const LegTruth& t = truth[k];
    EXPECT_NEAR(f.outliers, 0.01 * spec.samples, 0.004 * spec.samples);
    EXPECT_LT(f.rms_after, 0.2e-3);  // ≈ √3 × 0.1 mm (+ hip quantization)
    int observable = 0;
    for (int i = 0; i < 7; ++i) {
      const auto p = static_cast<std::size_t>(i);
      const double err = f.after[p] - (nominal_R(leg, i) + t.dR[i]);
      std::printf("leg %d R%d: true change %+.4f mm, error %+.5f mm, sigma %.5f mm%s\n", f.leg, i + 1,
                  t.dR[i] * 1e3, err * 1e3, f.sigma[p] * 1e3, f.weak[p] ? " (weak)" : "");
      EXPECT_LT(std::abs(err), 4.0 * f.sigma[p] + 1e-7) << "R" << i + 1 << " inconsistent with its sigma";
      if (!f.weak[p]) {
        ++observable;
        EXPECT_LT(std::abs(err), 0.05e-3) << "leg " << f.leg << " R" << i + 1;
      }
    }
    // R2..R5 are observable from foot positions; R1 with the pivot (R6, R7) is the weak circle.
    for (int i = 1; i <= 4; ++i) EXPECT_FALSE(f.weak[static_cast<std::size_t>(i)]) << "R" << i + 1;
    EXPECT_TRUE(f.weak[0]);
    EXPECT_NE(f.weak_note.find("--fix R1"), std::string::npos) << f.weak_note;
    EXPECT_GE(observable, 4);
    for (int j = 0; j < 3; ++j) {
      const auto p = static_cast<std::size_t>(7 + j);
      const double err_counts = (f.after[p] - t.offset[j]) * f.counts_per_unit[j];
      std::printf("leg %d offset %s: true %+.2f counts, error %+.3f counts, sigma %.3f counts%s\n", f.leg,
                  calib::geometry_param_name(static_cast<GeometryParam>(7 + j)), t.offset[j] * f.counts_per_unit[j],
                  err_counts, f.sigma[p] * f.counts_per_unit[j], f.weak[p] ? " (weak)" : "");
      EXPECT_LT(std::abs(err_counts), 4.0 * f.sigma[p] * f.counts_per_unit[j] + 1e-9);
      if (!f.weak[p]) {
        EXPECT_LT(std::abs(err_counts), 1.0);
      }
    }
    EXPECT_FALSE(f.weak[9]) << "the hip offset is observable to a fraction of a count";
  }
  // The updated model carries the fitted numbers, and screw ranges shifted by the offsets.
  const LegModel& m = fit.model.legs[1];
  EXPECT_DOUBLE_EQ(m.geometry.R2, fit.legs[0].after[1]);
  EXPECT_DOUBLE_EQ(m.geometry.L1_min, nominal.legs[1].geometry.L1_min + fit.legs[0].after[7]);
  // ... and the hip's range shifted by its offset (homing reads θ3_max at its switch).
  EXPECT_DOUBLE_EQ(m.geometry.theta3_max, nominal.legs[1].geometry.theta3_max + fit.legs[0].after[9]);
  EXPECT_DOUBLE_EQ(m.home_theta3, m.geometry.theta3_max);
  EXPECT_NE(m.geometry.assembly_sign, 0);
}

TEST(CalibGeometry, HoldingAMeasuredR1PinsThePivot) {
  // With R1 measured on the bench (here: the true value) and held, R6 and R7 become
  // observable.
  RobotModel nominal = load_nominal();
  std::mt19937_64 rng(11);
  const LegTruth t = perturb(nominal.legs[0], rng);
  GeometryLogSpec spec;
  spec.samples = 10000;
  const auto log = geometry_log(nominal.legs[0], t, 1, rng, spec);
  nominal.legs[0].geometry.R1 += t.dR[0];
  calib::GeometryFitOptions opt;
  opt.fixed = {GeometryParam::kR1};
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, log, opt);
  ASSERT_TRUE(fit.ok) << fit.error;
  const auto& f = fit.legs[0];
  EXPECT_TRUE(f.held[0]);
  EXPECT_EQ(f.sigma[0], 0.0);
  EXPECT_LT(f.sigma[6], 0.02e-3);  // R7
  const RobotModel original = load_nominal();
  const LegModel& leg = original.legs[0];
  EXPECT_NEAR(f.after[6], nominal_R(leg, 6) + t.dR[6], 0.05e-3);
  EXPECT_NEAR(f.after[5], nominal_R(leg, 5) + t.dR[5], 4.0 * f.sigma[5]);
}

TEST(CalibGeometry, TooLittleExcitationNamesParametersAndMotion) {
  const RobotModel nominal = load_nominal();
  std::mt19937_64 rng(3);
  const LegTruth t = perturb(nominal.legs[2], rng);
  GeometryLogSpec spec;
  spec.samples = 400;
  spec.move_L2 = false;  // L2 never moves: its zero and the geometry it sets are not observable
  spec.include_home = false;  // (not even to its switch)
  spec.outlier_fraction = 0;
  const auto log = geometry_log(nominal.legs[2], t, 3, rng, spec);
  const calib::GeometryFitResult fit = calib::fit_geometry(nominal, log);
  ASSERT_FALSE(fit.ok);
  std::printf("%s\n", fit.error.c_str());
  EXPECT_NE(fit.error.find("leg 3: too little excitation"), std::string::npos) << fit.error;
  EXPECT_NE(fit.error.find("L2 moved 0.0 mm"), std::string::npos) << fit.error;
  // Holding them instead fits the rest and says which were held.
  calib::GeometryFitOptions opt;
  opt.hold_unobservable = true;
  const calib::GeometryFitResult held = calib::fit_geometry(nominal, log, opt);
  ASSERT_TRUE(held.ok) << held.error;
  int n_held = 0;
  for (bool h : held.legs[0].held) n_held += h ? 1 : 0;
  EXPECT_GE(n_held, 1);
  EXPECT_FALSE(held.legs[0].observability_note.empty());
}

TEST(CalibGeometry, RejectsTooFewSamplesAndWrongUnits) {
  const RobotModel nominal = load_nominal();
  std::mt19937_64 rng(5);
  const LegTruth t = perturb(nominal.legs[0], rng);
  GeometryLogSpec spec;
  spec.samples = 10;
  auto log = geometry_log(nominal.legs[0], t, 1, rng, spec);
  calib::GeometryFitResult fit = calib::fit_geometry(nominal, log);
  EXPECT_FALSE(fit.ok);
  EXPECT_EQ(fit.error, "leg 1: 10 samples, at least 30 needed");
  spec.samples = 100;
  log = geometry_log(nominal.legs[0], t, 1, rng, spec);
  for (auto& s : log) s.L1 *= 1000.0;  // millimetres instead of metres
  fit = calib::fit_geometry(nominal, log);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.error.find("do not assemble on the nominal model"), std::string::npos) << fit.error;
}
