#pragma once
// A leg backend that only watches: every read and write is counted per leg and stamped
// with a sequence number shared by the six legs and the test's hooks, and with the brain's
// tick count at the time — so a test sees in which order the robot runtime ran its parts.
// The sensors stand still (counts frozen, no switch ever closes, the E-stop clear): a node
// that homes drives toward a switch until its encoder watch faults it, which is all the
// runtime tests need.
// Allocation-free in read and write.
#include <array>
#include <cstdint>
#include <memory>

#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/hal/leg_hardware.hpp"
#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer::test {

struct ProbeLog {
  int sequence = 0;                       ///< the next stamp
  std::array<int, 6> reads{}, writes{};   ///< by slot
  std::array<int, 6> read_stamp{};        ///< `sequence` at the last read, by slot
  std::array<std::uint64_t, 6> brain_ticks_at_read{};
  const control::BrainNodeState* brain = nullptr;  ///< whose ticks to record (optional)
  int fail_configure_slot = -1;           ///< this slot's on_configure fails
};

class ProbeLeg final : public hal::LegHardware {
 public:
  ProbeLeg(ProbeLog& log, LegSlot slot) : log_(log), slot_(slot.index()) {}
  const char* name() const noexcept override { return "probe leg"; }
  hal::CallbackReturn on_configure(hal::Reason& why) noexcept override {
    if (static_cast<int>(slot_) != log_.fail_configure_slot) return hal::CallbackReturn::kOk;
    why.set("no bus");
    return hal::CallbackReturn::kFailure;
  }
  hal::ReturnType read(hal::Time t, hal::Duration, hal::LegSensors& s, hal::Reason&) noexcept override {
    s.stamp = t;
    s.estop_line = false;
    s.estop_latched = false;
    ++log_.reads[slot_];
    log_.read_stamp[slot_] = log_.sequence++;
    if (log_.brain != nullptr) log_.brain_ticks_at_read[slot_] = log_.brain->ticks;
    return hal::ReturnType::kOk;
  }
  hal::ReturnType write(hal::Time, hal::Duration, const hal::LegCommands&, hal::Reason&) noexcept override {
    ++log_.writes[slot_];
    return hal::ReturnType::kOk;
  }

 private:
  ProbeLog& log_;
  std::size_t slot_;
};

}  // namespace hexplorer::test
