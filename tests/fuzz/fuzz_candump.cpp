// libFuzzer target: the candump log reader (src/can/candump_log.cpp).
// Input: arbitrary text, read as a whole log and line by line.  Properties:
//  - no crash, no exception escapes (the reader reports errors as `file:line: reason`);
//  - a log it accepts formats back (format_candump_line) to lines it parses to the same
//    records (identifier, length, payload, timestamp, interface).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include "hexplorer/can/candump_log.hpp"

namespace can = hexplorer::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  const can::CandumpReadResult r = can::read_candump(in, "fuzz.log");
  if (!r.ok()) return 0;
  for (const can::LogRecord& rec : r.records) {
    const std::string line = can::format_candump_line(rec);
    can::LogRecord back;
    std::string why;
    if (!can::parse_candump_line(line, back, &why)) std::abort();
    if (back.seconds != rec.seconds || back.microseconds != rec.microseconds ||
        back.interface != rec.interface || !(back.frame == rec.frame))
      std::abort();
  }
  return 0;
}
