#pragma once
/// \file velocity_pi.hpp
/// Joint velocity controller of the support phase (thesis §5.2.1): PI on the velocity
/// error plus the piecewise-linear feed-forward term of feedforward_map.hpp,
///     u = sat( FF(v_ref) + k_p e + I ),   e = v_ref − v_meas,   I ← I + k_i e Δt,
/// with sat the PWM saturation to [−1, 1].  The feed-forward term dominates (the thesis
/// runs the hip "nearly open loop" with very small gains); the PI removes what the map
/// misses (load, friction drift).
///
/// Anti-windup: CLAMPING (conditional integration).  The integrator is not advanced on a
/// tick where the unsaturated output already exceeds [−1, 1] and the error would push it
/// further out (sign e = sign u); it is also bounded to |I| ≤ integral_limit [PWM].  So
/// after a saturated stretch (stall, blocked leg) the output leaves saturation as soon as
/// the error changes sign, with no wound-up integral to unwind.
///
/// Model apart from state: `VelocityPiModelTpl` (map, gains, limits; immutable after
/// configuration) and `VelocityPiStateTpl` (the integral).  Real-time safe: no allocation,
/// no exceptions, one bounded map lookup per step.  Templated on the scalar S.
#include <string>

#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::control {

template <typename S>
struct VelocityPiModelTpl {
  FeedforwardMapTpl<S> feedforward;  ///< velocity → PWM feed-forward (§5.2.1, Fig. 5.3)
  S kp{0};                ///< proportional gain [PWM per unit/s]
  S ki{0};                ///< integral gain [PWM per unit] (PWM per unit/s per s)
  S integral_limit = S(0.5);  ///< |I| ≤ integral_limit [PWM]
  S dt = S(0.01);             ///< control period [s] (100 Hz)
};
using VelocityPiModel = VelocityPiModelTpl<double>;

template <typename S>
struct VelocityPiStateTpl {
  S integral{0};         ///< I [PWM]
  bool saturated{false}; ///< the last output was clipped to ±1
};
using VelocityPiState = VelocityPiStateTpl<double>;

template <typename S>
struct VelocityPiOutputTpl {
  S pwm{0};           ///< duty in [−1, 1] (sign = direction)
  S feedforward{0};   ///< FF(v_ref) [PWM]
  S proportional{0};  ///< k_p e [PWM]
  S integral{0};      ///< I after this step [PWM]
  bool saturated{false};
};
using VelocityPiOutput = VelocityPiOutputTpl<double>;

/// Configuration-time check: valid map, gains ≥ 0, limit ≥ 0, period > 0, all finite.
template <typename S>
bool is_valid_velocity_pi(const VelocityPiModelTpl<S>& m, std::string* why = nullptr) {
  auto fail = [&](const std::string& e) {
    if (why != nullptr) *why = e;
    return false;
  };
  std::string map_why;
  if (!is_valid_feedforward_map(m.feedforward, &map_why)) return fail("feed-forward map: " + map_why);
  const double kp = value_of(m.kp), ki = value_of(m.ki), lim = value_of(m.integral_limit),
               dt = value_of(m.dt);
  if (!std::isfinite(kp) || kp < 0.0) return fail("kp must be finite and >= 0");
  if (!std::isfinite(ki) || ki < 0.0) return fail("ki must be finite and >= 0");
  if (!std::isfinite(lim) || lim < 0.0) return fail("integral_limit must be finite and >= 0");
  if (!std::isfinite(dt) || !(dt > 0.0)) return fail("dt must be finite and > 0");
  return true;
}

/// Clears the integrator (e.g. on a support → transfer switch or after an E-stop); an
/// optional initial integral [PWM] gives bumpless transfer from another controller.
template <typename S>
void velocity_pi_reset(VelocityPiStateTpl<S>& st, const S& integral = S(0)) noexcept {
  st.integral = integral;
  st.saturated = false;
}

/// One control period: reference v_ref and measured (filtered) v_meas [unit/s] → PWM.
/// Non-finite v_ref gives PWM 0; non-finite v_meas gives the feed-forward term alone.
template <typename S>
VelocityPiOutputTpl<S> velocity_pi_step(const VelocityPiModelTpl<S>& m, VelocityPiStateTpl<S>& st,
                                        const S& v_ref, const S& v_meas) noexcept {
  VelocityPiOutputTpl<S> out;
  if (!hexplorer::detail::finite_value(v_ref)) {  // a broken reference stops the joint (PWM 0)
    st.saturated = false;
    out.integral = st.integral;
    return out;
  }
  // A non-finite measurement (failed encoder / estimator) runs the joint on feed-forward
  // alone with the integrator frozen, rather than spreading NaN into the PWM.
  const S e = hexplorer::detail::finite_value(v_meas) ? S(v_ref - v_meas) : S(0);
  out.feedforward = feedforward_pwm(m.feedforward, v_ref);
  out.proportional = m.kp * e;
  // Candidate integral, bounded.
  S i_next = st.integral + m.ki * e * m.dt;
  if (value_of(i_next) > value_of(m.integral_limit)) i_next = m.integral_limit;
  if (value_of(i_next) < -value_of(m.integral_limit)) i_next = -m.integral_limit;
  const S u_candidate = out.feedforward + out.proportional + i_next;
  const double uc = value_of(u_candidate), ev = value_of(e);
  const bool winding = (uc > 1.0 && ev > 0.0) || (uc < -1.0 && ev < 0.0);  // clamping
  if (!winding) st.integral = i_next;
  const S u = out.feedforward + out.proportional + st.integral;
  out.integral = st.integral;
  out.saturated = value_of(u) > 1.0 || value_of(u) < -1.0;
  out.pwm = value_of(u) > 1.0 ? S(1) : (value_of(u) < -1.0 ? S(-1) : u);
  st.saturated = out.saturated;
  return out;
}

}  // namespace hexplorer::control
