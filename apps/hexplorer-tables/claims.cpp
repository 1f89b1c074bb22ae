// hexplorer-tables: the claims (claims.hpp).
#include "claims.hpp"

#include <cmath>
#include <utility>

#include "hexplorer/gait/duty_factor.hpp"
#include "hexplorer/gait/foothold.hpp"
#include "hexplorer/gait/temporal_margin.hpp"

namespace hexplorer::tables_app {

Claims check_claims(const RunMatrix& R) {
  Claims c;
  const RunResult& a_first = R[0][0][1];
  const RunResult& a_quad = R[0][1][1];
  const RunResult& a_exact = R[0][2][1];
  c.ra_q = a_quad.m.rotation_rad / a_first.m.rotation_rad - 1.0;
  c.ra_e = a_exact.m.rotation_rad / a_first.m.rotation_rad - 1.0;
  c.a = c.ra_q >= kClearly && c.ra_e >= kClearly;
  c.b = true;
  for (std::size_t mi = 0; mi < 3; ++mi) {
    c.rb[mi] = R[3][mi][1].m.distance_m / R[3][mi][0].m.distance_m - 1.0;
    c.rb_rot[mi] = R[3][mi][1].m.rotation_rad / R[3][mi][0].m.rotation_rad - 1.0;
    if (c.rb[mi] < kClearly) c.b = false;
  }
  return c;
}

StrokeGeometry stroke_geometry(const RobotModel& robot, const gait::GaitModels& gm, const RunMatrix& R) {
  StrokeGeometry s;
  const gait::LegGaitModel& l = gm.legs[0];
  const gait::BodyInputs I = kInputs[0].I;
  const gait::FootMotion mo = gait::foot_motion(I, l.delta, l.rho);
  const double beta = gait::duty_factor(I.vx, I.vz, I.wy, gm.r_max, robot.u_max);
  s.centre_radius = std::hypot(l.rho + l.centre(0), l.centre(1));
  s.cwv_depth = l.cwv.vertex.row(0).maxCoeff() - l.cwv.vertex.row(0).minCoeff();
  s.cwv_width = l.cwv.vertex.row(1).maxCoeff() - l.cwv.vertex.row(1).minCoeff();
  const std::array<std::pair<bool, std::size_t>, 4> which = {{{true, 0}, {false, 0}, {false, 1}, {false, 2}}};
  for (const auto& [circle, mi] : which) {
    Geo g{};
    g.circle = circle;
    g.mi = mi;
    g.F = gait::select_foothold(circle ? FootholdMethod::kCircle : FootholdMethod::kMargin, kMargins[mi], mo,
                                l.cwv, l.centre, l.circle_radius, l.horizon);
    g.t_true = gait::temporal_margin(MarginMethod::kExact, mo, l.cwv, g.F, l.horizon, 1e-6).t;
    g.t_pred = gait::temporal_margin(kMargins[mi], mo, l.cwv, g.F, l.horizon, 1e-6).t;
    g.radius = std::hypot(l.rho + g.F(0), g.F(1));
    g.stroke = std::abs(I.wy) * g.t_true;
    g.implied = kCycles * g.stroke / beta;
    g.simulated = R[0][mi][circle ? 0 : 1].m.rotation_rad;
    s.geo.push_back(g);
  }
  return s;
}

}  // namespace hexplorer::tables_app
