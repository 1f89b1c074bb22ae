// The robot-description loader and writer (include/hexplorer/description/robot_description.hpp).
//
// Two parsers read the same text: urdfdom for the standard URDF (links, joints, limits,
// inertials) and tinyxml2 for the <hexplorer:mechanism> extension and for line numbers.
// Internally a bad description throws `Rejection`; the public functions catch it (and
// anything else) so no exception leaves the API.
#include "hexplorer/description/robot_description.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <exception>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::description {

std::string LoadError::message() const {
  std::string m = file;
  if (line > 0) m += ":" + std::to_string(line);
  m += ": ";
  if (!element.empty()) m += element + ": ";
  m += reason;
  return m;
}

namespace {

using tinyxml2::XMLElement;

// ------------------------------------------------------------------ axes: the one place
// URDF is z-up; the thesis has y up.  thesis (x, y, z) = (X, Z, −Y), i.e. p_thesis = C p_urdf.
// Every URDF vector or tensor that enters RobotModel goes through these two functions.
Eigen::Matrix3d thesis_from_urdf_axes() {
  Eigen::Matrix3d C;
  C << 1, 0, 0,  //
      0, 0, 1,   //
      0, -1, 0;
  return C;
}
Eigen::Vector3d to_thesis_axes(const Eigen::Vector3d& p_urdf) {
  return thesis_from_urdf_axes() * p_urdf;
}
Eigen::Matrix3d inertia_to_thesis_axes(const Eigen::Matrix3d& I_urdf) {
  const Eigen::Matrix3d C = thesis_from_urdf_axes();
  return C * I_urdf * C.transpose();
}

// ------------------------------------------------------------------ small helpers
constexpr double kLengthTol = 1e-6;  // [m]   URDF joint origins vs the extension
constexpr double kAngleTol = 1e-6;   // [rad] zero roll/pitch, axis directions

struct Rejection {
  LoadError error;
};

/// Shortest decimal that reads back to the same double.
std::string fmt(double v) {
  if (v == 0.0) return "0";
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

std::string fmt3(double a, double b, double c) {
  return "(" + fmt(a) + ", " + fmt(b) + ", " + fmt(c) + ")";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// Parses a whole string as one finite double (locale-independent).
std::optional<double> parse_double(const std::string& text) {
  std::string s = trim(text);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::optional<std::vector<double>> parse_doubles(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) {
    const auto v = parse_double(tok);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}

bool near3(const urdf::Vector3& a, double x, double y, double z, double tol) {
  return std::abs(a.x - x) <= tol && std::abs(a.y - y) <= tol && std::abs(a.z - z) <= tol;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// ------------------------------------------------------------------ urdfdom, quietly
/// Captures console_bridge output while urdfdom parses, so its complaints become the
/// reason of a LoadError instead of lines on stderr.
class CapturingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*,
           int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (level == console_bridge::CONSOLE_BRIDGE_LOG_ERROR || errors.empty()) {
      if (!errors.empty()) errors += "; ";
      errors += trim(text);
    }
  }
  std::string errors;
};

urdf::ModelInterfaceSharedPtr parse_urdf_quietly(const std::string& xml, std::string& errors) {
  static std::mutex mutex;  // console_bridge's handler and level are process-global
  const std::lock_guard<std::mutex> lock(mutex);
  CapturingHandler handler;
  console_bridge::OutputHandler* const previous = console_bridge::getOutputHandler();
  const console_bridge::LogLevel previous_level = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&handler);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    model.reset();
    if (handler.errors.empty()) handler.errors = "urdfdom threw while parsing";
  }
  console_bridge::useOutputHandler(previous);
  console_bridge::setLogLevel(previous_level);
  errors = handler.errors;
  return model;
}

// ------------------------------------------------------------------ the parse
/// Names of the serial-chain joints of one leg, found by walking the URDF.
struct LegJoints {
  std::string hip, theta1, theta2, foot;
  std::string hip_link, thigh, shank, foot_link;
};

/// Everything the writer needs besides the model.
struct Parsed {
  RobotModel model;
  std::array<LegJoints, kNumLegs> joints;
  XMLElement* mechanism = nullptr;
  XMLElement* defaults = nullptr;
  std::array<XMLElement*, kNumLegs> leg_elements{};
};

class Loader;

/// The attributes one leg uses for one child kind (<rpr>, <screw name="L1">, …): those of
/// <leg_defaults>, overridden by the leg's own element.  Remembers where each came from.
class Group {
 public:
  struct Value {
    std::string text;
    const XMLElement* where = nullptr;
    bool from_defaults = false;
  };

  Group(Loader& loader, std::string tag, int leg, const XMLElement* leg_element)
      : loader_(loader), tag_(std::move(tag)), leg_(leg), leg_element_(leg_element) {}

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

  [[noreturn]] void fail_at(const std::string& name, const std::string& reason) const;
  /// For an error of the whole group: the leg's own element if it overrides anything,
  /// else <leg_defaults>'s.
  std::pair<const XMLElement*, bool> blame() const {
    std::pair<const XMLElement*, bool> b{leg_element_, false};
    for (const auto& [n, v] : values_) {
      if (!v.from_defaults) return {v.where, false};
      b = {v.where, true};
    }
    return b;
  }
  /// Blames the leg's own element if any of `names` came from it, else <leg_defaults>.
  [[noreturn]] void fail_pair(const std::string& a, const std::string& b,
                              const std::string& reason) const;

