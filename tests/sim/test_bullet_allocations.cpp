// Real time on the Bullet backend: from the first tick of the walk on, a walking robot's
// control ticks — brain, six leg nodes, BulletLegHardware read/write, the physics steps
// (the plant's drives, FK, Bullet) and the telemetry row — allocate nothing: neither
// through operator new nor through Bullet's own allocator (btAlignedAlloc, counted by
// installing a custom allocator).  Without the solver's reserved contact arrays
// (bullet_world_impl.hpp) a walk grows them at each new contact peak.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include <LinearMath/btAlignedAllocator.h>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "shipped_model.hpp"

namespace {

std::atomic<long> g_bullet_allocations{0}, g_bullet_total{0};
void* counting_alloc(std::size_t n) {
  g_bullet_total.fetch_add(1);
  if (hexplorer::test::g_counting.load()) g_bullet_allocations.fetch_add(1);
  return std::malloc(n);
}
void counting_free(void* p) { std::free(p); }

TEST(BulletAllocations, WalkingControlTicksAllocateNothing) {
  btAlignedAllocSetCustom(counting_alloc, counting_free);
  hexplorer::test::g_counting = false;
  hexplorer::bullet::BulletSimulation sim;
  hexplorer::bullet::BulletSimulationConfig c;
  c.plant.initial_pose = hexplorer::plant::InitialPose::kHome;
  c.homing_telemetry = false;
  std::string why;
  ASSERT_TRUE(sim.init(hexplorer::test::shipped_robot(), c, &why)) << why;
  ASSERT_TRUE(sim.bring_up(nullptr)) << sim.halt().reason;
  ASSERT_GT(g_bullet_total.load(), 100) << "the hook does not see Bullet's allocations";
  // 2 cm/s: at the physics defaults' U_max = 5 cm/s, β = 0.71 (1 cm/s, β = 0.83, halts on a
  // lost contact: test_bullet_walk.cpp, config).
  const hexplorer::gait::BodyInputs cmd{0.02, 0.0, 0.0, 0.0};
  double sum = 0.0;
  const auto sink = [&](const hexplorer::sim::TelemetryRow& r) { sum += r.body_x; };
  const std::function<void(const hexplorer::sim::TelemetryRow&)> f = sink;
  // No warm-up beyond the bring-up (homing, lowering, 1 s standing): BulletWorld reserves
  // Bullet's contact arrays up front.
  hexplorer::test::g_allocations = 0;
  g_bullet_allocations = 0;
  hexplorer::test::g_counting = true;
  // 20 s: 200 gait rounds, every leg through several lift-offs and touch-downs (contacts
  // made and broken).  (Until the leg node's range-end guard of the support rates this walk
  // halted at 3.15 s on leg 2's L1 switch, so this test walked only 2.5 s.)
  while (sim.time() < 20.0 && !sim.halt().halted) sim.gait_tick(cmd, f);
  hexplorer::test::g_counting = false;
  ASSERT_FALSE(sim.halt().halted) << sim.halt().reason;  // a halt formats its reason (allocates)
  EXPECT_EQ(hexplorer::test::g_allocations.load(), 0);
  EXPECT_EQ(g_bullet_allocations.load(), 0);
  EXPECT_NE(sum, 0.0);
}

}  // namespace
