#include "hexplorer/campaign/manifest.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "hexplorer/sim/fault_injection.hpp"
#include "json_text.hpp"

namespace hexplorer::campaign {

namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;


std::string range_text(const Range& r) {
  std::string s = "[";
  s += format_number(r.lo);
  s += ", ";
  s += format_number(r.hi);
  s += "]";
  if (*r.unit) {
    s += ' ';
    s += r.unit;
  }
  return s;
}

bool check_in(double v, const Range& r, const std::string& field, std::string* why) {
  if (!std::isfinite(v)) return bad(why, field, "is not a finite number");
  if (v < r.lo || v > r.hi) return bad(why, field, format_number(v) + " is outside " + range_text(r));
  return true;
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > ranges::kMaxIdLength) return false;
  for (std::size_t k = 0; k < id.size(); ++k) {
    const char c = id[k];
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!alnum && (k == 0 || (c != '.' && c != '_' && c != '-'))) return false;
  }
  return true;
}

/// Rejects keys of `j` not in `known` (a typo would otherwise leave a default in force).
bool only_known(const json& j, const std::string& prefix, std::initializer_list<const char*> known,
                std::string* why) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (ok) continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    return bad(why, prefix + it.key(), "unknown field (known: " + list + ")");
  }
  return true;
}

bool get_number(const json& j, const std::string& field, double& v, std::string* why) {
  if (!j.is_number()) return bad(why, field, "wants a number, got " + json_excerpt(j));
  v = j.get<double>();
  return true;
}

bool get_string(const json& j, const std::string& field, std::string& v, std::string* why) {
  if (!j.is_string()) return bad(why, field, "wants a string, got " + json_excerpt(j));
  v = j.get<std::string>();
  return true;
}

bool parse_command(const json& j, const std::string& field, bool with_t, CommandRow& row, std::string* why) {
  if (!j.is_object()) return bad(why, field, "wants an object {" + std::string(with_t ? "t, " : "") +
                                                 "vx, vz, wy" + (with_t ? "[, heave]" : ", heave") + "}, got " +
                                                 json_excerpt(j));
  const std::string p = field + ".";
  if (with_t ? !only_known(j, p, {"t", "vx", "vz", "wy", "heave"}, why)
             : !only_known(j, p, {"vx", "vz", "wy", "heave"}, why))
    return false;
  struct Want {
    const char* key;
    double* v;
    bool required;
  };
  const Want wants[] = {{"t", &row.t, with_t}, {"vx", &row.vx, true}, {"vz", &row.vz, true},
                        {"wy", &row.wy, true}, {"heave", &row.heave, !with_t}};
  for (const Want& w : wants) {
    if (!with_t && std::string(w.key) == "t") continue;
    const auto it = j.find(w.key);
    if (it == j.end()) {
      if (w.required) return bad(why, p + w.key, "missing");
      continue;
    }
    if (!get_number(*it, p + w.key, *w.v, why)) return false;
  }
  return true;
}

bool parse_world(const json& j, World& w, std::string* why) {
  if (!j.is_object()) return bad(why, "world", "wants an object ({} for the default world), got " + json_excerpt(j));
  if (!only_known(j, "world.", {"friction", "mass_scale", "payload", "drive_spread", "sensor_noise", "gravity"}, why))
    return false;
  double v = 0.0;
  const auto number = [&](const char* key, std::optional<double>& out) {
    const auto it = j.find(key);
    if (it == j.end()) return true;
    if (!get_number(*it, std::string("world.") + key, v, why)) return false;
    out = v;
    return true;
  };
  if (!number("friction", w.friction) || !number("mass_scale", w.mass_scale) ||
      !number("drive_spread", w.drive_spread) || !number("gravity", w.gravity))
    return false;
  if (const auto it = j.find("payload"); it != j.end()) {
    if (!it->is_array() || it->size() != 3)
      return bad(why, "world.payload", "wants [kg, x, z], got " + json_excerpt(*it));
    Payload p;
    double* parts[] = {&p.kg, &p.x, &p.z};
    for (std::size_t k = 0; k < 3; ++k)
      if (!get_number((*it)[k], "world.payload[" + std::to_string(k) + "]", *parts[k], why)) return false;
    w.payload = p;
  }
  if (const auto it = j.find("sensor_noise"); it != j.end()) {
    if (!it->is_array() || it->size() != 2)
      return bad(why, "world.sensor_noise", "wants [jitter, bounce_ms], got " + json_excerpt(*it));
    SensorNoise n;
    if (!get_number((*it)[0], "world.sensor_noise[0]", n.jitter, why) ||
        !get_number((*it)[1], "world.sensor_noise[1]", n.bounce_ms, why))
      return false;
    w.sensor_noise = n;
  }
  return true;
}

}  // namespace

