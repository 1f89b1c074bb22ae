#pragma once
/// \file leg_fault_policy.hpp
/// What the brain does when one leg faults (`--on-leg-fault`, docs/gait.md "Walking on five
/// legs"): halt every leg (the safe halt, brain_node.hpp), or — when the fault leaves the
/// leg able to lift (its screws work: a dead hip encoder or hip motor, the hip braked) —
/// park that leg and walk on five.  A fault that leaves the leg unable to lift (a screw, the
/// E-stop, a silent board) halts under either policy.
#include <cstdint>
#include <string_view>

namespace hexplorer::control {

enum class LegFaultPolicy : std::uint8_t { kHalt = 0, kWalkOn = 1 };

constexpr const char* to_string(LegFaultPolicy p) noexcept {
  return p == LegFaultPolicy::kHalt ? "halt" : "walk-on";
}

/// Parses "halt" or "walk-on"; false (out untouched) otherwise.
constexpr bool parse_leg_fault_policy(std::string_view s, LegFaultPolicy& out) noexcept {
  if (s == "halt") out = LegFaultPolicy::kHalt;
  else if (s == "walk-on") out = LegFaultPolicy::kWalkOn;
  else return false;
  return true;
}

}  // namespace hexplorer::control