  const Value& get(const std::string& name) const;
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
  Loader& loader_;
  std::string tag_;
  int leg_;
  const XMLElement* leg_element_;
  std::map<std::string, Value> values_;
};

class Loader {
 public:
  Loader(std::string file, tinyxml2::XMLDocument& doc) : file_(std::move(file)), doc_(doc) {}

  [[noreturn]] void fail(const XMLElement* e, const std::string& element,
                         const std::string& reason) const {
    throw Rejection{LoadError{file_, e ? e->GetLineNum() : 0, element, reason}};
  }
  [[noreturn]] void fail(int line, const std::string& element, const std::string& reason) const {
    throw Rejection{LoadError{file_, line, element, reason}};
  }

  Parsed run(const std::string& xml) {
    XMLElement* robot = doc_.RootElement();
    if (!robot || std::string(robot->Name()) != "robot")
      fail(robot, robot ? "<" + std::string(robot->Name()) + ">" : "",
           "the root element must be <robot>");
    index_urdf_elements(robot);

    std::string urdf_errors;
    urdf_ = parse_urdf_quietly(xml, urdf_errors);
    if (!urdf_) reject_urdf(urdf_errors);

    Parsed p;
    p.model.name = urdf_->getName();
    p.model.source = file_;
    p.mechanism = find_mechanism(robot);
    read_mechanism(p);
    read_body_inertial(p.model);
    return p;
  }

 private:
  // ---- URDF element index (for line numbers)
  void index_urdf_elements(XMLElement* robot) {
    for (XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const char* name = e->Attribute("name");
      if (!name) continue;
      const std::string tag = e->Name();
      if (tag == "joint") joint_elements_[name] = e;
      if (tag == "link") link_elements_[name] = e;
    }
  }
  const XMLElement* joint_element(const std::string& name) const {
    const auto it = joint_elements_.find(name);
    return it == joint_elements_.end() ? nullptr : it->second;
  }
  const XMLElement* link_element(const std::string& name) const {
    const auto it = link_elements_.find(name);
    return it == link_elements_.end() ? nullptr : it->second;
  }
  /// The child `tag` of a joint's element (its <origin>, <limit>, <axis>), or the joint.
  const XMLElement* joint_child(const std::string& joint, const char* tag) const {
    const XMLElement* j = joint_element(joint);
    if (!j) return nullptr;
    const XMLElement* c = j->FirstChildElement(tag);
    return c ? c : j;
  }

  [[noreturn]] void reject_urdf(const std::string& errors) const {
    std::string reason = errors.empty() ? std::string("urdfdom could not build a model") : errors;
    // urdfdom names the offending joint or link in brackets: point at its line.
    for (auto b = reason.find('['); b != std::string::npos; b = reason.find('[', b + 1)) {
      const auto e = reason.find(']', b);
      if (e == std::string::npos) break;
      const std::string name = reason.substr(b + 1, e - b - 1);
      if (const XMLElement* j = joint_element(name)) fail(j, "<joint " + name + ">", reason);
      if (const XMLElement* l = link_element(name)) fail(l, "<link " + name + ">", reason);
    }
    fail(0, "<robot>", "invalid URDF: " + reason);
  }

  // ---- the extension element
  XMLElement* find_mechanism(XMLElement* robot) const {
    XMLElement* found = nullptr;
    for (XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string name = e->Name();
      const auto colon = name.find(':');
      if (colon == std::string::npos || name.substr(colon + 1) != "mechanism") continue;
      const std::string ns_attr = "xmlns:" + name.substr(0, colon);
      const char* uri = e->Attribute(ns_attr.c_str());
      if (!uri) uri = robot->Attribute(ns_attr.c_str());
      if (!uri || std::string(uri) != kMechanismNamespace) continue;
      if (found)
        fail(e, "<" + name + ">", "more than one mechanism element (the first is on line " +
                                      std::to_string(found->GetLineNum()) + ")");
      found = e;
    }
    if (!found)
      fail(robot, "<robot>",
           std::string("no <hexplorer:mechanism xmlns:hexplorer=\"") + kMechanismNamespace +
               "\"> element: the parallel-mechanism parameters are missing");
    return found;
  }

  /// Rejects attributes not in `allowed` (typos must not be silently ignored).
  void check_attributes(const XMLElement* e, const std::string& desc,
                        const std::vector<std::string>& allowed) const {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string n = a->Name();
      if (n.rfind("xmlns", 0) == 0) continue;
      if (std::find(allowed.begin(), allowed.end(), n) == allowed.end())
        fail(e, desc, "unknown attribute '" + n + "' (allowed: " + join(allowed) + ")");
    }
  }

  static const std::vector<std::string>& allowed_for(const std::string& kind) {
    static const std::map<std::string, std::vector<std::string>> table = {
        {"rpr", {"R1", "R2", "R3", "R4", "R5", "R6", "R7"}},
        {"screw",
         {"name", "min", "max", "mm_per_count", "max_speed", "max_force", "backlash", "mass",
          "back_drivable"}},
        {"hip", {"rad_per_count", "backlash", "back_drivable"}},
        {"encoder", {"counts_per_rev"}},
        {"foot", {"stiffness", "preload"}},
    };
    return table.at(kind);
  }

