#pragma once
/// \file bullet_world.hpp
/// The physics of the Bullet backend: one `btMultiBody` (floating base + six legs) on a
/// ground plane, coupled at every physics step to the drive models of the plant
/// (include/hexplorer/plant/plant.hpp), which it reuses unchanged.  See docs/simulation.md
/// for the choices and what they cost in fidelity.
///
/// ### The mechanism: a serial chain in modelling coordinates
/// Each leg is the serial chain of the URDF (hip θ3 → θ1 → θ2 − θ1 → foot spring), not
/// the closed RPR loop: the lead screws are emulated through the leg kinematics.  At each
/// step the plant integrates its drives (PWM → motor → gearbox, friction, backlash,
/// self-locking screws, brakes, stops) to the true joint positions (L1, L2, θ3); forward
/// kinematics maps (L1, L2) to (θ1, θ2); the drives (`DriveModel`: explicit PD torques, or
/// one `btMultiBodyJointMotor` per modelling joint) make the chain follow their position and
/// velocity targets.  Because every Hexplorer drive is non-back-drivable (self-locking
/// screws; the hip gearbox), the physics never moves a drive: it only loads it.  What the
/// drives apply is the generalized force τ = (τ_θ1, τ_θ2) the screws exert; their forces are
/// F = M⁻ᵀ τ (M = ∂(L1, L2)/∂(θ1, θ2), jacobian.hpp); −F and −τ_hip go back to the plant
/// as its joint loads (`Plant::set_joint_load`), where they add to the friction of a
/// self-locking drive.  The foot's contact switch sets the plant's loaded/unloaded
/// friction (`Plant::set_loaded`) and its contact sensor.
///
/// Mass properties: the description's link inertials as they are, which include each
/// screw's mass (motor, screw, nut), half in the hip link at its fixed end (f or h) and half
/// in the shank at its coupler end (c or e); nothing is lumped in here.
/// Bullet's links take a diagonal inertia, so hip link, thigh and shank get link frames
/// along their principal axes (with the screws in, the hip link's products of inertia
/// reach 1.5× its smallest moment: they are not negligible).
///
/// ### The foot
/// A prismatic joint along the shank strut with q = 0 fully compressed (the kinematic foot
/// point R2 below the coupler) and q = travel fully extended; an explicit spring
/// F = preload + k (travel − q) − c q̇ pushes it out, and stiff explicit end stops hold it
/// in [0, travel] (within ≈ 1 mm at a tripod's load).  A sphere of the foot radius touches the ground (friction
/// `foot_friction`, with a friction anchor so standing feet do not creep).  The contact
/// switch closes at `contact_compression` of compression.
///
/// ### Axes
/// Bullet is z-up: Bullet (X, Y, Z) = thesis (x, −z, y), as the URDF.  The conversion is
/// done in the implementation's private header only (sim/bullet/bullet_world_impl.hpp);
/// every public value is in thesis axes.
///
/// ### The stand
/// `hold_base` holds the base kinematically at a pose (the robot on a stand, or lowered by
/// it at a vertical speed); `release_base` lets it go.  Bring-up (homing) happens on the
/// stand, as on the plant backend.
///
/// Real time: `advance` and `step` never throw and, once the robot stands on the ground,
/// allocate nothing (Bullet's contact work arrays are reserved in `create` for every
/// manifold full; its other arrays reach their size in the first dynamic steps;
/// test_bullet_allocations counts both operator new and Bullet's allocator over a walk).
/// `create` allocates and reports bad input.
/// Deterministic: the same model, configuration, plant and command sequence give
/// bit-identical results (single thread, no clocks, no randomness).
#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "hexplorer/hal/clock.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::bullet {

/// How the drives move the chain's joints.
enum class DriveModel {
  /// One btMultiBodyJointMotor per joint (implicit, a constraint row each): stiff at any
  /// inertia, but each row costs Bullet two O(links) response computations a step.
  kConstraint,
  /// Explicit PD torques toward the drive's position and velocity (no constraint rows):
  /// about half the step time; the gains are bounded by the lightest link's inertia.
  kExplicitPd,
};

