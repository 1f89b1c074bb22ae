#include "hexplorer/sim/telemetry.hpp"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace hexplorer::sim {

std::string telemetry_header(bool with_motors) {
  std::string h =
      "t,phi,beta,alpha,body_x,body_y,body_z,body_yaw,stability_margin,cmd_vx,cmd_vz,cmd_wy";
  for (int i = 1; i <= 6; ++i)
    h += fmt::format(",leg{0}_support,leg{0}_phase,foot{0}_x,foot{0}_y,foot{0}_z,foot{0}_contact,"
                     "leg{0}_L1,leg{0}_L2,leg{0}_theta3",
                     i);
  if (with_motors)
    for (int i = 1; i <= 6; ++i)
      h += fmt::format(",leg{0}_pwm1,leg{0}_pwm2,leg{0}_pwm3,leg{0}_brake,leg{0}_fault", i);
  return h;
}

std::string telemetry_csv_row(const TelemetryRow& r, bool with_motors) {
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
  return s;
}

TelemetryWriter::~TelemetryWriter() {
  if (file_) {  // never renamed: the partial file is removed, not left as if complete
    std::fclose(file_);
    std::remove(partial_.c_str());
  }
}

bool TelemetryWriter::open(const std::string& path, bool with_motors, std::string* why) {
  path_ = path;
  partial_ = path + ".partial";
  with_motors_ = with_motors;
  file_ = std::fopen(partial_.c_str(), "w");
  if (!file_) {
    if (why) *why = fmt::format("{}: cannot write: {}", path, std::strerror(errno));
    return false;
  }
  const std::string h = telemetry_header(with_motors) + "\n";
  failed_ = std::fputs(h.c_str(), file_) < 0;
  return true;
}

void TelemetryWriter::write(const TelemetryRow& row) {
  if (!file_) return;
  const std::string s = telemetry_csv_row(row, with_motors_) + "\n";
  if (std::fputs(s.c_str(), file_) < 0) failed_ = true;
}

bool TelemetryWriter::close(std::string* why) {
  if (!file_) return true;
  const bool flushed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !flushed) {
    std::remove(partial_.c_str());
    if (why) *why = fmt::format("{}: write failed", path_);
    return false;
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    if (why) *why = fmt::format("{}: cannot rename into place: {}", path_, std::strerror(errno));
    std::remove(partial_.c_str());
    return false;
  }
  return true;
}

}  // namespace hexplorer::sim
