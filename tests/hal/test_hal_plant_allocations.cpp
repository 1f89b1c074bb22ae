// The 100 Hz HAL cycle over the plant (six LegHardwareComponents, read → write with ten
// 1 kHz physics steps each) allocates nothing: counted by replacing the global operator new
// for this test binary (the default array and nothrow forms call it), over 10,000 cycles.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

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
  for (int i = 0; i < kNumLegs; ++i) {
    legs[static_cast<std::size_t>(i)] = std::make_unique<hal::LegHardwareComponent>(
        std::make_unique<plant::PlantLegHardware>(*p, i), &clock);
    ASSERT_EQ(legs[static_cast<std::size_t>(i)]->configure(), hal::LifecycleState::kInactive);
    ASSERT_EQ(legs[static_cast<std::size_t>(i)]->activate(), hal::LifecycleState::kActive);
  }
  long sink = 0;
  g_allocations = 0;
  g_counting = true;
  hal::Time t{};
  for (int cycle = 0; cycle < 10000; ++cycle) {
    t += 10ms;
    for (int i = 0; i < kNumLegs; ++i) {
      hal::LegHardwareComponent& leg = *legs[static_cast<std::size_t>(i)];
      hal::LegSensors s;
      if (leg.read(t, 10ms, s) != hal::ReturnType::kOk) sink -= 1000;
      sink += s.counts[0] + s.counts[2];
      const double ph = 0.01 * cycle + i;
      hal::LegCommands c;
      c.brake = cycle % 700 < 20;
      c.pwm = {0.6 * std::sin(ph), 0.6 * std::cos(ph), 0.5 * std::sin(0.7 * ph)};
      c.estop_reset = s.estop_latched;
      p->set_loaded(i, (cycle / 100 + i) % 2 == 0);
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

}  // namespace
}  // namespace hexplorer
