// The lifecycle state machine of hal::LegHardwareComponent, driven through a scripted
// backend: transitions, refusals, error routing, DEACTIVATE requests, statistics.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hexplorer/hal/hal.hpp"

namespace hexplorer::hal {
namespace {

using namespace std::chrono_literals;

/// What the fake backend answers, and what it saw.
struct Script {
  CallbackReturn configure = CallbackReturn::kOk, cleanup = CallbackReturn::kOk,
                 activate = CallbackReturn::kOk, deactivate = CallbackReturn::kOk,
                 shutdown = CallbackReturn::kOk, error = CallbackReturn::kOk;
  ReturnType read = ReturnType::kOk, write = ReturnType::kOk;
  const char* reason = "";
  ManualClock* clock = nullptr;  ///< advanced by 3 µs in read, 2 µs in write
  int n_configure = 0, n_cleanup = 0, n_activate = 0, n_deactivate = 0, n_shutdown = 0,
      n_error = 0, n_read = 0, n_write = 0;
  LifecycleState error_previous = LifecycleState::kFinalized;
  std::string error_cause;
  std::string order;  ///< callback letters in call order
};

class FakeHardware final : public LegHardware {
 public:
  explicit FakeHardware(Script& s) : s_(s) {}
  const char* name() const noexcept override { return "fake leg"; }
  CallbackReturn on_configure(Reason& why) noexcept override { return answer(s_.configure, s_.n_configure, 'c', why); }
  CallbackReturn on_cleanup(Reason& why) noexcept override { return answer(s_.cleanup, s_.n_cleanup, 'u', why); }
  CallbackReturn on_activate(Reason& why) noexcept override { return answer(s_.activate, s_.n_activate, 'a', why); }
  CallbackReturn on_deactivate(Reason& why) noexcept override { return answer(s_.deactivate, s_.n_deactivate, 'd', why); }
  CallbackReturn on_shutdown(Reason& why) noexcept override { return answer(s_.shutdown, s_.n_shutdown, 's', why); }
  CallbackReturn on_error(LifecycleState previous, const Reason& cause, Reason& why) noexcept override {
    s_.error_previous = previous;
    s_.error_cause = std::string(cause.view());
    return answer(s_.error, s_.n_error, 'e', why);
  }
  ReturnType read(Time, Duration, LegSensors& sensors, Reason& why) noexcept override {
    ++s_.n_read;
    if (s_.clock) s_.clock->advance(3us);
    sensors.counts[0] = s_.n_read;
    if (s_.read != ReturnType::kOk) why.set(s_.reason);
    return s_.read;
  }
  ReturnType write(Time, Duration, const LegCommands&, Reason& why) noexcept override {
    ++s_.n_write;
    if (s_.clock) s_.clock->advance(2us);
    if (s_.write != ReturnType::kOk) why.set(s_.reason);
    return s_.write;
  }

