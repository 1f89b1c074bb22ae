// PWM → velocity calibration (include/hexplorer/calib/pwm_fit.hpp).
#include "hexplorer/calib/pwm_fit.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <ceres/ceres.h>

#include "hexplorer/kinematics/leg_id.hpp"
#include "jet.hpp"

namespace hexplorer::calib {

namespace {

using control::FeedforwardBranch;
using control::FeedforwardBranchTpl;
using control::Joint;

/// Branch from its parameters: p[0] = d₀, p[k] = speed increment of knot k (k ≥ 1).
template <typename T>
FeedforwardBranchTpl<T> branch_from(const T* p, int K) {
  FeedforwardBranchTpl<T> b;
  b.n = static_cast<std::size_t>(K);
  b.duty[0] = p[0];
  b.speed[0] = T(0);
  for (int k = 1; k < K; ++k) {
    const auto i = static_cast<std::size_t>(k);
    b.duty[i] = p[0] + (T(1) - p[0]) * T(static_cast<double>(k) / (K - 1));
    b.speed[i] = b.speed[i - 1] + p[k];
  }
  return b;
}

/// |v̄| at |u| against the branch (thesis points and steady observations).
struct SpeedResidual {
  double duty, speed;
  int K;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const FeedforwardBranchTpl<T> b = branch_from(p[0], K);
    r[0] = T(speed) - control::branch_speed_for_duty(b, T(duty));
    return true;
  }
};

/// Second differences of the knot speeds (the increments' first differences).
struct SmoothnessPrior {
  double weight;
  int K;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    for (int k = 1; k + 1 < K; ++k) r[k - 1] = T(weight) * (p[0][k + 1] - p[0][k]);
    return true;
  }
};

/// Encoder position of one row of a segment under first-order dynamics toward f(u):
///     x(s) = x_a + f s + (v_a − f) τ (1 − e^{−s/τ}),   f = ±branch(|u|),
/// residual x_row − x(s).  Blocks: [branch (K)] if u ≠ 0, τ (1), segment (x_a, v_a).
/// Derivatives: analytic in (f, τ, x_a, v_a); ∂f/∂branch from the map's own templated
/// lookup (branch_speed_for_duty) on a Jet — a fit has thousands of rows; measured 1.2 ms
/// per Jacobian of 3,400 rows against 1.8 ms for the whole residual on a
/// DynamicAutoDiffCostFunction (9 parameters in strides of 8: two passes).
class TraceCost final : public ceres::CostFunction {
 public:
  TraceCost(double u, double s, double x, int K) : u_(u), s_(s), x_(x), K_(K) {
    set_num_residuals(1);
    if (u != 0.0) mutable_parameter_block_sizes()->push_back(K);
    mutable_parameter_block_sizes()->push_back(1);
    mutable_parameter_block_sizes()->push_back(2);
  }

  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    using J = ceres::Jet<double, static_cast<int>(control::kMaxFeedforwardKnots)>;
    int i = 0;
    double f = 0.0;
    std::array<double, control::kMaxFeedforwardKnots> df{};
    if (u_ != 0.0) {
      std::array<J, static_cast<int>(control::kMaxFeedforwardKnots)> pj;
      for (int k = 0; k < K_; ++k) pj[static_cast<std::size_t>(k)] = J(p[0][k], k);
      const J fj = control::branch_speed_for_duty(branch_from(pj.data(), K_), J(std::abs(u_)));
      const double sign = u_ < 0.0 ? -1.0 : 1.0;
      f = sign * fj.a;
      for (int k = 0; k < K_; ++k) df[static_cast<std::size_t>(k)] = sign * fj.v[k];
      i = 1;
    }
    const double tau = p[i][0];
    const double xa = p[i + 1][0], va = p[i + 1][1];
    if (!(tau > 0.0)) return false;
    const double E = std::exp(-s_ / tau);
    const double g = tau * (1.0 - E);
    r[0] = x_ - (xa + f * s_ + (va - f) * g);
    if (jac != nullptr) {
      const double dr_df = -(s_ - g);
      if (u_ != 0.0 && jac[0] != nullptr)
        for (int k = 0; k < K_; ++k) jac[0][k] = dr_df * df[static_cast<std::size_t>(k)];
      if (jac[i] != nullptr) jac[i][0] = -(va - f) * (1.0 - E - (s_ / tau) * E);
      if (jac[i + 1] != nullptr) {
        jac[i + 1][0] = -1.0;
        jac[i + 1][1] = -g;
      }
    }
    return true;
  }

 private:
  double u_, s_, x_;
  int K_;
};

