// BM_LegNodeTick: one leg node's 100 Hz tick in support (leg_node_update: velocity
// estimators, joint coordinates, warm-started forward kinematics, the eq. 3.26 velocity law
// with the height loop, the Jacobian solve, three velocity PI + feed-forward loops, the
// message poll), replaying 64 encoder samples recorded from a walking plant leg in support
// (the replay wraps: the encoder watch and the brain timeout are off in the bench's model).
#include <benchmark/benchmark.h>

#include <vector>

#define HEXPLORER_NODE_FIXTURE_MODEL HEXPLORER_MODEL
#include "../tests/control/node_fixture.hpp"

namespace hexplorer {
namespace {

struct Recorded {
  test::Rig rig;
  control::LegNodeModel model;
  control::LegNodeState state;
  std::vector<hal::LegSensors> samples;
  int leg = 0;
  bool ok = false;
};

Recorded& recorded() {
  static Recorded* r = [] {
    auto* x = new Recorded;
    std::string why;
    if (!x->rig.init({}, {}, &why) || !test::bring_up_walking(x->rig, 0.01)) return x;
    x->rig.run_until([&] { return x->rig.brain.mode != control::BrainMode::kWalking; }, 1.0);
    for (int i = 1; i <= 6 && x->leg == 0; ++i)
      if (x->rig.leg(i).state().motion.support && x->rig.leg(i).state().gait.phase.phi_S < 0.5) x->leg = i;
    if (x->leg == 0) return x;
    x->state = x->rig.leg(x->leg).state();
    x->model = x->rig.leg_models[static_cast<std::size_t>(x->leg - 1)];
    x->model.config.brain_timeout = 1e9;     // replay: no broadcasts
    x->model.config.encoder_watch = false;   // replay wraps around
    for (int k = 0; k < 64; ++k) {
      x->rig.step();
      x->samples.push_back(x->rig.leg(x->leg).sensors());
    }
    x->ok = x->rig.leg(x->leg).state().motion.support;
    return x;
  }();
  return *r;
}

void BM_LegNodeTick(benchmark::State& state) {
  Recorded& r = recorded();
  if (!r.ok) {
    state.SkipWithError("could not bring up a walking plant leg in support");
    return;
  }
  control::LegNodeState st = r.state;
  hal::Time t = r.state.now;
  std::size_t i = 0;
  for (auto _ : state) {
    t += test::Rig::kPeriod;
    hal::LegSensors s = r.samples[i];
    s.stamp = t;
    i = (i + 1) % r.samples.size();
    const hal::LegCommands c = control::leg_node_update(r.model, st, s, t, *r.rig.tx);
    benchmark::DoNotOptimize(c);
  }
  if (!st.motion.support || st.mode != control::LegMode::kWalking) state.SkipWithError("left support");
}
BENCHMARK(BM_LegNodeTick);

}  // namespace
}  // namespace hexplorer
