// Workspace (thesis §4.2.1): the vertical planar boundary from the joint limits, the exact
// horizontal slices (annular sectors), their linearized polygon, ray distances, centre.
#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

#include "hexplorer/kinematics/workspace_builder.hpp"
#include "hexplorer/kinematics/workspace.hpp"
#include "leg_fixture.hpp"

namespace hexplorer {
namespace {

using test::study_geometry;

constexpr double kLimitTol = 1e-9;  // the brief's "sits exactly on a joint limit"

const VerticalWorkspace& study_workspace() {
  static const VerticalWorkspace vw = [] {
    VerticalWorkspace w;
    std::string why;
    EXPECT_TRUE(compute_vertical_workspace(study_geometry(), w, &why)) << why;
    return w;
  }();
  return vw;
}

/// Distance of the joint vector to the nearest of the six limits, and which one.
double distance_to_a_limit(const LegGeometry& g, const JointCoords& q) {
  const double d[] = {std::abs(q.L1 - g.L1_min), std::abs(q.L1 - g.L1_max),
                      std::abs(q.L2 - g.L2_min), std::abs(q.L2 - g.L2_max),
                      std::abs(q.theta3 - g.theta3_min), std::abs(q.theta3 - g.theta3_max)};
  return *std::min_element(std::begin(d), std::end(d));
}

std::vector<double> heights_with_width(const LegGeometry& g, const VerticalWorkspace& vw,
                                       double min_width, int n = 40) {
  std::vector<double> ys;
  for (int k = 0; k < n; ++k) {
    const double y = vw.w_min + (vw.w_max - vw.w_min) * (k + 0.5) / n;
    const RadialInterval ri = radial_interval(g, vw, y);
    if (ri.status == SliceStatus::kOk && ri.v_max - ri.v_min >= min_width) ys.push_back(y);
  }
  return ys;
}

TEST(Workspace, SlicesAreSingleIntervalsBelowTheTopBandAndTheMapDoesNotFold) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  EXPECT_TRUE(vw.no_fold) << vw.report;
  EXPECT_EQ(vw.boundary.size(), 4u * 400u);
  EXPECT_LE(vw.max_fk_iterations, 3);  // warm-started Newton along the edges
  EXPECT_NEAR(vw.corners[0](1), vw.w_min, 1e-12);  // home (both screws short) is lowest
  // Whether every horizontal line cuts the region once: reported, and consistent with
  // what radial_interval finds at each height.
  std::cout << "turning heights of w around the boundary:";
  for (double w : vw.turning_heights) std::cout << ' ' << w;
  std::cout << " m; single interval below " << vw.single_interval_below << " m\n";
  EXPECT_EQ(vw.single_interval, vw.turning_heights.size() == 2);
  EXPECT_EQ(vw.single_interval, vw.report.empty()) << vw.report;
  // The support and transfer heights of interest are well inside the single-interval band.
  EXPECT_GT(vw.single_interval_below, -0.21);
  for (int k = 1; k < 400; ++k) {
    const double y = vw.w_min + (vw.w_max - vw.w_min) * k / 400.0;
    const RadialInterval ri = radial_interval(g, vw, y);
    if (y < vw.single_interval_below - 1e-9) {
      EXPECT_EQ(ri.status, SliceStatus::kOk) << y;
    }
    if (ri.status == SliceStatus::kMultipleIntervals) {
      EXPECT_FALSE(vw.single_interval);
      EXPECT_GE(y, vw.single_interval_below - 1e-9);
      EXPECT_EQ(ri.crossings % 2, 0);
      EXPECT_GT(ri.crossings, 2);
    }
  }
}

TEST(Workspace, VerticalBoundaryPointsSitOnTheirJointLimit) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  for (const auto& p : vw.boundary) {
    JointCoords q;
    const IkStatus s = inverse_kinematics(g, Vec3<double>(p.v, p.w, 0.0), q);
    ASSERT_EQ(s, IkStatus::kOk) << "v " << p.v << " w " << p.w;
    const double held = (p.edge == WorkspaceEdge::kL1Min)   ? q.L1 - g.L1_min
                        : (p.edge == WorkspaceEdge::kL1Max) ? q.L1 - g.L1_max
                        : (p.edge == WorkspaceEdge::kL2Min) ? q.L2 - g.L2_min
                                                            : q.L2 - g.L2_max;
    EXPECT_LE(std::abs(held), kLimitTol) << edge_name(p.edge);
    EXPECT_NEAR(q.L1, p.L1, kLimitTol);
    EXPECT_NEAR(q.L2, p.L2, kLimitTol);
  }
}

