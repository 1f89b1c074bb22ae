#pragma once
// hexplorer-tables: the claims — the checks of the runs' shape against the thesis.
//  (a) pure rotation: the higher-order margins rotate clearly further than first-order
//      (thesis Table 4.3: 3.52 vs 2.42 rad);
//  (b) rotation plus translation: the margin-based foothold travels clearly further than
//      Yoneda's circle (thesis Table 4.7: 0.37 vs 0.26 m);
// and the stroke geometry of leg 1 in pure rotation that explains (a) on this robot.
#include <array>
#include <cstddef>
#include <vector>

#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "run_matrix.hpp"

namespace hexplorer::tables_app {

constexpr double kClearly = 0.10;      // "clearly further": at least +10 %

struct Claims {
  double ra_q = 0.0, ra_e = 0.0;  ///< (a): rotation of quadratic, exact over first-order − 1
  bool a = false;                 ///< (a) holds: both at least kClearly
  std::array<double, 3> rb{};     ///< (b): distance of margin over circle foothold − 1, per margin
  std::array<double, 3> rb_rot{}; ///< the same for rotation
  bool b = false;                 ///< (b) holds: every margin at least kClearly
};

/// Claims (a) and (b) on the runs (proposed foothold for (a), Table 4.7's input for (b)).
Claims check_claims(const RunMatrix& R);

/// Pure rotation, leg 1: a foothold and the true stroke from it.
struct Geo {
  bool circle;
  std::size_t mi;
  Vec2<double> F;
  double radius, t_true, t_pred, stroke, implied, simulated;
};

struct StrokeGeometry {
  std::vector<Geo> geo;  ///< circle / first-order, margin / first-order, quadratic, exact
  double centre_radius = 0.0, cwv_depth = 0.0, cwv_width = 0.0;
};

/// The footholds of leg 1 under Table 4.3's input, the true strokes from them and the
/// rotations they imply, beside the simulated rotations of `R`.
StrokeGeometry stroke_geometry(const RobotModel& robot, const gait::GaitModels& gm, const RunMatrix& R);

}  // namespace hexplorer::tables_app
