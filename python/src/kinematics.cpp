// Leg kinematics over arrays of poses (kinematics/*.hpp): forward kinematics by Newton–
// Raphson (thesis §4.1.1, eqs. 4.6–4.9, 4.12–4.14), closed-form inverse kinematics
// (eqs. 4.15–4.19), joint and foot velocities (eq. 4.20), the workspace (§4.2.1).
// Each row is one pose; the loops run without the GIL.
#include <cmath>
#include <limits>

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include "bindings.hpp"
#include "hexplorer/kinematics/kinematics.hpp"
#include "hexplorer/kinematics/workspace.hpp"
#include "hexplorer/kinematics/workspace_builder.hpp"

namespace hexplorer::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using AnyArray = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;

/// The rows of a (3,) or (N, 3) array; `single` when it was one pose.
struct Poses {
  const double* data = nullptr;
  std::size_t n = 0;
  bool single = false;
};

Poses poses_of(const AnyArray& a, std::size_t cols, const char* what) {
  Poses p;
  p.data = a.data();
  if (a.ndim() == 1 && a.shape(0) == cols) {
    p.n = 1;
    p.single = true;
    return p;
  }
  if (a.ndim() == 2 && a.shape(1) == cols) {
    p.n = a.shape(0);
    return p;
  }
  std::string shape = "(";
  for (std::size_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
  throw nb::value_error((std::string(what) + ": wants shape (" + std::to_string(cols) + ",) or (N, " +
                         std::to_string(cols) + "), got " + shape + ")")
                            .c_str());
}

nb::object shaped(std::vector<double>&& v, const Poses& p, std::size_t cols) {
  if (p.single) return nb::cast(owned(std::move(v), {cols}));
  return nb::cast(owned(std::move(v), {p.n, cols}));
}
template <class T>
nb::object flags(std::vector<T>&& v, const Poses& p) {
  if (p.single) return nb::cast(v[0]);
  return nb::cast(owned(std::move(v), {p.n}));
}

nb::object bools(std::vector<unsigned char>&& v, const Poses& p) {
  if (p.single) return nb::cast(v[0] != 0);
  return nb::cast(owned_bools(std::move(v), {p.n}));
}

nb::tuple forward(const LegGeometry& g, const AnyArray& q_in, bool warm_start, double tolerance,
                  int max_iterations, bool info) {
  const Poses p = poses_of(q_in, 3, "forward_kinematics: q (L1, L2, theta3)");
  if (max_iterations < 0 || max_iterations > 1000)
    throw nb::value_error(("forward_kinematics: max_iterations wants 0..1000, got " + std::to_string(max_iterations)).c_str());
  FkOptions opt;
  opt.tolerance = tolerance;
  opt.max_iterations = max_iterations;
  std::vector<double> foot(3 * p.n), residual(info ? p.n : 0);
  std::vector<unsigned char> ok(p.n);
  std::vector<std::int32_t> iterations(info ? p.n : 0);
  {
    nb::gil_scoped_release unlocked;
    LegKinematicState st;
    reset_to_home(g, st);
    for (std::size_t k = 0; k < p.n; ++k) {
      if (!warm_start) reset_to_home(g, st);
      const double* q = p.data + 3 * k;
      const FkResult r = forward_kinematics(g, JointCoords{q[0], q[1], q[2]}, st, opt);
      const bool c = r.converged();
      ok[k] = c;
      foot[3 * k] = c ? st.p_LegFoot(0) : kNaN;
      foot[3 * k + 1] = c ? st.p_LegFoot(1) : kNaN;
      foot[3 * k + 2] = c ? st.p_LegFoot(2) : kNaN;
      if (info) {
        iterations[k] = r.iterations;
        residual[k] = r.residual;
      }
    }
  }
  nb::object conv = bools(std::move(ok), p);
  if (!info) return nb::make_tuple(shaped(std::move(foot), p, 3), conv);
  return nb::make_tuple(shaped(std::move(foot), p, 3), conv, flags(std::move(iterations), p),
                        flags(std::move(residual), p));
}

nb::tuple inverse(const LegGeometry& g, const AnyArray& foot_in, double theta3_hint) {
  const Poses p = poses_of(foot_in, 3, "inverse_kinematics: foot (x, y, z)");
  std::vector<double> q(3 * p.n);
  std::vector<std::int8_t> status(p.n);
  {
    nb::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < p.n; ++k) {
      const double* f = p.data + 3 * k;
      JointCoords j{kNaN, kNaN, kNaN};
      const IkStatus s = inverse_kinematics(g, Vec3<double>(f[0], f[1], f[2]), j, theta3_hint);
      status[k] = static_cast<std::int8_t>(s);
      q[3 * k] = j.L1, q[3 * k + 1] = j.L2, q[3 * k + 2] = j.theta3;
    }
  }
  return nb::make_tuple(shaped(std::move(q), p, 3), flags(std::move(status), p));
}

