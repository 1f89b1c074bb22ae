#pragma once
/// \file velocity_estimator.hpp
/// Joint velocity from encoder samples taken at the 100 Hz control rate (thesis §5.2.1).
///
/// (a) The thesis's estimator: the backward difference of eq. 5.1,
///         θ̇_k ≈ (θ_k − θ_{k−1}) / Δt,
///     through the 2nd-order Butterworth low-pass of gait/butterworth.hpp (6 Hz at 100 Hz).
///     On the hip encoder (0.0031 rad/count) the difference is 0 or ±0.307 rad/s (one count
///     per tick) while the hip runs at 0–0.2 rad/s: the filter turns that pulse train into
///     its mean at the cost of ≈ 40 ms of delay and a ripple that grows as the speed falls
///     (the pulse rate, |v|/resolution, drops toward the cut-off).
///
/// (b) `EdgeKalman`: a Kalman filter on a constant-velocity model whose measurements are
///     the encoder EDGES, not the quantized counts.  The idea: between edges the count says
///     only "the joint is somewhere in this 0.0031 rad cell"; an edge says much more — the
///     joint was exactly on the cell boundary at some instant of the last sample period.
///       - State x = (θ, θ̇), white-noise acceleration of spectral density q (accel_psd):
///             predict over τ: θ += θ̇ τ,  P += F-propagation + q [τ³/3 τ²/2; τ²/2 τ].
///       - Count c means θ ∈ [c·r, (c+1)·r) (r = resolution).  When the count changes from
///         c₀ to c₁ between two samples, the boundaries crossed are the multiples of r
///         strictly between the two cells; their mean, (c₀ + c₁ + 1) r / 2, was reached at
///         an unknown time in the period, taken as its middle t_k − τ/2 (uniform: variance
///         θ̇² τ²/12 in position), plus the encoder's edge-placement jitter σ_e:
///             predict τ/2 → update z = (c₀ + c₁ + 1) r / 2, R = σ_e² + θ̂̇² τ²/12 → predict τ/2.
///       - No edge: the truth is still inside cell c.  If the prediction has left the cell,
///         it is projected back onto the crossed-but-unseen boundary with the same update
///         (estimate projection for an inequality constraint).  This is the "decay": a
///         joint that stops makes θ̂ run into the boundary, and the correlation P01 pulls
///         θ̂̇ down with it; the longer no edge comes, the lower the speed it allows.
///     The sample timestamps are used (τ = t_k − t_{k−1}), so a late or early tick does not
///     read as a speed change; a non-finite or non-increasing timestamp falls back to the
///     nominal period and is counted in `bad_timestamps`.
///     What it buys (tests/control/test_velocity_estimator.cpp, a quantized 0.05–0.2 rad/s
///     trajectory with steps): a lower RMS error than (a) at no more delay.  What it does
///     not model: backlash (the hip's 0.01 rad is crossed at every reversal), and the motor
///     (a known PWM could enter the prediction as an acceleration input; left to a plant-
///     aware variant).
///
/// Model apart from state; templated on S; real-time safe: no allocation, no exceptions,
/// no loops.
#include <cmath>
#include <cstdint>
#include <string>

