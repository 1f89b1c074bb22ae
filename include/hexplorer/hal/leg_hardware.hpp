#pragma once
/// \file leg_hardware.hpp
/// The interface a HAL backend implements for one leg, shaped like ros2_control's
/// `hardware_interface::SystemInterface`: lifecycle callbacks plus `read`/`write`.
/// Backends subclass `LegHardware`; nobody calls its methods but the `final` framework
/// class `LegHardwareComponent` (leg_hardware_component.hpp), which owns the lifecycle state
/// machine, the timing statistics and the error routing.
///
/// Why one interface per leg rather than one over the robot: Hexplorer is six leg boards and
/// a brain on a CAN bus (§2.2, SPEC §2).  A leg node owns exactly one leg's hardware — the
/// same leg-node code runs in-process (plant, Bullet) or on its own board behind CAN — and
/// each leg has its own lifecycle, so a fault on one leg (the thesis's dead hip encoder,
/// §5.4) takes down that leg's component only and never deactivates or blocks the other
/// five (SPEC §6).  A backend that models the whole robot (the plant, Bullet) hands out six
/// `LegHardware` objects over one shared model.
///
/// Contract for implementers:
///  - every method is noexcept: report failure by return value, never by exception;
///  - `read`, `write`, `on_deactivate` and `on_error` run on the real-time thread: no
///    allocation, no locks, no blocking I/O; write the reason with `Reason::set`;
///  - `on_configure`, `on_cleanup`, `on_activate` and `on_shutdown` run outside the loop
///    and may allocate or open devices (still without throwing);
///  - a backend refuses a transition by returning `CallbackReturn::kFailure` with the reason
///    in `why` (e.g. "E-stop line active"); the component then stays where it was.
#include "hexplorer/hal/clock.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/hal/return_values.hpp"

namespace hexplorer::hal {

/// The lifecycle states (ros2_control's primary states; `kError` is the transient state in
/// which `on_error` runs).
enum class LifecycleState {
  kUnconfigured,  ///< constructed, or recovered from an error: nothing open
  kInactive,      ///< configured: devices open, motors braked, no read/write
  kActive,        ///< read/write allowed
  kFinalized,     ///< shut down, or an error could not be recovered: terminal
  kError,         ///< `on_error` is running
};

constexpr const char* to_string(LifecycleState s) noexcept {
  switch (s) {
    case LifecycleState::kUnconfigured: return "UNCONFIGURED";
    case LifecycleState::kInactive: return "INACTIVE";
    case LifecycleState::kActive: return "ACTIVE";
    case LifecycleState::kFinalized: return "FINALIZED";
    case LifecycleState::kError: return "ERROR";
  }
  return "?";
}

/// One leg's hardware, as a backend implements it.
class LegHardware {
 public:
  virtual ~LegHardware() = default;
  LegHardware(const LegHardware&) = delete;
  LegHardware& operator=(const LegHardware&) = delete;

  /// A short name for messages, e.g. "plant leg 3".  Must stay valid for the object's life.
  virtual const char* name() const noexcept = 0;

  /// UNCONFIGURED → INACTIVE: open and check the device.  Not real-time.
  virtual CallbackReturn on_configure(Reason& /*why*/) noexcept { return CallbackReturn::kOk; }
  /// INACTIVE → UNCONFIGURED: release what `on_configure` acquired.  Not real-time.
  virtual CallbackReturn on_cleanup(Reason& /*why*/) noexcept { return CallbackReturn::kOk; }
  /// INACTIVE → ACTIVE: the hardware may now move.  Not real-time.
  virtual CallbackReturn on_activate(Reason& /*why*/) noexcept { return CallbackReturn::kOk; }
  /// ACTIVE → INACTIVE: stop and brake the motors.  Real-time safe (it also runs when
  /// `read`/`write` return `kDeactivate`).
  virtual CallbackReturn on_deactivate(Reason& /*why*/) noexcept { return CallbackReturn::kOk; }
  /// → FINALIZED.  Not real-time.
  virtual CallbackReturn on_shutdown(Reason& /*why*/) noexcept { return CallbackReturn::kOk; }
  /// After an error in state `previous` (`cause` says what): make the hardware safe (brake).
  /// `kOk` → UNCONFIGURED (it may be configured again); anything else → FINALIZED.
  /// Real-time safe.
  virtual CallbackReturn on_error(LifecycleState /*previous*/, const Reason& /*cause*/,
                                  Reason& /*why*/) noexcept {
    return CallbackReturn::kOk;
  }

  /// Samples the sensors at `time` (`period` since the previous cycle) into `sensors`.
  /// Real-time safe.
  virtual ReturnType read(Time time, Duration period, LegSensors& sensors, Reason& why) noexcept = 0;
  /// Applies `commands` from `time` on.  Real-time safe.
  virtual ReturnType write(Time time, Duration period, const LegCommands& commands,
                           Reason& why) noexcept = 0;

 protected:
  LegHardware() = default;
};

}  // namespace hexplorer::hal
