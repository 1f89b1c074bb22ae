// BM_CanEncodeDecode: one gait round's traffic through the header-only codec
// (can/protocol.hpp) — what the bus-load table of docs/can-protocol.md counts for 100 ms:
// the brain's GAIT_INPUT + GAIT_PHASE + GAIT_AUX, six PHASE_EST, seven HEARTBEATs, and ten
// state rounds of SEND_UPDATE + six LEG_JOINTS + six LEG_FOOT: 146 frames, each encoded
// from its typed message and decoded back.  Items: frames.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "hexplorer/can/protocol.hpp"

namespace hexplorer {
namespace {

namespace can = hexplorer::can;

template <typename T>
void round_trip(const T& in, can::Frame& f, int& bad) {
  T out{};
  if (!can::ok(can::encode(in, f)) || can::decode(f, out) != can::Status::kOk) ++bad;
  benchmark::DoNotOptimize(out);
}

void BM_CanEncodeDecode(benchmark::State& state) {
  can::Frame f;
  int bad = 0;
  std::uint8_t tick = 0;
  for (auto _ : state) {
    ++tick;
    const double phi = 0.001 * tick;
    round_trip(can::GaitInput{tick, 0.01, 0.002, 0.05}, f, bad);
    round_trip(can::GaitPhase{tick, phi, 0.62, false}, f, bad);
    round_trip(can::GaitAux{tick, 0.2, 0.0, 0.1}, f, bad);
    for (std::uint8_t leg = 1; leg <= 6; ++leg) round_trip(can::PhaseEstimate{leg, tick, phi + 0.01, leg % 2 == 0}, f, bad);
    for (std::uint8_t node = 0; node <= 6; ++node) round_trip(can::Heartbeat{node, tick, 5, 0}, f, bad);
    for (int k = 0; k < 10; ++k) {
      round_trip(can::SendUpdate{tick, can::kAllLegsTarget}, f, bad);
      for (std::uint8_t leg = 1; leg <= 6; ++leg) {
        round_trip(can::LegJoints{leg, 0.051, 0.047, -0.2, 0.4}, f, bad);
        round_trip(can::LegFoot{leg, 0.12, -0.24, 0.01, tick, 64, true}, f, bad);
      }
    }
  }
  if (bad != 0) state.SkipWithError("a frame did not round-trip");
  state.SetItemsProcessed(state.iterations() * 146);
}
BENCHMARK(BM_CanEncodeDecode);

}  // namespace
}  // namespace hexplorer
