// The encoder watch on loaded legs in the physics (encoder_watch.hpp, the load observer):
// two walks of the random robust-walking campaign (docs/campaigns.md) whose live encoders
// the watch halted with the load allowance alone — high friction, a heavy payload, the
// support legs pushing against each other: a hip (rnd-0110, at 3.8 s) and an inner screw
// (rnd-0133, at 5.7 s) stalled or crawled under loads past their allowance.  Replayed for
// 10 s each with the manifest's world, command and seed: they walk without a halt, and the
// joint that halted carried more than its allowance beyond its standing load (so the
// allowance alone does not explain the walk).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "shipped_model.hpp"

namespace {

using hexplorer::LegNumber;
using hexplorer::LegSlot;
using hexplorer::bullet::BulletSimulation;
using hexplorer::bullet::BulletSimulationConfig;

struct CampaignRun {
  const char* id;
  std::uint64_t seed;
  hexplorer::gait::BodyInputs command;
  hexplorer::sim::WorldOptions world;
  int leg;            ///< the leg the allowance alone halted (1..6)
  std::size_t joint;  ///< and its joint {L1, L2, hip}
};

hexplorer::sim::WorldOptions world(double friction, double mass_scale, hexplorer::sim::Payload payload,
                                   double drive_spread, double gravity) {
  hexplorer::sim::WorldOptions w;
  w.friction = friction;
  w.mass_scale = mass_scale;
  w.payload = payload;
  w.drive_spread = drive_spread;
  w.gravity = gravity;
  return w;
}

/// Walks `r` for `seconds` from the standing start; the largest load of its joint beyond
/// the standing one while its foot is down.
void replay(const CampaignRun& r, double seconds) {
  BulletSimulationConfig c;  // the physics defaults, as hexplorer-sim runs the campaign
  c.plant.seed = r.seed;
  c.homing_telemetry = false;
  c.world_settings = r.world;
  c.start = hexplorer::sim::Start::kStanding;
  BulletSimulation sim;
  std::string why;
  ASSERT_TRUE(sim.init(hexplorer::test::shipped_robot(), c, &why)) << why;
  ASSERT_TRUE(sim.bring_up(nullptr)) << sim.halt().reason;
  const LegSlot slot = LegNumber(r.leg).slot();
  const double standing = sim.world().joint_load(slot)[r.joint];
  double excess = 0.0;
  const auto sink = [&](const hexplorer::sim::TelemetryRow& row) {
    if (row.legs[slot.index()].contact)
      excess = std::max(excess, std::fabs(sim.world().joint_load(slot)[r.joint] - standing));
  };
  while (sim.time() < seconds - 1e-9 && !sim.halt().halted) sim.gait_tick(r.command, sink);
  const double allowance = c.leg.edge_watch_load[r.joint];
  std::printf("%s: %.1f s, halted %d (%s); leg %d %s: load beyond standing up to %.2f, allowance %.2f\n", r.id,
              sim.time(), sim.halt().halted ? 1 : 0, sim.halt().reason.c_str(), r.leg,
              hexplorer::control::kJointNames[r.joint], excess, allowance);
  EXPECT_FALSE(sim.halt().halted) << r.id << ": " << sim.halt().reason;
  EXPECT_FALSE(sim.fell()) << r.id << ": " << sim.fall_reason();
  EXPECT_GT(excess, allowance) << r.id;
}

TEST(BulletLoadedWatch, HipHeldByItsLoadPastTheAllowanceWalksOn) {
  replay({"rnd-0110", 57281, {-0.041994, 0.000733, 0.0, 0.0}, world(1.13, 0.98, {4.48, 0.061, -0.009}, 1.32, 10.33),
          2, 2},
         10.0);
}

TEST(BulletLoadedWatch, InnerScrewHeldByItsLoadPastTheAllowanceWalksOn) {
  replay({"rnd-0133", 844430, {-0.010199, 0.004121, 0.0, 0.0}, world(1.11, 1.25, {3.23, -0.061, 0.072}, 0.69, 10.03),
          5, 0},
         8.0);
}

}  // namespace
