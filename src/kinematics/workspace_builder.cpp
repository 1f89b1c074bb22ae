// Non-real-time workspace construction (thesis §4.2.1).  See workspace_builder.hpp.
#include "hexplorer/kinematics/workspace_builder.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hexplorer/kinematics/jacobian.hpp"

namespace hexplorer {

const char* edge_name(WorkspaceEdge e) {
  switch (e) {
    case WorkspaceEdge::kL1Min: return "L1 = L1min";
    case WorkspaceEdge::kL2Max: return "L2 = L2max";
    case WorkspaceEdge::kL1Max: return "L1 = L1max";
    case WorkspaceEdge::kL2Min: return "L2 = L2min";
  }
  return "?";
}

const char* slice_status_name(SliceStatus s) {
  switch (s) {
    case SliceStatus::kOk: return "ok";
    case SliceStatus::kEmpty: return "empty";
    case SliceStatus::kMultipleIntervals: return "multiple intervals";
    case SliceStatus::kFailed: return "FK failed";
  }
  return "?";
}

namespace {

/// Joint coordinates of edge e at its varying-screw length s.
void edge_joints(const LegGeometry& g, WorkspaceEdge e, double s, double& L1, double& L2) {
  switch (e) {
    case WorkspaceEdge::kL1Min: L1 = g.L1_min; L2 = s; return;
    case WorkspaceEdge::kL2Max: L1 = s; L2 = g.L2_max; return;
    case WorkspaceEdge::kL1Max: L1 = g.L1_max; L2 = s; return;
    case WorkspaceEdge::kL2Min: L1 = s; L2 = g.L2_min; return;
  }
}

/// The varying screw's length at a point, read as edge e's parameter.
double edge_parameter(WorkspaceEdge e, double L1, double L2) {
  return (e == WorkspaceEdge::kL1Min || e == WorkspaceEdge::kL1Max) ? L2 : L1;
}

void edge_range(const LegGeometry& g, WorkspaceEdge e, double& s0, double& s1) {
  switch (e) {
    case WorkspaceEdge::kL1Min: s0 = g.L2_min; s1 = g.L2_max; return;
    case WorkspaceEdge::kL2Max: s0 = g.L1_min; s1 = g.L1_max; return;
    case WorkspaceEdge::kL1Max: s0 = g.L2_max; s1 = g.L2_min; return;
    case WorkspaceEdge::kL2Min: s0 = g.L1_max; s1 = g.L1_min; return;
  }
}

FkOptions fk_options(double tol) {
  FkOptions o;
  o.max_iterations = 30;
  o.tolerance = tol;
  return o;
}

}  // namespace

bool compute_vertical_workspace(const LegGeometry& g, VerticalWorkspace& out, std::string* why,
                                const VerticalWorkspaceOptions& options) {
  out = VerticalWorkspace{};
  std::ostringstream report;
  const int n = std::max(options.samples_per_edge, 2);
  NaturalCoords x{};
  if (!assemble(g, g.L1_min, g.L2_min, x)) {
    if (why) *why = "the mechanism cannot be assembled at (L1_min, L2_min)";
    return false;
  }
  const FkOptions fo = fk_options(options.fk_tolerance);
  out.boundary.reserve(static_cast<std::size_t>(4 * n));
  for (int ei = 0; ei < 4; ++ei) {
    const auto e = static_cast<WorkspaceEdge>(ei);
    double s0 = 0, s1 = 0;
    edge_range(g, e, s0, s1);
    for (int k = 0; k < n; ++k) {
      const double s = s0 + (s1 - s0) * k / n;
      VerticalBoundaryPoint p;
      edge_joints(g, e, s, p.L1, p.L2);
      const FkResult r = solve_natural(g, p.L1, p.L2, x, fo);
      if (!r.converged()) {
        if (why) {
          std::ostringstream m;
          m << "forward kinematics failed on edge " << edge_name(e) << " at L1 = " << p.L1
            << " m, L2 = " << p.L2 << " m (residual " << r.residual << " m)";
          *why = m.str();
        }
        return false;
      }
      out.max_fk_residual = std::max(out.max_fk_residual, r.residual);
      if (k > 0 || ei > 0) out.max_fk_iterations = std::max(out.max_fk_iterations, r.iterations);
      p.edge = e;
      p.natural = x;
      const Vec2<double> vw = planar_foot_from_natural(g, x);
      p.v = vw(0);
      p.w = vw(1);
      if (k == 0) out.corners[static_cast<std::size_t>(ei)] = vw;
      out.boundary.push_back(p);
    }
  }
  out.w_min = out.w_max = out.boundary.front().w;
  out.v_min = out.v_max = out.boundary.front().v;
  for (const auto& p : out.boundary) {
    out.w_min = std::min(out.w_min, p.w);
    out.w_max = std::max(out.w_max, p.w);
    out.v_min = std::min(out.v_min, p.v);
    out.v_max = std::max(out.v_max, p.v);
  }

  // Single-interval check: w must rise once and fall once around the closed boundary.
  const std::size_t m = out.boundary.size();
  std::vector<int> signs;
  std::vector<double> at;
  for (std::size_t i = 0; i < m; ++i) {
    const double dw = out.boundary[(i + 1) % m].w - out.boundary[i].w;
    if (dw == 0.0) continue;
    signs.push_back(dw > 0 ? 1 : -1);
    at.push_back(out.boundary[i].w);
  }
  std::vector<double> extrema;  // heights where w turns (cyclically)
  for (std::size_t i = 0; i < signs.size(); ++i) {
    const std::size_t j = (i + 1) % signs.size();
    if (signs[i] != signs[j]) extrema.push_back(at[j]);
  }
  std::sort(extrema.begin(), extrema.end());
  out.turning_heights = extrema;
  out.single_interval = extrema.size() == 2;
  out.single_interval_below = out.single_interval || extrema.size() < 2 ? out.w_max : extrema[1];
  if (!out.single_interval) {
    report << "horizontal slices are NOT all single intervals: w has " << extrema.size()
           << " local extrema around the boundary, at w =";
    for (double w : extrema) report << ' ' << w;
    report << " m; slices above y = " << out.single_interval_below
           << " m may cut it in more than one interval (radial_interval reports "
           << "kMultipleIntervals there)\n";
  }

  // Fold check: sign of det ∂(v, w)/∂(L1, L2) over the joint box.
  const int ng = std::max(options.jacobian_grid, 2);
  int pos = 0, neg = 0;
  LegKinematicState st;
  reset_to_home(g, st);
  for (int i = 0; i < ng; ++i) {
    for (int jj = 0; jj < ng; ++jj) {
      const int j = (i % 2 == 0) ? jj : ng - 1 - jj;  // snake: warm starts stay close
      const JointCoords q{g.L1_min + (g.L1_max - g.L1_min) * i / (ng - 1),
                          g.L2_min + (g.L2_max - g.L2_min) * j / (ng - 1), 0.0};
      if (!forward_kinematics(g, q, st, fo).converged()) {
        report << "FK failed inside the joint box at L1 = " << q.L1 << ", L2 = " << q.L2 << '\n';
        reset_to_home(g, st);
        continue;
      }
      const LegJacobian J = leg_jacobian(g, st);
      const double det = J.J(0, 0) * J.J(1, 1) - J.J(0, 1) * J.J(1, 0);
      (det > 0 ? pos : neg) += 1;
    }
  }
  out.no_fold = pos == 0 || neg == 0;
  if (!out.no_fold)
    report << "the map (L1, L2) -> (v, w) folds inside the joint box (" << pos << " positive, "
           << neg << " negative Jacobian determinants): the boundary is not only the "
           << "joint-limit edges\n";
  out.report = report.str();
  return true;
}

RadialInterval radial_interval(const LegGeometry& g, const VerticalWorkspace& vw, double y) {
  RadialInterval ri;
  ri.y = y;
  const std::size_t m = vw.boundary.size();
  if (m < 3) {
    ri.status = SliceStatus::kFailed;
    return ri;
  }
  const FkOptions fo = fk_options(1e-14);
  struct Crossing {
    double v;
    JointCoords q;
    WorkspaceEdge edge;
  };
  std::vector<Crossing> crossings;
  for (std::size_t i = 0; i < m; ++i) {
    const VerticalBoundaryPoint& a = vw.boundary[i];
    const VerticalBoundaryPoint& b = vw.boundary[(i + 1) % m];
    if ((a.w < y) == (b.w < y)) continue;
    // The segment a → b lies on a's edge (b may be the corner that ends it).
    const WorkspaceEdge e = a.edge;
    double sa = edge_parameter(e, a.L1, a.L2), sb = edge_parameter(e, b.L1, b.L2);
    double fa = a.w - y;
    NaturalCoords x = a.natural;
    double L1 = a.L1, L2 = a.L2, v = a.v, w = a.w;
    bool ok = true;
    for (int it = 0; it < 200; ++it) {
      const double s = 0.5 * (sa + sb);
      edge_joints(g, e, s, L1, L2);
      NaturalCoords xs = x;
      if (!solve_natural(g, L1, L2, xs, fo).converged()) {
        ok = false;
        break;
      }
      const Vec2<double> p = planar_foot_from_natural(g, xs);
      v = p(0);
      w = p(1);
      const double f = w - y;
      if ((f < 0) == (fa < 0)) {
        sa = s;
        fa = f;
        x = xs;
      } else {
        sb = s;
      }
      if (std::abs(f) <= 1e-13 || std::abs(sb - sa) <= 1e-17) break;
    }
    if (!ok) {
      ri.status = SliceStatus::kFailed;
      return ri;
    }
    crossings.push_back(Crossing{v, JointCoords{L1, L2, 0.0}, e});
  }
  ri.crossings = static_cast<int>(crossings.size());
  if (crossings.empty()) {
    ri.status = SliceStatus::kEmpty;
    return ri;
  }
  if (crossings.size() != 2) {
    ri.status = SliceStatus::kMultipleIntervals;
    return ri;
  }
  const Crossing& lo = crossings[0].v < crossings[1].v ? crossings[0] : crossings[1];
  const Crossing& hi = crossings[0].v < crossings[1].v ? crossings[1] : crossings[0];
  ri.v_min = lo.v;
  ri.v_max = hi.v;
  ri.at_min = lo.q;
  ri.at_max = hi.q;
  ri.edge_min = lo.edge;
  ri.edge_max = hi.edge;
  ri.status = SliceStatus::kOk;
  return ri;
}

SliceStatus make_horizontal_workspace(const LegGeometry& g, const VerticalWorkspace& vw,
                                      double y, HorizontalWorkspace& out) {
  const RadialInterval ri = radial_interval(g, vw, y);
  if (ri.status != SliceStatus::kOk) return ri.status;
  out.v_min = ri.v_min;
  out.v_max = ri.v_max;
  out.theta3_min = g.theta3_min;
  out.theta3_max = g.theta3_max;
  out.y = y;
  return SliceStatus::kOk;
}

bool linearized_radial_interval(const VerticalWorkspace& vw, double y, double& v_min,
                                double& v_max) {
  bool any = false;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = vw.corners[i];
    const Eigen::Vector2d& b = vw.corners[(i + 1) % 4];
    if ((a(1) < y) == (b(1) < y)) continue;
    const double t = (y - a(1)) / (b(1) - a(1));
    const double v = a(0) + t * (b(0) - a(0));
    if (!any) {
      v_min = v_max = v;
      any = true;
    } else {
      v_min = std::min(v_min, v);
      v_max = std::max(v_max, v);
    }
  }
  return any && v_max > v_min;
}

