#pragma once
/// \file run_options.hpp
/// `RunOptions`: the options that shape a run of a `Simulation` as hexplorer-sim and the
/// Python binding run it — the backend, the gait's methods and overrides, the seed, faults,
/// world and start, the telemetry rate and what happens after a halt.  Each front end fills
/// it from its own input (the app's command line, the binding's keyword arguments) and checks
/// the ranges there; backends.hpp makes the simulation from it, run.hpp runs it.
#include <cstdint>
#include <string>
#include <vector>

#include "hexplorer/control/leg_fault_policy.hpp"
#include "hexplorer/sim/fault_injection.hpp"
#include "hexplorer/sim/world.hpp"

namespace hexplorer::sim {

/// The control rate of every backend [Hz]: one telemetry row per control tick (SPEC §2).
inline constexpr int kControlRateHz = 100;

struct RunOptions {
  std::string backend = "bullet";
  std::string margin = "exact", foothold = "margin";  ///< gait::parse_margin_method, parse_foothold_method
  double cwv_scale = 0.95;
  /// gait::GaitConfig::step_height [m]; 0: the backend's (Bullet: physics_gait_config's
  /// 35 mm; the others: GaitConfig's 40 mm)
  double step_height = 0.0;
  /// The transfer's shape, "stages" or "overlapped"; "": the backend's (Bullet: overlapped,
  /// the others: the thesis's stages)
  std::string transfer;
  bool signed_period = false, no_homing_telemetry = false;
  std::uint64_t seed = 1;
  double u_max = 0.0;       ///< plant, Bullet [m/s]; 0: the backend's (Bullet 0.05, plant 0.025)
  double after_halt = 0.5;  ///< [s] the nodes run on braked after a halt (backends that run after one)
  int telemetry_rate = kControlRateHz;  ///< telemetry rows per second [Hz], a divisor of kControlRateHz
  std::vector<PlantFault> faults;
  control::LegFaultPolicy on_leg_fault = control::LegFaultPolicy::kWalkOn;
  WorldOptions world;
  Start start = Start::kBringUp;
};

}  // namespace hexplorer::sim
