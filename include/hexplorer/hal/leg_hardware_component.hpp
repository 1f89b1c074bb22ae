#pragma once
/// \file leg_hardware_component.hpp
/// `LegHardwareComponent`: the `final` framework class around one `LegHardware` backend
/// (ros2_control's `hardware_interface::System` / `HardwareComponent`).  It owns the
/// lifecycle state machine
///
///     UNCONFIGURED --configure--> INACTIVE --activate--> ACTIVE
///          ^   <----cleanup----     ^   <---deactivate---   |
///          |                                                |
///          +---- on_error OK <---- ERROR <---- ERROR from a callback, read or write
///                                   '--- on_error not OK ---> FINALIZED <-- shutdown (any)
///
/// refuses `read`/`write` unless ACTIVE (they return `ReturnType::kError` without calling
/// the backend and count a refusal), routes every ERROR to the backend's `on_error`, honours
/// a backend's DEACTIVATE request, and keeps timing statistics.
///
/// Real-time safety: `read`, `write` and `deactivate` allocate nothing, lock nothing and
/// throw nothing; they are what the 100 Hz loop calls.  `configure`, `activate`, `cleanup`
/// and `shutdown` run the backend's non-real-time callbacks.  Not thread-safe: one thread
/// drives one component (each leg node owns its own).
///
/// A leg node's loop:
///
///     hal::LegHardwareComponent leg(std::make_unique<plant::PlantLegHardware>(plant, i));
///     if (leg.configure() != LifecycleState::kInactive ||
///         leg.activate() != LifecycleState::kActive) log(leg.last_error());
///     for (Time t = clock.now();; t += 10ms) {            // absolute deadlines
///       if (leg.read(t, 10ms, sensors) != ReturnType::kOk) break;   // → leg fault
///       commands = controller.update(sensors);
///       if (leg.write(t, 10ms, commands) != ReturnType::kOk) break;
///       sleep_until(t + 10ms);
///     }
#include <cstdint>
#include <memory>
#include <string_view>
#include <utility>

#include "hexplorer/hal/leg_hardware.hpp"

namespace hexplorer::hal {

/// Timing and error statistics of a component (cumulative until `reset_statistics`).
struct TimingStatistics {
  std::uint64_t cycles = 0;        ///< successful reads (one per control cycle)
  std::uint64_t writes = 0;        ///< successful writes
  Duration max_period = Duration::zero();  ///< largest `period` passed to a successful read
  Duration min_period = Duration::max();   ///< smallest; `Duration::max()` before any cycle
  Duration total_period = Duration::zero();
  Time last_read{};                ///< `time` of the last successful read
  /// Longest execution of the backend's read / write, measured with the clock given to
  /// the component (zero without one).
  Duration max_read_duration = Duration::zero();
  Duration max_write_duration = Duration::zero();
  std::uint64_t read_errors = 0;   ///< reads that returned ERROR
  std::uint64_t write_errors = 0;  ///< writes that returned ERROR
  std::uint64_t deactivate_requests = 0;  ///< reads/writes that returned DEACTIVATE
  std::uint64_t refused = 0;       ///< reads/writes refused because the state was not ACTIVE
  std::uint64_t errors = 0;        ///< times `on_error` ran

  /// Mean period of the successful reads [s-resolution Duration]; zero before any cycle.
  Duration mean_period() const noexcept {
    return cycles ? total_period / static_cast<std::int64_t>(cycles) : Duration::zero();
  }
};

class LegHardwareComponent final {
 public:
  /// Takes ownership of `hardware` (must not be null).  `clock`, if given, times the
  /// backend's read/write for the statistics; it must outlive the component.
  explicit LegHardwareComponent(std::unique_ptr<LegHardware> hardware,
                                const MonotonicClock* clock = nullptr) noexcept
      : hw_(std::move(hardware)), clock_(clock) {}

  LegHardwareComponent(const LegHardwareComponent&) = delete;
  LegHardwareComponent& operator=(const LegHardwareComponent&) = delete;

  /// Shuts the backend down (deactivating it first when ACTIVE, so the motors are braked).
  ~LegHardwareComponent() {
    if (hw_ && state_ != LifecycleState::kFinalized) shutdown();
  }

  LifecycleState state() const noexcept { return state_; }
  bool is_active() const noexcept { return state_ == LifecycleState::kActive; }
  const char* name() const noexcept { return hw_ ? hw_->name() : "(no hardware)"; }
  /// The last error or refusal: an invalid transition, a backend's reason, a refused read.
  std::string_view last_error() const noexcept { return last_error_.view(); }
  const TimingStatistics& statistics() const noexcept { return stats_; }
  void reset_statistics() noexcept { stats_ = TimingStatistics{}; }
  /// The backend, for backend-specific set-up before `configure` (not for the loop).
  LegHardware* hardware() const noexcept { return hw_.get(); }

  // ------------------------------------------------------------------ transitions
  // Each returns the state after the transition.  A transition not allowed from the current
  // state changes nothing and explains itself in `last_error()`.

