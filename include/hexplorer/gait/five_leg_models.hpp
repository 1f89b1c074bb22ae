#pragma once
/// \file five_leg_models.hpp
/// The five-leg gait's models, one set per leg that may be parked (not real-time; built
/// with the six-leg models, src/gait/five_leg_models.cpp).  docs/gait.md, "Walking on five
/// legs", derives them:
///  * the body is carried offset from the hexagon of workspace centres by `body_shift`,
///    away from the gap (toward the centroid of the five remaining footholds), and the two
///    neighbours of the gap put their feet down `draw` metres toward it with their hips;
///  * each remaining leg's constrained working volume is its six-leg CWV scaled about the
///    shifted centre c'_j by the largest s_j ≤ 1 that keeps it inside the six-leg CWV, so
///    every foothold and every support stroke of the five-leg gait keeps the offset;
///  * (d, w) are chosen on a grid to maximize the smallest four-leg stability margin with
///    the feet on the centres c'_j, subject to s_j ≥ `min_cwv_scale` (strokes at least that
///    fraction of six legs').
/// The brain of the five-leg set lets through only commands with β ≥ 0.82 (eq. 3.12 with the
/// one-leg-in-transfer bound 4/5 and its margin, five_leg_phase.hpp) and takes β from the
/// command before the speed governor's scale (brain.hpp, beta_before_governor).
#include <array>
#include <string>

#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::gait {

/// What a user chooses for the five-leg gait.
struct FiveLegConfig {
  double min_cwv_scale = 0.4;     ///< smallest stroke scale s_j of a remaining leg
  double max_body_shift = 0.06;   ///< grid bound of the body shift d [m]
  double max_draw = 0.05;         ///< grid bound of the neighbours' draw w [m]
  double grid_step = 0.002;       ///< grid step of d and w [m]
  /// A lift-off (in the transition's steps, and in the walk) needs the remaining four feet
  /// to leave S_M at least this (normalized as stability_margin.hpp).
  double margin_threshold = 0.02;
};

/// The five-leg gait with leg `parked` out.
struct FiveLegPlan {
  int parked = 0;                           ///< 1 … 6
  GaitModels models;                        ///< legs: parked_leg set, CWV'_j; brain: β ≥ 0.82
  Eigen::Vector2d body_shift = Eigen::Vector2d::Zero();  ///< body offset in {B} (x, z) [m]
  double draw = 0.0;                        ///< the neighbours' draw toward the gap [m]
  double design_margin = 0.0;               ///< smallest four-leg S_M on the centres c'_j
  std::array<double, 6> cwv_scale{};        ///< s_j (0 for the parked leg)
};

/// The five-leg plans for each leg parked in turn; false with `why` when no grid point
/// keeps every s_j ≥ min_cwv_scale or the configuration is out of range.
bool make_five_leg_plans(const RobotModel& robot, const GaitModels& six, const FiveLegConfig& config,
                         std::array<FiveLegPlan, 6>& out, std::string* why);

/// (x, z) in {B} of a point (x, z) of leg `leg`'s frame: p_B = R_y(δ) p_L + ρ (cos δ, −sin δ).
Eigen::Vector2d five_leg_body_from_leg(const LegGaitModel& leg, const Eigen::Vector2d& p_L);

}  // namespace hexplorer::gait
