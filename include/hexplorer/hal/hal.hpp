#pragma once
/// \file hal.hpp
/// The hardware abstraction layer a controller sees (SPEC §1, §6): header-only, standing
/// alone (it includes nothing else of the project), real-time safe.  Backends — the plant
/// model (hexplorer::plant, include/hexplorer/plant/plant.hpp), Bullet, SocketCAN — implement
/// `LegHardware`; controllers use only `LegHardwareComponent`, `LegSensors`, `LegCommands`
/// and the clock, never a backend.
#include "hexplorer/hal/clock.hpp"
#include "hexplorer/hal/leg_hardware.hpp"
#include "hexplorer/hal/leg_hardware_component.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/hal/return_values.hpp"