TEST(Workspace, SliceEndsSitOnJointLimitsAndSeparateReachableFromNot) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  const double delta = 1e-6;  // [m] "just" inside/outside
  const auto ys = heights_with_width(g, vw, 20 * delta, 60);
  ASSERT_GT(ys.size(), 50u);
  for (double y : ys) {
    const RadialInterval ri = radial_interval(g, vw, y);
    ASSERT_EQ(ri.status, SliceStatus::kOk);
    EXPECT_EQ(ri.crossings, 2);
    for (double v : {ri.v_min, ri.v_max}) {
      JointCoords q;
      ASSERT_EQ(inverse_kinematics(g, Vec3<double>(v, y, 0.0), q), IkStatus::kOk);
      EXPECT_LE(distance_to_a_limit(g, q), kLimitTol) << "y " << y << " v " << v;
    }
    JointCoords q;
    EXPECT_EQ(inverse_kinematics(g, Vec3<double>(ri.v_min + delta, y, 0.0), q), IkStatus::kOk);
    EXPECT_EQ(inverse_kinematics(g, Vec3<double>(ri.v_max - delta, y, 0.0), q), IkStatus::kOk);
    EXPECT_NE(inverse_kinematics(g, Vec3<double>(ri.v_min - delta, y, 0.0), q), IkStatus::kOk);
    EXPECT_NE(inverse_kinematics(g, Vec3<double>(ri.v_max + delta, y, 0.0), q), IkStatus::kOk);
  }
  EXPECT_EQ(radial_interval(g, vw, vw.w_min - 1e-3).status, SliceStatus::kEmpty);
  EXPECT_EQ(radial_interval(g, vw, vw.w_max + 1e-3).status, SliceStatus::kEmpty);
}

// Points on the four pieces of a horizontal slice's boundary (corners excluded), with the
// outward normal there.
struct BoundarySample {
  Vec2<double> p, n_out;
};
std::vector<BoundarySample> boundary_samples(const HorizontalWorkspace& ws, int n) {
  std::vector<BoundarySample> out;
  for (int k = 1; k < n; ++k) {
    const double t3 = ws.theta3_min + (ws.theta3_max - ws.theta3_min) * k / n;
    const Vec2<double> r = radial_direction(t3);
    out.push_back({ws.v_max * r, r});
    out.push_back({ws.v_min * r, -r});
    const double v = ws.v_min + (ws.v_max - ws.v_min) * k / n;
    // θ3 grows clockwise in (x, z): d(radial)/dθ3 = (−sin, −cos); outward at θ3_max is +that.
    const Vec2<double> t_max(-std::sin(ws.theta3_max), -std::cos(ws.theta3_max));
    const Vec2<double> t_min(-std::sin(ws.theta3_min), -std::cos(ws.theta3_min));
    out.push_back({horizontal_from_polar(v, ws.theta3_max), t_max});
    out.push_back({horizontal_from_polar(v, ws.theta3_min), -t_min});
  }
  return out;
}

TEST(Workspace, HorizontalSliceBoundaryIsOnJointLimitsAndSeparatesReachable) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  for (double y : {-0.22, -0.23, -0.24, -0.25}) {
    HorizontalWorkspace ws;
    ASSERT_EQ(make_horizontal_workspace(g, vw, y, ws), SliceStatus::kOk) << y;
    for (const auto& b : boundary_samples(ws, 25)) {
      JointCoords q;
      const Vec3<double> p3(b.p(0), y, b.p(1));
      ASSERT_EQ(inverse_kinematics(g, p3, q), IkStatus::kOk) << y;
      EXPECT_LE(distance_to_a_limit(g, q), kLimitTol) << "y " << y;
      const Vec2<double> in = b.p - 1e-6 * b.n_out, out = b.p + 1e-6 * b.n_out;
      EXPECT_EQ(inverse_kinematics(g, Vec3<double>(in(0), y, in(1)), q), IkStatus::kOk);
      EXPECT_NE(inverse_kinematics(g, Vec3<double>(out(0), y, out(1)), q), IkStatus::kOk);
      EXPECT_TRUE(contains(ws, in));
      EXPECT_FALSE(contains(ws, out));
      EXPECT_NEAR(signed_distance(ws, in), -1e-6, 1e-12);
      EXPECT_NEAR(signed_distance(ws, out), 1e-6, 1e-12);
    }
  }
}

