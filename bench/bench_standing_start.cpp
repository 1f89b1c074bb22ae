// BM_StandingStartWalk: a whole 30 s Bullet run from a standing start (sim::Start::kStanding:
// init, put down standing, 1 s of settling, then 30 s walking forward at 0.01 m/s with a
// telemetry row per control tick to a sink), timed end to end: what a short campaign run
// costs without the ≈ 128 s bring-up (target: ≤ 2 s of CPU; docs/simulation.md, "Standing
// start").  BM_BringUpWalk is the same 30 s walk after the full bring-up, for comparison.
#include <benchmark/benchmark.h>

#include <memory>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

void walk_30s(benchmark::State& state, sim::Start start) {
  const gait::BodyInputs cmd{0.01, 0.0, 0.0, 0.0};
  double sink_sum = 0.0;
  const auto sink = [&](const sim::TelemetryRow& r) { sink_sum += r.body_x; };
  for (auto _ : state) {
    sim::SimulationOptions o;
    o.start = start;
    std::string why;
    const std::unique_ptr<sim::Simulation> s = bullet::make_bullet_simulation(bench::shipped_robot(), o, &why);
    if (!s || !s->bring_up(sink)) {
      state.SkipWithError("could not bring the Bullet simulation up");
      return;
    }
    while (s->time() + 1e-9 < 30.0 && !s->halt().halted) s->gait_tick(cmd, sink);
  }
  benchmark::DoNotOptimize(sink_sum);
}

void BM_StandingStartWalk(benchmark::State& state) { walk_30s(state, sim::Start::kStanding); }
void BM_BringUpWalk(benchmark::State& state) { walk_30s(state, sim::Start::kBringUp); }
BENCHMARK(BM_StandingStartWalk)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->Iterations(3);
BENCHMARK(BM_BringUpWalk)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->Iterations(1);

}  // namespace
}  // namespace hexplorer