#include "hexplorer/gait/butterworth.hpp"
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::control {

// ------------------------------------------------------------------ (a) the thesis's filter

template <typename S>
struct DifferenceButterworthModelTpl {
  S dt = S(0.01);                              ///< sample period [s]
  gait::ButterworthLowpass2<S> filter{};   ///< 2nd-order low-pass on the difference
};
using DifferenceButterworthModel = DifferenceButterworthModelTpl<double>;

template <typename S>
struct DifferenceButterworthStateTpl {
  S q_prev{0};                          ///< the previous position [unit]
  gait::ButterworthState2<S> filter{};  ///< filter memory
  bool primed{false};                   ///< false until the first sample
};
using DifferenceButterworthState = DifferenceButterworthStateTpl<double>;

/// The thesis's filter: cut-off f_c [Hz] at sample rate f_s [Hz] (6 Hz at 100 Hz, §5.2.1).
template <typename S>
DifferenceButterworthModelTpl<S> make_difference_butterworth(const S& f_c = S(6), const S& f_s = S(100)) {
  DifferenceButterworthModelTpl<S> m;
  m.dt = S(1) / f_s;
  m.filter = gait::design_butterworth_lowpass(f_c, f_s);
  return m;
}

/// Starts at position q [unit] and velocity v [unit/s] with no transient.
template <typename S>
void difference_butterworth_reset(const DifferenceButterworthModelTpl<S>& m,
                                  DifferenceButterworthStateTpl<S>& st, const S& q,
                                  const S& v = S(0)) noexcept {
  st.q_prev = q;
  gait::butterworth_reset(m.filter, st.filter, v);
  st.primed = true;
}

/// One sample of position q [unit] → filtered velocity [unit/s] (eq. 5.1, then the filter).
/// The first sample primes the state and returns 0.
template <typename S>
S difference_butterworth_step(const DifferenceButterworthModelTpl<S>& m,
                              DifferenceButterworthStateTpl<S>& st, const S& q) noexcept {
  if (!st.primed) {
    difference_butterworth_reset(m, st, q);
    return S(0);
  }
  const S raw = (q - st.q_prev) / m.dt;  // (5.1)
  st.q_prev = q;
  return gait::butterworth_step(m.filter, st.filter, raw);
}

// ------------------------------------------------------------------ (b) edge Kalman filter

template <typename S>
struct EdgeKalmanModelTpl {
  S resolution = S(0.0031);      ///< joint units per encoder count (hip: 0.0031 rad)
  S dt = S(0.01);                ///< nominal sample period [s] (fallback for a bad timestamp)
  S accel_psd = S(0.01);         ///< q, white-noise acceleration density [(unit/s²)²·s]: larger = faster, noisier
  S edge_jitter = S(0.00031);    ///< σ_e, an edge's position error about its nominal boundary [unit]
  S initial_speed_std = S(0.3);  ///< σ of θ̇ at the first sample [unit/s]
};
using EdgeKalmanModel = EdgeKalmanModelTpl<double>;
using EdgeKalmanModelf = EdgeKalmanModelTpl<float>;

template <typename S>
struct EdgeKalmanStateTpl {
  std::int64_t count{0};       ///< the last count seen
  S t_prev{0};                 ///< its timestamp [s]
  S q{0}, v{0};                ///< estimate: position [unit], velocity [unit/s]
  S P00{0}, P01{0}, P11{0};    ///< covariance of (q, v)
  bool primed{false};          ///< false until the first sample
  std::uint32_t bad_timestamps{0};  ///< samples whose Δt was not finite and > 0
};
using EdgeKalmanState = EdgeKalmanStateTpl<double>;
using EdgeKalmanStatef = EdgeKalmanStateTpl<float>;

/// A model for `resolution` [unit/count] sampled every `dt` [s], with edge jitter 0.1
/// count.  A smaller accel PSD q trades delay for ripple (the hip's q = 0.01 at 0.0031 rad:
/// LegNodeConfig::estimator_psd, docs/tuning.md); for a lead screw scale q by (speed
/// range)², e.g. (0.025 / 0.3)² · 0.01 ≈ 7e-5 (m/s²)²·s.
template <typename S>
EdgeKalmanModelTpl<S> make_edge_kalman(const S& resolution, const S& dt, const S& accel_psd) {
  EdgeKalmanModelTpl<S> m;
  m.resolution = resolution;
  m.dt = dt;
  m.accel_psd = accel_psd;
  m.edge_jitter = S(0.1) * resolution;
  m.initial_speed_std = S(100) * resolution / dt;
  return m;
}

/// Configuration-time check: resolution, dt, accel_psd, initial_speed_std > 0,
/// edge_jitter ≥ 0, all finite.
template <typename S>
bool is_valid_edge_kalman(const EdgeKalmanModelTpl<S>& m, std::string* why = nullptr) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  const char* e = nullptr;
  if (!positive(value_of(m.resolution))) e = "resolution must be finite and > 0";
  else if (!positive(value_of(m.dt))) e = "dt must be finite and > 0";
  else if (!positive(value_of(m.accel_psd))) e = "accel_psd must be finite and > 0";
  else if (!positive(value_of(m.initial_speed_std))) e = "initial_speed_std must be finite and > 0";
  else if (!std::isfinite(value_of(m.edge_jitter)) || value_of(m.edge_jitter) < 0.0)
    e = "edge_jitter must be finite and >= 0";
  if (e != nullptr && why != nullptr) *why = e;
  return e == nullptr;
}

