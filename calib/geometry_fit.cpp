// Geometry calibration (include/hexplorer/calib/geometry_fit.hpp): R1..R7 and encoder zero
// offsets per leg, the project's FK on ceres::Jet.
#include "hexplorer/calib/geometry_fit.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>

#include "hexplorer/kinematics/forward_kinematics.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "jet.hpp"

namespace hexplorer::calib {

namespace {

constexpr std::array<const char*, kNumGeometryParams> kParamNames{
    "R1", "R2", "R3", "R4", "R5", "R6", "R7", "dL1", "dL2", "dtheta3"};

/// The leg geometry with the parameter vector applied, in scalar T.
template <typename T>
LegGeometryTpl<T> geometry_with(const LegGeometry& base, const T* p) {
  LegGeometryTpl<T> g = base.cast<T>();
  g.R1 = p[0]; g.R2 = p[1]; g.R3 = p[2]; g.R4 = p[3]; g.R5 = p[4]; g.R6 = p[5]; g.R7 = p[6];
  return g;
}

/// One foot-position residual (3 components, metres).  The warm start of FK is the last
/// converged solution of this sample (kept across evaluations); it is offset by 1 µm so
/// Newton always takes at least one step: a Jet's derivatives are carried only by the
/// iterations (one step from near the solution gives dx/dp = −J⁻¹ ∂φ/∂p to O(1e-6)).
/// Failed evaluations (FK not converged, or on the other assembly branch) are counted in
/// `failures` when given, for the message of a pass that did not converge.
struct FootResidual {
  const LegGeometry* base;
  double L1, L2, theta3;
  Eigen::Vector3d p_measured;
  mutable NaturalCoords warm;
  std::atomic<int>* failures = nullptr;

