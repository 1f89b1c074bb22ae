#pragma once
/// \file body_height.hpp
/// Body-height loop of the support legs (thesis §5.2.1).  The gait commands purely planar
/// support-foot motion (eq. 3.26 has a zero y row), and the legs have no vertical joint, so
/// height is held by a position loop on the foot's vertical coordinate in its leg frame
/// whose output is a vertical foot velocity ADDED to the commanded foot velocity before the
/// joint velocities are solved (eq. 4.20):
///     e = y_ref − y_foot,     v_y = sat_{±v_max}( k_p e + I ),     I ← I + k_i e Δt,
///     v_LegFoot ← v_LegFoot + (0, v_y, 0).
/// y is up in {L_i}; y_ref is the support height (negative: below the hip) minus the heave
/// input (a raised body puts the feet further below the hips).  A foot that sits too high
/// (body sagged, y_foot > y_ref) gets v_y < 0: the leg pushes down and lifts the body.
///
/// Anti-windup: clamping, as in velocity_pi.hpp (no integration while saturated in the
/// error's direction) and |I| ≤ integral_limit.  k_i = 0 gives the P loop the thesis used.
/// Model apart from state; templated on S; real-time safe: no allocation, no exceptions,
/// no loops.
#include <cmath>
#include <string>

#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::control {

template <typename S>
struct BodyHeightModelTpl {
  S kp{2};                  ///< [1/s]: vertical velocity per metre of height error
  S ki = S(0.5);                ///< [1/s²]
  S integral_limit = S(0.005);  ///< |I| bound [m/s]
  S v_max = S(0.01);            ///< |v_y| bound [m/s]
  S dt = S(0.01);               ///< period [s] (the 100 Hz leg loop)
};
using BodyHeightModel = BodyHeightModelTpl<double>;

template <typename S>
struct BodyHeightStateTpl {
  S integral{0};  ///< I [m/s]
};
using BodyHeightState = BodyHeightStateTpl<double>;

/// Configuration-time check: kp, v_max, dt > 0; ki, integral_limit ≥ 0; all finite.
template <typename S>
bool is_valid_body_height(const BodyHeightModelTpl<S>& m, std::string* why = nullptr) {
  auto pos = [](const S& x) { return std::isfinite(value_of(x)) && value_of(x) > 0.0; };
  auto nonneg = [](const S& x) { return std::isfinite(value_of(x)) && value_of(x) >= 0.0; };
  const char* e = nullptr;
  if (!pos(m.kp) || !pos(m.v_max) || !pos(m.dt)) e = "kp, v_max and dt must be finite and > 0";
  else if (!nonneg(m.ki) || !nonneg(m.integral_limit)) e = "ki and integral_limit must be finite and >= 0";
  if (e != nullptr && why != nullptr) *why = e;
  return e == nullptr;
}

/// Clears the integrator (when the leg touches down and becomes a support leg).
template <typename S>
void body_height_reset(BodyHeightStateTpl<S>& st, const S& integral = S(0)) noexcept {
  st.integral = integral;
}

/// One period: desired and measured foot height in {L_i} [m] → vertical foot velocity
/// v_y [m/s] in {L_i}, |v_y| ≤ v_max.  Non-finite inputs give 0 and leave I alone.
template <typename S>
S body_height_step(const BodyHeightModelTpl<S>& m, BodyHeightStateTpl<S>& st, const S& y_ref,
                   const S& y_foot) noexcept {
  if (!hexplorer::detail::finite_value(y_ref) || !hexplorer::detail::finite_value(y_foot)) return S(0);
  const S e = y_ref - y_foot;
  S i_next = st.integral + m.ki * e * m.dt;
  if (value_of(i_next) > value_of(m.integral_limit)) i_next = m.integral_limit;
  if (value_of(i_next) < -value_of(m.integral_limit)) i_next = -m.integral_limit;
  const double u_candidate = value_of(S(m.kp * e + i_next)), ev = value_of(e);
  const double vmax = value_of(m.v_max);
  const bool winding = (u_candidate > vmax && ev > 0.0) || (u_candidate < -vmax && ev < 0.0);
  if (!winding) st.integral = i_next;
  const S v = m.kp * e + st.integral;
  if (value_of(v) > vmax) return m.v_max;
  if (value_of(v) < -vmax) return S(-m.v_max);
  return v;
}

/// The support-foot velocity with the height correction added: v_LegFoot + (0, v_y, 0).
template <typename S>
Vec3<S> add_height_correction(const Vec3<S>& v_LegFoot, const S& v_y) {
  Vec3<S> v = v_LegFoot;
  v(1) += v_y;
  return v;
}

}  // namespace hexplorer::control
