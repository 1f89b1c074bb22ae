#include "hexplorer/sim/simulation.hpp"

#include <cmath>

#include <fmt/format.h>

namespace hexplorer::sim {

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("null"); }

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::vector<ReportField> node_report_fields(std::uint64_t seed, double u_max, double homing_time,
                                            double bring_up_time, double first_fault_time,
                                            double all_braked_time, const std::vector<PlantFault>& faults,
                                            const std::string& world) {
  return {{"seed", fmt::format("{}", seed)},
          {"u_max", fmt::format("{}", u_max)},
          {"homing_time", fmt::format("{}", homing_time)},
          {"bring_up_time", fmt::format("{}", bring_up_time)},
          {"first_fault_time", json_number(first_fault_time)},
          {"all_braked_time", json_number(all_braked_time)},
          {"injected_faults", plant_faults_json(faults)},
          {"world", world}};
}

}  // namespace hexplorer::sim
