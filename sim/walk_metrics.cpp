#include "hexplorer/sim/walk_metrics.hpp"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "hexplorer/cli/output_file.hpp"

namespace hexplorer::sim {

void WalkMetricsAccumulator::add(const TelemetryRow& r) {
  if (first_) {
    first_ = false;
    prev_ = r;
    phi0_ = r.phi;
    x0_ = r.body_x;
    z0_ = r.body_z;
    for (std::size_t i = 0; i < 6; ++i) {
      in_support_[i] = r.legs[i].support;
      touchdown_[i] = r.legs[i].foot_W;
      phase_slip_[i] = 0.0;
      phase_complete_[i] = false;
    }
    return;
  }
  const double dt = r.t - prev_.t;
  m_.distance_m += std::hypot(r.body_x - prev_.body_x, r.body_z - prev_.body_z);
  // The yaw turned since the last row: a backend's yaw may be an angle in (−π, π]
  // (Bullet's), so the change is taken the short way round.
  m_.rotation_rad += std::abs(std::remainder(r.body_yaw - prev_.body_yaw, 2.0 * std::numbers::pi));
  m_.cycles = r.phi - phi0_;
  m_.duration = r.t;
  m_.net_displacement_m = std::hypot(r.body_x - x0_, r.body_z - z0_);
  m_.min_stability_margin = std::min(m_.min_stability_margin, r.stability_margin);
  m_.min_ground_margin = std::min(m_.min_ground_margin, r.ground_margin);
  sm_sum_ += r.stability_margin;
  ++rows_;
  int n_support = 0, n_grounded = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    const LegTelemetry& l = r.legs[i];
    const LegTelemetry& lp = prev_.legs[i];
    if (l.support) ++support_rows_[i];
    if (l.contact) ++n_support;  // feet bearing load
    if (l.grounded) ++n_grounded;
    const double speed = dt > 0 ? (l.foot_W - lp.foot_W).norm() / dt : 0.0;
    if (l.support != lp.support) m_.max_switch_foot_speed = std::max(m_.max_switch_foot_speed, speed);
    if (!l.support && !lp.support) m_.max_transfer_foot_speed = std::max(m_.max_transfer_foot_speed, speed);
    // A stance is measured from the foot's first contact to its lift-off, whatever the
    // gait calls the leg meanwhile (a transfer foot lands before its support phase
    // begins): on the ground it must not slide.  Slip is the horizontal drift; the
    // vertical settling of the height loop within the contact band is not slip.
    const bool bearing = l.contact;
    const auto horizontal = [](const Eigen::Vector3d& d) { return std::hypot(d.x(), d.z()); };
    if (bearing && !in_support_[i]) {  // touch-down
      touchdown_[i] = l.foot_W;
      phase_slip_[i] = 0.0;
      phase_complete_[i] = true;
    } else if (bearing) {
      phase_slip_[i] = std::max(phase_slip_[i], horizontal(l.foot_W - touchdown_[i]));
    } else if (in_support_[i]) {  // lift-off: a stance ended
      if (phase_complete_[i]) {
        m_.max_support_slip = std::max(m_.max_support_slip, phase_slip_[i]);
        slip_sum_ += phase_slip_[i];
        ++m_.support_phases;
      }
    }
    in_support_[i] = bearing;
  }
  m_.min_support_legs = std::min(m_.min_support_legs, n_support);
  m_.min_grounded_legs = std::min(m_.min_grounded_legs, n_grounded);
  // Without static support: fewer than 3 grounded feet, or the centre of mass not inside them.
  if (n_grounded < 3 || !(r.ground_margin > 0.0)) m_.unsupported_time += dt;
  prev_ = r;
}

WalkMetrics WalkMetricsAccumulator::result() const {
  WalkMetrics m = m_;
  if (rows_ > 0) {
    m.mean_stability_margin = sm_sum_ / static_cast<double>(rows_);
    for (std::size_t i = 0; i < 6; ++i)
      m.support_fraction[i] = static_cast<double>(support_rows_[i]) / static_cast<double>(rows_);
  } else {
    m.min_stability_margin = 0.0;
    m.min_ground_margin = 0.0;
  }
  // Support phases still open at the end count for the worst slip too.
  for (std::size_t i = 0; i < 6; ++i)
    if (in_support_[i] && phase_complete_[i]) m.max_support_slip = std::max(m.max_support_slip, phase_slip_[i]);
  m.mean_support_slip = m.support_phases > 0 ? slip_sum_ / m.support_phases : 0.0;
  return m;
}

std::string report_json(const WalkMetrics& m, bool fell, bool halted, double halt_time,
                        const std::string& halt_reason, int halt_leg, const std::string& extra_json) {
  nlohmann::json j;
  j["distance_m"] = m.distance_m;
  j["net_displacement_m"] = m.net_displacement_m;
  j["rotation_rad"] = m.rotation_rad;
  j["cycles"] = m.cycles;
  j["duration_s"] = m.duration;
  j["min_stability_margin"] = m.min_stability_margin;
  j["mean_stability_margin"] = m.mean_stability_margin;
  j["min_ground_stability_margin"] = m.min_ground_margin;
  j["min_grounded_legs"] = m.min_grounded_legs;
  j["unsupported_time_s"] = m.unsupported_time;
  j["fell"] = fell;
  j["halted"] = halted;
  j["halt_time"] = halted ? nlohmann::json(halt_time) : nlohmann::json(nullptr);
  j["halt_reason"] = halted ? nlohmann::json(halt_reason) : nlohmann::json(nullptr);
  j["halt_leg"] = halted && halt_leg > 0 ? nlohmann::json(halt_leg) : nlohmann::json(nullptr);
  j["max_support_slip_m"] = m.max_support_slip;
  j["mean_support_slip_m"] = m.mean_support_slip;
  j["min_support_legs"] = m.min_support_legs;
  j["support_fraction"] = m.support_fraction;
  j["max_switch_foot_speed_mps"] = m.max_switch_foot_speed;
  if (!extra_json.empty()) {
    const nlohmann::json e = nlohmann::json::parse(extra_json, nullptr, false);
    if (e.is_object()) j.update(e);
  }
  return j.dump(2) + "\n";
}

bool write_report(const std::string& path, const WalkMetrics& m, bool fell, bool halted,
                  double halt_time, const std::string& halt_reason, int halt_leg,
                  const std::string& extra_json, std::string* why) {
  cli::OutputFile out;
  if (!out.open(path, "report", why)) return false;
  return out.write(report_json(m, fell, halted, halt_time, halt_reason, halt_leg, extra_json), why) && out.commit(why);
}

}  // namespace hexplorer::sim