struct Segment {
  std::size_t a = 0, e = 0;  ///< rows a..e (positions), PWM rows[a].pwm on [t_a, t_e)
  double u = 0.0;
};

struct Series {
  int leg = 1;
  Joint joint = Joint::kL1;
  std::vector<const JointRunSample*> rows;
  std::vector<double> t, x;
  std::vector<Segment> segs;
};

const char* unit_of(Joint j) { return j == Joint::kTheta3 ? "rad/s" : "m/s"; }

std::string g(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

std::string who(const Series& s) {
  return "leg " + std::to_string(s.leg) + " " + control::kJointNames[static_cast<std::size_t>(s.joint)];
}

/// Hat weights of the branch's knots at |duty| d (dead zone → knot 0).
void hat_weights(const FeedforwardBranch& b, double d, std::vector<double>& w) {
  w.assign(b.n, 0.0);
  if (d <= b.duty[0]) {
    w[0] = 1.0;
    return;
  }
  for (std::size_t k = 1; k < b.n; ++k)
    if (d <= b.duty[k] || k + 1 == b.n) {
      const double t = std::clamp((d - b.duty[k - 1]) / (b.duty[k] - b.duty[k - 1]), 0.0, 1.0);
      w[k - 1] = 1.0 - t;
      w[k] = t;
      return;
    }
}

ceres::Solver::Options solver_options() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  return so;
}

void bound_branch(ceres::Problem& pb, double* p, int K, double vmax) {
  pb.SetParameterLowerBound(p, 0, 0.0);
  pb.SetParameterUpperBound(p, 0, 0.95);
  for (int k = 1; k < K; ++k) pb.SetParameterLowerBound(p, k, 1e-6 * vmax);
}

/// Thesis-style fit of one branch to (|u|, |v|) points; initial guess from a line fit.
bool fit_branch_points(const std::vector<std::pair<double, double>>& pts, int K, double vmax, double loss,
                       double smoothing, std::vector<double>& p) {
  // Initial guess: line through the moving points, v = c (u − d₀).
  double vmax_obs = 0;
  for (const auto& q : pts) vmax_obs = std::max(vmax_obs, q.second);
  double su = 0, sv = 0, suu = 0, suv = 0, n = 0, umin_moving = 1.0;
  for (const auto& q : pts)
    if (q.second > 0.05 * vmax_obs) {
      su += q.first; sv += q.second; suu += q.first * q.first; suv += q.first * q.second; n += 1;
      umin_moving = std::min(umin_moving, q.first);
    }
  if (n < 1) return false;
  double c1 = n >= 2 ? (n * suv - su * sv) / (n * suu - su * su) : sv / su;
  if (!(c1 > 0) || !std::isfinite(c1)) c1 = sv / std::max(su, 1e-9);
  const double c0 = (sv - c1 * su) / n;
  double d0 = std::clamp(-c0 / c1, 0.0, std::max(umin_moving - 1e-3, 0.0));
  p.assign(static_cast<std::size_t>(K), 0.0);
  p[0] = d0;
  for (int k = 1; k < K; ++k) p[static_cast<std::size_t>(k)] = std::max(c1 * (1.0 - d0) / (K - 1), 1e-5 * vmax);
  ceres::Problem pb;
  for (const auto& q : pts) {
    auto* c = new ceres::DynamicAutoDiffCostFunction<SpeedResidual, 8>(new SpeedResidual{q.first, q.second, K});
    c->AddParameterBlock(K);
    c->SetNumResiduals(1);
    pb.AddResidualBlock(c, new ceres::HuberLoss(loss), p.data());
  }
  if (K > 2) {
    auto* c = new ceres::DynamicAutoDiffCostFunction<SmoothnessPrior, 8>(
        new SmoothnessPrior{smoothing * std::sqrt(static_cast<double>(pts.size())), K});
    c->AddParameterBlock(K);
    c->SetNumResiduals(K - 2);
    pb.AddResidualBlock(c, nullptr, p.data());
  }
  bound_branch(pb, p.data(), K, vmax);
  ceres::Solver::Summary sum;
  ceres::Solve(solver_options(), &pb, &sum);
  return sum.IsSolutionUsable();
}

