#include "hexplorer/sim/live_input.hpp"

#include "hexplorer/sim/command_limits.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace hexplorer::sim {

namespace {

/// Waits up to 100 ms for `fd` to be readable; false when `stop` was set meanwhile.
bool wait_readable(int fd, const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    pollfd p{fd, POLLIN, 0};
    const int n = ::poll(&p, 1, 100);
    if (n > 0) return true;
    if (n < 0 && errno != EINTR) return true;  // let the read report it
  }
  return false;
}

}  // namespace

LineKind parse_input_line(std::string_view line, gait::BodyInputs& out, std::string* why) {
  if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\n'; };
  double v[4] = {0, 0, 0, 0};
  int n = 0;
  std::size_t p = 0;
  while (p < line.size()) {
    while (p < line.size() && is_sep(line[p])) ++p;
    if (p >= line.size()) break;
    std::size_t e = p;
    while (e < line.size() && !is_sep(line[e])) ++e;
    const std::string_view word = line.substr(p, e - p);
    if (n == 0 && (word == "quit" || word == "q")) return LineKind::kQuit;
    if (n == 4) {
      if (why) *why = "more than 4 numbers (vx vz wy [heave])";
      return LineKind::kError;
    }
    const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), v[n]);
    if (ec != std::errc{} || ptr != word.data() + word.size() || !std::isfinite(v[n])) {
      if (why) *why = "not a number: '" + std::string(word) + "'";
      return LineKind::kError;
    }
    ++n;
    p = e;
  }
  if (n == 0) return LineKind::kEmpty;
  if (n < 3) {
    if (why) *why = "expected vx vz wy [heave], got " + std::to_string(n) + " number" + (n == 1 ? "" : "s");
    return LineKind::kError;
  }
  const gait::BodyInputs cmd{v[0], v[1], v[2], v[3]};
  if (std::string range = command_out_of_range(cmd); !range.empty()) {  // the physical range, as a commands file's
    if (why) *why = std::move(range);
    return LineKind::kError;
  }
  out = cmd;
  return LineKind::kCommand;
}

bool apply_joystick_event(const js_event& e, const JoystickMap& map, JoystickState& st) {
  if ((e.type & ~JS_EVENT_INIT) != JS_EVENT_AXIS || e.number >= st.axes.size()) return false;
  st.axes[e.number] = e.value;
  return std::find(map.axis.begin(), map.axis.end(), static_cast<int>(e.number)) != map.axis.end();
}

gait::BodyInputs joystick_inputs(const JoystickMap& map, const JoystickState& st) {
  double v[4] = {0, 0, 0, 0};
  for (std::size_t k = 0; k < 4; ++k) {
    const int a = map.axis[k];
    if (a < 0 || a >= static_cast<int>(st.axes.size())) continue;
    const int raw = st.axes[static_cast<std::size_t>(a)];
    if (std::abs(raw) < map.dead_zone) continue;
    v[k] = map.full[k] * static_cast<double>(raw) / 32767.0;
  }
  return gait::BodyInputs{v[0], v[1], v[2], v[3]};
}

int run_line_reader(int fd, const char* name, InputMailbox& box, const std::atomic<bool>& stop,
                    std::atomic<bool>& done, std::FILE* err, const char* program) {
  std::string pending;
  int line_no = 0, published = 0;
  char buf[512];
  auto handle = [&](std::string_view line) -> bool {
    ++line_no;
    gait::BodyInputs in;
    std::string why;
    switch (parse_input_line(line, in, &why)) {
      case LineKind::kCommand: box.publish(in); ++published; return true;
      case LineKind::kQuit: return false;
      case LineKind::kError: std::fprintf(err, "%s: %s:%d: %s (ignored)\n", program, name, line_no, why.c_str()); return true;
      case LineKind::kEmpty: return true;
    }
    return true;
  };
  while (wait_readable(fd, stop)) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {  // end of file (or an error): the last line, then done
      if (!pending.empty()) handle(pending);
      break;
    }
    pending.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = pending.find('\n')) != std::string::npos) {
      const bool go_on = handle(std::string_view(pending).substr(0, nl));
      pending.erase(0, nl + 1);
      if (!go_on) {
        done = true;
        return published;
      }
    }
  }
  done = true;
  return published;
}

int run_joystick_reader(int fd, const JoystickMap& map, InputMailbox& box, const std::atomic<bool>& stop) {
  JoystickState st;
  int published = 0;
  js_event e{};
  std::size_t have = 0;
  while (wait_readable(fd, stop)) {
    const ssize_t n = ::read(fd, reinterpret_cast<char*>(&e) + have, sizeof e - have);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    have += static_cast<std::size_t>(n);
    if (have < sizeof e) continue;
    have = 0;
    if (apply_joystick_event(e, map, st)) {
      box.publish(joystick_inputs(map, st));
      ++published;
    }
  }
  return published;
}

}  // namespace hexplorer::sim
