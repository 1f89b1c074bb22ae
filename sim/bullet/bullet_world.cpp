// Building the physics of the Bullet backend (bullet_world.hpp): a btMultiBody serial chain
// per leg in modelling coordinates, its colliders and shapes, the drive constraints and the
// solver set-up.  The step is in bullet_world_step.cpp.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "bullet_world_impl.hpp"

namespace hexplorer::bullet {
namespace {

// Collision groups.
constexpr int kGroupGround = 1, kGroupFoot = 2, kGroupBase = 4;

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

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}

}  // namespace

bool BulletWorld::Impl::build(std::string* why) {
  const auto fail = [&](const std::string& m) {
    if (why) *why = "bullet world: " + m;
    return false;
  };
  if (!(config.foot_friction > 0.0) || !(config.solver_iterations >= 1) ||
      !(config.motor_position_gain > 0.0 && config.motor_position_gain <= 1.0) || !(config.motor_max_torque > 0.0) ||
      !(config.contact_compression > 0.0) || !(config.gravity >= 0.0) ||
      !(config.articulated_warm_start >= 0.0 && config.articulated_warm_start <= 1.0) ||
      !(config.mass_scale > 0.0 && std::isfinite(config.mass_scale)) ||
      !(config.payload_kg >= 0.0 && std::isfinite(config.payload_kg)) || !std::isfinite(config.payload_x) ||
      !std::isfinite(config.payload_z))
    return fail("foot_friction, solver_iterations, motor_max_torque, contact_compression and mass_scale must be "
                "positive, motor_position_gain in (0, 1], articulated_warm_start in [0, 1], gravity and payload_kg "
                ">= 0, the payload's position finite");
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
  // collide are parked in DISABLE_SIMULATION below (bit-identical results, fewer
  // instructions a step: docs/simulation.md, "Physics speed").
  world->setForceUpdateAllAabbs(false);
  // 7 PGS sweeps with warm-started normal rows (BulletWorldConfig): Bullet warm-starts only
  // the normal rows, so the friction rows get 3 sweeps fewer than Bullet's default 10 and
  // the support feet slip a little more.  The sweeps tried, warm and cold, their
  // convergence, cost and slip: docs/tuning.md, solver_iterations.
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

  // ---- mass properties (× mass_scale; the payload lumped into the base)
  const auto scaled = [&](const Inertial& in) {
    MassProps p = MassProps::from(in);
    p.m *= config.mass_scale;
    p.I *= config.mass_scale;
    return p;
  };
  MassProps base = scaled(model.body);
  base.add_point(config.payload_kg,
                 C_bt_thesis() * Eigen::Vector3d(config.payload_x, model.body.com.y(), config.payload_z));
  base_com_B = config.payload_kg > 0.0 ? Eigen::Vector3d(C_bt_thesis().transpose() * base.com) : model.body.com;
  const int n_links = kNumLegs * kLinksPerLeg;
  struct LinkProps {
    MassProps hip, thigh, shank, foot;
  };
  std::array<LinkProps, kNumLegs> props{};
  double worst_off = 0.0;
  for (LegSlot i : kLegSlots) {
    const LegModel& L = model.legs[i.index()];
    LinkProps& p = props[i.index()];
    p.hip = scaled(L.hip_link);
    p.thigh = scaled(L.thigh);
    p.shank = scaled(L.shank);
    p.foot = scaled(L.foot_link);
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
  for (LegSlot i : kLegSlots) {
    const LegModel& L = model.legs[i.index()];
    const LegGeometry& g = L.geometry;
    const LinkProps& p = props[i.index()];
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
    legs[i.index()].sphere_local = bt(-p.foot.com);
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
  for (LegSlot i : kLegSlots) {
    const Leg& l = legs[i.index()];
    mb->setJointPos(link_of(i, 0), static_cast<btScalar>(l.target.theta3));
    mb->setJointPos(link_of(i, 1), static_cast<btScalar>(l.target.theta1));
    mb->setJointPos(link_of(i, 2), static_cast<btScalar>(l.target.theta2 - l.target.theta1));
    mb->setJointPos(link_of(i, 3), static_cast<btScalar>(model.legs[i.index()].foot.travel));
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
  for (LegSlot i : kLegSlots) {
    for (int k = 0; k < kLinksPerLeg; ++k) {
      auto c = std::make_unique<btMultiBodyLinkCollider>(mb.get(), link_of(i, k));
      if (k == 3) {
        // A convex shape of one sphere, not a compound with a sphere child: on the plane it
        // keeps one contact point.  Bullet sizes a manifold's breaking threshold from the
        // shape's bounds (2 % of their radius): 0.52 mm for the compound, so a rolling foot's
        // new point lands beside the old one and both share the load, two nearly equal rows
        // that slow the PGS; 1.9 mm for this shape (its bounds hold Bullet's 4 cm convex
        // margin), so the new point replaces the old.  The extra 1.4 mm only keeps
        // speculative points of a foot just above the ground, whose normal rows act only
        // against penetration.  The shapes measured: docs/tuning.md, the foot collider.
        const btVector3 centre = legs[i.index()].sphere_local;
        const btScalar radius = static_cast<btScalar>(model.legs[i.index()].foot.radius);
        foot_shapes[i.index()] = std::make_unique<btMultiSphereShape>(&centre, &radius, 1);
        c->setCollisionShape(foot_shapes[i.index()].get());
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
  for (LegSlot i : kLegSlots) {
    if (config.drive != DriveModel::kConstraint) break;
    for (int k = 0; k < 3; ++k) {
      auto m = std::make_unique<btMultiBodyJointMotor>(mb.get(), link_of(i, k), 0.0f, max_impulse);
      m->setErp(1.0f);
      m->setRhsClamp(static_cast<btScalar>(50.0));
      legs[i.index()].motor[k] = m.get();
      world->addMultiBodyConstraint(m.get());
      constraints.push_back(std::move(m));
    }
  }
  pin_base();
  refresh();
  return true;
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
  impl->t = plant.time(LegSlot(0));
  std::unique_ptr<BulletWorld> w(new BulletWorld(std::move(impl)));
  if (!w->impl_->build(why)) return nullptr;
  return w;
}

}  // namespace hexplorer::bullet
