#pragma once
// The state of the Bullet world (bullet_world.hpp), shared by what builds it
// (bullet_world.cpp: BulletWorld::create) and what steps it (bullet_world_step.cpp: the
// physics step, drive forces, contacts, sensors and body state).  Private to sim/bullet/.
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include <BulletCollision/CollisionShapes/btMultiSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <Eigen/Core>

#include "hexplorer/bullet/bullet_world.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::bullet {

// ---------------------------------------------------------------- axes (the one place)
// Bullet (X, Y, Z) = thesis (x, −z, y); C maps thesis vectors to Bullet's.
inline btVector3 bt_from_thesis(const Eigen::Vector3d& p) {
  return btVector3(static_cast<btScalar>(p.x()), static_cast<btScalar>(-p.z()), static_cast<btScalar>(p.y()));
}
inline Eigen::Vector3d thesis_from_bt(const btVector3& p) {
  return Eigen::Vector3d(static_cast<double>(p.x()), static_cast<double>(p.z()), -static_cast<double>(p.y()));
}
inline Eigen::Matrix3d C_bt_thesis() {
  Eigen::Matrix3d C;
  C << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return C;
}

constexpr int kLinksPerLeg = 4;  // hip, thigh, shank, foot
inline int link_of(LegSlot leg, int k) { return kLinksPerLeg * leg.value() + k; }
inline std::size_t sz(int i) { return static_cast<std::size_t>(i); }

/// Bullet's multibody solver with its contact work arrays reserved up front: they only
/// grow, to the peak number of contact rows, so without this a run allocates whenever a new
/// peak of contact points appears (a few times in its first seconds walking).
/// Sized for every manifold of the robot full (4 points each) with a margin.
class ReservedMultiBodySolver : public btMultiBodyConstraintSolver {
 public:
  ReservedMultiBodySolver(int max_points, int dofs) {
    const int rows = 2 * max_points;  // margin
    m_multiBodyNormalContactConstraints.reserve(rows);
    m_multiBodyFrictionContactConstraints.reserve(2 * rows);
    m_multiBodyTorsionalFrictionContactConstraints.reserve(rows);
    m_multiBodySpinningFrictionContactConstraints.reserve(rows);
    m_multiBodyNonContactConstraints.reserve(rows);
    const int n = 6 + dofs;
    m_data.m_jacobians.reserve(5 * rows * n);
    m_data.m_deltaVelocitiesUnitImpulse.reserve(5 * rows * n);
    m_data.m_deltaVelocities.reserve(4 * n);
    m_tmpSolverContactConstraintPool.reserve(rows);
    m_tmpSolverContactFrictionConstraintPool.reserve(2 * rows);
    m_tmpSolverBodyPool.reserve(8);
  }
};

/// btMultiBodyDynamicsWorld without the multibody half of predictUnconstraintMotion.  That
/// half integrates every link one step ahead and writes the colliders' *interpolation*
/// transforms, which only continuous collision detection and the motion-state
/// interpolation of btRigidBody read: neither applies to multibody links (discrete
/// collision uses the world transforms that integrateTransforms sets).  Bit-identical
/// results, fewer instructions a step (docs/simulation.md, "Physics speed").
class MultiBodyWorldWithoutPrediction : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;

 protected:
  void predictUnconstraintMotion(btScalar timeStep) override {
    btDiscreteDynamicsWorld::predictUnconstraintMotion(timeStep);  // rigid bodies (only the static ground)
  }
};

struct BulletWorld::Impl {
  RobotModel model;
  plant::Plant* plant = nullptr;
  BulletWorldConfig config;
  double h = 0.001;
  hal::Duration dt = std::chrono::milliseconds(1);
  hal::Time t{};

  // Bullet objects, destroyed in reverse order.
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<ReservedMultiBodySolver> solver;
  std::unique_ptr<MultiBodyWorldWithoutPrediction> world;
  std::unique_ptr<btStaticPlaneShape> ground_shape;
  std::unique_ptr<btRigidBody> ground;
  std::unique_ptr<btCylinderShapeZ> base_shape;
  std::unique_ptr<btCompoundShape> empty_shape;
  std::array<std::unique_ptr<btMultiSphereShape>, kNumLegs> foot_shapes;
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;

  struct Leg {
    btMultiBodyJointMotor* motor[3] = {nullptr, nullptr, nullptr};  // hip, θ1, θ2 − θ1
    double p_des[3] = {0, 0, 0}, v_des[3] = {0, 0, 0};  // drive targets of the chain's joints
    double tau[3] = {0, 0, 0};                          // explicit PD torques applied
    double K[3] = {0, 0, 0}, C[3] = {0, 0, 0};          // explicit PD gains
    LegKinematicState kin;           // FK of the plant's joints (warm start)
    ModellingCoords target{};        // θ1, θ2 (absolute), θ3
    bool have_target = false;
    std::array<double, 3> load{};    // sent to the plant {L1, L2, hip}
    Eigen::Vector3d push_W = Eigen::Vector3d::Zero();
    double spring_force = 0.0;
    btVector3 sphere_local{0, 0, 0};  // sphere centre in the foot link's COM frame
  };
  std::array<Leg, kNumLegs> legs{};

  Eigen::Vector3d base_com_B = Eigen::Vector3d::Zero();  // thesis axes, body frame
  double dropped_inertia = 0.0;  // largest |product of inertia| / smallest diagonal entry
  double mass = 0.0;

  bool held = true;
  double held_height = 0.0, held_vy = 0.0;

  bool build(std::string* why);
  void update_targets(bool first) noexcept;
  void apply_forces() noexcept;
  void read_loads() noexcept;
  void pin_base() noexcept;
  bool gains_ready = false;
  void tune_gains() noexcept;
  bool kinematic_stand = false;
  void pose_kinematically() noexcept;
  // Scratch of forwardKinematics (sized on the first call, then reused).
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  void refresh() noexcept {
    mb->forwardKinematics(scratch_q, scratch_m);
    mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }
  btTransform body_transform() const noexcept {
    // Base COM frame → body frame origin: the base frame's axes are the body's (Bullet
    // axes), its origin the COM.
    btTransform tr = mb->getBaseWorldTransform();
    tr.setOrigin(tr(bt_from_thesis(-base_com_B)));
    return tr;
  }
};

}  // namespace hexplorer::bullet