  /// Children of <leg_defaults> or <leg>, keyed "rpr", "screw L1", "screw L2", "hip", …
  std::map<std::string, const XMLElement*> leg_children(const XMLElement* parent,
                                                        const std::string& owner) const {
    std::map<std::string, const XMLElement*> out;
    for (const XMLElement* c = parent->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      std::string key = tag;
      std::string desc = "<" + tag + "> of " + owner;
      if (tag == "screw") {
        const char* n = c->Attribute("name");
        if (!n) fail(c, desc, "missing attribute name (L1 or L2)");
        if (std::string(n) != "L1" && std::string(n) != "L2")
          fail(c, desc, std::string("screw name must be L1 or L2 (got \"") + n + "\")");
        key = "screw " + std::string(n);
        desc = "<screw name=\"" + std::string(n) + "\"> of " + owner;
      } else if (tag != "rpr" && tag != "hip" && tag != "encoder" && tag != "foot") {
        fail(c, desc, "unknown element (allowed in " + owner +
                          ": <rpr>, <screw>, <hip>, <encoder>, <foot>)");
      }
      check_attributes(c, desc, allowed_for(tag));
      if (out.count(key))
        fail(c, desc, "duplicate element (the first is on line " +
                          std::to_string(out[key]->GetLineNum()) + ")");
      out[key] = c;
    }
    return out;
  }

  void read_mechanism(Parsed& p) {
    XMLElement* mech = p.mechanism;
    const std::string mech_desc = "<" + std::string(mech->Name()) + ">";
    check_attributes(mech, mech_desc, {"version"});
    const char* version = mech->Attribute("version");
    if (!version || std::string(version) != "1")
      fail(mech, mech_desc,
           std::string("version must be \"1\" (got ") +
               (version ? "\"" + std::string(version) + "\")" : "none)"));

    XMLElement* body = nullptr;
    XMLElement* gait = nullptr;
    std::array<XMLElement*, kNumLegs> legs{};
    for (XMLElement* c = mech->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      auto once = [&](XMLElement*& slot) {
        if (slot)
          fail(c, "<" + tag + ">", "duplicate element (the first is on line " +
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
        if (!idx) fail(c, "<leg>", "missing attribute index (1..6)");
        int i = 0;
        const std::string t = trim(idx);
        const auto r = std::from_chars(t.data(), t.data() + t.size(), i);
        if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty() || i < 1 ||
            i > kNumLegs)
          fail(c, "<leg>", std::string("index must be an integer 1..6 (got \"") + idx + "\")");
        XMLElement*& slot = legs[static_cast<std::size_t>(i - 1)];
        if (slot)
          fail(c, "<leg> " + std::to_string(i), "duplicate leg index " + std::to_string(i) +
                                                   " (first defined on line " +
                                                   std::to_string(slot->GetLineNum()) + ")");
        slot = c;
      } else {
        fail(c, "<" + tag + ">",
             "unknown element (allowed in " + mech_desc +
                 ": <body>, <gait>, <leg_defaults>, <leg>)");
      }
    }
    if (!body) fail(mech, mech_desc, "missing <body rho=.. ring_radius=.. ring_separation=..>");
    if (!gait) fail(mech, mech_desc, "missing <gait u_max=..>");
    for (int i = 0; i < kNumLegs; ++i)
      if (!legs[static_cast<std::size_t>(i)])
        fail(mech, mech_desc, "missing <leg index=\"" + std::to_string(i + 1) + "\">");

    // <body>, <gait>
    check_attributes(body, "<body>", {"rho", "ring_radius", "ring_separation"});
    check_attributes(gait, "<gait>", {"u_max"});
    RobotModel& m = p.model;
    m.rho = positive_attr(body, "<body>", "rho");
    m.ring_radius = positive_attr(body, "<body>", "ring_radius");
    m.ring_separation = positive_attr(body, "<body>", "ring_separation");
    if (!(m.ring_radius > m.rho))
      fail(body, "<body>",
           "ring_radius (" + fmt(m.ring_radius) + ") must exceed rho (" + fmt(m.rho) +
               "): the hip bearings sit in the rings");
    m.u_max = positive_attr(gait, "<gait>", "u_max");

    std::map<std::string, const XMLElement*> defaults;
    if (p.defaults) {
      check_attributes(p.defaults, "<leg_defaults>", {});
      defaults = leg_children(p.defaults, "<leg_defaults>");
    }
    std::set<std::string> hip_joints;
    for (int i = 0; i < kNumLegs; ++i) {
      XMLElement* le = legs[static_cast<std::size_t>(i)];
      p.leg_elements[static_cast<std::size_t>(i)] = le;
      const char* hip = le->Attribute("hip_joint");
      if (!hip)
        fail(le, "<leg> " + std::to_string(i + 1), "missing attribute hip_joint");
      if (!hip_joints.insert(hip).second)
        fail(le, "<leg> " + std::to_string(i + 1),
             std::string("hip_joint \"") + hip + "\" is already used by another leg");
      read_leg(p, i + 1, le, defaults, hip);
    }
  }