  /// UNCONFIGURED → INACTIVE.
  LifecycleState configure() noexcept {
    return transition("configure", LifecycleState::kUnconfigured, LifecycleState::kInactive,
                      &LegHardware::on_configure);
  }
  /// INACTIVE → UNCONFIGURED.
  LifecycleState cleanup() noexcept {
    return transition("cleanup", LifecycleState::kInactive, LifecycleState::kUnconfigured,
                      &LegHardware::on_cleanup);
  }
  /// INACTIVE → ACTIVE.
  LifecycleState activate() noexcept {
    return transition("activate", LifecycleState::kInactive, LifecycleState::kActive,
                      &LegHardware::on_activate);
  }
  /// ACTIVE → INACTIVE.  Real-time safe.
  LifecycleState deactivate() noexcept {
    return transition("deactivate", LifecycleState::kActive, LifecycleState::kInactive,
                      &LegHardware::on_deactivate);
  }
  /// UNCONFIGURED / INACTIVE / ACTIVE → FINALIZED (ACTIVE is deactivated first).
  LifecycleState shutdown() noexcept {
    if (!hw_) return invalid("shutdown", "no hardware");
    if (state_ == LifecycleState::kFinalized || state_ == LifecycleState::kError)
      return invalid("shutdown", to_string(state_));
    if (state_ == LifecycleState::kActive) {
      deactivate();  // brake first; a refusal does not stop the shutdown
      if (state_ == LifecycleState::kFinalized) return state_;
    }
    scratch_.clear();
    const CallbackReturn r = hw_->on_shutdown(scratch_);
    if (r == CallbackReturn::kOk) {
      state_ = LifecycleState::kFinalized;
    } else if (r == CallbackReturn::kFailure) {
      record("shutdown refused: ");
    } else {
      record("shutdown failed: ");
      handle_error(state_);
    }
    return state_;
  }

  // ------------------------------------------------------------------ the loop

  /// Reads the leg's sensors at `time`; `period` is the time since the previous cycle.
  /// Real-time safe.  Not ACTIVE: refused (kError, the backend is not called, the state
  /// is unchanged).  Backend ERROR: `on_error` runs and the component leaves ACTIVE.
  /// Backend DEACTIVATE: the component deactivates.
  ReturnType read(Time time, Duration period, LegSensors& sensors) noexcept {
    if (state_ != LifecycleState::kActive) return refuse("read refused: not ACTIVE");
    scratch_.clear();
    const Time t0 = clock_ ? clock_->now() : Time{};
    const ReturnType r = hw_->read(time, period, sensors, scratch_);
    if (clock_) {
      const Duration d = clock_->now() - t0;
      if (d > stats_.max_read_duration) stats_.max_read_duration = d;
    }
    if (r == ReturnType::kOk) {
      ++stats_.cycles;
      if (period > stats_.max_period) stats_.max_period = period;
      if (period < stats_.min_period) stats_.min_period = period;
      stats_.total_period += period;
      stats_.last_read = time;
      return r;
    }
    if (r == ReturnType::kError) ++stats_.read_errors;
    after_failed_cycle(r, "read: ");
    return r;
  }

  /// Hands `commands` to the leg from `time` on.  Real-time safe; refusals and errors as
  /// for `read`.
  ReturnType write(Time time, Duration period, const LegCommands& commands) noexcept {
    if (state_ != LifecycleState::kActive) return refuse("write refused: not ACTIVE");
    scratch_.clear();
    const Time t0 = clock_ ? clock_->now() : Time{};
    const ReturnType r = hw_->write(time, period, commands, scratch_);
    if (clock_) {
      const Duration d = clock_->now() - t0;
      if (d > stats_.max_write_duration) stats_.max_write_duration = d;
    }
    if (r == ReturnType::kOk) {
      ++stats_.writes;
      return r;
    }
    if (r == ReturnType::kError) ++stats_.write_errors;
    after_failed_cycle(r, "write: ");
    return r;
  }

 private:
  using Callback = CallbackReturn (LegHardware::*)(Reason&) noexcept;

  LifecycleState transition(const char* what, LifecycleState from, LifecycleState to,
                            Callback cb) noexcept {
    if (!hw_) return invalid(what, "no hardware");
    if (state_ != from) return invalid(what, to_string(state_));
    scratch_.clear();
    const CallbackReturn r = (hw_.get()->*cb)(scratch_);
    if (r == CallbackReturn::kOk) {
      state_ = to;
    } else if (r == CallbackReturn::kFailure) {
      prefix_.format("%s refused by %s: ", what, hw_->name());
      record(prefix_.c_str());
    } else {
      prefix_.format("%s failed in %s: ", what, hw_->name());
      record(prefix_.c_str());
      handle_error(from);
    }
    return state_;
  }

  void after_failed_cycle(ReturnType r, const char* what) noexcept {
    record(what);
    if (r == ReturnType::kDeactivate) {
      ++stats_.deactivate_requests;
      // The backend asked for it: deactivate (an ERROR from on_deactivate routes on).
      deactivate();
    } else {
      handle_error(LifecycleState::kActive);
    }
  }

  void handle_error(LifecycleState previous) noexcept {
    ++stats_.errors;
    state_ = LifecycleState::kError;
    scratch_.clear();
    const CallbackReturn r = hw_->on_error(previous, last_error_, scratch_);
    state_ = r == CallbackReturn::kOk ? LifecycleState::kUnconfigured : LifecycleState::kFinalized;
  }

  LifecycleState invalid(const char* what, const char* state) noexcept {
    last_error_.format("%s: not allowed from %s", what, state);
    return state_;
  }

  ReturnType refuse(const char* msg) noexcept {
    ++stats_.refused;
    last_error_.set(msg);
    return ReturnType::kError;
  }

  /// last_error_ = prefix + the backend's reason (or "(no reason given)").
  void record(const char* prefix) noexcept {
    last_error_.format("%s%s", prefix, scratch_.empty() ? "(no reason given)" : scratch_.c_str());
  }

  std::unique_ptr<LegHardware> hw_;
  const MonotonicClock* clock_ = nullptr;
  LifecycleState state_ = LifecycleState::kUnconfigured;
  TimingStatistics stats_;
  Reason last_error_;
  Reason scratch_;  ///< the backend writes its reason here
  Reason prefix_;
};

}  // namespace hexplorer::hal
