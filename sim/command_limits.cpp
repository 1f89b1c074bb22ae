#include "hexplorer/sim/command_limits.hpp"

#include <cmath>

#include <fmt/format.h>

namespace hexplorer::sim {

std::string command_out_of_range(const gait::BodyInputs& I) {
  struct Field {
    const char* name;
    double value, limit;
    const char* unit;
  };
  const Field fields[] = {{"vx", I.vx, kMaxCommandSpeed, "m/s"},
                          {"vz", I.vz, kMaxCommandSpeed, "m/s"},
                          {"wy", I.wy, kMaxCommandYawRate, "rad/s"},
                          {"heave", I.heave, kMaxCommandHeave, "m"}};
  for (const Field& f : fields)
    if (!std::isfinite(f.value) || std::abs(f.value) > f.limit)
      return fmt::format("{} = {} {} is outside [{}, {}] {}", f.name, f.value, f.unit, -f.limit, f.limit, f.unit);
  return {};
}

}  // namespace hexplorer::sim
