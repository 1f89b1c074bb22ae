// The physical range of every number of a robot description (docs/robot-description.md,
// "Number ranges"; description_internal.hpp `NumberRange`).  A number outside its range
// is refused with the file, the line, the element, the attribute and the range: a value
// that cannot be would otherwise fail later with a misleading reason.
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

#include "description_internal.hpp"

namespace hexplorer::description::detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr NumberRange kAnyFinite{-std::numeric_limits<double>::max(),
                                 std::numeric_limits<double>::max(), false, "",
                                 "checked with its meaning by the URDF reader"};

// The standard URDF elements checked before urdfdom reads them (tag → attribute → range).
// <mass> and <limit> only finite here: the URDF reader checks their ranges after their signs.
const std::map<std::string, std::map<std::string, NumberRange>>& urdf_table() {
  static const std::map<std::string, std::map<std::string, NumberRange>> t = {
      {"origin",
       {{"xyz", {-1.0, 1.0, false, "m", "every part of the robot lies within 1 m of its parent frame"}},
        {"rpy", {-2 * kPi, 2 * kPi, false, "rad", "one turn either way covers every orientation"}}}},
      {"axis", {{"xyz", {-1.0, 1.0, false, "", "a direction (the loader normalises it)"}}}},
      {"inertia",
       {{"ixx", {1e-9, 10.0, false, "kg m^2", "positive; a 50 kg link 1 m long stays below 10"}},
        {"iyy", {1e-9, 10.0, false, "kg m^2", "positive; a 50 kg link 1 m long stays below 10"}},
        {"izz", {1e-9, 10.0, false, "kg m^2", "positive; a 50 kg link 1 m long stays below 10"}},
        {"ixy", {-10.0, 10.0, false, "kg m^2", "a product of inertia is bounded by the moments"}},
        {"ixz", {-10.0, 10.0, false, "kg m^2", "a product of inertia is bounded by the moments"}},
        {"iyz", {-10.0, 10.0, false, "kg m^2", "a product of inertia is bounded by the moments"}}}},
      {"dynamics",
       {{"damping", {0.0, 1e4, false, "N s/m", "a foot spring's damper"}},
        {"friction", {0.0, 1e4, false, "N or N m", "a joint's dry friction"}}}},
      {"mass", {{"value", kAnyFinite}}},
      {"limit",
       {{"lower", kAnyFinite}, {"upper", kAnyFinite}, {"effort", kAnyFinite},
        {"velocity", kAnyFinite}}},
      {"cylinder",
       {{"radius", {0.0, 1.0, true, "m", "the robot is under 1 m across"}},
        {"length", {0.0, 1.0, true, "m", "the robot is under 1 m across"}}}},
      {"sphere", {{"radius", {0.0, 1.0, true, "m", "the robot is under 1 m across"}}}},
      {"box", {{"size", {0.0, 1.0, true, "m", "the robot is under 1 m across"}}}},
      {"mesh", {{"scale", {0.0, 1000.0, true, "", "a mesh in mm scaled to m is 0.001"}}}},
      {"color", {{"rgba", {0.0, 1.0, false, "", "colour components are fractions"}}}},
  };
  return t;
}

std::string range_text(const NumberRange& r) {
  std::string s = r.lo_open ? "(" : "[";
  s += fmt(r.lo);
  s += ", ";
  s += fmt(r.hi);
  s += "]";
  if (*r.unit) {
    s += ' ';
    s += r.unit;
  }
  return s;
}

bool in_range(double v, const NumberRange& r) {
  return std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
}

/// The element a URDF child belongs to, as messages name it: "<joint leg1_hip>".
std::string owner_desc(const XMLElement* e) {
  for (const XMLElement* p = e; p; p = p->Parent() ? p->Parent()->ToElement() : nullptr) {
    const std::string tag = p->Name();
    if ((tag == "joint" || tag == "link" || tag == "material") && p->Attribute("name"))
      return std::string("<").append(tag).append(" ").append(p->Attribute("name")).append(">");
  }
  // appended: GCC 12 at -O3 warns (-Wrestrict, a false positive) on "<" + std::string(…)
  return std::string("<").append(e->Name()).append(">");
}

void check_urdf_element(const Reporter& report, const XMLElement* e) {
  const auto& table = urdf_table();
  const auto it = table.find(e->Name());
  if (it == table.end()) return;
  for (const auto& [attr, range] : it->second) {
    const char* text = e->Attribute(attr.c_str());
    if (!text) continue;
    std::istringstream in(text);
    std::string tok;
    while (in >> tok) {
      const auto v = parse_double(tok);
      const std::string name = std::string(e->Name()) + " " + attr;
      if (!v)
        report.fail(e, owner_desc(e),
                    name + " is not a finite number (got \"" + tok + "\")");
      check_range(report, e, owner_desc(e), name, *v, range);
    }
  }
}

}  // namespace

void check_range(const Reporter& report, const XMLElement* where, const std::string& element,
                 const std::string& attribute, double v, const NumberRange& r) {
  if (std::fpclassify(v) == FP_SUBNORMAL)
    report.fail(where, element,
                attribute + " " + fmt(v) + " is subnormal: no physical quantity is this small "
                "(allowed: " + range_text(r) + ")");
  if (!in_range(v, r))
    report.fail(where, element,
                attribute + " " + fmt(v) + " is outside " + range_text(r) + " (" + r.why + ")");
}

void check_urdf_numbers(const Reporter& report, const XMLElement* robot) {
  // Depth-first over the standard part; the extension (a prefixed element) has its own table.
  for (const XMLElement* c = robot->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (std::string(c->Name()).find(':') != std::string::npos) continue;
    check_urdf_element(report, c);
    check_urdf_numbers(report, c);
  }
}

}  // namespace hexplorer::description::detail
