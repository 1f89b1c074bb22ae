// The <hexplorer:mechanism> extension element, read with tinyxml2 (docs/robot-description.md,
// description_internal.hpp `MechanismReader`): <body>, <gait>, and per leg R1..R7, the screws,
// the hip drive, the encoders and the foot spring, each leg's own elements over
// <leg_defaults>.
#include <algorithm>
#include <charconv>
#include <map>
#include <utility>
#include <vector>

#include "description_internal.hpp"

namespace hexplorer::description::detail {
namespace {

// The physical ranges of the extension's numbers (docs/robot-description.md, "Number ranges").
constexpr NumberRange kBodySize{0.0, 1.0, true, "m", "the robot is under 1 m across"};
constexpr NumberRange kUmax{0.0, 0.5, true, "m/s", "a walking foot; the thesis uses 0.05 (§3.1.3)"};
constexpr NumberRange kRLength{0.0, 1.0, true, "m", "a link of a leg under 1 m long"};
constexpr NumberRange kRCoord{-1.0, 1.0, false, "m", "a pivot within 1 m of the hip axis"};
constexpr NumberRange kScrewLength{0.0, 1.0, true, "m", "a lead screw under 1 m long"};
constexpr NumberRange kMmPerCount{1e-4, 100.0, false, "mm/count",
                                  "1e-7 to 1e-1 m/count: finer than any encoder, coarser is no encoder"};
constexpr NumberRange kScrewSpeed{0.0, 0.5, true, "m/s", "a lead screw's no-load speed"};
constexpr NumberRange kScrewForce{0.0, 1e4, true, "N", "a lead screw's stall force"};
constexpr NumberRange kScrewBacklash{0.0, 0.01, false, "m", "a worn lead screw's dead band"};
constexpr NumberRange kRadPerCount{1e-7, 0.1, false, "rad/count",
                                   "finer than any encoder, coarser is no encoder"};
constexpr NumberRange kHipBacklash{0.0, 0.2, false, "rad", "a worn gearbox's dead band"};
constexpr NumberRange kCountsPerRev{1.0, 1e6, false, "counts", "a quadrature encoder"};
constexpr NumberRange kStiffness{10.0, 1e6, false, "N/m",
                                 "a foot spring between a slack rubber band and a rigid foot"};
constexpr NumberRange kPreload{0.0, 500.0, false, "N", "below five times the robot's weight"};

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

const std::vector<std::string>& allowed_for(const std::string& kind) {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"rpr", {"R1", "R2", "R3", "R4", "R5", "R6", "R7"}},
      {"screw",
       {"name", "min", "max", "mm_per_count", "max_speed", "max_force", "backlash",
        "back_drivable"}},
      {"hip", {"rad_per_count", "backlash", "back_drivable"}},
      {"encoder", {"counts_per_rev"}},
      {"foot", {"stiffness", "preload"}},
  };
  return table.at(kind);
}

/// The attributes one leg uses for one child kind (<rpr>, <screw name="L1">, …): those of
/// <leg_defaults>, overridden by the leg's own element.  Remembers where each came from.
class Group {
 public:
  struct Value {
    std::string text;
    const XMLElement* where = nullptr;
    bool from_defaults = false;
  };

  Group(const Reporter& report, std::string tag, int leg, const XMLElement* leg_element)
      : report_(report), tag_(std::move(tag)), leg_(leg), leg_element_(leg_element) {}

