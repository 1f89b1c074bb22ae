// Geometry calibration (include/hexplorer/calib/geometry_fit.hpp): R1..R7 and encoder zero
// offsets per leg, the project's FK on ceres::Jet.
#include "hexplorer/calib/geometry_fit.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>

#include "hexplorer/kinematics/forward_kinematics.hpp"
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
struct FootResidual {
  const LegGeometry* base;
  double L1, L2, theta3;
  Eigen::Vector3d p_measured;
  mutable NaturalCoords warm;

  template <typename T>
  bool operator()(const T* p, T* r) const {
    const LegGeometryTpl<T> g = geometry_with(*base, p);
    LegKinematicStateTpl<T> st;
    st.natural = NaturalCoordsTpl<T>{T(warm.vc + 1e-6), T(warm.ve - 1e-6), T(warm.wc + 1e-6), T(warm.we)};
    st.valid = true;
    const JointCoordsTpl<T> q{T(L1) + p[7], T(L2) + p[8], T(theta3) + p[9]};
    FkOptions o;
    o.max_iterations = 12;
    if (!forward_kinematics(g, q, st, o).converged()) return false;
    // Reject a solution on another assembly branch (a trial step far out).
    if (value_of(actuation_determinant(g, st.natural)) * base->assembly_sign <= 0.0) return false;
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
};

void build(Fit& f, const LegGeometry& base, const std::vector<const GeometrySample*>& rows,
           const std::vector<NaturalCoords>& warm, const std::vector<bool>& use, double huber, double* p,
           const std::array<bool, kNumGeometryParams>& held) {
  f.problem = std::make_unique<ceres::Problem>();
  f.blocks.clear();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!use[i]) continue;
    auto* fr = new FootResidual{&base, rows[i]->L1, rows[i]->L2, rows[i]->theta3, rows[i]->p_LegFoot, warm[i]};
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

int solve(Fit& f, int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.num_threads = 2;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, f.problem.get(), &sum);
  return static_cast<int>(sum.iterations.size());
}

/// Observability: singular values of the column-scaled Jacobian at p over the rows in use
/// (no loss).  Appends to `held` the parameters to hold (greedy: the largest component of
/// each null direction) and describes the null directions in `note`.
bool check_observability(const LegGeometry& base, const std::vector<const GeometrySample*>& rows,
                         const std::vector<NaturalCoords>& warm, const std::vector<bool>& use,
                         const GeometryParams& p, std::array<bool, kNumGeometryParams>& held,
                         std::array<bool, kNumGeometryParams>& unobservable, double tol,
                         const double range[3], const LegModel& leg, std::string& note) {
  // JᵀJ accumulated directly (10×10).
  Eigen::Matrix<double, kNumGeometryParams, kNumGeometryParams> H =
      Eigen::Matrix<double, kNumGeometryParams, kNumGeometryParams>::Zero();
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
  }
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

GeometryFitResult fit_geometry(const RobotModel& nominal, const std::vector<GeometrySample>& samples,
                               const GeometryFitOptions& options) {
  GeometryFitResult res;
  res.model = nominal;
  std::array<LegData, kNumLegs> by_leg;
  for (const auto& s : samples)
    if (s.leg >= 1 && s.leg <= kNumLegs) by_leg[static_cast<std::size_t>(s.leg - 1)].rows.push_back(&s);
  std::vector<int> legs = options.legs;
  if (legs.empty())
    for (int i = 1; i <= kNumLegs; ++i)
      if (!by_leg[static_cast<std::size_t>(i - 1)].rows.empty()) legs.push_back(i);
  if (legs.empty()) {
    res.error = "no geometry samples";
    return res;
  }
  std::string errors;
  for (int leg_no : legs) {
    if (leg_no < 1 || leg_no > kNumLegs) {
      res.error = "leg " + std::to_string(leg_no) + " does not exist (legs are 1..6)";
      return res;
    }
    const auto& rows_all = by_leg[static_cast<std::size_t>(leg_no - 1)].rows;
    const LegModel& leg = nominal.legs[static_cast<std::size_t>(leg_no - 1)];
    const std::string who = "leg " + std::to_string(leg_no);
    if (static_cast<int>(rows_all.size()) < options.min_samples) {
      errors += (errors.empty() ? "" : "\n") + who + ": " + std::to_string(rows_all.size()) +
                " samples, at least " + std::to_string(options.min_samples) + " needed";
      continue;
    }
    LegGeometryFit fit;
    fit.leg = leg_no;
    fit.samples = static_cast<int>(rows_all.size());
    fit.before = geometry_params_of(leg);
    fit.counts_per_unit[0] = leg.screw1.counts_per_unit;
    fit.counts_per_unit[1] = leg.screw2.counts_per_unit;
    fit.counts_per_unit[2] = leg.hip.counts_per_unit;
    for (GeometryParam h : options.fixed) fit.held[static_cast<std::size_t>(h)] = true;

    // Initial warm starts: assemble at the nominal model (continuation from home).
    const std::vector<const GeometrySample*>& rows = rows_all;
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
                             options.rank_tolerance, range, leg, fit.observability_note) &&
        !options.hold_unobservable) {
      errors += (errors.empty() ? "" : "\n") + who + ": too little excitation: " + fit.observability_note +
                " (hold them with --fix NAME or --hold-unobservable)";
      continue;
    }

    // Pass 1: Huber at the initial scale on every sample.
    GeometryParams p = fit.before;
    Fit f1;
    build(f1, leg.geometry, rows, warm, use, options.initial_loss_scale, p.data(), fit.held);
    fit.iterations = solve(f1, options.max_iterations);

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
    Fit f2;
    build(f2, leg.geometry, rows, warm1, use, 2.0 * std::max(sig, 1e-9), p.data(), fit.held);
    fit.iterations += solve(f2, options.max_iterations);
    fit.after = p;

    // Final residuals and σ.
    fit.residual_before.assign(rows.size(), 0.0);
    fit.residual_after.assign(rows.size(), 0.0);
    double ss0 = 0, ss1 = 0;
    int n_in = 0;
    std::vector<Eigen::Vector3d> r2(rows.size(), Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      fit.residual_before[i] = r0[i].norm();
      Eigen::Vector3d foot;
      NaturalCoords x = warm1[i];
      if (foot_at(leg.geometry, p, *rows[i], x, foot)) r2[i] = rows[i]->p_LegFoot - foot;
      fit.residual_after[i] = r2[i].norm();
      if (use[i]) {
        ss0 += r0[i].squaredNorm();
        ss1 += r2[i].squaredNorm();
        ++n_in;
      }
    }
    fit.rms_before = std::sqrt(ss0 / std::max(n_in, 1));
    fit.rms_after = std::sqrt(ss1 / std::max(n_in, 1));
    sig = robust_sigma(r2, use);
    fit.robust_sigma = sig;

    // Covariance (unit-variance residuals assumed by Ceres: scale by the residual variance).
    int n_free = 0;
    for (bool h : fit.held) n_free += h ? 0 : 1;
    const double dof = std::max(3.0 * n_in - n_free, 1.0);
    const double s2 = ss1 / dof;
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
            fit.held[static_cast<std::size_t>(k)] ? 0.0 : std::sqrt(std::max(C[k * kNumGeometryParams + k], 0.0) * s2);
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
    res.model.legs[static_cast<std::size_t>(leg_no - 1)] = updated;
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
