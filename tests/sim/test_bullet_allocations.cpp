// Real time on the Bullet backend: from the first tick of the walk on, a walking robot's
// control ticks — walking forward, turning on the spot, and crabbing (sideways and
// diagonally) — — brain, six leg nodes, BulletLegHardware read/write, the physics steps
// (the plant's drives, FK, Bullet) and the telemetry row — allocate nothing: neither
// through operator new nor through Bullet's own allocator (btAlignedAlloc, counted by
// installing a custom allocator).  Without the solver's reserved contact arrays
// (bullet_world_impl.hpp) a walk grows them at each new contact peak.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <LinearMath/btAlignedAllocator.h>

#include "bullet_fixture.hpp"
#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/sim/command_schedule.hpp"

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
  ASSERT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home()));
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

// The main job's 60 s scripted walk (examples/scripted_walk.csv): forward, crabbing
// diagonally (10–18 s) and sideways (18–26 s), turning on the spot (32–42 s, ω_y = 0.15
// rad/s) and translating while turning, counted from the first tick of the walk: the robot
// moves sideways and turns where the script says (so the commands took), and nothing
// allocates.
TEST(BulletAllocations, CrabbingAndTurningControlTicksAllocateNothing) {
  btAlignedAllocSetCustom(counting_alloc, counting_free);
  hexplorer::test::g_counting = false;
  hexplorer::sim::CommandSchedule script;
  std::string why;
  ASSERT_TRUE(hexplorer::sim::CommandSchedule::load_csv(HEXPLORER_SOURCE_DIR "/examples/scripted_walk.csv", script, &why))
      << why;
  hexplorer::bullet::BulletSimulation sim;
  ASSERT_TRUE(hexplorer::test::brought_up(sim, hexplorer::test::from_home()));  // set-up, not counted
  struct Pose {
    double x = 0.0, z = 0.0, yaw = 0.0;
  };
  Pose now;
  const auto sink = [&](const hexplorer::sim::TelemetryRow& r) { now = Pose{r.body_x, r.body_z, r.body_yaw}; };
  const std::function<void(const hexplorer::sim::TelemetryRow&)> f = sink;
  // The pose at the script's 18, 26, 32 and 42 s.
  const double marks[] = {18.0, 26.0, 32.0, 42.0};
  Pose at[4];
  std::size_t next = 0;
  hexplorer::test::g_allocations = 0;
  g_bullet_allocations = 0;
  hexplorer::test::g_counting = true;
  const double t0 = sim.time();
  while (sim.time() - t0 < 60.0 && !sim.halt().halted) {
    sim.gait_tick(script.at(sim.time() - t0), f);
    if (next < 4 && sim.time() - t0 >= marks[next]) at[next++] = now;
  }
  hexplorer::test::g_counting = false;
  ASSERT_FALSE(sim.halt().halted) << sim.halt().reason << " at " << sim.time() - t0 << " s";  // (formats: allocates)
  EXPECT_EQ(hexplorer::test::g_allocations.load(), 0);
  EXPECT_EQ(g_bullet_allocations.load(), 0);
  ASSERT_EQ(next, 4u);
  const double sideways = std::hypot(at[1].x - at[0].x, at[1].z - at[0].z);
  const double turned = at[3].yaw - at[2].yaw;
  std::printf("18-26 s crabbing sideways: %.3f m; 32-42 s turning on the spot: %.3f rad\n", sideways, turned);
  // Half of what the walk gives (0.159 m of the 0.16 m commanded; 0.757 rad of the 1.5 rad
  // commanded, which the brain scales to the gait's limit, β ≥ β_min): the command took.
  EXPECT_GT(sideways, 0.08);
  EXPECT_GT(std::abs(turned), 0.38);
}

}  // namespace