  template <typename T>
  bool operator()(const T* p, T* r) const {
    const LegGeometryTpl<T> g = geometry_with(*base, p);
    LegKinematicStateTpl<T> st;
    st.natural = NaturalCoordsTpl<T>{T(warm.vc + 1e-6), T(warm.ve - 1e-6), T(warm.wc + 1e-6), T(warm.we)};
    st.valid = true;
    const JointCoordsTpl<T> q{T(L1) + p[7], T(L2) + p[8], T(theta3) + p[9]};
    FkOptions o;
    o.max_iterations = 12;
    // Reject a solution on another assembly branch (a trial step far out).
    if (!forward_kinematics(g, q, st, o).converged() ||
        value_of(actuation_determinant(g, st.natural)) * base->assembly_sign <= 0.0) {
      if (failures != nullptr) failures->fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    warm = NaturalCoords{value_of(st.natural.vc), value_of(st.natural.ve), value_of(st.natural.wc),
                         value_of(st.natural.we)};
    for (int i = 0; i < 3; ++i) r[i] = T(p_measured(i)) - st.p_LegFoot(i);
    return true;
  }
};

/// Double FK of a sample at parameters p from a warm start (updated); false if it fails.
bool foot_at(const LegGeometry& base, const GeometryParams& p, const GeometrySample& s, NaturalCoords& warm,
             Eigen::Vector3d& foot) {
  LegGeometry g = geometry_with(base, p.data());
  LegKinematicState st;
  st.natural = warm;
  st.valid = true;
  FkOptions o;
  o.max_iterations = 30;
  const JointCoords q{s.L1 + p[7], s.L2 + p[8], s.theta3 + p[9]};
  if (!forward_kinematics(g, q, st, o).converged()) return false;
  if (actuation_determinant(g, st.natural) * base.assembly_sign <= 0.0) return false;
  warm = st.natural;
  foot = st.p_LegFoot;
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// Robust per-axis σ of residual vectors (1.4826 × median absolute component).
double robust_sigma(const std::vector<Eigen::Vector3d>& r, const std::vector<bool>& use) {
  std::vector<double> a;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (use[i])
      for (int k = 0; k < 3; ++k) a.push_back(std::abs(r[i](k)));
  return 1.4826 * median(a);
}

std::string fmt(double v, int prec = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(prec);
  s << v;
  return s.str();
}

/// What motion observes a parameter, given how far each joint moved in the log.
std::string motion_for(GeometryParam p, const double range[3], const LegModel& leg) {
  const double full[3] = {leg.geometry.L1_max - leg.geometry.L1_min, leg.geometry.L2_max - leg.geometry.L2_min,
                          leg.geometry.theta3_max - leg.geometry.theta3_min};
  auto moved = [&](int j) {
    const char* n[3] = {"L1", "L2", "theta3"};
    const double scale = j < 2 ? 1e3 : 180.0 / 3.14159265358979;
    const char* unit = j < 2 ? " mm" : " deg";
    return std::string(n[j]) + " moved " + fmt(range[j] * scale, 1) + unit + " of " + fmt(full[j] * scale, 1) + unit;
  };
  switch (p) {
    case GeometryParam::kOffsetTheta3:
      return "turn the hip (" + moved(2) + ") with the foot well away from the hip axis";
    case GeometryParam::kOffsetL1:
    case GeometryParam::kR3:
      return "run L1 over its stroke (" + moved(0) + ") at several L2 lengths";
    case GeometryParam::kOffsetL2:
    case GeometryParam::kR4:
      return "run L2 over its stroke (" + moved(1) + ") at several L1 lengths";
    default:
      return "move L1 and L2 independently over their strokes, a 2-D grid of screw lengths rather than one "
             "line (" + moved(0) + ", " + moved(1) + ")";
  }
}

struct LegData {
  std::vector<const GeometrySample*> rows;
};

/// Builds the problem on the rows marked `use` and solves it.
struct Fit {
  ceres::Problem::Options po;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<ceres::ResidualBlockId> blocks;
  std::vector<const FootResidual*> residuals;  ///< owned by the problem's cost functions
  std::atomic<int> failures{0};                ///< failed residual evaluations
};

/// How a pass of the solver ended.
struct PassReport {
  int iterations = 0;
  ceres::TerminationType termination = ceres::FAILURE;
  std::string message;
  int failed_evaluations = 0;  ///< residuals that failed, at trial steps (rejected) or at iterates
  bool converged() const { return termination == ceres::CONVERGENCE; }
};

void build(Fit& f, const LegGeometry& base, const std::vector<const GeometrySample*>& rows,
           const std::vector<NaturalCoords>& warm, const std::vector<bool>& use, double huber, double* p,
           const std::array<bool, kNumGeometryParams>& held) {
  f.problem = std::make_unique<ceres::Problem>();
  f.blocks.clear();
  f.residuals.clear();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!use[i]) continue;
    auto* fr = new FootResidual{&base, rows[i]->L1, rows[i]->L2, rows[i]->theta3, rows[i]->p_LegFoot, warm[i],
                                &f.failures};
    f.residuals.push_back(fr);
    auto* cost = new ceres::AutoDiffCostFunction<FootResidual, 3, kNumGeometryParams>(fr);
    f.blocks.push_back(f.problem->AddResidualBlock(cost, huber > 0 ? new ceres::HuberLoss(huber) : nullptr, p));
  }
  std::vector<int> constant;
  for (int k = 0; k < kNumGeometryParams; ++k)
    if (held[static_cast<std::size_t>(k)]) constant.push_back(k);
  if (!constant.empty()) {
    if (static_cast<int>(constant.size()) == kNumGeometryParams)
      f.problem->SetParameterBlockConstant(p);
    else
      f.problem->SetManifold(p, new ceres::SubsetManifold(kNumGeometryParams, constant));
  }
}

PassReport solve(Fit& f, int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.num_threads = 2;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  f.failures = 0;
  ceres::Solve(so, f.problem.get(), &sum);
  return PassReport{static_cast<int>(sum.iterations.size()), sum.termination_type, sum.message, f.failures.load()};
}

/// Whether every residual of the problem evaluates at its parameters, the residuals' warm
/// starts left as they were (so the covariance, evaluated next, is not changed by asking).
bool evaluates(Fit& f) {
  std::vector<NaturalCoords> saved;
  saved.reserve(f.residuals.size());
  for (const FootResidual* r : f.residuals) saved.push_back(r->warm);
  double cost = 0.0;
  const bool ok = f.problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  for (std::size_t i = 0; i < f.residuals.size(); ++i) f.residuals[i]->warm = saved[i];
  return ok && std::isfinite(cost);
}

/// Ceres's Huber ρ(s) of a squared residual norm s at scale b.
double huber(double s, double b) { return s <= b * b ? s : 2.0 * b * std::sqrt(s) - b * b; }

/// Upper 99.9 % point of χ² with ν degrees of freedom (Wilson–Hilferty; within 0.5 % for ν ≥ 30).
double chi2_999(double nu) {
  constexpr double z = 3.090232306167813;  // standard normal 99.9 % point
  const double a = 2.0 / (9.0 * nu);
  const double c = 1.0 - a + z * std::sqrt(a);
  return nu * c * c * c;
}

/// Observability: singular values of the column-scaled Jacobian at p over the rows in use
/// (no loss).  Appends to `held` the parameters to hold (greedy: the largest component of
/// each null direction) and describes the null directions in `note`.
bool check_observability(const LegGeometry& base, const std::vector<const GeometrySample*>& rows,
                         const std::vector<NaturalCoords>& warm, const std::vector<bool>& use,
                         const GeometryParams& p, std::array<bool, kNumGeometryParams>& held,
                         std::array<bool, kNumGeometryParams>& unobservable, double tol,
                         const double range[3], const LegModel& leg, std::string& note,
                         double& quantization_variance) {
  // JᵀJ accumulated directly (10×10).
  Eigen::Matrix<double, kNumGeometryParams, kNumGeometryParams> H =
      Eigen::Matrix<double, kNumGeometryParams, kNumGeometryParams>::Zero();
  int n_rows = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!use[i]) continue;
    FootResidual fr{&base, rows[i]->L1, rows[i]->L2, rows[i]->theta3, rows[i]->p_LegFoot, warm[i]};
    ceres::AutoDiffCostFunction<FootResidual, 3, kNumGeometryParams> cost(new FootResidual(fr));
    const double* params[1] = {p.data()};
    double r[3];
    Eigen::Matrix<double, 3, kNumGeometryParams, Eigen::RowMajor> J;
    double* jac[1] = {J.data()};
    if (!cost.Evaluate(params, r, jac)) continue;
    H += J.transpose() * J;
    ++n_rows;
  }
  // The readings are quantized to their encoders (uniform over a count: variance 1/12
  // count²); through ∂p/∂q_j (the offset columns) that is foot variance the fit cannot
  // remove, the mean over the rows [m²].
  const double cpu[3] = {leg.screw1.counts_per_unit, leg.screw2.counts_per_unit, leg.hip.counts_per_unit};
  quantization_variance = 0.0;
  for (int j = 0; j < 3; ++j)
    if (cpu[j] > 0.0 && n_rows > 0)
      quantization_variance += H(7 + j, 7 + j) / n_rows / (12.0 * cpu[j] * cpu[j]);
  bool any = false;
  for (int round = 0; round < kNumGeometryParams; ++round) {
    std::vector<int> free;
    for (int k = 0; k < kNumGeometryParams; ++k)
      if (!held[static_cast<std::size_t>(k)]) free.push_back(k);
    if (free.empty()) break;
    const int n = static_cast<int>(free.size());
    Eigen::MatrixXd Hs(n, n);
    Eigen::VectorXd d(n);
    for (int a = 0; a < n; ++a) d(a) = std::sqrt(std::max(H(free[a], free[a]), 1e-300));
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) Hs(a, b) = H(free[a], free[b]) / (d(a) * d(b));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hs);
    const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(0.0);
    const double smax = std::sqrt(lam(n - 1));
    const double smin = std::sqrt(lam(0));
    if (smin > tol * smax && H(free[0], free[0]) > 0.0) break;
    any = true;
    const Eigen::VectorXd v = es.eigenvectors().col(0);
    int worst = 0;
    std::string combo;
    for (int a = 0; a < n; ++a) {
      if (std::abs(v(a)) > std::abs(v(worst))) worst = a;
      if (std::abs(v(a)) > 0.2) {
        combo += (combo.empty() ? "" : ", ") + std::string(kParamNames[static_cast<std::size_t>(free[a])]);
        unobservable[static_cast<std::size_t>(free[a])] = true;
      }
    }
    const auto wp = static_cast<GeometryParam>(free[worst]);
    note += (note.empty() ? "" : "; ") + std::string("the log cannot tell apart {") + combo +
            "} (relative singular value " + fmt(smin / smax, 9) + "): " + motion_for(wp, range, leg) +
            " would observe " + kParamNames[static_cast<std::size_t>(free[worst])];
    held[static_cast<std::size_t>(free[worst])] = true;
  }
  return !any;
}

}  // namespace

