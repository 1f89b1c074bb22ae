#include "hexplorer/campaign/generate.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "hexplorer/sim/fault_injection.hpp"

namespace hexplorer::campaign {

namespace {

/// v rounded to a multiple of `step` (manifests stay readable; the run uses exactly this).
double round_to(double v, double step) {
  const double r = std::round(v / step) * step;
  // A multiple of a power-of-ten step printed shortest: 0.0123, not 0.012300000000000002.
  const double digits = std::ceil(-std::log10(step));
  const double scale = std::pow(10.0, std::max(0.0, digits));
  const double out = std::round(r * scale) / scale;
  return out == 0.0 ? 0.0 : out;
}

std::string padded_id(const std::string& prefix, std::size_t index, std::size_t count) {
  std::size_t width = 4;
  for (std::size_t n = count > 0 ? count - 1 : 0; n >= 10000; n /= 10) ++width;
  std::string digits = std::to_string(index);
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  return prefix + digits;
}

Run base_run(const RunDefaults& d) {
  Run r;
  r.backend = d.backend;
  r.duration = d.duration;
  r.start = d.start;
  r.faults = d.faults;
  return r;
}

/// The command at heading α [deg] and speed s [m/s] (α = atan2(v_z, v_x), eq. 3.2).
CommandRow heading_command(double alpha_deg, double speed, double wy, double heave) {
  const double a = alpha_deg * std::numbers::pi / 180.0;
  CommandRow c;
  c.vx = round_to(speed * std::cos(a), 1e-6);
  c.vz = round_to(speed * std::sin(a), 1e-6);
  c.wy = wy;
  c.heave = heave;
  return c;
}

bool finish(std::vector<Run>& runs, const std::string& prefix, std::vector<Run>& out, std::string* why) {
  for (std::size_t k = 0; k < runs.size(); ++k) {
    runs[k].id = padded_id(prefix, k, runs.size());
    std::string err;
    if (!validate_run(runs[k], &err)) {
      if (why) *why = "run " + runs[k].id + ": " + err;
      return false;
    }
  }
  out = std::move(runs);
  return true;
}

/// Uniform numbers from mt19937_64 words: the top 53 bits as a double in [0, 1).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// A whole number in [0, n).
  std::uint64_t below(std::uint64_t n) { return rng_() % n; }
  /// The next word itself.
  std::uint64_t word() { return rng_(); }
  bool chance(double p) { return unit() < p; }

 private:
  std::mt19937_64 rng_;
};

}  // namespace

