#pragma once
// hexplorer-tables: the run matrix — which runs make docs/results.md.  Every distinct input
// of the thesis's Tables 4.3–4.7 × the three temporal margins × the two foothold methods,
// each five gait cycles from standing on the kinematic simulation, with the gait
// diagnostics gathered along the way.
#include <array>
#include <cstddef>
#include <string>

#include "hexplorer/gait/brain.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/sim/walk_metrics.hpp"

namespace hexplorer::tables_app {

using gait::FootholdMethod;
using gait::MarginMethod;

constexpr double kCycles = 5.0;        // φ − φ0 ≥ 5 ends a run

/// The four distinct inputs of Tables 4.3–4.7 (4.3 and 4.6 share one).
struct Input {
  const char* key;
  gait::BodyInputs I;
  const char* label;
};
inline const std::array<Input, 4> kInputs = {{
    {"rot", {0.0, 0.0, 0.15, 0.0}, "v_x = 0, v_z = 0, ω_y = 0.15 rad/s"},
    {"little", {-0.01, -0.01, 0.05, 0.0}, "v_x = −0.01 m/s, v_z = −0.01 m/s, ω_y = 0.05 rad/s"},
    {"trans", {0.02, 0.0, 0.0, 0.0}, "v_x = 0.02 m/s, v_z = 0, ω_y = 0"},
    {"rottrans", {-0.01, -0.01, 0.15, 0.0}, "v_x = −0.01 m/s, v_z = −0.01 m/s, ω_y = 0.15 rad/s"},
}};

constexpr std::array<MarginMethod, 3> kMargins = {MarginMethod::kFirstOrder, MarginMethod::kQuadratic,
                                                  MarginMethod::kExact};
constexpr std::array<FootholdMethod, 2> kFootholds = {FootholdMethod::kCircle, FootholdMethod::kMargin};

/// Per-leg gait diagnostics of one run.
struct LegDiag {
  int boundary_phases = 0;   ///< support phases ended by the leg reaching its CWV boundary
  long limiting_ticks = 0;   ///< gait ticks at which this leg set the phase rate (min τ_i)
  int strokes = 0;           ///< completed support strokes (touch-down seen, then lift-off)
  double stroke_sum = 0.0;   ///< sum of their chord lengths in {L_i} [m]
  std::array<int, 4> exit_edge{};  ///< lift-offs nearest: radial θ3_max, outer, radial θ3_min, inner
};

struct RunResult {
  sim::WalkMetrics m;
  sim::Halt halt;
  double min_scale = 1.0;    ///< smallest brain input scale during the run
  double final_scale = 1.0;  ///< the scale at the end (filter settled)
  double final_beta = 1.0;   ///< β at the end
  long ticks = 0;
  double drag_m = 0.0;       ///< largest move of a foot on the ground in one control tick [m]
  double drag_t = 0.0;       ///< when
  int drag_leg = 0;
  int jumps = 0;             ///< gait ticks at which a support leg was at its boundary
  double jump_phi = 0.0;     ///< φ advanced on those ticks [cycles]
  std::array<LegDiag, 6> legs{};
};

/// Every run: [input (kInputs)][margin (kMargins)][foothold (kFootholds)].
using RunMatrix = std::array<std::array<std::array<RunResult, 2>, 3>, 4>;

/// One run of `raw` from standing until φ − φ0 ≥ kCycles; false with `why` if the
/// simulation cannot start.
bool run_case(const RobotModel& robot, const gait::BodyInputs& raw, MarginMethod margin,
              FootholdMethod foothold, RunResult& out, std::string* why);

/// All 4 inputs × 3 margins × 2 footholds; false with `why` at the first run that fails, or
/// ("interrupted") once a signal asked to stop (cli/stop_signals.hpp).
bool run_matrix(const RobotModel& robot, RunMatrix& R, std::string* why);

/// The name of a margin method in the document ("first-order", "quadratic", "exact").
const char* margin_title(MarginMethod m);

}  // namespace hexplorer::tables_app
