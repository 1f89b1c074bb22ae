#pragma once
/// \file calib_record.hpp
/// Recording the calibration logs from a simulated robot (hexplorer::calib, calib/record.cpp;
/// `hexplorer-sim --record-log`, docs/calibration.md).  What a good log looks like, made
/// by the same code the tests use, so every fit is exercised end to end.
///
///  - Open-loop joint runs (thesis §5.2.1): `OpenLoopRun` is the run program as a state
///    machine that a 100 Hz loop drives on any backend — give it the count read this tick,
///    apply the duty it returns until the next.  For each duty level: forward until
///    `distance` is covered (or `timeout`), a pause, back the same way, a pause; a
///    re-centring move when a slow level left the joint off-centre.
///  - Geometry runs: poses drawn in the true joint box, the readings the robot would report
///    after homing with the description it believes (quantized to its encoders), and the
///    foot measured externally in {L} (the true FK, with Gaussian noise and gross outliers,
///    as a touch probe or motion capture gives it).
///  - `perturb_leg`: a "true" leg that differs from the nominal one by bounded length errors
///    and encoder zero offsets (the ranges shift: the switches are where they are).
///
/// Not real-time (allocates); deterministic for a given generator state.
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hexplorer/calib/geometry_fit.hpp"
#include "hexplorer/calib/logs.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::plant {
class Plant;
}

namespace hexplorer::calib {

/// An open-loop run program (§5.2.1).
struct OpenLoopProgram {
  std::vector<double> levels;  ///< |duty| levels in (0, 1], each run forward then back
  double distance = 0.01;      ///< travel per run [m] (screws) or [rad] (hip)
  double timeout = 4.0;        ///< longest run [s] (a level inside the dead zone never moves)
  double pause = 0.3;          ///< at rest between runs [s]
  double recentre_duty = 0.6;  ///< duty of the re-centring move
  double recentre_after = 0.3; ///< re-centre when off the start by this × distance
  double dt = 0.01;            ///< tick [s]
};

/// The program the tests and `hexplorer-sim --record-log` use: 13 levels 0.04..1.0, 10 mm
/// per screw run, 0.25 rad per hip run.  About 60 s of running per joint.
OpenLoopProgram default_open_loop_program(control::Joint joint);

/// One joint's open-loop run, driven one tick at a time.
class OpenLoopRun {
 public:
  /// `counts_per_unit` of the joint's encoder (robot description); `leg` 1..6.
  OpenLoopRun(OpenLoopProgram program, double counts_per_unit, int leg, control::Joint joint);

  /// The count read at time `t` [s]; returns the duty to apply until the next tick (0 when
  /// done).  Records one sample per call until done.
  double step(double t, std::int64_t count);
  bool done() const noexcept { return done_; }
  const std::vector<JointRunSample>& samples() const noexcept { return samples_; }

 private:
  enum class Stage { kHold, kRun };
  struct Segment {
    Stage stage = Stage::kHold;
    double duty = 0.0;
    double distance = 0.0;
    double duration = 0.0;  ///< hold time, or the run's timeout
    bool recentre_check = false;  ///< after this hold, re-centre if off the start
  };
  void start(double t, double x);

  OpenLoopProgram program_;
  double cpu_;
  int leg_;
  control::Joint joint_;
  std::vector<Segment> plan_;
  std::size_t next_ = 0;
  Segment seg_;
  double seg_t0_ = 0.0, seg_x0_ = 0.0;
  bool have_start_ = false, done_ = false, in_segment_ = false;
  double x_mid_ = 0.0;
  std::vector<JointRunSample> samples_;
};

/// Runs `program` on joint `joint` of plant leg slot `slot` at the program's tick,
/// from the plant's current time and pose, brakes released and the E-stop latch reset; the
/// other joints are left unpowered.  Put the plant on its stand first (`set_on_stand`) for
/// unloaded maps.  Returns the samples (legs numbered `slot.number()`).
std::vector<JointRunSample> record_open_loop(plant::Plant& plant, LegSlot slot, control::Joint joint,
                                             const OpenLoopProgram& program);

/// A geometry-run recording: how many poses, and how the external measurement errs.
struct GeometryRunSpec {
  int samples = 2000;
  double noise = 1e-4;              ///< per-axis Gaussian σ of the foot measurement [m]
  double outlier_fraction = 0.01;   ///< gross errors (a slipped probe, a swapped marker)
  double outlier_min = 5e-3, outlier_max = 20e-3;  ///< their magnitude [m]
  bool move_hip = true, move_L2 = true;            ///< false: a log that cannot observe all
  double dt = 0.1;                  ///< time between poses [s]
  /// The first pose is the home pose (every joint at its homing switch: the readings are
  /// exactly the believed home, L1_min, L2_min, θ3_max), as a log of a homed robot starts.
  bool include_home = true;
};

/// A geometry run of leg `leg_no` whose true mechanism is `truth` and which the robot
/// believes is `believed` (its readings are homed with `believed`: L1, L2 read their
/// minimum at the under-travel switches, θ3 its maximum at the over-travel switch).
/// Poses that do not assemble are drawn again.
std::vector<GeometrySample> record_geometry_run(const LegModel& believed, const LegModel& truth, int leg_no,
                                                std::mt19937_64& rng, const GeometryRunSpec& spec = {});

/// How far a true leg may differ from its description.
struct Perturbation {
  double max_length = 2e-3;                          ///< each of R1..R7, uniform ± [m]
  std::array<double, 3> max_counts{80.0, 80.0, 5.0};  ///< zero offsets {L1, L2, hip}, uniform ± [counts]
};

/// A true leg: `nominal` with R1..R7 changed and the joint ranges shifted by zero offsets
/// drawn within `p`; `delta` (if given) receives the changes (R1..R7 [m], dL1, dL2 [m], dθ3
/// [rad]: true joint = reading + offset).  Draws again until the leg assembles at home
/// (at most 100 tries; nullopt after that).
std::optional<LegModel> perturb_leg(const LegModel& nominal, std::mt19937_64& rng, const Perturbation& p = {},
                                    GeometryParams* delta = nullptr);

}  // namespace hexplorer::calib
