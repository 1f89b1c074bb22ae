// Feed-forward map file (include/hexplorer/calib/feedforward_file.hpp): YAML via yaml-cpp.
#include "hexplorer/calib/feedforward_file.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "hexplorer/kinematics/leg_id.hpp"

namespace hexplorer::calib {
namespace {

constexpr const char* kFormat = "hexplorer-feedforward";
constexpr int kVersion = 1;

/// The loader's error: "source:line:col: field: reason" (line/col 1-based).
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  bool fail(const YAML::Node& at, const std::string& field, const std::string& reason) {
    std::ostringstream s;
    s << source_;
    const YAML::Mark m = at.IsDefined() ? at.Mark() : last_mark_;
    if (m.line >= 0) s << ':' << m.line + 1 << ':' << m.column + 1;
    s << ": ";
    if (!field.empty()) s << field << ": ";
    s << reason;
    error_ = s.str();
    return false;
  }
  bool fail_mark(const YAML::Mark& m, const std::string& field, const std::string& reason) {
    last_mark_ = m;
    return fail(YAML::Node(), field, reason);
  }
  void near(const YAML::Node& n) {
    if (n.IsDefined() && n.Mark().line >= 0) last_mark_ = n.Mark();
  }
  const std::string& error() const { return error_; }

  /// A number: the scalar's full text must be a finite decimal.
  bool number(const YAML::Node& n, const std::string& field, double& out) {
    near(n);
    if (!n.IsScalar()) return fail(n, field, "expected a number");
    const std::string& t = n.Scalar();
    const char* first = t.data();
    const char* last = t.data() + t.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, out);
    if (ec != std::errc() || ptr != last || first == last)
      return fail(n, field, "expected a number, got '" + t + "'");
    if (!std::isfinite(out)) return fail(n, field, "expected a finite number, got '" + t + "'");
    return true;
  }

  /// Checks that map `n` has only the keys in `allowed`, each once.
  bool keys(const YAML::Node& n, const std::string& field, std::initializer_list<const char*> allowed) {
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string("<non-scalar>");
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      if (!ok) return fail(it->first, field, "unknown key '" + k + "' (expected " + list + ")");
      if (!seen.insert(k).second) return fail(it->first, field, "duplicate key '" + k + "'");
    }
    return true;
  }

 private:
  std::string source_;
  std::string error_;
  YAML::Mark last_mark_ = YAML::Mark::null_mark();
};

bool read_branch(Reader& rd, const YAML::Node& n, const std::string& field, control::FeedforwardBranch& b) {
  rd.near(n);
  if (!n.IsDefined() || n.IsNull()) return rd.fail(n, field, "missing (a list of [duty, velocity] knots)");
  if (!n.IsSequence()) return rd.fail(n, field, "expected a list of [duty, velocity] knots");
  if (n.size() < 2) return rd.fail(n, field, "a branch needs at least 2 knots (the dead-zone edge and one more)");
  if (n.size() > control::kMaxFeedforwardKnots)
    return rd.fail(n, field, "more than " + std::to_string(control::kMaxFeedforwardKnots) + " knots");
  control::FeedforwardBranch out;
  out.n = n.size();
  for (std::size_t k = 0; k < n.size(); ++k) {
    const YAML::Node knot = n[k];
    const std::string f = field + "[" + std::to_string(k) + "]";
    if (!knot.IsSequence() || knot.size() != 2) return rd.fail(knot, f, "expected a knot [duty, velocity]");
    if (!rd.number(knot[0], f + ".duty", out.duty[k])) return false;
    if (!rd.number(knot[1], f + ".velocity", out.speed[k])) return false;
  }
  std::size_t bad = 0;
  if (const char* e = control::feedforward_branch_error(out, &bad)) {
    const YAML::Node at = n[bad < n.size() ? bad : 0];
    return rd.fail(at, field + "[" + std::to_string(bad) + "]", e);
  }
  b = out;
  return true;
}

bool read_joint(Reader& rd, const YAML::Node& n, const std::string& field, control::FeedforwardMap& m) {
  rd.near(n);
  if (!n.IsDefined() || n.IsNull()) return rd.fail(n, field, "missing (forward and reverse branches)");
  if (!n.IsMap()) return rd.fail(n, field, "expected a map with 'forward' and 'reverse'");
  if (!rd.keys(n, field, {"forward", "reverse"})) return false;
  control::FeedforwardMap out;
  if (!read_branch(rd, n["forward"], field + ".forward", out.forward)) return false;
  if (!read_branch(rd, n["reverse"], field + ".reverse", out.reverse)) return false;
  m = out;
  return true;
}

