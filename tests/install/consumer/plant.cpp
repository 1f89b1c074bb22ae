// hexplorer::plant: creates the plant of six shipped legs (it needs only their geometry and
// drives) and reads one leg's sensors.
#include <cstdio>
#include <string>

#include "hexplorer/plant/plant.hpp"
#include "leg_geometry.hpp"

int main() {
  hexplorer::RobotModel robot;
  for (int i = 0; i < hexplorer::kNumLegs; ++i) {
    hexplorer::LegModel& leg = robot.legs[static_cast<std::size_t>(i)];
    leg.index = i + 1;
    leg.geometry = consumer::shipped_leg_geometry();
    leg.screw1 = {1.0 / 1.1e-6, 2048, 0.08, 400.0, 0.0, false};
    leg.screw2 = leg.screw1;
    leg.hip = {1.0 / 0.0031, 2048, 0.8, 15.0, 0.01, false};
  }
  std::string why;
  const auto plant = hexplorer::plant::Plant::create(robot, {}, &why);
  if (!plant) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  plant->set_on_stand();
  const hexplorer::LegSlot leg1 = hexplorer::LegNumber(1).slot();
  const hexplorer::hal::LegSensors s = plant->sense(leg1);
  std::printf("plant ok: leg 1 hip count %d, L1 max speed %.3f m/s\n", static_cast<int>(s.counts[2]),
              plant->params(leg1, hexplorer::hal::Joint::kL1).max_speed);
  return 0;
}