void knot_residuals(JointPwmFit& fit) {
  std::vector<double> w;
  for (int dir = 0; dir < 2; ++dir) {
    const FeedforwardBranch& b = dir == 0 ? fit.map.forward : fit.map.reverse;
    std::vector<double> ss(b.n, 0.0), sw(b.n, 0.0);
    for (const auto& o : fit.observations) {
      if ((dir == 0) != (o.pwm > 0.0) || o.pwm == 0.0) continue;
      const double d = std::abs(o.pwm);
      const double e = std::abs(o.velocity) * (o.velocity * o.pwm >= 0 ? 1.0 : -1.0) -
                       control::branch_speed_for_duty(b, d);
      hat_weights(b, d, w);
      for (std::size_t k = 0; k < b.n; ++k) {
        ss[k] += w[k] * e * e;
        sw[k] += w[k];
      }
    }
    auto& out = fit.knots[static_cast<std::size_t>(dir)];
    out.clear();
    for (std::size_t k = 0; k < b.n; ++k)
      out.push_back(KnotResidual{b.duty[k], b.speed[k], sw[k] > 0 ? std::sqrt(ss[k] / sw[k]) : 0.0, sw[k]});
  }
  double ss = 0;
  int n = 0;
  for (const auto& o : fit.observations) {
    if (o.pwm == 0.0) continue;
    const double e = o.velocity - control::feedforward_velocity(fit.map, o.pwm);
    ss += e * e;
    ++n;
  }
  fit.rms = n > 0 ? std::sqrt(ss / n) : 0.0;
}

/// The acceptance checks of a fitted map (docs/calibration.md, "Acceptance"): each failed one
/// on its own line, "check: measured value, bound"; empty if the map is accepted.
std::string acceptance(const JointPwmFit& fit, const ActuatorModel& drive, const PwmFitOptions& opt) {
  std::string why;
  const std::string u = unit_of(fit.joint);
  for (int dir = 0; dir < 2; ++dir)
    for (std::size_t k = 0; k < fit.knots[static_cast<std::size_t>(dir)].size(); ++k) {
      const KnotResidual& q = fit.knots[static_cast<std::size_t>(dir)][k];
      const std::string knot = std::string(dir == 0 ? "forward" : "reverse") + " knot " + std::to_string(k) +
                               " (|duty| " + g(q.duty) + ")";
      if (!(q.support >= opt.min_knot_support))
        why += "\n  " + knot + ": support " + g(q.support) + " observations, at least " + g(opt.min_knot_support) +
               " needed: run the joint at PWM levels near it (its speed is otherwise extrapolated)";
      if (drive.max_speed > 0.0 && !(q.speed <= opt.speed_margin * drive.max_speed))
        why += "\n  " + knot + ": speed " + g(q.speed) + " " + u + ", above " + g(opt.speed_margin) +
               " x the drive's no-load speed " + g(drive.max_speed) + " " + u + " (the robot description)";
    }
  if (!(fit.rms < fit.rms_nominal))
    why += "\n  residual RMS " + g(fit.rms) + " " + u + ", not below the nominal linear map's " + g(fit.rms_nominal) +
           " " + u;
  if (drive.max_speed > 0.0 && !(fit.rms <= opt.max_rms_fraction * drive.max_speed))
    why += "\n  residual RMS " + g(fit.rms) + " " + u + ", above " + g(100.0 * opt.max_rms_fraction) +
           " % of the no-load speed (" + g(opt.max_rms_fraction * drive.max_speed) + " " + u +
           "): the joint does not follow one map (an encoder or logging fault?)";
  return why;
}

