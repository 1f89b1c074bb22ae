// Writing the robot description: calibrated per-leg numbers back into a valid file
// (include/hexplorer/description/robot_description.hpp, `write_robot_model`).
#include <array>
#include <exception>
#include <optional>
#include <utility>

#include "description_internal.hpp"

namespace hexplorer::description {
namespace {

using detail::fmt;
using detail::parse_double;
using detail::Rejection;
using tinyxml2::XMLElement;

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

WriteResult write_robot_model(const RobotModel& model, const std::string& original_xml,
                              const std::string& name_for_messages) {
  WriteResult result;
  try {
    tinyxml2::XMLDocument doc;
    detail::Parsed p = detail::parse(original_xml, name_for_messages, doc);
    for (LegSlot slot : kLegSlots) {
      const auto k = slot.index();
      const LegModel& leg = model.legs[k];
      if (leg.index != slot.number().value())
        throw Rejection{LoadError{name_for_messages, 0, "RobotModel",
                                  "legs[" + std::to_string(slot.value()) + "].index is " +
                                      std::to_string(leg.index) + ", expected " +
                                      std::to_string(slot.number().value())}};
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
      const detail::LegJoints& lj = p.joints[k];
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
    result.error = detail::internal_error(name_for_messages, e.what());
  } catch (...) {
    result.xml.reset();
    result.error = detail::internal_error(name_for_messages, "unknown exception");
  }
  return result;
}

}  // namespace hexplorer::description