  double positive_attr(const XMLElement* e, const std::string& desc, const char* name) const {
    const char* t = e->Attribute(name);
    if (!t) fail(e, desc, std::string("missing attribute ") + name);
    const auto v = parse_double(t);
    if (!v) fail(e, desc, std::string(name) + " is not a number (got \"" + t + "\")");
    if (!(*v > 0.0)) fail(e, desc, std::string(name) + " must be positive (got " + fmt(*v) + ")");
    return *v;
  }

  Group group(const std::string& key, const std::string& tag, int leg, const XMLElement* le,
              const std::map<std::string, const XMLElement*>& defaults,
              const std::map<std::string, const XMLElement*>& own) {
    Group g(*this, tag, leg, le);
    if (const auto it = defaults.find(key); it != defaults.end()) g.add(it->second, true);
    if (const auto it = own.find(key); it != own.end()) g.add(it->second, false);
    return g;
  }

  // ---- one leg
  void read_leg(Parsed& p, int index, const XMLElement* le,
                const std::map<std::string, const XMLElement*>& defaults,
                const std::string& hip_joint) {
    const std::string owner = "leg " + std::to_string(index);
    const auto own = leg_children(le, owner);
    LegModel& leg = p.model.legs[static_cast<std::size_t>(index - 1)];
    leg.index = index;
    LegGeometry& g = leg.geometry;

    const Group rpr = group("rpr", "<rpr>", index, le, defaults, own);
    const Group s1 = group("screw L1", "<screw name=\"L1\">", index, le, defaults, own);
    const Group s2 = group("screw L2", "<screw name=\"L2\">", index, le, defaults, own);
    const Group hip = group("hip", "<hip>", index, le, defaults, own);
    const Group enc = group("encoder", "<encoder>", index, le, defaults, own);
    const Group foot = group("foot", "<foot>", index, le, defaults, own);

    // Fig. 4.4: R1, R2, R5 are lengths; R3, R4 (screw pivots f, h) and R6, R7 (the R1
    // pivot) are coordinates in the leg plane and may have either sign.
    g.R1 = rpr.positive("R1");
    g.R2 = rpr.positive("R2");
    g.R3 = rpr.num("R3");
    g.R4 = rpr.num("R4");
    g.R5 = rpr.positive("R5");
    g.R6 = rpr.num("R6");
    g.R7 = rpr.num("R7");

    const int counts_per_rev = enc.positive_int("counts_per_rev");
    auto screw = [&](const Group& s, double& lo, double& hi, ActuatorModel& a) {
      lo = s.positive("min");
      hi = s.positive("max");
      if (!(lo < hi))
        s.fail_pair("min", "max",
                    "min must be less than max (got min " + fmt(lo) + ", max " + fmt(hi) + ")");
      a.counts_per_unit = 1.0 / (s.positive("mm_per_count") * 1e-3);
      a.counts_per_motor_rev = counts_per_rev;
      a.max_speed = s.positive("max_speed");
      a.max_force = s.positive("max_force");
      a.backlash = s.non_negative("backlash");
      a.back_drivable = s.boolean("back_drivable");
      return s.positive("mass");
    };
    const double m1 = screw(s1, g.L1_min, g.L1_max, leg.screw1);
    const double m2 = screw(s2, g.L2_min, g.L2_max, leg.screw2);
    if (m1 != m2)
      s2.fail_at("mass", "the two screws' masses must be equal (RobotModel keeps one "
                         "screw_mass; got L1 " + fmt(m1) + ", L2 " + fmt(m2) + ")");
    leg.screw_mass = m1;

    leg.hip.counts_per_unit = 1.0 / hip.positive("rad_per_count");
    leg.hip.counts_per_motor_rev = counts_per_rev;
    leg.hip.backlash = hip.non_negative("backlash");
    leg.hip.back_drivable = hip.boolean("back_drivable");

    leg.foot.stiffness = foot.positive("stiffness");
    leg.foot.preload = foot.non_negative("preload");

    read_chain(p, index, le, hip_joint, leg);

    // The home pose: both screws on their under-travel switches; the hip at the end of
    // homing, its over-travel limit (§2.2.4).
    leg.home_L1 = g.L1_min;
    leg.home_L2 = g.L2_min;
    leg.home_theta3 = g.theta3_max;
    if (!assemble_home(g)) {
      const auto [where, from_defaults] = rpr.blame();
      fail(where, rpr.desc(from_defaults),
           "the mechanism cannot assemble at its home pose (L1 = " + fmt(g.L1_min) +
               ", L2 = " + fmt(g.L2_min) + ") on the robot's branch, or cannot reach its "
               "whole screw range from there without crossing a lock-up (assemble_home "
               "failed); R1..R7 = " + fmt(g.R1) + ", " + fmt(g.R2) +
               ", " + fmt(g.R3) + ", " + fmt(g.R4) + ", " + fmt(g.R5) + ", " + fmt(g.R6) + ", " +
               fmt(g.R7));
    }
    // The home pose must lie inside the URDF limits of the passive modelling joints.
    const ModellingCoords q = modelling_from_natural(g, g.home, 0.0);
    const LegJoints& lj = p.joints[static_cast<std::size_t>(index - 1)];
    check_home_within(lj.theta1, q.theta1, "θ1");
    check_home_within(lj.theta2, q.theta2 - q.theta1, "θ2 − θ1");
  }

