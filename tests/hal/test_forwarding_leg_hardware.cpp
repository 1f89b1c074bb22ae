// hal::ForwardingLegHardware (hal/forwarding_leg_hardware.hpp) passes every LegHardware call
// to its inner backend — arguments in, results and reasons out — and a subclass that
// overrides one call still forwards the others.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "hexplorer/hal/forwarding_leg_hardware.hpp"

namespace {

using namespace hexplorer::hal;

/// An inner backend that records each call and answers with a result of its own, so a call
/// answered by the base's default (kOk, no reason) is told from a forwarded one.
class Recorder final : public LegHardware {
 public:
  std::vector<std::string> calls;
  const char* name() const noexcept override { return "recorder"; }
  CallbackReturn on_configure(Reason& why) noexcept override { return answer("configure", why); }
  CallbackReturn on_cleanup(Reason& why) noexcept override { return answer("cleanup", why); }
  CallbackReturn on_activate(Reason& why) noexcept override { return answer("activate", why); }
  CallbackReturn on_deactivate(Reason& why) noexcept override { return answer("deactivate", why); }
  CallbackReturn on_shutdown(Reason& why) noexcept override { return answer("shutdown", why); }
  CallbackReturn on_error(LifecycleState previous, const Reason& cause, Reason& why) noexcept override {
    push(std::string("error from ") + to_string(previous) + ": " + cause.c_str());
    why.set("error handled");
    return CallbackReturn::kError;
  }
  ReturnType read(Time time, Duration period, LegSensors& sensors, Reason& why) noexcept override {
    push("read " + std::to_string(time.time_since_epoch().count()) + " " + std::to_string(period.count()));
    sensors.counts[1] = 42;
    why.set("read done");
    return ReturnType::kDeactivate;
  }
  ReturnType write(Time time, Duration period, const LegCommands& commands, Reason& why) noexcept override {
    push("write " + std::to_string(time.time_since_epoch().count()) + " " + std::to_string(period.count()) + " " +
         std::to_string(commands.pwm[2]));
    why.set("write done");
    return ReturnType::kError;
  }

 private:
  void push(std::string s) noexcept {
    try {
      calls.push_back(std::move(s));
    } catch (...) {
    }
  }
  CallbackReturn answer(const char* what, Reason& why) noexcept {
    push(what);
    why.set(what);
    return CallbackReturn::kFailure;
  }
};

class Forwarder final : public ForwardingLegHardware {
 public:
  explicit Forwarder(LegHardware& inner) : ForwardingLegHardware(inner) {}
};

/// Overrides `read` only: the sample is the inner's plus one count on L1.
class Adder final : public ForwardingLegHardware {
 public:
  explicit Adder(LegHardware& inner) : ForwardingLegHardware(inner) {}
  ReturnType read(Time time, Duration period, LegSensors& sensors, Reason& why) noexcept override {
    const ReturnType r = ForwardingLegHardware::read(time, period, sensors, why);
    sensors.counts[0] += 1;
    return r;
  }
};

TEST(ForwardingLegHardware, EveryCallReachesTheInnerBackendWithItsArgumentsAndResults) {
  Recorder inner;
  Forwarder f(inner);
  LegHardware& hw = f;
  EXPECT_STREQ(hw.name(), "recorder");
  const auto lifecycle = [&](CallbackReturn (LegHardware::*call)(Reason&), const char* what) {
    Reason why;
    EXPECT_EQ((hw.*call)(why), CallbackReturn::kFailure) << what;
    EXPECT_STREQ(why.c_str(), what);
  };
  lifecycle(&LegHardware::on_configure, "configure");
  lifecycle(&LegHardware::on_cleanup, "cleanup");
  lifecycle(&LegHardware::on_activate, "activate");
  lifecycle(&LegHardware::on_deactivate, "deactivate");
  lifecycle(&LegHardware::on_shutdown, "shutdown");
  Reason cause, why;
  cause.set("encoder dead");
  EXPECT_EQ(hw.on_error(LifecycleState::kActive, cause, why), CallbackReturn::kError);
  EXPECT_STREQ(why.c_str(), "error handled");
  LegSensors sensors;
  EXPECT_EQ(hw.read(Time(Duration(7)), Duration(10), sensors, why), ReturnType::kDeactivate);
  EXPECT_EQ(sensors.counts[1], 42);
  EXPECT_STREQ(why.c_str(), "read done");
  LegCommands commands;
  commands.pwm[2] = 0.5;
  EXPECT_EQ(hw.write(Time(Duration(8)), Duration(11), commands, why), ReturnType::kError);
  EXPECT_STREQ(why.c_str(), "write done");
  EXPECT_EQ(inner.calls, (std::vector<std::string>{"configure", "cleanup", "activate", "deactivate", "shutdown",
                                                   "error from ACTIVE: encoder dead", "read 7 10",
                                                   "write 8 11 0.500000"}));
}

TEST(ForwardingLegHardware, AnOverriddenCallWrapsTheInnerOneAndTheOthersStillForward) {
  Recorder inner;
  Adder a(inner);
  LegHardware& hw = a;
  LegSensors sensors;
  Reason why;
  EXPECT_EQ(hw.read(Time(Duration(1)), Duration(2), sensors, why), ReturnType::kDeactivate);
  EXPECT_EQ(sensors.counts[0], 1);
  EXPECT_EQ(sensors.counts[1], 42);
  EXPECT_EQ(hw.on_activate(why), CallbackReturn::kFailure);
  EXPECT_EQ(inner.calls, (std::vector<std::string>{"read 1 2", "activate"}));
}

}  // namespace
