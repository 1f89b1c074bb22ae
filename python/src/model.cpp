// The robot model (kinematics/robot_model.hpp) and its description file
// (description/robot_description.hpp): load, read, write.  The model is immutable: every
// property is read-only, and arrays (com, inertia) are views into it.
#include <fstream>
#include <sstream>

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include "bindings.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::python {
namespace {

RobotModel load(const std::string& path) {
  description::LoadResult r = description::load_robot_model(path);
  if (!r) throw Error(r.error.message());
  return std::move(*r.model);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void bind_model(nb::module_& m) {
  using nb::rv_policy;
  nb::class_<Inertial>(m, "Inertial", "Mass properties of one rigid body in its own frame (thesis axes, y up).")
      .def_ro("mass", &Inertial::mass, "[kg]")
      .def_prop_ro(
          "com",
          [](nb::handle self) {
            const Inertial& i = nb::cast<const Inertial&>(self);
            return nb::ndarray<nb::numpy, const double>(i.com.data(), {3}, self);
          },
          "centre of mass [m], a read-only view (3,)")
      .def_prop_ro(
          "inertia",
          [](nb::handle self) {
            const Inertial& i = nb::cast<const Inertial&>(self);
            return nb::ndarray<nb::numpy, const double>(i.inertia.data(), {3, 3}, self, {1, 3});  // column-major
          },
          "inertia about the COM [kg m²], a read-only view (3, 3)");

  nb::class_<ActuatorModel>(m, "ActuatorModel", "One DC motor, gearbox and drive (lead screw or hip axle).")
      .def_ro("counts_per_unit", &ActuatorModel::counts_per_unit, "encoder counts per metre (screws) or radian (hip)")
      .def_ro("counts_per_motor_rev", &ActuatorModel::counts_per_motor_rev)
      .def_ro("max_speed", &ActuatorModel::max_speed, "no-load joint speed at full PWM [m/s or rad/s]")
      .def_ro("max_force", &ActuatorModel::max_force, "stall force [N] or torque [N m]")
      .def_ro("backlash", &ActuatorModel::backlash, "[m or rad]")
      .def_ro("back_drivable", &ActuatorModel::back_drivable);

  nb::class_<FootSpring>(m, "FootSpring", "The spring-loaded foot (thesis Fig. 2.5).")
      .def_ro("travel", &FootSpring::travel, "[m]")
      .def_ro("stiffness", &FootSpring::stiffness, "[N/m]")
      .def_ro("preload", &FootSpring::preload, "[N]")
      .def_ro("radius", &FootSpring::radius, "[m]")
      .def_ro("damping", &FootSpring::damping, "[N s/m]");

  nb::class_<LegGeometry>(m, "LegGeometry",
                          "Geometry and joint limits of one leg (thesis §2.1, §4.1, Fig. 4.4): R1..R7 [m], the "
                          "screw ranges [m] and the hip range [rad].")
      .def_ro("R1", &LegGeometry::R1, "thigh: coupler midpoint to the body pivot [m]")
      .def_ro("R2", &LegGeometry::R2, "foot below the coupler midpoint [m]")
      .def_ro("R3", &LegGeometry::R3, "fixed end of screw L1, (R3, 0) [m]")
      .def_ro("R4", &LegGeometry::R4, "fixed end of screw L2, (R4, 0) [m]")
      .def_ro("R5", &LegGeometry::R5, "coupler length [m]")
      .def_ro("R6", &LegGeometry::R6, "body pivot height [m]")
      .def_ro("R7", &LegGeometry::R7, "body pivot radial offset [m]")
      .def_ro("L1_min", &LegGeometry::L1_min, "[m]")
      .def_ro("L1_max", &LegGeometry::L1_max, "[m]")
      .def_ro("L2_min", &LegGeometry::L2_min, "[m]")
      .def_ro("L2_max", &LegGeometry::L2_max, "[m]")
      .def_ro("theta3_min", &LegGeometry::theta3_min, "[rad]")
      .def_ro("theta3_max", &LegGeometry::theta3_max, "[rad]")
      .def_ro("assembly_sign", &LegGeometry::assembly_sign,
              "sign of det ∂(L1, L2)/∂(θ1, θ2) on the branch the leg is assembled in")
      .def_prop_ro(
          "lengths",
          [](const LegGeometry& g) {
            nb::dict d;
            d["R1"] = g.R1, d["R2"] = g.R2, d["R3"] = g.R3, d["R4"] = g.R4;
            d["R5"] = g.R5, d["R6"] = g.R6, d["R7"] = g.R7;
            return d;
          },
          "R1..R7 as a dict [m]")
      .def_prop_ro(
          "ranges",
          [](const LegGeometry& g) {
            nb::dict d;
            d["L1"] = std::pair(g.L1_min, g.L1_max);
            d["L2"] = std::pair(g.L2_min, g.L2_max);
            d["theta3"] = std::pair(g.theta3_min, g.theta3_max);
            return d;
          },
          "joint ranges as a dict of (min, max): L1, L2 [m], theta3 [rad]");

  nb::class_<LegModel>(m, "LegModel", "One leg: its place on the body, mechanism, drives and mass properties.")
      .def_ro("number", &LegModel::index, "leg number 1..6 (the thesis's numbering)")
      .def_ro("delta", &LegModel::delta, "δ_i, the leg's angle about the body y axis [rad]")
      .def_ro("geometry", &LegModel::geometry, rv_policy::reference_internal)
      .def_ro("home_L1", &LegModel::home_L1, "[m]")
      .def_ro("home_L2", &LegModel::home_L2, "[m]")
      .def_ro("home_theta3", &LegModel::home_theta3, "[rad]")
      .def_ro("screw1", &LegModel::screw1, rv_policy::reference_internal)
      .def_ro("screw2", &LegModel::screw2, rv_policy::reference_internal)
      .def_ro("hip", &LegModel::hip, rv_policy::reference_internal)
      .def_ro("thigh", &LegModel::thigh, rv_policy::reference_internal)
      .def_ro("shank", &LegModel::shank, rv_policy::reference_internal)
      .def_ro("hip_link", &LegModel::hip_link, rv_policy::reference_internal)
      .def_ro("foot_link", &LegModel::foot_link, rv_policy::reference_internal)
      .def_ro("foot", &LegModel::foot, rv_policy::reference_internal)
      .def_prop_ro(
          "mass",
          [](const LegModel& l) { return l.thigh.mass + l.shank.mass + l.hip_link.mass + l.foot_link.mass; },
          "the leg's links [kg]");

  nb::class_<RobotModel>(m, "RobotModel",
                         "The immutable robot model (kinematics/robot_model.hpp), loaded by load_robot_model.")
      .def_ro("name", &RobotModel::name)
      .def_ro("source", &RobotModel::source, "the file it was loaded from")
      .def_ro("rho", &RobotModel::rho, "ρ, body radius of the hip axes [m]")
      .def_ro("ring_radius", &RobotModel::ring_radius, "[m]")
      .def_ro("ring_separation", &RobotModel::ring_separation, "[m]")
      .def_ro("body", &RobotModel::body, rv_policy::reference_internal)
      .def_ro("u_max", &RobotModel::u_max, "transfer-foot speed limit U_max (§3.1.3) [m/s]")
      .def_prop_ro("total_mass", &RobotModel::total_mass, "[kg]")
      .def_prop_ro(
          "legs",
          [](nb::handle self) {
            RobotModel& r = nb::cast<RobotModel&>(self);
            nb::list legs;
            for (LegModel& leg : r.legs) legs.append(nb::cast(&leg, rv_policy::reference_internal, self));
            return nb::tuple(legs);
          },
          "legs 1..6 as a tuple (legs[0] is leg 1), views into the model")
      .def(
          "leg",
          [](nb::handle self, int number) {
            if (number < 1 || number > 6)
              throw nb::index_error(("leg: wants a leg number in 1..6, got " + std::to_string(number)).c_str());
            RobotModel& r = nb::cast<RobotModel&>(self);
            return nb::cast(&r.legs[static_cast<std::size_t>(number - 1)], rv_policy::reference_internal, self);
          },
          nb::arg("number"), "leg `number` (1..6)")
      .def("__repr__", [](const RobotModel& r) {
        return "<RobotModel '" + r.name + "' from " + r.source + ", " + std::to_string(r.total_mass()) + " kg>";
      });

  m.def("load_robot_model", &load, nb::arg("path"),
        "Loads and validates a robot description (URDF with <hexplorer:mechanism>). Raises hexplorer.Error "
        "with 'file:line: element: reason' on a bad file.");
  m.def(
      "load_robot_model_from_string",
      [](const std::string& xml, const std::string& name) {
        description::LoadResult r = description::load_robot_model_from_string(xml, name);
        if (!r) throw Error(r.error.message());
        return std::move(*r.model);
      },
      nb::arg("xml"), nb::arg("name") = "<string>", "The same from the text; `name` stands for the file in errors.");
  m.def(
      "write_robot_model",
      [](const RobotModel& model, const std::string& original, const std::string& out) {
        const std::string xml = read_text(original);
        description::WriteResult w = description::write_robot_model(model, xml, original);
        if (!w) throw Error(w.error.message());
        if (!out.empty()) {
          std::ofstream f(out, std::ios::binary);
          if (!(f << *w.xml) || !f.flush()) throw Error(out + ": cannot be written");
        }
        return *w.xml;
      },
      nb::arg("model"), nb::arg("original"), nb::arg("out") = "",
      "Rewrites the description file `original` so it describes `model`'s R1..R7 and screw ranges (the "
      "numbers a calibration changes); writes it to `out` when given and returns the text. The text is "
      "re-loaded first: a model that does not assemble raises hexplorer.Error.");
}

}  // namespace hexplorer::python
