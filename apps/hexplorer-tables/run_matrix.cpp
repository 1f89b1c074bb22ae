// hexplorer-tables: the run matrix (run_matrix.hpp).
#include "run_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/sim/body_motion.hpp"

namespace hexplorer::tables_app {
namespace {

constexpr double kMaxTime = 600.0;     // safety cap on simulated time [s]

int edge_class(const gait::LegGaitModel& m, const Vec2<double>& p) {
  constexpr int N = gait::kWorkspaceVertices;
  int best = 0;
  double best_d = 1e300;
  for (int k = 0; k < N; ++k) {
    const Vec2<double> a = m.cwv.vertex.col(k), b = m.cwv.vertex.col((k + 1) % N);
    const Vec2<double> e = b - a;
    double t = (p - a).dot(e) / e.squaredNorm();
    t = std::clamp(t, 0.0, 1.0);
    const double d = (a + t * e - p).norm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  // Edges: 0 radial at θ3_max, 1 … N−3 outer chords, N−2 radial at θ3_min, N−1 inner.
  if (best == 0) return 0;
  if (best == N - 2) return 2;
  if (best == N - 1) return 3;
  return 1;
}

}  // namespace

bool run_case(const RobotModel& robot, const gait::BodyInputs& raw, MarginMethod margin,
              FootholdMethod foothold, RunResult& out, std::string* why) {
  sim::KinematicSimulationConfig config;
  config.gait.margin = margin;
  config.gait.foothold = foothold;
  sim::KinematicSimulation s;
  if (!s.init(robot, config, why)) return false;
  out = RunResult{};
  // A shadow brain fed the same raw command exposes the input scale (BrainState::input_scale)
  // that the simulation's own brain applies; brain_step is deterministic.
  const gait::BrainModel& bm = s.gait_models().brain;
  gait::BrainState shadow;
  gait::brain_reset(bm, shadow);
  sim::WalkMetricsAccumulator acc;
  acc.add(s.last_row());
  sim::TelemetryRow prev = s.last_row();
  const auto sink = [&](const sim::TelemetryRow& r) {
    acc.add(r);
    for (std::size_t k = 0; k < 6; ++k) {
      if (!(r.legs[k].contact && prev.legs[k].contact)) continue;
      const double d = std::hypot(r.legs[k].foot_W.x() - prev.legs[k].foot_W.x(),
                                  r.legs[k].foot_W.z() - prev.legs[k].foot_W.z());
      if (d > out.drag_m) {
        out.drag_m = d;
        out.drag_t = r.t;
        out.drag_leg = static_cast<int>(k) + 1;
      }
    }
    prev = r;
  };
  std::array<bool, 6> was_support{};
  std::array<bool, 6> have_td{};
  std::array<bool, 6> hit{};
  std::array<Vec2<double>, 6> td{};
  for (int i = 0; i < 6; ++i) was_support[static_cast<std::size_t>(i)] = true;
  while (s.time() < kMaxTime && !s.halt().halted && s.phi() - s.start_phi() < kCycles) {
    gait::brain_step(bm, shadow, raw);
    out.min_scale = std::min(out.min_scale, shadow.input_scale);
    const double phi_before = s.phi();
    s.gait_tick(raw, sink);
    ++out.ticks;
    bool any_boundary = false;
    for (LegSlot i : kLegSlots)
      if (s.leg_state(i).phase.support && s.leg_state(i).at_boundary) any_boundary = true;
    if (any_boundary) {
      ++out.jumps;
      out.jump_phi += s.phi() - phi_before;
    }
    std::optional<LegSlot> limiting;
    double tau_min = 1e300;
    for (LegSlot i : kLegSlots) {
      const std::size_t k = i.index();
      const gait::LegGaitState& st = s.leg_state(i);
      const gait::LegGaitModel& lm = s.gait_models().legs[k];
      LegDiag& d = out.legs[k];
      const bool sup = st.phase.support;
      if (sup) {
        if (st.at_boundary) hit[k] = true;
        if (st.at_boundary || (st.tau > 0.0 && st.tau < lm.horizon)) {
          const double tau = st.at_boundary ? 0.0 : st.tau;
          if (tau < tau_min) {
            tau_min = tau;
            limiting = i;
          }
        }
      }
      if (sup && !was_support[k]) {  // new support phase: its foot in {L_i}
        const Eigen::Vector3d pW = s.last_row().legs[k].foot_W;
        const Eigen::Vector3d pL = sim::leg_from_body(robot.legs[k], robot.rho, sim::body_from_world(s.pose(), pW));
        td[k] = Vec2<double>(pL.x(), pL.z());
        have_td[k] = true;
        hit[k] = false;
      } else if (!sup && was_support[k]) {  // lift-off
        const Vec2<double> lo(st.p_liftoff.x(), st.p_liftoff.z());
        if (have_td[k]) {
          ++d.strokes;
          d.stroke_sum += (lo - td[k]).norm();
          ++d.exit_edge[static_cast<std::size_t>(edge_class(lm, lo))];
          if (hit[k]) ++d.boundary_phases;
        }
        have_td[k] = false;
        hit[k] = false;
      }
      was_support[k] = sup;
    }
    if (limiting) ++out.legs[limiting->index()].limiting_ticks;
  }
  out.final_scale = shadow.input_scale;
  out.final_beta = shadow.beta;
  out.m = acc.result();
  out.halt = s.halt();
  return true;
}

bool run_matrix(const RobotModel& robot, RunMatrix& R, std::string* why) {
  for (std::size_t i = 0; i < kInputs.size(); ++i)
    for (std::size_t mi = 0; mi < kMargins.size(); ++mi)
      for (std::size_t fi = 0; fi < kFootholds.size(); ++fi)
        if (cli::StopSignals::requested()) {  // a signal: stop between runs
          if (why) *why = "interrupted";
          return false;
        } else if (!run_case(robot, kInputs[i].I, kMargins[mi], kFootholds[fi], R[i][mi][fi], why)) {
          return false;
        }
  return true;
}

const char* margin_title(MarginMethod m) {
  switch (m) {
    case MarginMethod::kFirstOrder: return "first-order";
    case MarginMethod::kQuadratic: return "quadratic";
    case MarginMethod::kExact: return "exact";
  }
  return "?";
}

}  // namespace hexplorer::tables_app