const char* geometry_param_name(GeometryParam p) noexcept {
  return kParamNames[static_cast<std::size_t>(p)];
}

bool geometry_param_from_name(const std::string& name, GeometryParam& out) noexcept {
  for (int k = 0; k < kNumGeometryParams; ++k)
    if (name == kParamNames[static_cast<std::size_t>(k)]) {
      out = static_cast<GeometryParam>(k);
      return true;
    }
  return false;
}

GeometryParams geometry_params_of(const LegModel& leg) noexcept {
  const LegGeometry& g = leg.geometry;
  return {g.R1, g.R2, g.R3, g.R4, g.R5, g.R6, g.R7, 0.0, 0.0, 0.0};
}

bool apply_geometry_params(const GeometryParams& p, LegModel& leg) {
  LegGeometry g = geometry_with(leg.geometry, p.data());
  g.L1_min += p[7]; g.L1_max += p[7];
  g.L2_min += p[8]; g.L2_max += p[8];
  // The hip's zero offset likewise moves its range (the switches are where the fit says):
  // homing reads θ3_max at the over-travel switch, so true θ3 = reading + dθ3 everywhere.
  g.theta3_min += p[9]; g.theta3_max += p[9];
  if (!assemble_home(g)) return false;
  leg.geometry = g;
  leg.home_L1 += p[7];
  leg.home_L2 += p[8];
  leg.home_theta3 += p[9];
  return true;
}

