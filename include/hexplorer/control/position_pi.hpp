#pragma once
/// \file position_pi.hpp
/// Joint position controller of the transfer phase (thesis §5.2.2): PI that never
/// overshoots, from one end of the joint travel to the other (an overshoot there trips
/// the E-stop switch just outside the soft limit).
///
/// The thesis tuned plain PI gains for no overshoot over the full travel, which makes
/// short moves sluggish and still overshoots when the friction changes.  Here no overshoot
/// comes from the structure instead:
///  1. A shaped setpoint r(t) runs from the current position to the target with speed
///     ≤ v_max and acceleration ≤ a_max, braking on the curve |ṙ| ≤ √(2 a_max |target − r|);
///     it is clamped at the target, so r itself never passes it.
///  2. The position loop outputs a VELOCITY, sent through the joint's feed-forward map
///     (which inverts the dead zone and the friction the open-loop runs saw):
///         v_cmd = ṙ + τ_m r̈ + k_p (r − q) + I,     PWM = FF(v_cmd).
///     With the map exact the joint follows ṗ ≈ v_cmd through its motor lag τ_m (τ_m q̈ +
///     q̇ = v_cmd), so the τ_m r̈ term makes it follow r exactly and the error obeys
///     τ_m ë + ė + k_p e = 0: critically damped (no overshoot of r, hence of the target)
///     for k_p ≤ 1/(4 τ_m).  Without the τ_m r̈ term a joint that tracks r at cruise runs
///     a_max τ_m faster than ṙ while braking and passes the target (0.6 mm on the screw
///     model of the test).  v_max below the map's full-PWM speed keeps headroom so the loop
///     does not saturate on the way.
///  5. A braking envelope on the measured distance to go, |v_cmd| ≤ min(√(2 a_max|e|), k_p|e|)
///     toward the target (+|I|), covers a map that runs the joint faster than it says.
///  3. The integrator (velocity units) runs only when the setpoint has arrived and the joint
///     is within `integral_band` of the target; it is reset when the error changes sign and
///     bounded by `integral_limit`.  It removes the stall short of the target that a map
///     with too small a dead zone leaves, without the wind-up that drives a plain PI past it.
///  4. Arrival: once r = target, |target − q| ≤ tolerance and the joint's coast (its last
///     measured speed × τ_m) would not carry it past the target, the output is 0 (the screws and
///     the hip gearbox are not back-drivable, so the joint stays); it re-engages only when
///     the target moves by more than the tolerance or the joint is pushed 2·tolerance off.
///     Pick tolerance ≥ 1.5 counts so the quantized encoder cannot dither around it.
///
/// Model apart from state; templated on S; real-time safe: no allocation, no exceptions,
/// no loops beyond the ≤ 16-knot map lookup.
#include <cmath>
#include <string>

#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::control {

template <typename S>
struct PositionPiModelTpl {
  FeedforwardMapTpl<S> feedforward;  ///< velocity → PWM (the joint's §5.2.1 map)
  S kp{4};                  ///< position gain [1/s]; ≤ 1/(4 τ_m) for a critically damped joint
  S ki{2};                  ///< integral gain [1/s²]
  S integral_band = S(0.002);   ///< the integrator runs within this distance of the target [unit]
  S integral_limit = S(0.002);  ///< |I| bound [unit/s]
  S v_max = S(0.02);            ///< setpoint speed limit [unit/s], < the map's speed at |PWM| = 1
  S a_max = S(0.1);             ///< setpoint acceleration limit [unit/s²]
  S motor_tau = S(0);           ///< the joint's velocity time constant τ_m [s], for the τ_m r̈ term
  S tolerance = S(5e-5);        ///< arrival tolerance [unit]
  S dt = S(0.01);               ///< control period [s]
};
using PositionPiModel = PositionPiModelTpl<double>;

template <typename S>
struct PositionPiStateTpl {
  S target{0};       ///< the target being approached [unit]
  S r{0}, r_dot{0};  ///< shaped setpoint [unit], [unit/s]
  S integral{0};     ///< I [unit/s]
  S last_error{0};   ///< target − q at the previous step (sign changes reset I)
  S q_prev{0};       ///< the previous measurement (for the coast check at arrival)
  bool arrived{true};
  bool primed{false};
};
using PositionPiState = PositionPiStateTpl<double>;

template <typename S>
struct PositionPiOutputTpl {
  S pwm{0};         ///< duty in [−1, 1]
  S v_command{0};   ///< velocity sent through the map [unit/s]
  S r{0}, r_dot{0}; ///< setpoint this step
  bool arrived{false};
};
using PositionPiOutput = PositionPiOutputTpl<double>;