  void add(const XMLElement* e, bool from_defaults) {
    if (!e) return;
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (std::string(a->Name()) == "name") continue;
      values_[a->Name()] = Value{a->Value(), e, from_defaults};
    }
  }

  std::string desc(bool from_defaults) const {
    return from_defaults ? tag_ + " of <leg_defaults> (used by leg " + std::to_string(leg_) + ")"
                         : tag_ + " of leg " + std::to_string(leg_);
  }

  [[noreturn]] void fail_at(const std::string& name, const std::string& reason) const {
    const Value& v = get(name);
    report_.fail(v.where, desc(v.from_defaults), reason);
  }
  /// For an error of the whole group: the leg's own element if it overrides anything,
  /// else <leg_defaults>'s.
  Blame blame() const {
    std::pair<const XMLElement*, bool> b{leg_element_, false};
    for (const auto& [n, v] : values_) {
      if (!v.from_defaults) return Blame{v.where, desc(false)};
      b = {v.where, true};
    }
    return Blame{b.first, desc(b.second)};
  }
  /// Blames the leg's own element if any of `names` came from it, else <leg_defaults>.
  [[noreturn]] void fail_pair(const std::string& a, const std::string& b,
                              const std::string& reason) const {
    const Value& va = get(a);
    const Value& vb = get(b);
    const Value& blame = !vb.from_defaults ? vb : va;
    report_.fail(blame.where, desc(blame.from_defaults), reason);
  }

  const Value& get(const std::string& name) const {
    const auto it = values_.find(name);
    if (it == values_.end())
      report_.fail(leg_element_, tag_ + " of leg " + std::to_string(leg_),
                   "missing attribute " + name + " (set neither on the leg nor in <leg_defaults>)");
    return it->second;
  }
  double num(const std::string& name) const {
    const Value& v = get(name);
    const auto d = parse_double(v.text);
    if (!d) fail_at(name, name + " is not a number (got \"" + v.text + "\")");
    return *d;
  }
  double positive(const std::string& name) const {
    const double v = num(name);
    if (!(v > 0.0)) fail_at(name, name + " must be positive (got " + fmt(v) + ")");
    return v;
  }
  /// `v` (the value of `name`) checked against its physical range.
  double ranged(const std::string& name, double v, const NumberRange& r) const {
    const Value& val = get(name);
    check_range(report_, val.where, desc(val.from_defaults), name, v, r);
    return v;
  }
  double non_negative(const std::string& name) const {
    const double v = num(name);
    if (!(v >= 0.0)) fail_at(name, name + " must not be negative (got " + fmt(v) + ")");
    return v;
  }
  bool boolean(const std::string& name) const {
    const Value& v = get(name);
    const std::string t = trim(v.text);
    if (t == "true") return true;
    if (t == "false") return false;
    fail_at(name, name + " must be true or false (got \"" + v.text + "\")");
  }
  int positive_int(const std::string& name) const {
    const Value& v = get(name);
    const std::string t = trim(v.text);
    int i = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), i);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty())
      fail_at(name, name + " must be an integer (got \"" + v.text + "\")");
    if (i <= 0) fail_at(name, name + " must be positive (got " + std::to_string(i) + ")");
    return i;
  }

 private:
  const Reporter& report_;
  std::string tag_;
  int leg_;
  const XMLElement* leg_element_;
  std::map<std::string, Value> values_;
};

}  // namespace

XMLElement* MechanismReader::find_mechanism() const {
  XMLElement* found = nullptr;
  for (XMLElement* e = robot_->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    const auto colon = name.find(':');
    if (colon == std::string::npos || name.substr(colon + 1) != "mechanism") continue;
    const std::string ns_attr = "xmlns:" + name.substr(0, colon);
    const char* uri = e->Attribute(ns_attr.c_str());
    if (!uri) uri = robot_->Attribute(ns_attr.c_str());
    if (!uri || std::string(uri) != kMechanismNamespace) continue;
    if (found)
      report_.fail(e, "<" + name + ">", "more than one mechanism element (the first is on line " +
                                            std::to_string(found->GetLineNum()) + ")");
    found = e;
  }
  if (!found)
    report_.fail(robot_, "<robot>",
                 std::string("no <hexplorer:mechanism xmlns:hexplorer=\"") + kMechanismNamespace +
                     "\"> element: the parallel-mechanism parameters are missing");
  return found;
}

void MechanismReader::check_attributes(const XMLElement* e, const std::string& desc,
                                       const std::vector<std::string>& allowed) const {
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    const std::string n = a->Name();
    if (n.rfind("xmlns", 0) == 0) continue;
    if (std::find(allowed.begin(), allowed.end(), n) == allowed.end())
      report_.fail(e, desc, "unknown attribute '" + n + "' (allowed: " + join(allowed) + ")");
  }
}

std::map<std::string, const XMLElement*> MechanismReader::leg_children(
    const XMLElement* parent, const std::string& owner) const {
  std::map<std::string, const XMLElement*> out;
  for (const XMLElement* c = parent->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string tag = c->Name();
    std::string key = tag;
    std::string desc = "<" + tag + "> of " + owner;
    if (tag == "screw") {
      const char* n = c->Attribute("name");
      if (!n) report_.fail(c, desc, "missing attribute name (L1 or L2)");
      if (std::string(n) != "L1" && std::string(n) != "L2")
        report_.fail(c, desc, std::string("screw name must be L1 or L2 (got \"") + n + "\")");
      key = "screw " + std::string(n);
      desc = "<screw name=\"" + std::string(n) + "\"> of " + owner;
      if (c->Attribute("mass"))
        report_.fail(c, desc,
                     "a screw has no mass attribute: its mass belongs in the URDF link inertials, "
                     "half in the hip link at its fixed end, half in the shank at its coupler end "
                     "(docs/robot-description.md, \"Masses\")");
    } else if (tag != "rpr" && tag != "hip" && tag != "encoder" && tag != "foot") {
      report_.fail(c, desc, "unknown element (allowed in " + owner +
                                ": <rpr>, <screw>, <hip>, <encoder>, <foot>)");
    }
    check_attributes(c, desc, allowed_for(tag));
    if (out.count(key))
      report_.fail(c, desc, "duplicate element (the first is on line " +
                                std::to_string(out[key]->GetLineNum()) + ")");
    out[key] = c;
  }
  return out;
}