namespace {

/// "a, b, c".
std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

const std::vector<std::string>& fault_kind_names() {
  static const std::vector<std::string> kinds = [] {
    std::vector<std::string> k;
    for (int i = 0; i <= static_cast<int>(sim::PlantFaultKind::kSilent); ++i)
      k.emplace_back(sim::plant_fault_kind_name(static_cast<sim::PlantFaultKind>(i)));
    return k;
  }();
  return kinds;
}

const std::vector<std::string>& world_field_names() {
  static const std::vector<std::string> n = {"friction", "mass_scale", "payload", "drive_spread", "sensor_noise",
                                             "gravity"};
  return n;
}

std::string manifest_text(const std::vector<Run>& runs) {
  std::string s;
  for (const Run& r : runs) s += run_to_json(r) + "\n";
  return s;
}

namespace {

/// The checks both grids share; "" when the options are good.
std::string grid_error(const GridOptions& o) {
  if (!(o.heading_step_deg >= 1.0 && o.heading_step_deg <= 360.0)) return "the heading step must be in [1, 360] deg";
  if (o.speeds.empty() || o.yaw_rates.empty()) return "the grid needs at least one speed and one yaw rate";
  for (double s : o.speeds)
    if (!(s >= 0.0 && s <= ranges::kSpeed.hi))
      return "speed " + format_number(s) + " m/s is outside [0, " + format_number(ranges::kSpeed.hi) + "] m/s";
  return std::string();
}

int heading_count(const GridOptions& o) { return static_cast<int>(std::ceil(360.0 / o.heading_step_deg - 1e-9)); }

/// One run a (commands, friction, mass scale) for each of `commands`: the grid's worlds.
void add_worlds(const GridOptions& o, const std::vector<CommandRow>& commands, std::vector<Run>& runs) {
  const std::vector<std::optional<double>> frictions =
      o.frictions.empty() ? std::vector<std::optional<double>>{std::nullopt}
                          : std::vector<std::optional<double>>(o.frictions.begin(), o.frictions.end());
  const std::vector<std::optional<double>> masses =
      o.mass_scales.empty() ? std::vector<std::optional<double>>{std::nullopt}
                            : std::vector<std::optional<double>>(o.mass_scales.begin(), o.mass_scales.end());
  for (const std::optional<double>& mu : frictions)
    for (const std::optional<double>& m : masses) {
      Run r = base_run(o.run);
      r.seed = o.seed;
      r.schedule = commands.size() > 1;
      r.commands = commands;
      r.world.friction = mu;
      r.world.mass_scale = m;
      runs.push_back(std::move(r));
    }
}

}  // namespace

bool generate_grid(const GridOptions& o, std::vector<Run>& out, std::string* why) {
  if (const std::string e = grid_error(o); !e.empty()) {
    if (why) *why = e;
    return false;
  }
  std::vector<Run> runs;
  for (double speed : o.speeds)
    for (int h = 0; h < (speed == 0.0 ? 1 : heading_count(o)); ++h)
      for (double wy : o.yaw_rates) add_worlds(o, {heading_command(h * o.heading_step_deg, speed, wy, o.heave)}, runs);
  return finish(runs, o.run.id_prefix, out, why);
}

bool generate_schedule_grid(const GridOptions& o, std::vector<Run>& out, std::string* why) {
  std::string e = grid_error(o);
  for (double s : o.speeds)
    if (e.empty() && s == 0.0) e = "a schedule grid changes heading: its speeds must be > 0 m/s";
  if (e.empty() && heading_count(o) < 2) e = "a schedule grid needs at least two headings (a heading step below 360 deg)";
  if (!e.empty()) {
    if (why) *why = e;
    return false;
  }
  const int n = heading_count(o);
  const double quarter = o.run.duration / 4.0;
  std::vector<Run> runs;
  for (double speed : o.speeds)
    for (int from = 0; from < n; ++from)
      for (int to = 0; to < n; ++to) {
        if (to == from) continue;
        for (double wy : o.yaw_rates) {
          CommandRow first = heading_command(from * o.heading_step_deg, speed, wy, o.heave);
          CommandRow change = heading_command(to * o.heading_step_deg, speed, wy, o.heave);
          CommandRow stop;
          stop.heave = o.heave;
          CommandRow again = first;
          change.t = round_to(quarter, 0.01);
          stop.t = round_to(2.0 * quarter, 0.01);
          again.t = round_to(3.0 * quarter, 0.01);
          add_worlds(o, {first, change, stop, again}, runs);
        }
      }
  return finish(runs, o.run.id_prefix, out, why);
}

bool generate_random(const RandomOptions& o, std::vector<Run>& out, std::string* why) {
  const auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (o.runs < 1) return fail("a random manifest needs at least one run");
  if (!(o.speed_min >= 0.0 && o.speed_min <= o.speed_max && o.speed_max <= ranges::kSpeed.hi))
    return fail("speeds: want 0 <= min <= max <= " + format_number(ranges::kSpeed.hi) + " m/s");
  if (!(o.yaw_rate_max >= 0.0 && o.yaw_rate_max <= ranges::kYawRate.hi))
    return fail("the yaw rate bound must be in [0, " + format_number(ranges::kYawRate.hi) + "] rad/s");
  for (const std::string& f : o.world) {
    bool known = false;
    for (const std::string& n : world_field_names()) known = known || n == f;
    if (!known) return fail("'" + f + "' is not a world field (friction, mass_scale, payload, drive_spread, "
                            "sensor_noise, gravity)");
  }
  if (o.fault_kinds.empty()) return fail("the fault kinds: want at least one (" + join_names(fault_kind_names()) + ")");
  for (std::size_t k = 0; k < o.fault_kinds.size(); ++k) {
    const std::string& f = o.fault_kinds[k];
    if (std::find(fault_kind_names().begin(), fault_kind_names().end(), f) == fault_kind_names().end())
      return fail("'" + f + "' is not a fault kind (" + join_names(fault_kind_names()) + ")");
    if (std::find(o.fault_kinds.begin(), o.fault_kinds.begin() + static_cast<std::ptrdiff_t>(k), f) !=
        o.fault_kinds.begin() + static_cast<std::ptrdiff_t>(k))
      return fail("the fault kinds name '" + f + "' twice");
  }
  // Only what the backend honours (hexplorer-sim refuses the rest: sim/world.hpp).
  const sim::WorldSupport support = sim::world_support(o.run.backend);
  const auto varied = [&](const char* name) {
    const std::string n = name;
    const bool drives = n == "drive_spread" || n == "sensor_noise";
    if (drives ? !support.drives : !support.ground) return false;
    for (const std::string& f : o.world)
      if (f == name) return true;
    return false;
  };
  Draw d(o.seed);
  const auto command = [&](double wy_chance) {
    const double heading = static_cast<double>(d.below(360));
    const double speed = round_to(d.uniform(o.speed_min, o.speed_max), 1e-4);
    const double wy = round_to(d.uniform(-o.yaw_rate_max, o.yaw_rate_max), 1e-3);
    return heading_command(heading, speed, d.chance(wy_chance) ? wy : 0.0, 0.0);
  };
  std::vector<Run> runs;
  for (int k = 0; k < o.runs; ++k) {
    Run r = base_run(o.run);
    r.seed = 1 + d.below(1000000);
    r.schedule = d.chance(o.schedule_share);
    const CommandRow constant = command(o.rotation_share);
    const int segments = 2 + static_cast<int>(d.below(4));
    std::vector<CommandRow> rows;
    for (int s = 0; s < 5; ++s) {
      // Segment boundaries at equal shares of the run, moved by up to ±20 % of a segment.
      const double len = o.run.duration / segments;
      const double t = s == 0 ? 0.0 : round_to(s * len + d.uniform(-0.2, 0.2) * len, 0.01);
      const bool stop = d.chance(0.25);
      CommandRow c = command(o.rotation_share);
      if (s >= segments) continue;
      if (stop) c = CommandRow{};
      c.t = t;
      if (!rows.empty() && !(t > rows.back().t)) continue;
      if (t >= o.run.duration) continue;
      rows.push_back(c);
    }
    r.commands = r.schedule ? rows : std::vector<CommandRow>{constant};
    World w;
    const double mu = round_to(d.uniform(ranges::kFriction.lo, ranges::kFriction.hi), 0.01);
    const double mass = round_to(d.uniform(ranges::kMassScale.lo, ranges::kMassScale.hi), 0.01);
    // The payload's place uniform over the disc of radius kPayloadOffset (√ of a uniform
    // radius fraction), rounded to 1 mm inward so it stays inside.
    const double kg = round_to(d.uniform(ranges::kPayloadKg.lo, ranges::kPayloadKg.hi), 0.01);
    const double pr = ranges::kPayloadOffset.hi * std::sqrt(d.unit()) - 0.001;
    const double pa = 2.0 * std::numbers::pi * d.unit();
    const Payload p{kg, round_to(std::max(pr, 0.0) * std::cos(pa), 0.001), round_to(std::max(pr, 0.0) * std::sin(pa), 0.001)};
    const double spread = round_to(d.uniform(ranges::kDriveSpread.lo, ranges::kDriveSpread.hi), 0.01);
    const SensorNoise noise{round_to(d.uniform(ranges::kJitter.lo, ranges::kJitter.hi), 0.01),
                            std::round(d.uniform(ranges::kBounceMs.lo, ranges::kBounceMs.hi))};
    const bool noisy = d.chance(0.5);
    const double g = round_to(d.uniform(ranges::kGravity.lo, ranges::kGravity.hi), 0.01);
    if (varied("friction")) w.friction = mu;
    if (varied("mass_scale")) w.mass_scale = mass;
    if (varied("payload")) w.payload = p;
    if (varied("drive_spread")) w.drive_spread = spread;
    if (varied("sensor_noise") && noisy) w.sensor_noise = noise;
    if (varied("gravity")) w.gravity = g;
    r.world = w;
    const double fault_t = round_to(d.uniform(0.0, o.run.duration), 0.1);
    const int leg = 1 + static_cast<int>(d.below(6));
    // One word for the kind whatever the list: the default list's kind is the word mod 6.
    const std::string& kind = o.fault_kinds[d.word() % o.fault_kinds.size()];
    if (d.chance(o.fault_share))
      r.faults.push_back(format_number(std::min(fault_t, o.run.duration)) + ":" + std::to_string(leg) + ":" + kind);
    runs.push_back(std::move(r));
  }
  return finish(runs, o.run.id_prefix, out, why);
}

}  // namespace hexplorer::campaign
