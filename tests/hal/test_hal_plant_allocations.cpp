// The 100 Hz HAL cycle over the plant (six LegHardwareComponents, read → write with ten
// 1 kHz physics steps each) allocates nothing: counted by replacing the global operator new
// for this test binary (the default array and nothrow forms call it), over 10,000 cycles;
// nor does the robot runtime walking on the plant (brain, six nodes, their components).
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/hal/hal.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/description/robot_description.hpp"

using hexplorer::test::g_allocations;
using hexplorer::test::g_counting;



namespace hexplorer {
namespace {

using namespace std::chrono_literals;

TEST(HalAllocation, TenThousandPlantCyclesAllocateNothing) {
  description::LoadResult r = description::load_robot_model(HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf");
  ASSERT_TRUE(r) << r.error.message();
  plant::PlantConfig cfg;
  cfg.initial_pose = plant::InitialPose::kMiddle;
  std::string why;
  auto p = plant::Plant::create(*r.model, cfg, &why);
  ASSERT_TRUE(p) << why;
  hal::SteadyClock clock;
  std::array<std::unique_ptr<hal::LegHardwareComponent>, kNumLegs> legs;
  for (LegSlot s : kLegSlots) {
    legs[s.index()] = std::make_unique<hal::LegHardwareComponent>(std::make_unique<plant::PlantLegHardware>(*p, s), &clock);
    ASSERT_EQ(legs[s.index()]->configure(), hal::LifecycleState::kInactive);
    ASSERT_EQ(legs[s.index()]->activate(), hal::LifecycleState::kActive);
  }
  long sink = 0;
  g_allocations = 0;
  g_counting = true;
  hal::Time t{};
  for (int cycle = 0; cycle < 10000; ++cycle) {
    t += 10ms;
    for (LegSlot slot : kLegSlots) {
      const int i = slot.value();
      hal::LegHardwareComponent& leg = *legs[slot.index()];
      hal::LegSensors s;
      if (leg.read(t, 10ms, s) != hal::ReturnType::kOk) sink -= 1000;
      sink += s.counts[0] + s.counts[2];
      const double ph = 0.01 * cycle + i;
      hal::LegCommands c;
      c.brake = cycle % 700 < 20;
      c.pwm = {0.6 * std::sin(ph), 0.6 * std::cos(ph), 0.5 * std::sin(0.7 * ph)};
      c.estop_reset = s.estop_latched;
      p->set_loaded(slot, (cycle / 100 + i) % 2 == 0);
      if (leg.write(t, 10ms, c) != hal::ReturnType::kOk) sink -= 1000;
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  for (const auto& leg : legs) {
    EXPECT_EQ(leg->statistics().cycles, 10000u);
    EXPECT_EQ(leg->statistics().max_period, 10ms);
  }
  EXPECT_NE(sink, 0);
}

// Homed, standing and walking at 1 cm/s on the stand (set-up not counted), then 20 s of
// walking counted: 2,000 steps of gait broadcasts, estimates, support and transfer.
TEST(HalAllocation, RobotRuntimeWalkingOnThePlantAllocatesNothing) {
  hexplorer::test::g_counting = false;
  description::LoadResult r = description::load_robot_model(HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf");
  ASSERT_TRUE(r) << r.error.message();
  RobotModel robot = *r.model;
  robot.u_max = 0.025;  // as the plant simulation (plant_simulation.hpp explains)
  gait::GaitModels gait;
  std::string why;
  ASSERT_TRUE(gait::make_gait_models(robot, gait::GaitConfig{}, gait, &why)) << why;
  auto p = plant::Plant::create(robot, plant::PlantConfig{}, &why);
  ASSERT_TRUE(p) << why;
  p->set_on_stand();
  control::RobotRuntimeConfig c;
  c.hardware = [&](LegSlot slot) { return std::make_unique<plant::PlantLegHardware>(*p, slot); };
  c.feedforward = [&](LegSlot slot) { return plant::ideal_feedforward(*p, slot); };
  c.braked = [&](LegSlot slot) { return p->brake_engaged(slot); };
  control::RobotRuntime runtime;
  ASSERT_TRUE(runtime.init(robot, gait, c, &why)) << why;
  control::brain_node_request_home(runtime.brain());
  control::brain_node_request_walk(runtime.brain());
  const gait::BodyInputs input{0.01, 0.0, 0.0, 0.0};
  hal::Time t{};
  for (int k = 0; k < 40000 && runtime.brain().mode != control::BrainMode::kWalking; ++k)
    runtime.step(t += 10ms, input);
  ASSERT_EQ(runtime.brain().mode, control::BrainMode::kWalking);
  runtime.start_walk(t);
  const double phi0 = runtime.brain().gait.phi;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 2000; ++k) runtime.step(t += 10ms, input);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(runtime.brain().mode, control::BrainMode::kWalking) << runtime.halt_reason();
  EXPECT_GT(runtime.brain().gait.phi, phi0 + 1.0) << "more than a gait cycle in 20 s";
  EXPECT_TRUE(std::isnan(runtime.all_braked_time()));
}

}  // namespace
}  // namespace hexplorer
