#pragma once
/// \file realtime_loop.hpp
/// The real-time loop of the robot binary and the leg-board emulator (after ros2_control's
/// ros2_control_node.cpp): lock memory, SCHED_FIFO when permitted, then wake on absolute
/// CLOCK_MONOTONIC deadlines (clock_nanosleep TIMER_ABSTIME, so the period does not drift
/// with the work done in it) and keep the period jitter for a p50/p99/max report on exit.
///
/// `PeriodicLoop::wait` is real-time safe (no allocation: the sample buffer is sized in the
/// constructor; samples past its end are counted, not kept).  `enter_realtime` and
/// `JitterReport` are set-up and report code.
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "hexplorer/cli/stop_signals.hpp"

namespace hexplorer::apps {

struct RealtimeSetup {
  bool memory_locked = false;
  bool sched_fifo = false;
  std::string notes;  ///< what was not permitted, for the log
};

/// mlockall(MCL_CURRENT | MCL_FUTURE) and SCHED_FIFO at `priority` for the calling thread;
/// either may be refused (no CAP_IPC_LOCK / CAP_SYS_NICE): the loop then runs without it
/// and `notes` says so.
inline RealtimeSetup enter_realtime(int priority) {
  RealtimeSetup r;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) r.memory_locked = true;
  else r.notes += std::string("mlockall: ") + std::strerror(errno) + "; ";
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) r.sched_fifo = true;
  else r.notes += std::string("SCHED_FIFO ") + std::to_string(priority) + ": " + std::strerror(errno) + "; ";
  return r;
}

inline std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct JitterReport {
  double p50_us = 0, p99_us = 0, max_us = 0;  ///< |measured period − nominal|
  double latency_p50_us = 0, latency_p99_us = 0, latency_max_us = 0;  ///< wake-up after the deadline
  std::uint64_t periods = 0, overruns = 0;
};

class PeriodicLoop {
 public:
  PeriodicLoop(std::int64_t period_ns, std::size_t max_samples) : period_(period_ns) {
    jitter_.reserve(max_samples);
    latency_.reserve(max_samples);
  }

  void start() noexcept {
    next_ = monotonic_ns();
    last_wake_ = 0;
  }

  /// Sleeps until the next deadline.  A deadline already missed by a whole period is
  /// skipped (counted as an overrun), so the loop never runs a burst of late ticks.
  void wait() noexcept {
    next_ += period_;
    const std::int64_t before = monotonic_ns();
    if (before > next_ + period_) {
      ++overruns_;
      next_ = before;
    }
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(next_ / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(next_ % 1'000'000'000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !cli::StopSignals::requested()) {
    }
    const std::int64_t woke = monotonic_ns();
    if (last_wake_ != 0) {
      ++periods_;
      if (jitter_.size() < jitter_.capacity()) {
        jitter_.push_back(static_cast<float>(std::abs((woke - last_wake_) - period_)));
        latency_.push_back(static_cast<float>(woke - next_));
      }
    }
    last_wake_ = woke;
  }

  /// A new period from the next deadline on (the time-scaled bring-up of the tests).
  void set_period(std::int64_t period_ns) noexcept { period_ = period_ns; }
  /// Forgets the samples so far (keeps the buffer): the report covers what follows.
  void reset_statistics() noexcept {
    jitter_.clear();
    latency_.clear();
    periods_ = overruns_ = 0;
    last_wake_ = 0;
  }

  JitterReport report() const {
    JitterReport r;
    r.periods = periods_;
    r.overruns = overruns_;
    auto stats = [](std::vector<float> v, double& p50, double& p99, double& max) {
      if (v.empty()) return;
      std::sort(v.begin(), v.end());
      p50 = 1e-3 * static_cast<double>(v[v.size() / 2]);
      p99 = 1e-3 * static_cast<double>(v[std::min(v.size() - 1, v.size() * 99 / 100)]);
      max = 1e-3 * static_cast<double>(v.back());
    };
    stats(jitter_, r.p50_us, r.p99_us, r.max_us);
    stats(latency_, r.latency_p50_us, r.latency_p99_us, r.latency_max_us);
    return r;
  }

 private:
  std::int64_t period_;
  std::int64_t next_ = 0, last_wake_ = 0;
  std::uint64_t periods_ = 0, overruns_ = 0;
  std::vector<float> jitter_, latency_;  ///< [ns]
};

}  // namespace hexplorer::apps
