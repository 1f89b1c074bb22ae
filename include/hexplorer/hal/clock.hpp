#pragma once
/// \file clock.hpp
/// Time for the hardware abstraction layer: a monotonic clock interface and the time and
/// duration types every HAL call takes (std::chrono, integer nanoseconds).
///
/// `hal::Time` is a point on the HAL's own monotonic time line (`HalClock`), whose epoch is
/// whatever the clock that produced it chose (boot for `SteadyClock`, zero for
/// `ManualClock`).  Only differences and order are meaningful.  Real-time safe: every
/// function here is noexcept and allocates nothing.
#include <chrono>
#include <cstdint>

namespace hexplorer::hal {

/// The tag clock of the HAL time line: integer nanoseconds, steady.  It has no `now()` of
/// its own; a `MonotonicClock` implementation supplies the readings.
struct HalClock {
  using rep = std::int64_t;
  using period = std::nano;
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<HalClock, duration>;
  static constexpr bool is_steady = true;
};

using Duration = std::chrono::nanoseconds;  ///< every HAL period and interval
using Time = HalClock::time_point;          ///< every HAL timestamp

/// Seconds of a duration as a double (for physics and controllers).
constexpr double to_seconds(Duration d) noexcept {
  return std::chrono::duration<double>(d).count();
}
/// The duration nearest to `s` seconds.
constexpr Duration from_seconds(double s) noexcept {
  return std::chrono::round<Duration>(std::chrono::duration<double>(s));
}
/// Seconds since the epoch of the HAL time line.
constexpr double to_seconds(Time t) noexcept { return to_seconds(t.time_since_epoch()); }

/// A monotonic clock: readings never decrease.  Real-time safe: `now()` must not block,
/// allocate or throw.
class MonotonicClock {
 public:
  virtual ~MonotonicClock() = default;
  virtual Time now() const noexcept = 0;

 protected:
  MonotonicClock() = default;
  MonotonicClock(const MonotonicClock&) = default;
  MonotonicClock& operator=(const MonotonicClock&) = default;
};

/// The machine's monotonic clock (`std::chrono::steady_clock`, CLOCK_MONOTONIC on Linux).
class SteadyClock final : public MonotonicClock {
 public:
  Time now() const noexcept override {
    return Time(std::chrono::duration_cast<Duration>(
        std::chrono::steady_clock::now().time_since_epoch()));
  }
};

/// A clock that moves only when told: simulation in lock-step, faster than real time, and
/// tests.  Starts at `start` (default: the epoch).
class ManualClock final : public MonotonicClock {
 public:
  explicit ManualClock(Time start = Time{}) noexcept : now_(start) {}
  Time now() const noexcept override { return now_; }
  /// Moves the clock forward by `d`; a negative `d` is ignored (the clock is monotonic).
  void advance(Duration d) noexcept {
    if (d > Duration::zero()) now_ += d;
  }
  /// Sets the clock to `t` if that is not earlier than now.
  void set(Time t) noexcept {
    if (t > now_) now_ = t;
  }

 private:
  Time now_;
};

}  // namespace hexplorer::hal