 private:
  CallbackReturn answer(CallbackReturn r, int& n, char letter, Reason& why) {
    ++n;
    s_.order += letter;
    if (r != CallbackReturn::kOk) why.set(s_.reason);
    return r;
  }
  Script& s_;
};

std::unique_ptr<LegHardwareComponent> make(Script& s, const MonotonicClock* clock = nullptr) {
  return std::make_unique<LegHardwareComponent>(std::make_unique<FakeHardware>(s), clock);
}

bool contains(std::string_view hay, std::string_view needle) {
  return hay.find(needle) != std::string_view::npos;
}

TEST(HalLifecycle, HappyPathVisitsEveryPrimaryState) {
  Script s;
  auto c = make(s);
  EXPECT_EQ(c->state(), LifecycleState::kUnconfigured);
  EXPECT_EQ(c->configure(), LifecycleState::kInactive);
  EXPECT_EQ(c->activate(), LifecycleState::kActive);
  LegSensors in;
  EXPECT_EQ(c->read(Time(10ms), 10ms, in), ReturnType::kOk);
  EXPECT_EQ(in.counts[0], 1);
  EXPECT_EQ(c->write(Time(10ms), 10ms, LegCommands{}), ReturnType::kOk);
  EXPECT_EQ(c->deactivate(), LifecycleState::kInactive);
  EXPECT_EQ(c->activate(), LifecycleState::kActive);
  EXPECT_EQ(c->deactivate(), LifecycleState::kInactive);
  EXPECT_EQ(c->cleanup(), LifecycleState::kUnconfigured);
  EXPECT_EQ(c->shutdown(), LifecycleState::kFinalized);
  EXPECT_EQ(s.order, "cadadus");
  EXPECT_EQ(s.n_error, 0);
  c.reset();  // a finalized component does not shut down twice
  EXPECT_EQ(s.n_shutdown, 1);
}

TEST(HalLifecycle, ReadAndWriteAreRefusedUnlessActive) {
  Script s;
  auto c = make(s);
  LegSensors in;
  const LegCommands out;
  EXPECT_EQ(c->read(Time{}, 10ms, in), ReturnType::kError);  // UNCONFIGURED
  EXPECT_EQ(c->write(Time{}, 10ms, out), ReturnType::kError);
  EXPECT_TRUE(contains(c->last_error(), "write refused"));
  c->configure();
  EXPECT_EQ(c->read(Time{}, 10ms, in), ReturnType::kError);  // INACTIVE
  EXPECT_TRUE(contains(c->last_error(), "read refused"));
  c->shutdown();
  EXPECT_EQ(c->write(Time{}, 10ms, out), ReturnType::kError);  // FINALIZED
  EXPECT_EQ(s.n_read, 0);
  EXPECT_EQ(s.n_write, 0);
  EXPECT_EQ(s.n_error, 0);  // a refusal is not an error of the hardware
  EXPECT_EQ(c->statistics().refused, 4u);
  EXPECT_EQ(c->statistics().cycles, 0u);
  EXPECT_EQ(c->state(), LifecycleState::kFinalized);
}

TEST(HalLifecycle, InvalidTransitionsChangeNothing) {
  Script s;
  auto c = make(s);
  EXPECT_EQ(c->activate(), LifecycleState::kUnconfigured);
  EXPECT_TRUE(contains(c->last_error(), "activate: not allowed from UNCONFIGURED"));
  EXPECT_EQ(c->deactivate(), LifecycleState::kUnconfigured);
  EXPECT_EQ(c->cleanup(), LifecycleState::kUnconfigured);
  c->configure();
  EXPECT_EQ(c->configure(), LifecycleState::kInactive);
  EXPECT_EQ(c->deactivate(), LifecycleState::kInactive);
  c->activate();
  EXPECT_EQ(c->configure(), LifecycleState::kActive);
  EXPECT_EQ(c->cleanup(), LifecycleState::kActive);
  EXPECT_EQ(c->activate(), LifecycleState::kActive);
  EXPECT_EQ(s.order, "ca");
  c->shutdown();
  EXPECT_EQ(c->configure(), LifecycleState::kFinalized);
  EXPECT_EQ(c->shutdown(), LifecycleState::kFinalized);
  EXPECT_EQ(s.n_shutdown, 1);
}

TEST(HalLifecycle, BackendRefusesToStartWithAReason) {
  Script s;
  s.activate = CallbackReturn::kFailure;
  s.reason = "E-stop line active";
  auto c = make(s);
  c->configure();
  EXPECT_EQ(c->activate(), LifecycleState::kInactive);  // refused: stays where it was
  EXPECT_TRUE(contains(c->last_error(), "activate refused by fake leg: E-stop line active"))
      << c->last_error();
  EXPECT_EQ(s.n_error, 0);
  s.activate = CallbackReturn::kOk;  // released
  EXPECT_EQ(c->activate(), LifecycleState::kActive);
}

TEST(HalLifecycle, ConfigureRefusalStaysUnconfigured) {
  Script s;
  s.configure = CallbackReturn::kFailure;
  s.reason = "no such CAN interface";
  auto c = make(s);
  EXPECT_EQ(c->configure(), LifecycleState::kUnconfigured);
  EXPECT_TRUE(contains(c->last_error(), "no such CAN interface"));
  s.configure = CallbackReturn::kFailure;
  s.reason = "";
  c->configure();
  EXPECT_TRUE(contains(c->last_error(), "(no reason given)"));
}

TEST(HalLifecycle, CallbackErrorRoutesToOnError) {
  Script s;
  s.activate = CallbackReturn::kError;
  s.reason = "driver fault";
  auto c = make(s);
  c->configure();
  EXPECT_EQ(c->activate(), LifecycleState::kUnconfigured);  // on_error OK → UNCONFIGURED
  EXPECT_EQ(s.n_error, 1);
  EXPECT_EQ(s.error_previous, LifecycleState::kInactive);
  EXPECT_TRUE(contains(s.error_cause, "driver fault"));
  EXPECT_EQ(c->configure(), LifecycleState::kInactive);  // and may be configured again
}

TEST(HalLifecycle, ReadErrorRoutesToOnErrorAndLeavesActive) {
  Script s;
  auto c = make(s);
  c->configure();
  c->activate();
  LegSensors in;
  EXPECT_EQ(c->read(Time(10ms), 10ms, in), ReturnType::kOk);
  s.read = ReturnType::kError;
  s.reason = "hip encoder lost";
  EXPECT_EQ(c->read(Time(20ms), 10ms, in), ReturnType::kError);
  EXPECT_EQ(c->state(), LifecycleState::kUnconfigured);
  EXPECT_EQ(s.n_error, 1);
  EXPECT_EQ(s.error_previous, LifecycleState::kActive);
  EXPECT_TRUE(contains(s.error_cause, "read: hip encoder lost")) << s.error_cause;
  EXPECT_TRUE(contains(c->last_error(), "hip encoder lost"));
  EXPECT_EQ(c->statistics().read_errors, 1u);
  EXPECT_EQ(c->statistics().errors, 1u);
  // The loop's next call is refused, not passed to the broken backend.
  EXPECT_EQ(c->read(Time(30ms), 10ms, in), ReturnType::kError);
  EXPECT_EQ(s.n_read, 2);
}

TEST(HalLifecycle, WriteErrorWithFailedRecoveryFinalizes) {
  Script s;
  s.error = CallbackReturn::kError;
  auto c = make(s);
  c->configure();
  c->activate();
  s.write = ReturnType::kError;
  s.reason = "bus off";
  EXPECT_EQ(c->write(Time(10ms), 10ms, LegCommands{}), ReturnType::kError);
  EXPECT_EQ(c->state(), LifecycleState::kFinalized);
  EXPECT_EQ(c->statistics().write_errors, 1u);
  EXPECT_EQ(c->configure(), LifecycleState::kFinalized);
}

TEST(HalLifecycle, DeactivateRequestDeactivates) {
  Script s;
  auto c = make(s);
  c->configure();
  c->activate();
  s.write = ReturnType::kDeactivate;
  s.reason = "device unplugged";
  EXPECT_EQ(c->write(Time(10ms), 10ms, LegCommands{}), ReturnType::kDeactivate);
  EXPECT_EQ(c->state(), LifecycleState::kInactive);
  EXPECT_EQ(s.n_deactivate, 1);
  EXPECT_EQ(s.n_error, 0);
  EXPECT_EQ(c->statistics().deactivate_requests, 1u);
  // A DEACTIVATE whose on_deactivate errs ends in on_error.
  s.write = ReturnType::kOk;
  c->activate();
  s.read = ReturnType::kDeactivate;
  s.deactivate = CallbackReturn::kError;
  LegSensors in;
  EXPECT_EQ(c->read(Time(20ms), 10ms, in), ReturnType::kDeactivate);
  EXPECT_EQ(s.n_error, 1);
  EXPECT_EQ(c->state(), LifecycleState::kUnconfigured);
}

TEST(HalLifecycle, TimingStatistics) {
  Script s;
  ManualClock clock;
  s.clock = &clock;
  auto c = make(s, &clock);
  c->configure();
  c->activate();
  LegSensors in;
  Time t{};
  for (int k = 0; k < 100; ++k) {
    const Duration period = k == 50 ? 15ms : k == 70 ? 8ms : 10ms;
    t += period;
    ASSERT_EQ(c->read(t, period, in), ReturnType::kOk);
    ASSERT_EQ(c->write(t, period, LegCommands{}), ReturnType::kOk);
  }
  const TimingStatistics& st = c->statistics();
  EXPECT_EQ(st.cycles, 100u);
  EXPECT_EQ(st.writes, 100u);
  EXPECT_EQ(st.max_period, 15ms);
  EXPECT_EQ(st.min_period, 8ms);
  EXPECT_EQ(st.total_period, 1003ms);
  EXPECT_EQ(st.mean_period(), 10030us);
  EXPECT_EQ(st.last_read, t);
  EXPECT_EQ(st.max_read_duration, 3us);
  EXPECT_EQ(st.max_write_duration, 2us);
  c->reset_statistics();
  EXPECT_EQ(c->statistics().cycles, 0u);
}

TEST(HalLifecycle, ShutdownAndDestructionBrakeFirst) {
  Script s;
  {
    auto c = make(s);
    c->configure();
    c->activate();
  }  // destroyed while ACTIVE
  EXPECT_EQ(s.order, "cads");
  Script s2;
  auto c2 = make(s2);
  c2->configure();
  c2->activate();
  EXPECT_EQ(c2->shutdown(), LifecycleState::kFinalized);
  EXPECT_EQ(s2.order, "cads");
}

TEST(HalLifecycle, ReasonIsBoundedAndTerminated) {
  Reason r;
  EXPECT_TRUE(r.empty());
  const std::string big(1000, 'x');
  r.set(big);
  EXPECT_EQ(r.view().size(), Reason::kCapacity - 1);
  r.format("leg %d: %s", 3, "hip");
  EXPECT_EQ(r.view(), "leg 3: hip");
  r.format("%s", big.c_str());
  EXPECT_EQ(r.view().size(), Reason::kCapacity - 1);
}

TEST(HalLifecycle, ManualClockIsMonotonic) {
  ManualClock clock(Time(5s));
  clock.advance(-1s);
  EXPECT_EQ(clock.now(), Time(5s));
  clock.advance(10ms);
  clock.set(Time(1s));
  EXPECT_EQ(clock.now(), Time(5010ms));
  SteadyClock steady;
  const Time a = steady.now();
  EXPECT_LE(a, steady.now());
  EXPECT_DOUBLE_EQ(to_seconds(from_seconds(0.25)), 0.25);
}

}  // namespace
}  // namespace hexplorer::hal
