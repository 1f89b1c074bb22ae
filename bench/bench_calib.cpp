// Calibration fits (calib/, docs/calibration.md), on logs recorded with the library's own
// recorders (hexplorer/calib/record.hpp) from the shipped robot, perturbed / on the plant:
//   BM_GeometryFit10k   one leg, 10,000 geometry samples (0.1 mm noise, 1 % outliers),
//                       both robust passes and the covariance — target ≤ 2 s;
//   BM_PwmMapFit/trace  one joint's PWM→velocity map from a thesis-style open-loop run
//                       (13 levels each way, ≈ 3,300 encoder rows), whole-trace method —
//                       target ≤ 0.2 s; /thesis the mean-velocity method, for scale.
#include <random>

#include <benchmark/benchmark.h>

#include "hexplorer/calib/geometry_fit.hpp"
#include "hexplorer/calib/pwm_fit.hpp"
#include "hexplorer/calib/record.hpp"
#include "hexplorer/plant/plant.hpp"
#include "shipped_model.hpp"

namespace {

using namespace hexplorer;

void BM_GeometryFit10k(benchmark::State& state) {
  const RobotModel& model = bench::shipped_robot();
  std::mt19937_64 rng(11);
  const auto truth = calib::perturb_leg(model.legs[2], rng);
  if (!truth) {
    state.SkipWithError("perturbed leg does not assemble");
    return;
  }
  calib::GeometryRunSpec spec;
  spec.samples = 10000;
  const auto log = calib::record_geometry_run(model.legs[2], *truth, 3, rng, spec);
  calib::GeometryFitOptions o;
  o.legs = {3};
  for (auto _ : state) {
    const calib::GeometryFitResult fit = calib::fit_geometry(model, log, o);
    if (!fit.ok) {
      state.SkipWithError(fit.error.c_str());
      return;
    }
    benchmark::DoNotOptimize(fit.legs.front().after);
  }
  state.counters["samples"] = static_cast<double>(log.size());
}
BENCHMARK(BM_GeometryFit10k)->Unit(benchmark::kMillisecond)->Iterations(3)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_PwmMapFit(benchmark::State& state) {
  const RobotModel& model = bench::shipped_robot();
  plant::PlantConfig cfg;
  cfg.seed = 21;
  cfg.initial_pose = plant::InitialPose::kMiddle;
  std::string why;
  auto plant = plant::Plant::create(model, cfg, &why);
  if (!plant) {
    state.SkipWithError(why.c_str());
    return;
  }
  plant->set_on_stand();
  const auto log = calib::record_open_loop(*plant, LegSlot(0), control::Joint::kL1,
                                           calib::default_open_loop_program(control::Joint::kL1));
  calib::PwmFitOptions o;
  o.method = state.range(0) == 0 ? calib::PwmFitMethod::kTrace : calib::PwmFitMethod::kThesis;
  for (auto _ : state) {
    const calib::PwmFitResult fit = calib::fit_pwm_maps(model, log, o);
    if (!fit.ok) {
      state.SkipWithError(fit.error.c_str());
      return;
    }
    benchmark::DoNotOptimize(fit.joints.front().map);
  }
  state.counters["rows"] = static_cast<double>(log.size());
  state.SetLabel(state.range(0) == 0 ? "trace" : "thesis");
}
BENCHMARK(BM_PwmMapFit)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
