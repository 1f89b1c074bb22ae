#pragma once
/// \file live_input.hpp
/// Live supervisory input I = {v_x, v_z, ω_y, heave} (eq. 3.1) for the brain: from
/// standard input (one command a line) or a Linux joystick (/dev/input/js*, the kernel
/// joystick API; the thesis drove the robot with a 4-axis joystick).  A reader thread
/// (not real-time) publishes each new command into an `InputMailbox`; the real-time loop
/// reads the latest one without locks or allocation (a sequence lock).  The scripted
/// counterpart is command_schedule.hpp.
#include <linux/joystick.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "hexplorer/gait/support_velocity.hpp"

namespace hexplorer::sim {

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
/// comment), or "quit".  kError with the reason in `why`, also for a command outside the
/// physical range of command_limits.hpp.
LineKind parse_input_line(std::string_view line, gait::BodyInputs& out, std::string* why);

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
bool apply_joystick_event(const js_event& e, const JoystickMap& map, JoystickState& st);

/// The input the axes ask for.
gait::BodyInputs joystick_inputs(const JoystickMap& map, const JoystickState& st);

/// The standard-input reader (its own thread): publishes each command line, reports a bad
/// line as "PROGRAM: NAME:LINE: reason (ignored)" on `err` and goes on; ends on "quit" or
/// end of file (sets `done`), or when `stop` is set.  Returns the number of commands
/// published.
int run_line_reader(int fd, const char* name, InputMailbox& box, const std::atomic<bool>& stop,
                    std::atomic<bool>& done, std::FILE* err, const char* program);

/// The joystick reader (its own thread): reads js_event records from `fd` and publishes
/// the mapped input whenever a mapped axis moves; ends at end of file or when `stop` is
/// set.  Returns the number of inputs published.
int run_joystick_reader(int fd, const JoystickMap& map, InputMailbox& box, const std::atomic<bool>& stop);

}  // namespace hexplorer::sim
