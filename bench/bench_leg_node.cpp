// BM_LegNodeTick: one leg node's 100 Hz tick in support (leg_node_update: velocity
// estimators, joint coordinates, warm-started forward kinematics, the eq. 3.26 velocity law
// with the height loop, the Jacobian solve, three velocity PI + feed-forward loops, the
// message poll), replaying 64 encoder samples recorded from a walking plant leg in support
// (the replay wraps: the encoder watch and the brain timeout are off in the bench's model).
// The walk is the robot runtime (control/robot_runtime.hpp) on the plant, body on a stand.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/plant/plant.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

constexpr hal::Duration kPeriod = control::RobotRuntime::kPeriod;

struct Recorded {
  std::unique_ptr<plant::Plant> plant;
  control::RobotRuntime robot;  ///< after the plant: destroyed before it
  hal::Time t{};
  control::LegNodeModel model;
  control::LegNodeState state;
  std::vector<hal::LegSensors> samples;
  std::optional<LegNumber> leg;  ///< the leg recorded
  bool ok = false;

  /// Steps the walk at v_x until `pred()` or `seconds` pass; true when `pred()` held.
  template <typename Pred>
  bool run_until(Pred pred, double seconds, double vx) {
    for (long k = std::lround(seconds / 0.01); k > 0; --k) {
      if (pred()) return true;
      robot.step(t += kPeriod, gait::BodyInputs{vx, 0.0, 0.0, 0.0});
    }
    return pred();
  }
};

Recorded& recorded() {
  static Recorded* r = [] {
    auto* x = new Recorded;
    RobotModel model = bench::shipped_robot();
    model.u_max = 0.025;  // as the plant simulation (plant_simulation.hpp explains)
    gait::GaitModels gait;
    std::string why;
    if (model.legs[0].index == 0 || !gait::make_gait_models(model, gait::GaitConfig{}, gait, &why)) return x;
    x->plant = plant::Plant::create(model, plant::PlantConfig{}, &why);
    if (!x->plant) return x;
    x->plant->set_on_stand();
    control::RobotRuntimeConfig c;
    c.hardware = [x](LegSlot slot) { return std::make_unique<plant::PlantLegHardware>(*x->plant, slot); };
    c.feedforward = [x](LegSlot slot) { return plant::ideal_feedforward(*x->plant, slot); };
    if (!x->robot.init(model, gait, c, &why)) return x;
    control::BrainNodeState& brain = x->robot.brain();
    control::brain_node_request_home(brain);
    control::brain_node_request_walk(brain);
    const double vx = 0.01;
    if (!x->run_until([&] { return brain.mode == control::BrainMode::kWalking || brain.mode == control::BrainMode::kHalted; },
                      300.0, vx) ||
        brain.mode != control::BrainMode::kWalking)
      return x;
    x->run_until([&] { return brain.mode != control::BrainMode::kWalking; }, 1.0, vx);
    for (LegNumber n : kLegNumbers)
      if (!x->leg && x->robot.leg(n).state().motion.support && x->robot.leg(n).state().gait.phase.phi_S < 0.5) x->leg = n;
    if (!x->leg) return x;
    x->state = x->robot.leg(*x->leg).state();
    x->model = x->robot.leg_models()[x->leg->slot().index()];
    x->model.config.brain_timeout = 1e9;     // replay: no broadcasts
    x->model.config.encoder_watch = false;   // replay wraps around
    for (int k = 0; k < 64; ++k) {
      x->robot.step(x->t += kPeriod, gait::BodyInputs{vx, 0.0, 0.0, 0.0});
      x->samples.push_back(x->robot.leg(*x->leg).sensors());
    }
    x->ok = x->robot.leg(*x->leg).state().motion.support;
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
    t += kPeriod;
    hal::LegSensors s = r.samples[i];
    s.stamp = t;
    i = (i + 1) % r.samples.size();
    const hal::LegCommands c = control::leg_node_update(r.model, st, s, t, r.robot.transport());
    benchmark::DoNotOptimize(c);
  }
  if (!st.motion.support || st.mode != control::LegMode::kWalking) state.SkipWithError("left support");
}
BENCHMARK(BM_LegNodeTick);

}  // namespace
}  // namespace hexplorer
