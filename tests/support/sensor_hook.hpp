#pragma once
// The plant's HAL backend with a hook on every sensor sample (test-only): a fake switch, an
// emulated ground or a count glitch on top of the plant's own sensors.
#include <functional>
#include <utility>

#include "hexplorer/hal/forwarding_leg_hardware.hpp"
#include "hexplorer/plant/plant.hpp"

namespace hexplorer::test {

/// The plant's HAL backend with a hook on every sensor sample (test-only: a fake switch or
/// a count glitch on top of the plant's own sensors).
class SensorHook final : public hal::ForwardingLegHardware {
 public:
  using Hook = std::function<void(LegSlot slot, hal::LegSensors&)>;
  SensorHook(plant::Plant& p, LegSlot slot, Hook hook)
      : ForwardingLegHardware(inner_), inner_(p, slot), slot_(slot), hook_(std::move(hook)) {}
  hal::ReturnType read(hal::Time time, hal::Duration period, hal::LegSensors& sensors,
                       hal::Reason& why) noexcept override {
    const hal::ReturnType r = ForwardingLegHardware::read(time, period, sensors, why);
    if (r == hal::ReturnType::kOk) hook_(slot_, sensors);
    return r;
  }

 private:
  plant::PlantLegHardware inner_;
  LegSlot slot_;
  Hook hook_;
};

}  // namespace hexplorer::test