struct BulletWorldConfig {
  DriveModel drive = DriveModel::kExplicitPd;
  /// kExplicitPd gains, as fractions of each joint's effective inertia m (1/(M⁻¹)_jj of
  /// the multibody, measured on the first step, leg in the air): K = k_frac m / h²,
  /// C = c_frac m / h.  Semi-implicit Euler on one joint is stable while
  /// 2 c_frac + k_frac < 4; the coupling between a leg's joints halves that here
  /// ((1.0, 0.5) blows up with the legs in the air), so the defaults (0.4, 0.4) sit at
  /// ≈ 60 % of the limit.  Stiffer is more faithful (docs/simulation.md).
  double pd_stiffness_fraction = 0.4;
  double pd_damping_fraction = 0.4;
  /// Friction coefficient of a foot on the ground (the ground's is 1; Bullet multiplies).
  double foot_friction = 0.8;
  /// PGS iterations of Bullet's multibody solver (at most), and the squared residual below
  /// which it stops early.  7 with the articulated warm start below: 3 sweeps fewer than
  /// Bullet's default 10 cold ones, with every `sim` test and the scripted walk's seeds 1–16
  /// passing (the sweeps tried, their convergence, cost and slip: docs/tuning.md).
  int solver_iterations = 7;
  double solver_residual = 1e-9;
  /// Bullet's articulated warm starting (SOLVER_USE_ARTICULATED_WARMSTARTING): a contact's
  /// normal row starts from the last step's impulse (scaled by this factor and by the ratio
  /// of the rows' right-hand sides); friction rows start from zero.  Off in Bullet by
  /// default; 0 turns it off here.
  double articulated_warm_start = 1.0;
  /// Fraction of a joint's position error the drive constraint removes per step (Bullet's
  /// kp × erp; 1 is dead-beat and makes feet chatter).
  double motor_position_gain = 0.2;
  /// Most generalized force a drive constraint applies [N m] (the self-locking drives hold
  /// anything the structure would: this only bounds a numerical blow-up).
  double motor_max_torque = 500.0;
  /// Spring compression at which the foot's contact switch closes [m].
  double contact_compression = 0.001;
  /// The foot's end stops (explicit, outside [0, travel]) [N/m, N s/m]: the foot weighs
  /// 0.05 kg, so k h² / m = 0.6 at 1 ms (stable below 4).
  double stop_stiffness = 3.0e4;
  double stop_damping = 20.0;
  /// Gravity [m/s²].
  double gravity = 9.81;
  /// Every link's mass and inertia (the body's and the legs') × this (> 0).
  double mass_scale = 1.0;
  /// A point mass on the body [kg] (≥ 0) at (x, z) in {B} [m], at the height of the body's
  /// centre of mass: lumped into the base's mass properties (MassProps::add_point).
  double payload_kg = 0.0, payload_x = 0.0, payload_z = 0.0;
};

/// The rigid base, thesis axes, world frame {W} (ground y = 0).
struct BodyState {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();   ///< body-frame origin (leg-frame height) [m]
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();   ///< velocity of the base COM [m/s]
  double yaw = 0.0;   ///< heading about y [rad] (of the body x axis projected on the ground)
  double tilt = 0.0;  ///< angle between the body y axis and the vertical [rad]
};

class BulletWorld {
 public:
  /// Builds the multibody of `model` posed at the plant's current joint positions with the
  /// body frame at `X_WB0` (thesis axes; yaw about y and height), held on the stand.  The
  /// plant must outlive the world; the world drives its time (`Plant::advance`).  Null and
  /// `*why` on a bad model or configuration.  Not real-time.
  static std::unique_ptr<BulletWorld> create(const RobotModel& model, plant::Plant& plant,
                                             const BulletWorldConfig& config, double height,
                                             std::string* why);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  /// Steps plant and physics together in whole physics steps up to `to`.
  void advance(hal::Time to) noexcept;
  /// One physics step: the plant's drives, the drive targets, the foot springs, Bullet,
  /// then the loads back to the plant.
  void step() noexcept;
  hal::Time time() const noexcept;

