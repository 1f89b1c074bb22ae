// The minimal installation's robot binary: the installed robot description, the plant
// backend and leg 1's node on its HAL component, with an in-process transport, for one
// second (100 ticks of 10 ms) after the brain's home command.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "hexplorer/control/leg_node.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/hal/hal.hpp"
#include "hexplorer/plant/plant.hpp"

namespace hx = hexplorer;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <robot.urdf>\n", argv[0]);
    return 2;
  }
  const hx::description::LoadResult loaded = hx::description::load_robot_model(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error.message().c_str());
    return 1;
  }
  const hx::RobotModel& robot = *loaded.model;
  std::string why;
  hx::gait::GaitModels gait;
  std::unique_ptr<hx::plant::Plant> plant;
  hx::control::LegNodeModel model;
  if (!hx::gait::make_gait_models(robot, hx::gait::GaitConfig{}, gait, &why) ||
      !(plant = hx::plant::Plant::create(robot, {}, &why)) ||
      !hx::control::make_leg_node_model(robot.legs[0], gait.legs[0],
                                        hx::plant::ideal_feedforward(*plant, hx::LegSlot(0)),
                                        hx::control::LegNodeConfig{}, model, &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  plant->set_on_stand();
  hx::hal::LegHardwareComponent hw(std::make_unique<hx::plant::PlantLegHardware>(*plant, hx::LegSlot(0)));
  if (hw.configure() != hx::hal::LifecycleState::kInactive || hw.activate() != hx::hal::LifecycleState::kActive) {
    std::fprintf(stderr, "%.*s\n", static_cast<int>(hw.last_error().size()), hw.last_error().data());
    return 1;
  }
  auto tx = std::make_unique<hx::control::InProcessTransport>();  // ≈ 70 KB: off the stack
  hx::control::LegNode leg(model, hw, *tx);
  hx::control::HomeCommandMsg home{};
  home.leg = 1;
  hx::control::send_message(*tx, hx::control::kBrainEndpoint, hx::control::leg_endpoint(1), home);

  constexpr hx::hal::Duration kPeriod = std::chrono::milliseconds(10);
  hx::hal::Time t{};
  for (int k = 0; k < 100; ++k) {
    t += kPeriod;
    leg.tick(t, kPeriod);
  }
  const hx::hal::LegSensors& s = leg.sensors();
  std::printf("leg 1: %llu ticks in %.2f s, mode %s, counts %d %d %d\n",
              static_cast<unsigned long long>(leg.state().ticks), hx::hal::to_seconds(t),
              hx::control::to_string(leg.state().mode), static_cast<int>(s.counts[0]),
              static_cast<int>(s.counts[1]), static_cast<int>(s.counts[2]));
  return leg.state().mode == hx::control::LegMode::kFaulted ? 1 : 0;
}
