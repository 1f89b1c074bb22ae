#pragma once
// Log generators for the calib tests: geometry runs from a perturbed robot description (FK
// of the project, noise and gross outliers) and open-loop joint runs recorded from the plant.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "hexplorer/io/calib_logs.hpp"
#include "hexplorer/io/plant.hpp"
#include "hexplorer/io/robot_description.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace calib_test {

using namespace hexplorer;

inline RobotModel load_nominal() {
  const LoadResult r = load_robot_model(std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf");
  if (!r) throw std::runtime_error(r.error.message());
  return *r.model;
}

/// The truth of one leg: perturbed lengths and encoder offsets.
struct LegTruth {
  double dR[7] = {};                         ///< [m]
  double offset[3] = {};                     ///< true joint = reading + offset [m, m, rad]
  LegGeometry geometry;                      ///< assembled
};

/// Lengths perturbed uniformly within ±max_dR; offsets of up to ±screw_counts / ±hip_counts.
inline LegTruth perturb(const LegModel& leg, std::mt19937_64& rng, double max_dR = 2e-3,
                        double screw_counts = 80, double hip_counts = 5) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LegTruth t;
  t.geometry = leg.geometry;
  double* R[7] = {&t.geometry.R1, &t.geometry.R2, &t.geometry.R3, &t.geometry.R4,
                  &t.geometry.R5, &t.geometry.R6, &t.geometry.R7};
  for (int i = 0; i < 7; ++i) {
    t.dR[i] = max_dR * u(rng);
    *R[i] += t.dR[i];
  }
  t.offset[0] = screw_counts * u(rng) / leg.screw1.counts_per_unit;
  t.offset[1] = screw_counts * u(rng) / leg.screw2.counts_per_unit;
  t.offset[2] = hip_counts * u(rng) / leg.hip.counts_per_unit;
  if (!assemble_home(t.geometry)) throw std::runtime_error("perturbed leg does not assemble");
  return t;
}

struct GeometryLogSpec {
  int samples = 2000;
  double noise = 1e-4;            ///< per-axis Gaussian σ [m]
  double outlier_fraction = 0.01;
  double outlier_min = 5e-3, outlier_max = 20e-3;  ///< gross error magnitude [m]
  bool move_hip = true, move_L2 = true;
};

/// A geometry run of leg `leg_no`: random poses in the joint box, readings quantized to the
/// encoders (rounded), foot measured with noise and outliers.
inline std::vector<calib::GeometrySample> geometry_log(const LegModel& nominal, const LegTruth& truth, int leg_no,
                                                       std::mt19937_64& rng, const GeometryLogSpec& spec = {}) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, spec.noise);
  const LegGeometry& gn = nominal.geometry;
  const double cpu[3] = {nominal.screw1.counts_per_unit, nominal.screw2.counts_per_unit, nominal.hip.counts_per_unit};
  const double zero[3] = {gn.L1_min, gn.L2_min, 0.0};
  std::vector<calib::GeometrySample> out;
  NaturalCoords x;
  while (static_cast<int>(out.size()) < spec.samples) {
    const double q[3] = {gn.L1_min + (gn.L1_max - gn.L1_min) * u(rng),
                         spec.move_L2 ? gn.L2_min + (gn.L2_max - gn.L2_min) * u(rng) : 0.5 * (gn.L2_min + gn.L2_max),
                         spec.move_hip ? gn.theta3_min + (gn.theta3_max - gn.theta3_min) * u(rng) : 0.1};
    if (!assemble(truth.geometry, q[0], q[1], x)) continue;
    LegKinematicState st;
    st.natural = x;
    st.valid = true;
    if (!forward_kinematics(truth.geometry, JointCoords{q[0], q[1], q[2]}, st).converged()) continue;
    calib::GeometrySample s;
    s.t = 0.1 * static_cast<double>(out.size());
    s.leg = leg_no;
    double r[3];
    for (int j = 0; j < 3; ++j) r[j] = zero[j] + std::round((q[j] - truth.offset[j] - zero[j]) * cpu[j]) / cpu[j];
    s.L1 = r[0];
    s.L2 = r[1];
    s.theta3 = r[2];
    s.p_LegFoot = st.p_LegFoot + Eigen::Vector3d(n(rng), n(rng), n(rng));
    if (u(rng) < spec.outlier_fraction) {
      Eigen::Vector3d d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      s.p_LegFoot += d.normalized() * (spec.outlier_min + (spec.outlier_max - spec.outlier_min) * u(rng));
    }
    out.push_back(s);
  }
  return out;
}

/// An open-loop run of one joint of plant slot `slot` at 100 Hz, thesis-style (§5.2.1): for
/// each duty level, forward until `distance` is covered (or `timeout`), a pause, then
/// back the same way; a re-centring move when a slow level leaves the joint off-centre.
inline std::vector<calib::JointRunSample> record_open_loop(plant::Plant& plant, int slot, control::Joint joint,
                                                           const std::vector<double>& levels, double distance,
                                                           double timeout, double pause = 0.3) {
  using namespace std::chrono;
  const auto j = static_cast<std::size_t>(joint);
  const hal::Joint hj = static_cast<hal::Joint>(static_cast<int>(joint));
  const double cpu = plant.params(slot, hj).counts_per_unit;
  const int leg_no = slot + 1;
  std::vector<calib::JointRunSample> out;
  hal::Time t = plant.time(slot);
  const auto dt = milliseconds(10);
  double t_s = 0.0;
  double x_mid = 0.0;
  bool first = true;
  auto step = [&](double pwm) {
    plant.advance(slot, t);
    const hal::LegSensors s = plant.sense(slot);
    calib::JointRunSample r;
    r.t = t_s;
    r.leg = leg_no;
    r.joint = joint;
    r.pwm = pwm;
    r.count = s.counts[j];
    out.push_back(r);
    hal::LegCommands c;
    c.brake = false;
    c.estop_reset = true;
    c.pwm[j] = pwm;
    plant.set_commands(slot, c);
    t += dt;
    t_s += 0.01;
    const double x = static_cast<double>(s.counts[j]) / cpu;
    if (first) {
      x_mid = x;
      first = false;
    }
    return x;
  };
  auto run = [&](double pwm, double target_dx, double max_t) {
    const double x0 = step(pwm);
    double x = x0;
    for (double e = 0.01; e < max_t && std::abs(x - x0) < target_dx; e += 0.01) x = step(pwm);
    return x;
  };
  auto hold = [&](double seconds) {
    double x = 0;
    for (double e = 0; e < seconds; e += 0.01) x = step(0.0);
    return x;
  };
  double x = hold(pause);
  for (double u : levels) {
    run(u, distance, timeout);
    x = hold(pause);
    run(-u, distance, timeout);
    x = hold(pause);
    if (std::abs(x - x_mid) > 0.3 * distance) {
      const double dir = x > x_mid ? -1.0 : 1.0;
      run(0.6 * dir, std::abs(x - x_mid), 5.0);
      x = hold(pause);
    }
  }
  return out;
}

}  // namespace calib_test
