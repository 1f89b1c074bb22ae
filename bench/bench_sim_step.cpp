// BM_SimStep: the Bullet simulation (its defaults: U_max 5 cm/s, the overlapped transfer)
// walking forward at 0.02 m/s (β 0.71; at 0.01 m/s, β 0.83, it halts on a lost contact
// within 4 s: docs/simulation.md, "The transfer at 5 cm/s"), timed per gait period
// (100 physics steps of 1 ms with the brain, six leg nodes at 100 Hz and a telemetry row
// per control tick); items = physics steps, so items_per_second / 1000 is the real-time
// factor.  The walk is restarted (untimed) before the control laws meet their workspace
// boundary (≈ 5–10 s in).
// BM_PhysicsStep: one BulletWorld step alone (the plant's drives, FK, Bullet) of the
// braked robot standing: what the physics costs without controllers.
#include <benchmark/benchmark.h>

#include <memory>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

const RobotModel& model() { return bench::shipped_robot(); }

std::unique_ptr<bullet::BulletSimulation> walking_sim() {
  auto s = std::make_unique<bullet::BulletSimulation>();
  bullet::BulletSimulationConfig c;
  c.plant.initial_pose = plant::InitialPose::kHome;
  c.homing_telemetry = false;
  std::string why;
  if (!s->init(model(), c, &why) || !s->bring_up(nullptr)) return nullptr;
  return s;
}

void BM_SimStep(benchmark::State& state) {
  auto sim = walking_sim();
  if (!sim) {
    state.SkipWithError("could not bring the Bullet simulation up");
    return;
  }
  const gait::BodyInputs cmd{0.02, 0.0, 0.0, 0.0};
  double sink_sum = 0.0;
  const auto sink = [&](const sim::TelemetryRow& r) { sink_sum += r.body_x; };
  for (auto _ : state) {
    if (sim->halt().halted || sim->time() > 4.0) {
      state.PauseTiming();
      sim = walking_sim();
      state.ResumeTiming();
      if (!sim) break;
    }
    sim->gait_tick(cmd, sink);
  }
  benchmark::DoNotOptimize(sink_sum);
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(BM_SimStep)->Unit(benchmark::kMillisecond);

void BM_PhysicsStep(benchmark::State& state) {
  plant::PlantConfig pc;
  pc.initial_pose = plant::InitialPose::kMiddle;
  pc.support_load = {0.0, 0.0, 0.0};
  std::string why;
  auto p = plant::Plant::create(model(), pc, &why);
  auto w = p ? bullet::BulletWorld::create(model(), *p, bullet::BulletWorldConfig{}, 0.30, &why) : nullptr;
  if (!w) {
    state.SkipWithError(why.c_str());
    return;
  }
  w->hold_base(0.30, -0.1);
  for (int k = 0; k < 3000 && w->base_held(); ++k) {
    w->step();
    bool all = true;
    for (LegSlot s : kLegSlots) all = all && w->foot_contact(s);
    if (all) w->release_base();
  }
  for (int k = 0; k < 1000; ++k) w->step();
  for (auto _ : state) w->step();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hexplorer
