#include "hexplorer/sim/world.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "hexplorer/sim/simulation.hpp"

namespace hexplorer::sim {
namespace {

std::string range_text(const WorldRange& r) {
  return *r.unit ? fmt::format("[{}, {}] {}", r.lo, r.hi, r.unit) : fmt::format("[{}, {}]", r.lo, r.hi);
}

bool in(double v, const WorldRange& r, const std::string& what, std::string* why) {
  if (std::isfinite(v) && v >= r.lo && v <= r.hi) return true;
  if (why) *why = fmt::format("{}: {} is outside {}", what, v, range_text(r));
  return false;
}

/// `text` split at ':' into numbers (each finite); false if a part is not one.
bool numbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = text.find(':', start);
    const std::string part = text.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    // Decimal notation only (strtod would also take leading blanks and hexadecimal).
    if (part.empty() || part.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (end != part.c_str() + part.size() || !std::isfinite(v)) return false;
    out.push_back(v);
    if (colon == std::string::npos) return true;
    start = colon + 1;
  }
}

}  // namespace

const char* start_name(Start s) { return s == Start::kStanding ? "standing" : "bringup"; }

bool parse_start(const std::string& text, Start& out) {
  if (text == "bringup") out = Start::kBringUp;
  else if (text == "standing") out = Start::kStanding;
  else return false;
  return true;
}

WorldSupport world_support(const std::string& backend) {
  if (backend == "bullet") return {.ground = true, .drives = true};
  if (backend == "plant") return {.ground = false, .drives = true};
  return {};
}

bool parse_payload(const std::string& text, Payload& out, std::string* why) {
  std::vector<double> v;
  if (!numbers(text, v) || v.size() != 3) {
    if (why) *why = fmt::format("--payload wants KG:X:Z, e.g. 1.5:0.02:-0.03 (got {})", text);
    return false;
  }
  const Payload p{v[0], v[1], v[2]};
  if (!in(p.kg, world_ranges::kPayloadKg, "--payload KG", why)) return false;
  if (!in(std::hypot(p.x, p.z), world_ranges::kPayloadOffset,
          fmt::format("--payload: (X, Z) = ({}, {}): the distance from the body axis", p.x, p.z), why))
    return false;
  out = p;
  return true;
}

bool parse_sensor_noise(const std::string& text, SensorNoise& out, std::string* why) {
  std::vector<double> v;
  if (!numbers(text, v) || v.empty() || v.size() > 2) {
    if (why) *why = fmt::format("--sensor-noise wants JITTER[:BOUNCE_MS], e.g. 0.3:10 (got {})", text);
    return false;
  }
  if (!in(v[0], world_ranges::kJitter, "--sensor-noise JITTER", why)) return false;
  SensorNoise n;
  n.jitter = v[0];
  if (v.size() == 2) {
    if (!in(v[1], world_ranges::kBounceMs, "--sensor-noise BOUNCE_MS", why)) return false;
    n.bounce_ms = v[1];
  }
  out = n;
  return true;
}

bool check_world(const WorldOptions& w, const WorldSupport& support, const std::string& backend,
                 const RobotModel& robot, std::string* why) {
  const auto refuse = [&](const char* option, const char* lacks, const char* backends) {
    if (why) *why = fmt::format("{}: the {} backend cannot honour it ({}); it needs --backend {}", option, backend, lacks, backends);
    return false;
  };
  const char* no_ground = support.drives ? "its body is on a stand: no ground, no weight on the legs"
                                         : "ideal joints: no ground, no masses";
  if (w.friction && !support.ground) return refuse("--friction", no_ground, "bullet");
  if (w.mass_scale && !support.ground) return refuse("--mass-scale", no_ground, "bullet");
  if (w.payload && !support.ground) return refuse("--payload", no_ground, "bullet");
  if (w.gravity && !support.ground) return refuse("--gravity", no_ground, "bullet");
  if (w.drive_spread && !support.drives) return refuse("--drive-spread", "ideal joints: no drive models", "plant or bullet");
  if (w.sensor_noise && !support.drives) return refuse("--sensor-noise", "ideal joints: no sensor models", "plant or bullet");
  if (w.friction && !in(*w.friction, world_ranges::kFriction, "--friction", why)) return false;
  if (w.mass_scale && !in(*w.mass_scale, world_ranges::kMassScale, "--mass-scale", why)) return false;
  if (w.gravity && !in(*w.gravity, world_ranges::kGravity, "--gravity", why)) return false;
  if (w.drive_spread && !in(*w.drive_spread, world_ranges::kDriveSpread, "--drive-spread", why)) return false;
  if (w.payload) {
    const Payload& p = *w.payload;
    if (!in(p.kg, world_ranges::kPayloadKg, "--payload KG", why)) return false;
    const double r = std::hypot(p.x, p.z);
    if (!in(r, world_ranges::kPayloadOffset, fmt::format("--payload: (X, Z) = ({}, {}): the distance from the body axis", p.x, p.z), why))
      return false;
    if (r > robot.ring_radius) {
      if (why)
        *why = fmt::format("--payload: (X, Z) = ({}, {}) m is {} m from the body axis, outside the body's ring "
                           "radius {} m",
                           p.x, p.z, r, robot.ring_radius);
      return false;
    }
  }
  if (w.sensor_noise) {
    const SensorNoise& n = *w.sensor_noise;
    if (!in(n.jitter, world_ranges::kJitter, "--sensor-noise JITTER", why) ||
        !in(n.bounce_ms, world_ranges::kBounceMs, "--sensor-noise BOUNCE_MS", why))
      return false;
  }
  return true;
}

plant::PlantConfig plant_config_in(const plant::PlantConfig& base, const WorldOptions& w) {
  plant::PlantConfig c = w.drive_spread ? plant::scale_drive_spread(base, *w.drive_spread) : base;
  if (w.sensor_noise) {
    c.encoder_jitter = w.sensor_noise->jitter;
    c.contact_bounce = std::chrono::duration_cast<hal::Duration>(
        std::chrono::duration<double, std::milli>(w.sensor_noise->bounce_ms));
  }
  return c;
}

std::string world_json(const WorldOptions& w, const WorldSupport& s, const WorldDefaults& d, Start start) {
  const auto value = [](bool honoured, const std::optional<double>& v, double fallback) {
    return honoured ? json_number(v ? *v : fallback) : std::string("null");
  };
  const Payload p = w.payload ? *w.payload : Payload{};
  const SensorNoise n = w.sensor_noise ? *w.sensor_noise : SensorNoise{};
  return fmt::format(
      R"({{"friction":{},"mass_scale":{},"payload":{},"drive_spread":{},"sensor_noise":{},"gravity":{},"start":"{}"}})",
      value(s.ground, w.friction, d.friction), value(s.ground, w.mass_scale, 1.0),
      s.ground ? fmt::format("[{},{},{}]", json_number(p.kg), json_number(p.x), json_number(p.z)) : "null",
      value(s.drives, w.drive_spread, 1.0),
      s.drives ? fmt::format("[{},{}]", json_number(n.jitter), json_number(n.bounce_ms)) : "null",
      value(s.ground, w.gravity, d.gravity), start_name(start));
}

}  // namespace hexplorer::sim
