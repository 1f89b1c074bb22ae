#pragma once
/// \file run.hpp
/// `Run`: a `Simulation` run as hexplorer-sim and the Python binding run it, so the same
/// options and commands give the same telemetry and report.  One sink takes every row: the
/// rows at the telemetry rate (the bring-up's included) go to the `telemetry` hook, the
/// walk's rows (t ≥ 0) to the metrics, the kept rows (plots) and the `walk` hook.  The loop
/// runs gait ticks to the end time, to `cycles` gait cycles, until a halt (the nodes run on
/// braked for `after_halt` where the backend runs after one), or until the `stop` hook says
/// so; it counts the ticks at which the brain scaled the command to the gait's limit.  The
/// report is walk_metrics.hpp's with the run's options, the backend's fields, the telemetry
/// rate, the interruption and the command scaling.
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/sim/backends.hpp"
#include "hexplorer/sim/command_schedule.hpp"
#include "hexplorer/sim/run_options.hpp"
#include "hexplorer/sim/simulation.hpp"
#include "hexplorer/sim/walk_metrics.hpp"

namespace hexplorer::sim {

/// The gait ticks at which the brain scaled the command down to the gait's limit
/// (BrainState::input_scale < 1: β would have fallen below β_min, eq. 3.12).
struct CommandScaling {
  long ticks = 0;
  double first_t = std::numeric_limits<double>::quiet_NaN();
  double first_scale = 1.0;
  double min_scale = 1.0;

  void add(double t, double scale);
};

/// A run ended early by a signal: the report's "interrupted", "interrupted_at", "interrupted_by".
struct Interruption {
  bool interrupted = false;
  double at = 0.0;  ///< [s] on the walk's time line
  std::string by;   ///< the signal's name
};

class Run {
 public:
  struct Hooks {
    TelemetrySink telemetry;        ///< the rows at the telemetry rate (empty: none)
    TelemetrySink walk;             ///< the walk's rows, t ≥ 0 (empty: none)
    std::function<bool()> stop;     ///< asked before every gait tick: true ends the run (empty: never)
    std::function<void()> on_tick;  ///< after every gait tick of `run` (progress; empty: none)
  };

  /// The run of the backend `o.backend` names among `backends`, made from `o`
  /// (backends.hpp: the backend's gait unless an option says otherwise); null with `why`.
  /// `keep_rows`: keep the walk's rows (rows(): plots, frames by time).
  static std::unique_ptr<Run> make(const std::vector<Backend>& backends, const RobotModel& robot, const RunOptions& o,
                                   bool keep_rows, std::string* why);
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// The hooks the rows and gait ticks go to from here on.
  void set_hooks(Hooks hooks) { hooks_ = std::move(hooks); }

  /// The bring-up (Simulation::bring_up), then the walk's first row; true once walking.
  /// Idempotent: `gait_tick` and `run` call it.
  bool bring_up();
  /// One gait period with command `command`.
  void gait_tick(const gait::BodyInputs& command);
  /// Gait ticks with `schedule`'s command until `t_end` [s], `cycles` gait cycles (0: no
  /// limit), a halt (plus after_halt) or the stop hook.
  void run(const CommandSchedule& schedule, double t_end, int cycles);

  Simulation& simulation() { return *s_; }
  const Simulation& simulation() const { return *s_; }
  const RunOptions& options() const { return o_; }
  const std::vector<TelemetryRow>& rows() const { return rows_; }
  WalkMetrics metrics() const { return metrics_.result(); }
  /// The ticks scaled on six legs (to β_min of the gait's brain) and on five (to the
  /// five-leg floor, gait::kFiveLegDutyFactorFloor), each against its own limit.
  const CommandScaling& scaling() const { return scaling_; }
  const CommandScaling& five_leg_scaling() const { return five_leg_scaling_; }
  /// The gait's limit: β ≥ β_min (3.12) ⇔ √(v_x² + v_z²) + |ω_y| r_max ≤ U_max (1/β_min − 1) [m/s].
  double beta_min() const { return beta_min_; }  ///< the six-leg gait's β_min
  double speed_limit() const;
  double five_leg_speed_limit() const;

  /// The report (walk_metrics.hpp) with this run's fields, as JSON text.
  std::string report_json(const Interruption& interruption) const;
  /// The report written whole to `path` (cli::OutputFile); false with `why`.
  bool write_report(const std::string& path, const Interruption& interruption, std::string* why) const;
  /// The walk's plots (gait_plots.hpp) of the kept rows into `dir`; false with `why`.
  bool write_plots(const std::string& dir, std::string* why) const;

 private:
  Run(std::unique_ptr<Simulation> s, const RunOptions& o, const gait::GaitConfig& gait, bool keep_rows);
  void sink(const TelemetryRow& r);
  std::string report_fields(const Interruption& interruption) const;

  std::unique_ptr<Simulation> s_;
  RunOptions o_;
  gait::GaitConfig gait_;  ///< the gait the simulation was made with
  Hooks hooks_;
  TelemetrySink row_sink_;
  bool keep_rows_;
  long every_;
  bool brought_up_ = false, walk_started_ = false;
  std::vector<TelemetryRow> rows_;
  WalkMetricsAccumulator metrics_;
  CommandScaling scaling_;
  CommandScaling five_leg_scaling_;
  /// The six-leg gait's β_min and U_max, taken at the start: a backend's gait_models() are
  /// the five-leg ones once it walks on five.
  double beta_min_ = 0.5, u_max_ = 0.0;
};

}  // namespace hexplorer::sim
