#pragma once
/// \file calib_pwm.hpp
/// PWM → velocity calibration (hexplorer::calib, calib/pwm_fit.cpp; docs/calibration.md):
/// per joint, the piecewise-linear monotone feed-forward map of control/feedforward_map.hpp
/// (forward and reverse branches, each a dead-zone edge d₀ and `knots − 1` more knots at
/// duties d₀ + (1 − d₀) k/(knots − 1), speeds strictly increasing) fitted with Ceres and a
/// Huber loss, from open-loop joint runs (calib_logs.hpp).
///
/// The log is cut into segments of constant PWM (a row's PWM applies until the next row).
/// Two methods:
///  - kThesis (§5.2.1): each segment's mean velocity = distance / time over the whole
///    segment ("fixed distance at fixed PWM, time → average velocity"); the map is fitted
///    to these (|PWM|, |v̄|) points.  The start-up transient biases v̄ low by ≈ v τ / T.
///  - kTrace: every sample of every segment.  Within a segment starting at t_a the joint
///    follows first-order dynamics toward the map's velocity f(u):
///        x(t) = x_a + f s + (v_a − f) τ (1 − e^{−s/τ}),   s = t − t_a,
///    with τ one time constant per joint and (x_a, v_a) per segment (nuisance parameters,
///    so no error accumulates across segments).  The residual is the encoder position, so
///    transients, short segments and PWM staircases all inform the map; the thesis fit
///    initialises it.
/// Per-knot residuals: each segment's steady velocity (the mean after 4τ for kTrace, v̄ for
/// kThesis) against the map, weighted by the knot's linear-interpolation hat function: RMS
/// and support per knot.  Units: m/s for L1, L2 and rad/s for θ3; positions from counts via
/// the model's `counts_per_unit`.
///
/// Acceptance (docs/calibration.md): a map that does not fit is refused, each failed check
/// with its measured value and bound in the error: every knot needs data (`min_knot_support`),
/// no knot may be faster than the drive (`speed_margin` × its no-load speed), and the RMS of
/// the observations against the map must be below the nominal linear map's and at most
/// `max_rms_fraction` of the no-load speed.
///
/// Not real-time: allocates, runs an optimiser.  No function here throws.
#include <array>
#include <string>
#include <vector>

#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/calib/logs.hpp"
#include "hexplorer/calib/feedforward_file.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::calib {

enum class PwmFitMethod { kThesis, kTrace };

struct PwmFitOptions {
  PwmFitMethod method = PwmFitMethod::kTrace;
  int knots = 6;                 ///< knots per branch, dead-zone edge included: 2..16
  double loss_scale = 0.01;      ///< Huber scale of the velocity residuals, × the joint's max_speed
  double position_loss_counts = 4.0;  ///< Huber scale of the trace residuals [counts]
  double smoothing = 0.02;       ///< weight of the second-difference prior on knot speeds
  int min_segment_rows = 4;      ///< shorter segments are ignored
  int min_segments_per_branch = 2;  ///< fewer moving segments in a direction: an error
  /// Each knot's support (Σ of its hat weights over the observations) must reach this: half
  /// an observation, a segment halfway from a neighbouring knot.  Below it the knot's speed
  /// is the smoothness prior's extrapolation, not a measurement.
  double min_knot_support = 0.5;
  /// No knot may be faster than this × the drive's no-load speed (ActuatorModel::max_speed).
  double speed_margin = kDriveSpeedMargin;
  /// The observations' RMS against the map may be at most this × the no-load speed: a drive
  /// scattering by more follows no monotone map (docs/calibration.md).
  double max_rms_fraction = 0.05;
};

/// One constant-PWM segment as the fit saw it.
struct PwmObservation {
  double pwm = 0.0;       ///< duty (signed)
  double velocity = 0.0;  ///< measured velocity (signed): v̄, or the steady part for kTrace
  double duration = 0.0;  ///< [s]
};

struct KnotResidual {
  double duty = 0.0, speed = 0.0;  ///< the knot (magnitudes)
  double rms = 0.0;                ///< hat-weighted RMS of observation − map [unit/s]
  double support = 0.0;            ///< Σ hat weights (≈ observations near the knot)
};

struct JointPwmFit {
  int leg = 1;
  control::Joint joint = control::Joint::kL1;
  PwmFitMethod method = PwmFitMethod::kTrace;
  control::FeedforwardMap map;
  std::array<std::vector<KnotResidual>, 2> knots;  ///< forward, reverse
  double tau = 0.0;        ///< fitted time constant [s] (kTrace)
  double rms = 0.0;        ///< RMS of observation − map over moving segments [unit/s]
  double rms_nominal = 0.0;  ///< the same against the nominal linear map (acceptance) [unit/s]
  int rows = 0, segments = 0;
  std::vector<PwmObservation> observations;
  /// For plots (kTrace): time, velocity by finite differences of counts (10-row window),
  /// and the model's velocity [s, unit/s].
  std::vector<double> trace_t, trace_v, trace_model;
};

struct PwmFitResult {
  bool ok = false;
  std::string error;
  std::vector<JointPwmFit> joints;  ///< in (leg, joint) order
};

/// Fits every (leg, joint) present in `samples`.  `model` gives counts_per_unit and
/// max_speed per drive.
PwmFitResult fit_pwm_maps(const RobotModel& model, const std::vector<JointRunSample>& samples,
                          const PwmFitOptions& options = {});

/// Nominal maps of a model: a linear branch per direction, no dead zone, max_speed at full duty.
control::RobotFeedforward nominal_feedforward(const RobotModel& model);

/// `base` with the fitted joints replaced.
control::RobotFeedforward merge_fits(const control::RobotFeedforward& base, const std::vector<JointPwmFit>& fits);

/// format_feedforward_yaml(maps) with each fitted knot line commented with its residual
/// ("# rms 1.2e-4 m/s over 3.1 obs") and each fitted joint with its method and τ; the text
/// still parses with parse_feedforward_yaml (comments are allowed anywhere).
std::string format_feedforward_with_residuals(const control::RobotFeedforward& maps,
                                              const std::vector<JointPwmFit>& fits);

}  // namespace hexplorer::calib