bool fit_series(const Series& s, const ActuatorModel& drive, const PwmFitOptions& opt, JointPwmFit& fit,
                std::string& err) {
  const int K = opt.knots;
  const double vmax = drive.max_speed > 0 ? drive.max_speed : 1.0;
  fit.leg = s.leg;
  fit.joint = s.joint;
  fit.method = opt.method;
  fit.rows = static_cast<int>(s.rows.size());
  // Thesis points: mean velocity over each segment.
  std::array<std::vector<std::pair<double, double>>, 2> pts;
  std::array<int, 2> moving{0, 0};
  std::vector<PwmObservation> thesis_obs;
  for (const auto& sg : s.segs) {
    if (sg.e <= sg.a || static_cast<int>(sg.e - sg.a) + 1 < opt.min_segment_rows) continue;
    ++fit.segments;
    const double T = s.t[sg.e] - s.t[sg.a];
    if (!(T > 0)) continue;
    const double v = (s.x[sg.e] - s.x[sg.a]) / T;
    thesis_obs.push_back({sg.u, v, T});
    if (sg.u == 0.0) continue;
    const int dir = sg.u > 0 ? 0 : 1;
    const double speed = std::max(0.0, sg.u > 0 ? v : -v);
    pts[static_cast<std::size_t>(dir)].push_back({std::abs(sg.u), speed});
    if (speed > 0.02 * vmax) ++moving[static_cast<std::size_t>(dir)];
  }
  for (int dir = 0; dir < 2; ++dir)
    if (moving[static_cast<std::size_t>(dir)] < opt.min_segments_per_branch) {
      err = who(s) + ": " + std::to_string(moving[static_cast<std::size_t>(dir)]) + " segment(s) with the joint moving " +
            (dir == 0 ? "forward (PWM > 0)" : "in reverse (PWM < 0)") + ", at least " +
            std::to_string(opt.min_segments_per_branch) +
            " needed: run it open loop at several fixed PWM levels in both directions";
      return false;
    }
  std::array<std::vector<double>, 2> p;
  for (int dir = 0; dir < 2; ++dir)
    if (!fit_branch_points(pts[static_cast<std::size_t>(dir)], K, vmax, opt.loss_scale * vmax, opt.smoothing,
                           p[static_cast<std::size_t>(dir)])) {
      err = who(s) + ": the " + (dir == 0 ? "forward" : "reverse") + " branch fit failed";
      return false;
    }
  double tau = 0.03;
  std::vector<std::array<double, 2>> segp(s.segs.size());
  if (opt.method == PwmFitMethod::kTrace) {
    ceres::Problem pb;
    const double pos_loss = opt.position_loss_counts / std::max(drive.counts_per_unit, 1e-300);
    bool used[2] = {false, false};
    for (std::size_t k = 0; k < s.segs.size(); ++k) {
      const Segment& sg = s.segs[k];
      if (static_cast<int>(sg.e - sg.a) + 1 < opt.min_segment_rows) continue;
      segp[k][0] = s.x[sg.a];
      segp[k][1] = sg.a >= 2 ? (s.x[sg.a] - s.x[sg.a - 2]) / std::max(s.t[sg.a] - s.t[sg.a - 2], 1e-9) : 0.0;
      const int dir = sg.u > 0 ? 0 : 1;
      for (std::size_t i = sg.a; i <= sg.e; ++i) {
        auto* c = new TraceCost(sg.u, s.t[i] - s.t[sg.a], s.x[i], K);
        std::vector<double*> blocks;
        if (sg.u != 0.0) {
          blocks.push_back(p[static_cast<std::size_t>(dir)].data());
          used[dir] = true;
        }
        blocks.push_back(&tau);
        blocks.push_back(segp[k].data());
        pb.AddResidualBlock(c, new ceres::HuberLoss(pos_loss), blocks);
      }
    }
    for (int dir = 0; dir < 2; ++dir) {
      if (!used[dir]) continue;
      double* pd = p[static_cast<std::size_t>(dir)].data();
      if (K > 2) {
        auto* c = new ceres::DynamicAutoDiffCostFunction<SmoothnessPrior, 8>(
            new SmoothnessPrior{opt.smoothing * pos_loss / (0.05 * vmax) * std::sqrt(static_cast<double>(fit.segments)), K});
        c->AddParameterBlock(K);
        c->SetNumResiduals(K - 2);
        pb.AddResidualBlock(c, nullptr, pd);
      }
      bound_branch(pb, pd, K, vmax);
    }
    pb.SetParameterLowerBound(&tau, 0, 1e-3);
    pb.SetParameterUpperBound(&tau, 0, 2.0);
    ceres::Solver::Options so = solver_options();
    so.linear_solver_type = ceres::DENSE_SCHUR;
    so.num_threads = 2;
    // Convergence along the τ ↔ top-knot valley is linear (each step gains half of what the
    // model promises, ρ ≈ 1.95): with the general 1e-12 it takes 90–180 iterations to move the
    // knots a further 0.02 % of max speed.  Stop when a step changes the cost by < 1e-6.
    so.function_tolerance = 1e-6;
    so.parameter_tolerance = 1e-8;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &pb, &sum);
    if (!sum.IsSolutionUsable()) {
      err = who(s) + ": the trace fit failed: " + sum.message;
      return false;
    }
    fit.tau = tau;
  }
  fit.map.forward = branch_from(p[0].data(), K);
  fit.map.reverse = branch_from(p[1].data(), K);
  std::string why;
  if (!control::is_valid_feedforward_map(fit.map, &why)) {
    err = who(s) + ": the fitted map is invalid: " + why;
    return false;
  }
  if (opt.method == PwmFitMethod::kThesis) {
    fit.observations = thesis_obs;
  } else {
    // Steady observations: the mean velocity after 4τ of each segment.
    for (const auto& sg : s.segs) {
      if (static_cast<int>(sg.e - sg.a) + 1 < opt.min_segment_rows) continue;
      std::size_t m = sg.a;
      while (m < sg.e && s.t[m] - s.t[sg.a] < 4.0 * tau) ++m;
      if (sg.e < m + 3) continue;
      fit.observations.push_back({sg.u, (s.x[sg.e] - s.x[m]) / (s.t[sg.e] - s.t[m]), s.t[sg.e] - s.t[m]});
    }
    // Traces for the plot.
    for (std::size_t k = 0; k < s.segs.size(); ++k) {
      const Segment& sg = s.segs[k];
      if (static_cast<int>(sg.e - sg.a) + 1 < opt.min_segment_rows) continue;
      const double f = control::feedforward_velocity(fit.map, sg.u);
      for (std::size_t i = sg.a; i < sg.e; ++i) {
        const std::size_t lo = i >= 5 ? i - 5 : 0, hi = std::min(i + 5, s.rows.size() - 1);
        if (!(s.t[hi] > s.t[lo])) continue;
        fit.trace_t.push_back(s.t[i]);
        fit.trace_v.push_back((s.x[hi] - s.x[lo]) / (s.t[hi] - s.t[lo]));
        fit.trace_model.push_back(f + (segp[k][1] - f) * std::exp(-(s.t[i] - s.t[sg.a]) / tau));
      }
    }
  }
  knot_residuals(fit);
  {
    const control::FeedforwardMap nominal = control::make_linear_feedforward_map(0.0, vmax, 0.0, vmax);
    double ss = 0;
    int n = 0;
    for (const auto& o : fit.observations) {
      if (o.pwm == 0.0) continue;
      const double e = o.velocity - control::feedforward_velocity(nominal, o.pwm);
      ss += e * e;
      ++n;
    }
    fit.rms_nominal = n > 0 ? std::sqrt(ss / n) : 0.0;
  }
  const std::string refused = acceptance(fit, drive, opt);
  if (!refused.empty()) {
    err = who(s) + ": the map is refused (docs/calibration.md, Acceptance):" + refused;
    return false;
  }
  return true;
}

}  // namespace