  void check_home_within(const std::string& joint, double value, const char* what) const {
    const auto j = urdf_->getJoint(joint);
    const auto& lim = j->limits;
    if (value < lim->lower || value > lim->upper)
      fail(joint_child(joint, "limit"), "<joint " + joint + ">",
           std::string("the home pose has ") + what + " = " + fmt(value) +
               " rad, outside the joint limits [" + fmt(lim->lower) + ", " + fmt(lim->upper) +
               "]");
  }

  /// The unique non-fixed child joint of a link.
  urdf::JointConstSharedPtr only_child_joint(const std::string& link, const std::string& want,
                                             int leg) const {
    const auto l = urdf_->getLink(link);
    std::vector<urdf::JointSharedPtr> moving;
    for (const auto& j : l->child_joints)
      if (j->type != urdf::Joint::FIXED) moving.push_back(j);
    if (moving.size() != 1)
      fail(link_element(link), "<link " + link + ">",
           "leg " + std::to_string(leg) + " expects exactly one moving child joint here (the " +
               want + " joint), found " + std::to_string(moving.size()));
    return moving.front();
  }

  void expect_type(const urdf::JointConstSharedPtr& j, int type, const char* type_name) const {
    if (j->type != type)
      fail(joint_element(j->name), "<joint " + j->name + ">",
           std::string("must be of type ") + type_name);
  }

  void expect_axis(const urdf::JointConstSharedPtr& j, double x, double y, double z) const {
    const urdf::Vector3& a = j->axis;
    const double n = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    if (!(n > 0.0) || std::abs(a.x / n - x) > kAngleTol || std::abs(a.y / n - y) > kAngleTol ||
        std::abs(a.z / n - z) > kAngleTol)
      fail(joint_child(j->name, "axis"), "<joint " + j->name + ">",
           "axis must be " + fmt3(x, y, z) + " (got " + fmt3(a.x, a.y, a.z) + ")");
  }

  void expect_no_rotation(const urdf::JointConstSharedPtr& j) const {
    double r = 0, pt = 0, y = 0;
    j->parent_to_joint_origin_transform.rotation.getRPY(r, pt, y);
    if (std::abs(r) > kAngleTol || std::abs(pt) > kAngleTol || std::abs(y) > kAngleTol)
      fail(joint_child(j->name, "origin"), "<joint " + j->name + ">",
           "origin rpy must be (0, 0, 0) (got " + fmt3(r, pt, y) + ")");
  }

  /// URDF joint origin vs the extension's numbers.
  void expect_origin(const urdf::JointConstSharedPtr& j, double x, double y, double z,
                     const std::string& formula, int leg) const {
    const urdf::Vector3& o = j->parent_to_joint_origin_transform.position;
    if (!near3(o, x, y, z, kLengthTol))
      fail(joint_child(j->name, "origin"), "<joint " + j->name + ">",
           "origin xyz " + fmt3(o.x, o.y, o.z) + " disagrees with <rpr> of leg " +
               std::to_string(leg) + ": expected " + formula + " = " + fmt3(x, y, z));
  }

  void expect_limits(const urdf::JointConstSharedPtr& j) const {
    const auto& lim = j->limits;
    if (!lim)
      fail(joint_element(j->name), "<joint " + j->name + ">", "missing <limit>");
    if (!(lim->lower < lim->upper))
      fail(joint_child(j->name, "limit"), "<joint " + j->name + ">",
           "limit lower must be less than upper (got lower " + fmt(lim->lower) + ", upper " +
               fmt(lim->upper) + ")");
  }

