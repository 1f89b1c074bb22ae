// Loading the robot description (include/hexplorer/description/robot_description.hpp).
//
// Two parsers read the same text: urdfdom for the standard URDF (urdf_reader.cpp) and
// tinyxml2 for the <hexplorer:mechanism> extension and for line numbers
// (mechanism_reader.cpp); validation.cpp checks what needs both.  Inside, a bad
// description throws `Rejection`; the functions here catch it (and anything else) so no
// exception leaves the API.
#include "hexplorer/description/robot_description.hpp"

#include <cmath>
#include <exception>
#include <fstream>
#include <numbers>
#include <sstream>
#include <utility>

#include "description_internal.hpp"

namespace hexplorer::description {

std::string LoadError::message() const {
  std::string m = file;
  if (line > 0) {
    m += ':';
    m += std::to_string(line);
  }
  m += ": ";
  if (!element.empty()) m += element + ": ";
  m += reason;
  return m;
}

namespace detail {
namespace {

std::string tinyxml_reason(const tinyxml2::XMLDocument& doc) {
  std::string detail = doc.ErrorStr() ? doc.ErrorStr() : "";
  // ErrorStr reads "Error=NAME ErrorID=N (0xN) Line number=L: detail"; keep the detail.
  const auto colon = detail.find(": ");
  detail = colon == std::string::npos ? std::string() : detail.substr(colon + 2);
  std::string r = std::string("malformed XML (") + doc.ErrorName() + ")";
  if (!detail.empty()) r += ": " + detail;
  return r;
}

/// Legs at least 30° apart about the body axis: the thesis robot's six sit 60° apart
/// (axi-symmetric, §2.1); half that still leaves each hip bearing its own place in the
/// rings and any calibrated δ_i, and refuses a leg written twice or two in one slot.
constexpr double kMinLegSpacing = std::numbers::pi / 6.0;  // [rad]

void check_leg_spacing(const Parsed& p, LegNumber leg, const UrdfReader& urdf,
                       const Reporter& report) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double d = p.model.legs[leg.slot().index()].delta;
  for (LegNumber other : kLegNumbers) {
    if (other >= leg) break;
    const double e = p.model.legs[other.slot().index()].delta;
    const double r = std::remainder(d - e, kTwoPi);
    if (std::abs(r) < kMinLegSpacing) {
      const Blame b = urdf.origin(p.joints[leg.slot().index()].hip);
      report.fail(b.where, b.element,
                  "origin yaw δ = " + fmt(d) + " rad puts leg " + std::to_string(leg.value()) + " " +
                      fmt(std::abs(r)) + " rad from leg " + std::to_string(other.value()) + " (δ = " +
                      fmt(e) + "): legs must be at least π/6 rad (30°) apart");
    }
  }
}

}  // namespace

Parsed parse(const std::string& xml, const std::string& name, tinyxml2::XMLDocument& doc) {
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw Rejection{LoadError{name, doc.ErrorLineNum(), "", tinyxml_reason(doc)}};
  const Reporter report(name);
  XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot")
    report.fail(robot, robot ? "<" + std::string(robot->Name()) + ">" : "",
                "the root element must be <robot>");
  const UrdfReader urdf(report, robot, xml);
  MechanismReader mechanism(report, robot);

  Parsed p;
  p.model.name = urdf.robot_name();
  p.model.source = name;
  mechanism.read_robot(p);
  // Leg by leg, extension then URDF then both: a leg's first error is the one reported.
  for (LegNumber leg : kLegNumbers) {
    const std::string hip_joint = mechanism.read_leg(p, leg);
    const auto k = leg.slot().index();
    p.joints[k] = urdf.read_leg(leg, p.leg_elements[k], hip_joint, p.model.rho, p.model.legs[k]);
    check_leg_spacing(p, leg, urdf, report);
    validate_leg(p, leg, urdf, report);
  }
  p.model.body = urdf.body_inertial();
  return p;
}

LoadError internal_error(const std::string& name, const char* what) {
  return LoadError{name, 0, "", std::string("internal error while loading: ") + what};
}

}  // namespace detail

LoadResult load_robot_model_from_string(const std::string& xml,
                                        const std::string& name_for_messages) {
  LoadResult result;
  try {
    tinyxml2::XMLDocument doc;
    result.model = std::move(detail::parse(xml, name_for_messages, doc).model);
  } catch (const detail::Rejection& r) {
    result.model.reset();
    result.error = r.error;
  } catch (const std::exception& e) {
    result.model.reset();
    result.error = detail::internal_error(name_for_messages, e.what());
  } catch (...) {
    result.model.reset();
    result.error = detail::internal_error(name_for_messages, "unknown exception");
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
    r.error = detail::internal_error(path, "reading the file failed");
    return r;
  }
}

}  // namespace hexplorer::description
