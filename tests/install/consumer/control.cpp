// hexplorer::control (header-only): a home command through the in-process transport.
#include <cstdio>
#include <memory>

#include "hexplorer/control/transport.hpp"

int main() {
  namespace c = hexplorer::control;
  auto tx = std::make_unique<c::InProcessTransport>();  // ≈ 70 KB: off the stack
  c::HomeCommandMsg sent{};
  sent.leg = 3;
  if (!c::send_message(*tx, c::kBrainEndpoint, c::leg_endpoint(3), sent)) return 1;
  c::HomeCommandMsg got{};
  if (!c::receive_message(*tx, c::leg_endpoint(3), got) || got.leg != 3) return 1;
  std::printf("control ok: leg %d got its home command\n", got.leg);
  return 0;
}
