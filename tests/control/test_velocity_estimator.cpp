// The thesis's velocity filter (difference + 6 Hz Butterworth at 100 Hz, §5.2.1) against the
// edge Kalman filter on the coarse hip encoder (0.0031 rad/count).
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>

#include "control_fixture.hpp"
#include "hexplorer/control/velocity_estimator.hpp"

namespace hexplorer::control {
namespace {

constexpr double kRes = 0.0031;  // rad/count (thesis §2.2.4)
constexpr double kDt = 0.01;     // 100 Hz

using Estimator = std::function<double(double t, std::int64_t count)>;
using Factory = std::function<Estimator()>;

Factory thesis_filter() {
  return [] {
    const DifferenceButterworthModel m = make_difference_butterworth(6.0, 100.0);
    DifferenceButterworthState st;
    return Estimator([m, st](double, std::int64_t c) mutable {
      return difference_butterworth_step(m, st, static_cast<double>(c) * kRes);
    });
  };
}
Factory edge_kalman() {
  return [] {
    const EdgeKalmanModel m = make_edge_kalman(kRes, kDt, 0.01);
    EdgeKalmanState st;
    return Estimator([m, st](double t, std::int64_t c) mutable { return edge_kalman_step(m, st, t, c); });
  };
}

struct Score {
  double rms = 0;         ///< RMS error over the whole trajectory (after 0.5 s) [rad/s]
  double rms_steady = 0;  ///< RMS error with 0.5 s after each step left out [rad/s]
  double lag_xcorr = 0;   ///< delay maximizing the cross-correlation with the truth [s]
  double step50 = 0;      ///< 50 % time of the ensemble-mean response to 0.05 → 0.2 rad/s [s]
};

bool steady(double t) {
  for (double edge : {0.0, 2.0, 6.0, 10.0, 14.0, 18.0, 22.0, 26.0, 30.0, 34.0})
    if (t >= edge && t < edge + 0.5) return false;
  return true;
}

// Cross-correlation of estimate and truth at delays 0..40 ticks, the peak refined by a parabola.
double xcorr_lag(const std::vector<double>& est, const std::vector<double>& truth) {
  constexpr int kMax = 40;
  std::vector<double> c(kMax + 1, 0.0);
  for (int d = 0; d <= kMax; ++d)
    for (std::size_t k = 100; k < est.size(); ++k) c[static_cast<std::size_t>(d)] += est[k] * truth[k - static_cast<std::size_t>(d)];
  int best = 0;
  for (int d = 1; d <= kMax; ++d)
    if (c[static_cast<std::size_t>(d)] > c[static_cast<std::size_t>(best)]) best = d;
  double lag = best;
  if (best > 0 && best < kMax) {
    const double a = c[static_cast<std::size_t>(best - 1)], b = c[static_cast<std::size_t>(best)],
                 e = c[static_cast<std::size_t>(best + 1)];
    lag += 0.5 * (a - e) / (a - 2.0 * b + e);
  }
  return lag * kDt;
}

double step_50(const Factory& make) {
  // 400 runs with random cell phase; the mean response's first crossing of 0.125 rad/s.
  constexpr int kN = 200, kRuns = 400;
  constexpr double kStep = 1.0;
  std::vector<double> mean(kN, 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> phase(0.0, kRes);
  for (int r = 0; r < kRuns; ++r) {
    Estimator est = make();
    double theta = 0.1 + phase(rng);
    for (int k = 0; k < kN; ++k) {
      if (k > 0)
        for (int j = 0; j < 100; ++j) {
          const double t = (k - 1) * kDt + (j + 0.5) * kDt / 100.0;
          theta += (t < kStep ? 0.05 : 0.2) * kDt / 100.0;
        }
      mean[static_cast<std::size_t>(k)] +=
          est(k * kDt, static_cast<std::int64_t>(std::floor(theta / kRes))) / kRuns;
    }
  }
  for (int k = static_cast<int>(kStep / kDt) + 1; k < kN; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (mean[i] >= 0.125) return (k - 1 + (0.125 - mean[i - 1]) / (mean[i] - mean[i - 1])) * kDt - kStep;
  }
  return 1.0;
}

Score score(const Factory& make) {
  Score s;
  constexpr int kOffsets = 10;  // average over the trajectory's phase within a count
  for (int o = 0; o < kOffsets; ++o) {
    const test::QuantizedTrajectory tr = test::make_hip_trajectory(o * kRes / kOffsets + 0.2);
    Estimator est = make();
    std::vector<double> v(tr.t.size());
    for (std::size_t k = 0; k < tr.t.size(); ++k) v[k] = est(tr.t[k], tr.count[k]);
    double se = 0, se_s = 0;
    int n = 0, n_s = 0;
    for (std::size_t k = 50; k < v.size(); ++k) {
      const double e2 = (v[k] - tr.v_true[k]) * (v[k] - tr.v_true[k]);
      se += e2;
      ++n;
      if (steady(tr.t[k])) {
        se_s += e2;
        ++n_s;
      }
    }
    s.rms += std::sqrt(se / n) / kOffsets;
    s.rms_steady += std::sqrt(se_s / n_s) / kOffsets;
    s.lag_xcorr += xcorr_lag(v, tr.v_true) / kOffsets;
  }
  s.step50 = step_50(make);
  return s;
}

TEST(VelocityEstimator, EdgeKalmanBeatsThesisFilterOnQuantizedHip) {
  const Score bw = score(thesis_filter());
  const Score ek = score(edge_kalman());
  std::printf("hip, 0.0031 rad/count at 100 Hz, 0.05-0.2 rad/s with steps (38 s, 10 cell phases):\n");
  std::printf("  %-34s %10s %12s %12s %10s\n", "estimator", "RMS rad/s", "RMS steady", "lag xcorr s", "step 50% s");
  std::printf("  %-34s %10.4f %12.4f %12.4f %10.4f\n", "difference + Butterworth 6 Hz", bw.rms, bw.rms_steady,
              bw.lag_xcorr, bw.step50);
  std::printf("  %-34s %10.4f %12.4f %12.4f %10.4f\n", "edge Kalman (q = 0.01)", ek.rms, ek.rms_steady,
              ek.lag_xcorr, ek.step50);
  EXPECT_LT(ek.rms, bw.rms);
  EXPECT_LT(ek.rms_steady, bw.rms_steady);
  EXPECT_LE(ek.lag_xcorr, bw.lag_xcorr);
  EXPECT_LE(ek.step50, bw.step50);
  // Sanity of the yardstick: the thesis filter's delay is its group delay √2/(2π·6 Hz) = 37.5 ms
  // plus the difference's half tick (5 ms), ≈ 42 ms; quantization moves it by a few ms.
  EXPECT_NEAR(bw.step50, 0.0425, 0.01);
}

TEST(VelocityEstimator, ThesisFilterPassesAFineRampExactly) {
  // On an unquantized ramp the difference is exact and the filter's DC gain is 1.
  const DifferenceButterworthModel m = make_difference_butterworth(6.0, 100.0);
  DifferenceButterworthState st;
  double v = 0;
  for (int k = 0; k < 300; ++k) v = difference_butterworth_step(m, st, 0.01 + 0.15 * k * kDt);
  EXPECT_NEAR(v, 0.15, 1e-9);
}

TEST(VelocityEstimator, EdgeKalmanConvergesOnConstantSpeed) {
  for (double speed : {0.05, 0.1, 0.2, -0.15}) {
    const EdgeKalmanModel m = make_edge_kalman(kRes, kDt, 0.01);
    EdgeKalmanState st;
    double worst = 0;
    for (int k = 0; k < 1000; ++k) {
      const double t = k * kDt;
      const double v = edge_kalman_step(m, st, t, static_cast<std::int64_t>(std::floor((0.3 + speed * t) / kRes)));
      if (t > 5.0) worst = std::max(worst, std::fabs(v - speed));
    }
    // After 5 s only the quantization ripple is left: below 10 % of the 0.2 rad/s range, i.e.
    // under a tenth of the 0.307 rad/s a raw difference jumps by.
    EXPECT_LT(worst, 0.02) << speed;
  }
}

TEST(VelocityEstimator, EdgeKalmanDecaysWhenTheJointStops) {
  const EdgeKalmanModel m = make_edge_kalman(kRes, kDt, 0.01);
  EdgeKalmanState st;
  double theta = 0.3, v = 0;
  for (int k = 0; k < 300; ++k) {  // 3 s at 0.2 rad/s, then stop dead for 1 s
    if (k < 200) theta += 0.2 * kDt;
    v = edge_kalman_step(m, st, k * kDt, static_cast<std::int64_t>(std::floor(theta / kRes)));
    if (k == 199) {
      EXPECT_NEAR(v, 0.2, 0.03);
    }
  }
  // With no edge for 1 s the cell bounds the speed: |v| must have fallen near zero.
  EXPECT_LT(std::fabs(v), 0.01);
}

TEST(VelocityEstimator, EdgeKalmanUsesTimestampsAndCountsBadOnes) {
  // Jittered sample times (±2 ms): with the timestamps used, the estimate is unaffected.
  const EdgeKalmanModel m = make_edge_kalman(kRes, kDt, 0.01);
  EdgeKalmanState st;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  double v = 0;
  double t = 0;
  for (int k = 0; k < 1000; ++k) {
    t = k * kDt + jitter(rng);
    v = edge_kalman_step(m, st, t, static_cast<std::int64_t>(std::floor((0.3 + 0.1 * t) / kRes)));
  }
  EXPECT_NEAR(v, 0.1, 0.02);
  EXPECT_EQ(st.bad_timestamps, 0u);
  edge_kalman_step(m, st, t, st.count);  // the same timestamp again
  edge_kalman_step(m, st, std::nan(""), st.count);
  EXPECT_EQ(st.bad_timestamps, 2u);
  EXPECT_TRUE(std::isfinite(st.v));
}

TEST(VelocityEstimator, FloatInstantiation) {
  EdgeKalmanModelf m = make_edge_kalman(0.0031f, 0.01f, 0.01f);
  EdgeKalmanStatef st;
  float v = 0;
  for (int k = 0; k < 1000; ++k) {
    const float t = static_cast<float>(k) * 0.01f;
    v = edge_kalman_step(m, st, t, static_cast<std::int64_t>(std::floor((0.3f + 0.1f * t) / 0.0031f)));
  }
  EXPECT_NEAR(v, 0.1f, 0.02f);
  const DifferenceButterworthModelTpl<float> bm = make_difference_butterworth(6.0f, 100.0f);
  DifferenceButterworthStateTpl<float> bs;
  float vb = 0;
  for (int k = 0; k < 300; ++k) vb = difference_butterworth_step(bm, bs, 0.1f * static_cast<float>(k) * 0.01f);
  EXPECT_NEAR(vb, 0.1f, 1e-4f);
  std::string why;
  EXPECT_TRUE(is_valid_edge_kalman(m, &why)) << why;
  m.resolution = 0.0f;
  EXPECT_FALSE(is_valid_edge_kalman(m, &why));
  EXPECT_NE(why.find("resolution"), std::string::npos);
}

}  // namespace
}  // namespace hexplorer::control
