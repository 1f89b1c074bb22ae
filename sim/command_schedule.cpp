#include "hexplorer/sim/command_schedule.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "hexplorer/sim/command_limits.hpp"

namespace hexplorer::sim {

CommandSchedule CommandSchedule::constant(const gait::BodyInputs& I) {
  CommandSchedule s;
  s.samples_.push_back({0.0, I});
  return s;
}

gait::BodyInputs CommandSchedule::at(double t) const {
  // Before the first row nothing has been asked: the robot holds still (zero command).
  const CommandSample* cur = nullptr;
  for (const CommandSample& s : samples_) {
    if (s.t <= t) cur = &s;
    else break;
  }
  return cur ? cur->I : gait::BodyInputs{};
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}
}  // namespace

bool CommandSchedule::parse_csv(const std::string& text, const std::string& name,
                                CommandSchedule& out, std::string* why) {
  std::stringstream in(text);
  std::string line;
  int lineno = 0;
  std::map<std::string, int> col;
  bool have_header = false;
  CommandSchedule s;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::vector<std::string> cells = split(line);
    if (!have_header) {
      for (std::size_t k = 0; k < cells.size(); ++k) {
        if (col.count(cells[k]))
          return fail(why, fmt::format("{}:{}: duplicate column '{}'", name, lineno, cells[k]));
        if (cells[k] != "t" && cells[k] != "vx" && cells[k] != "vz" && cells[k] != "wy" &&
            cells[k] != "heave")
          return fail(why, fmt::format("{}:{}: unknown column '{}' (expected t,vx,vz,wy[,heave])",
                                       name, lineno, cells[k]));
        col[cells[k]] = static_cast<int>(k);
      }
      for (const char* required : {"t", "vx", "vz", "wy"})
        if (!col.count(required))
          return fail(why, fmt::format("{}:{}: missing column '{}' (header must be t,vx,vz,wy[,heave])",
                                       name, lineno, required));
      have_header = true;
      continue;
    }
    if (cells.size() != col.size())
      return fail(why, fmt::format("{}:{}: expected {} fields, got {}", name, lineno, col.size(),
                                   cells.size()));
    auto num = [&](const char* c, double& v) {
      const std::string& cell = cells[static_cast<std::size_t>(col.at(c))];
      char* end = nullptr;
      v = std::strtod(cell.c_str(), &end);
      return !cell.empty() && end && *end == '\0' && std::isfinite(v);
    };
    CommandSample smp;
    double heave = 0.0;
    if (!num("t", smp.t) || !num("vx", smp.I.vx) || !num("vz", smp.I.vz) || !num("wy", smp.I.wy) ||
        (col.count("heave") && !num("heave", heave)))
      return fail(why, fmt::format("{}:{}: not a number in '{}'", name, lineno, line));
    smp.I.heave = heave;
    if (!s.samples_.empty() && !(smp.t > s.samples_.back().t))
      return fail(why, fmt::format("{}:{}: t = {} does not increase", name, lineno, smp.t));
    if (smp.t < 0) return fail(why, fmt::format("{}:{}: t must not be negative", name, lineno));
    if (smp.t > kMaxRunTime)
      return fail(why, fmt::format("{}:{}: t = {} s is later than the longest run ({} s)", name, lineno, smp.t,
                                   kMaxRunTime));
    // Beyond the physical range: no speed the drives could give (command_limits.hpp).  Within
    // it but beyond the gait's limit, the brain scales the command down as it runs.
    if (const std::string r = command_out_of_range(smp.I); !r.empty())
      return fail(why, fmt::format("{}:{}: {}", name, lineno, r));
    s.samples_.push_back(smp);
  }
  if (!have_header) return fail(why, fmt::format("{}: empty commands file", name));
  if (s.samples_.empty()) return fail(why, fmt::format("{}: no command rows", name));
  out = std::move(s);
  return true;
}

bool CommandSchedule::load_csv(const std::string& path, CommandSchedule& out, std::string* why) {
  std::ifstream f(path);
  if (!f) return fail(why, fmt::format("{}: cannot open", path));
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_csv(ss.str(), path, out, why);
}

}  // namespace hexplorer::sim
