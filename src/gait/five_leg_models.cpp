#include "hexplorer/gait/five_leg_models.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "hexplorer/gait/five_leg_phase.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::gait {

Eigen::Vector2d five_leg_body_from_leg(const LegGaitModel& leg, const Eigen::Vector2d& p_L) {
  const double c = std::cos(leg.delta), s = std::sin(leg.delta);
  return {c * p_L(0) + s * p_L(1) + leg.rho * c, -s * p_L(0) + c * p_L(1) - leg.rho * s};
}

namespace {

bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

/// {B} (x, z) direction → leg frame: R_y(δ)ᵀ.
Eigen::Vector2d leg_from_body_direction(const LegGaitModel& leg, const Eigen::Vector2d& v_B) {
  const double c = std::cos(leg.delta), s = std::sin(leg.delta);
  return {c * v_B(0) - s * v_B(1), s * v_B(0) + c * v_B(1)};
}

/// The largest s ≤ 1 with c' + s (v_k − c) inside the convex counter-clockwise polygon for
/// every vertex v_k (the edge half-planes n·x ≤ b are linear in s); 0 when c' is outside.
double largest_scale(const WorkspacePolygonTpl<double, kWorkspaceVertices>& cwv, const Eigen::Vector2d& c,
                     const Eigen::Vector2d& c_new) {
  constexpr int N = kWorkspaceVertices;
  double s_max = 1.0;
  for (int e = 0; e < N; ++e) {
    const Eigen::Vector2d a = cwv.vertex.col(e), b = cwv.vertex.col((e + 1) % N);
    const Eigen::Vector2d t = b - a;
    const Eigen::Vector2d n(t(1), -t(0));  // outward normal of a counter-clockwise edge
    const double room = n.dot(a - c_new);  // b_e − n·c' ≥ 0 inside
    if (room < 0.0) return 0.0;
    for (int k = 0; k < N; ++k) {
      const double grow = n.dot(Eigen::Vector2d(cwv.vertex.col(k)) - c);
      if (grow > 0.0) s_max = std::min(s_max, room / grow);
    }
  }
  return s_max;
}

struct Candidate {
  double margin = -std::numeric_limits<double>::infinity();
  double d = 0.0, w = 0.0;
  std::array<double, 6> scale{};
};

/// The smallest four-leg S_M, COM on the body axis, leg g out and each other leg lifted in
/// turn, with the support feet anywhere in their CWV'_j (body frame vertices): an edge of a
/// four-leg polygon joins two legs adjacent around the body among the four, and its
/// distance from the COM is smallest with its two feet on some pair of vertices of their
/// CWVs (the line through the two feet is extreme at the regions' corners).
double worst_four_leg_margin(const std::array<std::array<Eigen::Vector2d, kWorkspaceVertices>, 6>& cwv_B, int g,
                             double length) {
  double worst = std::numeric_limits<double>::infinity();
  for (int j = 1; j <= 6; ++j) {
    if (j == g) continue;
    std::array<int, 4> legs{};
    int n = 0;
    for (int i = 1; i <= 6; ++i)
      if (i != g && i != j) legs[static_cast<std::size_t>(n++)] = i;
    for (int e = 0; e < 4; ++e) {
      // Legs are numbered counter-clockwise in (x, z) (leg_numbering.hpp): interior on the left.
      const auto& A = cwv_B[static_cast<std::size_t>(legs[static_cast<std::size_t>(e)] - 1)];
      const auto& B = cwv_B[static_cast<std::size_t>(legs[static_cast<std::size_t>((e + 1) % 4)] - 1)];
      for (const Eigen::Vector2d& a : A)
        for (const Eigen::Vector2d& b : B) {
          const Eigen::Vector2d t = b - a;
          const double d = (t(0) * (0.0 - a(1)) - t(1) * (0.0 - a(0))) / t.norm();  // left of a→b
          worst = std::min(worst, d / length);
        }
    }
  }
  return worst;
}

}  // namespace