std::vector<WorkspaceSlice> slice_table(const LegGeometry& g, const VerticalWorkspace& vw,
                                        double y0, double y1, int n) {
  n = std::max(n, 2);
  std::vector<WorkspaceSlice> rows;
  rows.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    WorkspaceSlice s;
    s.y = y0 + (y1 - y0) * k / (n - 1);
    const RadialInterval ri = radial_interval(g, vw, s.y);
    s.status = ri.status;
    s.v_min = ri.v_min;
    s.v_max = ri.v_max;
    rows.push_back(s);
  }
  return rows;
}

void build_workspace_table(const LegGeometry& g, const VerticalWorkspace& vw,
                           WorkspaceTable& table, double y0, double y1) {
  if (!(y1 > y0)) {
    y0 = vw.w_min + 1e-9;
    y1 = vw.w_max - 1e-9;
  }
  table = WorkspaceTable{};
  table.y_min = y0;
  table.y_max = y1;
  table.theta3_min = g.theta3_min;
  table.theta3_max = g.theta3_max;
  constexpr int K = WorkspaceTable::kSize;
  for (int k = 0; k < K; ++k) {
    const double y = y0 + (y1 - y0) * k / (K - 1);
    const RadialInterval ri = radial_interval(g, vw, y);
    const auto i = static_cast<std::size_t>(k);
    table.valid[i] = ri.status == SliceStatus::kOk;
    table.v_min[i] = ri.v_min;
    table.v_max[i] = ri.v_max;
  }
}

}  // namespace hexplorer
