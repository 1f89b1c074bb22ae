#pragma once
/// \file standing_start.hpp
/// What a standing start (`--start standing`, sim::Start::kStanding) does to the plant: every
/// drive placed at its leg's start pose at rest, as a bring-up leaves it, and the E-stop
/// latches a random power-on pose may have set cleared (compiled: target hexplorer::sim,
/// sim/standing_start.cpp; not real-time).  The controllers' side is
/// control::RobotRuntime::assume_standing; the Bullet backend also stands the body on the
/// ground (bullet_simulation.hpp).
#include <array>
#include <string>

#include "hexplorer/control/leg_node_model.hpp"
#include "hexplorer/plant/plant.hpp"

namespace hexplorer::sim {

/// Moves every joint of `plant` to its leg's `q_start` (Plant::operator_move: motor and
/// joint together, the hip's backlash gap kept, the encoders counting the move) and resets
/// the latches; false with `why` if a latch stays set (a switch open at the start pose).
bool place_plant_standing(plant::Plant& plant, const std::array<control::LegNodeModel, 6>& models,
                          std::string* why);

}  // namespace hexplorer::sim
