// The physics of the Bullet backend (bullet_world.hpp): a btMultiBody serial chain per leg in
// modelling coordinates, driven through the plant's drive models.
#include "hexplorer/bullet/bullet_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <BulletCollision/CollisionShapes/btMultiSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "hexplorer/kinematics/forward_kinematics.hpp"
#include "hexplorer/kinematics/jacobian.hpp"

namespace hexplorer::bullet {
namespace {

// ---------------------------------------------------------------- axes (the one place)
// Bullet (X, Y, Z) = thesis (x, −z, y); C maps thesis vectors to Bullet's.
btVector3 bt_from_thesis(const Eigen::Vector3d& p) {
  return btVector3(static_cast<btScalar>(p.x()), static_cast<btScalar>(-p.z()), static_cast<btScalar>(p.y()));
}
Eigen::Vector3d thesis_from_bt(const btVector3& p) {
  return Eigen::Vector3d(static_cast<double>(p.x()), static_cast<double>(p.z()), -static_cast<double>(p.y()));
}
Eigen::Matrix3d C_bt_thesis() {
  Eigen::Matrix3d C;
  C << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return C;
}

// Collision groups.
constexpr int kGroupGround = 1, kGroupFoot = 2, kGroupBase = 4;

constexpr int kLinksPerLeg = 4;  // hip, thigh, shank, foot
int link_of(int leg, int k) { return kLinksPerLeg * leg + k; }
std::size_t sz(int i) { return static_cast<std::size_t>(i); }

/// Mass properties in Bullet axes, in a link's joint frame: mass, COM, 3×3 inertia about
/// the COM.  `add_point` lumps a point mass in (parallel-axis theorem).
struct MassProps {
  double m = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();

  static MassProps from(const Inertial& in) {
    const Eigen::Matrix3d C = C_bt_thesis();
    MassProps p;
    p.m = in.mass;
    p.com = C * in.com;
    p.I = C * in.inertia * C.transpose();
    return p;
  }
  void add_point(double mp, const Eigen::Vector3d& at) {
    if (mp <= 0.0) return;
    const double M = m + mp;
    const Eigen::Vector3d c = (m * com + mp * at) / M;
    const auto shift = [](double mass, const Eigen::Vector3d& d) {
      return Eigen::Matrix3d(mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
    };
    I = I + shift(m, com - c) + shift(mp, at - c);
    com = c;
    m = M;
  }
  btVector3 diagonal() const {
    return btVector3(static_cast<btScalar>(I(0, 0)), static_cast<btScalar>(I(1, 1)), static_cast<btScalar>(I(2, 2)));
  }
  double off_diagonal_ratio() const {
    const double off = std::max({std::abs(I(0, 1)), std::abs(I(0, 2)), std::abs(I(1, 2))});
    const double dmin = std::min({I(0, 0), I(1, 1), I(2, 2)});
    return dmin > 0 ? off / dmin : 0.0;
  }
};

/// Bullet's multibody solver with its contact work arrays reserved up front: they only
/// grow, to the peak number of contact rows, so without this a run allocates whenever a new
/// peak of contact points appears (measured: a few times in its first seconds walking).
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
/// results (a 4 s walk's telemetry compared digit for digit), 2.4 % fewer instructions a
/// walking step.
class MultiBodyWorldWithoutPrediction : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;

 protected:
  void predictUnconstraintMotion(btScalar timeStep) override {
    btDiscreteDynamicsWorld::predictUnconstraintMotion(timeStep);  // rigid bodies (only the static ground)
  }
};

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}

}  // namespace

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

