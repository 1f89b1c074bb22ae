#pragma once
/// \file support_velocity.hpp
/// Support-foot velocity in the leg frame (thesis §3.1.6, eqs. 3.24–3.26) and the exact
/// relative foot path under constant inputs (§4.2.2, eqs. 4.24–4.25, 4.28).
///
/// Frames (leg_numbering.hpp): body frame {B} with x_B toward leg 1, y_B up,
/// z_B = x_B × y_B; leg frame {L_i} at the hip, origin ρ (cos δ_i, 0, −sin δ_i) in {B},
/// rotated by δ_i about +y_B (x_L = (cos δ, 0, −sin δ), z_L = (sin δ, 0, cos δ) in {B}).
/// Inputs I(t) = {v_x, v_z, ω_y} (eq. 3.1): the body's horizontal velocity [m/s] in {B} and
/// its yaw rate [rad/s] about y_B; `heave` [m] is a body-height offset (a position, so it
/// does not enter the horizontal velocity; the 100 Hz height loop handles it, §5.2.1).
///
/// A support foot is still in the world.  Relative to {L_i} it moves with (3.24)
///     v_foot/L = −v_L − Ω × r_foot/L,
/// which resolved in {L_i} is eq. 3.26, in the horizontal pair p = (x, z):
///     ẋ = a − ω z,       a = v_z sin δ − v_x cos δ                          (3.26, 4.24)
///     ż = b + ω (ρ + x), b = −v_x sin δ − v_z cos δ,   ω = ω_y
/// (checked here by differentiating the world-fixed foot seen from the moving leg frame:
/// tests/gait/test_support_velocity.cpp).  The y row is 0.
///
/// Exact solution (4.24 is linear with constant coefficients).  For ω ≠ 0 the velocity is
/// ω J (p − C) with J(u, w) = (−w, u) and the fixed point C = (−ρ − b/ω, a/ω), so p rotates
/// by the angle ω t about C (counter-clockwise in (x, z) for ω > 0):
///     p(t) = C + R(ω t) (p₀ − C),        R(θ) = [cos θ, −sin θ; sin θ, cos θ].
/// Written with v₀ = ṗ(0) it is regular as ω → 0 (where it becomes the line 4.28):
///     p(t) = p₀ + (sin θ / ω) v₀ + ((1 − cos θ) / ω) J v₀,   θ = ω t.
///
/// Erratum, eq. 4.25 (z row).  Expanding C + R(θ)(p₀ − C) gives
///     x(t) = −sin θ z₀ + cos θ (x₀ + ρ) − ρ + (v_x/ω)[sin δ − sin δ cos θ − cos δ sin θ]
///                                            + (v_z/ω)[cos δ + sin δ sin θ − cos δ cos θ]
///     z(t) =  cos θ z₀ + sin θ (x₀ + ρ)       + (v_x/ω)[cos δ cos θ − sin δ sin θ − cos δ]
///                                            + (v_z/ω)[sin δ − sin δ cos θ − cos δ sin θ].
/// The x row is printed correctly.  The z row as printed repeats the x row's v_x bracket
/// [sin δ − sin δ cos θ − cos δ sin θ] and has v_z[cos δ − sin δ sin θ + cos δ cos θ]:
/// at t = 0 it gives z(0) = z₀ + 2 v_z cos δ / ω (not z₀) and ż(0) = −v_x cos δ − v_z sin δ
/// + ω (x₀ + ρ) (not b + ω (ρ + x₀)), so it solves neither the initial condition nor 4.24.
/// Eq. 4.28 (ω = 0) is printed correctly.
///
/// Real-time safe: templated on the scalar S, no allocation, no exceptions, no loops.
#include <cmath>

#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

/// The supervisory inputs I(t) (eq. 3.1), in the body frame {B}.
template <typename S>
struct BodyInputsTpl {
  S vx{};     ///< body velocity along x_B [m/s]
  S vz{};     ///< body velocity along z_B [m/s]
  S wy{};     ///< yaw rate about y_B [rad/s]
  S heave{};  ///< body height offset [m] (positive raises the body)
};
using BodyInputs = BodyInputsTpl<double>;
using BodyInputsf = BodyInputsTpl<float>;

/// The planar relative motion of a support foot under constant inputs (eq. 4.24):
///     ẋ = a − ω z,   ż = b + ω (ρ + x),   (x, z) the foot in {L_i} [m].
template <typename S>
struct FootMotionTpl {
  S a{};      ///< v_z sin δ − v_x cos δ [m/s]
  S b{};      ///< −v_x sin δ − v_z cos δ [m/s]
  S omega{};  ///< ω_y [rad/s]
  S rho{};    ///< ρ, the hip's distance from the body axis [m]
};
using FootMotion = FootMotionTpl<double>;