bool make_five_leg_plans(const RobotModel& robot, const GaitModels& six, const FiveLegConfig& c,
                         std::array<FiveLegPlan, 6>& out, std::string* why) {
  (void)robot;
  if (!(c.min_cwv_scale > 0.0 && c.min_cwv_scale <= 1.0))
    return fail(why, "five-leg gait: min_cwv_scale must be in (0, 1], got " + std::to_string(c.min_cwv_scale));
  if (!(c.grid_step > 0.0) || !(c.max_body_shift >= 0.0) || !(c.max_draw >= 0.0))
    return fail(why, "five-leg gait: grid_step must be positive, max_body_shift and max_draw not negative");
  // The S_M normalizing length: the nominal foothold radius (stability_margin.hpp).
  double length = 0.0;
  for (const LegGaitModel& m : six.legs) length += five_leg_body_from_leg(m, m.centre).norm() / 6.0;
  const int n_d = static_cast<int>(std::floor(c.max_body_shift / c.grid_step + 1e-9));
  const int n_w = static_cast<int>(std::floor(c.max_draw / c.grid_step + 1e-9));
  for (int g = 1; g <= 6; ++g) {
    const LegGaitModel& mg = six.legs[static_cast<std::size_t>(g - 1)];
    const Eigen::Vector2d u_g = five_leg_body_from_leg(mg, mg.centre).normalized();
    const int n1 = g % 6 + 1, n2 = (g + 4) % 6 + 1;  // the gap's neighbours
    Candidate best;
    for (int id = 0; id <= n_d; ++id) {
      for (int iw = 0; iw <= n_w; ++iw) {
        const double d = id * c.grid_step, w = iw * c.grid_step;
        Candidate cand;
        cand.d = d;
        cand.w = w;
        std::array<std::array<Eigen::Vector2d, kWorkspaceVertices>, 6> cwv_B{};
        bool ok = true;
        for (int j = 1; j <= 6 && ok; ++j) {
          const std::size_t k = static_cast<std::size_t>(j - 1);
          const LegGaitModel& m = six.legs[k];
          const Eigen::Vector2d c_B = five_leg_body_from_leg(m, m.centre);
          if (j == g) continue;
          // Feet relative to the body move by +d u_g when the body moves −d u_g.
          Eigen::Vector2d shift_B = d * u_g;
          if (j == n1 || j == n2) {
            const Eigen::Vector2d u_j = c_B.normalized();
            const Eigen::Vector2d t = (u_g - u_g.dot(u_j) * u_j).normalized();
            shift_B += w * t;
          }
          const Eigen::Vector2d c_new = m.centre + leg_from_body_direction(m, shift_B);
          cand.scale[k] = largest_scale(m.cwv, m.centre, c_new);
          if (cand.scale[k] < c.min_cwv_scale) ok = false;
          for (int v = 0; v < kWorkspaceVertices; ++v)
            cwv_B[k][static_cast<std::size_t>(v)] = five_leg_body_from_leg(
                m, c_new + cand.scale[k] * (Eigen::Vector2d(m.cwv.vertex.col(v)) - m.centre));
        }
        if (!ok) continue;
        cand.margin = worst_four_leg_margin(cwv_B, g, length);
        if (cand.margin > best.margin + 1e-12) best = cand;
      }
    }
    if (!std::isfinite(best.margin))
      return fail(why, "five-leg gait: leg " + std::to_string(g) +
                       " parked: no body shift keeps every stroke scale >= min_cwv_scale " +
                       std::to_string(c.min_cwv_scale));
    FiveLegPlan& p = out[static_cast<std::size_t>(g - 1)];
    p = FiveLegPlan{};
    p.parked = g;
    p.models = six;
    p.models.brain.beta_min = kFiveLegDutyFactorFloor;
    p.models.brain.beta_before_governor = true;
    p.body_shift = -best.d * u_g;
    p.draw = best.w;
    p.design_margin = best.margin;
    p.cwv_scale = best.scale;
    p.cwv_scale[static_cast<std::size_t>(g - 1)] = 0.0;
    for (int j = 1; j <= 6; ++j) {
      const std::size_t k = static_cast<std::size_t>(j - 1);
      LegGaitModel& m = p.models.legs[k];
      m.parked_leg = g;
      if (j == g) continue;
      const LegGaitModel& m6 = six.legs[k];
      Eigen::Vector2d shift_B = best.d * u_g;
      if (j == n1 || j == n2) {
        const Eigen::Vector2d u_j = five_leg_body_from_leg(m6, m6.centre).normalized();
        shift_B += best.w * (u_g - u_g.dot(u_j) * u_j).normalized();
      }
      const Eigen::Vector2d c_new = m6.centre + leg_from_body_direction(m6, shift_B);
      const double s = best.scale[k];
      for (int v = 0; v < kWorkspaceVertices; ++v)
        m.cwv.vertex.col(v) = c_new + s * (Eigen::Vector2d(m6.cwv.vertex.col(v)) - m6.centre);
      m.has_target_region = true;
      m.target_region = m6.cwv;
      m.cwv.centre = c_new;
      m.cwv.scale = m6.cwv.scale * s;
      m.centre = c_new;
      m.circle_radius = m6.circle_radius * s;
    }
  }
  return true;
}

}  // namespace hexplorer::gait
