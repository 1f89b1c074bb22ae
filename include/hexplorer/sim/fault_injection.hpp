#pragma once
/// \file fault_injection.hpp
/// Faults injected into a simulated robot at given walk times (`--inject-fault T:LEG:KIND`),
/// for the backends that run the nodes on the plant's drive models (plant, Bullet):
///  hip-encoder   the hip encoder's count freezes (Plant::inject_encoder_stuck, hip)
///  screw-encoder the inner screw L1's encoder freezes
///  l2-encoder    the outer screw L2's encoder freezes
///  estop         the leg's E-stop switch is pressed (held)
///  estop-wire    the leg's E-stop wire breaks (reads as pressed: fail-safe)
///  silent        every message the leg SENDS is dropped by the transport from T on (its
///                board's CAN transmitter dead): it still receives, so it obeys the halt;
///                the brain halts on "leg silent" after two unanswered gait rounds.
/// A fault halts the robot through the nodes' own logic (nothing here halts it): the leg
/// detects it, reports it, the brain orders the safe halt, every leg brakes.
#include <array>
#include <string>
#include <vector>

#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "hexplorer/plant/plant.hpp"

namespace hexplorer::sim {

enum class PlantFaultKind { kHipEncoder, kScrewEncoder, kL2Encoder, kEStop, kEStopWire, kSilent };

const char* plant_fault_kind_name(PlantFaultKind k);

struct PlantFault {
  double time = 0.0;  ///< seconds after the walk starts (≥ 0)
  LegNumber leg = LegNumber(1);
  PlantFaultKind kind = PlantFaultKind::kHipEncoder;
};

/// Parses "T:LEG:KIND" (T seconds ≥ 0 after the walk starts, LEG 1..6, KIND one of
/// hip-encoder, screw-encoder, l2-encoder, estop, estop-wire, silent); false with a
/// message naming the offending part.
bool parse_plant_fault(const std::string& text, PlantFault& out, std::string* why);

/// The faults as the report's JSON array: [{"time":T,"leg":L,"kind":"K"}, ...].
std::string plant_faults_json(const std::vector<PlantFault>& faults);

/// A run's fault schedule on one plant and one in-process transport.  `apply_due` and the
/// transport's drop filter are real-time safe; `init` is not.  Keep it at one address
/// while attached (the transport's filter points at it).
class FaultInjector {
 public:
  /// The schedule; false with `why` when a fault's time is < 0.
  bool init(const std::vector<PlantFault>& faults, std::string* why);
  /// Installs the silent-leg drop filter on `tx`: from a `silent` fault on, every message
  /// that leg sends is dropped.
  void attach(control::InProcessTransport& tx) noexcept;
  /// Injects `f` now (ignores f.time).
  void inject(plant::Plant& plant, const PlantFault& f) noexcept;
  /// Injects each fault not injected yet with T ≤ `t_walk` (the walk time at the END of the
  /// step about to run: a fault at T is in place for the sensors read at that step).
  void apply_due(plant::Plant& plant, double t_walk) noexcept;
  const std::vector<PlantFault>& faults() const noexcept { return faults_; }

 private:
  static bool drop(const control::Message& m, control::Endpoint to, void* self) noexcept;

  std::vector<PlantFault> faults_;
  std::vector<bool> applied_;
  std::array<bool, 7> silent_{};  ///< by endpoint
};

}  // namespace hexplorer::sim