  Inertial read_inertial(const std::string& link) const {
    const auto l = urdf_->getLink(link);
    const std::string desc = "<link " + link + ">";
    const XMLElement* le = link_element(link);
    if (!l->inertial)
      fail(le, desc, "no <inertial>: every body and leg link needs mass properties");
    const urdf::Inertial& in = *l->inertial;
    const XMLElement* ie = le ? le->FirstChildElement("inertial") : nullptr;
    const XMLElement* me = ie ? ie->FirstChildElement("mass") : nullptr;
    if (!(in.mass > 0.0))
      fail(me ? me : le, desc, "mass must be positive (got " + fmt(in.mass) + ")");
    Eigen::Matrix3d I_in;
    I_in << in.ixx, in.ixy, in.ixz,  //
        in.ixy, in.iyy, in.iyz,      //
        in.ixz, in.iyz, in.izz;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I_in);
    const Eigen::Vector3d ev = es.eigenvalues();
    const double tol = 1e-9 * std::max(1e-12, ev.cwiseAbs().maxCoeff());
    if (!(ev.minCoeff() > 0.0) || ev(2) > ev(0) + ev(1) + tol) {
      const XMLElement* te = ie ? ie->FirstChildElement("inertia") : nullptr;
      fail(te ? te : le, desc,
           "inertia is not physical: principal moments " + fmt3(ev(0), ev(1), ev(2)) +
               " must be positive and each at most the sum of the other two");
    }
    const urdf::Rotation& q = in.origin.rotation;
    const Eigen::Matrix3d R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
    Inertial out;
    out.mass = in.mass;
    out.com = to_thesis_axes(Eigen::Vector3d(in.origin.position.x, in.origin.position.y,
                                             in.origin.position.z));
    out.inertia = inertia_to_thesis_axes(R * I_in * R.transpose());
    return out;
  }

  void read_body_inertial(RobotModel& m) const {
    m.body = read_inertial(urdf_->getRoot()->name);
  }

  /// The rpy of a joint's <origin> as written (δ_i is its yaw, kept verbatim).
  std::array<double, 3> written_rpy(const std::string& joint) const {
    const XMLElement* o = joint_child(joint, "origin");
    const char* t = (o && std::string(o->Name()) == "origin") ? o->Attribute("rpy") : nullptr;
    if (!t) return {0.0, 0.0, 0.0};
    const auto v = parse_doubles(t);
    if (!v || v->size() != 3)
      fail(o, "<joint " + joint + ">", std::string("origin rpy must be three numbers (got \"") +
                                           t + "\")");
    return {(*v)[0], (*v)[1], (*v)[2]};
  }

  void read_chain(Parsed& p, int index, const XMLElement* le, const std::string& hip_name,
                  LegModel& leg) {
    LegGeometry& g = leg.geometry;
    LegJoints& lj = p.joints[static_cast<std::size_t>(index - 1)];
    const auto hip = urdf_->getJoint(hip_name);
    if (!hip)
      fail(le, "<leg> " + std::to_string(index),
           "hip_joint \"" + hip_name + "\" is not a joint of this URDF");
    const std::string hd = "<joint " + hip_name + ">";
    const std::string root = urdf_->getRoot()->name;
    if (hip->parent_link_name != root)
      fail(joint_child(hip_name, "parent"), hd,
           "the hip's parent must be the root link \"" + root + "\" (got \"" +
               hip->parent_link_name + "\")");
    expect_type(hip, urdf::Joint::REVOLUTE, "revolute");
    expect_axis(hip, 0, 0, 1);
    expect_limits(hip);
    if (!(hip->limits->effort > 0.0))
      fail(joint_child(hip_name, "limit"), hd,
           "limit effort (the hip's stall torque) must be positive (got " +
               fmt(hip->limits->effort) + ")");
    if (!(hip->limits->velocity > 0.0))
      fail(joint_child(hip_name, "limit"), hd,
           "limit velocity (the hip's full-PWM speed) must be positive (got " +
               fmt(hip->limits->velocity) + ")");
    g.theta3_min = hip->limits->lower;
    g.theta3_max = hip->limits->upper;
    leg.hip.max_speed = hip->limits->velocity;
    leg.hip.max_force = hip->limits->effort;

    // δ_i: the yaw of the hip origin, the one place it is written.
    const auto rpy = written_rpy(hip_name);
    if (std::abs(rpy[0]) > kAngleTol || std::abs(rpy[1]) > kAngleTol)
      fail(joint_child(hip_name, "origin"), hd,
           "origin roll and pitch must be 0 (the hip axis is vertical; got " +
               fmt3(rpy[0], rpy[1], rpy[2]) + ")");
    leg.delta = rpy[2];
    const double rho = p.model.rho;
    expect_origin_hip(hip, rho, leg.delta);

    lj.hip = hip_name;
    lj.hip_link = hip->child_link_name;
    leg.hip_link = read_inertial(lj.hip_link);

    const auto t1 = only_child_joint(lj.hip_link, "theta1", index);
    expect_type(t1, urdf::Joint::REVOLUTE, "revolute");
    expect_axis(t1, 0, -1, 0);
    expect_no_rotation(t1);
    expect_origin(t1, g.R7, 0.0, g.R6, "(R7, 0, R6)", index);
    expect_limits(t1);
    lj.theta1 = t1->name;
    lj.thigh = t1->child_link_name;
    leg.thigh = read_inertial(lj.thigh);

    const auto t2 = only_child_joint(lj.thigh, "theta2", index);
    expect_type(t2, urdf::Joint::REVOLUTE, "revolute");
    expect_axis(t2, 0, -1, 0);
    expect_no_rotation(t2);
    expect_origin(t2, g.R1, 0.0, 0.0, "(R1, 0, 0)", index);
    expect_limits(t2);
    lj.theta2 = t2->name;
    lj.shank = t2->child_link_name;
    leg.shank = read_inertial(lj.shank);

    const auto fs = only_child_joint(lj.shank, "foot spring", index);
    expect_type(fs, urdf::Joint::PRISMATIC, "prismatic");
    expect_axis(fs, 0, 0, -1);
    expect_no_rotation(fs);
    expect_origin(fs, 0.0, 0.0, -g.R2, "(0, 0, -R2)", index);
    expect_limits(fs);
    if (fs->limits->lower != 0.0)
      fail(joint_child(fs->name, "limit"), "<joint " + fs->name + ">",
           "limit lower must be 0 (the spring fully compressed; got " +
               fmt(fs->limits->lower) + ")");
    leg.foot.travel = fs->limits->upper;
    leg.foot.damping = fs->dynamics ? fs->dynamics->damping : 0.0;
    if (!(leg.foot.damping >= 0.0))
      fail(joint_child(fs->name, "dynamics"), "<joint " + fs->name + ">",
           "damping must not be negative (got " + fmt(leg.foot.damping) + ")");
    lj.foot = fs->name;
    lj.foot_link = fs->child_link_name;
    leg.foot_link = read_inertial(lj.foot_link);

    // The foot's contact sphere, centred on the kinematic foot point.
    const auto fl = urdf_->getLink(lj.foot_link);
    double radius = -1.0;
    for (const auto& c : fl->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
      if (!near3(c->origin.position, 0, 0, 0, kLengthTol)) continue;
      radius = std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius;
      break;
    }
    if (!(radius > 0.0))
      fail(link_element(lj.foot_link), "<link " + lj.foot_link + ">",
           "the foot needs a <collision> sphere of positive radius centred on the link origin");
    leg.foot.radius = radius;
  }

  void expect_origin_hip(const urdf::JointConstSharedPtr& hip, double rho, double delta) const {
    const double x = rho * std::cos(delta), y = rho * std::sin(delta);
    const urdf::Vector3& o = hip->parent_to_joint_origin_transform.position;
    if (!near3(o, x, y, 0.0, kLengthTol))
      fail(joint_child(hip->name, "origin"), "<joint " + hip->name + ">",
           "origin xyz " + fmt3(o.x, o.y, o.z) +
               " disagrees with rho of <body> and the origin's yaw δ = " + fmt(delta) +
               ": expected rho (cos δ, sin δ, 0) = " + fmt3(x, y, 0.0));
  }

  std::string file_;
  tinyxml2::XMLDocument& doc_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::map<std::string, const XMLElement*> joint_elements_, link_elements_;
};

