// libFuzzer target: the calibration log readers (calib/logs.cpp): open-loop joint runs as CSV
// and as candump logs of JOINT_RUN frames, and geometry runs as CSV.
// Input: arbitrary text, read by all three.  Properties:
//  - no crash, no exception escapes, no undefined behaviour (errors are `file:line: reason`);
//  - what a reader accepts, the matching writer writes back to text the reader reads to the
//    same samples (CSV: exactly — shortest round-trip numbers; candump: the same legs,
//    joints and counts, times within 1 µs, duties within half a 5e-5 step);
//  - the joint-run readers given encoder step limits (the shipped drives') accept only what
//    they accept without, to the same samples.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "hexplorer/calib/logs.hpp"

namespace calib = hexplorer::calib;

namespace {

/// The shipped description's drives on every leg (models/hexplorer.urdf), without loading it.
calib::EncoderStepLimits shipped_limits() {
  calib::EncoderStepLimits l;
  l.enabled = true;
  for (std::size_t leg = 0; leg < 6; ++leg) {
    l.max_speed[leg] = {0.08, 0.08, 0.8};
    l.counts_per_unit[leg] = {1.0 / 1.1e-6, 1.0 / 1.1e-6, 1.0 / 0.0031};
    l.backlash[leg] = {0.0, 0.0, 0.01};
  }
  return l;
}

/// A limited read accepts a subset of the unlimited one's inputs, to the same samples.
void check_limited(const calib::JointRunResult& limited, const calib::JointRunResult& unlimited) {
  if (!limited.ok()) {
    if (limited.error.reason.empty()) std::abort();
    return;
  }
  if (!unlimited.ok() || unlimited.samples->size() != limited.samples->size()) std::abort();
  for (std::size_t i = 0; i < limited.samples->size(); ++i) {
    const auto& a = (*limited.samples)[i];
    const auto& b = (*unlimited.samples)[i];
    if (a.t != b.t || a.count != b.count || a.line != b.line) std::abort();
  }
}

void check_joint_csv(const std::string& text) {
  const calib::JointRunResult r = calib::parse_joint_run_csv(text, "fuzz.csv");
  check_limited(calib::parse_joint_run_csv(text, "fuzz.csv", shipped_limits()), r);
  if (!r.ok()) {
    if (r.error.reason.empty()) std::abort();
    return;
  }
  const calib::JointRunResult back = calib::parse_joint_run_csv(calib::format_joint_run_csv(*r.samples), "back.csv");
  if (!back.ok() || back.samples->size() != r.samples->size()) std::abort();
  for (std::size_t i = 0; i < r.samples->size(); ++i) {
    const auto& a = (*r.samples)[i];
    const auto& b = (*back.samples)[i];
    if (a.t != b.t || a.leg != b.leg || a.joint != b.joint || a.pwm != b.pwm || a.count != b.count) std::abort();
  }
}

void check_geometry_csv(const std::string& text) {
  const calib::GeometryLogResult r = calib::parse_geometry_csv(text, "fuzz.csv");
  if (!r.ok()) {
    if (r.error.reason.empty()) std::abort();
    return;
  }
  const calib::GeometryLogResult back = calib::parse_geometry_csv(calib::format_geometry_csv(*r.samples), "back.csv");
  if (!back.ok() || back.samples->size() != r.samples->size()) std::abort();
  for (std::size_t i = 0; i < r.samples->size(); ++i) {
    const auto& a = (*r.samples)[i];
    const auto& b = (*back.samples)[i];
    if (a.t != b.t || a.leg != b.leg || a.L1 != b.L1 || a.L2 != b.L2 || a.theta3 != b.theta3 ||
        a.p_LegFoot != b.p_LegFoot)
      std::abort();
  }
}

void check_candump(const std::string& text) {
  const calib::JointRunResult r = calib::parse_joint_run_candump(text, "fuzz.log");
  check_limited(calib::parse_joint_run_candump(text, "fuzz.log", shipped_limits()), r);
  if (!r.ok()) {
    if (r.error.reason.empty()) std::abort();
    return;
  }
  // Re-timestamping a log that spans more than ~30 years is not a round trip the writer owes.
  for (const auto& s : r.samples.value())
    if (!(s.t >= 0.0 && s.t < 1e9)) return;
  std::string out, why;
  if (!calib::format_joint_run_candump(*r.samples, out, &why)) std::abort();
  const calib::JointRunResult back = calib::parse_joint_run_candump(out, "back.log");
  if (!back.ok() || back.samples->size() != r.samples->size()) std::abort();
  for (std::size_t i = 0; i < r.samples->size(); ++i) {
    const auto& a = (*r.samples)[i];
    const auto& b = (*back.samples)[i];
    if (a.leg != b.leg || a.joint != b.joint || a.count != b.count || std::abs(a.t - b.t) > 1e-6 ||
        std::abs(a.pwm - b.pwm) > 2.5e-5 + 1e-12)
      std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_joint_csv(text);
  check_geometry_csv(text);
  check_candump(text);
  return 0;
}
