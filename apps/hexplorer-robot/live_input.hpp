#pragma once
/// \file live_input.hpp
/// Live supervisory input I = {v_x, v_z, ω_y, heave} (eq. 3.1) for the robot binary: from
/// standard input (one command a line) or a Linux joystick (/dev/input/js*, the kernel
/// joystick API; the thesis drove the robot with a 4-axis joystick).  A reader thread
/// (not real-time) publishes each new command into an `InputMailbox`; the real-time loop
/// reads the latest one without locks or allocation (a sequence lock).
#include <linux/joystick.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "hexplorer/gait/support_velocity.hpp"

namespace hexplorer::apps {

/// One writer thread, any number of real-time readers: `read` never blocks, allocates or
/// locks; it retries a torn read a bounded number of times.
class InputMailbox {
 public:
  void publish(const gait::BodyInputs& in) noexcept {
    const std::uint32_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
    value_[0].store(in.vx, std::memory_order_relaxed);
    value_[1].store(in.vz, std::memory_order_relaxed);
    value_[2].store(in.wy, std::memory_order_relaxed);
    value_[3].store(in.heave, std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }
  /// The latest command; false (and `out` untouched) when none was published yet or every
  /// attempt overlapped a write.
  bool read(gait::BodyInputs& out) const noexcept {
    for (int attempt = 0; attempt < 8; ++attempt) {
      const std::uint32_t s0 = seq_.load(std::memory_order_acquire);
      if (s0 == 0) return false;
      if (s0 & 1u) continue;
      gait::BodyInputs v{value_[0].load(std::memory_order_relaxed), value_[1].load(std::memory_order_relaxed),
                         value_[2].load(std::memory_order_relaxed), value_[3].load(std::memory_order_relaxed)};
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s0) {
        out = v;
        return true;
      }
    }
    return false;
  }
  std::uint32_t updates() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  std::atomic<std::uint32_t> seq_{0};
  std::array<std::atomic<double>, 4> value_{};
};

/// What a line of standard input asks for.
enum class LineKind { kEmpty, kCommand, kQuit, kError };

/// Parses "vx vz wy [heave]" (SI units; spaces, tabs or commas between; '#' starts a
/// comment), or "quit".  kError with the reason in `why`.
inline LineKind parse_input_line(std::string_view line, gait::BodyInputs& out, std::string* why) {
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
  out = gait::BodyInputs{v[0], v[1], v[2], v[3]};
  return LineKind::kCommand;
}

/// Which joystick axis drives which input, and the input at full deflection.  Defaults: a
/// 4-axis stick — axis 1 (forward is negative on Linux) v_x, axis 0 v_z, axis 2 (twist)
/// ω_y, axis 3 (throttle) heave.
struct JoystickMap {
  std::array<int, 4> axis{1, 0, 2, 3};              ///< for vx, vz, wy, heave (−1: unused)
  std::array<double, 4> full{-0.02, 0.02, 0.1, 0.0};  ///< at value +32767 [m/s, m/s, rad/s, m]
  int dead_zone = 1500;                             ///< |value| below this reads 0
};

/// The joystick's axes as read so far.
struct JoystickState {
  std::array<std::int16_t, 16> axes{};
};

/// Applies one event; true when it changed an axis this map uses.
inline bool apply_joystick_event(const js_event& e, const JoystickMap& map, JoystickState& st) {
  if ((e.type & ~JS_EVENT_INIT) != JS_EVENT_AXIS || e.number >= st.axes.size()) return false;
  st.axes[e.number] = e.value;
  return std::find(map.axis.begin(), map.axis.end(), static_cast<int>(e.number)) != map.axis.end();
}

/// The input the axes ask for.
inline gait::BodyInputs joystick_inputs(const JoystickMap& map, const JoystickState& st) {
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

/// Waits up to 100 ms for `fd` to be readable; false when `stop` was set meanwhile.
inline bool wait_readable(int fd, const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    pollfd p{fd, POLLIN, 0};
    const int n = ::poll(&p, 1, 100);
    if (n > 0) return true;
    if (n < 0 && errno != EINTR) return true;  // let the read report it
  }
  return false;
}

/// The standard-input reader (its own thread): publishes each command line, reports a bad
/// line as "NAME:LINE: reason" on `err` and goes on; ends on "quit" or end of file (sets
/// `done`), or when `stop` is set.  Returns the number of commands published.
inline int run_line_reader(int fd, const char* name, InputMailbox& box, const std::atomic<bool>& stop,
                           std::atomic<bool>& done, std::FILE* err) {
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
      case LineKind::kError: std::fprintf(err, "hexplorer-robot: %s:%d: %s (ignored)\n", name, line_no, why.c_str()); return true;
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

/// The joystick reader (its own thread): reads js_event records from `fd` and publishes
/// the mapped input whenever a mapped axis moves; ends at end of file or when `stop` is
/// set.  Returns the number of inputs published.
inline int run_joystick_reader(int fd, const JoystickMap& map, InputMailbox& box, const std::atomic<bool>& stop) {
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

}  // namespace hexplorer::apps
