// Stepping the physics of the Bullet backend (bullet_world.hpp): the drives' targets and
// forces, the physics step, the loads back to the plant, and what the world reports (body
// state, feet, contacts, sensors).  Building the world is in bullet_world.cpp.
#include <algorithm>
#include <cmath>

#include "bullet_world_impl.hpp"
#include "hexplorer/kinematics/jacobian.hpp"

namespace hexplorer::bullet {

void BulletWorld::Impl::update_targets(bool first) noexcept {
  for (LegSlot i : kLegSlots) {
    Leg& l = legs[i.index()];
    const LegGeometry& g = model.legs[i.index()].geometry;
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
  for (LegSlot i : kLegSlots) {
    Leg& l = legs[i.index()];
    const FootSpring& f = model.legs[i.index()].foot;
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
  for (LegSlot i : kLegSlots) {
    Leg& l = legs[i.index()];
    const LegGeometry& g = model.legs[i.index()].geometry;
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
    const double compression = model.legs[i.index()].foot.travel - static_cast<double>(mb->getJointPos(link_of(i, 3)));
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
  for (LegSlot i : kLegSlots)
    for (int j = 0; j < 3; ++j) {
      const int dof = 6 + link_of(i, j);  // one dof per link
      force[dof] = 1;
      mb->calcAccelerationDeltasMultiDof(&force[0], &out[0], scratch_r, scratch_v);
      force[dof] = 0;
      const double inv_m = static_cast<double>(out[dof]);
      const double m = inv_m > 0 ? 1.0 / inv_m : 0.0;
      legs[i.index()].K[j] = config.pd_stiffness_fraction * m / (h * h);
      legs[i.index()].C[j] = config.pd_damping_fraction * m / h;
    }
}

void BulletWorld::Impl::pose_kinematically() noexcept {
  // On the stand, feet in the air: the chain is where the drives put it, springs extended,
  // nothing loads the drives (the hanging legs' own weight, a few newtons against the
  // drives' 12–40 N of friction, is left out).
  for (LegSlot i : kLegSlots) {
    Leg& l = legs[i.index()];
    for (int k = 0; k < 3; ++k) {
      mb->setJointPos(link_of(i, k), static_cast<btScalar>(l.p_des[k]));
      mb->setJointVel(link_of(i, k), static_cast<btScalar>(l.v_des[k]));
      l.tau[k] = 0.0;
    }
    mb->setJointPos(link_of(i, 3), static_cast<btScalar>(model.legs[i.index()].foot.travel));
    mb->setJointVel(link_of(i, 3), 0);
    l.spring_force = model.legs[i.index()].foot.preload;
    l.load = {0.0, 0.0, 0.0};
    for (int j = 0; j < 3; ++j) plant->set_joint_load(i, static_cast<hal::Joint>(j), 0.0);
    plant->set_loaded(i, false);
  }
  refresh();
}

void BulletWorld::advance(hal::Time to) noexcept {
  while (impl_->t + impl_->dt <= to) step();
}

void BulletWorld::step() noexcept {
  Impl& w = *impl_;
  const hal::Time next = w.t + w.dt;
  for (LegSlot i : kLegSlots) w.plant->advance(i, next);  // the drives, with the last loads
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

void BulletWorld::place(double height, double compression) noexcept {
  if (!std::isfinite(height) || !std::isfinite(compression)) return;
  Impl& w = *impl_;
  w.update_targets(true);
  for (LegSlot i : kLegSlots) {
    Impl::Leg& l = w.legs[i.index()];
    const FootSpring& f = w.model.legs[i.index()].foot;
    for (int k = 0; k < 3; ++k) {
      w.mb->setJointPos(link_of(i, k), static_cast<btScalar>(l.p_des[k]));
      w.mb->setJointVel(link_of(i, k), 0);
      l.tau[k] = 0.0;
    }
    const double c = std::clamp(compression, 0.0, f.travel);
    w.mb->setJointPos(link_of(i, 3), static_cast<btScalar>(f.travel - c));
    w.mb->setJointVel(link_of(i, 3), 0);
    l.spring_force = f.preload + f.stiffness * c;
    l.load = {0.0, 0.0, 0.0};
    for (int j = 0; j < 3; ++j) w.plant->set_joint_load(i, static_cast<hal::Joint>(j), 0.0);
    w.plant->set_loaded(i, c >= w.config.contact_compression);
  }
  hold_base(height, 0.0);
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

Eigen::Vector3d BulletWorld::foot_W(LegSlot leg) const noexcept {
  const Impl& w = *impl_;
  const btVector3 c = w.mb->localPosToWorld(link_of(leg, 3), w.legs[leg.index()].sphere_local);
  return thesis_from_bt(c) - Eigen::Vector3d(0, w.model.legs[leg.index()].foot.radius, 0);
}

Eigen::Vector3d BulletWorld::kinematic_foot_W(LegSlot leg) const noexcept {
  const Impl& w = *impl_;
  const int k = link_of(leg, 3);
  // q = 0 of the prismatic joint: the foot link's origin moved back up the strut by q.
  const btVector3 origin = w.mb->localPosToWorld(k, w.legs[leg.index()].sphere_local);
  const btVector3 axis = w.mb->localDirToWorld(k, btVector3(0, 0, -1));
  return thesis_from_bt(origin - w.mb->getJointPos(k) * axis);
}

double BulletWorld::spring_compression(LegSlot leg) const noexcept {
  const Impl& w = *impl_;
  return w.model.legs[leg.index()].foot.travel - static_cast<double>(w.mb->getJointPos(link_of(leg, 3)));
}

double BulletWorld::spring_force(LegSlot leg) const noexcept { return impl_->legs[leg.index()].spring_force; }

bool BulletWorld::foot_contact(LegSlot leg) const noexcept {
  return spring_compression(leg) >= impl_->config.contact_compression;
}

std::array<double, 3> BulletWorld::joint_load(LegSlot leg) const noexcept { return impl_->legs[leg.index()].load; }

ModellingCoords BulletWorld::simulated_modelling(LegSlot leg) const noexcept {
  const Impl& w = *impl_;
  const double t3 = static_cast<double>(w.mb->getJointPos(link_of(leg, 0)));
  const double t1 = static_cast<double>(w.mb->getJointPos(link_of(leg, 1)));
  const double t21 = static_cast<double>(w.mb->getJointPos(link_of(leg, 2)));
  return ModellingCoords{t1, t1 + t21, t3};
}

ModellingCoords BulletWorld::target_modelling(LegSlot leg) const noexcept { return impl_->legs[leg.index()].target; }

Eigen::Vector3d BulletWorld::foot_ground_force(LegSlot leg) const noexcept {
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

Eigen::Vector3d BulletWorld::foot_axis_W(LegSlot leg) const noexcept {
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

void BulletWorld::set_leg_push(LegSlot leg, const Eigen::Vector3d& force_W) noexcept {
  if (!force_W.allFinite()) return;
  impl_->legs[leg.index()].push_W = force_W;
}

const BulletWorldConfig& BulletWorld::config() const noexcept { return impl_->config; }

std::array<double, 3> BulletWorld::pd_stiffness(LegSlot leg) const noexcept {
  const auto& l = impl_->legs[leg.index()];
  return {l.K[0], l.K[1], l.K[2]};
}
std::array<double, 3> BulletWorld::pd_damping(LegSlot leg) const noexcept {
  const auto& l = impl_->legs[leg.index()];
  return {l.C[0], l.C[1], l.C[2]};
}

}  // namespace hexplorer::bullet
