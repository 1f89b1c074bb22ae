#include "hexplorer/gait/gait_builder.hpp"

#include <cmath>
#include <string>

#include "hexplorer/kinematics/workspace_builder.hpp"

namespace hexplorer::gait {

const char* margin_method_name(MarginMethod m) {
  switch (m) {
    case MarginMethod::kFirstOrder: return "first";
    case MarginMethod::kQuadratic: return "quadratic";
    case MarginMethod::kExact: return "exact";
  }
  return "?";
}

const char* foothold_method_name(FootholdMethod f) {
  switch (f) {
    case FootholdMethod::kCircle: return "circle";
    case FootholdMethod::kMargin: return "margin";
  }
  return "?";
}

bool parse_margin_method(const std::string& s, MarginMethod& out) {
  if (s == "first") out = MarginMethod::kFirstOrder;
  else if (s == "quadratic") out = MarginMethod::kQuadratic;
  else if (s == "exact") out = MarginMethod::kExact;
  else return false;
  return true;
}

bool parse_foothold_method(const std::string& s, FootholdMethod& out) {
  if (s == "circle") out = FootholdMethod::kCircle;
  else if (s == "margin") out = FootholdMethod::kMargin;
  else return false;
  return true;
}

namespace {
bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}
}  // namespace

bool make_gait_models(const RobotModel& robot, const GaitConfig& c, GaitModels& out,
                      std::string* why) {
  if (!(c.cwv_scale > 0.0 && c.cwv_scale <= 1.0))
    return fail(why, "gait: cwv_scale must be in (0, 1], got " + std::to_string(c.cwv_scale));
  if (!(c.step_height > 0.0) || !std::isfinite(c.step_height))
    return fail(why, "gait: step_height must be positive and finite, got " + std::to_string(c.step_height) + " m");
  const double y_clear = c.y_support + c.step_height;
  if (!is_valid_plan(c.transfer))
    return fail(why, "gait: the transfer plan must have 0 < lift_end < lower_start < 1 (stages), or "
                     "0 < apex < 1, 0 < move_start < move_end < 1 and 0 < ramp <= 0.5 (overlapped)");
  if (!(c.gait_rate > 0.0)) return fail(why, "gait: gait_rate must be positive");
  if (!(c.epsilon > 0.0 && c.epsilon < 0.1)) return fail(why, "gait: epsilon must be in (0, 0.1)");
  double r_max = 0.0;
  for (int i = 0; i < 6; ++i) {
    const LegModel& leg = robot.legs[static_cast<std::size_t>(i)];
    VerticalWorkspace vw;
    std::string w;
    if (!compute_vertical_workspace(leg.geometry, vw, &w))
      return fail(why, "gait: leg " + std::to_string(leg.index) + ": " + w);
    HorizontalWorkspace ws;
    const SliceStatus s = make_horizontal_workspace(leg.geometry, vw, c.y_support, ws);
    if (s != SliceStatus::kOk)
      return fail(why, "gait: leg " + std::to_string(leg.index) + ": no single horizontal "
                       "workspace at the support height y = " + std::to_string(c.y_support) +
                       " m (" + slice_status_name(s) + ")");
    HorizontalWorkspace wc;
    if (make_horizontal_workspace(leg.geometry, vw, y_clear, wc) != SliceStatus::kOk)
      return fail(why, "gait: leg " + std::to_string(leg.index) +
                       ": no single horizontal workspace at the clearance height y = " +
                       std::to_string(y_clear) + " m (step_height " + std::to_string(c.step_height) + " m)");
    LegGaitModel& m = out.legs[static_cast<std::size_t>(i)];
    m = LegGaitModel{};
    m.index = leg.index;
    m.delta = leg.delta;
    m.rho = robot.rho;
    const WorkspacePolygonTpl<double, kWorkspaceVertices> poly =
        linearize<kWorkspaceVertices>(ws);
    if (!poly.valid)
      return fail(why, "gait: leg " + std::to_string(leg.index) +
                       ": the workspace at the support height is too thin to linearize");
    m.cwv = scaled(poly, c.cwv_scale);
    m.centre = poly.centre;
    const CircleTpl<double> circle = inscribed_circle(ws);
    m.circle_radius = c.circle_fraction * c.cwv_scale * circle.radius;
    m.y_support = c.y_support;
    m.y_clear = y_clear;
    m.transfer = c.transfer;
    m.margin = c.margin;
    m.foothold = c.foothold;
    m.epsilon = c.epsilon;
    r_max = std::max(r_max, robot.rho + ws.v_max);
  }
  out.r_max = r_max;
  out.brain = make_brain_model(1.0 / c.gait_rate, robot.u_max, r_max, c.input_cutoff,
                               c.signed_period);
  out.brain.min_phase_cap = 2.0 * c.epsilon;  // the transfer legs' ε must not read as a race
  return true;
}

}  // namespace hexplorer::gait