bool BulletWorld::Impl::build(std::string* why) {
  const auto fail = [&](const std::string& m) {
    if (why) *why = "bullet world: " + m;
    return false;
  };
  if (!(config.foot_friction > 0.0) || !(config.solver_iterations >= 1) ||
      !(config.motor_position_gain > 0.0 && config.motor_position_gain <= 1.0) || !(config.motor_max_torque > 0.0) ||
      !(config.contact_compression > 0.0) || !(config.gravity >= 0.0) ||
      !(config.articulated_warm_start >= 0.0 && config.articulated_warm_start <= 1.0))
    return fail("foot_friction, solver_iterations, motor_max_torque and contact_compression must be positive, "
                "motor_position_gain in (0, 1], articulated_warm_start in [0, 1], gravity >= 0");
  dt = plant->config().physics_step;
  h = hal::to_seconds(dt);

  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  // The trees' collision stacks are sized on their first use; that first use can come after
  // the walk has started (only the feet and the base move in the broadphase, see the
  // colliders below), so reserve them now (real-time: no allocation while walking).
  for (btDbvt& set : broadphase->m_sets) set.m_stkStack.reserve(btDbvt::DOUBLE_STACKSIZE);
  // Feet and body: 7 manifolds of at most 4 points; 4 dofs a leg.
  solver = std::make_unique<ReservedMultiBodySolver>(4 * (kNumLegs + 1), kLinksPerLeg * kNumLegs);
  world = std::make_unique<MultiBodyWorldWithoutPrediction>(dispatcher.get(), broadphase.get(), solver.get(),
                                                             collision_config.get());
  world->setGravity(btVector3(0, 0, static_cast<btScalar>(-config.gravity)));
  // Only active colliders get their bounding box updated each step: the links that never
  // collide are parked in DISABLE_SIMULATION below (bit-identical results, 1.2 % fewer
  // instructions a walking step).
  world->setForceUpdateAllAabbs(false);
  // 7 PGS sweeps with warm-started normal rows (BulletWorldConfig): the last sweep's largest
  // change 3.2 N RMS over a walk, against 6.2 N with Bullet's default 10 cold sweeps and the
  // old two-point feet; 9 % fewer instructions a walking step with the feet below.  What it
  // costs: forward slip 1.58-1.76 mm a step (was 1.45-1.53; friction rows start cold and get
  // 3 sweeps fewer).  7 cold sweeps converge as far (3.3 N) but the scripted walk lost 2 of
  // seeds 1-8 to leg 3's support contact flicker at 56.9 s (main shows it too under a 1e-6
  // change of gravity); warm, none of 1-16 halted (docs/simulation.md, "Physics speed").
  if (config.articulated_warm_start > 0.0) {
    world->getSolverInfo().m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    world->getSolverInfo().m_articulatedWarmstartingFactor = static_cast<btScalar>(config.articulated_warm_start);
  }
  world->getSolverInfo().m_numIterations = config.solver_iterations;
  world->getSolverInfo().m_leastSquaresResidualThreshold = static_cast<btScalar>(config.solver_residual);

  ground_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
  ground = std::make_unique<btRigidBody>(0.0f, nullptr, ground_shape.get());
  ground->setFriction(1.0f);
  ground->setCollisionFlags(ground->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
  world->addRigidBody(ground.get(), kGroupGround, kGroupFoot | kGroupBase);

  // ---- mass properties
  MassProps base = MassProps::from(model.body);
  base_com_B = model.body.com;
  const int n_links = kNumLegs * kLinksPerLeg;
  struct LinkProps {
    MassProps hip, thigh, shank, foot;
  };
  std::array<LinkProps, kNumLegs> props{};
  double worst_off = 0.0;
  for (int i = 0; i < kNumLegs; ++i) {
    const LegModel& L = model.legs[sz(i)];
    LinkProps& p = props[sz(i)];
    p.hip = MassProps::from(L.hip_link);
    p.thigh = MassProps::from(L.thigh);
    p.shank = MassProps::from(L.shank);
    p.foot = MassProps::from(L.foot_link);
    // The lead screws are in the description's hip-link and shank inertials.
    for (const MassProps* m : {&p.hip, &p.thigh, &p.shank, &p.foot}) {
      if (!(m->m > 0.0) || !(m->I(0, 0) > 0.0) || !(m->I(1, 1) > 0.0) || !(m->I(2, 2) > 0.0))
        return fail("leg " + std::to_string(L.index) + ": every link needs a positive mass and inertia");
    }
    // Only the foot keeps its joint frame (the others go to principal axes below).
    worst_off = std::max(worst_off, p.foot.off_diagonal_ratio());
    if (!(L.foot.travel > 0.0) || !(L.foot.radius > 0.0) || !(L.foot.stiffness > 0.0))
      return fail("leg " + std::to_string(L.index) + ": the foot needs a positive travel, radius and stiffness");
  }
  dropped_inertia = worst_off;
  if (!(base.m > 0.0)) return fail("the body needs a positive mass");
  worst_off = std::max(worst_off, base.off_diagonal_ratio());

  mb = std::make_unique<btMultiBody>(n_links, static_cast<btScalar>(base.m), base.diagonal(), false, false);
  mass = base.m;
  // Each of hip link, thigh and shank gets a Bullet link frame along its principal axes
  // (Bullet takes a diagonal inertia): P maps principal to joint-frame coordinates. The
  // foot keeps its joint frame (its inertia is diagonal there, and its sphere and axis are
  // given in it); the base keeps the body frame.
  struct Frame {
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
    btVector3 I_diag{0, 0, 0};
  };
  const auto principal = [&](const MassProps& m) {
    Frame f;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.I);
    f.P = es.eigenvectors();
    if (f.P.determinant() < 0) f.P.col(2) = -f.P.col(2);
    const Eigen::Vector3d d = es.eigenvalues();
    f.I_diag = bt(d);
    return f;
  };
  const auto quat = [](const Eigen::Matrix3d& R) {
    btMatrix3x3 B;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) B[r][c] = static_cast<btScalar>(R(r, c));
    btQuaternion q;
    B.getRotation(q);
    return q;
  };
  // rotParentToThis for a child whose joint frame is R_pc in the parent's joint frame:
  // (P_parentᵀ R_pc P_child)ᵀ.
  const auto rot = [&](const Eigen::Matrix3d& P_parent, const Eigen::Matrix3d& R_pc, const Eigen::Matrix3d& P_child) {
    return quat((P_parent.transpose() * R_pc * P_child).transpose());
  };
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  for (int i = 0; i < kNumLegs; ++i) {
    const LegModel& L = model.legs[sz(i)];
    const LegGeometry& g = L.geometry;
    const LinkProps& p = props[sz(i)];
    const Frame fh = principal(p.hip), ft = principal(p.thigh), fs = principal(p.shank);
    Frame ff;
    ff.I_diag = p.foot.diagonal();
    // Hip: pivot ρ (cos δ, 0, −sin δ) in the body frame (thesis), yaw δ about Bullet Z.
    const Eigen::Vector3d pivot_B(model.rho * std::cos(L.delta), 0.0, -model.rho * std::sin(L.delta));
    const Eigen::Matrix3d yaw = Eigen::AngleAxisd(L.delta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    mb->setupRevolute(link_of(i, 0), static_cast<btScalar>(p.hip.m), fh.I_diag, -1, rot(I3, yaw, fh.P),
                      bt(fh.P.transpose() * Eigen::Vector3d(0, 0, 1)), bt_from_thesis(pivot_B - base_com_B),
                      bt(fh.P.transpose() * p.hip.com), true);
    // θ1 about −Y at the pivot (R7, R6) = Bullet (R7, 0, R6) of the hip frame.
    mb->setupRevolute(link_of(i, 1), static_cast<btScalar>(p.thigh.m), ft.I_diag, link_of(i, 0), rot(fh.P, I3, ft.P),
                      bt(ft.P.transpose() * Eigen::Vector3d(0, -1, 0)),
                      bt(fh.P.transpose() * (Eigen::Vector3d(g.R7, 0, g.R6) - p.hip.com)),
                      bt(ft.P.transpose() * p.thigh.com), true);
    // θ2 − θ1 about −Y at the coupler midpoint, R1 along the thigh.
    mb->setupRevolute(link_of(i, 2), static_cast<btScalar>(p.shank.m), fs.I_diag, link_of(i, 1), rot(ft.P, I3, fs.P),
                      bt(fs.P.transpose() * Eigen::Vector3d(0, -1, 0)),
                      bt(ft.P.transpose() * (Eigen::Vector3d(g.R1, 0, 0) - p.thigh.com)),
                      bt(fs.P.transpose() * p.shank.com), true);
    // Foot: prismatic along −Z, R2 below the coupler midpoint; q = 0 compressed.
    mb->setupPrismatic(link_of(i, 3), static_cast<btScalar>(p.foot.m), ff.I_diag, link_of(i, 2), rot(fs.P, I3, ff.P),
                       btVector3(0, 0, -1), bt(fs.P.transpose() * (Eigen::Vector3d(0, 0, -g.R2) - p.shank.com)),
                       bt(p.foot.com), true);
    mass += p.hip.m + p.thigh.m + p.shank.m + p.foot.m;
    legs[sz(i)].sphere_local = bt(-p.foot.com);
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0);
  mb->setAngularDamping(0);
  mb->setHasSelfCollision(false);
  mb->setCanSleep(false);
  mb->setUseGyroTerm(true);
  mb->setMaxAppliedImpulse(1000);
  mb->setMaxCoordinateVelocity(100);
  for (int k = 0; k < n_links; ++k) {
    mb->getLink(k).m_jointDamping = 0;
    mb->getLink(k).m_jointFriction = 0;
  }

  // ---- pose: body level at the held height, joints at the plant's positions
  held = true;
  update_targets(true);
  for (int i = 0; i < kNumLegs; ++i) {
    const Leg& l = legs[sz(i)];
    mb->setJointPos(link_of(i, 0), static_cast<btScalar>(l.target.theta3));
    mb->setJointPos(link_of(i, 1), static_cast<btScalar>(l.target.theta1));
    mb->setJointPos(link_of(i, 2), static_cast<btScalar>(l.target.theta2 - l.target.theta1));
    mb->setJointPos(link_of(i, 3), static_cast<btScalar>(model.legs[sz(i)].foot.travel));
  }
  world->addMultiBody(mb.get());

  // ---- colliders: every link has one (a constraint on a link without a collider is
  // never solved in 3.24); only the feet and the base collide, and only with the ground.
  empty_shape = std::make_unique<btCompoundShape>();
  base_shape = std::make_unique<btCylinderShapeZ>(
      btVector3(static_cast<btScalar>(model.ring_radius), static_cast<btScalar>(model.ring_radius),
                static_cast<btScalar>(0.5 * model.ring_separation + 0.003)));
  {
    auto c = std::make_unique<btMultiBodyLinkCollider>(mb.get(), -1);
    c->setCollisionShape(base_shape.get());
    c->setFriction(0.5f);
    world->addCollisionObject(c.get(), kGroupBase, kGroupGround);
    mb->setBaseCollider(c.get());
    colliders.push_back(std::move(c));
  }
  for (int i = 0; i < kNumLegs; ++i) {
    for (int k = 0; k < kLinksPerLeg; ++k) {
      auto c = std::make_unique<btMultiBodyLinkCollider>(mb.get(), link_of(i, k));
      if (k == 3) {
        // A convex shape of one sphere, not a compound with a sphere child: on the plane it
        // keeps one contact point.  Bullet sizes a manifold's breaking threshold from the
        // shape's bounds (2 % of their radius): 0.52 mm for the compound, so a rolling foot's
        // new point landed beside the old one and both shared the load (4.6 % of the foot
        // manifolds held two points 0.5 mm apart, which also slowed the PGS: 6.2 N RMS last-
        // sweep change at 10 sweeps); 1.9 mm for this shape (its bounds hold Bullet's 4 cm
        // convex margin), so the new point replaces the old (0.9 N at 10 sweeps, 4 % fewer
        // instructions a walking step).  The extra 1.4 mm only keeps speculative points of a
        // foot just above the ground, whose normal rows act only against penetration.
        const btVector3 centre = legs[sz(i)].sphere_local;
        const btScalar radius = static_cast<btScalar>(model.legs[sz(i)].foot.radius);
        foot_shapes[sz(i)] = std::make_unique<btMultiSphereShape>(&centre, &radius, 1);
        c->setCollisionShape(foot_shapes[sz(i)].get());
        c->setFriction(static_cast<btScalar>(config.foot_friction));
        c->setCollisionFlags(c->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
        world->addCollisionObject(c.get(), kGroupFoot, kGroupGround);
      } else {
        c->setCollisionShape(empty_shape.get());
        world->addCollisionObject(c.get(), 0, 0);
        // Never paired (group and mask 0): its bounding box need not follow the link.
        // DISABLE_SIMULATION only takes it out of updateAabbs: Bullet's multibody code
        // treats a link as asleep only in ISLAND_SLEEPING, and setActivationState leaves
        // DISABLE_SIMULATION alone.
        c->forceActivationState(DISABLE_SIMULATION);
      }
      mb->getLink(link_of(i, k)).m_collider = c.get();
      colliders.push_back(std::move(c));
    }
  }

  // ---- drive constraints (hip, θ1, θ2 − θ1) and the foot's travel limits
  const btScalar max_impulse = static_cast<btScalar>(config.motor_max_torque * h);
  for (int i = 0; i < kNumLegs && config.drive == DriveModel::kConstraint; ++i) {
    for (int k = 0; k < 3; ++k) {
      auto m = std::make_unique<btMultiBodyJointMotor>(mb.get(), link_of(i, k), 0.0f, max_impulse);
      m->setErp(1.0f);
      m->setRhsClamp(static_cast<btScalar>(50.0));
      legs[sz(i)].motor[k] = m.get();
      world->addMultiBodyConstraint(m.get());
      constraints.push_back(std::move(m));
    }
  }
  pin_base();
  refresh();
  return true;
}

void BulletWorld::Impl::update_targets(bool first) noexcept {
  for (int i = 0; i < kNumLegs; ++i) {
    Leg& l = legs[sz(i)];
    const LegGeometry& g = model.legs[sz(i)].geometry;
    const JointCoords q{plant->truth(i, hal::Joint::kL1).position, plant->truth(i, hal::Joint::kL2).position,
                        plant->truth(i, hal::Joint::kHip).position};
    if (first) {
      NaturalCoords n;
      if (assemble(g, q.L1, q.L2, n)) {
        l.kin.natural = n;
        l.kin.valid = true;
      } else {
        reset_to_home(g, l.kin);
      }
      l.kin.has_previous = false;
    }
    const ModellingCoords previous = l.target;
    if (forward_kinematics(g, q, l.kin).converged()) {
      l.target = modelling_from_natural(g, l.kin.natural, q.theta3);
      l.have_target = true;
    } else {
      l.target.theta3 = q.theta3;  // keep the last good (θ1, θ2)
    }
    if (!l.have_target) continue;
    if (first) {
      const double p0[3] = {l.target.theta3, l.target.theta1, l.target.theta2 - l.target.theta1};
      for (int k = 0; k < 3; ++k) {
        l.p_des[k] = p0[k];
        l.v_des[k] = 0.0;
      }
      continue;
    }
    const double v[3] = {(l.target.theta3 - previous.theta3) / h, (l.target.theta1 - previous.theta1) / h,
                         ((l.target.theta2 - l.target.theta1) - (previous.theta2 - previous.theta1)) / h};
    const double p[3] = {l.target.theta3, l.target.theta1, l.target.theta2 - l.target.theta1};
    for (int k = 0; k < 3; ++k) {
      l.p_des[k] = p[k];
      l.v_des[k] = v[k];
      if (!l.motor[k]) continue;
      l.motor[k]->setPositionTarget(static_cast<btScalar>(p[k]), static_cast<btScalar>(config.motor_position_gain));
      l.motor[k]->setVelocityTarget(static_cast<btScalar>(v[k]), 1.0f);
    }
  }
}

void BulletWorld::Impl::apply_forces() noexcept {
  for (int i = 0; i < kNumLegs; ++i) {
    Leg& l = legs[sz(i)];
    const FootSpring& f = model.legs[sz(i)].foot;
    const int k = link_of(i, 3);
    const double q = static_cast<double>(mb->getJointPos(k));
    const double qd = static_cast<double>(mb->getJointVel(k));
    // The spring inside its travel; stiff end stops outside it (explicit: cheaper than a
    // joint-limit constraint's two rows, and stable: k_stop h² / m_foot ≪ 4).
    double F = f.preload + f.stiffness * (f.travel - std::clamp(q, 0.0, f.travel)) - f.damping * qd;
    if (q > f.travel) F -= config.stop_stiffness * (q - f.travel) + config.stop_damping * qd;
    else if (q < 0.0) F += -config.stop_stiffness * q - config.stop_damping * qd;
    l.spring_force = F;
    mb->addJointTorque(k, static_cast<btScalar>(F));
    if (l.push_W.squaredNorm() > 0.0) mb->addLinkForce(link_of(i, 2), bt_from_thesis(l.push_W));
    if (config.drive != DriveModel::kExplicitPd) continue;
    for (int j = 0; j < 3; ++j) {
      const int link = link_of(i, j);
      const double e = l.p_des[j] - static_cast<double>(mb->getJointPos(link));
      const double ed = l.v_des[j] - static_cast<double>(mb->getJointVel(link));
      const double tau = std::clamp(l.K[j] * e + l.C[j] * ed,
                                    -config.motor_max_torque, config.motor_max_torque);
      l.tau[j] = tau;
      mb->addJointTorque(link, static_cast<btScalar>(tau));
    }
  }
}

void BulletWorld::Impl::read_loads() noexcept {
  for (int i = 0; i < kNumLegs; ++i) {
    Leg& l = legs[sz(i)];
    const LegGeometry& g = model.legs[sz(i)].geometry;
    // Generalized forces the drive constraints applied (impulse / step), in the chain's
    // coordinates (θ3, q1 = θ1, q2 = θ2 − θ1); in (θ1, θ2): τ_θ1 = τ_q1 − τ_q2, τ_θ2 = τ_q2.
    const bool constraint = config.drive == DriveModel::kConstraint;
    const double tau_hip = constraint ? static_cast<double>(l.motor[0]->getAppliedImpulse(0)) / h : l.tau[0];
    const double tau_q1 = constraint ? static_cast<double>(l.motor[1]->getAppliedImpulse(0)) / h : l.tau[1];
    const double tau_q2 = constraint ? static_cast<double>(l.motor[2]->getAppliedImpulse(0)) / h : l.tau[2];
    const Eigen::Vector2d tau(tau_q1 - tau_q2, tau_q2);
    Eigen::Vector2d F = Eigen::Vector2d::Zero();
    if (l.kin.valid) {
      const LegJacobian J = leg_jacobian(g, l.kin);
      if (J.status != JacobianStatus::kSingular) F = J.M.transpose().inverse() * tau;  // τ = Mᵀ F
    }
    // What the drives apply, the environment loads them with the opposite.
    l.load = {-F(0), -F(1), -tau_hip};
    for (int j = 0; j < 3; ++j) {
      const double v = std::isfinite(l.load[sz(j)]) ? l.load[sz(j)] : 0.0;
      plant->set_joint_load(i, static_cast<hal::Joint>(j), v);
    }
    const double compression = model.legs[sz(i)].foot.travel - static_cast<double>(mb->getJointPos(link_of(i, 3)));
    plant->set_loaded(i, compression >= config.contact_compression);
  }
}

void BulletWorld::Impl::pin_base() noexcept {
  if (!held) return;
  btTransform tr = mb->getBaseWorldTransform();
  // Level, at the held height; x, Y and yaw kept.
  const btMatrix3x3& R = tr.getBasis();
  const btScalar yaw = std::atan2(R[1][0], R[0][0]);
  btQuaternion q(btVector3(0, 0, 1), yaw);
  tr.setRotation(q);
  btVector3 o = tr.getOrigin();
  // The base origin is the COM: the body origin's height is held.
  const btVector3 com_offset = btMatrix3x3(q) * bt_from_thesis(base_com_B);
  o.setZ(static_cast<btScalar>(held_height) + com_offset.z());
  tr.setOrigin(o);
  mb->setBaseWorldTransform(tr);
  mb->setBaseVel(btVector3(0, 0, static_cast<btScalar>(held_vy)));
  mb->setBaseOmega(btVector3(0, 0, 0));
}

void BulletWorld::Impl::tune_gains() noexcept {
  gains_ready = true;
  if (config.drive != DriveModel::kExplicitPd) return;
  // (M⁻¹)_jj from the articulated-body response to a unit generalized force on joint j
  // (the ABA caches of the step just taken).  Allocates, once.
  const int n = 6 + mb->getNumDofs();
  btAlignedObjectArray<btScalar> force, out, scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  force.resize(n, 0);
  out.resize(n, 0);
  for (int i = 0; i < kNumLegs; ++i)
    for (int j = 0; j < 3; ++j) {
      const int dof = 6 + link_of(i, j);  // one dof per link
      force[dof] = 1;
      mb->calcAccelerationDeltasMultiDof(&force[0], &out[0], scratch_r, scratch_v);
      force[dof] = 0;
      const double inv_m = static_cast<double>(out[dof]);
      const double m = inv_m > 0 ? 1.0 / inv_m : 0.0;
      legs[sz(i)].K[j] = config.pd_stiffness_fraction * m / (h * h);
      legs[sz(i)].C[j] = config.pd_damping_fraction * m / h;
    }
}

void BulletWorld::Impl::pose_kinematically() noexcept {
  // On the stand, feet in the air: the chain is where the drives put it, springs extended,
  // nothing loads the drives (the hanging legs' own weight, a few newtons against the
  // drives' 12–40 N of friction, is left out).
  for (int i = 0; i < kNumLegs; ++i) {
    Leg& l = legs[sz(i)];
    for (int k = 0; k < 3; ++k) {
      mb->setJointPos(link_of(i, k), static_cast<btScalar>(l.p_des[k]));
      mb->setJointVel(link_of(i, k), static_cast<btScalar>(l.v_des[k]));
      l.tau[k] = 0.0;
    }
    mb->setJointPos(link_of(i, 3), static_cast<btScalar>(model.legs[sz(i)].foot.travel));
    mb->setJointVel(link_of(i, 3), 0);
    l.spring_force = model.legs[sz(i)].foot.preload;
    l.load = {0.0, 0.0, 0.0};
    for (int j = 0; j < 3; ++j) plant->set_joint_load(i, static_cast<hal::Joint>(j), 0.0);
    plant->set_loaded(i, false);
  }
  refresh();
}

// ------------------------------------------------------------------------ BulletWorld

BulletWorld::BulletWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

BulletWorld::~BulletWorld() {
  if (!impl_ || !impl_->world) return;
  Impl& w = *impl_;
  for (auto& c : w.constraints) w.world->removeMultiBodyConstraint(c.get());
  if (w.mb) w.world->removeMultiBody(w.mb.get());
  for (auto& c : w.colliders) w.world->removeCollisionObject(c.get());
  if (w.ground) w.world->removeRigidBody(w.ground.get());
  w.constraints.clear();
  w.colliders.clear();
  w.mb.reset();
  w.world.reset();
}

std::unique_ptr<BulletWorld> BulletWorld::create(const RobotModel& model, plant::Plant& plant,
                                                 const BulletWorldConfig& config, double height, std::string* why) {
  if (!(height > 0.0) || !std::isfinite(height)) {
    if (why) *why = "bullet world: the initial body height must be positive";
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->model = model;
  impl->plant = &plant;
  impl->config = config;
  impl->held_height = height;
  impl->t = plant.time(0);
  std::unique_ptr<BulletWorld> w(new BulletWorld(std::move(impl)));
  if (!w->impl_->build(why)) return nullptr;
  return w;
}

void BulletWorld::advance(hal::Time to) noexcept {
  while (impl_->t + impl_->dt <= to) step();
}

void BulletWorld::step() noexcept {
  Impl& w = *impl_;
  const hal::Time next = w.t + w.dt;
  for (int i = 0; i < kNumLegs; ++i) w.plant->advance(i, next);  // the drives, with the last loads
  w.update_targets(false);
  if (w.held) {
    w.held_height += w.held_vy * w.h;
    w.pin_base();
  }
  if (w.held && w.kinematic_stand && w.gains_ready) {
    w.pose_kinematically();
    w.t = next;
    return;
  }
  w.apply_forces();
  // One substep of exactly h: addJointTorque is cleared after every substep.
  w.world->stepSimulation(static_cast<btScalar>(w.h), 0, static_cast<btScalar>(w.h));
  if (!w.gains_ready) w.tune_gains();
  if (w.held) {
    w.pin_base();
    w.refresh();
  }
  w.read_loads();
  w.t = next;
}

hal::Time BulletWorld::time() const noexcept { return impl_->t; }

void BulletWorld::hold_base(double height, double v_y) noexcept {
  if (!std::isfinite(height) || !std::isfinite(v_y)) return;
  impl_->held = true;
  impl_->held_height = height;
  impl_->held_vy = v_y;
  impl_->pin_base();
  impl_->refresh();
}

void BulletWorld::release_base() noexcept {
  impl_->held = false;
  impl_->held_vy = 0.0;
}

bool BulletWorld::base_held() const noexcept { return impl_->held; }

void BulletWorld::set_kinematic_stand(bool on) noexcept { impl_->kinematic_stand = on; }

BodyState BulletWorld::body() const noexcept {
  const Impl& w = *impl_;
  BodyState b;
  const btTransform tr = w.body_transform();
  b.p_WB = thesis_from_bt(tr.getOrigin());
  const Eigen::Matrix3d C = C_bt_thesis();
  Eigen::Matrix3d R_bt;
  const btMatrix3x3& B = tr.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_bt(r, c) = static_cast<double>(B[r][c]);
  b.R_WB = C.transpose() * R_bt * C;
  b.v_WB = thesis_from_bt(w.mb->getBaseVel());
  // Heading: the body x axis projected on the ground; thesis yaw about +y maps x to
  // (cos a, 0, −sin a).
  const Eigen::Vector3d x = b.R_WB.col(0);
  b.yaw = std::atan2(-x.z(), x.x());
  b.tilt = std::acos(std::clamp(b.R_WB(1, 1), -1.0, 1.0));
  return b;
}

Eigen::Vector3d BulletWorld::com_W() const noexcept {
  const Impl& w = *impl_;
  btVector3 s = w.mb->getBaseMass() * w.mb->getBasePos();
  double m = static_cast<double>(w.mb->getBaseMass());
  for (int k = 0; k < w.mb->getNumLinks(); ++k) {
    const btScalar mk = w.mb->getLinkMass(k);
    s += mk * w.mb->localPosToWorld(k, btVector3(0, 0, 0));
    m += static_cast<double>(mk);
  }
  return thesis_from_bt(s) / m;
}

double BulletWorld::total_mass() const noexcept { return impl_->mass; }

double BulletWorld::dropped_inertia_ratio() const noexcept { return impl_->dropped_inertia; }

Eigen::Vector3d BulletWorld::foot_W(int leg) const noexcept {
  const Impl& w = *impl_;
  const btVector3 c = w.mb->localPosToWorld(link_of(leg, 3), w.legs[sz(leg)].sphere_local);
  return thesis_from_bt(c) - Eigen::Vector3d(0, w.model.legs[sz(leg)].foot.radius, 0);
}

Eigen::Vector3d BulletWorld::kinematic_foot_W(int leg) const noexcept {
  const Impl& w = *impl_;
  const int k = link_of(leg, 3);
  // q = 0 of the prismatic joint: the foot link's origin moved back up the strut by q.
  const btVector3 origin = w.mb->localPosToWorld(k, w.legs[sz(leg)].sphere_local);
  const btVector3 axis = w.mb->localDirToWorld(k, btVector3(0, 0, -1));
  return thesis_from_bt(origin - w.mb->getJointPos(k) * axis);
}

double BulletWorld::spring_compression(int leg) const noexcept {
  const Impl& w = *impl_;
  return w.model.legs[sz(leg)].foot.travel - static_cast<double>(w.mb->getJointPos(link_of(leg, 3)));
}

double BulletWorld::spring_force(int leg) const noexcept { return impl_->legs[sz(leg)].spring_force; }

bool BulletWorld::foot_contact(int leg) const noexcept {
  return spring_compression(leg) >= impl_->config.contact_compression;
}

std::array<double, 3> BulletWorld::joint_load(int leg) const noexcept { return impl_->legs[sz(leg)].load; }

ModellingCoords BulletWorld::simulated_modelling(int leg) const noexcept {
  const Impl& w = *impl_;
  const double t3 = static_cast<double>(w.mb->getJointPos(link_of(leg, 0)));
  const double t1 = static_cast<double>(w.mb->getJointPos(link_of(leg, 1)));
  const double t21 = static_cast<double>(w.mb->getJointPos(link_of(leg, 2)));
  return ModellingCoords{t1, t1 + t21, t3};
}

ModellingCoords BulletWorld::target_modelling(int leg) const noexcept { return impl_->legs[sz(leg)].target; }

Eigen::Vector3d BulletWorld::foot_ground_force(int leg) const noexcept {
  const Impl& w = *impl_;
  const btCollisionObject* foot = w.mb->getLink(link_of(leg, 3)).m_collider;
  btVector3 f(0, 0, 0);
  const int n = w.dispatcher->getNumManifolds();
  for (int k = 0; k < n; ++k) {
    const btPersistentManifold* m = w.dispatcher->getManifoldByIndexInternal(k);
    const btScalar sign = m->getBody0() == foot ? 1 : m->getBody1() == foot ? -1 : 0;
    if (sign == 0) continue;
    for (int c = 0; c < m->getNumContacts(); ++c) {
      const btManifoldPoint& p = m->getContactPoint(c);
      // Impulses act on body 0 along +normal and +friction directions.
      f += sign * (p.getAppliedImpulse() * p.m_normalWorldOnB + p.m_appliedImpulseLateral1 * p.m_lateralFrictionDir1 +
                   p.m_appliedImpulseLateral2 * p.m_lateralFrictionDir2);
    }
  }
  return thesis_from_bt(f) / w.h;
}

Eigen::Vector3d BulletWorld::foot_axis_W(int leg) const noexcept {
  return thesis_from_bt(impl_->mb->localDirToWorld(link_of(leg, 3), btVector3(0, 0, -1)));
}

double BulletWorld::ground_normal_force() const noexcept {
  const Impl& w = *impl_;
  double sum = 0.0;
  const int n = w.dispatcher->getNumManifolds();
  for (int k = 0; k < n; ++k) {
    const btPersistentManifold* m = w.dispatcher->getManifoldByIndexInternal(k);
    for (int c = 0; c < m->getNumContacts(); ++c) sum += static_cast<double>(m->getContactPoint(c).getAppliedImpulse());
  }
  return sum / w.h;
}

bool BulletWorld::base_on_ground() const noexcept {
  const Impl& w = *impl_;
  const btCollisionObject* base = w.mb->getBaseCollider();
  const int n = w.dispatcher->getNumManifolds();
  for (int k = 0; k < n; ++k) {
    const btPersistentManifold* m = w.dispatcher->getManifoldByIndexInternal(k);
    if (m->getBody0() != base && m->getBody1() != base) continue;
    for (int c = 0; c < m->getNumContacts(); ++c)
      if (m->getContactPoint(c).getDistance() < static_cast<btScalar>(0.001)) return true;
  }
  return false;
}

void BulletWorld::set_leg_push(int leg, const Eigen::Vector3d& force_W) noexcept {
  if (leg < 0 || leg >= kNumLegs || !force_W.allFinite()) return;
  impl_->legs[sz(leg)].push_W = force_W;
}

const BulletWorldConfig& BulletWorld::config() const noexcept { return impl_->config; }

std::array<double, 3> BulletWorld::pd_stiffness(int leg) const noexcept {
  const auto& l = impl_->legs[sz(leg)];
  return {l.K[0], l.K[1], l.K[2]};
}
std::array<double, 3> BulletWorld::pd_damping(int leg) const noexcept {
  const auto& l = impl_->legs[sz(leg)];
  return {l.C[0], l.C[1], l.C[2]};
}

}  // namespace hexplorer::bullet