/// Configuration-time check: valid map; kp, v_max, a_max, tolerance, dt > 0; ki, band,
/// limit ≥ 0; v_max < the map's full-PWM speed in both directions.
template <typename S>
bool is_valid_position_pi(const PositionPiModelTpl<S>& m, std::string* why = nullptr) {
  auto fail = [&](const std::string& e) {
    if (why != nullptr) *why = e;
    return false;
  };
  std::string map_why;
  if (!is_valid_feedforward_map(m.feedforward, &map_why)) return fail("feed-forward map: " + map_why);
  auto pos = [](const S& x) { return std::isfinite(value_of(x)) && value_of(x) > 0.0; };
  auto nonneg = [](const S& x) { return std::isfinite(value_of(x)) && value_of(x) >= 0.0; };
  if (!pos(m.kp) || !pos(m.v_max) || !pos(m.a_max) || !pos(m.tolerance) || !pos(m.dt))
    return fail("kp, v_max, a_max, tolerance and dt must be finite and > 0");
  if (!nonneg(m.ki) || !nonneg(m.integral_band) || !nonneg(m.integral_limit) || !nonneg(m.motor_tau))
    return fail("ki, integral_band, integral_limit and motor_tau must be finite and >= 0");
  if (!(value_of(m.v_max) < value_of(feedforward_max_speed(m.feedforward))))
    return fail("v_max must be below the map's speed at |PWM| = 1 (headroom for the loop)");
  return true;
}

/// Holds position q [unit]: target = r = q, nothing integrated, arrived.
template <typename S>
void position_pi_reset(PositionPiStateTpl<S>& st, const S& q) noexcept {
  st.target = q;
  st.r = q;
  st.r_dot = S(0);
  st.integral = S(0);
  st.last_error = S(0);
  st.q_prev = q;
  st.arrived = true;
  st.primed = true;
}

