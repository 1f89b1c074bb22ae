// The physics of the Bullet backend alone (sim/bullet/bullet_world.hpp), with the plant's
// drives braked: a robot lowered onto its feet by the stand and let go.
#include <gtest/gtest.h>

#include <ctime>
#include <cmath>
#include <cstdio>

#include "bullet/bullet_world.hpp"
#include "hexplorer/io/plant.hpp"
#include "shipped_model.hpp"

namespace {

using hexplorer::RobotModel;
using hexplorer::sim::BulletWorld;
using hexplorer::sim::BulletWorldConfig;
namespace plant = hexplorer::plant;
namespace hal = hexplorer::hal;

const RobotModel& robot() { return hexplorer::test::shipped_robot(); }

std::unique_ptr<plant::Plant> braked_plant(plant::InitialPose pose) {
  plant::PlantConfig pc;
  pc.initial_pose = pose;
  pc.support_load = {0.0, 0.0, 0.0};
  std::string why;
  auto p = plant::Plant::create(robot(), pc, &why);
  EXPECT_TRUE(p) << why;
  return p;
}

TEST(BulletWorld, BrakedRobotLoweredOntoItsFeetStands) {
  auto p = braked_plant(plant::InitialPose::kMiddle);
  std::string why;
  auto w = BulletWorld::create(robot(), *p, BulletWorldConfig{}, 0.40, &why);
  ASSERT_TRUE(w) << why;
  w->hold_base(0.40, -0.1);
  int n = 0;
  while (w->base_held() && n < 5000) {
    w->step();
    ++n;
    bool all = true;
    for (int i = 0; i < 6; ++i) all = all && w->foot_contact(i);
    if (all) w->release_base();
  }
  ASSERT_FALSE(w->base_held());
  for (int k = 0; k < 2000; ++k) w->step();
  const auto b = w->body();
  double Fs = 0, m_feet = 0;
  for (int i = 0; i < 6; ++i) {
    // The spring pushes along the strut, which leans with θ2: its vertical component
    // carries the weight.  Strut direction from the kinematic foot point to the sphere's
    // centre (the spring's extension q apart).
    const Eigen::Vector3d centre = w->foot_W(i) + Eigen::Vector3d(0, robot().legs[static_cast<std::size_t>(i)].foot.radius, 0);
    const Eigen::Vector3d strut = (centre - w->kinematic_foot_W(i)).normalized();
    Fs += w->spring_force(i) * -strut.y();
    m_feet += robot().legs[static_cast<std::size_t>(i)].foot_link.mass;
    EXPECT_TRUE(w->foot_contact(i)) << "leg " << i + 1;
    // The sphere rests on the ground (Bullet's contact keeps a sub-millimetre penetration).
    EXPECT_NEAR(w->foot_W(i).y(), 0.0, 5e-4) << "leg " << i + 1;
    // The self-locking screws carry the weight: L1 pushed longer (foot toward the body).
    EXPECT_GT(w->joint_load(i)[0], 5.0) << "leg " << i + 1;
  }
  // At rest and level; the ground carries the weight (0.1 %: float positions).
  EXPECT_LT(b.tilt, 1e-3);
  EXPECT_LT(b.v_WB.norm(), 1e-3);
  EXPECT_NEAR(w->total_mass(), robot().total_mass(), 1e-9);
  EXPECT_NEAR(w->ground_normal_force(), w->total_mass() * 9.81, 1e-3 * w->total_mass() * 9.81);
  // The springs should carry everything but the feet themselves; measured: 2.3 % less
  // (≈ 2 N reaches the feet past the spring force we apply, through Bullet's prismatic
  // joint — not yet explained, see docs/simulation.md).  3 % bounds it.
  EXPECT_NEAR(Fs, (w->total_mass() - m_feet) * 9.81, 0.03 * w->total_mass() * 9.81);
}

}  // namespace