const char* start_name(Start s) { return s == Start::kStanding ? "standing" : "bring-up"; }

const std::vector<std::string>& backends() {
  static const std::vector<std::string> b = {"kinematic", "plant", "bullet"};
  return b;
}

std::string format_number(double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool parse_run(const std::string& text, Run& run, std::string* why) {
  json j;
  std::string err;
  if (!parse_json(text, j, &err)) {
    if (why) *why = "not JSON: " + err;
    return false;
  }
  if (!j.is_object()) {
    if (why) *why = "a run is a JSON object, got " + json_excerpt(j);
    return false;
  }
  if (!only_known(j, "", {"id", "backend", "duration", "start", "commands", "world", "faults", "seed"}, why))
    return false;
  for (const char* key : {"id", "backend", "duration", "start", "commands", "world", "faults", "seed"})
    if (!j.contains(key)) return bad(why, key, "missing");
  Run r;
  std::string start;
  if (!get_string(j["id"], "id", r.id, why) || !get_string(j["backend"], "backend", r.backend, why) ||
      !get_number(j["duration"], "duration", r.duration, why) || !get_string(j["start"], "start", start, why))
    return false;
  if (start == "bring-up") r.start = Start::kBringUp;
  else if (start == "standing") r.start = Start::kStanding;
  else return bad(why, "start", "'" + start + "' is neither bring-up nor standing");
  const json& c = j["commands"];
  if (c.is_array()) {
    r.schedule = true;
    if (c.size() > ranges::kMaxScheduleRows)
      return bad(why, "commands", std::to_string(c.size()) + " rows, more than " +
                                      std::to_string(ranges::kMaxScheduleRows));
    for (std::size_t k = 0; k < c.size(); ++k) {
      CommandRow row;
      if (!parse_command(c[k], "commands[" + std::to_string(k) + "]", true, row, why)) return false;
      r.commands.push_back(row);
    }
  } else if (c.is_object()) {
    CommandRow row;
    if (!parse_command(c, "commands", false, row, why)) return false;
    r.commands.push_back(row);
  } else {
    return bad(why, "commands", "wants a constant {vx, vz, wy, heave} or a schedule [{t, vx, vz, wy[, heave]}, ...], got " +
                                    json_excerpt(c));
  }
  if (!parse_world(j["world"], r.world, why)) return false;
  const json& f = j["faults"];
  if (!f.is_array()) return bad(why, "faults", "wants an array of T:LEG:KIND strings ([] for none), got " + json_excerpt(f));
  for (std::size_t k = 0; k < f.size(); ++k) {
    std::string s;
    if (!get_string(f[k], "faults[" + std::to_string(k) + "]", s, why)) return false;
    r.faults.push_back(s);
  }
  const json& s = j["seed"];
  if (s.is_number_unsigned()) r.seed = s.get<std::uint64_t>();
  else if (s.is_number_integer() && s.get<std::int64_t>() >= 0) r.seed = static_cast<std::uint64_t>(s.get<std::int64_t>());
  else return bad(why, "seed", "wants a whole number >= 0, got " + json_excerpt(s));
  if (!validate_run(r, why)) return false;
  run = std::move(r);
  return true;
}

bool validate_run(const Run& r, std::string* why) {
  if (!valid_id(r.id))
    return bad(why, "id", "'" + r.id + "' is not a run id (1 to " + std::to_string(ranges::kMaxIdLength) +
                              " of A-Z a-z 0-9 . _ -, starting with a letter or digit: it names the run's folder)");
  bool known = false;
  for (const std::string& b : backends()) known = known || b == r.backend;
  if (!known) return bad(why, "backend", "'" + r.backend + "' is not kinematic, plant or bullet");
  if (!check_in(r.duration, ranges::kDuration, "duration", why)) return false;
  if (r.commands.empty()) return bad(why, "commands", r.schedule ? "a schedule needs at least one row" : "missing");
  if (!r.schedule && (r.commands.size() != 1 || r.commands[0].t != 0.0))
    return bad(why, "commands", "a constant command is one row at t = 0");
  if (r.commands.size() > ranges::kMaxScheduleRows)
    return bad(why, "commands", "more than " + std::to_string(ranges::kMaxScheduleRows) + " rows");
  for (std::size_t k = 0; k < r.commands.size(); ++k) {
    const CommandRow& c = r.commands[k];
    const std::string p = r.schedule ? "commands[" + std::to_string(k) + "]." : "commands.";
    if (r.schedule) {
      if (!std::isfinite(c.t) || c.t < 0.0) return bad(why, p + "t", format_number(c.t) + " is not a time >= 0 s");
      if (c.t >= r.duration)
        return bad(why, p + "t", format_number(c.t) + " s is not before the end of the run (duration " +
                                     format_number(r.duration) + " s)");
      if (k > 0 && !(c.t > r.commands[k - 1].t))
        return bad(why, p + "t", format_number(c.t) + " s does not increase (the row before is at " +
                                     format_number(r.commands[k - 1].t) + " s)");
    }
    if (!check_in(c.vx, ranges::kSpeed, p + "vx", why) || !check_in(c.vz, ranges::kSpeed, p + "vz", why) ||
        !check_in(c.wy, ranges::kYawRate, p + "wy", why) || !check_in(c.heave, ranges::kHeave, p + "heave", why))
      return false;
  }
  const World& w = r.world;
  if (w.friction && !check_in(*w.friction, ranges::kFriction, "world.friction", why)) return false;
  if (w.mass_scale && !check_in(*w.mass_scale, ranges::kMassScale, "world.mass_scale", why)) return false;
  if (w.payload) {
    if (!check_in(w.payload->kg, ranges::kPayloadKg, "world.payload[0]", why)) return false;
    if (!std::isfinite(w.payload->x)) return bad(why, "world.payload[1]", "is not a finite number");
    if (!std::isfinite(w.payload->z)) return bad(why, "world.payload[2]", "is not a finite number");
    const double r_xz = std::hypot(w.payload->x, w.payload->z);
    if (r_xz > ranges::kPayloadOffset.hi)
      return bad(why, "world.payload", "(x, z) = (" + format_number(w.payload->x) + ", " + format_number(w.payload->z) +
                                           ") is " + format_number(r_xz) + " m from the body axis, more than " +
                                           format_number(ranges::kPayloadOffset.hi) + " m");
  }
  if (w.drive_spread && !check_in(*w.drive_spread, ranges::kDriveSpread, "world.drive_spread", why)) return false;
  if (w.sensor_noise && (!check_in(w.sensor_noise->jitter, ranges::kJitter, "world.sensor_noise[0]", why) ||
                         !check_in(w.sensor_noise->bounce_ms, ranges::kBounceMs, "world.sensor_noise[1]", why)))
    return false;
  if (w.gravity && !check_in(*w.gravity, ranges::kGravity, "world.gravity", why)) return false;
  // What hexplorer-sim's backend honours (it refuses the rest).
  const sim::WorldSupport support = sim::world_support(r.backend);
  const auto refuse = [&](const char* field, const char* backends) {
    return bad(why, field, "the " + r.backend + " backend cannot honour it (it needs backend " + backends + ")");
  };
  if (!support.ground) {
    if (w.friction) return refuse("world.friction", "bullet");
    if (w.mass_scale) return refuse("world.mass_scale", "bullet");
    if (w.payload) return refuse("world.payload", "bullet");
    if (w.gravity) return refuse("world.gravity", "bullet");
  }
  if (!support.drives) {
    if (w.drive_spread) return refuse("world.drive_spread", "plant or bullet");
    if (w.sensor_noise) return refuse("world.sensor_noise", "plant or bullet");
  }
  for (std::size_t k = 0; k < r.faults.size(); ++k) {
    sim::PlantFault pf;
    std::string err;
    const std::string field = "faults[" + std::to_string(k) + "]";
    if (!sim::parse_plant_fault(r.faults[k], pf, &err)) return bad(why, field, err);
    if (pf.time > r.duration)
      return bad(why, field, "'" + r.faults[k] + "' comes after the end of the run (duration " +
                                 format_number(r.duration) + " s)");
  }
  return true;
}

bool parse_manifest(const std::string& text, const std::string& name, std::vector<Run>& out, std::string* why) {
  std::vector<Run> runs;
  std::map<std::string, int> lines_of;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    Run r;
    std::string err;
    if (!parse_run(line, r, &err)) {
      if (why) *why = name + ":" + std::to_string(n) + ": " + err;
      return false;
    }
    r.line = n;
    if (const auto it = lines_of.find(r.id); it != lines_of.end()) {
      if (why) *why = name + ":" + std::to_string(n) + ": field 'id': '" + r.id + "' is the id of line " +
                      std::to_string(it->second) + " too (ids are unique)";
      return false;
    }
    lines_of[r.id] = n;
    runs.push_back(std::move(r));
  }
  if (runs.empty()) {
    if (why) *why = name + ": no runs (a manifest is one JSON object a line)";
    return false;
  }
  out = std::move(runs);
  return true;
}