namespace detail {
template <typename S>
void edge_kalman_predict(const EdgeKalmanModelTpl<S>& m, EdgeKalmanStateTpl<S>& st, const S& tau) noexcept {
  const S qt = m.accel_psd * tau;
  st.q += st.v * tau;
  st.P00 += tau * (S(2) * st.P01 + tau * st.P11) + qt * tau * tau / S(3);
  st.P01 += tau * st.P11 + qt * tau / S(2);
  st.P11 += qt;
}
template <typename S>
void edge_kalman_update(EdgeKalmanStateTpl<S>& st, const S& z, const S& R) noexcept {
  const S s = st.P00 + R;
  if (!(value_of(s) > 0.0)) return;
  const S k0 = st.P00 / s, k1 = st.P01 / s;
  const S r = z - st.q;
  st.q += k0 * r;
  st.v += k1 * r;
  st.P11 -= k1 * st.P01;
  st.P00 -= k0 * st.P00;
  st.P01 -= k0 * st.P01;
}
template <typename S>
S edge_kalman_measurement_variance(const EdgeKalmanModelTpl<S>& m, const EdgeKalmanStateTpl<S>& st,
                                   const S& tau) noexcept {
  const S vt = st.v * tau;
  return m.edge_jitter * m.edge_jitter + vt * vt / S(12);
}
}  // namespace detail

/// Starts at count `count`, time t [s], velocity v [unit/s]: θ̂ in the middle of the cell.
template <typename S>
void edge_kalman_reset(const EdgeKalmanModelTpl<S>& m, EdgeKalmanStateTpl<S>& st, const S& t,
                       std::int64_t count, const S& v = S(0)) noexcept {
  st.count = count;
  st.t_prev = t;
  st.q = (S(static_cast<double>(count)) + S(0.5)) * m.resolution;
  st.v = v;
  st.P00 = m.resolution * m.resolution / S(12);
  st.P01 = S(0);
  st.P11 = m.initial_speed_std * m.initial_speed_std;
  st.primed = true;
}

/// One sample: encoder `count` read at time t [s] → velocity estimate [unit/s] at t.
/// The first sample primes the state and returns 0.
template <typename S>
S edge_kalman_step(const EdgeKalmanModelTpl<S>& m, EdgeKalmanStateTpl<S>& st, const S& t,
                   std::int64_t count) noexcept {
  if (!st.primed) {
    edge_kalman_reset(m, st, t, count);
    return st.v;
  }
  S tau = t - st.t_prev;
  if (!hexplorer::detail::finite_value(tau) || !(value_of(tau) > 0.0)) {
    tau = m.dt;
    ++st.bad_timestamps;
  }
  st.t_prev = t;
  if (count != st.count) {
    // An edge: the mean crossed boundary was reached, on average, mid-period.
    const S half = tau / S(2);
    detail::edge_kalman_predict(m, st, half);
    const S z = S(0.5 * static_cast<double>(count + st.count + 1)) * m.resolution;
    detail::edge_kalman_update(st, z, detail::edge_kalman_measurement_variance(m, st, tau));
    detail::edge_kalman_predict(m, st, half);
    st.count = count;
  } else {
    // No edge: the joint is still in [c r, (c+1) r); project a prediction that left it.
    detail::edge_kalman_predict(m, st, tau);
    const S lo = S(static_cast<double>(count)) * m.resolution;
    const S hi = lo + m.resolution;
    const S R = detail::edge_kalman_measurement_variance(m, st, tau);
    if (value_of(st.q) > value_of(hi)) detail::edge_kalman_update(st, hi, R);
    else if (value_of(st.q) < value_of(lo)) detail::edge_kalman_update(st, lo, R);
  }
  return st.v;
}

}  // namespace hexplorer::control