// Brute-force march: contains() at steps of h along the ray.  The exact crossing must lie
// in the bracket [t_last_same, t_first_changed]: the march resolves it to h; the closed
// form is exact up to rounding (≈ 1e-16 m), so the bracket is widened by 1e-12 m only.
template <typename Region>
void check_rays(const Region& region, const Vec2<double>& lo, const Vec2<double>& hi,
                unsigned seed, int n_rays, int& n_exit, int& n_entry) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(lo(0), hi(0)), uz(lo(1), hi(1)), ua(0, 2 * kPi<double>);
  const double h = 2e-5, t_max = 0.5;
  for (int i = 0; i < n_rays; ++i) {
    const Vec2<double> p(ux(rng), uz(rng));
    const double a = ua(rng);
    const Vec2<double> u(std::cos(a), std::sin(a));
    const RayResult r = ray_distance(region, p, u);
    const bool inside = contains(region, p);
    double t_change = -1;
    for (int k = 1; k * h <= t_max; ++k) {
      if (contains(region, Vec2<double>(p + (k * h) * u)) != inside) {
        t_change = k * h;
        break;
      }
    }
    if (inside) {
      ASSERT_EQ(r.status, RayStatus::kExit);
      ++n_exit;
    } else if (t_change < 0) {
      EXPECT_EQ(r.status, RayStatus::kNone) << "p " << p.transpose() << " u " << u.transpose();
      continue;
    } else {
      ASSERT_EQ(r.status, RayStatus::kEntry);
      ++n_entry;
    }
    ASSERT_GT(t_change, 0) << "the march never left the region";
    EXPECT_GE(r.distance, t_change - h - 1e-12);
    EXPECT_LE(r.distance, t_change + 1e-12);
    // Euclidean distance never exceeds a distance along a ray.
    if (inside) {
      EXPECT_LE(-signed_distance(region, p), r.distance + 1e-12);
    }
  }
}

TEST(Workspace, RayDistanceAgreesWithBruteForceMarch) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  for (double y : {-0.22, -0.24}) {
    HorizontalWorkspace ws;
    ASSERT_EQ(make_horizontal_workspace(g, vw, y, ws), SliceStatus::kOk);
    int ne = 0, nn = 0;
    check_rays(ws, Vec2<double>(0.0, -0.1), Vec2<double>(0.2, 0.1), 7, 400, ne, nn);
    EXPECT_GT(ne, 25);
    EXPECT_GT(nn, 25);
    const WorkspacePolygon poly = scaled(linearize<8>(ws), 0.9);
    ne = nn = 0;
    check_rays(poly, Vec2<double>(0.0, -0.1), Vec2<double>(0.2, 0.1), 11, 400, ne, nn);
    EXPECT_GT(ne, 25);
    EXPECT_GT(nn, 25);
  }
}

TEST(Workspace, RayExitPointsSitOnJointLimits) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  HorizontalWorkspace ws;
  ASSERT_EQ(make_horizontal_workspace(g, vw, -0.24, ws), SliceStatus::kOk);
  const Vec2<double> c = centre(ws);
  for (int k = 0; k < 72; ++k) {
    const double a = 2 * kPi<double> * k / 72 + 0.01;
    const Vec2<double> u(std::cos(a), std::sin(a));
    const RayResult r = ray_distance(ws, c, u);
    ASSERT_EQ(r.status, RayStatus::kExit);
    const Vec2<double> e = c + r.distance * u;
    JointCoords q;
    ASSERT_EQ(inverse_kinematics(g, Vec3<double>(e(0), ws.y, e(1)), q), IkStatus::kOk);
    EXPECT_LE(distance_to_a_limit(g, q), kLimitTol);
  }
  // From the boundary heading outward: zero; u = 0: none.
  const Vec2<double> on = horizontal_from_polar(ws.v_max, 0.0);
  EXPECT_NEAR(ray_distance(ws, on, Vec2<double>(1, 0)).distance, 0.0, 1e-15);
  EXPECT_EQ(ray_distance(ws, c, Vec2<double>(0, 0)).status, RayStatus::kNone);
}

