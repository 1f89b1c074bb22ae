// The wave gait (gait/*.hpp): relative phases ψ_i(α, β) (eqs. 3.15–3.18, Table 3.2), the
// duty factor β (eq. 3.12), and the brain and leg gait steps for scripting a gait tick by
// tick (§5.1).
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include "bindings.hpp"
#include "hexplorer/gait/brain.hpp"
#include "hexplorer/gait/duty_factor.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/gait/relative_phase.hpp"

namespace hexplorer::python {
namespace {

/// The brain of one robot: its model and its state (gait/brain.hpp).
struct Brain {
  gait::BrainModel model;
  gait::BrainState state;
};

/// The gait of one leg: its model and its state (gait/leg_gait.hpp).
struct LegGait {
  gait::LegGaitModel model;
  gait::LegGaitState state;
};

gait::GaitModels make_models(const RobotModel& robot, const gait::GaitConfig& config) {
  gait::GaitModels out;
  std::string why;
  if (!gait::make_gait_models(robot, config, out, &why)) throw Error("make_gait_models: " + why);
  return out;
}

}  // namespace

/// GaitConfig with its margin and foothold methods by name (the hexplorer-sim option values).
void bind_gait_config(nb::module_& m) {
  nb::class_<gait::GaitConfig>(m, "GaitConfig", "The gait's configuration (gait/gait_builder.hpp): what a user chooses.")
      .def(nb::init<>())
      .def_prop_rw(
          "margin", [](const gait::GaitConfig& c) { return std::string(gait::margin_method_name(c.margin)); },
          [](gait::GaitConfig& c, const std::string& s) {
            if (!gait::parse_margin_method(s, c.margin))
              throw Error("GaitConfig.margin: wants first, quadratic or exact (got '" + s + "')");
          },
          "temporal kinematic margin: first (eq. 3.27), quadratic (eqs. 4.25–4.27) or exact")
      .def_prop_rw(
          "foothold", [](const gait::GaitConfig& c) { return std::string(gait::foothold_method_name(c.foothold)); },
          [](gait::GaitConfig& c, const std::string& s) {
            if (!gait::parse_foothold_method(s, c.foothold))
              throw Error("GaitConfig.foothold: wants circle or margin (got '" + s + "')");
          },
          "foothold selection: circle (Yoneda, §3.1.6) or margin (§4.2.3)")
      .def_rw("cwv_scale", &gait::GaitConfig::cwv_scale, "constrained working volume scale (§4.2.1)")
      .def_rw("y_support", &gait::GaitConfig::y_support, "support foot height in {L} [m]")
      .def_rw("step_height", &gait::GaitConfig::step_height,
              "transfer step height: the foot's apex above the support height [m]")
      .def_rw("epsilon", &gait::GaitConfig::epsilon, "transfer legs' phase increment ε (§5.1)")
      .def_rw("gait_rate", &gait::GaitConfig::gait_rate, "brain rate [Hz]")
      .def_rw("input_cutoff", &gait::GaitConfig::input_cutoff, "input filter cut-off [Hz] (§3.2, eq. 3.31)")
      .def_rw("signed_period", &gait::GaitConfig::signed_period, "Orin's signed kinematic period (§3.2)")
      .def_rw("circle_fraction", &gait::GaitConfig::circle_fraction,
              "Yoneda's foothold circle radius as a fraction of the CWV's inscribed circle");
}

void bind_gait(nb::module_& m) {
  nb::class_<gait::BodyInputs>(m, "BodyInputs", "The supervisory input I(t) = {v_x, v_z, ω_y, heave} (eq. 3.1).")
      .def(nb::init<>())
      .def(
          "__init__",
          [](gait::BodyInputs* self, double vx, double vz, double wy, double heave) {
            new (self) gait::BodyInputs{vx, vz, wy, heave};
          },
          nb::arg("vx") = 0.0, nb::arg("vz") = 0.0, nb::arg("wy") = 0.0, nb::arg("heave") = 0.0)
      .def_rw("vx", &gait::BodyInputs::vx, "body velocity along x_B [m/s]")
      .def_rw("vz", &gait::BodyInputs::vz, "body velocity along z_B [m/s]")
      .def_rw("wy", &gait::BodyInputs::wy, "yaw rate about y_B [rad/s]")
      .def_rw("heave", &gait::BodyInputs::heave, "body height offset [m]")
      .def("__repr__", [](const gait::BodyInputs& I) {
        return "BodyInputs(vx=" + std::to_string(I.vx) + ", vz=" + std::to_string(I.vz) + ", wy=" +
               std::to_string(I.wy) + ", heave=" + std::to_string(I.heave) + ")";
      });
  bind_gait_config(m);

  nb::class_<gait::BrainModel>(m, "BrainModel", "Immutable brain parameters (gait/brain.hpp).")
      .def_ro("dt", &gait::BrainModel::dt, "gait period [s]")
      .def_ro("u_max", &gait::BrainModel::u_max, "transfer-foot speed U_max [m/s] (§3.1.3)")
      .def_ro("r_max", &gait::BrainModel::r_max, "largest foot radius from the body axis [m] (eq. 3.12)")
      .def_ro("beta_min", &gait::BrainModel::beta_min, "smallest duty factor let through (½: the tripod)");
  nb::class_<gait::LegGaitModel>(m, "LegGaitModel", "Immutable gait parameters of one leg (gait/leg_gait.hpp).")
      .def_ro("number", &gait::LegGaitModel::index, "leg number 1..6")
      .def_ro("delta", &gait::LegGaitModel::delta, "δ_i [rad]")
      .def_ro("rho", &gait::LegGaitModel::rho, "ρ [m]")
      .def_prop_ro(
          "centre", [](const gait::LegGaitModel& l) { return Eigen::Vector2d(l.centre); },
          "workspace centre (x, z) in {L} [m] (a copy)")
      .def_ro("circle_radius", &gait::LegGaitModel::circle_radius, "Yoneda's foothold circle radius [m]")
      .def_ro("y_support", &gait::LegGaitModel::y_support, "[m]")
      .def_ro("y_clear", &gait::LegGaitModel::y_clear, "[m]");
  nb::class_<gait::GaitModels>(m, "GaitModels", "The brain's and the six legs' gait models.")
      .def(nb::new_(&make_models), nb::arg("robot"), nb::arg("config") = gait::GaitConfig{},
           "Builds the models from the robot (gait/gait_builder.hpp); hexplorer.Error when a leg's workspace at "
           "the support height is not one annular sector or the configuration is out of range.")
      .def_ro("brain", &gait::GaitModels::brain, nb::rv_policy::reference_internal)
      .def_prop_ro(
          "legs",
          [](nb::handle self) {
            gait::GaitModels& g = nb::cast<gait::GaitModels&>(self);
            nb::list l;
            for (gait::LegGaitModel& leg : g.legs) l.append(nb::cast(&leg, nb::rv_policy::reference_internal, self));
            return nb::tuple(l);
          })
      .def_ro("r_max", &gait::GaitModels::r_max, "[m]");

  nb::class_<gait::GaitBroadcast>(m, "GaitBroadcast", "What the brain broadcasts each gait tick: {I, α, β, φ} (§2).")
      .def(nb::init<>())
      .def_rw("I", &gait::GaitBroadcast::I, "filtered input, body frame")
      .def_rw("alpha", &gait::GaitBroadcast::alpha, "crab angle α [rad] (eq. 3.2)")
      .def_rw("beta", &gait::GaitBroadcast::beta, "duty factor β (eq. 3.12)")
      .def_rw("phi", &gait::GaitBroadcast::phi, "kinematic phase φ [cycles]")
      .def_rw("dt", &gait::GaitBroadcast::dt, "gait period [s]")
      .def_rw("direction", &gait::GaitBroadcast::direction)
      .def_rw("tick", &gait::GaitBroadcast::tick);

  nb::class_<Brain>(m, "Brain",
                    "The brain's gait step (10 Hz, §5.1): step() filters the raw command (eq. 3.31) and makes α (3.2) "
                    "and β (3.12); collect() takes the legs' phase estimates and sets the new φ (their maximum).")
      .def(
          "__init__",
          [](Brain* self, const gait::GaitModels& models, const gait::BodyInputs& I0, double phi0) {
            new (self) Brain{models.brain, {}};
            gait::brain_reset(self->model, self->state, I0, phi0);
          },
          nb::arg("models"), nb::arg("initial") = gait::BodyInputs{}, nb::arg("phi0") = 0.0)
      .def(
          "reset", [](Brain& b, const gait::BodyInputs& I0, double phi0) { gait::brain_reset(b.model, b.state, I0, phi0); },
          nb::arg("initial") = gait::BodyInputs{}, nb::arg("phi0") = 0.0, "At standstill, the filter settled at `initial`.")
      .def(
          "step", [](Brain& b, const gait::BodyInputs& raw) { return gait::brain_step(b.model, b.state, raw); },
          nb::arg("raw"), "The first half of a gait tick: the broadcast for the raw command I(t).")
      .def(
          "collect",
          [](Brain& b, const std::array<double, 6>& phi, const std::array<bool, 6>& valid) {
            return gait::brain_collect(b.model, b.state, phi, valid);
          },
          nb::arg("phi_estimates"), nb::arg("valid") = std::array<bool, 6>{true, true, true, true, true, true},
          "The second half: the new φ from the legs' estimates φ_i (legs 1..6; `valid` marks the ones heard).")
      .def_prop_ro("phi", [](const Brain& b) { return b.state.phi; }, "kinematic phase φ [cycles]")
      .def_prop_ro("alpha", [](const Brain& b) { return b.state.alpha; }, "last crab angle [rad]")
      .def_prop_ro("filtered", [](const Brain& b) { return b.state.filtered; })
      .def_prop_ro("commanded", [](const Brain& b) { return b.state.commanded; }, "what was broadcast")
      .def_prop_ro("input_scale", [](const Brain& b) { return b.state.input_scale; }, "the β ≥ β_min scale (1: none)")
      .def_prop_ro("governor_scale", [](const Brain& b) { return b.state.governor_scale; })
      .def_prop_ro("model", [](const Brain& b) { return b.model; });

  nb::class_<LegGait>(m, "LegGait",
                      "One leg's gait step (10 Hz on each broadcast, §5.1: ψ_i (3.18), φ_Li (3.20), support or "
                      "transfer (3.21–3.23), temporal kinematic margin (3.27) and phase estimate φ_i), and its "
                      "100 Hz motion command (support: foot velocity, eq. 3.26; transfer: lift, move, lower).")
      .def(
          "__init__",
          [](LegGait* self, const gait::GaitModels& models, int number, const Eigen::Vector3d& foot) {
            if (number < 1 || number > 6) throw nb::index_error("LegGait: number wants 1..6");
            new (self) LegGait{models.legs[static_cast<std::size_t>(number - 1)], {}};
            gait::leg_gait_reset(self->model, self->state, Vec3<double>(foot));
          },
          nb::arg("models"), nb::arg("number"), nb::arg("foot"), "Leg `number` standing with its foot at `foot` in {L} [m].")
      .def(
          "step",
          [](LegGait& l, const gait::GaitBroadcast& b, const Eigen::Vector3d& foot, bool contact) {
            const gait::LegGaitOutput o = gait::leg_gait_step(l.model, l.state, b, Vec3<double>(foot), contact);
            return nb::make_tuple(o.phi_estimate, o.support);
          },
          nb::arg("broadcast"), nb::arg("foot"), nb::arg("contact") = true,
          "On a broadcast, with the foot from FK [m] and the foot switch: (phi_estimate, support).")
      .def(
          "motion_command",
          [](const LegGait& l, const Eigen::Vector3d& foot, double t, bool contact) {
            const gait::LegMotionCommand c = gait::leg_motion_command(l.model, l.state, Vec3<double>(foot), t, contact);
            nb::dict d;
            d["support"] = c.support;
            d["planted"] = c.planted;
            d["v_foot"] = Eigen::Vector3d(c.v_LegFoot);
            d["p_target"] = Eigen::Vector3d(c.p_target);
            d["v_target"] = Eigen::Vector3d(c.v_target);
            d["phi_T"] = c.phi_T;
            return d;
          },
          nb::arg("foot"), nb::arg("t"), nb::arg("contact") = false,
          "The 100 Hz command t [s] after the last broadcast: support (v_foot [m/s] in {L}) or transfer (p_target "
          "[m], v_target [m/s]).")
      .def_prop_ro("phi_L", [](const LegGait& l) { return l.state.phase.phi_L; }, "leg phase φ_Li (3.20)")
      .def_prop_ro("support", [](const LegGait& l) { return l.state.phase.support; }, "φ_Li ≤ β (3.21)")
      .def_prop_ro("phi_S", [](const LegGait& l) { return l.state.phase.phi_S; }, "support phase (3.22)")
      .def_prop_ro("phi_T", [](const LegGait& l) { return l.state.phase.phi_T; }, "transfer phase (3.23)")
      .def_prop_ro("psi", [](const LegGait& l) { return l.state.psi; }, "ψ_i at the last broadcast (3.18)")
      .def_prop_ro("foothold", [](const LegGait& l) { return Eigen::Vector2d(l.state.foothold); }, "(x, z) in {L} [m]")
      .def_prop_ro("t_S", [](const LegGait& l) { return l.state.t_S; }, "temporal kinematic margin [s] (3.27)")
      .def_prop_ro("tau", [](const LegGait& l) { return l.state.tau; }, "kinematic period estimate τ_i [s] (3.28)")
      .def_prop_ro("at_boundary", [](const LegGait& l) { return l.state.at_boundary; });

  m.def(
      "relative_phases",
      [](const Column& alpha, const Column& beta) {
        const std::size_t n = alpha.shape(0);
        if (beta.shape(0) != n && beta.shape(0) != 1)
          throw nb::value_error("relative_phases: alpha and beta differ in length");
        std::vector<double> psi(6 * n);
        for (std::size_t k = 0; k < n; ++k) {
          const double b = beta.data()[beta.shape(0) == 1 ? 0 : k];
          const std::array<double, 6> p = gait::relative_phases(alpha.data()[k], b);
          for (std::size_t i = 0; i < 6; ++i) psi[6 * k + i] = p[i];
        }
        return owned(std::move(psi), {n, 6});
      },
      nb::arg("alpha"), nb::arg("beta"),
      "Relative leg phases ψ_1..ψ_6 in [0, 1) (eq. 3.18, linear in β between the tripod, eq. 3.15, and β = 2/3, "
      "eqs. 3.16–3.17; Table 3.2). alpha: crab angles [rad] (N,), beta: duty factors (N,) or (1,). Returns (N, 6), "
      "column i-1 is leg i.");
  m.def(
      "relative_phase", [](double alpha, double beta, int leg) {
        if (leg < 1 || leg > 6) throw nb::index_error("relative_phase: leg wants 1..6");
        return gait::relative_phase(alpha, beta, leg);
      },
      nb::arg("alpha"), nb::arg("beta"), nb::arg("leg"), "ψ_leg(α [rad], β) of eq. 3.18, in [0, 1).");
  m.def(
      "duty_factor",
      [](const Column& vx, const Column& vz, const Column& wy, double r_max, double u_max) {
        const std::size_t n = vx.shape(0);
        if (vz.shape(0) != n || wy.shape(0) != n) throw nb::value_error("duty_factor: vx, vz, wy differ in length");
        if (!(u_max > 0.0) || !(r_max >= 0.0))
          throw nb::value_error("duty_factor: wants u_max > 0 [m/s] and r_max >= 0 [m]");
        std::vector<double> beta(n);
        for (std::size_t k = 0; k < n; ++k)
          beta[k] = gait::duty_factor(vx.data()[k], vz.data()[k], wy.data()[k], r_max, u_max);
        return owned(std::move(beta), {n});
      },
      nb::arg("vx"), nb::arg("vz"), nb::arg("wy"), nb::arg("r_max"), nb::arg("u_max"),
      "β = U_max / (√(v_x² + v_z²) + |ω_y| r_max + U_max), eq. 3.12 (with eq. 3.11). vx, vz [m/s], wy [rad/s] "
      "(N,); r_max [m], u_max [m/s]. Returns (N,).");
}

}  // namespace hexplorer::python
