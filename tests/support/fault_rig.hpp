#pragma once
// What the fault tests on the node rig (node_fixture.hpp) share: every motor braked and the
// time it took, an emulated ground under the swimming legs, and the rig brought up walking
// and walking clean before the fault.
#include <array>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "node_fixture.hpp"
#include "sensor_hook.hpp"

namespace hexplorer::test {

/// Every motor of the rig braked.
inline bool all_braked(const Rig& rig) {
  for (LegSlot s : kLegSlots)
    if (!rig.plant->brake_engaged(s)) return false;
  return true;
}

/// Steps until every motor is braked; the time of that [s] (−1 if not within `seconds`).
inline double run_until_all_braked(Rig& rig, double seconds) {
  double t = -1;
  rig.run_until([&] {
    if (all_braked(rig)) t = rig.now();
    return t >= 0;
  }, seconds);
  return t;
}

/// The plant's sensors with an emulated ground: leg k's contact switch is closed while
/// `ground[k]` and the leg walks with its gait in support (the legs swim: no foot touches
/// anything).  `ground` must outlive the rig's hardware.
inline void emulate_ground(Rig& rig, const std::array<bool, 6>& ground) {
  rig.make_hardware = [&rig, &ground](plant::Plant& p, LegSlot slot) -> std::unique_ptr<hal::LegHardware> {
    return std::make_unique<SensorHook>(p, slot, [&rig, &ground](LegSlot k, hal::LegSensors& s) {
      const control::LegNodeState& st = rig.legs[k.index()]->state();
      s.foot_contact = ground[k.index()] && st.mode == control::LegMode::kWalking && st.gait.phase.support;
    });
  };
}

/// The leg configuration of a walk on the emulated ground: the defaults, expecting contact
/// (LegNodeConfig::expect_ground_contact).
inline control::LegNodeConfig expecting_ground() {
  control::LegNodeConfig lc;
  lc.expect_ground_contact = true;
  return lc;
}

/// The rig made with the leg configuration `lc` (its hardware as set) and brought up walking
/// at 1 cm/s; the failure names the init's reason or the halt.
inline ::testing::AssertionResult walking(Rig& rig, const control::LegNodeConfig& lc = {}) {
  std::string why;
  if (!rig.init({}, lc, &why)) return ::testing::AssertionFailure() << "init: " << why;
  if (!bring_up_walking(rig, 0.01))
    return ::testing::AssertionFailure() << "not walking after the bring-up: " << rig.runtime.halt_reason();
  return ::testing::AssertionSuccess();
}

/// The walking rig walks on for `seconds` without a halt; the failure names the halt.
inline ::testing::AssertionResult walks_on(Rig& rig, double seconds) {
  rig.run_until([&] { return rig.brain.mode != control::BrainMode::kWalking; }, seconds);
  if (rig.brain.mode != control::BrainMode::kWalking)
    return ::testing::AssertionFailure() << "halted within " << seconds << " s: " << rig.runtime.halt_reason();
  return ::testing::AssertionSuccess();
}

}  // namespace hexplorer::test
