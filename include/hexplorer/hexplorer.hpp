#pragma once
/// \file hexplorer.hpp
/// Umbrella header of the header-only core (hexplorer::hexplorer): kinematics, gait,
/// control laws and HAL interfaces.  Compiled parts (loaders, simulation, calibration)
/// have their own headers under hexplorer/io/ and their own targets.
#include "hexplorer/kinematics/kinematics.hpp"
