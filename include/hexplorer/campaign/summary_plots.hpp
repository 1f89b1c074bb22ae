#pragma once
/// \file summary_plots.hpp
/// A campaign's figures (PNG, the plot part): each run's outcome against its heading and
/// speed, and against its friction and mass scale, beside its smallest stability margin
/// (not real-time; compiled: target hexplorer::campaign, src/campaign/summary_plots.cpp).
#include <string>
#include <vector>

#include "hexplorer/campaign/results.hpp"
#include "hexplorer/campaign/summary.hpp"

namespace hexplorer::campaign {

/// Writes into `dir` (made when missing):
///  - outcome_heading_speed.png: heading α [deg] against speed [m/s], and α against min S_M,
///    one colour an outcome; a run is placed by its dominant command (dominant_command());
///  - outcome_world.png: friction against mass scale, and friction against min S_M; a run
///    without world.friction is left out (the simulation's default friction is its own), one
///    without world.mass_scale is placed at 1 (the unscaled robot).
/// The figures written go to `written` as (title, path); false with the reason.
bool write_summary_plots(const std::vector<Result>& results, const std::string& dir, std::vector<PlotLink>& written,
                         std::string* why, const CleanRule& rule = {});

}  // namespace hexplorer::campaign