bool load_manifest(const std::string& path, std::vector<Run>& out, std::string* why) {
  std::string text;
  if (!read_text_file(path, text, why)) return false;
  return parse_manifest(text, path, out, why);
}

std::string run_to_json(const Run& r) {
  ordered_json j;
  j["id"] = r.id;
  j["backend"] = r.backend;
  j["duration"] = r.duration;
  j["start"] = start_name(r.start);
  const auto command = [&](const CommandRow& c, bool with_t) {
    ordered_json o;
    if (with_t) o["t"] = c.t;
    o["vx"] = c.vx;
    o["vz"] = c.vz;
    o["wy"] = c.wy;
    o["heave"] = c.heave;
    return o;
  };
  if (r.schedule) {
    j["commands"] = ordered_json::array();
    for (const CommandRow& c : r.commands) j["commands"].push_back(command(c, true));
  } else {
    j["commands"] = command(r.commands.empty() ? CommandRow{} : r.commands.front(), false);
  }
  ordered_json w = ordered_json::object();
  if (r.world.friction) w["friction"] = *r.world.friction;
  if (r.world.mass_scale) w["mass_scale"] = *r.world.mass_scale;
  if (r.world.payload) w["payload"] = {r.world.payload->kg, r.world.payload->x, r.world.payload->z};
  if (r.world.drive_spread) w["drive_spread"] = *r.world.drive_spread;
  if (r.world.sensor_noise) w["sensor_noise"] = {r.world.sensor_noise->jitter, r.world.sensor_noise->bounce_ms};
  if (r.world.gravity) w["gravity"] = *r.world.gravity;
  j["world"] = w;
  j["faults"] = r.faults;
  j["seed"] = r.seed;
  return j.dump();
}

}  // namespace hexplorer::campaign
