#pragma once
/// \file world.hpp
/// The simulated world a run may vary, and how it starts: the settings behind hexplorer-sim's
/// `--friction`, `--mass-scale`, `--payload`, `--drive-spread`, `--sensor-noise`, `--gravity`
/// and `--start`, their ranges, which backend honours which, and the report's `world` object
/// (compiled: target hexplorer::sim, sim/world.cpp; not real-time).
///
/// An absent setting is the backend's own default, so a run without any is today's world
/// bit for bit.  A backend refuses a setting it cannot honour (the plant has no ground and no
/// body; the kinematic backend has neither drives nor sensors) with the option's name.
#include <cstdint>
#include <optional>
#include <string>

#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/plant/plant.hpp"

namespace hexplorer::sim {

/// A closed range [lo, hi] of a world setting, in `unit` ("" for a pure number).
struct WorldRange {
  double lo, hi;
  const char* unit;
};

/// The ranges (docs/simulation.md, "Varied worlds", says why each).
namespace world_ranges {
/// Foot–ground Coulomb friction: wet wood or smooth concrete (0.3) to rubber on rough
/// concrete (1.2); the default foot, 0.8, sits inside.
inline constexpr WorldRange kFriction{0.3, 1.2, ""};
/// Every link's mass and inertia × this: the model's masses are estimates (±20 %).
inline constexpr WorldRange kMassScale{0.8, 1.25, ""};
/// A point mass on the body: up to 56 % of the robot's 8.9 kg (a tripod's feet then carry
/// ≈ 46 N each, past the foot springs' 30 N travel onto their end stops; it still walks, with
/// the heaviest masses and gravity too: docs/simulation.md) ...
inline constexpr WorldRange kPayloadKg{0.0, 5.0, "kg"};
/// ... at (x, z) in {B} at most this far from the body axis (and inside the model's rings:
/// the shipped model's ring radius is 0.2 m), which moves the centre of mass by up to
/// 3.6 cm (5 kg) against the support polygon's ≈ 0.3 m inner radius.
inline constexpr WorldRange kPayloadOffset{0.0, 0.1, "m"};
/// Drive parameter spread: the half-width of every range the plant draws a drive parameter
/// from (PlantConfig) × this about its middle; 0: eighteen identical drives, 1: the default.
inline constexpr WorldRange kDriveSpread{0.0, 1.5, ""};
/// Encoder noise: a position jitter of ± this many counts, uniform, before the quantization
/// at every read (PlantConfig::encoder_jitter): a count reads one off within that of a cell
/// boundary, never more.
inline constexpr WorldRange kJitter{0.0, 1.0, "counts"};
/// Contact-switch bounce: after each change of the foot's contact the switch reads at random
/// for this long.
inline constexpr WorldRange kBounceMs{0.0, 30.0, "ms"};
/// Gravity: Earth's 9.78–9.83 m/s² widened to ±8 % of 9.81, a weight change with the inertia
/// kept (what `--mass-scale` cannot give), as far as the foot springs and drives still carry
/// a tripod with the heaviest payload.
inline constexpr WorldRange kGravity{9.0, 10.6, "m/s^2"};
}  // namespace world_ranges

/// A mass carried on the body: `kg` at (x, z) in {B} [m], at the height of the body's centre
/// of mass.
struct Payload {
  double kg = 0.0, x = 0.0, z = 0.0;
  bool operator==(const Payload&) const = default;
};

/// Sensor noise: encoder position jitter of ± `jitter` counts before quantization at every
/// read, and foot contact switches that bounce for `bounce_ms` after each change.
struct SensorNoise {
  double jitter = 0.0;
  double bounce_ms = 0.0;
  bool operator==(const SensorNoise&) const = default;
};

/// The world's settings; absent: the backend's default.
struct WorldOptions {
  std::optional<double> friction;      ///< foot–ground friction coefficient (Bullet default 0.8)
  std::optional<double> mass_scale;    ///< every link's mass and inertia × this
  std::optional<Payload> payload;
  std::optional<double> drive_spread;  ///< × the drive parameter ranges' half-widths
  std::optional<SensorNoise> sensor_noise;
  std::optional<double> gravity;       ///< [m/s²] (Bullet default 9.81)
  bool empty() const {
    return !friction && !mass_scale && !payload && !drive_spread && !sensor_noise && !gravity;
  }
  bool operator==(const WorldOptions&) const = default;
};

/// How a run starts.
enum class Start {
  kBringUp,   ///< power-on: homing one leg at a time, standing (Bullet: on the stand, lowered)
  kStanding,  ///< the state after a bring-up, set directly (control::RobotRuntime::assume_standing)
};
/// "bringup" or "standing" (the `--start` values).
const char* start_name(Start s);
bool parse_start(const std::string& text, Start& out);

/// What a backend honours.
struct WorldSupport {
  bool ground = false;  ///< friction, mass scale, payload, gravity (a body on a ground)
  bool drives = false;  ///< drive spread, sensor noise (the plant's drive and sensor models)
};

/// What the backend `name` honours: bullet both, plant the drives, kinematic neither.
WorldSupport world_support(const std::string& backend);

/// Checks `w` against the ranges and against what `backend` honours (`support`), and the
/// payload against `robot`'s ring radius; false with "--option: reason" naming the option.
bool check_world(const WorldOptions& w, const WorldSupport& support, const std::string& backend,
                 const RobotModel& robot, std::string* why);

/// "--payload" as KG:X:Z and "--sensor-noise" as JITTER[:BOUNCE_MS] (ranges checked);
/// false with the reason naming the option.
bool parse_payload(const std::string& text, Payload& out, std::string* why);
bool parse_sensor_noise(const std::string& text, SensorNoise& out, std::string* why);

/// `base` with the world's drive spread (plant::scale_drive_spread) and sensor noise
/// (PlantConfig::encoder_jitter, contact_bounce); `base` itself when both are absent.
plant::PlantConfig plant_config_in(const plant::PlantConfig& base, const WorldOptions& w);

/// The report's `world` object: every setting the backend honours with the value it used
/// (its default when absent), the rest null, and `start`.
struct WorldDefaults {
  double friction = 0.0, gravity = 0.0;  ///< the backend's, where `support.ground`
};
std::string world_json(const WorldOptions& w, const WorldSupport& support, const WorldDefaults& defaults, Start start);

}  // namespace hexplorer::sim
