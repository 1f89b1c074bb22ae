#include "hexplorer/sim/fault_injection.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

namespace hexplorer::sim {

namespace {

struct KindName {
  const char* name;
  PlantFaultKind kind;
};
constexpr KindName kKinds[] = {
    {"hip-encoder", PlantFaultKind::kHipEncoder}, {"screw-encoder", PlantFaultKind::kScrewEncoder},
    {"l2-encoder", PlantFaultKind::kL2Encoder},   {"estop", PlantFaultKind::kEStop},
    {"estop-wire", PlantFaultKind::kEStopWire},   {"silent", PlantFaultKind::kSilent},
};

}  // namespace

const char* plant_fault_kind_name(PlantFaultKind k) {
  for (const KindName& n : kKinds)
    if (n.kind == k) return n.name;
  return "?";
}

bool parse_plant_fault(const std::string& text, PlantFault& out, std::string* why) {
  auto fail = [&](const std::string& e) {
    if (why) *why = fmt::format("--inject-fault '{}': {} (expected T:LEG:KIND, e.g. 5.5:5:hip-encoder)", text, e);
    return false;
  };
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string::npos ? std::string::npos : text.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos || text.find(':', b + 1) != std::string::npos)
    return fail("needs exactly three fields separated by ':'");
  const std::string ts = text.substr(0, a), ls = text.substr(a + 1, b - a - 1), ks = text.substr(b + 1);
  if (ts.empty()) return fail("the time T is missing");
  char* end = nullptr;
  errno = 0;
  const double t = std::strtod(ts.c_str(), &end);
  if (end == ts.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(t))
    return fail(fmt::format("the time '{}' is not a number of seconds", ts));
  if (t < 0.0) return fail(fmt::format("the time {} is negative (T counts from the start of the walk)", ts));
  if (ls.empty()) return fail("the leg is missing");
  errno = 0;
  const long leg = std::strtol(ls.c_str(), &end, 10);
  if (end == ls.c_str() || *end != '\0' || errno == ERANGE) return fail(fmt::format("the leg '{}' is not a number", ls));
  if (leg < 1 || leg > 6) return fail(fmt::format("the leg {} is not in 1..6", leg));
  for (const KindName& n : kKinds)
    if (ks == n.name) {
      out.time = t;
      out.leg = LegNumber(static_cast<int>(leg));
      out.kind = n.kind;
      return true;
    }
  return fail(fmt::format("unknown kind '{}' (hip-encoder, screw-encoder, l2-encoder, estop, estop-wire, silent)", ks));
}

std::string plant_faults_json(const std::vector<PlantFault>& faults) {
  std::string fl;
  for (const PlantFault& f : faults)
    fl += fmt::format(R"({}{{"time":{},"leg":{},"kind":"{}"}})", fl.empty() ? "" : ",", f.time, f.leg.value(),
                      plant_fault_kind_name(f.kind));
  return "[" + fl + "]";
}

bool FaultInjector::init(const std::vector<PlantFault>& faults, std::string* why) {
  for (const PlantFault& f : faults)
    if (!(f.time >= 0.0)) {
      if (why) *why = "a fault needs a time >= 0";
      return false;
    }
  faults_ = faults;
  applied_.assign(faults.size(), false);
  silent_ = {};
  return true;
}

void FaultInjector::attach(control::InProcessTransport& tx) noexcept { tx.set_drop_filter(&FaultInjector::drop, this); }

bool FaultInjector::drop(const control::Message& m, control::Endpoint, void* self) noexcept {
  const auto* s = static_cast<const FaultInjector*>(self);
  return m.source >= 1 && m.source <= 6 && s->silent_[m.source];
}

void FaultInjector::inject(plant::Plant& plant, const PlantFault& f) noexcept {
  const LegSlot slot = f.leg.slot();
  switch (f.kind) {
    case PlantFaultKind::kHipEncoder: plant.inject_encoder_stuck(slot, hal::Joint::kHip, true); break;
    case PlantFaultKind::kScrewEncoder: plant.inject_encoder_stuck(slot, hal::Joint::kL1, true); break;
    case PlantFaultKind::kL2Encoder: plant.inject_encoder_stuck(slot, hal::Joint::kL2, true); break;
    case PlantFaultKind::kEStop: plant.inject_estop_pressed(slot, true); break;
    case PlantFaultKind::kEStopWire: plant.inject_estop_wire_broken(slot, true); break;
    case PlantFaultKind::kSilent: silent_[control::leg_endpoint(f.leg)] = true; break;
  }
}

void FaultInjector::apply_due(plant::Plant& plant, double t_walk) noexcept {
  for (std::size_t k = 0; k < faults_.size(); ++k)
    if (!applied_[k] && faults_[k].time <= t_walk + 1e-9) {
      inject(plant, faults_[k]);
      applied_[k] = true;
    }
}

}  // namespace hexplorer::sim
