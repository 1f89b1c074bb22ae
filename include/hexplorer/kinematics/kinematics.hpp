#pragma once
/// \file kinematics.hpp
/// The leg kinematics: geometry, coordinate maps, forward and inverse kinematics,
/// Jacobian and joint velocities.
#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"
#include "hexplorer/kinematics/inverse_kinematics.hpp"
#include "hexplorer/kinematics/jacobian.hpp"
#include "hexplorer/kinematics/leg_geometry.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/kinematics/scalar.hpp"
