#pragma once
// hexplorer-tables: the Markdown writer — docs/results.md from the run matrix, the claims
// and the stroke geometry: how the numbers are made, the robot and gait parameters, the
// claims and what explains them, Tables 4.3–4.7 (ours beside the thesis's), every run,
// the gait diagnostics and the stroke geometry.
#include <string>

#include "claims.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "run_matrix.hpp"

namespace hexplorer::tables_app {

/// The whole document.  `gc` and `gm`: the gait as built for `robot` (the parameters do
/// not depend on margin or foothold).
std::string results_markdown(const RobotModel& robot, const gait::GaitConfig& gc, const gait::GaitModels& gm,
                             const RunMatrix& R, const Claims& claims, const StrokeGeometry& strokes);

}  // namespace hexplorer::tables_app
