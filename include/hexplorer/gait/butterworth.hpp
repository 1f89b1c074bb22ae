#pragma once
/// \file butterworth.hpp
/// Second-order Butterworth low-pass section, designed by the bilinear transform with
/// frequency pre-warping.  Used as the input filter of §3.2 (f_c = 0.6 Hz at f_s = 10 Hz,
/// eq. 3.31) and the joint-velocity filters of §5.2.1 (6 Hz at 100 Hz).
///
/// Design.  Analog prototype H(s) = ω_a² / (s² + √2 ω_a s + ω_a²).  The bilinear map
/// s = (2/T)(z − 1)/(z + 1) sends the analog frequency ω_a to the digital frequency
/// ω = (2/T) atan(ω_a T/2); pre-warping ω_a = (2/T) tan(π f_c / f_s) puts the −3.01 dB
/// point exactly at f_c.  With K = tan(π f_c / f_s) and n = 1 + √2 K + K²:
///     b0 = b2 = K²/n,  b1 = 2K²/n,  a1 = 2(K² − 1)/n,  a2 = (1 − √2 K + K²)/n,
///     y[k] = b0 x[k] + b1 x[k−1] + b2 x[k−2] − a1 y[k−1] − a2 y[k−2].
/// Gain 1 at DC, 1/√2 at f_c, 0 at Nyquist (double zero at z = −1); both poles inside
/// the unit circle for every 0 < f_c < f_s/2.
///
/// Model apart from memory: `ButterworthLowpass2` holds the coefficients (designed once,
/// at configuration), `ButterworthState2` the filter memory (transposed direct form II,
/// two numbers), `ButterworthBank<S, N>` the memory of N channels sharing one design.
/// Real-time safe: `butterworth_step` / `butterworth_reset` do no allocation, throw
/// nothing, and have no loops beyond the N channels.
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

/// Coefficients of one 2nd-order Butterworth low-pass section (the model).
template <typename S>
struct ButterworthLowpass2 {
  S b0{1}, b1{0}, b2{0};  ///< numerator of H(z) = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)
  S a1{0}, a2{0};         ///< denominator (a0 = 1); the default is a pass-through
  S f_c{0};               ///< cut-off frequency [Hz] it was designed for
  S f_s{0};               ///< sample rate [Hz] it was designed for
};

/// The filter memory of one channel (transposed direct form II).
template <typename S>
struct ButterworthState2 {
  S s1{0}, s2{0};
};

/// The memory of N channels filtered with one design (e.g. N = 4 for the input
/// I(t) = {v_x, v_z, ω_y, heave}, N = 3 for the joint velocities of one leg).
template <typename S, std::size_t N>
struct ButterworthBank {
  std::array<ButterworthState2<S>, N> channel{};
};

/// Why (f_c, f_s) is not a valid design, or nullptr if it is: 0 < f_c < f_s/2, finite.
inline const char* butterworth_lowpass_error(double f_c, double f_s) noexcept {
  if (!std::isfinite(f_c) || !std::isfinite(f_s)) return "non-finite frequency";
  if (!(f_s > 0.0)) return "sample rate must be positive";
  if (!(f_c > 0.0)) return "cut-off frequency must be positive";
  if (!(f_c < 0.5 * f_s)) return "cut-off frequency must be below the Nyquist frequency f_s/2";
  return nullptr;
}

/// Configuration-time check of (f_c, f_s); writes the reason to `why` when it fails.
inline bool is_valid_butterworth_lowpass(double f_c, double f_s, std::string* why = nullptr) {
  const char* error = butterworth_lowpass_error(f_c, f_s);
  if (error != nullptr && why != nullptr) *why = error;
  return error == nullptr;
}

/// Designs the low-pass section for cut-off f_c [Hz] at sample rate f_s [Hz] (bilinear
/// transform, pre-warped at f_c).  Precondition: `is_valid_butterworth_lowpass(f_c, f_s)`;
/// an invalid pair gives the pass-through section (b0 = 1) instead of NaNs.
template <typename S>
ButterworthLowpass2<S> design_butterworth_lowpass(const S& f_c, const S& f_s) noexcept {
  using std::sqrt;
  using std::tan;
  ButterworthLowpass2<S> c;
  c.f_c = f_c;
  c.f_s = f_s;
  if (butterworth_lowpass_error(value_of(f_c), value_of(f_s)) != nullptr) return c;
  const S K = tan(S(kPi<double>) * f_c / f_s);  // pre-warped ω_a T/2
  const S K2 = K * K;
  const S r2 = sqrt(S(2));
  const S n = S(1) + r2 * K + K2;
  c.b0 = K2 / n;
  c.b1 = S(2) * K2 / n;
  c.b2 = K2 / n;
  c.a1 = S(2) * (K2 - S(1)) / n;
  c.a2 = (S(1) - r2 * K + K2) / n;
  return c;
}

/// Sets the memory to the steady state of a constant input x0 (output x0, no transient).
template <typename S>
void butterworth_reset(const ButterworthLowpass2<S>& c, ButterworthState2<S>& st,
                       const S& x0) noexcept {
  st.s1 = x0 * (S(1) - c.b0);   // y − b0 x with y = x = x0 (DC gain 1)
  st.s2 = x0 * (c.b2 - c.a2);
}

/// One sample: returns y[k] for input x[k] and updates the memory.
template <typename S>
S butterworth_step(const ButterworthLowpass2<S>& c, ButterworthState2<S>& st,
                   const S& x) noexcept {
  const S y = c.b0 * x + st.s1;
  st.s1 = c.b1 * x - c.a1 * y + st.s2;
  st.s2 = c.b2 * x - c.a2 * y;
  return y;
}

/// Resets all N channels to the steady state of x0.
template <typename S, std::size_t N>
void butterworth_reset(const ButterworthLowpass2<S>& c, ButterworthBank<S, N>& bank,
                       const std::array<S, N>& x0) noexcept {
  for (std::size_t k = 0; k < N; ++k) butterworth_reset(c, bank.channel[k], x0[k]);
}

/// One sample on N channels: returns y[k] per channel.
template <typename S, std::size_t N>
std::array<S, N> butterworth_step(const ButterworthLowpass2<S>& c, ButterworthBank<S, N>& bank,
                                  const std::array<S, N>& x) noexcept {
  std::array<S, N> y{};
  for (std::size_t k = 0; k < N; ++k) y[k] = butterworth_step(c, bank.channel[k], x[k]);
  return y;
}

}  // namespace hexplorer::gait
