#pragma once
/// \file robot_model.hpp
/// The immutable robot model: everything the kinematics, gait, controllers, simulation
/// and renderer need to know about Hexplorer, filled once from `models/hexplorer.urdf`
/// by `description::load_robot_model` (hexplorer::description, src/description/) and never changed after.
/// Mutable per-leg state (warm starts, filter memory, phases) lives elsewhere, in the
/// spirit of MuJoCo's mjModel/mjData.
///
/// Frames (SPEC §3): body frame {B} with x toward leg 1's nominal direction, y up,
/// z = x × y; leg frame {L_i} at the hip axis, a distance ρ from the body axis, rotated by
/// δ_i about y:  p_B = R_y(δ_i) p_L + ρ (cos δ_i, 0, −sin δ_i).
/// The URDF is z-up (X = x, Y = −z, Z = y); the loader converts in one place.
#include <array>
#include <string>

#include <Eigen/Core>

#include "hexplorer/kinematics/leg_geometry.hpp"
#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer {

/// Mass properties of one rigid body, in its own frame (thesis axes), SI units.
struct Inertial {
  double mass = 0.0;                                    ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< centre of mass [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    ///< about the COM [kg m²]
};

/// One DC motor, gearbox and drive (lead screw or hip axle).
struct ActuatorModel {
  double counts_per_unit = 0.0;     ///< encoder counts per metre (screws) or per radian (hip)
  int counts_per_motor_rev = 2048;  ///< quadrature counts per encoder revolution
  double max_speed = 0.0;           ///< no-load joint speed at full PWM [m/s or rad/s]
  double max_force = 0.0;           ///< stall force [N] or torque [N m] at the joint
  double backlash = 0.0;            ///< dead band at the joint [m or rad]
  bool back_drivable = false;       ///< whether a load can move the joint unpowered
};

/// The spring-loaded foot (thesis Fig. 2.5): the foot compresses `travel` under load.
struct FootSpring {
  double travel = 0.0;      ///< free travel [m] (≈ 1 cm)
  double stiffness = 0.0;   ///< [N/m]
  double preload = 0.0;     ///< [N]
  double radius = 0.0;      ///< contact sphere radius [m]
  double damping = 0.0;     ///< viscous damping of the spring [N s/m]
};

/// One leg: where it is on the body, its mechanism, actuators and mass properties.
struct LegModel {
  int index = 0;                ///< 1..6, the thesis's numbering
  double delta = 0.0;           ///< δ_i: angle of the leg about the body y axis [rad]
  LegGeometry geometry;         ///< R1..R7 and joint limits
  /// Joint coordinates at the home pose (both screws at their under-travel switches, the
  /// hip at the end of homing): the cold start of forward kinematics.
  double home_L1 = 0.0, home_L2 = 0.0, home_theta3 = 0.0;
  ActuatorModel screw1, screw2, hip;  ///< L1, L2 and θ3 drives
  Inertial thigh;               ///< the fixed-length R1 link
  Inertial shank;               ///< coupler + foot strut (R5, R2), with the screws' coupler ends
  Inertial hip_link;            ///< hip axle and bracket, with the screws' fixed ends
  FootSpring foot;
  Inertial foot_link;           ///< the sprung foot below the spring (sphere and plunger)
};

/// The whole robot.
struct RobotModel {
  std::string name;             ///< robot name from the URDF
  std::string source;           ///< the file it was loaded from
  double rho = 0.0;             ///< ρ: body radius of the hip axes [m]
  double ring_radius = 0.0;     ///< outer radius of the body rings [m] (rendering, collision)
  double ring_separation = 0.0; ///< vertical distance between the two rings [m]
  Inertial body;                ///< both rings and the electronics, body frame
  std::array<LegModel, kNumLegs> legs{};

  /// Transfer-foot speed limit U_max (thesis §3.1.3, 5 cm/s) [m/s].
  double u_max = 0.05;

  /// Total mass [kg]: the links' (the lead screws are in the hip links and shanks).
  double total_mass() const {
    double m = body.mass;
    for (const auto& leg : legs)
      m += leg.thigh.mass + leg.shank.mass + leg.hip_link.mass + leg.foot_link.mass;
    return m;
  }
};

}  // namespace hexplorer
