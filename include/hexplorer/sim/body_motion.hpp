#pragma once
/// \file body_motion.hpp
/// Rigid-body frames of the walking robot and the exact integration of a planar body
/// motion (thesis axes everywhere: y up).
///  world {W}:  inertial, ground at y = 0;
///  body {B}:   p_W = R_y(yaw) p_B + (x, height, z);
///  leg {L_i}:  p_B = R_y(δ_i) p_L + ρ (cos δ_i, 0, −sin δ_i)   (robot_model.hpp).
#include <Eigen/Core>

#include "hexplorer/gait/support_velocity.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::sim {

/// Planar pose of the body: position of its origin in {W} and yaw about y [m, rad].
struct BodyPose {
  double x = 0.0, z = 0.0, yaw = 0.0;
  double height = 0.245;  ///< body origin above the ground [m]
};

/// R_y(a) applied to p: (x cos a + z sin a, y, −x sin a + z cos a).
inline Eigen::Vector3d rotate_y(double a, const Eigen::Vector3d& p) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * p.x() + s * p.z(), p.y(), -s * p.x() + c * p.z()};
}

inline Eigen::Vector3d world_from_body(const BodyPose& X, const Eigen::Vector3d& p_B) {
  return rotate_y(X.yaw, p_B) + Eigen::Vector3d(X.x, X.height, X.z);
}

inline Eigen::Vector3d body_from_world(const BodyPose& X, const Eigen::Vector3d& p_W) {
  return rotate_y(-X.yaw, p_W - Eigen::Vector3d(X.x, X.height, X.z));
}

inline Eigen::Vector3d body_from_leg(const LegModel& leg, double rho, const Eigen::Vector3d& p_L) {
  const double c = std::cos(leg.delta), s = std::sin(leg.delta);
  return rotate_y(leg.delta, p_L) + Eigen::Vector3d(rho * c, 0.0, -rho * s);
}

inline Eigen::Vector3d leg_from_body(const LegModel& leg, double rho, const Eigen::Vector3d& p_B) {
  const double c = std::cos(leg.delta), s = std::sin(leg.delta);
  return rotate_y(-leg.delta, p_B - Eigen::Vector3d(rho * c, 0.0, -rho * s));
}

/// The pose after `dt` of constant body-frame velocity (v_x, v_z) and yaw rate ω_y,
/// integrated exactly: the body's origin runs along a circular arc,
///   p(dt) = p0 + ∫₀^dt R_y(yaw0 + ω s) (v_x, 0, v_z) ds.
inline BodyPose integrate_body(const BodyPose& X, const gait::BodyInputs& I, double dt) {
  BodyPose out = X;
  const double w = I.wy;
  double ix, iz;  // ∫ R_y(yaw0 + w s) (vx, 0, vz) ds, components x and z
  if (std::abs(w * dt) < 1e-9) {
    const Eigen::Vector3d v = rotate_y(X.yaw + 0.5 * w * dt, Eigen::Vector3d(I.vx, 0, I.vz));
    ix = v.x() * dt;
    iz = v.z() * dt;
  } else {
    // ∫ cos(a0 + w s) ds = (sin a1 − sin a0)/w, ∫ sin(a0 + w s) ds = (cos a0 − cos a1)/w
    const double a0 = X.yaw, a1 = X.yaw + w * dt;
    const double Ic = (std::sin(a1) - std::sin(a0)) / w, Is = (std::cos(a0) - std::cos(a1)) / w;
    ix = I.vx * Ic + I.vz * Is;
    iz = -I.vx * Is + I.vz * Ic;
  }
  out.x += ix;
  out.z += iz;
  out.yaw += w * dt;
  return out;
}

}  // namespace hexplorer::sim
