#include "hexplorer/bullet/bullet_hardware.hpp"

#include <cstdio>

namespace hexplorer::bullet {

BulletLegHardware::BulletLegHardware(BulletWorld& world, plant::Plant& plant, LegSlot leg) noexcept
    : ForwardingLegHardware(inner_), world_(&world), inner_(plant, leg) {
  std::snprintf(name_.data(), name_.size(), "bullet leg slot %d", leg.value());
}

hal::ReturnType BulletLegHardware::read(hal::Time time, hal::Duration period, hal::LegSensors& sensors,
                                        hal::Reason& why) noexcept {
  world_->advance(time);
  return ForwardingLegHardware::read(time, period, sensors, why);
}

hal::ReturnType BulletLegHardware::write(hal::Time time, hal::Duration period, const hal::LegCommands& commands,
                                         hal::Reason& why) noexcept {
  world_->advance(time);
  return ForwardingLegHardware::write(time, period, commands, why);
}

}  // namespace hexplorer::bullet
