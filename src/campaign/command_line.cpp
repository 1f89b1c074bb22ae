#include "hexplorer/campaign/command_line.hpp"

namespace hexplorer::campaign {

std::vector<std::string> sim_arguments(const Run& r, bool telemetry) {
  std::vector<std::string> a;
  const auto opt = [&](const char* name, const std::string& value) { a.push_back(std::string(name) + "=" + value); };
  opt("--backend", r.backend);
  opt("--duration", format_number(r.duration));
  if (r.schedule) {
    opt("--commands", files::kCommands);
  } else {
    const CommandRow& c = r.commands.front();
    opt("--vx", format_number(c.vx));
    opt("--vz", format_number(c.vz));
    opt("--wy", format_number(c.wy));
    opt("--heave", format_number(c.heave));
  }
  opt("--seed", std::to_string(r.seed));
  // bring-up is what the simulation does unless told otherwise: no flag.
  if (r.start == Start::kStanding) opt("--start", "standing");
  const World& w = r.world;
  if (w.friction) opt("--friction", format_number(*w.friction));
  if (w.mass_scale) opt("--mass-scale", format_number(*w.mass_scale));
  if (w.payload)
    opt("--payload", format_number(w.payload->kg) + ":" + format_number(w.payload->x) + ":" +
                         format_number(w.payload->z));
  if (w.drive_spread) opt("--drive-spread", format_number(*w.drive_spread));
  if (w.sensor_noise)
    opt("--sensor-noise", format_number(w.sensor_noise->jitter) + ":" + format_number(w.sensor_noise->bounce_ms));
  if (w.gravity) opt("--gravity", format_number(*w.gravity));
  for (const std::string& f : r.faults) opt("--inject-fault", f);
  opt("--report", files::kReport);
  if (telemetry) opt("--telemetry", files::kTelemetry);
  return a;
}

std::string commands_csv(const Run& r) {
  if (!r.schedule) return std::string();
  std::string s = "t,vx,vz,wy,heave\n";
  for (const CommandRow& c : r.commands)
    s += format_number(c.t) + "," + format_number(c.vx) + "," + format_number(c.vz) + "," + format_number(c.wy) +
         "," + format_number(c.heave) + "\n";
  return s;
}

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                       "0123456789_-+=.,:/@%") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

std::string shell_line(const std::string& program, const std::vector<std::string>& args) {
  std::string line = shell_quote(program);
  for (const std::string& a : args) {
    line += ' ';
    line += shell_quote(a);
  }
  return line;
}

}  // namespace hexplorer::campaign
