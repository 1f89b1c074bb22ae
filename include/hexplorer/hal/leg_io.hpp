#pragma once
/// \file leg_io.hpp
/// What one leg board sees and drives (thesis §2.2.4, SPEC §6): the sensor sample a HAL
/// backend delivers on `read` and the command a controller hands it on `write`.
///
/// Plain fixed-size structs, no pointers, no allocation: copy them freely on the real-time
/// path.  Raw hardware units on purpose (encoder counts, PWM duty, switch levels): the
/// conversion to SI joint coordinates needs the homing offsets, which belong to the
/// controller's state, not to the HAL.
///
/// Sign conventions (every backend honours them):
///  - a positive PWM duty extends a lead screw (L grows) or turns the hip toward +θ3;
///  - encoder counts grow with L1, L2 and θ3;
///  - counts are relative: 0 at power-on, wherever the joint then was — homing (§2.2.4)
///    finds the offset.  Resolutions: `ActuatorModel::counts_per_unit` (the shipped model:
///    0.0011 mm/count on the screws, at the motor; 0.0031 rad/count on the hip, at the axle
///    after the gearbox, so the hip count includes the backlash).
#include <array>
#include <cstddef>
#include <cstdint>

#include "hexplorer/hal/clock.hpp"

namespace hexplorer::hal {

/// The three drives of a leg, in the order of every per-joint array of the HAL.
enum class Joint : int {
  kL1 = 0,   ///< inner lead screw L1 [m]
  kL2 = 1,   ///< outer lead screw L2 [m]
  kHip = 2,  ///< hip θ3 [rad]
};
inline constexpr int kNumJoints = 3;

/// Array index of a joint.
constexpr std::size_t idx(Joint j) noexcept { return static_cast<std::size_t>(j); }

/// Name of a joint ("L1", "L2", "hip").
constexpr const char* joint_name(Joint j) noexcept {
  switch (j) {
    case Joint::kL1: return "L1";
    case Joint::kL2: return "L2";
    case Joint::kHip: return "hip";
  }
  return "?";
}

/// One sample of a leg's sensors.  Switch fields are `true` when the switch is active.
struct LegSensors {
  Time stamp{};  ///< when the sample was taken, on the HAL time line
  /// Quadrature encoder counts {L1, L2, hip}, relative to power-on (see the file comment).
  std::array<std::int32_t, kNumJoints> counts{};
  /// Lead-screw under-travel switches {L1, L2}: active at or below L_min (homing, §2.2.4).
  std::array<bool, 2> screw_under_travel{};
  /// Infrared hip soft limits: active at or below θ3_min (under-travel) and at or above
  /// θ3_max (over-travel).  They only report; they stop nothing.
  bool hip_under_travel = false;
  bool hip_over_travel = false;
  /// The E-stop input line: `true` when any of the leg's mechanical E-stop switches is
  /// open — pressed, or its wire broken (normally-closed switches with a pull-up, §2.2.4:
  /// fail-safe, a broken wire reads as pressed).
  bool estop_line = true;
  /// The E-stop latch: `true` while the latch holds the brake of all three H-bridges.  It
  /// sets whenever `estop_line` is active and clears only on `LegCommands::estop_reset`
  /// while the line is inactive (Fig. 2.10).  Defaults to the safe reading.
  bool estop_latched = true;
  /// The foot's ground-contact switch.
  bool foot_contact = false;
};

/// One command to a leg's three H-bridges.
struct LegCommands {
  /// PWM duty {L1, L2, hip} in [−1, 1], sign = direction (see the file comment).  Backends
  /// clamp values outside the range; a non-finite duty is an error of the caller.
  std::array<double, kNumJoints> pwm{};
  /// Brake input of all three H-bridges (LMD18201 BRAKE): the motors are held.  The E-stop
  /// latch brakes regardless of this flag.
  bool brake = true;
  /// Request to reset the E-stop latch (the DSP's reset line).  Honoured only while the
  /// E-stop line is inactive; otherwise ignored, and the latch stays set.
  bool estop_reset = false;
};

}  // namespace hexplorer::hal