TEST(Workspace, LinearizedPolygonScaledBySAtMostOneIsInsideTheExactRegion) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0, 1);
  int heights = 0;
  for (double y : heights_with_width(g, vw, 1e-3, 50)) {
    HorizontalWorkspace ws;
    ASSERT_EQ(make_horizontal_workspace(g, vw, y, ws), SliceStatus::kOk);
    const WorkspacePolygon base = linearize<8>(ws);
    if (!base.valid) continue;  // too thin for the tangent inner edge
    ++heights;
    EXPECT_TRUE(contains(base, base.centre));
    for (double s : {1.0, 0.9, 0.7, 0.5}) {
      const WorkspacePolygon poly = scaled(base, s);
      for (int k = 0; k < WorkspacePolygon::kVertices; ++k) {
        const Vec2<double> a = poly.vertex.col(k);
        const Vec2<double> b = poly.vertex.col((k + 1) % WorkspacePolygon::kVertices);
        for (int j = 0; j <= 20; ++j) {
          const Vec2<double> p = a + (j / 20.0) * (b - a);
          EXPECT_TRUE(contains(ws, p, 1e-12)) << "y " << y << " s " << s;
          // the whole polygon is inside, so points between boundary and centre too
          const Vec2<double> q = poly.centre + u01(rng) * (p - poly.centre);
          EXPECT_TRUE(contains(ws, q, 1e-12));
        }
      }
    }
  }
  EXPECT_GT(heights, 30);
  // The chord variant is not conservative: its inner edge cuts inside v_min.
  HorizontalWorkspace ws;
  ASSERT_EQ(make_horizontal_workspace(g, vw, -0.24, ws), SliceStatus::kOk);
  const WorkspacePolygon chord = linearize<8>(ws, InnerEdge::kChord);
  const Vec2<double> mid = 0.5 * (chord.vertex.col(0) + chord.vertex.col(7));
  EXPECT_TRUE(contains(chord, mid, 1e-12));
  EXPECT_FALSE(contains(ws, mid));
}

TEST(Workspace, ThesisLinearizedVerticalWorkspaceConservativeHeights) {
  // The thesis linearizes the vertical workspace (Fig. 4.9a) and calls the result
  // conservative at low feet.  Report where the corner quadrilateral's cut lies inside
  // the exact cut for this geometry.
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  std::ostringstream os;
  double lo_cons = 1, hi_cons = -1;
  int n = 0, n_cons = 0;
  for (int k = 0; k <= 56; ++k) {
    const double y = -0.259 + 0.001 * k;
    const RadialInterval ri = radial_interval(g, vw, y);
    double a = 0, b = 0;
    if (ri.status != SliceStatus::kOk || !linearized_radial_interval(vw, y, a, b)) continue;
    ++n;
    const bool cons = a >= ri.v_min - 1e-12 && b <= ri.v_max + 1e-12;
    if (cons) {
      ++n_cons;
      lo_cons = std::min(lo_cons, y);
      hi_cons = std::max(hi_cons, y);
    }
    os << "y " << y << ": exact [" << ri.v_min << ", " << ri.v_max << "], linearized [" << a
       << ", " << b << "]" << (cons ? " conservative" : " relaxed") << '\n';
  }
  std::cout << os.str() << "conservative on " << n_cons << "/" << n << " heights in [" << lo_cons
            << ", " << hi_cons << "] m\n";
  RecordProperty("conservative_heights", std::to_string(n_cons) + "/" + std::to_string(n));
  EXPECT_GT(n, 40);
}

