#pragma once
/// \file hexplorer.hpp
/// Umbrella header of the real-time core (target hexplorer::hexplorer = the parts
/// kinematics, gait, hal, control): kinematics, workspace, gait, control laws and HAL
/// interfaces.  The other parts (description, plant, can, plot, sim, bullet, render, calib)
/// have their own folders and targets (docs/architecture.md).
#include "hexplorer/kinematics/kinematics.hpp"
#include "hexplorer/kinematics/workspace.hpp"

#include "hexplorer/gait/brain.hpp"
#include "hexplorer/gait/butterworth.hpp"
#include "hexplorer/gait/crab_angle.hpp"
#include "hexplorer/gait/duty_factor.hpp"
#include "hexplorer/gait/foothold.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/gait/leg_numbering.hpp"
#include "hexplorer/gait/modulo.hpp"
#include "hexplorer/gait/phase.hpp"
#include "hexplorer/gait/relative_phase.hpp"
#include "hexplorer/gait/stability_margin.hpp"
#include "hexplorer/gait/support_velocity.hpp"
#include "hexplorer/gait/temporal_margin.hpp"
#include "hexplorer/gait/transfer_trajectory.hpp"

#include "hexplorer/control/body_height.hpp"
#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/velocity_estimator.hpp"
#include "hexplorer/control/velocity_pi.hpp"

#include "hexplorer/hal/hal.hpp"
