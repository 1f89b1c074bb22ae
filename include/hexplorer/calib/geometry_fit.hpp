#pragma once
/// \file calib_geometry.hpp
/// Geometry calibration (hexplorer::calib, calib/geometry_fit.cpp; docs/calibration.md):
/// per leg, R1..R7 (thesis Fig. 4.4) and the encoder zero offsets of L1, L2 and θ3 by
/// nonlinear least squares on foot-position residuals
///     r_k = p_LegFoot,measured,k − FK(R; L1_k + δL1, L2_k + δL2, θ3_k + δθ3)      [m]
/// where FK is the project's own header-only forward kinematics (forward_kinematics.hpp)
/// instantiated on ceres::Jet (automatic differentiation), minimised by Ceres with a robust
/// loss (two passes: Huber at `initial_loss_scale`, then outliers beyond
/// `outlier_threshold` robust σ dropped and Huber at 2σ).  Standard deviations come from
/// ceres::Covariance on the final pass, scaled by the residuals' robust σ.
///
/// Offsets: the log's readings are the robot's homed readings (L = L_min + counts / resolution
/// in the description the robot ran with); the true joint is reading + δ.  In the updated
/// model the screw offsets become shifted screw ranges (L_min, L_max += δL: the switch is
/// where the fit says), which `description::write_robot_model` writes.  The hip offset has no field in
/// the description (its limits are not calibratable there): it is reported, not written.
///
/// Observability: before trusting a fit, the column-scaled Jacobian's singular values are
/// examined; a direction with σ_min/σ_max below `rank_tolerance` is unobservable from this
/// log, and the parameters that make it up are named together with the motion that would
/// observe them.  By default that is an error (no result); with
/// `hold_unobservable` those parameters are held at their nominal values and the rest fitted.
///
/// Acceptance (docs/calibration.md): a fit that does not fit is refused, with each failed
/// check's measured value and bound in the error: both solver passes must end in Ceres's
/// CONVERGENCE and every inlier's residual evaluate at the fitted parameters (a residual that
/// fails at a trial step only rejects the step); the robust cost must fall below the
/// nominal model's; the foot RMS must be what the stated measurement noise and the readings'
/// quantization can give (a χ² test, see `noise_tolerance`); at most
/// `max_unassembled_fraction` of the samples may fail to assemble; R1..R5 stay positive,
/// every R within `max_length_change` of nominal, every zero offset within its joint's range.
///
/// Memory and time grow with the samples a leg: above `max_samples_per_leg` an evenly spaced
/// subset is fitted (named in LegGeometryFit::note).
///
/// Not real-time: allocates, runs an optimiser.  No function here throws.
#include <array>
#include <string>
#include <vector>

#include "hexplorer/calib/logs.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::calib {

/// The calibrated parameters of one leg, in this order everywhere.
enum class GeometryParam : int {
  kR1, kR2, kR3, kR4, kR5, kR6, kR7,   ///< [m]
  kOffsetL1, kOffsetL2,                ///< screw zero offsets [m] (reported also in counts)
  kOffsetTheta3,                       ///< hip zero offset [rad] (reported also in counts)
};
inline constexpr int kNumGeometryParams = 10;
/// "R1" … "R7", "dL1", "dL2", "dtheta3".
const char* geometry_param_name(GeometryParam p) noexcept;
/// The parameter named `name` (as above); false if none.
bool geometry_param_from_name(const std::string& name, GeometryParam& out) noexcept;

using GeometryParams = std::array<double, kNumGeometryParams>;

