// CSV log readers and writers (include/hexplorer/calib/logs.hpp).
#include "hexplorer/calib/logs.hpp"

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/protocol.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <istream>
#include <map>
#include <sstream>
#include <system_error>

namespace hexplorer::calib {

std::string LogError::message() const {
  std::string m = file;
  if (line > 0) {
    m.push_back(':');
    m.append(std::to_string(line));
  }
  m.append(": ");
  m.append(reason);
  return m;
}

const char* joint_log_name(control::Joint j) noexcept {
  return control::kJointNames[static_cast<std::size_t>(j)];
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                          : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

bool parse_double(std::string_view s, double& v) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_int(std::string_view s, std::int64_t& v) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string shortest(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

/// The lines of a text or of a stream, one at a time: a file is read through a line buffer,
/// never held whole (a log of millions of rows costs its samples, not its text).
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  explicit Lines(std::istream& in) : in_(&in) {}

  /// The next line without its '\n' (valid until the next call); false at the end.
  bool next(std::string_view& line) {
    if (in_ != nullptr) {
      if (!std::getline(*in_, buffer_)) return false;
      line = buffer_;
      return true;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
    line = text_.substr(pos_, end - pos_);
    pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
    return true;
  }
  /// The stream failed other than by ending (a read error).
  bool bad() const { return in_ != nullptr && in_->bad(); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::istream* in_ = nullptr;
  std::string buffer_;
};

/// A CSV table being read: the column index of each required name, then rows.
class Reader {
 public:
  Reader(Lines& lines, const std::string& name) : lines_(lines), name_(name) {}

  /// Reads the header; false with `err` set.
  bool header(const std::vector<std::string>& required, LogError& err) {
    std::string_view line;
    while (lines_.next(line)) {
      ++line_no_;
      const std::string_view t = trim(line);
      if (t.empty() || t.front() == '#') continue;
      split(t, cols_);
      std::map<std::string, int, std::less<>> seen;
      for (std::size_t i = 0; i < cols_.size(); ++i) {
        if (cols_[i].empty()) return fail(err, "header: column " + std::to_string(i + 1) + " has no name");
        if (!seen.emplace(std::string(cols_[i]), static_cast<int>(i)).second)
          return fail(err, "header: column '" + std::string(cols_[i]) + "' appears twice");
      }
      n_cols_ = cols_.size();
      std::string missing;
      for (const auto& r : required) {
        const auto it = seen.find(r);
        if (it == seen.end()) {
          missing += (missing.empty() ? "" : ", ") + r;
          index_.push_back(-1);
        } else {
          index_.push_back(it->second);
        }
      }
      if (!missing.empty()) {
        std::string all;
        for (const auto& r : required) all += (all.empty() ? "" : ",") + r;
        return fail(err, "header: missing column" + std::string(missing.find(',') != std::string::npos ? "s " : " ") +
                             missing + " (required: " + all + ")");
      }
      return true;
    }
    if (lines_.bad()) return fail(err, "read error");
    err = LogError{name_, 0, "empty log: no header line"};
    return false;
  }

  /// Next data row's required fields (views into the current line); false at the end
  /// (err.reason empty) or on error.
  bool row(std::vector<std::string_view>& fields, LogError& err) {
    std::string_view line;
    while (lines_.next(line)) {
      ++line_no_;
      const std::string_view t = trim(line);
      if (t.empty() || t.front() == '#') continue;
      split(t, cols_);
      if (cols_.size() != n_cols_)
        return fail(err, "expected " + std::to_string(n_cols_) + " fields as in the header, got " +
                             std::to_string(cols_.size()));
      if (++rows_ > kMaxLogRows)
        return fail(err, "more than " + std::to_string(kMaxLogRows) +
                             " data rows (the readers' ceiling, docs/calibration.md): split or decimate the log");
      fields.clear();
      for (int i : index_) fields.push_back(cols_[static_cast<std::size_t>(i)]);
      return true;
    }
    if (lines_.bad()) return fail(err, "read error");
    err = LogError{};
    return false;
  }

  bool fail(LogError& err, std::string reason) const {
    err = LogError{name_, line_no_, std::move(reason)};
    return false;
  }
  int line() const { return line_no_; }

 private:
  Lines& lines_;
  std::string name_;
  std::vector<std::string_view> cols_;
  int line_no_ = 0;
  std::size_t rows_ = 0;
  std::size_t n_cols_ = 0;
  std::vector<int> index_;
};

bool field_double(Reader& r, std::string_view s, const char* col, double& v, LogError& err) {
  if (!parse_double(s, v))
    return r.fail(err, std::string("field '") + col + "': not a number: '" + std::string(s) + "'");
  if (!std::isfinite(v))
    return r.fail(err, std::string("field '") + col + "': not finite: '" + std::string(s) + "'");
  return true;
}

bool field_leg(Reader& r, std::string_view s, int& leg, LogError& err) {
  std::int64_t v = 0;
  if (!parse_int(s, v) || v < 1 || v > 6)
    return r.fail(err, "field 'leg': unknown leg '" + std::string(s) + "' (legs are 1..6)");
  leg = static_cast<int>(v);
  return true;
}

bool open(const std::string& path, std::ifstream& f, LogError& err) {
  f.open(path, std::ios::binary);
  if (!f) {
    err = LogError{path, 0, "cannot open the file"};
    return false;
  }
  return true;
}

/// The last row of each (leg, joint) series: time, count and line.
struct SeriesEnd {
  bool seen = false;
  int tick = 0;
  double t = 0.0;
  std::int64_t count = 0;
  int line = 0;
};
using SeriesEnds = std::array<std::array<SeriesEnd, 3>, 6>;

std::string unit_of(control::Joint j) { return j == control::Joint::kTheta3 ? "rad" : "m"; }

/// Empty if the step from `prev` to `count` over `dt` is one the drive can make; otherwise
/// why not (the step, the interval and the limit).
std::string step_error(const EncoderStepLimits& limits, int leg_value, control::Joint joint, const SeriesEnd& prev,
                       std::int64_t count, double dt) {
  // The readers have checked the leg column is 1..6 before this is asked.
  const auto number = leg_number(leg_value);
  if (!number || !limits.checks(*number, joint)) return {};
  const LegNumber leg = *number;
  // In double: two arbitrary 64-bit counts may differ by more than an int64 holds.
  const double step = std::abs(static_cast<double>(count) - static_cast<double>(prev.count));
  const double limit = limits.max_step(leg, joint, dt);
  if (step <= limit) return {};
  const auto l = leg.slot().index();
  const auto j = static_cast<std::size_t>(joint);
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "encoder step of %.0f counts in %.4g s since line %d (leg %d %s): more than the drive can move, at most "
                "%.0f counts (%s x its no-load speed %s %s/s x %.0f counts/%s x the interval, + %.1f counts of "
                "backlash and quantization)",
                step, dt, prev.line, leg.value(), joint_log_name(joint), std::floor(limit),
                shortest(limits.speed_margin).c_str(), shortest(limits.max_speed[l][j]).c_str(),
                unit_of(joint).c_str(), limits.counts_per_unit[l][j], unit_of(joint).c_str(),
                limits.slack_counts(leg, joint));
  return buf;
}

JointRunResult parse_joint_run_csv_lines(Lines& lines, const std::string& name, const EncoderStepLimits& limits) {
  JointRunResult res;
  Reader r(lines, name);
  if (!r.header({"t", "leg", "pwm", "count", "joint"}, res.error)) return res;
  std::vector<JointRunSample> out;
  SeriesEnds last{};
  std::vector<std::string_view> f;
  while (r.row(f, res.error)) {
    JointRunSample s;
    s.line = r.line();
    if (!field_double(r, f[0], "t", s.t, res.error) || !field_leg(r, f[1], s.leg, res.error) ||
        !field_double(r, f[2], "pwm", s.pwm, res.error))
      return res;
    if (s.pwm < -1.0 || s.pwm > 1.0) {
      r.fail(res.error, "field 'pwm': duty " + std::string(f[2]) + " outside [-1, 1]");
      return res;
    }
    if (!parse_int(f[3], s.count)) {
      r.fail(res.error, "field 'count': not an integer encoder count: '" + std::string(f[3]) + "'");
      return res;
    }
    bool known = false;
    for (std::size_t j = 0; j < 3; ++j)
      if (f[4] == control::kJointNames[j]) {
        s.joint = static_cast<control::Joint>(j);
        known = true;
      }
    if (!known) {
      r.fail(res.error, "field 'joint': unknown joint '" + std::string(f[4]) + "' (expected L1, L2 or theta3)");
      return res;
    }
    SeriesEnd& prev = last[static_cast<std::size_t>(s.leg - 1)][static_cast<std::size_t>(s.joint)];
    if (prev.seen && s.t < prev.t) {
      r.fail(res.error, "field 't': time goes backwards for leg " + std::to_string(s.leg) + " " +
                            joint_log_name(s.joint) + " (" + shortest(s.t) + " after " + shortest(prev.t) + ")");
      return res;
    }
    if (prev.seen) {
      const std::string why = step_error(limits, s.leg, s.joint, prev, s.count, s.t - prev.t);
      if (!why.empty()) {
        r.fail(res.error, "field 'count': " + why);
        return res;
      }
    }
    prev = SeriesEnd{true, 0, s.t, s.count, s.line};
    out.push_back(s);
  }
  if (!res.error.reason.empty()) return res;
  if (out.empty()) {
    res.error = LogError{name, 0, "no data rows after the header"};
    return res;
  }
  res.samples = std::move(out);
  return res;
}

GeometryLogResult parse_geometry_csv_lines(Lines& lines, const std::string& name) {
  GeometryLogResult res;
  Reader r(lines, name);
  static const std::vector<std::string> kCols{"t", "leg", "L1", "L2", "theta3", "foot_x", "foot_y", "foot_z"};
  if (!r.header(kCols, res.error)) return res;
  std::vector<GeometrySample> out;
  std::vector<std::string_view> f;
  while (r.row(f, res.error)) {
    GeometrySample s;
    s.line = r.line();
    double v[8] = {};
    for (std::size_t i = 0; i < kCols.size(); ++i) {
      if (i == 1) {
        if (!field_leg(r, f[1], s.leg, res.error)) return res;
        continue;
      }
      if (!field_double(r, f[i], kCols[i].c_str(), v[i], res.error)) return res;
    }
    s.t = v[0];
    s.L1 = v[2];
    s.L2 = v[3];
    s.theta3 = v[4];
    s.p_LegFoot = Eigen::Vector3d(v[5], v[6], v[7]);
    if (!(s.L1 > 0.0) || !(s.L2 > 0.0)) {
      r.fail(res.error, "fields 'L1', 'L2': screw lengths must be positive (got " + shortest(s.L1) + ", " +
                            shortest(s.L2) + "; they are in metres)");
      return res;
    }
    out.push_back(s);
  }
  if (!res.error.reason.empty()) return res;
  if (out.empty()) {
    res.error = LogError{name, 0, "no data rows after the header"};
    return res;
  }
  res.samples = std::move(out);
  return res;
}

JointRunResult parse_joint_run_candump_lines(Lines& lines, const std::string& name, const EncoderStepLimits& limits) {
  JointRunResult res;
  std::string_view line;
  int line_no = 0;
  std::size_t frames = 0;
  bool have_t0 = false;
  std::int64_t sec0 = 0;
  std::uint32_t usec0 = 0;
  // Per (leg, joint): the last tick, time and count, to tell lost frames, time going
  // backwards and impossible encoder steps.
  SeriesEnds last{};
  std::vector<JointRunSample> out;
  auto fail = [&](const std::string& why) {
    res.error = LogError{name, line_no, why};
    return res;
  };
  while (lines.next(line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    can::LogRecord rec;
    std::string why;
    if (!can::parse_candump_line(trim(line), rec, &why)) return fail(why);
    std::uint8_t node = 0;
    const can::MessageSpec* m = can::find_message(rec.frame.id, node);
    if (m == nullptr || m->message != can::MessageId::kJointRun) continue;  // other traffic
    can::JointRun jr;
    const can::Status st = can::decode(rec.frame, jr);
    const std::string frame = std::string("JOINT_RUN_LEG") + std::to_string(node);
    if (st == can::Status::kBadLength)
      return fail(frame + ": " + std::to_string(rec.frame.dlc) + " data bytes, the DBC says " +
                  std::to_string(m->dlc));
    if (!can::ok(st)) return fail(frame + ": joint " + "outside 0..2 (L1, L2, hip)");
    if (std::abs(jr.pwm) > 1.0) return fail(frame + ": duty " + shortest(jr.pwm) + " outside [-1, 1]");
    if (++frames > kMaxLogRows)
      return fail("more than " + std::to_string(kMaxLogRows) +
                  " JOINT_RUN frames (the readers' ceiling, docs/calibration.md): split the log");
    if (!have_t0) {
      sec0 = rec.seconds;
      usec0 = rec.microseconds;
      have_t0 = true;
    }
    JointRunSample s;
    // From the integer parts: a UNIX-time double has only 0.24 µs resolution.
    s.t = static_cast<double>(rec.seconds - sec0) +
          (static_cast<double>(rec.microseconds) - static_cast<double>(usec0)) * 1e-6;
    s.leg = node;
    s.joint = static_cast<control::Joint>(jr.joint);
    s.pwm = jr.pwm;
    s.count = jr.count;
    s.line = line_no;
    SeriesEnd& prev = last[static_cast<std::size_t>(s.leg - 1)][static_cast<std::size_t>(s.joint)];
    if (prev.seen) {
      if (s.t < prev.t)
        return fail(frame + ": time goes backwards (" + shortest(s.t) + " s after " + shortest(prev.t) +
                    " s of the same joint)");
      const int expect = (prev.tick + 1) & 0xFF;
      if (jr.tick != expect)
        return fail(frame + ": tick " + std::to_string(jr.tick) + " after " + std::to_string(prev.tick) + ": " +
                    std::to_string((jr.tick - expect + 256) % 256) +
                    " frame(s) lost (the PWM between them is unknown; record again)");
      // Consecutive ticks of the leg are a frame period apart whatever the capture stamped.
      const std::string step = step_error(limits, s.leg, s.joint, prev, s.count,
                                          std::max(s.t - prev.t, limits.frame_period));
      if (!step.empty()) return fail(frame + ": " + step);
    }
    prev = SeriesEnd{true, jr.tick, s.t, s.count, s.line};
    out.push_back(s);
  }
  if (lines.bad()) return fail("read error");
  if (out.empty()) {
    res.error = LogError{name, 0, "no JOINT_RUN frames (identifiers 0x341..0x346) in the candump log"};
    return res;
  }
  res.samples = std::move(out);
  return res;
}

}  // namespace

bool EncoderStepLimits::checks(LegNumber leg, control::Joint joint) const noexcept {
  if (!enabled) return false;
  const auto l = leg.slot().index();
  const auto j = static_cast<std::size_t>(joint);
  return j < 3 && max_speed[l][j] > 0.0 && counts_per_unit[l][j] > 0.0;
}

double EncoderStepLimits::slack_counts(LegNumber leg, control::Joint joint) const noexcept {
  const auto l = leg.slot().index();
  const auto j = static_cast<std::size_t>(joint);
  return backlash[l][j] * counts_per_unit[l][j] + 1.0;
}

double EncoderStepLimits::max_step(LegNumber leg, control::Joint joint, double dt) const noexcept {
  const auto l = leg.slot().index();
  const auto j = static_cast<std::size_t>(joint);
  return speed_margin * max_speed[l][j] * counts_per_unit[l][j] * dt + slack_counts(leg, joint);
}

EncoderStepLimits encoder_step_limits(const RobotModel& model, double speed_margin) {
  EncoderStepLimits e;
  e.enabled = true;
  e.speed_margin = speed_margin;
  for (std::size_t l = 0; l < 6; ++l) {
    const LegModel& leg = model.legs[l];
    const ActuatorModel* d[3] = {&leg.screw1, &leg.screw2, &leg.hip};
    for (std::size_t j = 0; j < 3; ++j) {
      e.max_speed[l][j] = d[j]->max_speed;
      e.counts_per_unit[l][j] = d[j]->counts_per_unit;
      e.backlash[l][j] = d[j]->backlash;
    }
  }
  return e;
}

JointRunResult parse_joint_run_csv(const std::string& text, const std::string& name,
                                   const EncoderStepLimits& limits) {
  Lines lines{std::string_view(text)};
  return parse_joint_run_csv_lines(lines, name, limits);
}

GeometryLogResult parse_geometry_csv(const std::string& text, const std::string& name) {
  Lines lines{std::string_view(text)};
  return parse_geometry_csv_lines(lines, name);
}

JointRunResult read_joint_run_csv(const std::string& path, const EncoderStepLimits& limits) {
  JointRunResult res;
  std::ifstream f;
  if (!open(path, f, res.error)) return res;
  Lines lines(f);
  return parse_joint_run_csv_lines(lines, path, limits);
}

JointRunResult parse_joint_run_candump(const std::string& text, const std::string& name,
                                       const EncoderStepLimits& limits) {
  Lines lines{std::string_view(text)};
  return parse_joint_run_candump_lines(lines, name, limits);
}

JointRunResult read_joint_run_log(const std::string& path, const EncoderStepLimits& limits) {
  JointRunResult res;
  std::ifstream f;
  if (!open(path, f, res.error)) return res;
  // The first character that is not white space tells the form; then read from the start.
  char c = 0;
  bool candump = false;
  while (f.get(c))
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
      candump = c == '(';
      break;
    }
  f.clear();
  f.seekg(0);
  Lines lines(f);
  return candump ? parse_joint_run_candump_lines(lines, path, limits) : parse_joint_run_csv_lines(lines, path, limits);
}

bool format_joint_run_candump(const std::vector<JointRunSample>& samples, std::string& out, std::string* error,
                              double epoch_s, const std::string& interface) {
  std::ostringstream os;
  can::CandumpWriter w(os);
  std::map<std::pair<int, int>, int> tick;
  for (const auto& x : samples) {
    can::JointRun jr;
    jr.leg = static_cast<std::uint8_t>(x.leg);
    jr.joint = static_cast<std::uint8_t>(x.joint);
    jr.pwm = x.pwm;
    if (x.count < INT32_MIN || x.count > INT32_MAX || !(std::abs(x.pwm) <= 1.0) || x.leg < 1 || x.leg > 6) {
      if (error) *error = "sample of line " + std::to_string(x.line) + " cannot be carried by JOINT_RUN";
      return false;
    }
    jr.count = static_cast<std::int32_t>(x.count);
    int& k = tick[{x.leg, static_cast<int>(x.joint)}];
    jr.tick = static_cast<std::uint8_t>(k & 0xFF);
    ++k;
    can::LogRecord rec;
    rec.interface = interface;
    const double ts = epoch_s + x.t;
    rec.seconds = static_cast<std::int64_t>(std::floor(ts));
    auto us = static_cast<std::int64_t>(std::llround((ts - static_cast<double>(rec.seconds)) * 1e6));
    if (us >= 1000000) {
      ++rec.seconds;
      us -= 1000000;
    }
    rec.microseconds = static_cast<std::uint32_t>(us);
    if (can::encode(jr, rec.frame) != can::Status::kOk || !w.write(rec)) {
      if (error) *error = w.error().empty() ? "JOINT_RUN encoding failed" : w.error();
      return false;
    }
  }
  out = os.str();
  return true;
}

GeometryLogResult read_geometry_csv(const std::string& path) {
  GeometryLogResult res;
  std::ifstream f;
  if (!open(path, f, res.error)) return res;
  Lines lines(f);
  return parse_geometry_csv_lines(lines, path);
}

std::string format_joint_run_csv(const std::vector<JointRunSample>& samples) {
  std::string s = "t,leg,joint,pwm,count\n";
  for (const auto& x : samples)
    s += shortest(x.t) + "," + std::to_string(x.leg) + "," + joint_log_name(x.joint) + "," + shortest(x.pwm) +
         "," + std::to_string(x.count) + "\n";
  return s;
}

std::string format_geometry_csv(const std::vector<GeometrySample>& samples) {
  std::string s = "t,leg,L1,L2,theta3,foot_x,foot_y,foot_z\n";
  for (const auto& x : samples)
    s += shortest(x.t) + "," + std::to_string(x.leg) + "," + shortest(x.L1) + "," + shortest(x.L2) + "," +
         shortest(x.theta3) + "," + shortest(x.p_LegFoot.x()) + "," + shortest(x.p_LegFoot.y()) + "," +
         shortest(x.p_LegFoot.z()) + "\n";
  return s;
}

}  // namespace hexplorer::calib
