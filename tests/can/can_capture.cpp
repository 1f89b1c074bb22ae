// Writes a candump log of our own frames — every message of the protocol from every node it
// has, at each signal's minimum and maximum, at its "not available" code, at random values
// in range, and one gait cycle of typed traffic — and beside it what OUR decoder reads from
// each frame, for check_with_cantools.py to compare with Python cantools and the DBC; and
// the protocol's cycle time of every message, for the DBC's GenMsgCycleTime.
//
//   can_capture OUT.log OUT.expected [OUT.cycles]
//
// OUT.expected: one line per frame, "<line> <DBC message name> <dlc> <signal>=<value> …"
// (values %.17g; "nan" for not available).  OUT.cycles: one line per DBC message,
// "<DBC message name> <identifier> <cycle time ms>" (cycle_time_ms of protocol.hpp; 0: on
// event).  Exit status 0 on success.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/protocol.hpp"

using namespace hexplorer::can;

namespace {

std::string dbc_name(const MessageSpec& m, int node) {
  if (m.last_node == m.first_node) return m.name;
  return std::string(m.name) + (node == 0 ? "_BRAIN" : "_LEG" + std::to_string(node));
}

struct Lcg {  // deterministic: the capture is the same on every run
  std::uint64_t state = 0x2545F4914F6CDD1DULL;
  double uniform() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  }
};

enum class Pick { kMin, kMax, kRandom, kNa };

double pick(const SignalSpec& s, Pick p, Lcg& rng) {
  if (s.kind == SignalKind::kFloat32) {
    switch (p) {
      case Pick::kMin: return -3.0e38;
      case Pick::kMax: return 3.0e38;
      case Pick::kNa: return 0.0;
      case Pick::kRandom: return static_cast<double>(static_cast<float>((rng.uniform() - 0.5) * 2000.0));
    }
  }
  if (s.kind == SignalKind::kEnum) {
    switch (p) {
      case Pick::kMin: return s.min;
      case Pick::kMax: return s.max;
      case Pick::kNa: return s.has_na ? static_cast<double>(raw_na(s)) : s.min;
      case Pick::kRandom: return s.min + std::floor(rng.uniform() * (s.max - s.min + 1));
    }
  }
  const double lo = static_cast<double>(raw_min(s)) * s.factor + s.offset;
  const double hi = static_cast<double>(raw_max(s)) * s.factor + s.offset;
  switch (p) {
    case Pick::kMin: return s.kind == SignalKind::kAngle ? -3.1415 : lo;
    case Pick::kMax: return s.kind == SignalKind::kAngle ? 3.1415 : hi;
    case Pick::kNa: return s.has_na ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    case Pick::kRandom: return lo + rng.uniform() * (hi - lo);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: %s OUT.log OUT.expected [OUT.cycles]\n", argv[0]);
    return 2;
  }
  if (argc == 4) {
    std::ofstream cycles(argv[3], std::ios::trunc);
    for (const MessageSpec& m : kMessages)
      for (int node = m.first_node; node <= m.last_node; ++node)
        cycles << dbc_name(m, node) << ' ' << can_id(m.message, static_cast<std::uint8_t>(node)) << ' '
               << cycle_time_ms(m) << '\n';
    if (!cycles) {
      std::fprintf(stderr, "can_capture: %s: write failed\n", argv[3]);
      return 1;
    }
  }
  std::vector<Frame> frames;
  Lcg rng;
  for (const MessageSpec& m : kMessages) {
    for (int node = m.first_node; node <= m.last_node; ++node) {
      for (Pick p : {Pick::kMin, Pick::kMax, Pick::kNa, Pick::kRandom, Pick::kRandom, Pick::kRandom}) {
        double v[kMaxSignals] = {};
        for (int i = 0; i < m.num_signals; ++i) v[i] = pick(m.signals[i], p, rng);
        Frame f;
        const Status s = encode_values(m, static_cast<std::uint8_t>(node), v, f);
        if (!ok(s)) {
          std::fprintf(stderr, "can_capture: %s: %s\n", dbc_name(m, node).c_str(), to_string(s));
          return 1;
        }
        frames.push_back(f);
      }
    }
  }
  // one gait cycle of typed traffic: broadcast, estimates, ten state updates
  Frame f;
  encode(GaitInput{1, 0.03, 0.01, 0.05}, f), frames.push_back(f);
  encode(GaitPhase{1, 12.345, 2.0 / 3.0, false}, f), frames.push_back(f);
  encode(GaitAux{1, std::atan2(0.01, 0.03), -0.0042, 0.1}, f), frames.push_back(f);
  for (std::uint8_t leg = 1; leg <= 6; ++leg)
    encode(PhaseEstimate{leg, 1, 12.345 + 0.001 * leg, leg % 2 == 0}, f), frames.push_back(f);
  for (std::uint8_t k = 0; k < 10; ++k) {
    encode(SendUpdate{k, kAllLegsTarget, static_cast<std::uint8_t>(0x3F & ~(1u << (k % 6)))}, f), frames.push_back(f);
    for (std::uint8_t leg = 1; leg <= 6; ++leg) {
      encode(LegJoints{leg, 0.07 + 0.0001 * k, 0.065, 0.1 * (leg - 3.5), std::fmod(0.1 * k + 0.17 * leg, 1.0)}, f);
      frames.push_back(f);
      encode(LegFoot{leg, 0.11, -0.245 + 0.001 * k, -0.02, k, 0x40, leg % 2 == 0}, f), frames.push_back(f);
    }
  }

  std::vector<LogRecord> log;
  std::ofstream expected(argv[2], std::ios::trunc);
  std::int64_t us = 0;
  for (std::size_t n = 0; n < frames.size(); ++n, us += 137) {
    LogRecord r;
    r.seconds = 1700000000 + us / 1000000;
    r.microseconds = static_cast<std::uint32_t>(us % 1000000);
    r.frame = frames[n];
    log.push_back(r);
    const MessageSpec* m = nullptr;
    std::uint8_t node = 0;
    double v[kMaxSignals];
    const Status s = decode_values(frames[n], m, node, v);
    if (s != Status::kOk) {
      std::fprintf(stderr, "can_capture: frame %zu does not decode: %s\n", n + 1, to_string(s));
      return 1;
    }
    char ts[32];
    std::snprintf(ts, sizeof ts, "%" PRId64 ".%06u", r.seconds, r.microseconds);
    expected << (n + 1) << ' ' << ts << ' ' << dbc_name(*m, node) << ' ' << int{m->dlc};
    for (int i = 0; i < m->num_signals; ++i) {
      char buf[64];
      if (std::isnan(v[i]))
        std::snprintf(buf, sizeof buf, "nan");
      else
        std::snprintf(buf, sizeof buf, "%.17g", v[i]);
      expected << ' ' << m->signals[i].name << '=' << buf;
    }
    expected << '\n';
  }
  if (!expected) {
    std::fprintf(stderr, "can_capture: %s: write failed\n", argv[2]);
    return 1;
  }
  std::string error;
  if (!write_candump_file(argv[1], log, &error)) {
    std::fprintf(stderr, "can_capture: %s\n", error.c_str());
    return 1;
  }
  std::printf("can_capture: %zu frames -> %s, %s\n", frames.size(), argv[1], argv[2]);
  return 0;
}
