// Leg kinematics speed (targets: warm FK ≤ 60 ns, IK ≤ 100 ns, joint velocities ≤ 60 ns,
// one leg, double).  Inputs are precomputed support trajectories at 100 Hz so the warm start
// sees what a leg controller sees: 0.5 mm of foot travel per call at U_max.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "hexplorer/kinematics/kinematics.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

struct Trajectory {
  std::vector<JointCoords> q;
  std::vector<Eigen::Vector3d> p;
  NaturalCoords start;
};

// A closed loop at the support height: 0.5 mm steps around an ellipse in the horizontal
// workspace, so the sequence can repeat without a jump.
const Trajectory& support_loop() {
  static const Trajectory t = [] {
    Trajectory tr;
    const LegGeometry g = bench::shipped_robot().legs[0].geometry;
    const double y = -0.235, a = 0.025, b = 0.03;  // inside the slice v ∈ [0.07, 0.145]
    const int n = 400;  // circumference ≈ 0.17 m → ≈ 0.43 mm per step
    for (int i = 0; i < n; ++i) {
      const double s = 2 * kPi<double> * i / n;
      const Eigen::Vector3d p(0.108 + a * std::cos(s), y, b * std::sin(s));
      JointCoords q;
      if (inverse_kinematics(g, p, q) != IkStatus::kOk) std::abort();
      tr.q.push_back(q);
      tr.p.push_back(p);
    }
    if (!assemble(g, tr.q[0].L1, tr.q[0].L2, tr.start)) std::abort();
    return tr;
  }();
  return t;
}

void BM_ForwardKinematicsWarm(benchmark::State& state) {
  const LegGeometry g = bench::shipped_robot().legs[0].geometry;
  const Trajectory& t = support_loop();
  LegKinematicState st;
  st.natural = t.start;
  st.valid = true;
  const FkOptions o;  // defaults: tolerance 1e-10 m, cap 8
  std::size_t i = 0;
  long iterations = 0;
  for (auto _ : state) {
    const FkResult r = forward_kinematics(g, t.q[i], st, o);
    benchmark::DoNotOptimize(st.p_LegFoot);
    iterations += r.iterations;
    if (++i == t.q.size()) i = 0;
  }
  state.counters["newton_steps"] =
      benchmark::Counter(double(iterations) / double(state.iterations()));
}
BENCHMARK(BM_ForwardKinematicsWarm);

void BM_ForwardKinematicsCold(benchmark::State& state) {
  const LegGeometry g = bench::shipped_robot().legs[0].geometry;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<JointCoords> qs;
  for (int k = 0; k < 256; ++k)
    qs.push_back({g.L1_min + (g.L1_max - g.L1_min) * u(rng),
                  g.L2_min + (g.L2_max - g.L2_min) * u(rng),
                  g.theta3_min + (g.theta3_max - g.theta3_min) * u(rng)});
  LegKinematicState st;
  std::size_t i = 0;
  long iterations = 0;
  for (auto _ : state) {
    reset_to_home(g, st);  // from the home pose, as after homing
    const FkResult r = forward_kinematics(g, qs[i], st);
    benchmark::DoNotOptimize(st.p_LegFoot);
    iterations += r.iterations;
    if (++i == qs.size()) i = 0;
  }
  state.counters["newton_steps"] =
      benchmark::Counter(double(iterations) / double(state.iterations()));
}
BENCHMARK(BM_ForwardKinematicsCold);

void BM_InverseKinematics(benchmark::State& state) {
  const LegGeometry g = bench::shipped_robot().legs[0].geometry;
  const Trajectory& t = support_loop();
  std::size_t i = 0;
  JointCoords q;
  for (auto _ : state) {
    const IkStatus s = inverse_kinematics(g, t.p[i], q);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(q);
    if (++i == t.p.size()) i = 0;
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_JointVelocities(benchmark::State& state) {
  const LegGeometry g = bench::shipped_robot().legs[0].geometry;
  const Trajectory& t = support_loop();
  // Kinematic states along the loop, solved beforehand: this times eq. 4.20's inverse only.
  std::vector<LegKinematicState> states;
  LegKinematicState st;
  st.natural = t.start;
  st.valid = true;
  for (const JointCoords& q : t.q) {
    forward_kinematics(g, q, st);
    states.push_back(st);
  }
  const Eigen::Vector3d v(-0.03, 0.001, 0.04);
  Eigen::Vector3d qdot;
  std::size_t i = 0;
  for (auto _ : state) {
    const JacobianStatus s = joint_velocities(g, states[i], v, qdot);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(qdot);
    if (++i == states.size()) i = 0;
  }
}
BENCHMARK(BM_JointVelocities);

}  // namespace
}  // namespace hexplorer