/// Joint rates from foot velocities (`to_joints`) or foot velocities from joint rates, at
/// the poses q (each by a cold-started FK).
nb::tuple velocities(const LegGeometry& g, const AnyArray& q_in, const AnyArray& v_in, bool to_joints) {
  const char* what = to_joints ? "joint_velocities" : "foot_velocity";
  const Poses p = poses_of(q_in, 3, what);
  const Poses v = poses_of(v_in, 3, what);
  if (v.n != p.n) throw nb::value_error((std::string(what) + ": q and the velocities differ in rows").c_str());
  std::vector<double> out(3 * p.n);
  std::vector<std::int8_t> status(p.n);
  {
    nb::gil_scoped_release unlocked;
    LegKinematicState st;
    for (std::size_t k = 0; k < p.n; ++k) {
      reset_to_home(g, st);
      const double* q = p.data + 3 * k;
      const double* w = v.data + 3 * k;
      Vec3<double> r = Vec3<double>::Zero();
      JacobianStatus s = JacobianStatus::kSingular;
      if (forward_kinematics(g, JointCoords{q[0], q[1], q[2]}, st).converged())
        s = to_joints ? joint_velocities(g, st, Vec3<double>(w[0], w[1], w[2]), r)
                      : foot_velocity(g, st, Vec3<double>(w[0], w[1], w[2]), r);
      status[k] = static_cast<std::int8_t>(s);
      out[3 * k] = r(0), out[3 * k + 1] = r(1), out[3 * k + 2] = r(2);
    }
  }
  return nb::make_tuple(shaped(std::move(out), p, 3), flags(std::move(status), p));
}

/// Points (N, 2) of (x, z) in {L}.
Poses points_of(const AnyArray& a, const char* what) { return poses_of(a, 2, what); }

}  // namespace