PwmFitResult fit_pwm_maps(const RobotModel& model, const std::vector<JointRunSample>& samples,
                          const PwmFitOptions& options) {
  PwmFitResult res;
  if (options.knots < 2 || options.knots > static_cast<int>(control::kMaxFeedforwardKnots)) {
    res.error = "knots per branch must be in 2..16 (got " + std::to_string(options.knots) + ")";
    return res;
  }
  std::map<std::pair<int, int>, Series> series;
  for (const auto& s : samples) {
    Series& sr = series[{s.leg, static_cast<int>(s.joint)}];
    sr.leg = s.leg;
    sr.joint = s.joint;
    sr.rows.push_back(&s);
  }
  if (series.empty()) {
    res.error = "no open-loop samples";
    return res;
  }
  std::string errors;
  for (auto& [key, s] : series) {
    const std::optional<LegNumber> number = leg_number(s.leg);
    if (!number) {
      errors += (errors.empty() ? "" : "\n") + who(s) + ": unknown leg";
      continue;
    }
    const LegModel& leg = model.legs[number->slot().index()];
    const ActuatorModel& drive = s.joint == Joint::kL1 ? leg.screw1 : s.joint == Joint::kL2 ? leg.screw2 : leg.hip;
    if (!(drive.counts_per_unit > 0)) {
      errors += (errors.empty() ? "" : "\n") + who(s) + ": the model has no encoder resolution for this drive";
      continue;
    }
    std::stable_sort(s.rows.begin(), s.rows.end(),
                     [](const JointRunSample* a, const JointRunSample* b) { return a->t < b->t; });
    for (const auto* r : s.rows) {
      s.t.push_back(r->t);
      s.x.push_back(static_cast<double>(r->count) / drive.counts_per_unit);
    }
    for (std::size_t i = 0; i < s.rows.size();) {
      std::size_t j = i;
      while (j + 1 < s.rows.size() && s.rows[j + 1]->pwm == s.rows[i]->pwm) ++j;
      const std::size_t e = j + 1 < s.rows.size() ? j + 1 : j;
      s.segs.push_back({i, e, s.rows[i]->pwm});
      i = j + 1;
    }
    bool moved = false;
    for (std::size_t i = 1; i < s.rows.size(); ++i) moved = moved || s.rows[i]->count != s.rows[0]->count;
    if (!moved) {
      errors += (errors.empty() ? "" : "\n") + who(s) + ": the encoder count never changes (" +
                std::to_string(s.rows.size()) + " rows from line " + std::to_string(s.rows[0]->line) +
                "): the joint did not move, or its encoder is dead";
      continue;
    }
    JointPwmFit fit;
    std::string err;
    if (!fit_series(s, drive, options, fit, err)) {
      errors += (errors.empty() ? "" : "\n") + err;
      continue;
    }
    res.joints.push_back(std::move(fit));
  }
  if (!errors.empty()) {
    res.error = errors;
    res.joints.clear();
    return res;
  }
  res.ok = true;
  return res;
}