namespace {

const char* termination_name(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE: return "CONVERGENCE";
    case ceres::NO_CONVERGENCE: return "NO_CONVERGENCE";
    case ceres::FAILURE: return "FAILURE";
    case ceres::USER_SUCCESS: return "USER_SUCCESS";
    case ceres::USER_FAILURE: return "USER_FAILURE";
  }
  return "?";
}

std::string mm(double v, int prec = 3) { return fmt(v * 1e3, prec) + " mm"; }

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The acceptance checks of a finished fit (docs/calibration.md, "Acceptance"): each failed
/// one as "check: measured value, bound", a line each; empty if the fit is accepted.
std::string acceptance(const LegGeometryFit& fit, const PassReport pass[2], bool evaluates_at_fit,
                       const LegModel& leg, const GeometryFitOptions& o) {
  std::vector<std::string> why;
  // A residual that fails at a trial step only rejects that step (Ceres shrinks its trust
  // region); one that fails at an iterate ends the pass in FAILURE, and the solution must
  // evaluate everywhere.
  for (int k = 0; k < 2; ++k)
    if (!pass[k].converged())
      why.push_back("Ceres pass " + std::to_string(k + 1) + " ended " + termination_name(pass[k].termination) +
                    " after " + std::to_string(pass[k].iterations) + " iterations, " +
                    std::to_string(pass[k].failed_evaluations) +
                    " residual evaluations failed (FK not converged or on the other assembly branch) (" +
                    pass[k].message + "); required: CONVERGENCE");
  if (!evaluates_at_fit)
    why.push_back("Ceres cannot evaluate every inlier's residual at the fitted parameters (FK does not converge "
                  "there); required: all");
  if (!(fit.robust_cost_after < fit.robust_cost_before))
    why.push_back("robust cost " + sci(fit.robust_cost_after * 1e6) + " mm² after the fit, not below the nominal "
                  "model's " + sci(fit.robust_cost_before * 1e6) + " mm²");
  if (!(fit.rms_after <= fit.rms_bound))
    why.push_back("foot RMS " + mm(fit.rms_after, 4) + " above " + mm(fit.rms_bound, 4) + ", the most that " +
                  mm(o.measurement_noise, 4) + " of measurement noise per axis (--noise) and " +
                  mm(std::sqrt(fit.quantization_variance), 4) + " of reading quantization give (chi-square 99.9 %, x" +
                  fmt(o.noise_tolerance, 2) + "): wrong units (metres), a wrong leg or model, or a noisier "
                  "measurement than stated");
  const double share = fit.samples > 0 ? static_cast<double>(fit.unconverged) / fit.samples : 1.0;
  if (share > o.max_unassembled_fraction)
    why.push_back(std::to_string(fit.unconverged) + " of " + std::to_string(fit.samples) + " samples (" +
                  fmt(100.0 * share, 1) + " %) do not assemble on the nominal or the fitted model, at most " +
                  fmt(100.0 * o.max_unassembled_fraction, 1) + " % allowed");
  const LegGeometry& g = leg.geometry;
  const double range[3] = {g.L1_max - g.L1_min, g.L2_max - g.L2_min, g.theta3_max - g.theta3_min};
  for (int k = 0; k < kNumGeometryParams; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (fit.held[i]) continue;
    const double v = fit.after[i], v0 = fit.before[i];
    if (k < 7) {
      // R1..R5 are link lengths; R6, R7 place the pivot (either sign).
      const bool positive = k >= 5 || v > 0.0;
      if (!positive || !(std::abs(v - v0) <= o.max_length_change))
        why.push_back(std::string(kParamNames[i]) + " = " + mm(v) + " outside its bounds (" +
                      (k < 5 ? "positive, " : "") + "within " + mm(o.max_length_change, 1) + " of the nominal " +
                      mm(v0) + ")");
    } else {
      const int j = k - 7;
      if (!(std::abs(v) <= range[j])) {
        const bool hip = j == 2;
        const double s = hip ? 180.0 / 3.14159265358979323846 : 1e3;
        const char* u = hip ? " deg" : " mm";
        why.push_back(std::string(kParamNames[i]) + " = " + fmt(v * s, 3) + u + " outside +-" +
                      fmt(range[j] * s, 3) + u + " (the " + (hip ? "hip's range" : j == 0 ? "L1 stroke" : "L2 stroke") +
                      ")");
      }
    }
  }
  std::string out;
  for (const auto& w : why) out += "\n  " + w;
  return out;
}

}  // namespace