void bind_kinematics(nb::module_& m) {
  nb::enum_<FkStatus>(m, "FkStatus", nb::is_arithmetic(), "Why forward kinematics stopped.")
      .value("CONVERGED", FkStatus::kConverged)
      .value("MAX_ITERATIONS", FkStatus::kMaxIterations)
      .value("SINGULAR", FkStatus::kSingular)
      .value("INVALID_INPUT", FkStatus::kInvalidInput);
  nb::enum_<IkStatus>(m, "IkStatus", nb::is_arithmetic(), "Inverse kinematics outcome (eqs. 4.15–4.19).")
      .value("OK", IkStatus::kOk)
      .value("UNREACHABLE", IkStatus::kUnreachable)
      .value("OUTSIDE_LIMITS", IkStatus::kOutsideLimits)
      .value("INVALID_INPUT", IkStatus::kInvalidInput);
  nb::enum_<JacobianStatus>(m, "JacobianStatus", nb::is_arithmetic())
      .value("OK", JacobianStatus::kOk)
      .value("ILL_CONDITIONED", JacobianStatus::kIllConditioned)
      .value("SINGULAR", JacobianStatus::kSingular);

  m.def("forward_kinematics", &forward, nb::arg("geometry"), nb::arg("q"), nb::arg("warm_start") = false,
        nb::arg("tolerance") = 0.0, nb::arg("max_iterations") = 8, nb::arg("info") = false,
        "Forward kinematics (thesis §4.1.1: Newton–Raphson on the natural coordinates, eqs. 4.6–4.9; foot by "
        "eqs. 4.12–4.14).\n\nq: (3,) or (N, 3) rows (L1 [m], L2 [m], theta3 [rad]). Returns (foot, converged): "
        "foot (N, 3) in the leg frame {L} [m] (NaN where not converged), converged (N,) bool; with info=True "
        "also the Newton iterations and the final residual [m]. Each row starts cold from the home pose "
        "unless warm_start=True, which chains the rows like a 100 Hz controller (the last solution, "
        "extrapolated). tolerance [m] (0: 1e-10 m), max_iterations: FkOptions.");
  m.def("inverse_kinematics", &inverse, nb::arg("geometry"), nb::arg("foot"), nb::arg("theta3_hint") = 0.0,
        "Closed-form inverse kinematics (eqs. 4.15–4.19). foot: (3,) or (N, 3) in {L} [m]. Returns (q, status): "
        "q (N, 3) = (L1, L2, theta3) [m, m, rad] (NaN where unreachable), status (N,) IkStatus codes "
        "(OUTSIDE_LIMITS still gives q).");
  m.def(
      "joint_velocities",
      [](const LegGeometry& g, const AnyArray& q, const AnyArray& v) { return velocities(g, q, v, true); },
      nb::arg("geometry"), nb::arg("q"), nb::arg("v_foot"),
      "Joint rates (dL1, dL2 [m/s], dtheta3 [rad/s]) that move the foot at v_foot [m/s] in {L}, at the poses q "
      "(the inverse of eq. 4.20, §4.1.3). Returns (qdot, status) with JacobianStatus codes (zero rates where "
      "singular).");
  m.def(
      "foot_velocity",
      [](const LegGeometry& g, const AnyArray& q, const AnyArray& qd) { return velocities(g, q, qd, false); },
      nb::arg("geometry"), nb::arg("q"), nb::arg("qdot"),
      "Foot velocity in {L} [m/s] from joint rates at the poses q (eq. 4.20). Returns (v_foot, status).");

  nb::class_<VerticalWorkspace>(m, "VerticalWorkspace",
                                "The leg's vertical planar workspace (thesis Fig. 4.7a): its boundary traced along the "
                                "joint-limit edges.")
      .def_ro("w_min", &VerticalWorkspace::w_min, "lowest foot height [m]")
      .def_ro("w_max", &VerticalWorkspace::w_max, "highest foot height [m]")
      .def_ro("v_min", &VerticalWorkspace::v_min, "[m]")
      .def_ro("v_max", &VerticalWorkspace::v_max, "[m]")
      .def_ro("single_interval", &VerticalWorkspace::single_interval)
      .def_ro("no_fold", &VerticalWorkspace::no_fold)
      .def_prop_ro(
          "boundary",
          [](const VerticalWorkspace& w) {
            std::vector<double> b;
            b.reserve(4 * w.boundary.size());
            for (const VerticalBoundaryPoint& pt : w.boundary) b.insert(b.end(), {pt.v, pt.w, pt.L1, pt.L2});
            return owned(std::move(b), {w.boundary.size(), 4});
          },
          "closed boundary polyline, rows (v, w, L1, L2) [m]")
      .def_prop_ro(
          "corners",
          [](const VerticalWorkspace& w) {
            std::vector<double> c;
            for (const Eigen::Vector2d& x : w.corners) c.insert(c.end(), {x(0), x(1)});
            return owned(std::move(c), {4, 2});
          },
          "(v, w) of the joint-box corners (the linearized workspace, Fig. 4.9a) [m]");
  m.def(
      "vertical_workspace",
      [](const LegGeometry& g) {
        VerticalWorkspace w;
        std::string why;
        bool ok = false;
        {
          nb::gil_scoped_release unlocked;
          ok = compute_vertical_workspace(g, w, &why);
        }
        if (!ok) throw Error("vertical_workspace: " + why);
        return w;
      },
      nb::arg("geometry"), "Traces the vertical workspace (§4.2.1).");

  nb::class_<HorizontalWorkspace>(m, "HorizontalWorkspace",
                                  "The exact horizontal workspace at one foot height: the annular sector "
                                  "v in [v_min, v_max], theta3 in [theta3_min, theta3_max] (§4.2.1, Fig. 4.8). "
                                  "Points are (x, z) in {L} [m].")
      .def_ro("v_min", &HorizontalWorkspace::v_min, "[m]")
      .def_ro("v_max", &HorizontalWorkspace::v_max, "[m]")
      .def_ro("theta3_min", &HorizontalWorkspace::theta3_min, "[rad]")
      .def_ro("theta3_max", &HorizontalWorkspace::theta3_max, "[rad]")
      .def_ro("y", &HorizontalWorkspace::y, "foot height [m]")
      .def(
          "signed_distance",
          [](const HorizontalWorkspace& ws, const AnyArray& pts) {
            const Poses p = points_of(pts, "signed_distance: points (x, z)");
            std::vector<double> d(p.n);
            {
              nb::gil_scoped_release unlocked;
              for (std::size_t k = 0; k < p.n; ++k)
                d[k] = signed_distance(ws, Vec2<double>(p.data[2 * k], p.data[2 * k + 1]));
            }
            return flags(std::move(d), p);
          },
          nb::arg("points"), "Signed distance to the boundary [m]: negative inside.")
      .def(
          "contains",
          [](const HorizontalWorkspace& ws, const AnyArray& pts, double tol) {
            const Poses p = points_of(pts, "contains: points (x, z)");
            std::vector<unsigned char> in(p.n);
            for (std::size_t k = 0; k < p.n; ++k)
              in[k] = contains(ws, Vec2<double>(p.data[2 * k], p.data[2 * k + 1]), tol);
            return bools(std::move(in), p);
          },
          nb::arg("points"), nb::arg("tol") = 0.0, "Whether each point lies in the workspace (tol [m]).")
      .def(
          "ray_distance",
          [](const HorizontalWorkspace& ws, const AnyArray& pts, const AnyArray& dirs) {
            const Poses p = points_of(pts, "ray_distance: points (x, z)");
            const Poses u = points_of(dirs, "ray_distance: directions (x, z)");
            if (u.n != p.n) throw nb::value_error("ray_distance: points and directions differ in rows");
            std::vector<double> d(p.n);
            std::vector<std::int8_t> s(p.n);
            {
              nb::gil_scoped_release unlocked;
              for (std::size_t k = 0; k < p.n; ++k) {
                const RayResult r = ray_distance(ws, Vec2<double>(p.data[2 * k], p.data[2 * k + 1]),
                                                 Vec2<double>(u.data[2 * k], u.data[2 * k + 1]));
                d[k] = r.distance;
                s[k] = static_cast<std::int8_t>(r.status);
              }
            }
            return nb::make_tuple(flags(std::move(d), p), flags(std::move(s), p));
          },
          nb::arg("points"), nb::arg("directions"),
          "Distance [m] along each unit direction to the boundary, and the kind (0 exit from inside, 1 entry from "
          "outside, 2 none: inf): the temporal kinematic margin's geometry (§3.1.6).")
      .def("inscribed_circle",
           [](const HorizontalWorkspace& ws) {
             const CircleTpl<double> c = inscribed_circle(ws);
             return nb::make_tuple(Eigen::Vector2d(c.centre), c.radius);
           },
           "(centre (x, z), radius) of the largest inscribed circle [m] (Yoneda's foothold circle)")
      .def("centre", [](const HorizontalWorkspace& ws) { return Eigen::Vector2d(centre(ws)); },
           "the inscribed circle's centre (x, z) [m]")
      .def(
          "polygon",
          [](const HorizontalWorkspace& ws, double scale) {
            WorkspacePolygon poly = scaled(linearize(ws), scale);
            if (!poly.valid) throw Error("polygon: the workspace is too thin to linearize");
            std::vector<double> v;
            for (int k = 0; k < WorkspacePolygon::kVertices; ++k) v.insert(v.end(), {poly.vertex(0, k), poly.vertex(1, k)});
            return owned(std::move(v), {static_cast<std::size_t>(WorkspacePolygon::kVertices), 2});
          },
          nb::arg("scale") = 1.0,
          "The linearized polygon (§4.2.1, Fig. 4.9b) scaled about the centre: the constrained working volume "
          "(CWV) at scale < 1. Vertices (8, 2) of (x, z) [m], counter-clockwise.");

  m.def(
      "horizontal_workspace",
      [](const LegGeometry& g, double y) {
        VerticalWorkspace vw;
        std::string why;
        HorizontalWorkspace ws;
        SliceStatus s = SliceStatus::kFailed;
        {
          nb::gil_scoped_release unlocked;
          if (compute_vertical_workspace(g, vw, &why)) s = make_horizontal_workspace(g, vw, y, ws);
        }
        if (!why.empty()) throw Error("horizontal_workspace: " + why);
        if (s != SliceStatus::kOk)
          throw Error("horizontal_workspace: the slice at y = " + std::to_string(y) + " m is " + slice_status_name(s));
        return ws;
      },
      nb::arg("geometry"), nb::arg("y"), "The horizontal workspace at foot height y [m] in {L} (§4.2.1).");
  m.def(
      "workspace_slices",
      [](const LegGeometry& g, double y0, double y1, int n) {
        if (n < 2 || n > 1000000) throw nb::value_error("workspace_slices: n wants 2..1000000");
        VerticalWorkspace vw;
        std::string why;
        std::vector<WorkspaceSlice> t;
        {
          nb::gil_scoped_release unlocked;
          if (compute_vertical_workspace(g, vw, &why)) t = slice_table(g, vw, y0, y1, n);
        }
        if (!why.empty()) throw Error("workspace_slices: " + why);
        std::vector<double> y, lo, hi;
        std::vector<std::int8_t> st;
        for (const WorkspaceSlice& s : t) {
          y.push_back(s.y), lo.push_back(s.v_min), hi.push_back(s.v_max);
          st.push_back(static_cast<std::int8_t>(s.status));
        }
        const std::size_t k = t.size();
        nb::dict d;
        d["y"] = owned(std::move(y), {k});
        d["v_min"] = owned(std::move(lo), {k});
        d["v_max"] = owned(std::move(hi), {k});
        d["status"] = owned(std::move(st), {k});
        return d;
      },
      nb::arg("geometry"), nb::arg("y0"), nb::arg("y1"), nb::arg("n"),
      "Radial extent [v_min, v_max] of the horizontal workspace at n heights from y0 to y1 [m] (Fig. 4.7b); "
      "status 0 is one interval, 1 empty, 2 several intervals, 3 failed.");
}

}  // namespace hexplorer::python