struct GeometryFitOptions {
  /// Huber scale of the first pass [m]: residuals larger than this count linearly.
  double initial_loss_scale = 1e-3;
  /// Samples whose residual norm exceeds this many robust σ after the first pass are
  /// outliers: dropped from the second pass (and counted in the result).
  double outlier_threshold = 6.0;
  /// Relative singular value of the column-scaled Jacobian below which a direction is
  /// unobservable (a full log of the shipped leg: 2.5e-4, set by the R1/pivot circle; a log
  /// in which L2 never moves: 1.7e-6).
  double rank_tolerance = 1e-5;
  /// A fitted parameter whose standard deviation exceeds its target is reported as weakly
  /// observable (named with the motion or data that would pin it down; not an error).
  double length_sigma_target = 0.025e-3;    ///< R1..R7 [m] (0.05 mm at 2σ)
  double offset_sigma_target_counts = 1.0;  ///< offsets [encoder counts]
  /// Hold unobservable parameters at nominal instead of failing.
  bool hold_unobservable = false;
  /// Parameters held at nominal on request (e.g. the hip offset of a log without hip motion).
  std::vector<GeometryParam> fixed;
  int max_iterations = 100;
  /// Fewer samples than this for a leg is an error (too little data to fit 10 parameters).
  int min_samples = 30;
  /// The most samples of a leg fitted; above it an evenly spaced subset.  The fit's memory
  /// grows with its samples (docs/calibration.md: the ceiling); far fewer already put the
  /// observable parameters' σ below their targets.
  int max_samples_per_leg = 100000;
  /// Per-axis standard deviation of the foot measurement [m] (a touch probe or motion
  /// capture; the recorder's default).
  double measurement_noise = 1e-4;
  /// The foot RMS after the fit may exceed what `measurement_noise` and the readings'
  /// quantization give at 99.9 % (χ²) by this factor: the stated noise is trusted to 25 %.
  double noise_tolerance = 1.25;
  /// Bounds of an accepted fit: each R within this of nominal [m] (the description is a
  /// drawing, off by millimetres, not centimetres), and the share of samples that may fail
  /// to assemble (readings no leg of this geometry can have).
  double max_length_change = 10e-3;
  double max_unassembled_fraction = 0.01;
  /// Legs to fit (1..6); empty: every leg present in the samples.
  std::vector<int> legs;
};

/// The fit of one leg.
struct LegGeometryFit {
  int leg = 1;
  int log_samples = 0;  ///< rows of this leg in the log
  int samples = 0;      ///< rows fitted (all, or an evenly spaced max_samples_per_leg)
  std::string note;     ///< set when the rows were decimated: how many of how many
  int outliers = 0;  ///< rows dropped as gross outliers
  int unconverged = 0;  ///< rows whose FK did not converge at the nominal model (dropped)
  GeometryParams before{};  ///< nominal values (offsets 0)
  GeometryParams after{};   ///< fitted values (= before where held)
  GeometryParams sigma{};   ///< standard deviations (0 where held)
  std::array<bool, kNumGeometryParams> held{};        ///< held at nominal (asked or unobservable)
  std::array<bool, kNumGeometryParams> unobservable{};  ///< found unobservable from this log
  double counts_per_unit[3] = {0, 0, 0};  ///< L1, L2 [counts/m], θ3 [counts/rad] (for offsets in counts)
  double rms_before = 0.0, rms_after = 0.0;  ///< RMS foot residual norm over inliers [m]
  double rms_bound = 0.0;                    ///< the most rms_after may be (acceptance) [m]
  double quantization_variance = 0.0;        ///< mean foot variance from quantized readings [m²]
  /// ½ Σ Huber(|r|², 2σ) over the final inliers (the second pass's cost) at nominal and fitted [m²].
  double robust_cost_before = 0.0, robust_cost_after = 0.0;
  double robust_sigma = 0.0;                 ///< robust per-axis σ of the final residuals [m]
  /// Foot residual norms per sample, before and after (the fitted samples, in log order) [m].
  std::vector<double> residual_before, residual_after;
  std::vector<bool> is_outlier;
  /// Fitted, but with σ above its target (GeometryFitOptions::*_sigma_target).
  std::array<bool, kNumGeometryParams> weak{};
  std::string observability_note;  ///< the unobservable parameters and the motion needed
  std::string weak_note;           ///< the weakly observable ones, their σ and what would pin them
  double theta1_lo = 0.0, theta1_hi = 0.0;  ///< θ1 swept by the log (fitted model) [rad]
  int iterations = 0;
};

struct GeometryFitResult {
  bool ok = false;
  std::string error;  ///< when !ok: why (e.g. the unobservable parameters and the motion)
  std::vector<std::string> notes;  ///< legs whose samples were decimated (LegGeometryFit::note), ok or not
  std::vector<LegGeometryFit> legs;
  /// `nominal` with the fitted R1..R7 and shifted screw ranges of each fitted leg (home
  /// pose re-assembled).  Hip offsets are not in it (see the file comment).
  RobotModel model;
};

/// Fits every leg present in `samples` (or `options.legs`), started from `nominal`.
GeometryFitResult fit_geometry(const RobotModel& nominal, const std::vector<GeometrySample>& samples,
                               const GeometryFitOptions& options = {});

/// The parameters of a leg of a model (offsets 0), and a model leg with `p` applied
/// (R's set, screw ranges shifted by the offsets; false if the result does not assemble).
GeometryParams geometry_params_of(const LegModel& leg) noexcept;
bool apply_geometry_params(const GeometryParams& p, LegModel& leg);

}  // namespace hexplorer::calib
