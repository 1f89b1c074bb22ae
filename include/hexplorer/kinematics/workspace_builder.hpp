#pragma once
/// \file workspace_builder.hpp
/// Non-real-time workspace construction (thesis §4.2.1), compiled in hexplorer::kinematics:
/// the leg's vertical planar workspace boundary from the joint limits, its cut at a foot
/// height, the exact horizontal workspace there, the thesis's linearized vertical
/// workspace, and the slice table the gait interpolates in real time.
///
/// Allocates (std::vector, std::string); never throws for a bad geometry — it reports
/// through the return value and a `why` string.  Units: metres, radians; (v, w) are the
/// leg-plane coordinates (radial, vertical), so a foot at height y in {L} has w = y.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hexplorer/kinematics/forward_kinematics.hpp"
#include "hexplorer/kinematics/workspace.hpp"

namespace hexplorer {

/// The four joint-limit edges of the vertical workspace, in the order the closed boundary
/// walks them (counter-clockwise in the joint box (L1, L2), starting at the home corner).
enum class WorkspaceEdge {
  kL1Min = 0,  ///< L1 = L1_min, L2 from L2_min up to L2_max
  kL2Max = 1,  ///< L2 = L2_max, L1 from L1_min up to L1_max
  kL1Max = 2,  ///< L1 = L1_max, L2 from L2_max down to L2_min
  kL2Min = 3,  ///< L2 = L2_min, L1 from L1_max down to L1_min
};

/// Short name of an edge ("L1 = L1min", …), for labels and reports.
const char* edge_name(WorkspaceEdge e);

/// One point of the vertical boundary: where it is, and the joints that put it there.
struct VerticalBoundaryPoint {
  double v = 0.0, w = 0.0;   ///< leg-plane foot position [m]
  double L1 = 0.0, L2 = 0.0; ///< screw lengths [m]; one of them sits at its limit
  WorkspaceEdge edge = WorkspaceEdge::kL1Min;
  NaturalCoords natural{};   ///< FK solution (the warm start of refinements)
};

struct VerticalWorkspaceOptions {
  int samples_per_edge = 400;  ///< FK samples per joint-limit edge (≥ 2)
  double fk_tolerance = 1e-14; ///< Newton residual tolerance [m]
  int jacobian_grid = 41;      ///< grid per axis for the fold (det ∂(v,w)/∂(L1,L2)) check
};

/// The leg's vertical planar workspace (Fig. 4.7a) and what was checked about it.
struct VerticalWorkspace {
  /// Closed polyline (last point joins the first), counter-clockwise in the joint box:
  /// `samples_per_edge` points per edge, each edge from its first corner (inclusive) to its
  /// last (exclusive).
  std::vector<VerticalBoundaryPoint> boundary;
  /// (v, w) of the joint-box corners in boundary order: (L1min, L2min) [home],
  /// (L1min, L2max), (L1max, L2max), (L1max, L2min).  The thesis's linearized vertical
  /// workspace is the quadrilateral through them.
  std::array<Eigen::Vector2d, 4> corners{};
  double w_min = 0.0, w_max = 0.0;  ///< foot height range [m]
  double v_min = 0.0, v_max = 0.0;  ///< radial range [m]
  /// Every horizontal line cuts the region in one interval (w has one maximum and one
  /// minimum around the boundary), so each horizontal slice is an annular sector.
  bool single_interval = false;
  /// Every slice with y < this height is one interval (w_max when `single_interval`;
  /// otherwise the lowest turning point of w other than the global minimum).
  double single_interval_below = 0.0;
  /// Heights where w turns around the boundary (2 when `single_interval`).
  std::vector<double> turning_heights;
  /// The map (L1, L2) → (v, w) has a Jacobian of one sign over the joint box (no fold),
  /// so the region's boundary is the image of the box's boundary.
  bool no_fold = false;
  double max_fk_residual = 0.0;     ///< worst Newton residual along the boundary [m]
  int max_fk_iterations = 0;        ///< worst warm-started Newton iteration count
  std::string report;               ///< human-readable findings (non-empty on problems)
};

/// Traces the boundary: one screw held at a limit while the other sweeps its range, FK by
/// warm-started Newton along each edge (`assemble` for the first corner).  False with
/// `why` if the mechanism cannot be assembled or Newton fails.
bool compute_vertical_workspace(const LegGeometry& g, VerticalWorkspace& out,
                                std::string* why = nullptr,
                                const VerticalWorkspaceOptions& options = {});

enum class SliceStatus {
  kOk,                 ///< one interval
  kEmpty,              ///< the height is outside the workspace
  kMultipleIntervals,  ///< the line cuts the region in more than one interval
  kFailed,             ///< forward kinematics failed during refinement
};
const char* slice_status_name(SliceStatus s);

/// The cut of the vertical workspace by the line w = y.
struct RadialInterval {
  SliceStatus status = SliceStatus::kEmpty;
  double y = 0.0;
  double v_min = 0.0, v_max = 0.0;   ///< [m]
  JointCoords at_min{}, at_max{};    ///< screw lengths of the two boundary points (θ3 = 0)
  WorkspaceEdge edge_min = WorkspaceEdge::kL1Min, edge_max = WorkspaceEdge::kL1Min;
  int crossings = 0;                 ///< how many times the boundary crosses w = y
};

/// Intersects the boundary with w = y and refines each crossing by bisection on the
/// varying screw (FK at every step) until |w − y| ≤ 1e-12 m, so each end sits on its
/// edge's joint limit exactly (the held screw is at the limit by construction).
RadialInterval radial_interval(const LegGeometry& g, const VerticalWorkspace& vw, double y);

/// The exact horizontal workspace at height y.  Returns the slice's status; `out` is
/// written on kOk only.
SliceStatus make_horizontal_workspace(const LegGeometry& g, const VerticalWorkspace& vw,
                                      double y, HorizontalWorkspace& out);

/// The same slice of the thesis's linearized vertical workspace (the corner
/// quadrilateral of Fig. 4.9a): [v_min, v_max] of its cut by w = y.  False if empty.
bool linearized_radial_interval(const VerticalWorkspace& vw, double y, double& v_min,
                                double& v_max);

/// One row of a slice table.
struct WorkspaceSlice {
  double y = 0.0, v_min = 0.0, v_max = 0.0;
  SliceStatus status = SliceStatus::kEmpty;
  double width() const { return status == SliceStatus::kOk ? v_max - v_min : 0.0; }
};

/// Slices at n heights evenly spaced over [y0, y1] (both ends included; n ≥ 2).
std::vector<WorkspaceSlice> slice_table(const LegGeometry& g, const VerticalWorkspace& vw,
                                        double y0, double y1, int n);

/// Fills the real-time table over [y0, y1] (defaults: the workspace's full height range,
/// pulled in by 1e-9 m so the end slices exist).
void build_workspace_table(const LegGeometry& g, const VerticalWorkspace& vw,
                           WorkspaceTable& table, double y0 = 0.0, double y1 = 0.0);

}  // namespace hexplorer
