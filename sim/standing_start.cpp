#include "hexplorer/sim/standing_start.hpp"

namespace hexplorer::sim {

bool place_plant_standing(plant::Plant& plant, const std::array<control::LegNodeModel, 6>& models,
                          std::string* why) {
  for (LegSlot s : kLegSlots) {
    const JointCoords& q = models[s.index()].q_start;
    plant.operator_move(s, hal::Joint::kL1, q.L1);
    plant.operator_move(s, hal::Joint::kL2, q.L2);
    plant.operator_move(s, hal::Joint::kHip, q.theta3);
    hal::LegCommands c;
    c.brake = true;
    c.estop_reset = true;
    plant.set_commands(s, c);
    c.estop_reset = false;
    plant.set_commands(s, c);
    if (plant.estop_latched(s)) {
      if (why) *why = "leg " + std::to_string(s.number().value()) + ": its E-stop line is active at the start pose";
      return false;
    }
  }
  return true;
}

}  // namespace hexplorer::sim