/// Support-foot velocity relative to {L_i} [m/s], expressed in {L_i} (eq. 3.26), for a leg
/// at angle δ [rad] and hip radius ρ [m], foot at p_LegFoot [m] in {L_i}.  y component 0.
template <typename S>
Vec3<S> support_foot_velocity(const BodyInputsTpl<S>& I, S delta, S rho,
                              const Vec3<S>& p_LegFoot) {
  using std::cos;
  using std::sin;
  const S cd = cos(delta), sd = sin(delta);
  return Vec3<S>(I.vz * sd - I.vx * cd - I.wy * p_LegFoot(2),           // (3.26) row 1
                 S(0),                                                  // (3.26) row 2
                 -I.vx * sd - I.vz * cd + I.wy * (rho + p_LegFoot(0)));  // (3.26) row 3
}

/// The coefficients of eq. 4.24 for a leg at angle δ [rad] and hip radius ρ [m].
template <typename S>
FootMotionTpl<S> foot_motion(const BodyInputsTpl<S>& I, S delta, S rho) {
  using std::cos;
  using std::sin;
  const S cd = cos(delta), sd = sin(delta);
  FootMotionTpl<S> m;
  m.a = I.vz * sd - I.vx * cd;   // (4.24) row 1, constant part
  m.b = -I.vx * sd - I.vz * cd;  // (4.24) row 2, constant part
  m.omega = I.wy;
  m.rho = rho;
  return m;
}

/// The motion under the reversed inputs −I(t) (a, b, ω negated; ρ kept), §4.2.3.
template <typename S>
FootMotionTpl<S> reversed_motion(const FootMotionTpl<S>& m) {
  FootMotionTpl<S> r;
  r.a = -m.a;
  r.b = -m.b;
  r.omega = -m.omega;
  r.rho = m.rho;
  return r;
}

/// True when the motion is identically zero (a = b = ω = 0): every foot stands still.
template <typename S>
bool is_still(const FootMotionTpl<S>& m) {
  return value_of(m.a) == 0.0 && value_of(m.b) == 0.0 && value_of(m.omega) == 0.0;
}

/// (ẋ, ż) of eq. 4.24 at the horizontal point p = (x, z) [m]; result [m/s].
template <typename S>
Vec2<S> foot_velocity_at(const FootMotionTpl<S>& m, const Vec2<S>& p_xz) {
  return Vec2<S>(m.a - m.omega * p_xz(1),                // (4.24) ẋ
                 m.b + m.omega * (m.rho + p_xz(0)));     // (4.24) ż
}

/// J v: v rotated by +90° in (x, z), J(u, w) = (−w, u).
template <typename S>
Vec2<S> perp(const Vec2<S>& v) {
  return Vec2<S>(-v(1), v(0));
}

namespace support_detail {
/// sin(x)/x, with its Taylor series near 0 (truncation x⁶/5040 < 2e-22 there).
template <typename S>
S sinc(const S& x) {
  using std::sin;
  if (detail::abs_value(x) < 1e-3) {
    const S x2 = x * x;
    return S(1) - x2 / S(6) + x2 * x2 / S(120);
  }
  return sin(x) / x;
}
}  // namespace support_detail

/// Exact solution of eq. 4.24 after time t [s] from p₀ = p_xz [m] (the corrected eq. 4.25;
/// eq. 4.28 when ω = 0):  p(t) = p₀ + (sin θ/ω) v₀ + ((1 − cos θ)/ω) J v₀, θ = ω t,
/// evaluated as t·sinc(θ) and ½ ω t² sinc²(θ/2), so it is regular at ω = 0.
template <typename S>
Vec2<S> foot_position_after(const FootMotionTpl<S>& m, const Vec2<S>& p_xz, S t) {
  using support_detail::sinc;
  const Vec2<S> v0 = foot_velocity_at(m, p_xz);
  const S theta = m.omega * t;
  const S k_s = t * sinc(theta);                                  // sin θ / ω
  const S sh = sinc(S(theta / S(2)));
  const S k_c = S(0.5) * m.omega * t * t * sh * sh;              // (1 − cos θ) / ω
  return p_xz + k_s * v0 + k_c * perp(v0);                        // (4.25 corrected)
}

}  // namespace hexplorer::gait
