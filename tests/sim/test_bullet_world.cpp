// The physics of the Bullet backend alone (sim/bullet/bullet_world.hpp), with the plant's
// drives braked: a robot lowered onto its feet by the stand and let go.
#include <gtest/gtest.h>

#include <ctime>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <tinyxml2.h>

#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/bullet/bullet_world.hpp"
#include "hexplorer/plant/plant.hpp"
#include "shipped_model.hpp"

namespace {

using hexplorer::kLegSlots;
using hexplorer::LegSlot;
using hexplorer::RobotModel;
using hexplorer::bullet::BulletWorld;
using hexplorer::bullet::BulletWorldConfig;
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

TEST(BulletWorld, MultibodyMassIsTheUrdfs) {
  // Every link's <inertial><mass> in the shipped URDF, read as written: what any URDF tool
  // (check_urdf, pybullet, MuJoCo, Pinocchio) weighs.  The simulation adds nothing to it.
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf"), tinyxml2::XML_SUCCESS);
  double urdf_mass = 0.0;
  int links = 0;
  for (const tinyxml2::XMLElement* l = doc.RootElement()->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const tinyxml2::XMLElement* in = l->FirstChildElement("inertial");
    ASSERT_NE(in, nullptr) << l->Attribute("name");
    urdf_mass += in->FirstChildElement("mass")->DoubleAttribute("value");
    ++links;
  }
  EXPECT_EQ(links, 1 + 6 * 4);
  EXPECT_NEAR(urdf_mass, 8.94, 1e-9);  // docs/robot-description.md, "Masses"
  auto p = braked_plant(plant::InitialPose::kMiddle);
  std::string why;
  auto w = BulletWorld::create(robot(), *p, BulletWorldConfig{}, 0.40, &why);
  ASSERT_TRUE(w) << why;
  EXPECT_NEAR(w->total_mass(), urdf_mass, 1e-12);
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
    for (LegSlot i : kLegSlots) all = all && w->foot_contact(i);
    if (all) w->release_base();
  }
  ASSERT_FALSE(w->base_held());
  for (int k = 0; k < 2000; ++k) w->step();
  const auto b = w->body();
  double Fs = 0, m_feet = 0, horizontal = 0, lean = 0, transverse = 0;
  for (LegSlot i : kLegSlots) {
    // Each foot is in equilibrium along its strut: the spring's force balances the
    // ground's force (normal and friction) and the foot's weight along the strut's axis.
    const double m_foot = robot().legs[i.index()].foot_link.mass;
    const Eigen::Vector3d load = w->foot_ground_force(i) + Eigen::Vector3d(0, -9.81 * m_foot, 0);
    EXPECT_NEAR(w->spring_force(i), load.dot(-w->foot_axis_W(i)), 0.01 * w->spring_force(i)) << "leg " << i.number().value();
    Fs += w->spring_force(i) * -w->foot_axis_W(i).y();
    // The strut's transverse reaction (what is not along its axis) carries the rest.
    const Eigen::Vector3d a = w->foot_axis_W(i);
    transverse += (load - load.dot(a) * a).y();
    horizontal += std::hypot(w->foot_ground_force(i).x(), w->foot_ground_force(i).z());
    lean = std::max(lean, std::acos(-a.y()));
    m_feet += m_foot;
    EXPECT_TRUE(w->foot_contact(i)) << "leg " << i.number().value();
    // The multibody's geometry is the leg's kinematics: its kinematic foot point is where
    // eqs. 4.12–4.14 put the foot for the chain's joint angles, composed with the body pose
    // (0.1 mm: Bullet computes in float).  This pins the link frames (principal axes,
    // pivots, joint axes) against the project's own kinematics.
    {
      const hexplorer::LegModel& leg = robot().legs[i.index()];
      const Eigen::Vector3d p_L = hexplorer::foot_from_modelling(leg.geometry, w->simulated_modelling(i));
      const Eigen::Vector3d p_B = hexplorer::sim::body_from_leg(leg, robot().rho, p_L);
      const Eigen::Vector3d p_W = b.p_WB + b.R_WB * p_B;
      EXPECT_LT((w->kinematic_foot_W(i) - p_W).norm(), 1e-4) << "leg " << i.number().value();
    }
    // The sphere rests on the ground (Bullet's contact keeps a sub-millimetre penetration).
    EXPECT_NEAR(w->foot_W(i).y(), 0.0, 5e-4) << "leg " << i.number().value();
    // The self-locking screws carry the weight: L1 pushed longer (foot toward the body).
    EXPECT_GT(w->joint_load(i)[0], 5.0) << "leg " << i.number().value();
  }
  // At rest and level; the ground carries the weight (0.1 %: float positions).
  EXPECT_LT(b.tilt, 1e-3);
  EXPECT_LT(b.v_WB.norm(), 1e-3);
  EXPECT_NEAR(w->total_mass(), robot().total_mass(), 1e-9);
  std::printf("dropped products of inertia: up to %.3f of a link's smallest moment\n", w->dropped_inertia_ratio());
  EXPECT_NEAR(w->ground_normal_force(), w->total_mass() * 9.81, 1e-3 * w->total_mass() * 9.81);
  // The springs' vertical components carry less than the weight above them: the struts
  // lean (θ2 ≠ 0) and the friction that holds the splayed feet loads each strut across its
  // axis, whose vertical share carries the rest.  Together they carry it all (0.5 %).
  const double above = (w->total_mass() - m_feet) * 9.81;
  std::printf("springs %.3f N + transverse %.3f N of %.3f N; friction %.2f N, lean up to %.2f deg\n", Fs,
              transverse, above, horizontal, lean * 57.2958);
  EXPECT_NEAR(Fs + transverse, above, 5e-3 * above);
  EXPECT_GT(Fs, 0.95 * above);
}

