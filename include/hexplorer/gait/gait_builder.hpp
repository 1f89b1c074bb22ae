#pragma once
/// \file gait_builder.hpp
/// Builds the gait's immutable models from the robot model (not real-time; part of
/// hexplorer::gait, src/gait/).
#include <array>
#include <string>

#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::gait {

/// The gait's configuration: what a user chooses (the rest comes from the robot model).
struct GaitConfig {
  MarginMethod margin = MarginMethod::kExact;
  FootholdMethod foothold = FootholdMethod::kMargin;
  /// Constrained-working-volume scale of the linearized workspace (thesis §4.2.1): 0.95
  /// keeps footholds and lift-offs 2–3 mm inside the joint limits.
  double cwv_scale = 0.95;
  double y_support = -0.245;  ///< support foot height in the leg frames [m]
  /// Step height: the transfer's apex above the support height [m] (the clearance height
  /// y_clear = y_support + step_height; `hexplorer-sim --step-height`).  40 mm with the
  /// thesis's stages: 3 cm clearance past the 1 cm spring (§4.2).  The Bullet backend walks
  /// another default (bullet_simulation.hpp, physics_gait_config).
  double step_height = 0.04;
  /// The transfer's shape and timing (transfer_trajectory.hpp; docs/gait.md, "Transfers"):
  /// the thesis's three stages by default.
  TransferPlan transfer{};
  double epsilon = 0.005;     ///< transfer legs' phase increment (§5.1)
  double gait_rate = 10.0;    ///< brain rate [Hz]
  double input_cutoff = 0.6;  ///< input filter cut-off [Hz] (§3.2)
  bool signed_period = false; ///< Orin's signed kinematic period (§3.2)
  /// Yoneda's foothold circle radius as a fraction of the CWV's inscribed circle.
  double circle_fraction = 1.0;
};

struct GaitModels {
  BrainModel brain;
  std::array<LegGaitModel, 6> legs{};
  double r_max = 0.0;  ///< largest support-foot radius from the body axis [m]
};

/// Builds the brain and leg gait models; false (with `why`) when a leg's horizontal
/// workspace at the support height does not exist or is not one annular sector, or the
/// configuration is out of range.
bool make_gait_models(const RobotModel& robot, const GaitConfig& config, GaitModels& out,
                      std::string* why);

const char* margin_method_name(MarginMethod m);
const char* foothold_method_name(FootholdMethod f);
bool parse_margin_method(const std::string& s, MarginMethod& out);
bool parse_foothold_method(const std::string& s, FootholdMethod& out);

}  // namespace hexplorer::gait