/// One control period: target [unit] and measured position q [unit] → PWM.
/// A non-finite target or q stops the joint (PWM 0) and leaves the state alone.
///
/// `target_rate` [unit/s]: how fast the target itself moves (a late touch-down's landing
/// point carried with the ground; 0 for a fixed target, as in standing and homing).  A moving target is tracked, not approached:
/// the setpoint's braking curve and the braking envelope hold for the motion RELATIVE to
/// the target (ṙ = target_rate + the approach speed, |v_cmd − target_rate| ≤ the
/// envelope), a setpoint that lands on the target moves on with it, and there is no
/// arrival while it moves.  Without it the envelope's k_p |e| makes the joint a first-order
/// lag of 1/k_p (0.2 s) behind a moving target (a landing foot would meet the ground far
/// below the ground's speed).  The rate is fed forward as given, up to v_max; a non-finite
/// one counts as 0.
template <typename S>
PositionPiOutputTpl<S> position_pi_step(const PositionPiModelTpl<S>& m, PositionPiStateTpl<S>& st,
                                        const S& target, const S& q, const S& target_rate = S(0)) noexcept {
  using std::sqrt;
  PositionPiOutputTpl<S> out;
  if (!hexplorer::detail::finite_value(target) || !hexplorer::detail::finite_value(q)) return out;
  if (!st.primed) position_pi_reset(st, q);
  const double tol = value_of(m.tolerance);
  // (A non-finite rate is a still target.)
  const bool tracking = hexplorer::detail::finite_value(target_rate) && value_of(target_rate) != 0.0;
  S rate = tracking ? target_rate : S(0);
  if (value_of(rate) > value_of(m.v_max)) rate = m.v_max;
  if (value_of(rate) < -value_of(m.v_max)) rate = -m.v_max;

  // Re-engage on a new target or when pushed off an arrived target.  A moving target is
  // taken every period and keeps the loop engaged: on a coarse joint (the hip's tolerance is
  // several periods of its motion) it would otherwise stay latched, the P term pulling
  // against the fed rate.
  if (tracking) {
    if (st.arrived) {  // start the profile from where the joint is, at rest
      st.r = q;
      st.r_dot = S(0);
    }
    st.target = target;
    st.arrived = false;
  } else if (hexplorer::detail::abs_value(S(target - st.target)) > tol) {
    if (st.arrived) {  // start the profile from where the joint is, at rest
      st.r = q;
      st.r_dot = S(0);
    }
    st.target = target;
    st.arrived = false;
    st.integral = S(0);
  } else if (st.arrived && hexplorer::detail::abs_value(S(target - q)) > 2.0 * tol) {
    st.r = q;
    st.r_dot = S(0);
    st.arrived = false;
    st.integral = S(0);
  }
  if (st.arrived) {
    out.r = st.r;
    out.arrived = true;
    return out;
  }

  // 1. Shaped setpoint: braking curve, accel-limited, clamped at the target.  The position
  // error is taken against r(t_k), the setpoint at the measurement's time; ṙ and r̈ are
  // those of the coming period [t_k, t_k+1] (comparing q(t_k) with r(t_k+1) instead would
  // let the joint run one period ahead of the setpoint, and past the target at the end).
  const S r_now = st.r;
  const S d = st.target - st.r;
  const double dv = value_of(d);
  const S r_dot_prev = st.r_dot;
  if (dv != 0.0) {
    const S dist = dv > 0.0 ? d : S(-d);
    S v_des = sqrt(S(2) * m.a_max * dist);
    if (value_of(v_des) > value_of(m.v_max)) v_des = m.v_max;
    if (dv < 0.0) v_des = -v_des;
    if (tracking) {
      v_des += rate;
      if (value_of(v_des) > value_of(m.v_max)) v_des = m.v_max;
      if (value_of(v_des) < -value_of(m.v_max)) v_des = -m.v_max;
    }
    const S dv_max = m.a_max * m.dt;
    S change = v_des - st.r_dot;
    if (value_of(change) > value_of(dv_max)) change = dv_max;
    if (value_of(change) < -value_of(dv_max)) change = -dv_max;
    st.r_dot += change;
    const S r_next = st.r + st.r_dot * m.dt;
    const double after = value_of(S(st.target - r_next));
    if ((dv > 0.0 && after <= 0.0) || (dv < 0.0 && after >= 0.0)) {  // would pass: land on it
      st.r = st.target;
      st.r_dot = tracking ? rate : S(0);  // (and move on with a moving target)
    } else {
      st.r = r_next;
    }
  } else {
    st.r_dot = tracking ? rate : S(0);
  }
  const bool setpoint_done = value_of(st.r) == value_of(st.target);
  // r̈ of this step, bounded by a_max (the landing on the target is a jump of less than
  // a_max·Δt·(1 + …) in ṙ, not a real acceleration).
  S r_ddot = (st.r_dot - r_dot_prev) / m.dt;
  if (value_of(r_ddot) > value_of(m.a_max)) r_ddot = m.a_max;
  if (value_of(r_ddot) < -value_of(m.a_max)) r_ddot = -m.a_max;

  // 3. Integrator near the target only; reset on a sign change of the error.
  const S e_target = st.target - q;
  const double et = value_of(e_target);
  if ((et > 0.0) != (value_of(st.last_error) > 0.0)) st.integral = S(0);
  st.last_error = e_target;
  if (setpoint_done && std::fabs(et) < value_of(m.integral_band)) {
    st.integral += m.ki * e_target * m.dt;
    if (value_of(st.integral) > value_of(m.integral_limit)) st.integral = m.integral_limit;
    if (value_of(st.integral) < -value_of(m.integral_limit)) st.integral = -m.integral_limit;
  } else {
    st.integral = S(0);
  }

  // 4. Arrival: near the target, setpoint landed, and the distance the joint coasts once
  // the PWM is cut (≈ its speed × τ_m) does not carry it past the target.
  const double step_toward = value_of(S(q - st.q_prev)) * (et >= 0.0 ? 1.0 : -1.0);
  st.q_prev = q;
  const double coast = step_toward > 0.0 ? step_toward / value_of(m.dt) * value_of(m.motor_tau) : 0.0;
  const bool passes_next = step_toward >= std::fabs(et);  // would pass within a period anyway
  if (!tracking && setpoint_done && std::fabs(et) <= tol && (coast <= std::fabs(et) || passes_next)) {
    st.arrived = true;
    st.integral = S(0);
    out.r = st.r;
    out.arrived = true;
    return out;
  }

  // 2. Velocity command through the feed-forward map.
  S v_cmd = st.r_dot + m.motor_tau * r_ddot + m.kp * (r_now - q) + st.integral;
  // 5. Braking envelope on the MEASURED distance to go: toward the target |v_cmd| ≤
  // min(√(2 a_max |e|), k_p |e|) + |I|.  A map that drives the joint faster than it says (too
  // large a dead zone, too small a gain) lets the joint run ahead of r; the envelope still
  // brings it to rest at the target along a critically damped (k_p τ_m ≤ 1/4) approach.
  // (Relative to a moving target: the envelope bounds v_cmd − target_rate.)
  S v_rel = tracking ? S(v_cmd - rate) : v_cmd;
  if ((value_of(v_rel) > 0.0) == (et > 0.0)) {
    using std::fabs;
    const S dist = et > 0.0 ? e_target : S(-e_target);
    S env = sqrt(S(2) * m.a_max * dist);
    if (value_of(S(m.kp * dist)) < value_of(env)) env = m.kp * dist;
    env += et > 0.0 ? st.integral : S(-st.integral);
    if (value_of(env) < 0.0) env = S(0);
    if (value_of(v_rel) > value_of(env)) v_rel = env;
    if (value_of(v_rel) < -value_of(env)) v_rel = -env;
  }
  v_cmd = tracking ? S(rate + v_rel) : v_rel;
  const S v_lim = feedforward_max_speed(m.feedforward);
  if (value_of(v_cmd) > value_of(v_lim)) v_cmd = v_lim;
  if (value_of(v_cmd) < -value_of(v_lim)) v_cmd = -v_lim;
  out.v_command = v_cmd;
  out.pwm = feedforward_pwm(m.feedforward, v_cmd);
  out.r = st.r;
  out.r_dot = st.r_dot;
  return out;
}

}  // namespace hexplorer::control