control::RobotFeedforward nominal_feedforward(const RobotModel& model) {
  control::RobotFeedforward ff{};
  for (std::size_t i = 0; i < ff.size(); ++i) {
    const LegModel& leg = model.legs[i];
    const ActuatorModel* d[3] = {&leg.screw1, &leg.screw2, &leg.hip};
    for (std::size_t j = 0; j < 3; ++j) {
      const double v = d[j]->max_speed > 0 ? d[j]->max_speed : 1.0;
      ff[i].joint[j] = control::make_linear_feedforward_map(0.0, v, 0.0, v);
    }
  }
  return ff;
}

control::RobotFeedforward merge_fits(const control::RobotFeedforward& base, const std::vector<JointPwmFit>& fits) {
  control::RobotFeedforward out = base;
  for (const auto& f : fits)
    out[static_cast<std::size_t>(f.leg - 1)].joint[static_cast<std::size_t>(f.joint)] = f.map;
  return out;
}

std::string format_feedforward_with_residuals(const control::RobotFeedforward& maps,
                                              const std::vector<JointPwmFit>& fits) {
  const std::string text = calib::format_feedforward_yaml(maps);
  std::map<std::pair<int, int>, const JointPwmFit*> by;
  for (const auto& f : fits) by[{f.leg, static_cast<int>(f.joint)}] = &f;
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  int leg = 0, joint = -1, dir = -1;
  std::size_t knot = 0;
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(' ');
    const std::string body = first == std::string::npos ? "" : line.substr(first);
    if (body.rfind("- leg: ", 0) == 0) {
      leg = std::atoi(body.c_str() + 7);
      joint = -1;
    } else if (first == 4) {
      joint = -1;
      for (int j = 0; j < 3; ++j)
        if (body.rfind(std::string(control::kJointNames[static_cast<std::size_t>(j)]) + ":", 0) == 0) joint = j;
      const auto it = by.find({leg, joint});
      if (it != by.end()) {
        const JointPwmFit& f = *it->second;
        line += std::string(", fitted (") + (f.method == PwmFitMethod::kTrace ? "trace" : "thesis 5.2.1") +
                " method, " + std::to_string(f.segments) + " segments, rms " + g(f.rms) + " " + unit_of(f.joint) +
                (f.method == PwmFitMethod::kTrace ? ", tau " + g(f.tau) + " s" : std::string()) + ")";
      }
    } else if (body == "forward:" || body == "reverse:") {
      dir = body == "forward:" ? 0 : 1;
      knot = 0;
    } else if (body.rfind("- [", 0) == 0) {
      const auto it = by.find({leg, joint});
      if (it != by.end() && dir >= 0) {
        const auto& ks = it->second->knots[static_cast<std::size_t>(dir)];
        if (knot < ks.size())
          line += "  # residual rms " + g(ks[knot].rms) + " " + unit_of(it->second->joint) + " over " +
                  g(ks[knot].support) + " obs";
      }
      ++knot;
    }
    out << line << "\n";
  }
  return out.str();
}

}  // namespace hexplorer::calib