double MechanismReader::positive_attr(const XMLElement* e, const std::string& desc,
                                      const char* name, const NumberRange& range) const {
  const char* t = e->Attribute(name);
  if (!t) report_.fail(e, desc, std::string("missing attribute ") + name);
  const auto v = parse_double(t);
  if (!v) report_.fail(e, desc, std::string(name) + " is not a number (got \"" + t + "\")");
  if (!(*v > 0.0))
    report_.fail(e, desc, std::string(name) + " must be positive (got " + fmt(*v) + ")");
  check_range(report_, e, desc, name, *v, range);
  return *v;
}

void MechanismReader::read_robot(Parsed& p) {
  p.mechanism = find_mechanism();
  XMLElement* mech = p.mechanism;
  // appended: GCC 12 at -O3 warns (-Wrestrict, a false positive) on "<" + std::string(…)
  const std::string mech_desc = std::string("<").append(mech->Name()).append(">");
  check_attributes(mech, mech_desc, {"version"});
  const char* version = mech->Attribute("version");
  if (!version || std::string(version) != "1")
    report_.fail(mech, mech_desc,
                 std::string("version must be \"1\" (got ") +
                     (version ? "\"" + std::string(version) + "\")" : "none)"));

  XMLElement* body = nullptr;
  XMLElement* gait = nullptr;
  std::array<XMLElement*, kNumLegs>& legs = p.leg_elements;
  legs = {};
  for (XMLElement* c = mech->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const std::string tag = c->Name();
    auto once = [&](XMLElement*& slot) {
      if (slot)
        report_.fail(c, "<" + tag + ">", "duplicate element (the first is on line " +
                                             std::to_string(slot->GetLineNum()) + ")");
      slot = c;
    };
    if (tag == "body") {
      once(body);
    } else if (tag == "gait") {
      once(gait);
    } else if (tag == "leg_defaults") {
      once(p.defaults);
    } else if (tag == "leg") {
      check_attributes(c, "<leg>", {"index", "hip_joint"});
      const char* idx = c->Attribute("index");
      if (!idx) report_.fail(c, "<leg>", "missing attribute index (1..6)");
      int i = 0;
      const std::string t = trim(idx);
      const auto r = std::from_chars(t.data(), t.data() + t.size(), i);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty() || i < 1 ||
          i > kNumLegs)
        report_.fail(c, "<leg>",
                     std::string("index must be an integer 1..6 (got \"") + idx + "\")");
      XMLElement*& slot = legs[LegNumber(i).slot().index()];
      if (slot)
        report_.fail(c, "<leg> " + std::to_string(i),
                     "duplicate leg index " + std::to_string(i) + " (first defined on line " +
                         std::to_string(slot->GetLineNum()) + ")");
      slot = c;
    } else {
      report_.fail(c, "<" + tag + ">",
                   "unknown element (allowed in " + mech_desc +
                       ": <body>, <gait>, <leg_defaults>, <leg>)");
    }
  }
  if (!body)
    report_.fail(mech, mech_desc, "missing <body rho=.. ring_radius=.. ring_separation=..>");
  if (!gait) report_.fail(mech, mech_desc, "missing <gait u_max=..>");
  for (LegSlot s : kLegSlots)
    if (!legs[s.index()])
      report_.fail(mech, mech_desc, "missing <leg index=\"" + std::to_string(s.number().value()) + "\">");

  // <body>, <gait>
  check_attributes(body, "<body>", {"rho", "ring_radius", "ring_separation"});
  check_attributes(gait, "<gait>", {"u_max"});
  RobotModel& m = p.model;
  m.rho = positive_attr(body, "<body>", "rho", kBodySize);
  m.ring_radius = positive_attr(body, "<body>", "ring_radius", kBodySize);
  m.ring_separation = positive_attr(body, "<body>", "ring_separation", kBodySize);
  if (!(m.ring_radius > m.rho))
    report_.fail(body, "<body>",
                 "ring_radius (" + fmt(m.ring_radius) + ") must exceed rho (" + fmt(m.rho) +
                     "): the hip bearings sit in the rings");
  m.u_max = positive_attr(gait, "<gait>", "u_max", kUmax);

  defaults_.clear();
  hip_joints_.clear();
  if (p.defaults) {
    check_attributes(p.defaults, "<leg_defaults>", {});
    defaults_ = leg_children(p.defaults, "<leg_defaults>");
  }
}

