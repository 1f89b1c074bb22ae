// Forward kinematics over 10⁶ poses, the C++ loop the Python binding runs
// (python/src/kinematics.cpp: cold start per row, foot and flag written to arrays), as the
// reference of python/bench/bench_fk.py (target: Python ≤ 1.5× this; docs/python.md).
// The poses: a low-discrepancy sequence over leg 1's joint box, the same formula as the
// Python script's.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "hexplorer/kinematics/kinematics.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

constexpr std::size_t kPoses = 1000000;

std::vector<double> batch_poses(const LegGeometry& g) {
  std::vector<double> q(3 * kPoses);
  const auto frac = [](double x) { return x - std::floor(x); };
  for (std::size_t k = 0; k < kPoses; ++k) {
    const double d = static_cast<double>(k);
    q[3 * k] = g.L1_min + (g.L1_max - g.L1_min) * frac(d * 0.6180339887498949);
    q[3 * k + 1] = g.L2_min + (g.L2_max - g.L2_min) * frac(d * 0.7548776662466927);
    q[3 * k + 2] = g.theta3_min + (g.theta3_max - g.theta3_min) * frac(d * 0.5698402909980532);
  }
  return q;
}

void BM_ForwardKinematicsBatch1M(benchmark::State& state) {
  const LegGeometry g = bench::shipped_robot().legs[0].geometry;
  const std::vector<double> q = batch_poses(g);
  std::vector<double> foot(3 * kPoses);
  std::vector<unsigned char> ok(kPoses);
  for (auto _ : state) {
    LegKinematicState st;
    for (std::size_t k = 0; k < kPoses; ++k) {
      reset_to_home(g, st);
      const FkResult r = forward_kinematics(g, JointCoords{q[3 * k], q[3 * k + 1], q[3 * k + 2]}, st);
      ok[k] = r.converged();
      foot[3 * k] = st.p_LegFoot(0), foot[3 * k + 1] = st.p_LegFoot(1), foot[3 * k + 2] = st.p_LegFoot(2);
    }
    benchmark::DoNotOptimize(foot.data());
    benchmark::DoNotOptimize(ok.data());
  }
  state.counters["poses"] = static_cast<double>(kPoses);
}
BENCHMARK(BM_ForwardKinematicsBatch1M)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hexplorer
