// The candump log reader and writer (include/hexplorer/can/candump_log.hpp).
#include "hexplorer/can/candump_log.hpp"

#include <charconv>
#include <fstream>
#include <istream>
#include <ostream>

namespace hexplorer::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) noexcept { return c == ' ' || c == '\t'; }

bool fail(std::string* why, const char* reason) {
  if (why != nullptr) *why = reason;
  return false;
}

}  // namespace

std::string format_candump_line(const LogRecord& r) {
  std::string s;
  s.reserve(64);
  s += '(';
  s += std::to_string(r.seconds);
  s += '.';
  char us[7];
  std::uint32_t v = r.microseconds % 1000000u;
  for (int i = 5; i >= 0; --i) {
    us[i] = static_cast<char>('0' + v % 10);
    v /= 10;
  }
  s.append(us, 6);
  s += ") ";
  s += r.interface;
  s += ' ';
  const unsigned id = r.frame.id & kMaxStandardId;
  s += kHex[(id >> 8) & 0xF];
  s += kHex[(id >> 4) & 0xF];
  s += kHex[id & 0xF];
  s += '#';
  const int n = r.frame.dlc > kMaxDlc ? kMaxDlc : r.frame.dlc;
  for (int i = 0; i < n; ++i) {
    const std::uint8_t b = r.frame.data[static_cast<std::size_t>(i)];
    s += kHex[b >> 4];
    s += kHex[b & 0xF];
  }
  return s;
}

bool parse_candump_line(std::string_view line, LogRecord& out, std::string* why) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || is_space(line.back())))
    line.remove_suffix(1);
  std::size_t p = 0;
  while (p < line.size() && is_space(line[p])) ++p;
  if (p >= line.size() || line[p] != '(') return fail(why, "expected '(' and a timestamp");
  ++p;
  const std::size_t close = line.find(')', p);
  if (close == std::string_view::npos) return fail(why, "timestamp: missing ')'");
  const std::string_view ts = line.substr(p, close - p);
  const std::size_t dot = ts.find('.');
  if (dot == std::string_view::npos || dot == 0) return fail(why, "timestamp: expected seconds.microseconds");
  const std::string_view secs = ts.substr(0, dot), frac = ts.substr(dot + 1);
  if (frac.size() != 6) return fail(why, "timestamp: expected exactly 6 digits after the point");
  LogRecord r;
  for (char c : secs)
    if (c < '0' || c > '9') return fail(why, "timestamp: seconds are not a decimal number");
  const auto [sp, se] = std::from_chars(secs.data(), secs.data() + secs.size(), r.seconds);
  if (se != std::errc{} || sp != secs.data() + secs.size()) return fail(why, "timestamp: seconds out of range");
  std::uint32_t us = 0;
  for (char c : frac) {
    if (c < '0' || c > '9') return fail(why, "timestamp: microseconds are not decimal digits");
    us = us * 10 + static_cast<std::uint32_t>(c - '0');
  }
  r.microseconds = us;
  p = close + 1;
  if (p >= line.size() || !is_space(line[p])) return fail(why, "expected a space after the timestamp");
  while (p < line.size() && is_space(line[p])) ++p;
  const std::size_t iface_end = [&] {
    std::size_t e = p;
    while (e < line.size() && !is_space(line[e])) ++e;
    return e;
  }();
  if (iface_end == p) return fail(why, "missing interface name");
  if (iface_end - p > 15) return fail(why, "interface name longer than 15 characters");
  r.interface.assign(line.substr(p, iface_end - p));
  p = iface_end;
  while (p < line.size() && is_space(line[p])) ++p;
  if (p >= line.size()) return fail(why, "missing frame (ID#DATA)");
  std::string_view frame = line.substr(p);
  for (char c : frame)
    if (is_space(c)) return fail(why, "unexpected text after the frame");
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) return fail(why, "frame: missing '#' between identifier and data");
  const std::string_view id = frame.substr(0, hash);
  std::string_view data = frame.substr(hash + 1);
  if (id.size() == 8) return fail(why, "extended (29-bit) identifier or error frame: the protocol is CAN 2.0A only");
  if (id.size() != 3) return fail(why, "identifier: expected 3 hex digits");
  unsigned idv = 0;
  for (char c : id) {
    const int h = hex_value(c);
    if (h < 0) return fail(why, "identifier: not a hex digit");
    idv = (idv << 4) | static_cast<unsigned>(h);
  }
  if (idv > kMaxStandardId) return fail(why, "identifier above 0x7FF");
  if (!data.empty() && data[0] == '#') return fail(why, "CAN FD frame ('##'): the protocol is classic CAN only");
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) return fail(why, "remote frame: not supported");
  if (data.find('_') != std::string_view::npos) return fail(why, "DLC suffix '_': not supported");
  std::string dots;
  if (data.find('.') != std::string_view::npos) {  // candump's "11.22.33" byte separators
    for (char c : data)
      if (c != '.') dots += c;
    data = dots;
  }
  if (data.size() % 2 != 0) return fail(why, "data: odd number of hex digits");
  if (data.size() > 2 * kMaxDlc) return fail(why, "data: more than 8 bytes");
  r.frame.id = static_cast<std::uint16_t>(idv);
  r.frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex_value(data[i]), lo = hex_value(data[i + 1]);
    if (hi < 0 || lo < 0) return fail(why, "data: not a hex digit");
    r.frame.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  out = std::move(r);
  return true;
}

CandumpReadResult read_candump(std::istream& in, const std::string& name) {
  CandumpReadResult result;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::string_view v = line;
    while (!v.empty() && (v.back() == '\r' || is_space(v.back()))) v.remove_suffix(1);
    if (v.empty()) continue;
    LogRecord r;
    std::string why;
    if (!parse_candump_line(v, r, &why)) {
      result.error = name + ":" + std::to_string(number) + ": " + why;
      return result;
    }
    result.records.push_back(std::move(r));
  }
  if (in.bad()) result.error = name + ":" + std::to_string(number) + ": read error";
  return result;
}

CandumpReadResult read_candump_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    CandumpReadResult r;
    r.error = path + ": cannot open";
    return r;
  }
  return read_candump(in, path);
}

bool CandumpWriter::write(const LogRecord& r) {
  if (r.frame.id > kMaxStandardId) {
    error_ = "identifier above 0x7FF";
    return false;
  }
  if (r.frame.dlc > kMaxDlc) {
    error_ = "DLC above 8";
    return false;
  }
  if (r.microseconds > 999999u) {
    error_ = "microseconds above 999999";
    return false;
  }
  if (r.seconds < 0) {
    error_ = "negative timestamp";
    return false;
  }
  if (r.interface.empty() || r.interface.size() > 15 ||
      r.interface.find_first_of(" \t\r\n") != std::string::npos) {
    error_ = "bad interface name";
    return false;
  }
  *out_ << format_candump_line(r) << '\n';
  if (!*out_) {
    error_ = "write failed";
    return false;
  }
  ++lines_;
  return true;
}

bool write_candump_file(const std::string& path, const std::vector<LogRecord>& records, std::string* error) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) {
    if (error != nullptr) *error = path + ": cannot open for writing";
    return false;
  }
  CandumpWriter w(out);
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!w.write(records[i])) {
      if (error != nullptr) *error = path + ":" + std::to_string(i + 1) + ": " + w.error();
      return false;
    }
  }
  out.flush();
  if (!out) {
    if (error != nullptr) *error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace hexplorer::can
