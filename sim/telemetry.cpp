#include "hexplorer/sim/telemetry.hpp"

#include <fmt/format.h>

namespace hexplorer::sim {

std::string telemetry_header(bool with_motors, bool with_legs_active) {
  std::string h =
      "t,phi,beta,alpha,body_x,body_y,body_z,body_yaw,stability_margin,cmd_vx,cmd_vz,cmd_wy";
  for (int i = 1; i <= 6; ++i)
    h += fmt::format(",leg{0}_support,leg{0}_phase,foot{0}_x,foot{0}_y,foot{0}_z,foot{0}_contact,"
                     "leg{0}_L1,leg{0}_L2,leg{0}_theta3",
                     i);
  if (with_motors)
    for (int i = 1; i <= 6; ++i)
      h += fmt::format(",leg{0}_pwm1,leg{0}_pwm2,leg{0}_pwm3,leg{0}_brake,leg{0}_fault", i);
  if (with_legs_active) h += ",legs_active,parked_leg";
  return h;
}

std::string telemetry_csv_row(const TelemetryRow& r, bool with_motors, bool with_legs_active) {
  std::string s = fmt::format("{:.4f},{:.6f},{:.6f},{:.6f},{:.7f},{:.7f},{:.7f},{:.7f},{:.5f},{:.6f},{:.6f},{:.6f}",
                              r.t, r.phi, r.beta, r.alpha, r.body_x, r.body_y, r.body_z,
                              r.body_yaw, r.stability_margin, r.cmd_vx, r.cmd_vz, r.cmd_wy);
  for (const LegTelemetry& l : r.legs)
    s += fmt::format(",{},{:.6f},{:.7f},{:.7f},{:.7f},{},{:.8f},{:.8f},{:.7f}", l.support ? 1 : 0,
                     l.phase, l.foot_W.x(), l.foot_W.y(), l.foot_W.z(), l.contact ? 1 : 0, l.L1,
                     l.L2, l.theta3);
  if (with_motors)
    for (const LegTelemetry& l : r.legs)
      s += fmt::format(",{:.4f},{:.4f},{:.4f},{},{}", l.pwm[0], l.pwm[1], l.pwm[2],
                       l.brake ? 1 : 0, l.fault);
  if (with_legs_active) s += fmt::format(",{},{}", r.legs_active, r.parked_leg);
  return s;
}

bool TelemetryWriter::open(const std::string& path, bool with_motors, bool with_legs_active, std::string* why) {
  with_motors_ = with_motors;
  with_legs_active_ = with_legs_active;
  failed_ = false;
  error_.clear();
  if (!out_.open(path, "telemetry", why)) return false;
  line_ = telemetry_header(with_motors, with_legs_active) + "\n";
  failed_ = !out_.write(line_, &error_);
  return true;
}

void TelemetryWriter::write(const TelemetryRow& row) {
  if (!out_.is_open() || failed_) return;
  line_ = telemetry_csv_row(row, with_motors_, with_legs_active_);
  line_ += '\n';
  failed_ = !out_.write(line_, &error_);
}

bool TelemetryWriter::close(std::string* why) {
  if (!out_.is_open()) return true;
  if (failed_) {
    out_.abandon();
    if (why) *why = error_;
    return false;
  }
  return out_.commit(why);
}

}  // namespace hexplorer::sim
