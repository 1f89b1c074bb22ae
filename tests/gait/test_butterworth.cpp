// Second-order Butterworth low-pass, bilinear transform with pre-warping (butterworth.hpp).
#include "hexplorer/gait/butterworth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace {

using hexplorer::gait::ButterworthBank;
using hexplorer::gait::ButterworthLowpass2;
using hexplorer::gait::ButterworthState2;
using hexplorer::gait::butterworth_reset;
using hexplorer::gait::butterworth_step;
using hexplorer::gait::design_butterworth_lowpass;
using hexplorer::gait::is_valid_butterworth_lowpass;
constexpr double kPi = hexplorer::kPi<double>;

// H(z) = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²) at z = e^{jωT}, ω = 2π f.
std::complex<double> response(const ButterworthLowpass2<double>& c, double f, double fs) {
  const std::complex<double> zi = std::polar(1.0, -2.0 * kPi * f / fs);  // z⁻¹
  return (c.b0 + c.b1 * zi + c.b2 * zi * zi) / (1.0 + c.a1 * zi + c.a2 * zi * zi);
}

struct Design {
  double fc, fs;
};
// The thesis's two uses (§3.2 input filter, §5.2.1 velocity filter) and a few others.
const Design kDesigns[] = {{0.6, 10.0}, {6.0, 100.0}, {1.0, 1000.0}, {20.0, 50.0}, {4.9, 10.0}};

TEST(Butterworth, UnitDcGain) {
  for (const Design& d : kDesigns) {
    const auto c = design_butterworth_lowpass(d.fc, d.fs);
    // Rounding in 1 + a1 + a2 = 4K²/n grows as (f_c/f_s)⁻²: 4e-12 at 1 Hz / 1 kHz.
    EXPECT_NEAR((c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2), 1.0, 1e-10);
    EXPECT_NEAR(std::abs(response(c, 0.0, d.fs)), 1.0, 1e-10);
  }
}

TEST(Butterworth, MinusThreeDecibelsExactlyAtCutoff) {
  // Pre-warping puts |H| = 1/√2 (−3.0103 dB) at f_c itself, not at a warped frequency.
  for (const Design& d : kDesigns) {
    const auto c = design_butterworth_lowpass(d.fc, d.fs);
    const double g = std::abs(response(c, d.fc, d.fs));
    EXPECT_NEAR(g, 1.0 / std::sqrt(2.0), 1e-12) << d.fc << " Hz at " << d.fs << " Hz";
    EXPECT_NEAR(20.0 * std::log10(g), -3.0103, 1e-4);
    EXPECT_NEAR(std::abs(response(c, 0.5 * d.fs, d.fs)), 0.0, 1e-9);  // zero at Nyquist
  }
}

TEST(Butterworth, MagnitudeIsTheWarpedAnalogButterworth) {
  // |H(e^{jωT})|² = 1/(1 + (tan(πf/fs)/tan(πfc/fs))⁴): maximally flat, monotone.
  for (const Design& d : kDesigns) {
    const auto c = design_butterworth_lowpass(d.fc, d.fs);
    double prev = 2.0;
    for (double f = 0.0; f < 0.5 * d.fs; f += d.fs / 1000.0) {
      const double ratio = std::tan(kPi * f / d.fs) / std::tan(kPi * d.fc / d.fs);
      const double g = std::abs(response(c, f, d.fs));
      EXPECT_NEAR(g, 1.0 / std::sqrt(1.0 + std::pow(ratio, 4)), 1e-10);
      EXPECT_LE(g, prev + 1e-15);
      prev = g;
    }
  }
}

TEST(Butterworth, SimulatedSineAtCutoffHasTheAnalyticalGain) {
  // Drive the difference equation (not the coefficients) at f_c and f_c/3: the
  // steady-state amplitude and phase match H(e^{jωT}).
  for (const Design& d : kDesigns) {
    const auto c = design_butterworth_lowpass(d.fc, d.fs);
    for (const double f : {d.fc, d.fc / 3.0}) {
      ButterworthState2<double> st;
      const int n_settle = std::max(static_cast<int>(50.0 * d.fs / d.fc), 2000), n = 20000;
      // Least-squares fit y ≈ A sin w + B cos w (2×2 normal equations).
      double sss = 0.0, scc = 0.0, ssc = 0.0, sys = 0.0, syc = 0.0;
      for (int k = 0; k < n_settle + n; ++k) {
        const double w = 2.0 * kPi * f * k / d.fs;
        const double y = butterworth_step(c, st, std::sin(w));
        if (k >= n_settle) {
          const double sw = std::sin(w), cw = std::cos(w);
          sss += sw * sw;
          scc += cw * cw;
          ssc += sw * cw;
          sys += y * sw;
          syc += y * cw;
        }
      }
      const double det = sss * scc - ssc * ssc;
      const double A = (sys * scc - syc * ssc) / det, B = (syc * sss - sys * ssc) / det;
      // y = |H| sin(w + arg H) = Re(H) sin w + Im(H) cos w.
      const std::complex<double> h = response(c, f, d.fs);
      EXPECT_NEAR(A, h.real(), 1e-6) << f << " Hz at " << d.fs << " Hz";
      EXPECT_NEAR(B, h.imag(), 1e-6) << f << " Hz at " << d.fs << " Hz";
      if (f == d.fc) {
        EXPECT_NEAR(std::hypot(A, B), 1.0 / std::sqrt(2.0), 1e-6);
      }
    }
  }
}