std::string MechanismReader::read_leg(Parsed& p, LegNumber number) {
  const int index = number.value();
  const auto k = number.slot().index();
  const XMLElement* le = p.leg_elements[k];
  const char* hip_joint = le->Attribute("hip_joint");
  if (!hip_joint) report_.fail(le, "<leg> " + std::to_string(index), "missing attribute hip_joint");
  if (!hip_joints_.insert(hip_joint).second)
    report_.fail(le, "<leg> " + std::to_string(index),
                 std::string("hip_joint \"") + hip_joint + "\" is already used by another leg");

  const std::string owner = "leg " + std::to_string(index);
  const auto own = leg_children(le, owner);
  const auto group = [&](const std::string& key, const std::string& tag) {
    Group g(report_, tag, index, le);
    if (const auto it = defaults_.find(key); it != defaults_.end()) g.add(it->second, true);
    if (const auto it = own.find(key); it != own.end()) g.add(it->second, false);
    return g;
  };
  LegModel& leg = p.model.legs[k];
  leg.index = index;
  LegGeometry& g = leg.geometry;

  const Group rpr = group("rpr", "<rpr>");
  const Group s1 = group("screw L1", "<screw name=\"L1\">");
  const Group s2 = group("screw L2", "<screw name=\"L2\">");
  const Group hip = group("hip", "<hip>");
  const Group enc = group("encoder", "<encoder>");
  const Group foot = group("foot", "<foot>");

  // Fig. 4.4: R1, R2, R5 are lengths; R3, R4 (screw pivots f, h) and R6, R7 (the R1
  // pivot) are coordinates in the leg plane and may have either sign.
  g.R1 = rpr.ranged("R1", rpr.positive("R1"), kRLength);
  g.R2 = rpr.ranged("R2", rpr.positive("R2"), kRLength);
  g.R3 = rpr.ranged("R3", rpr.num("R3"), kRCoord);
  g.R4 = rpr.ranged("R4", rpr.num("R4"), kRCoord);
  g.R5 = rpr.ranged("R5", rpr.positive("R5"), kRLength);
  g.R6 = rpr.ranged("R6", rpr.num("R6"), kRCoord);
  g.R7 = rpr.ranged("R7", rpr.num("R7"), kRCoord);
  p.rpr[k] = rpr.blame();

  const int counts_per_rev = enc.positive_int("counts_per_rev");
  enc.ranged("counts_per_rev", counts_per_rev, kCountsPerRev);
  auto screw = [&](const Group& s, double& lo, double& hi, ActuatorModel& a) {
    lo = s.ranged("min", s.positive("min"), kScrewLength);
    hi = s.ranged("max", s.positive("max"), kScrewLength);
    if (!(lo < hi))
      s.fail_pair("min", "max",
                  "min must be less than max (got min " + fmt(lo) + ", max " + fmt(hi) + ")");
    a.counts_per_unit =
        1.0 / (s.ranged("mm_per_count", s.positive("mm_per_count"), kMmPerCount) * 1e-3);
    a.counts_per_motor_rev = counts_per_rev;
    a.max_speed = s.ranged("max_speed", s.positive("max_speed"), kScrewSpeed);
    a.max_force = s.ranged("max_force", s.positive("max_force"), kScrewForce);
    a.backlash = s.ranged("backlash", s.non_negative("backlash"), kScrewBacklash);
    a.back_drivable = s.boolean("back_drivable");
  };
  screw(s1, g.L1_min, g.L1_max, leg.screw1);
  screw(s2, g.L2_min, g.L2_max, leg.screw2);

  leg.hip.counts_per_unit =
      1.0 / hip.ranged("rad_per_count", hip.positive("rad_per_count"), kRadPerCount);
  leg.hip.counts_per_motor_rev = counts_per_rev;
  leg.hip.backlash = hip.ranged("backlash", hip.non_negative("backlash"), kHipBacklash);
  leg.hip.back_drivable = hip.boolean("back_drivable");

  leg.foot.stiffness = foot.ranged("stiffness", foot.positive("stiffness"), kStiffness);
  leg.foot.preload = foot.ranged("preload", foot.non_negative("preload"), kPreload);
  return hip_joint;
}

}  // namespace hexplorer::description::detail
