// Calibration (calib/; docs/calibration.md): the geometry fit (R1..R7 and the encoder zero
// offsets from measured feet, Ceres) and the PWM→velocity map fit (open-loop joint runs),
// on numpy arrays or on log files; parameters, σ and residuals come back as numpy.  The
// fits run without the GIL.
#include <fstream>

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "bindings.hpp"
#include "hexplorer/calib/geometry_fit.hpp"
#include "hexplorer/calib/logs.hpp"
#include "hexplorer/calib/pwm_fit.hpp"

namespace hexplorer::python {
namespace {

using Samples = std::vector<calib::GeometrySample>;

nb::dict geometry_arrays(const Samples& s) {
  const std::size_t n = s.size();
  std::vector<double> t(n), q(3 * n), foot(3 * n);
  std::vector<std::int32_t> leg(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = s[k].t;
    leg[k] = s[k].leg;
    q[3 * k] = s[k].L1, q[3 * k + 1] = s[k].L2, q[3 * k + 2] = s[k].theta3;
    for (int j = 0; j < 3; ++j) foot[3 * k + static_cast<std::size_t>(j)] = s[k].p_LegFoot(j);
  }
  nb::dict d;
  d["t"] = owned(std::move(t), {n});
  d["leg"] = owned(std::move(leg), {n});
  d["q"] = owned(std::move(q), {n, 3});
  d["foot"] = owned(std::move(foot), {n, 3});
  return d;
}

/// Samples from a geometry log path, or from arrays leg (N,), q (N, 3), foot (N, 3)[, t (N,)].
Samples geometry_samples(nb::handle data) {
  if (nb::isinstance<nb::str>(data)) {
    calib::GeometryLogResult r = calib::read_geometry_csv(nb::cast<std::string>(data));
    if (!r) throw Error(r.error.message());
    return std::move(*r.samples);
  }
  nb::dict d = nb::cast<nb::dict>(data);
  const auto q = nb::cast<Rows>(d["q"]);
  const auto foot = nb::cast<Rows>(d["foot"]);
  const auto leg = nb::cast<nb::ndarray<const std::int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>>(
      nb::module_::import_("numpy").attr("asarray")(d["leg"], "int64"));
  const std::size_t n = rows_of(q, 3, "fit_geometry: q");
  if (rows_of(foot, 3, "fit_geometry: foot") != n || leg.shape(0) != n)
    throw nb::value_error("fit_geometry: leg, q and foot differ in rows");
  Samples s(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t l = leg.data()[k];
    if (l < 1 || l > 6) throw Error("fit_geometry: leg[" + std::to_string(k) + "] wants 1..6 (got " + std::to_string(l) + ")");
    s[k].leg = static_cast<int>(l);
    s[k].t = static_cast<double>(k);
    s[k].L1 = q.data()[3 * k], s[k].L2 = q.data()[3 * k + 1], s[k].theta3 = q.data()[3 * k + 2];
    s[k].p_LegFoot = Eigen::Vector3d(foot.data()[3 * k], foot.data()[3 * k + 1], foot.data()[3 * k + 2]);
    s[k].line = static_cast<int>(k) + 1;
  }
  return s;
}

nb::dict params_dict(const calib::GeometryParams& p) {
  nb::dict d;
  for (int i = 0; i < calib::kNumGeometryParams; ++i)
    d[calib::geometry_param_name(static_cast<calib::GeometryParam>(i))] = p[static_cast<std::size_t>(i)];
  return d;
}

nb::dict leg_fit_dict(const calib::LegGeometryFit& f) {
  nb::dict d;
  d["leg"] = f.leg;
  d["samples"] = f.samples;
  d["outliers"] = f.outliers;
  d["unconverged"] = f.unconverged;
  d["before"] = params_dict(f.before);
  d["after"] = params_dict(f.after);
  d["sigma"] = params_dict(f.sigma);
  nb::list held;
  for (int i = 0; i < calib::kNumGeometryParams; ++i)
    if (f.held[static_cast<std::size_t>(i)]) held.append(calib::geometry_param_name(static_cast<calib::GeometryParam>(i)));
  d["held"] = held;
  d["rms_before"] = f.rms_before;
  d["rms_after"] = f.rms_after;
  d["rms_bound"] = f.rms_bound;
  d["robust_sigma"] = f.robust_sigma;
  d["residual_before"] = owned(std::vector<double>(f.residual_before), {f.residual_before.size()});
  d["residual_after"] = owned(std::vector<double>(f.residual_after), {f.residual_after.size()});
  std::vector<unsigned char> out(f.is_outlier.begin(), f.is_outlier.end());
  d["is_outlier"] = owned_bools(std::move(out), {f.is_outlier.size()});
  d["observability_note"] = f.observability_note;
  d["weak_note"] = f.weak_note;
  d["note"] = f.note;
  d["iterations"] = f.iterations;
  return d;
}

std::vector<calib::JointRunSample> joint_run_samples(const RobotModel& model, nb::handle data) {
  const calib::EncoderStepLimits limits = calib::encoder_step_limits(model);
  if (nb::isinstance<nb::str>(data)) {
    calib::JointRunResult r = calib::read_joint_run_log(nb::cast<std::string>(data), limits);
    if (!r) throw Error(r.error.message());
    return std::move(*r.samples);
  }
  // Arrays t, leg, joint (0 L1, 1 L2, 2 theta3), pwm, count: through the log's own text and
  // reader, so they meet the same checks (encoder steps, order) with the row in the message.
  nb::dict d = nb::cast<nb::dict>(data);
  nb::object np = nb::module_::import_("numpy");
  const auto col = [&](const char* k) {
    return nb::cast<nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>>(
        np.attr("ascontiguousarray")(d[k], "float64"));
  };
  const auto t = col("t"), leg = col("leg"), joint = col("joint"), pwm = col("pwm"), count = col("count");
  const std::size_t n = t.shape(0);
  for (const auto* c : {&leg, &joint, &pwm, &count})
    if (c->shape(0) != n) throw nb::value_error("fit_pwm_maps: t, leg, joint, pwm and count differ in length");
  std::vector<calib::JointRunSample> rows(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double j = joint.data()[k];
    if (j != 0.0 && j != 1.0 && j != 2.0)
      throw Error("fit_pwm_maps: joint[" + std::to_string(k) + "] wants 0 (L1), 1 (L2) or 2 (theta3)");
    rows[k].t = t.data()[k];
    rows[k].leg = static_cast<int>(leg.data()[k]);
    rows[k].joint = static_cast<control::Joint>(static_cast<std::size_t>(j));
    rows[k].pwm = pwm.data()[k];
    rows[k].count = static_cast<std::int64_t>(count.data()[k]);
  }
  calib::JointRunResult r = calib::parse_joint_run_csv(calib::format_joint_run_csv(rows), "<arrays>", limits);
  if (!r) throw Error(r.error.message());
  return std::move(*r.samples);
}

}  // namespace

void bind_calib(nb::module_& m) {
  m.def(
      "read_geometry_log",
      [](const std::string& path) {
        calib::GeometryLogResult r = calib::read_geometry_csv(path);
        if (!r) throw Error(r.error.message());
        return geometry_arrays(*r.samples);
      },
      nb::arg("path"),
      "Reads a geometry log (docs/calibration.md): dict of t [s], leg, q (N, 3) joint readings (L1, L2 [m], theta3 "
      "[rad]) and foot (N, 3) measured in {L} [m]. A bad row raises hexplorer.Error with 'file:line: reason'.");
  m.def(
      "write_geometry_log",
      [](nb::handle data, const std::string& path) {
        const Samples s = geometry_samples(data);
        std::ofstream f(path, std::ios::binary);
        if (!(f << calib::format_geometry_csv(s)) || !f.flush()) throw Error(path + ": cannot be written");
      },
      nb::arg("data"), nb::arg("path"), "Writes arrays (leg, q, foot) as a geometry log CSV.");
  m.def(
      "fit_geometry",
      [](const RobotModel& nominal, nb::handle data, std::vector<int> legs, bool hold_unobservable,
         double measurement_noise) {
        calib::GeometryFitOptions o;
        o.legs = std::move(legs);
        o.hold_unobservable = hold_unobservable;
        o.measurement_noise = measurement_noise;
        const Samples s = geometry_samples(data);
        calib::GeometryFitResult r;
        {
          nb::gil_scoped_release unlocked;
          r = calib::fit_geometry(nominal, s, o);
        }
        if (!r.ok) throw Error("fit_geometry: " + r.error);
        nb::list fits;
        for (const calib::LegGeometryFit& f : r.legs) fits.append(leg_fit_dict(f));
        nb::dict d;
        d["model"] = nb::cast(std::move(r.model));
        d["legs"] = fits;
        d["notes"] = r.notes;
        return d;
      },
      nb::arg("nominal"), nb::arg("data"), nb::arg("legs") = std::vector<int>{}, nb::arg("hold_unobservable") = false,
      nb::arg("measurement_noise") = 1e-4,
      "Fits R1..R7 [m] and the zero offsets dL1, dL2 [m], dtheta3 [rad] of each leg by robust least squares on "
      "the foot residuals r = foot_measured − FK(R; q + δ) (Ceres; thesis Fig. 4.4, eqs. 4.6–4.14). data: a "
      "geometry log path or a dict of arrays leg, q, foot. measurement_noise: per-axis σ of the foot [m]. "
      "Returns {'model': the fitted RobotModel, 'legs': [per leg: before, after, sigma (dicts by parameter), "
      "residual_before/after [m] (N,), rms_before/after [m], outliers, ...]}. A fit that fails its acceptance "
      "checks raises hexplorer.Error naming them.");
  m.def(
      "read_joint_run_log",
      [](const RobotModel& model, const std::string& path) {
        calib::JointRunResult r = calib::read_joint_run_log(path, calib::encoder_step_limits(model));
        if (!r) throw Error(r.error.message());
        const std::size_t n = r.samples->size();
        std::vector<double> t(n), pwm(n);
        std::vector<std::int64_t> count(n);
        std::vector<std::int32_t> leg(n), joint(n);
        for (std::size_t k = 0; k < n; ++k) {
          const calib::JointRunSample& s = (*r.samples)[k];
          t[k] = s.t, pwm[k] = s.pwm, count[k] = s.count, leg[k] = s.leg;
          joint[k] = static_cast<std::int32_t>(s.joint);
        }
        nb::dict d;
        d["t"] = owned(std::move(t), {n});
        d["leg"] = owned(std::move(leg), {n});
        d["joint"] = owned(std::move(joint), {n});
        d["pwm"] = owned(std::move(pwm), {n});
        d["count"] = owned(std::move(count), {n});
        return d;
      },
      nb::arg("model"), nb::arg("path"),
      "Reads an open-loop joint-run log (CSV or candump; docs/calibration.md): dict of t [s], leg, joint (0 L1, 1 "
      "L2, 2 theta3), pwm (duty in [-1, 1]) and count. Encoder steps the drive cannot make raise hexplorer.Error "
      "with 'file:line: reason'.");
  m.def(
      "fit_pwm_maps",
      [](const RobotModel& model, nb::handle data, const std::string& method, int knots) {
        calib::PwmFitOptions o;
        if (method == "thesis") o.method = calib::PwmFitMethod::kThesis;
        else if (method == "trace") o.method = calib::PwmFitMethod::kTrace;
        else throw Error("fit_pwm_maps: method wants thesis or trace (got '" + method + "')");
        if (knots < 2 || knots > 16) throw Error("fit_pwm_maps: knots wants 2..16 (got " + std::to_string(knots) + ")");
        o.knots = knots;
        const std::vector<calib::JointRunSample> s = joint_run_samples(model, data);
        calib::PwmFitResult r;
        {
          nb::gil_scoped_release unlocked;
          r = calib::fit_pwm_maps(model, s, o);
        }
        if (!r.ok) throw Error("fit_pwm_maps: " + r.error);
        nb::list out;
        for (const calib::JointPwmFit& f : r.joints) {
          nb::dict d;
          d["leg"] = f.leg;
          d["joint"] = control::kJointNames[static_cast<std::size_t>(f.joint)];
          d["tau"] = f.tau;
          d["rms"] = f.rms;
          d["rms_nominal"] = f.rms_nominal;
          d["rows"] = f.rows;
          d["segments"] = f.segments;
          const char* branch[2] = {"forward", "reverse"};
          for (std::size_t b = 0; b < 2; ++b) {
            const std::size_t n = f.knots[b].size();
            std::vector<double> duty(n), speed(n), rms(n);
            for (std::size_t k = 0; k < n; ++k)
              duty[k] = f.knots[b][k].duty, speed[k] = f.knots[b][k].speed, rms[k] = f.knots[b][k].rms;
            nb::dict kd;
            kd["duty"] = owned(std::move(duty), {n});
            kd["speed"] = owned(std::move(speed), {n});
            kd["rms"] = owned(std::move(rms), {n});
            d[branch[b]] = kd;
          }
          const std::size_t n = f.observations.size();
          std::vector<double> pwm(n), vel(n);
          for (std::size_t k = 0; k < n; ++k) pwm[k] = f.observations[k].pwm, vel[k] = f.observations[k].velocity;
          d["pwm"] = owned(std::move(pwm), {n});
          d["velocity"] = owned(std::move(vel), {n});
          out.append(d);
        }
        return out;
      },
      nb::arg("model"), nb::arg("data"), nb::arg("method") = "trace", nb::arg("knots") = 6,
      "Fits each (leg, joint)'s feed-forward PWM→velocity map (thesis §5.2) from a joint-run log path, or from "
      "arrays as read_joint_run_log returns them (t [s], leg, joint, pwm, count). method: "
      "trace (a first-order drive fitted to the encoder trace) or thesis (mean velocity per segment). Returns a "
      "list of dicts: leg, joint, tau [s], rms and rms_nominal [m/s or rad/s], the knots of the forward and "
      "reverse branches (duty, speed, rms), and the observations (pwm, velocity).");
}

}  // namespace hexplorer::python