// The lead screws do not back-drive: with the brakes off and no PWM, the robot's weight
// (≈ 15–50 N on each screw, see joint_load) moves no drive — the plant's self-locking
// model sees the physics' loads only as friction.
TEST(BulletWorld, UnpoweredSelfLockingDrivesHoldTheStandingRobot) {
  auto p = braked_plant(plant::InitialPose::kMiddle);
  for (LegSlot i : kLegSlots) {
    hal::LegCommands c;
    c.brake = false;  // released, zero duty: only self-locking holds the joints
    p->set_commands(i, c);
  }
  std::string why;
  auto w = BulletWorld::create(robot(), *p, BulletWorldConfig{}, 0.30, &why);
  ASSERT_TRUE(w) << why;
  std::array<std::array<double, 3>, 6> q0{};
  for (LegSlot i : kLegSlots)
    for (int j = 0; j < 3; ++j) q0[i.index()][static_cast<std::size_t>(j)] = p->truth(i, static_cast<hal::Joint>(j)).position;
  w->hold_base(0.30, -0.1);
  for (int k = 0; k < 3000 && w->base_held(); ++k) {
    w->step();
    bool all = true;
    for (LegSlot i : kLegSlots) all = all && w->foot_contact(i);
    if (all) w->release_base();
  }
  ASSERT_FALSE(w->base_held());
  double max_load = 0.0;
  for (int k = 0; k < 2000; ++k) {
    w->step();
    for (LegSlot i : kLegSlots) max_load = std::max(max_load, std::abs(w->joint_load(i)[0]));
  }
  EXPECT_GT(max_load, 10.0);  // the screws are loaded...
  for (LegSlot i : kLegSlots) {
    EXPECT_FALSE(p->brake_engaged(i));
    for (int j = 0; j < 3; ++j)  // ...and have not moved at all
      EXPECT_EQ(p->truth(i, static_cast<hal::Joint>(j)).position, q0[i.index()][static_cast<std::size_t>(j)])
          << "leg " << i.number().value() << " joint " << j;
  }
  EXPECT_LT(w->body().v_WB.norm(), 1e-3);
}

}  // namespace