bool read_root(Reader& rd, const YAML::Node& root, control::RobotFeedforward& out) {
  if (!root.IsMap()) return rd.fail(root, "", "expected a map with format, version and legs");
  if (!rd.keys(root, "", {"format", "version", "legs"})) return false;
  const YAML::Node format = root["format"];
  if (!format.IsDefined()) return rd.fail(root, "format", std::string("missing (must be '") + kFormat + "')");
  if (!format.IsScalar() || format.Scalar() != kFormat)
    return rd.fail(format, "format", std::string("must be '") + kFormat + "'");
  const YAML::Node version = root["version"];
  if (!version.IsDefined()) return rd.fail(root, "version", "missing (must be 1)");
  double v = 0.0;
  if (!rd.number(version, "version", v)) return false;
  if (v != kVersion) return rd.fail(version, "version", "unsupported version (this reader knows 1)");
  const YAML::Node legs = root["legs"];
  if (!legs.IsDefined()) return rd.fail(root, "legs", "missing (six leg entries)");
  if (!legs.IsSequence()) return rd.fail(legs, "legs", "expected a list of six leg entries");
  if (legs.size() != 6) return rd.fail(legs, "legs", "expected 6 legs, got " + std::to_string(legs.size()));
  control::RobotFeedforward maps{};
  std::array<bool, 6> seen{};
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const YAML::Node leg = legs[i];
    const std::string f = "legs[" + std::to_string(i) + "]";
    rd.near(leg);
    if (!leg.IsMap()) return rd.fail(leg, f, "expected a map with leg, L1, L2, theta3");
    if (!rd.keys(leg, f, {"leg", "L1", "L2", "theta3"})) return false;
    const YAML::Node id = leg["leg"];
    if (!id.IsDefined()) return rd.fail(leg, f + ".leg", "missing (the leg number 1..6)");
    double number = 0.0;
    if (!rd.number(id, f + ".leg", number)) return false;
    if (number != std::floor(number) || number < 1.0 || number > 6.0)
      return rd.fail(id, f + ".leg", "the leg number must be an integer 1..6");
    const auto index = LegNumber(static_cast<int>(number)).slot().index();
    if (seen[index]) return rd.fail(id, f + ".leg", "leg " + id.Scalar() + " appears twice");
    seen[index] = true;
    for (std::size_t j = 0; j < 3; ++j)
      if (!read_joint(rd, leg[control::kJointNames[j]], f + "." + control::kJointNames[j], maps[index].joint[j])) return false;
  }
  out = maps;
  return true;
}

std::string shortest(double x) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
  if (ec != std::errc()) return "nan";
  std::string s(buf, ptr);
  // Keep it a YAML float in every reader's eyes (0 → 0.0, 1e-05 stays as is).
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

bool parse_feedforward_yaml(const std::string& text, const std::string& source_name, control::RobotFeedforward& out,
                            std::string* why) {
  Reader rd(source_name);
  bool ok = false;
  try {
    const YAML::Node root = YAML::Load(text);
    ok = read_root(rd, root, out);
  } catch (const YAML::Exception& e) {
    ok = rd.fail_mark(e.mark, "", e.msg);
  }
  if (!ok && why != nullptr) *why = rd.error();
  return ok;
}

bool load_feedforward_file(const std::string& path, control::RobotFeedforward& out, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (why != nullptr) *why = path + ": cannot open the file";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_feedforward_yaml(text.str(), path, out, why);
}

std::string format_feedforward_yaml(const control::RobotFeedforward& maps) {
  static constexpr std::array<const char*, 3> kUnits{"m/s", "m/s", "rad/s"};
  std::ostringstream s;
  s << "# Hexplorer joint feed-forward maps (thesis 5.2.1): knots [|duty|, |velocity|] per branch;\n"
       "# knot 0 is the dead-zone edge (velocity 0); reverse branches are magnitudes.\n"
    << "format: " << kFormat << "\nversion: " << kVersion << "\nlegs:\n";
  for (LegSlot slot : kLegSlots) {
    s << "  - leg: " << slot.number().value() << "\n";
    for (std::size_t j = 0; j < 3; ++j) {
      s << "    " << control::kJointNames[j] << ":  # " << kUnits[j] << "\n";
      const control::FeedforwardMap& m = maps[slot.index()].joint[j];
      for (int dir = 0; dir < 2; ++dir) {
        const control::FeedforwardBranch& b = dir == 0 ? m.forward : m.reverse;
        s << "      " << (dir == 0 ? "forward" : "reverse") << ":\n";
        for (std::size_t k = 0; k < b.n && k < control::kMaxFeedforwardKnots; ++k)
          s << "        - [" << shortest(b.duty[k]) << ", " << shortest(b.speed[k]) << "]\n";
      }
    }
  }
  return s.str();
}

bool write_feedforward_file(const std::string& path, const control::RobotFeedforward& maps, std::string* why) {
  for (LegSlot slot : kLegSlots)
    for (std::size_t j = 0; j < 3; ++j) {
      std::string e;
      if (!is_valid_feedforward_map(maps[slot.index()].joint[j], &e)) {
        if (why != nullptr) *why = path + ": leg " + std::to_string(slot.number().value()) + " " + control::kJointNames[j] + ": " + e;
        return false;
      }
    }
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  if (!o) {
    if (why != nullptr) *why = path + ": cannot open the file for writing";
    return false;
  }
  o << format_feedforward_yaml(maps);
  o.close();
  if (!o) {
    if (why != nullptr) *why = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace hexplorer::calib