const Group::Value& Group::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end())
    loader_.fail(leg_element_, tag_ + " of leg " + std::to_string(leg_),
                 "missing attribute " + name + " (set neither on the leg nor in <leg_defaults>)");
  return it->second;
}

void Group::fail_at(const std::string& name, const std::string& reason) const {
  const Value& v = get(name);
  loader_.fail(v.where, desc(v.from_defaults), reason);
}

void Group::fail_pair(const std::string& a, const std::string& b,
                      const std::string& reason) const {
  const Value& va = get(a);
  const Value& vb = get(b);
  const Value& blame = !vb.from_defaults ? vb : va;
  loader_.fail(blame.where, desc(blame.from_defaults), reason);
}

std::string tinyxml_reason(const tinyxml2::XMLDocument& doc) {
  std::string detail = doc.ErrorStr() ? doc.ErrorStr() : "";
  // ErrorStr reads "Error=NAME ErrorID=N (0xN) Line number=L: detail"; keep the detail.
  const auto colon = detail.find(": ");
  detail = colon == std::string::npos ? std::string() : detail.substr(colon + 2);
  std::string r = std::string("malformed XML (") + doc.ErrorName() + ")";
  if (!detail.empty()) r += ": " + detail;
  return r;
}

/// Parses `xml` into `doc` and runs the loader; throws Rejection.
Parsed parse(const std::string& xml, const std::string& name, tinyxml2::XMLDocument& doc) {
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw Rejection{LoadError{name, doc.ErrorLineNum(), "", tinyxml_reason(doc)}};
  Loader loader(name, doc);
  return loader.run(xml);
}

LoadError internal_error(const std::string& name, const char* what) {
  return LoadError{name, 0, "", std::string("internal error while loading: ") + what};
}

// ------------------------------------------------------------------ writing
/// tinyxml2's printer with the shipped file's two-space indentation (it uses four).
class TwoSpacePrinter final : public tinyxml2::XMLPrinter {
 public:
  void PrintSpace(int depth) override {
    for (int i = 0; i < depth; ++i) Write("  ", 2);
  }
};

XMLElement* leg_child(tinyxml2::XMLDocument& doc, XMLElement* leg, const std::string& tag,
                      const char* screw_name, bool create) {
  for (XMLElement* c = leg->FirstChildElement(tag.c_str()); c;
       c = c->NextSiblingElement(tag.c_str())) {
    if (!screw_name) return c;
    const char* n = c->Attribute("name");
    if (n && std::string(n) == screw_name) return c;
  }
  if (!create) return nullptr;
  XMLElement* c = doc.NewElement(tag.c_str());
  if (screw_name) c->SetAttribute("name", screw_name);
  leg->InsertEndChild(c);
  return c;
}

void write_value(tinyxml2::XMLDocument& doc, XMLElement* defaults, XMLElement* leg,
                 const std::string& tag, const char* screw_name, const char* attr,
                 double value) {
  std::optional<double> def;
  if (defaults) {
    if (XMLElement* d = leg_child(doc, defaults, tag, screw_name, false))
      if (const char* t = d->Attribute(attr)) def = parse_double(t);
  }
  if (def && *def == value) {
    if (XMLElement* c = leg_child(doc, leg, tag, screw_name, false)) {
      c->DeleteAttribute(attr);
      const tinyxml2::XMLAttribute* first = c->FirstAttribute();
      const bool only_name = screw_name && first && !first->Next() &&
                             std::string(first->Name()) == "name";
      if (!first || only_name) leg->DeleteChild(c);
    }
    return;
  }
  leg_child(doc, leg, tag, screw_name, true)->SetAttribute(attr, fmt(value).c_str());
}

