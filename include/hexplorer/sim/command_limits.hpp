#pragma once
/// \file command_limits.hpp
/// The physical range of a supervisory command I(t) = {v_x, v_z, ω_y, heave} (eq. 3.1) and
/// of a run's simulated time: what the apps' options and a commands file may ask for (not
/// real-time).
///
/// Two limits, two rules.  The gait's limit — β ≥ β_min of eq. 3.12, i.e. a support-foot
/// speed √(v_x² + v_z²) + |ω_y| r_max ≤ U_max (1/β_min − 1) — is enforced in real time by
/// the brain, which scales a faster command down to it (gait::brain_step, `input_scale`);
/// the apps say when it did.  The physical range below is wider and static: a command
/// outside it is no speed this robot's drives could give a foot, so it is refused before
/// anything runs.  Every bound follows from one figure: no foot moves faster than
/// kMaxFootSpeed relative to the body at full drive (the drives' no-load speeds of the
/// robot description through the leg Jacobian of eq. 4.20; the measurement: docs/tuning.md).
#include <string>

#include "hexplorer/gait/support_velocity.hpp"

namespace hexplorer::sim {

/// The fastest a foot moves relative to the body at full drive [m/s].
inline constexpr double kMaxFootSpeed = 0.5;
/// |v_x|, |v_z| [m/s]: a support foot moves at the body's speed (eq. 3.26).
inline constexpr double kMaxCommandSpeed = kMaxFootSpeed;
/// |ω_y| [rad/s]: the outermost support foot moves at |ω_y| r_max, r_max ≈ 0.31 m.
inline constexpr double kMaxCommandYawRate = 1.5;
/// |heave| [m]: the leg's whole vertical travel (64.9 mm, docs/geometry.md); a larger
/// offset puts the support height outside every foot's workspace.
inline constexpr double kMaxCommandHeave = 0.065;
/// U_max [m/s]: the three-stage transfer peaks at ≈ 2.5 U_max (plant_simulation.hpp).
inline constexpr double kMaxTransferSpeed = kMaxFootSpeed / 2.5;
/// The longest simulated run, and the latest time a commands file may name [s] (a day).
inline constexpr double kMaxRunTime = 86400.0;

/// "" when every field of `I` is finite and inside its range; otherwise which field is not
/// and its range (e.g. "vx = 2 m/s is outside [-0.5, 0.5] m/s").
std::string command_out_of_range(const gait::BodyInputs& I);

}  // namespace hexplorer::sim
