// A run as hexplorer-sim and the Python package make and drive it (sim/backends.hpp,
// sim/run.hpp):
//  (a) the default gait of each backend: Bullet the overlapped transfer with a 35 mm step at
//      U_max 5 cm/s, kinematic and plant the thesis's three stages with a 40 mm step at
//      2.5 cm/s (docs/simulation.md, "The transfer at 5 cm/s"), each overridden by the options;
//  (b) an unknown backend or gait method is refused, naming what was asked and what there is;
//  (c) the run's hooks: the telemetry at its rate (one row in every control-rate / rate
//      ticks, on the multiples), the walk's rows from t = 0, the stop hook ending the loop, a
//      `cycles` limit, and the report's interruption.  On the kinematic backend (ideal
//      joints: a run of a few seconds takes milliseconds).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/gait/transfer_trajectory.hpp"
#include "hexplorer/sim/backends.hpp"
#include "hexplorer/sim/run.hpp"
#include "shipped_model.hpp"

namespace {

using hexplorer::gait::BodyInputs;
using hexplorer::gait::TransferShape;
using hexplorer::sim::Backend;
using hexplorer::sim::CommandSchedule;
using hexplorer::sim::RunOptions;
using hexplorer::sim::SimulationOptions;
using hexplorer::sim::TelemetryRow;

std::vector<Backend> all_backends() {
  std::vector<Backend> b = hexplorer::sim::engine_free_backends();
  b.push_back(hexplorer::bullet::bullet_backend());
  return b;
}

SimulationOptions options_of(const std::string& backend, const RunOptions& o) {
  std::string why;
  const std::vector<Backend> backends = all_backends();
  const Backend* b = hexplorer::sim::find_backend(backends, backend, &why);
  SimulationOptions out;
  EXPECT_TRUE(b) << why;
  if (b) {
    EXPECT_TRUE(hexplorer::sim::simulation_options(*b, o, out, &why)) << why;
  }
  return out;
}

TEST(RunBackends, EachBackendWalksItsDefaultGaitUnlessTheOptionsSayOtherwise) {
  EXPECT_EQ(hexplorer::sim::backend_names(all_backends()), (std::vector<std::string>{"kinematic", "plant", "bullet"}));
  const RunOptions defaults;
  const SimulationOptions bullet = options_of("bullet", defaults);
  EXPECT_EQ(bullet.gait.transfer.shape, TransferShape::kOverlapped);
  EXPECT_DOUBLE_EQ(bullet.gait.step_height, 0.035);
  EXPECT_DOUBLE_EQ(bullet.u_max, 0.05);
  for (const char* name : {"kinematic", "plant"}) {
    const SimulationOptions s = options_of(name, defaults);
    EXPECT_EQ(s.gait.transfer.shape, TransferShape::kStages) << name;
    EXPECT_DOUBLE_EQ(s.gait.step_height, 0.04) << name;
    EXPECT_DOUBLE_EQ(s.u_max, 0.025) << name;
  }
  RunOptions o;
  o.transfer = "stages";
  o.step_height = 0.03;
  o.u_max = 0.03;
  o.margin = "first";
  o.foothold = "circle";
  o.cwv_scale = 0.9;
  o.signed_period = true;
  o.seed = 7;
  o.no_homing_telemetry = true;
  o.start = hexplorer::sim::Start::kStanding;
  const SimulationOptions b = options_of("bullet", o);
  EXPECT_EQ(b.gait.transfer.shape, TransferShape::kStages);
  EXPECT_DOUBLE_EQ(b.gait.step_height, 0.03);
  EXPECT_DOUBLE_EQ(b.u_max, 0.03);
  EXPECT_EQ(b.gait.margin, hexplorer::gait::MarginMethod::kFirstOrder);
  EXPECT_EQ(b.gait.foothold, hexplorer::gait::FootholdMethod::kCircle);
  EXPECT_DOUBLE_EQ(b.gait.cwv_scale, 0.9);
  EXPECT_TRUE(b.gait.signed_period);
  EXPECT_EQ(b.seed, 7u);
  EXPECT_FALSE(b.homing_telemetry);
  EXPECT_EQ(b.start, hexplorer::sim::Start::kStanding);
  o.transfer = "overlapped";
  EXPECT_EQ(options_of("plant", o).gait.transfer.shape, TransferShape::kOverlapped);
}

TEST(RunBackends, UnknownBackendOrGaitMethodIsRefusedNamingIt) {
  std::string why;
  RunOptions o;
  o.backend = "mujoco";
  EXPECT_FALSE(hexplorer::sim::Run::make(all_backends(), hexplorer::test::shipped_robot(), o, false, &why));
  EXPECT_NE(why.find("unknown backend 'mujoco' (this build has: kinematic, plant, bullet)"), std::string::npos) << why;
  o.backend = "kinematic";
  o.margin = "second";
  EXPECT_FALSE(hexplorer::sim::Run::make(all_backends(), hexplorer::test::shipped_robot(), o, false, &why));
  EXPECT_NE(why.find("margin: wants first, quadratic or exact (got 'second')"), std::string::npos) << why;
  o.margin = "exact";
  o.foothold = "square";
  EXPECT_FALSE(hexplorer::sim::Run::make(all_backends(), hexplorer::test::shipped_robot(), o, false, &why));
  EXPECT_NE(why.find("foothold: wants circle or margin (got 'square')"), std::string::npos) << why;
}

std::unique_ptr<hexplorer::sim::Run> kinematic_run(int telemetry_rate, bool keep_rows) {
  RunOptions o;
  o.backend = "kinematic";
  o.telemetry_rate = telemetry_rate;
  std::string why;
  std::unique_ptr<hexplorer::sim::Run> run = hexplorer::sim::Run::make(all_backends(), hexplorer::test::shipped_robot(), o, keep_rows, &why);
  EXPECT_TRUE(run) << why;
  return run;
}

TEST(RunHooks, TelemetryComesAtItsRateAndTheWalkRowsFromTimeZero) {
  for (int rate : {100, 20, 1}) {
    std::unique_ptr<hexplorer::sim::Run> run = kinematic_run(rate, true);
    ASSERT_TRUE(run);
    std::vector<TelemetryRow> telemetry, walk;
    hexplorer::sim::Run::Hooks hooks;
    hooks.telemetry = [&](const TelemetryRow& r) { telemetry.push_back(r); };
    hooks.walk = [&](const TelemetryRow& r) { walk.push_back(r); };
    run->set_hooks(hooks);
    run->run(CommandSchedule::constant(BodyInputs{0.01, 0.0, 0.0, 0.0}), 3.0, 0);
    const long every = 100 / rate;
    ASSERT_FALSE(telemetry.empty()) << rate << " Hz";
    for (const TelemetryRow& r : telemetry)
      EXPECT_EQ(std::llround(r.t * 100.0) % every, 0) << rate << " Hz: t = " << r.t;
    // The walk from t = 0 to 3 s at 100 Hz: 301 rows; the telemetry one in `every` of them.
    EXPECT_EQ(walk.size(), 301u) << rate << " Hz";
    EXPECT_EQ(telemetry.size(), 300u / static_cast<std::size_t>(every) + 1) << rate << " Hz";
    EXPECT_NEAR(walk.front().t, 0.0, 1e-9);
    EXPECT_EQ(run->rows().size(), walk.size());
    EXPECT_NEAR(run->metrics().duration, 3.0, 1e-9) << rate << " Hz";
  }
}

TEST(RunHooks, StopHookEndsTheRunAndTheReportSaysWhoInterruptedIt) {
  std::unique_ptr<hexplorer::sim::Run> run = kinematic_run(100, false);
  ASSERT_TRUE(run);
  int ticks = 0;
  hexplorer::sim::Run::Hooks hooks;
  hooks.stop = [&] { return ticks >= 7; };
  hooks.on_tick = [&] { ++ticks; };
  run->set_hooks(hooks);
  run->run(CommandSchedule::constant(BodyInputs{0.01, 0.0, 0.0, 0.0}), 10.0, 0);
  EXPECT_EQ(ticks, 7);
  EXPECT_NEAR(run->simulation().time(), 0.7, 1e-9);  // seven gait periods of 0.1 s
  EXPECT_TRUE(run->rows().empty());                  // not kept
  const nlohmann::json j = nlohmann::json::parse(run->report_json({true, run->simulation().time(), "SIGINT"}));
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_NEAR(j["interrupted_at"].get<double>(), 0.7, 1e-9);
  EXPECT_EQ(j["interrupted_by"], "SIGINT");
  EXPECT_EQ(j["backend"], "kinematic");
  EXPECT_EQ(j["transfer"], "stages");
  EXPECT_EQ(j["telemetry_rate_hz"], 100);
  const nlohmann::json k = nlohmann::json::parse(run->report_json({}));
  EXPECT_EQ(k["interrupted"], false);
  EXPECT_TRUE(k["interrupted_at"].is_null());
  EXPECT_TRUE(k["interrupted_by"].is_null());
}

TEST(RunHooks, CyclesLimitEndsTheRunAfterThatManyGaitCycles) {
  std::unique_ptr<hexplorer::sim::Run> run = kinematic_run(100, false);
  ASSERT_TRUE(run);
  run->run(CommandSchedule::constant(BodyInputs{0.02, 0.0, 0.0, 0.0}), 3600.0, 1);
  const hexplorer::sim::Simulation& s = run->simulation();
  std::printf("1 cycle asked: stopped at t = %.2f s, phi - phi0 = %.4f, report cycles %.4f\n", s.time(),
              s.phi() - s.start_phi(), run->metrics().cycles);
  EXPECT_GE(s.phi() - s.start_phi(), 1.0);
  EXPECT_LT(s.time(), 3600.0);
  // It stops at the first gait tick past the cycle: φ advances ≈ 0.03 a gait tick at 2 cm/s
  // (measured: a cycle in 3.1 s, φ − φ0 = 1.026 at the stop).
  EXPECT_LT(s.phi() - s.start_phi(), 1.06);
  EXPECT_NEAR(run->metrics().cycles, s.phi() - s.start_phi(), 1e-9);
}

}  // namespace
