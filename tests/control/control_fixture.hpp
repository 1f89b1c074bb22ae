#pragma once
// Shared models for the control tests: a first-order-plus-integrator joint with an H-bridge
// dead band and Coulomb/static friction, and the synthetic quantized hip trajectory.
#include <cmath>
#include <cstdint>
#include <vector>

#include "hexplorer/control/feedforward_map.hpp"

namespace hexplorer::test {

/// τ v̇ = K (u_e − u_c sgn v) − v,  q̇ = v;  u_e = PWM through the dead band u_dz; a joint
/// at rest stays until |u_e| > u_s (static friction); friction never reverses it.
struct JointPlant {
  double K_fwd = 0.030, K_rev = 0.028;  ///< speed per effective duty [unit/s]
  double u_dz = 0.04;                   ///< H-bridge dead band [duty]
  double u_c = 0.08;                    ///< Coulomb friction [duty]
  double u_s = 0.10;                    ///< static friction [duty]
  double tau = 0.04;                    ///< motor time constant [s]
  double q = 0.0, v = 0.0;

  /// The plant's true steady-state map (what a perfect open-loop calibration measures).
  control::FeedforwardMap true_map() const {
    const double d0 = u_dz + u_c;
    return control::make_linear_feedforward_map(d0, K_fwd * (1.0 - d0), d0, K_rev * (1.0 - d0));
  }
  void step(double u, double h) {
    const double au = std::fabs(u);
    const double ue = au > u_dz ? std::copysign(au - u_dz, u) : 0.0;
    if (v == 0.0 && std::fabs(ue) <= u_s) return;  // stuck
    const double s = v != 0.0 ? std::copysign(1.0, v) : std::copysign(1.0, ue);
    const double K = s > 0.0 ? K_fwd : K_rev;
    const double v_ss = K * (ue - u_c * s);
    double v_new = v + h * (v_ss - v) / tau;
    if (v_new * s <= 0.0) v_new = 0.0;  // friction stops it; it does not push it back
    v = v_new;
    q += v * h;
  }
};

/// A lead screw (1.1 µm/count, ≈ 25 mm/s at full PWM).
inline JointPlant screw_plant() { return JointPlant{}; }

/// The hip (0.0031 rad/count, ≈ 0.3 rad/s at full PWM).
inline JointPlant hip_plant() {
  JointPlant p;
  p.K_fwd = 0.36;
  p.K_rev = 0.34;
  p.u_dz = 0.05;
  p.u_c = 0.10;
  p.u_s = 0.13;
  p.tau = 0.06;
  return p;
}

/// A calibration that is off: speeds scaled by (1 + gain_error), dead-zone edges by
/// (1 + dead_zone_error).
inline control::FeedforwardMap mis_calibrated(const JointPlant& p, double gain_error, double dead_zone_error) {
  const double d0 = p.u_dz + p.u_c;
  const double d = d0 * (1.0 + dead_zone_error);
  return control::make_linear_feedforward_map(d, (1.0 + gain_error) * p.K_fwd * (1.0 - d0), d,
                                              (1.0 + gain_error) * p.K_rev * (1.0 - d0));
}

/// The synthetic hip velocity profile [rad/s] at time t [s] (38 s): rest, plateaus at
/// 0.05, 0.1, 0.2, 0.15 rad/s, reversals to −0.1, −0.2, −0.05, a 0.05–0.2 rad/s sine, rest;
/// every change a step.
inline double hip_velocity_profile(double t) {
  if (t >= 30.0 && t < 34.0) return 0.125 + 0.075 * std::sin(2.0 * 3.14159265358979323846 * 0.5 * (t - 30.0));
  static constexpr double kEnd[] = {2, 6, 10, 14, 18, 22, 26, 30, 34, 38};
  static constexpr double kV[] = {0, 0.05, 0.1, 0.2, 0.15, -0.1, -0.2, -0.05, 0, 0};
  for (int i = 0; i < 10; ++i)
    if (t < kEnd[i]) return kV[i];
  return 0.0;
}
inline constexpr double kHipProfileDuration = 38.0;

/// Samples of the trajectory at 100 Hz: true velocity and the encoder count floor(θ/r),
/// θ integrated exactly (100 sub-steps a tick) from θ(0) = offset.
struct QuantizedTrajectory {
  std::vector<double> t, v_true;
  std::vector<std::int64_t> count;
};
inline QuantizedTrajectory make_hip_trajectory(double offset, double resolution = 0.0031, double dt = 0.01) {
  QuantizedTrajectory tr;
  const int n = static_cast<int>(kHipProfileDuration / dt);
  double theta = offset;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    if (k > 0)
      for (int j = 0; j < 100; ++j) theta += hip_velocity_profile(t - dt + (j + 0.5) * dt / 100.0) * dt / 100.0;
    tr.t.push_back(t);
    tr.v_true.push_back(hip_velocity_profile(t));
    tr.count.push_back(static_cast<std::int64_t>(std::floor(theta / resolution)));
  }
  return tr;
}

}  // namespace hexplorer::test
