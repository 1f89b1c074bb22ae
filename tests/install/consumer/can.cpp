// hexplorer::can: a home-result frame encoded, written as a candump line, parsed back and
// decoded (the codec is header-only, the candump reader and writer compiled).
#include <cstdio>
#include <string>

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/protocol.hpp"

int main() {
  namespace can = hexplorer::can;
  can::HomeResult sent;
  sent.leg = 4;
  sent.ok = true;
  sent.duration = 12.5;
  can::LogRecord rec;
  rec.seconds = 1700000000;
  if (can::encode(sent, rec.frame) != can::Status::kOk) return 1;
  const std::string line = can::format_candump_line(rec);
  can::LogRecord back;
  std::string why;
  if (!can::parse_candump_line(line, back, &why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
  }
  can::HomeResult got;
  if (can::decode(back.frame, got) != can::Status::kOk || got.leg != 4 || !got.ok) return 1;
  std::printf("can ok: %s -> leg %d homed in %.1f s\n", line.c_str(), got.leg, got.duration);
  return 0;
}
