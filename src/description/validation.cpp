// What a description must satisfy that neither part can check alone: the mechanism of the
// extension assembles, and its poses lie inside the URDF's limits of the modelling joints
// (description_internal.hpp, `validate_leg`).
#include "description_internal.hpp"
#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::description::detail {
namespace {

void check_home_within(const UrdfReader& urdf, const Reporter& report, const std::string& joint,
                       double value, const char* what) {
  const UrdfReader::Limit lim = urdf.limit(joint);
  if (value < lim.lower || value > lim.upper)
    report.fail(lim.blame.where, lim.blame.element,
                std::string("the home pose has ") + what + " = " + fmt(value) +
                    " rad, outside the joint limits [" + fmt(lim.lower) + ", " + fmt(lim.upper) +
                    "]");
}

}  // namespace

void validate_leg(Parsed& p, int index, const UrdfReader& urdf, const Reporter& report) {
  const auto k = static_cast<std::size_t>(index - 1);
  LegModel& leg = p.model.legs[k];
  LegGeometry& g = leg.geometry;
  // The home pose: both screws on their under-travel switches; the hip at the end of
  // homing, its over-travel limit (§2.2.4).
  leg.home_L1 = g.L1_min;
  leg.home_L2 = g.L2_min;
  leg.home_theta3 = g.theta3_max;
  if (!assemble_home(g)) {
    const Blame& rpr = p.rpr[k];
    report.fail(rpr.where, rpr.element,
                "the mechanism cannot assemble at its home pose (L1 = " + fmt(g.L1_min) +
                    ", L2 = " + fmt(g.L2_min) + ") on the robot's branch, or cannot reach its "
                    "whole screw range from there without crossing a lock-up (assemble_home "
                    "failed); R1..R7 = " + fmt(g.R1) + ", " + fmt(g.R2) +
                    ", " + fmt(g.R3) + ", " + fmt(g.R4) + ", " + fmt(g.R5) + ", " + fmt(g.R6) +
                    ", " + fmt(g.R7));
  }
  // The home pose must lie inside the URDF limits of the passive modelling joints.
  const ModellingCoords q = modelling_from_natural(g, g.home, 0.0);
  const LegJoints& lj = p.joints[k];
  check_home_within(urdf, report, lj.theta1, q.theta1, "θ1");
  check_home_within(urdf, report, lj.theta2, q.theta2 - q.theta1, "θ2 − θ1");
}

}  // namespace hexplorer::description::detail
