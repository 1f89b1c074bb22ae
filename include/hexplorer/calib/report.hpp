#pragma once
/// \file calib_report.hpp
/// Summaries and plots of the calibration fits (hexplorer::calib, calib/report.cpp; PNGs
/// through hexplorer::plot).  Not real-time.
#include <string>

#include "hexplorer/calib/geometry_fit.hpp"
#include "hexplorer/calib/pwm_fit.hpp"

namespace hexplorer::calib {

/// Table per leg: parameter, before, after, change, σ (lengths in mm, the hip offset in mrad;
/// offsets also in encoder counts), with outliers, RMS before/after and the parameters held.
std::string geometry_summary(const GeometryFitResult& r);

/// Table per joint and branch: knot, |duty|, |velocity|, residual RMS, support; τ and RMS.
std::string pwm_summary(const PwmFitResult& r);

/// Foot residual norms per sample before and after the fit (outliers marked), one leg.
bool plot_geometry_fit(const LegGeometryFit& fit, const std::string& png, std::string* why);

/// The data against the fitted map (and, for the trace method, the velocity trace), one joint.
bool plot_pwm_fit(const JointPwmFit& fit, const std::string& png, std::string* why);

}  // namespace hexplorer::calib
