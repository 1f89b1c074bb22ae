#pragma once
// The plant's HAL backend with a hook on every sensor sample (test-only): a fake switch, an
// emulated ground or a count glitch on top of the plant's own sensors.
#include <functional>
#include <utility>

#include "hexplorer/hal/leg_hardware.hpp"
#include "hexplorer/plant/plant.hpp"

namespace hexplorer::test {

/// The plant's HAL backend with a hook on every sensor sample (test-only: a fake switch or
/// a count glitch on top of the plant's own sensors).
class SensorHook final : public hal::LegHardware {
 public:
  using Hook = std::function<void(LegSlot slot, hal::LegSensors&)>;
  SensorHook(plant::Plant& p, LegSlot slot, Hook hook) : inner_(p, slot), slot_(slot), hook_(std::move(hook)) {}
  const char* name() const noexcept override { return inner_.name(); }
  hal::CallbackReturn on_configure(hal::Reason& why) noexcept override { return inner_.on_configure(why); }
  hal::CallbackReturn on_activate(hal::Reason& why) noexcept override { return inner_.on_activate(why); }
  hal::CallbackReturn on_deactivate(hal::Reason& why) noexcept override { return inner_.on_deactivate(why); }
  hal::CallbackReturn on_error(hal::LifecycleState previous, const hal::Reason& cause,
                               hal::Reason& why) noexcept override {
    return inner_.on_error(previous, cause, why);
  }
  hal::ReturnType read(hal::Time time, hal::Duration period, hal::LegSensors& sensors,
                       hal::Reason& why) noexcept override {
    const hal::ReturnType r = inner_.read(time, period, sensors, why);
    if (r == hal::ReturnType::kOk) hook_(slot_, sensors);
    return r;
  }
  hal::ReturnType write(hal::Time time, hal::Duration period, const hal::LegCommands& commands,
                        hal::Reason& why) noexcept override {
    return inner_.write(time, period, commands, why);
  }

 private:
  plant::PlantLegHardware inner_;
  LegSlot slot_;
  Hook hook_;
};

}  // namespace hexplorer::test