TEST(Workspace, CentreIsTheInscribedCircleCentreAndInside) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  for (double y : heights_with_width(g, vw, 1e-3, 30)) {
    HorizontalWorkspace ws;
    ASSERT_EQ(make_horizontal_workspace(g, vw, y, ws), SliceStatus::kOk);
    const CircleTpl<double> c = inscribed_circle(ws);
    EXPECT_TRUE(contains(ws, c.centre));
    // The centroid is not a usable centre: on the thin bottom slices it falls inside the
    // arc's concavity, outside the region (sin α/α pulls it in by 4.5 % at α = 30°).
    if (ws.v_max - ws.v_min > 0.02) {
      EXPECT_TRUE(contains(ws, centroid(ws)));
    }
    EXPECT_NEAR(-signed_distance(ws, c.centre), c.radius, 1e-12);
    // No grid point has more clearance (brute force over the sector, polar grid).
    double best = 0;
    for (int i = 0; i <= 60; ++i)
      for (int j = 0; j <= 60; ++j) {
        const Vec2<double> p = horizontal_from_polar(
            ws.v_min + (ws.v_max - ws.v_min) * i / 60.0,
            ws.theta3_min + (ws.theta3_max - ws.theta3_min) * j / 60.0);
        best = std::max(best, -signed_distance(ws, p));
      }
    EXPECT_LE(best, c.radius + 1e-12) << "y " << y;
  }
  // A wide hip span with a thin ring makes the edges bind: r = v_max / (1 + sin α).
  HorizontalWorkspace thin{0.01, 0.2, -0.2, 0.2, -0.24};
  const CircleTpl<double> c = inscribed_circle(thin);
  EXPECT_NEAR(c.centre.norm(), 0.2 / (1 + std::sin(0.2)), 1e-12);
  EXPECT_NEAR(-signed_distance(thin, c.centre), c.radius, 1e-12);
}

TEST(Workspace, SliceTableInterpolatesTheExactSlices) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  WorkspaceTable t;
  build_workspace_table(g, vw, t, -0.258, -0.205);
  // Away from the corner heights, where v_max(y) or v_min(y) switches edges and has a
  // kink (linear interpolation then errs by up to |Δslope| h / 4).
  auto near_corner = [&](double y) {
    for (const auto& c : vw.corners)
      if (std::abs(y - c(1)) < 2 * (t.y_max - t.y_min) / (WorkspaceTable::kSize - 1)) return true;
    return false;
  };
  for (double y = -0.255; y <= -0.205; y += 0.0013) {
    if (near_corner(y) || y >= vw.single_interval_below) continue;
    HorizontalWorkspace a, e;
    ASSERT_TRUE(slice_at(t, y, a));
    ASSERT_EQ(make_horizontal_workspace(g, vw, y, e), SliceStatus::kOk);
    // Grid step h = 0.84 mm; error ≲ h² |v''| / 8: |v''| ≲ 200 /m below the upper corner
    // heights (→ 2e-5 m), up to ≈ 1000 /m on the strongly curved top (→ 1e-4 m).
    const double tol = y < -0.212 ? 2e-5 : 1e-4;
    EXPECT_NEAR(a.v_min, e.v_min, tol) << y;
    EXPECT_NEAR(a.v_max, e.v_max, tol) << y;
  }
  HorizontalWorkspace dummy;
  EXPECT_FALSE(slice_at(t, -0.3, dummy));
}

TEST(Workspace, RealTimePrimitivesDoNotAllocateAndWorkInFloat) {
  const LegGeometry g = study_geometry();
  const VerticalWorkspace& vw = study_workspace();
  HorizontalWorkspace ws;
  ASSERT_EQ(make_horizontal_workspace(g, vw, -0.24, ws), SliceStatus::kOk);
  WorkspaceTable table;
  build_workspace_table(g, vw, table);
  Eigen::internal::set_is_malloc_allowed(false);
  const Vec2<double> c = centre(ws);
  const WorkspacePolygon poly = scaled(linearize<8>(ws), 0.8);
  const RayResult r1 = ray_distance(ws, c, Vec2<double>(1, 0));
  const RayResult r2 = ray_distance(poly, c, Vec2<double>(1, 0));
  const double sd = signed_distance(ws, c) + signed_distance(poly, c);
  HorizontalWorkspace from_table;
  const bool ok = slice_at(table, -0.24, from_table);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(ok);
  EXPECT_LT(sd, 0);
  EXPECT_LT(r2.distance, r1.distance);

  const HorizontalWorkspacef wf{float(ws.v_min), float(ws.v_max), float(ws.theta3_min),
                                float(ws.theta3_max), -0.24f};
  const Vec2<float> cf = centre(wf);
  EXPECT_NEAR(cf(0), c(0), 1e-5);
  const RayResultTpl<float> rf = ray_distance(wf, cf, Vec2<float>(1, 0));
  EXPECT_NEAR(rf.distance, r1.distance, 1e-5);
  const WorkspacePolygonTpl<float, 8> pf = linearize<8>(wf);
  EXPECT_TRUE(contains(pf, cf));
}

}  // namespace
}  // namespace hexplorer
