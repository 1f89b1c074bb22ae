// libFuzzer target: the CAN frame decoder (include/hexplorer/can/protocol.hpp).
// Input: 2 bytes of identifier (masked to 11 bits), 1 byte of DLC (any value: lengths
// above 8 must be refused, not read past), then up to 8 payload bytes.
// Properties checked on every input (a violation aborts, which libFuzzer reports):
//  - decode_values never reads outside the frame and reports a status, never crashes;
//  - a frame it accepts re-encodes (encode_values of the decoded values) to a frame that
//    decodes to the same values, bit for bit (angles: the same direction);
//  - every typed decoder agrees with decode_values on acceptance.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hexplorer/can/protocol.hpp"

namespace can = hexplorer::can;

namespace {
template <typename T>
bool typed_ok(const can::Frame& f) {
  T m{};
  return can::decode(f, m) == can::Status::kOk;
}
bool any_typed_ok(const can::Frame& f) {
  return typed_ok<can::EStop>(f) || typed_ok<can::Fault>(f) || typed_ok<can::ModeChange>(f) ||
         typed_ok<can::GaitInput>(f) || typed_ok<can::GaitPhase>(f) || typed_ok<can::GaitAux>(f) ||
         typed_ok<can::PhaseEstimate>(f) || typed_ok<can::SendUpdate>(f) || typed_ok<can::LegJoints>(f) ||
         typed_ok<can::LegFoot>(f) || typed_ok<can::HomeCommand>(f) || typed_ok<can::HomeResult>(f) ||
         typed_ok<can::HomeCounts>(f) || typed_ok<can::JointRun>(f) || typed_ok<can::IoCommand>(f) || typed_ok<can::IoCounts>(f) ||
         typed_ok<can::IoState>(f) || typed_ok<can::Heartbeat>(f);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  can::Frame f;
  f.id = static_cast<std::uint16_t>((data[0] | (data[1] << 8)) & can::kMaxStandardId);
  f.dlc = data[2];
  const std::size_t n = size - 3 < can::kMaxDlc ? size - 3 : can::kMaxDlc;
  std::memcpy(f.data.data(), data + 3, n);

  const can::MessageSpec* spec = nullptr;
  std::uint8_t node = 0;
  double v[can::kMaxSignals];
  const can::Status s = can::decode_values(f, spec, node, v);
  const bool typed = any_typed_ok(f);
  if ((s == can::Status::kOk) != typed) std::abort();  // the typed layer disagrees
  if (s != can::Status::kOk) return 0;
  if (spec == nullptr || f.dlc > can::kMaxDlc) std::abort();  // accepted a frame it cannot have read

  can::Frame g;
  if (can::encode_values(*spec, node, v, g) != can::Status::kOk) std::abort();
  const can::MessageSpec* spec2 = nullptr;
  std::uint8_t node2 = 0;
  double w[can::kMaxSignals];
  if (can::decode_values(g, spec2, node2, w) != can::Status::kOk) std::abort();
  if (spec2 != spec || node2 != node) std::abort();
  for (std::uint8_t i = 0; i < spec->num_signals; ++i) {
    if (spec->signals[i].kind == can::SignalKind::kAngle) {
      // An angle field holds ±3.2768 rad and the encoder wraps to [−π, π): a raw value past
      // π decodes to the same direction the re-encoded one does (the fuzzer's first find),
      // to within the half step the wrapped value is rounded to.
      const double d = std::remainder(v[i] - w[i], 2.0 * 3.14159265358979323846);
      if (!(std::abs(d) <= 0.5 * spec->signals[i].factor + 1e-12)) std::abort();
    } else if (std::memcmp(&v[i], &w[i], sizeof(double)) != 0) {
      std::abort();  // not a fixed point
    }
  }
  return 0;
}
