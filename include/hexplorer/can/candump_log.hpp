#pragma once
/// \file candump_log.hpp
/// The candump log format of can-utils (`candump -l`, read by `canplayer`, cantools,
/// SavvyCAN): one frame a line,
///
///     (1700000000.123456) can0 123#0011
///
/// timestamp in seconds with exactly six decimals, interface name, 3-digit hexadecimal
/// standard identifier, '#', the payload as 0..8 bytes of two hex digits.  Only what this
/// protocol puts on the bus is accepted: classic 2.0A data frames.  Extended identifiers
/// (8 hex digits), remote frames (`#R`), CAN FD (`##`), error frames and the `_` DLC
/// suffix are rejected with a reason; empty lines are skipped.
///
/// Not real-time: the reader allocates (this is the hexplorer::can library, src/can/).
/// Errors are "file:line: reason" (line 1-based).
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "hexplorer/can/frame.hpp"

namespace hexplorer::can {

struct LogRecord {
  std::int64_t seconds = 0;        ///< timestamp, whole seconds (UNIX time in a capture)
  std::uint32_t microseconds = 0;  ///< 0..999999
  std::string interface = "can0";
  Frame frame;
};

/// Timestamp as double seconds (loses sub-µs precision only past 2^52 µs).
inline double timestamp(const LogRecord& r) noexcept {
  return static_cast<double>(r.seconds) + static_cast<double>(r.microseconds) * 1e-6;
}

/// The log line of `r` (no newline).  The identifier must be ≤ 0x7FF and dlc ≤ 8.
std::string format_candump_line(const LogRecord& r);

/// Parses one line; false with `why` (the reason, no location) on error.
bool parse_candump_line(std::string_view line, LogRecord& out, std::string* why);

struct CandumpReadResult {
  std::vector<LogRecord> records;
  std::string error;  ///< "file:line: reason", empty on success
  bool ok() const noexcept { return error.empty(); }
};

/// Reads every line of `in`; `name` is the file name the errors carry.  Stops at the
/// first bad line.
CandumpReadResult read_candump(std::istream& in, const std::string& name);
/// Reads a log file ("file: cannot open" when it cannot).
CandumpReadResult read_candump_file(const std::string& path);

/// Appends lines to a stream or file.
class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& out) : out_(&out) {}
  /// Writes one line; false (and `error()` says why) on a frame the format cannot carry
  /// or a failed stream.
  bool write(const LogRecord& r);
  const std::string& error() const noexcept { return error_; }
  std::size_t lines() const noexcept { return lines_; }

 private:
  std::ostream* out_;
  std::string error_;
  std::size_t lines_ = 0;
};

/// Writes `records` to `path` (truncating); false with "file: reason" in `error`.
bool write_candump_file(const std::string& path, const std::vector<LogRecord>& records, std::string* error);

}  // namespace hexplorer::can