GeometryFitResult fit_geometry(const RobotModel& nominal, const std::vector<GeometrySample>& samples,
                               const GeometryFitOptions& options) {
  GeometryFitResult res;
  res.model = nominal;
  if (!(options.measurement_noise > 0.0) || !(options.noise_tolerance >= 1.0) ||
      options.max_samples_per_leg < options.min_samples) {
    res.error = "options: measurement noise must be positive, the noise tolerance at least 1 and the sample "
                "ceiling at least min_samples (" + std::to_string(options.min_samples) + ")";
    return res;
  }
  std::array<LegData, kNumLegs> by_leg;
  for (const auto& s : samples)
    if (const auto n = leg_number(s.leg)) by_leg[n->slot().index()].rows.push_back(&s);
  std::vector<int> legs = options.legs;
  if (legs.empty())
    for (LegNumber n : kLegNumbers)
      if (!by_leg[n.slot().index()].rows.empty()) legs.push_back(n.value());
  if (legs.empty()) {
    res.error = "no geometry samples";
    return res;
  }
  std::string errors;
  for (int leg_no : legs) {
    const std::optional<LegNumber> number = leg_number(leg_no);
    if (!number) {
      res.error = "leg " + std::to_string(leg_no) + " does not exist (legs are 1..6)";
      return res;
    }
    const LegSlot slot = number->slot();
    const auto& rows_all = by_leg[slot.index()].rows;
    const LegModel& leg = nominal.legs[slot.index()];
    const std::string who = "leg " + std::to_string(leg_no);
    if (static_cast<int>(rows_all.size()) < options.min_samples) {
      errors += (errors.empty() ? "" : "\n") + who + ": " + std::to_string(rows_all.size()) +
                " samples, at least " + std::to_string(options.min_samples) + " needed";
      continue;
    }
    LegGeometryFit fit;
    fit.leg = leg_no;
    fit.log_samples = static_cast<int>(rows_all.size());
    fit.before = geometry_params_of(leg);
    fit.counts_per_unit[0] = leg.screw1.counts_per_unit;
    fit.counts_per_unit[1] = leg.screw2.counts_per_unit;
    fit.counts_per_unit[2] = leg.hip.counts_per_unit;
    for (GeometryParam h : options.fixed) fit.held[static_cast<std::size_t>(h)] = true;

    // Above the ceiling, an evenly spaced subset in log order (the first row, the home pose,
    // included): the fit's memory and time grow with its samples.
    std::vector<const GeometrySample*> decimated;
    const auto ceiling = static_cast<std::size_t>(options.max_samples_per_leg);
    if (rows_all.size() > ceiling) {
      decimated.reserve(ceiling);
      for (std::size_t k = 0; k < ceiling; ++k) decimated.push_back(rows_all[k * rows_all.size() / ceiling]);
      fit.note = who + ": " + std::to_string(rows_all.size()) + " samples, above the ceiling of " +
                 std::to_string(ceiling) + " a leg: fitting an evenly spaced " + std::to_string(ceiling) +
                 " of them (--max-samples)";
      res.notes.push_back(fit.note);
    }
    const std::vector<const GeometrySample*>& rows = decimated.empty() ? rows_all : decimated;
    fit.samples = static_cast<int>(rows.size());

    // Initial warm starts: assemble at the nominal model (continuation from home).
    std::vector<NaturalCoords> warm(rows.size());
    std::vector<bool> use(rows.size(), true);
    std::vector<Eigen::Vector3d> r0(rows.size(), Eigen::Vector3d::Zero());
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const GeometrySample& s = *rows[i];
      const double q[3] = {s.L1, s.L2, s.theta3};
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
      NaturalCoords x;
      Eigen::Vector3d foot;
      if (!assemble(leg.geometry, s.L1, s.L2, x) || !foot_at(leg.geometry, fit.before, s, x, foot)) {
        use[i] = false;
        ++fit.unconverged;
        continue;
      }
      warm[i] = x;
      r0[i] = s.p_LegFoot - foot;
    }
    const double range[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    if (fit.unconverged * 2 > fit.samples) {
      errors += (errors.empty() ? "" : "\n") + who + ": " + std::to_string(fit.unconverged) + " of " +
                std::to_string(fit.samples) + " joint readings do not assemble on the nominal model (first: " +
                "line " + std::to_string(rows[0]->line) + "); wrong leg, units (metres, radians) or model?";
      continue;
    }

    // Observability at the nominal point.
    if (!check_observability(leg.geometry, rows, warm, use, fit.before, fit.held, fit.unobservable,
                             options.rank_tolerance, range, leg, fit.observability_note,
                             fit.quantization_variance) &&
        !options.hold_unobservable) {
      errors += (errors.empty() ? "" : "\n") + who + ": too little excitation: " + fit.observability_note +
                " (hold them with --fix NAME or --hold-unobservable)";
      continue;
    }

    // Pass 1: Huber at the initial scale on every sample.
    GeometryParams p = fit.before;
    PassReport pass[2];
    Fit f1;
    build(f1, leg.geometry, rows, warm, use, options.initial_loss_scale, p.data(), fit.held);
    pass[0] = solve(f1, options.max_iterations);
    f1.problem.reset();  // its warm starts are not used again
    fit.iterations = pass[0].iterations;

    // Residuals after pass 1, robust σ, outliers.
    std::vector<Eigen::Vector3d> r1(rows.size(), Eigen::Vector3d::Zero());
    std::vector<NaturalCoords> warm1 = warm;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!use[i]) continue;
      Eigen::Vector3d foot;
      if (!foot_at(leg.geometry, p, *rows[i], warm1[i], foot)) {
        use[i] = false;
        ++fit.unconverged;
        continue;
      }
      r1[i] = rows[i]->p_LegFoot - foot;
    }
    double sig = robust_sigma(r1, use);
    fit.is_outlier.assign(rows.size(), false);
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (use[i] && r1[i].norm() > options.outlier_threshold * std::max(sig, 1e-9)) {
        use[i] = false;
        fit.is_outlier[i] = true;
        ++fit.outliers;
      }

    // Pass 2: inliers, Huber at 2σ.
    const double huber2 = 2.0 * std::max(sig, 1e-9);
    Fit f2;
    build(f2, leg.geometry, rows, warm1, use, huber2, p.data(), fit.held);
    pass[1] = solve(f2, options.max_iterations);
    fit.iterations += pass[1].iterations;
    fit.after = p;

    // Final residuals and σ; an inlier that no longer assembles is counted as such.
    fit.residual_before.assign(rows.size(), 0.0);
    fit.residual_after.assign(rows.size(), 0.0);
    double ss0 = 0, ss1 = 0;
    int n_in = 0;
    std::vector<Eigen::Vector3d> r2(rows.size(), Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      fit.residual_before[i] = r0[i].norm();
      Eigen::Vector3d foot;
      NaturalCoords x = warm1[i];
      if (foot_at(leg.geometry, p, *rows[i], x, foot)) {
        r2[i] = rows[i]->p_LegFoot - foot;
      } else if (use[i]) {
        use[i] = false;
        ++fit.unconverged;
      }
      fit.residual_after[i] = r2[i].norm();
      if (use[i]) {
        ss0 += r0[i].squaredNorm();
        ss1 += r2[i].squaredNorm();
        fit.robust_cost_before += 0.5 * huber(r0[i].squaredNorm(), huber2);
        fit.robust_cost_after += 0.5 * huber(r2[i].squaredNorm(), huber2);
        ++n_in;
      }
    }
    fit.rms_before = std::sqrt(ss0 / std::max(n_in, 1));
    fit.rms_after = std::sqrt(ss1 / std::max(n_in, 1));
    sig = robust_sigma(r2, use);
    fit.robust_sigma = sig;

    int n_free = 0;
    for (bool h : fit.held) n_free += h ? 0 : 1;
    const double dof = std::max(3.0 * n_in - n_free, 1.0);

    // Acceptance: Σ|r|² of noise of per-axis variance s² = (3σ² + q²)/3 is s² χ²(dof), so the
    // RMS over n_in inliers stays below s √(χ²₀.₉₉₉(dof) / n_in) in all but 0.1 % of logs;
    // the stated σ is trusted to `noise_tolerance`.
    const double s2 = (3.0 * options.measurement_noise * options.measurement_noise + fit.quantization_variance) / 3.0;
    fit.rms_bound = options.noise_tolerance * std::sqrt(s2 * chi2_999(dof) / std::max(n_in, 1));
    // (ceres::Covariance does not check its own evaluation: it must not run where one fails.)
    const std::string refused = acceptance(fit, pass, evaluates(f2), leg, options);
    if (!refused.empty()) {
      errors += (errors.empty() ? "" : "\n") + who + ": the fit is refused (docs/calibration.md, Acceptance):" + refused;
      continue;
    }

    // Covariance (unit-variance residuals assumed by Ceres: scale by the residual variance).
    const double var = ss1 / dof;
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-14;
    co.num_threads = 2;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{p.data(), p.data()}};
    if (n_free > 0 && cov.Compute(blocks, f2.problem.get())) {
      double C[kNumGeometryParams * kNumGeometryParams];
      cov.GetCovarianceBlock(p.data(), p.data(), C);
      for (int k = 0; k < kNumGeometryParams; ++k)
        fit.sigma[static_cast<std::size_t>(k)] =
            fit.held[static_cast<std::size_t>(k)] ? 0.0 : std::sqrt(std::max(C[k * kNumGeometryParams + k], 0.0) * var);
    }

    // Weakly observable parameters: σ above target.
    {
      double t1lo = 1e300, t1hi = -1e300;
      LegGeometry gf = geometry_with(leg.geometry, p.data());
      for (std::size_t i = 0; i < rows.size(); ++i) {
        if (!use[i]) continue;
        const double t1 = modelling_from_natural(gf, warm1[i], 0.0).theta1;
        t1lo = std::min(t1lo, t1);
        t1hi = std::max(t1hi, t1);
      }
      fit.theta1_lo = t1lo;
      fit.theta1_hi = t1hi;
      constexpr double kDeg = 180.0 / 3.14159265358979323846;
      std::string names;
      bool circle = false;
      double worst_ratio = 0.0;
      for (int k = 0; k < kNumGeometryParams; ++k) {
        const auto i = static_cast<std::size_t>(k);
        if (fit.held[i]) continue;
        const bool is_offset = k >= static_cast<int>(GeometryParam::kOffsetL1);
        const double scale = is_offset ? fit.counts_per_unit[k - static_cast<int>(GeometryParam::kOffsetL1)] : 1.0;
        const double target = is_offset ? options.offset_sigma_target_counts : options.length_sigma_target;
        const double sig_k = fit.sigma[i] * scale;
        if (!(sig_k > target)) continue;
        fit.weak[i] = true;
        worst_ratio = std::max(worst_ratio, sig_k / target);
        names += (names.empty() ? "" : ", ") + std::string(kParamNames[i]) + " (sigma " +
                 (is_offset ? fmt(sig_k, 1) + " counts" : fmt(fit.sigma[i] * 1e3, 4) + " mm") + ")";
        circle = circle || k == 0 || k == 5 || k == 6;
      }
      if (!names.empty()) {
        fit.weak_note = names + " above the target sigma (" + fmt(options.length_sigma_target * 1e3, 4) + " mm, " +
                        fmt(options.offset_sigma_target_counts, 1) + " count): about " +
                        fmt(worst_ratio * worst_ratio * n_in, 0) + " samples like these would reach it";
        if (circle)
          fit.weak_note += "; the coupler midpoint sweeps only theta1 in [" + fmt(t1lo * kDeg, 1) + ", " +
                           fmt(t1hi * kDeg, 1) + "] deg, an arc on which the pivot (R6, R7) and the radius R1 are "
                           "hard to tell apart: measure R1 on the bench and hold it (--fix R1), or sweep theta1 wider";
      }
    }

    LegModel updated = leg;
    if (!apply_geometry_params(p, updated)) {
      errors += (errors.empty() ? "" : "\n") + who + ": the fitted geometry does not assemble at the home pose";
      continue;
    }
    res.model.legs[slot.index()] = updated;
    res.legs.push_back(std::move(fit));
  }
  if (!errors.empty()) {
    res.error = errors;
    return res;
  }
  res.ok = true;
  return res;
}

}  // namespace hexplorer::calib