  /// Holds the base at height `height` (body origin above the ground), level, at the
  /// current x, z and yaw, moving it vertically at `v_y` [m/s] while held.
  void hold_base(double height, double v_y) noexcept;
  void release_base() noexcept;
  /// Poses the robot at rest at the drives' current positions (the chain re-assembled from
  /// the plant's joints), every foot spring compressed by `compression` [m] (within its
  /// travel), and holds the base level at `height`: a robot put down standing.  Release it
  /// to let it stand on its feet.  Not real-time.
  void place(double height, double compression) noexcept;
  bool base_held() const noexcept;
  /// While the base is held: skip the dynamics and pose the chain at the drives' positions,
  /// springs extended, drives unloaded (legs in the air: homing on the stand costs only the
  /// drives then).  Only the first step is always dynamic (it measures the PD gains).
  void set_kinematic_stand(bool on) noexcept;

  BodyState body() const noexcept;
  /// Centre of mass of the whole robot in {W} [m].
  Eigen::Vector3d com_W() const noexcept;
  double total_mass() const noexcept;
  /// The largest product of inertia dropped (Bullet takes diagonal link inertias), relative
  /// to the smallest diagonal entry of the same body: hip link, thigh and shank are set up
  /// in their principal axes (nothing dropped), so this is the body's and the feet's.
  double dropped_inertia_ratio() const noexcept;
  // Legs are addressed by slot (`RobotModel::legs[leg.index()]`).
  /// Lowest point of foot `leg`'s sphere in {W} (the contact point on flat ground) [m].
  Eigen::Vector3d foot_W(LegSlot leg) const noexcept;
  /// The kinematic foot point (q = 0 of the spring, the FK foot) in {W} [m].
  Eigen::Vector3d kinematic_foot_W(LegSlot leg) const noexcept;
  /// Spring compression travel − q [m] and the spring's force [N].
  double spring_compression(LegSlot leg) const noexcept;
  double spring_force(LegSlot leg) const noexcept;
  bool foot_contact(LegSlot leg) const noexcept;
  /// The generalized loads last sent to the plant {L1 [N], L2 [N], hip [N m]}.
  std::array<double, 3> joint_load(LegSlot leg) const noexcept;
  /// The modelling coordinates of the simulated chain (Bullet's joints) and the drives'
  /// targets for them (FK of the plant's joints).
  ModellingCoords simulated_modelling(LegSlot leg) const noexcept;
  ModellingCoords target_modelling(LegSlot leg) const noexcept;
  /// The ground's force on foot `leg` in the last step (normal + friction) [N], {W}.
  Eigen::Vector3d foot_ground_force(LegSlot leg) const noexcept;
  /// Unit vector along which the foot extends (the strut, +q of the spring joint), {W}.
  Eigen::Vector3d foot_axis_W(LegSlot leg) const noexcept;
  /// Sum of the normal forces of all ground contacts in the last step [N].
  double ground_normal_force() const noexcept;
  /// Whether the base's collider touches the ground.
  bool base_on_ground() const noexcept;
  /// An external force on leg `leg`'s shank, at its centre of mass [N] (thesis axes, world
  /// frame), applied at every step until changed (zero to remove): a hand lifting the leg
  /// above its foot spring, for tests.  (A push on the foot itself would only compress the
  /// spring.)
  void set_leg_push(LegSlot leg, const Eigen::Vector3d& force_W) noexcept;

  const BulletWorldConfig& config() const noexcept;
  /// The explicit PD gains in use {hip, θ1, θ2 − θ1} [N m/rad], [N m s/rad] (zero before
  /// the first step and with DriveModel::kConstraint).
  std::array<double, 3> pd_stiffness(LegSlot leg) const noexcept;
  std::array<double, 3> pd_damping(LegSlot leg) const noexcept;

 private:
  struct Impl;
  explicit BulletWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexplorer::bullet
