#pragma once
/// \file forwarding_leg_hardware.hpp
/// `ForwardingLegHardware`: a HAL backend that forwards every `LegHardware` call to another
/// backend, for a backend that adds to one it wraps (the physics stepped before the plant's
/// sensors are sampled, a test's hook on the samples): it overrides only what it adds.  The
/// inner backend must outlive it; a subclass that owns the inner backend passes a member,
/// which the base only binds and calls after the subclass is constructed.
///
/// Real time: as the inner backend's (the forwarding allocates nothing and never throws).
#include "hexplorer/hal/leg_hardware.hpp"

namespace hexplorer::hal {

class ForwardingLegHardware : public LegHardware {
 public:
  const char* name() const noexcept override { return inner_.name(); }
  CallbackReturn on_configure(Reason& why) noexcept override { return inner_.on_configure(why); }
  CallbackReturn on_cleanup(Reason& why) noexcept override { return inner_.on_cleanup(why); }
  CallbackReturn on_activate(Reason& why) noexcept override { return inner_.on_activate(why); }
  CallbackReturn on_deactivate(Reason& why) noexcept override { return inner_.on_deactivate(why); }
  CallbackReturn on_shutdown(Reason& why) noexcept override { return inner_.on_shutdown(why); }
  CallbackReturn on_error(LifecycleState previous, const Reason& cause, Reason& why) noexcept override {
    return inner_.on_error(previous, cause, why);
  }
  ReturnType read(Time time, Duration period, LegSensors& sensors, Reason& why) noexcept override {
    return inner_.read(time, period, sensors, why);
  }
  ReturnType write(Time time, Duration period, const LegCommands& commands, Reason& why) noexcept override {
    return inner_.write(time, period, commands, why);
  }

 protected:
  explicit ForwardingLegHardware(LegHardware& inner) noexcept : inner_(inner) {}

 private:
  LegHardware& inner_;
};

}  // namespace hexplorer::hal