TEST(Butterworth, StepResponseOvershootOfASecondOrderButterworth) {
  // ζ = 1/√2: overshoot e^{−π} ≈ 4.32 %; the rise to the peak is monotone.
  for (const Design& d : {Design{0.6, 10.0}, Design{6.0, 100.0}, Design{1.0, 1000.0}}) {
    const auto c = design_butterworth_lowpass(d.fc, d.fs);
    ButterworthState2<double> st;
    double y = 0.0, prev = 0.0, peak = 0.0;
    bool rising = true;
    const int n = static_cast<int>(20.0 * d.fs / d.fc);
    for (int k = 0; k < n; ++k) {
      y = butterworth_step(c, st, 1.0);
      if (rising && y < prev) rising = false;
      if (rising) {
        EXPECT_GE(y, prev);
      }
      peak = std::max(peak, y);
      prev = y;
    }
    // Sampled at f_c/f_s = 0.06 the peak is 4.57 %, at 0.001 it is 4.32 %.
    EXPECT_NEAR(peak - 1.0, std::exp(-kPi), 0.004) << d.fc << " Hz at " << d.fs << " Hz";
    EXPECT_NEAR(y, 1.0, 1e-6);  // settled
  }
}

TEST(Butterworth, RiseTimeOfTheInputFilter) {
  // Eq. 3.31: t_r ≈ 1.8/ω_c; the 0.6 Hz filter should take ≈ 0.48 s (10 % → 90 %).
  const auto c = design_butterworth_lowpass(0.6, 10.0);
  ButterworthBank<double, 1> b;
  const double fs_fine = 10.0;
  double t10 = -1, t90 = -1;
  for (int k = 0; k < 100; ++k) {
    const double y = butterworth_step(c, b, std::array<double, 1>{1.0})[0];
    if (t10 < 0 && y >= 0.1) t10 = k / fs_fine;
    if (t90 < 0 && y >= 0.9) t90 = k / fs_fine;
  }
  const double tr = t90 - t10;
  EXPECT_NEAR(tr, 1.8 / (2.0 * kPi * 0.6), 0.15);
}

TEST(Butterworth, StableForEveryCutoffBelowNyquist) {
  for (double ratio = 1e-4; ratio < 0.5; ratio += 1e-3) {
    const auto c = design_butterworth_lowpass(ratio, 1.0);
    // Poles: roots of z² + a1 z + a2.
    const std::complex<double> disc = std::sqrt(std::complex<double>(c.a1 * c.a1 - 4.0 * c.a2));
    const std::complex<double> p1 = 0.5 * (-c.a1 + disc), p2 = 0.5 * (-c.a1 - disc);
    EXPECT_LT(std::abs(p1), 1.0) << ratio;
    EXPECT_LT(std::abs(p2), 1.0) << ratio;
  }
  // Bounded input → bounded output, and the impulse response dies out.
  const auto c = design_butterworth_lowpass(6.0, 100.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ButterworthState2<double> st;
  for (int k = 0; k < 100000; ++k) EXPECT_LE(std::abs(butterworth_step(c, st, u(rng))), 1.2);
  ButterworthState2<double> imp;
  double y = butterworth_step(c, imp, 1.0);
  for (int k = 0; k < 2000; ++k) y = butterworth_step(c, imp, 0.0);
  EXPECT_LT(std::abs(y), 1e-12);
}

TEST(Butterworth, ResetStartsAtSteadyState) {
  const auto c = design_butterworth_lowpass(0.6, 10.0);
  ButterworthState2<double> st;
  butterworth_reset(c, st, 0.07);
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(butterworth_step(c, st, 0.07), 0.07, 1e-15);
}

TEST(Butterworth, BankFiltersChannelsIndependently) {
  const auto c = design_butterworth_lowpass(0.6, 10.0);
  ButterworthBank<double, 4> bank;  // I(t) = {v_x, v_z, ω_y, heave}
  butterworth_reset(c, bank, {0.0, 0.01, 0.0, -0.24});
  std::array<ButterworthState2<double>, 4> single{};
  for (std::size_t k = 0; k < 4; ++k) butterworth_reset(c, single[k], std::array{0.0, 0.01, 0.0, -0.24}[k]);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int t = 0; t < 500; ++t) {
    const std::array<double, 4> x{u(rng), u(rng), u(rng), u(rng)};
    const std::array<double, 4> y = butterworth_step(c, bank, x);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(y[k], butterworth_step(c, single[k], x[k]));
  }
}

TEST(Butterworth, InvalidDesignIsRejectedAndPassesThrough) {
  std::string why;
  EXPECT_TRUE(is_valid_butterworth_lowpass(0.6, 10.0, &why));
  EXPECT_FALSE(is_valid_butterworth_lowpass(5.0, 10.0, &why));
  EXPECT_NE(why.find("Nyquist"), std::string::npos);
  EXPECT_FALSE(is_valid_butterworth_lowpass(-1.0, 10.0, &why));
  EXPECT_FALSE(is_valid_butterworth_lowpass(1.0, 0.0, &why));
  EXPECT_FALSE(is_valid_butterworth_lowpass(std::nan(""), 10.0));
  const auto c = design_butterworth_lowpass(7.0, 10.0);
  ButterworthState2<double> st;
  EXPECT_DOUBLE_EQ(butterworth_step(c, st, 0.3), 0.3);
}

TEST(Butterworth, FloatScalar) {
  const auto c = design_butterworth_lowpass(6.0f, 100.0f);
  ButterworthState2<float> st;
  float y = 0.0f;
  for (int k = 0; k < 1000; ++k) y = butterworth_step(c, st, 1.0f);
  EXPECT_NEAR(y, 1.0f, 1e-5f);
  EXPECT_NEAR(c.b0 + c.b1 + c.b2, 1.0f + c.a1 + c.a2, 1e-6f);
}

}  // namespace
