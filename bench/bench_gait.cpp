// Gait speed (BM_GaitTick, one brain step plus six leg steps with margins and foot
// planning, double; target ≤ 3 µs median) and the workspace ray distance.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <string>

#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

const RobotModel& robot() { return bench::shipped_robot(); }

void run_gait_tick(benchmark::State& state, gait::MarginMethod margin, gait::FootholdMethod foothold) {
  gait::GaitConfig c;
  c.margin = margin;
  c.foothold = foothold;
  gait::GaitModels g;
  std::string why;
  if (!gait::make_gait_models(robot(), c, g, &why)) std::abort();
  gait::BrainState brain;
  gait::brain_reset(g.brain, brain);
  std::array<gait::LegGaitState, 6> legs{};
  std::array<Eigen::Vector3d, 6> feet{};
  for (std::size_t i = 0; i < 6; ++i) {
    feet[i] = Eigen::Vector3d(g.legs[i].centre(0), g.legs[i].y_support, g.legs[i].centre(1));
    gait::leg_gait_reset(g.legs[i], legs[i], feet[i]);
  }
  long tick = 0;
  for (auto _ : state) {
    const double s = 0.001 * static_cast<double>(tick++ & 4095);
    const gait::BodyInputs raw{0.015 * std::cos(s), 0.015 * std::sin(s), 0.05, 0.0};
    // Manual timing of the gait step alone: Pause/ResumeTiming read the thread's CPU clock
    // through system calls (≈ 1 µs a pair here), more than a third of what is measured.
    const auto t0 = std::chrono::steady_clock::now();
    const gait::GaitBroadcast b = gait::brain_step(g.brain, brain, raw);
    std::array<double, 6> est{};
    std::array<bool, 6> valid{};
    for (std::size_t i = 0; i < 6; ++i) {
      const gait::LegGaitOutput o = gait::leg_gait_step(g.legs[i], legs[i], b, feet[i], false);
      est[i] = o.phi_estimate;
      valid[i] = true;
    }
    gait::brain_collect(g.brain, brain, est, valid);
    benchmark::DoNotOptimize(brain.phi);
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    // Move the feet (not timed) so the legs keep switching.
    for (std::size_t i = 0; i < 6; ++i) {
      const gait::LegMotionCommand cmd = gait::leg_motion_command(g.legs[i], legs[i], feet[i], 0.05);
      if (cmd.support) feet[i] += cmd.v_LegFoot * b.dt;
      else feet[i] = cmd.p_target;
    }
  }
}

void BM_GaitTick(benchmark::State& state) {
  run_gait_tick(state, gait::MarginMethod::kExact, gait::FootholdMethod::kMargin);
}
BENCHMARK(BM_GaitTick)->UseManualTime();

void BM_GaitTickFirstOrderCircle(benchmark::State& state) {
  run_gait_tick(state, gait::MarginMethod::kFirstOrder, gait::FootholdMethod::kCircle);
}
BENCHMARK(BM_GaitTickFirstOrderCircle)->UseManualTime();

void BM_DistanceToBoundary(benchmark::State& state) {
  gait::GaitModels g;
  std::string why;
  if (!gait::make_gait_models(robot(), {}, g, &why)) std::abort();
  const gait::LegGaitModel& m = g.legs[0];
  int k = 0;
  for (auto _ : state) {
    const double a = 0.0245 * (k++ & 255);
    const Vec2<double> u(std::cos(a), std::sin(a));
    const Vec2<double> p = m.centre + 0.01 * Vec2<double>(std::sin(3 * a), std::cos(2 * a));
    const RayResult r = ray_distance(m.cwv, p, u);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_DistanceToBoundary);

}  // namespace
}  // namespace hexplorer