void write_origin(tinyxml2::XMLDocument& doc, const std::string& joint, double x, double y,
                  double z) {
  XMLElement* robot = doc.RootElement();
  for (XMLElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* n = j->Attribute("name");
    if (!n || joint != n) continue;
    XMLElement* o = j->FirstChildElement("origin");
    if (!o) {
      o = doc.NewElement("origin");
      j->InsertFirstChild(o);
    }
    const std::string xyz = fmt(x) + " " + fmt(y) + " " + fmt(z);
    o->SetAttribute("xyz", xyz.c_str());
    return;
  }
}

/// Sets `lower`/`upper` of a joint's <limit> (the element exists: the loader required it).
void write_limits(tinyxml2::XMLDocument& doc, const std::string& joint, double lower, double upper) {
  XMLElement* robot = doc.RootElement();
  for (XMLElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* n = j->Attribute("name");
    if (!n || joint != n) continue;
    if (XMLElement* l = j->FirstChildElement("limit")) {
      l->SetAttribute("lower", fmt(lower).c_str());
      l->SetAttribute("upper", fmt(upper).c_str());
    }
    return;
  }
}

}  // namespace

LoadResult load_robot_model_from_string(const std::string& xml,
                                        const std::string& name_for_messages) {
  LoadResult result;
  try {
    tinyxml2::XMLDocument doc;
    result.model = std::move(parse(xml, name_for_messages, doc).model);
  } catch (const Rejection& r) {
    result.model.reset();
    result.error = r.error;
  } catch (const std::exception& e) {
    result.model.reset();
    result.error = internal_error(name_for_messages, e.what());
  } catch (...) {
    result.model.reset();
    result.error = internal_error(name_for_messages, "unknown exception");
  }
  return result;
}

LoadResult load_robot_model(const std::string& path) {
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      LoadResult r;
      r.error = LoadError{path, 0, "", "cannot open the file"};
      return r;
    }
    std::ostringstream text;
    text << in.rdbuf();
    return load_robot_model_from_string(text.str(), path);
  } catch (...) {
    LoadResult r;
    r.error = internal_error(path, "reading the file failed");
    return r;
  }
}

WriteResult write_robot_model(const RobotModel& model, const std::string& original_xml,
                              const std::string& name_for_messages) {
  WriteResult result;
  try {
    tinyxml2::XMLDocument doc;
    Parsed p = parse(original_xml, name_for_messages, doc);
    for (int i = 0; i < kNumLegs; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const LegModel& leg = model.legs[k];
      if (leg.index != i + 1)
        throw Rejection{LoadError{name_for_messages, 0, "RobotModel",
                                  "legs[" + std::to_string(i) + "].index is " +
                                      std::to_string(leg.index) + ", expected " +
                                      std::to_string(i + 1)}};
      const LegGeometry& g = leg.geometry;
      XMLElement* le = p.leg_elements[k];
      const std::array<std::pair<const char*, double>, 7> rpr = {{{"R1", g.R1},
                                                                  {"R2", g.R2},
                                                                  {"R3", g.R3},
                                                                  {"R4", g.R4},
                                                                  {"R5", g.R5},
                                                                  {"R6", g.R6},
                                                                  {"R7", g.R7}}};
      for (const auto& [attr, v] : rpr) write_value(doc, p.defaults, le, "rpr", nullptr, attr, v);
      write_value(doc, p.defaults, le, "screw", "L1", "min", g.L1_min);
      write_value(doc, p.defaults, le, "screw", "L1", "max", g.L1_max);
      write_value(doc, p.defaults, le, "screw", "L2", "min", g.L2_min);
      write_value(doc, p.defaults, le, "screw", "L2", "max", g.L2_max);
      const LegJoints& lj = p.joints[k];
      write_origin(doc, lj.theta1, g.R7, 0.0, g.R6);
      write_origin(doc, lj.theta2, g.R1, 0.0, 0.0);
      write_origin(doc, lj.foot, 0.0, 0.0, -g.R2);
      // The hip's range is where its switches are: a calibrated zero offset shifts it, as
      // the screw offsets shift the screws' (homing reads θ3_max at the over-travel switch).
      write_limits(doc, lj.hip, g.theta3_min, g.theta3_max);
    }
    TwoSpacePrinter printer;
    doc.Print(&printer);
    std::string out = printer.CStr();
    const LoadResult check = load_robot_model_from_string(out, name_for_messages);
    if (!check) {
      result.error = check.error;
      return result;
    }
    result.xml = std::move(out);
  } catch (const Rejection& r) {
    result.xml.reset();
    result.error = r.error;
  } catch (const std::exception& e) {
    result.xml.reset();
    result.error = internal_error(name_for_messages, e.what());
  } catch (...) {
    result.xml.reset();
    result.error = internal_error(name_for_messages, "unknown exception");
  }
  return result;
}

}  // namespace hexplorer::description
