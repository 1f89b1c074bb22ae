#pragma once
/// \file bullet_hardware.hpp
/// The HAL backend of one leg of the Bullet simulation: the plant's leg backend
/// (`plant::PlantLegHardware`: lifecycle, braking on deactivate/error, the non-finite-duty
/// check, the sensors of the plant's encoder and switch models) over the physics.  Each
/// read and write first steps the whole world — plant drives and Bullet together, 1 ms at
/// a time — up to its time; the plant is then already there, so the inner backend only
/// samples or applies.  The lifecycle calls go to the inner backend unchanged
/// (hal::ForwardingLegHardware).  Six of them share one BulletWorld; legs ticked one after
/// another at the same time step the world once.  The world and plant must outlive it.
///
/// Real time: read and write allocate nothing and never throw.
#include <array>

#include "hexplorer/bullet/bullet_world.hpp"
#include "hexplorer/hal/forwarding_leg_hardware.hpp"
#include "hexplorer/plant/plant.hpp"

namespace hexplorer::bullet {

class BulletLegHardware final : public hal::ForwardingLegHardware {
 public:
  BulletLegHardware(BulletWorld& world, plant::Plant& plant, LegSlot leg) noexcept;

  const char* name() const noexcept override { return name_.data(); }
  hal::ReturnType read(hal::Time time, hal::Duration period, hal::LegSensors& sensors,
                       hal::Reason& why) noexcept override;
  hal::ReturnType write(hal::Time time, hal::Duration period, const hal::LegCommands& commands,
                        hal::Reason& why) noexcept override;

 private:
  BulletWorld* world_;
  plant::PlantLegHardware inner_;
  std::array<char, 32> name_{};
};

}  // namespace hexplorer::bullet
