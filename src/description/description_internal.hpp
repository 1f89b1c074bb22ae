#pragma once
/// \file description_internal.hpp
/// What the parts of hexplorer::description share (private to src/description/, not
/// installed).  A description is read in four steps, one file each, with one shared check:
///
///  - urdf_reader.cpp: the standard URDF through urdfdom (links, joints, limits, inertials)
///    — `UrdfReader`;
///  - mechanism_reader.cpp: the `<hexplorer:mechanism>` extension through tinyxml2
///    (docs/robot-description.md) — `MechanismReader`;
///  - validation.cpp: what needs both, the assembled mechanism against the URDF's joint
///    limits — `validate_leg`;
///  - writer.cpp: `write_robot_model`;
///  - number_ranges.cpp: the physical range of every number, checked by the readers
///    (`check_range`, `check_urdf_numbers`).
///
/// robot_description.cpp runs them (`parse`) and holds the public load functions.  Inside
/// the target a bad description throws `Rejection`; the public functions catch it (and
/// anything else), so no exception leaves the API.
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <tinyxml2.h>

#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace urdf {
class ModelInterface;
class Joint;
}  // namespace urdf

namespace hexplorer::description::detail {

using tinyxml2::XMLElement;

constexpr double kLengthTol = 1e-6;  // [m]   URDF joint origins vs the extension
constexpr double kAngleTol = 1e-6;   // [rad] zero roll/pitch, axis directions

/// A description rejected, thrown inside the target.
struct Rejection {
  LoadError error;
};

// ------------------------------------------------------------------ numbers as text
/// Shortest decimal that reads back to the same double.
inline std::string fmt(double v) {
  if (v == 0.0) return "0";
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// Parses a whole string as one finite double (locale-independent).
inline std::optional<double> parse_double(const std::string& text) {
  std::string s = trim(text);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

/// Throws the Rejection of a file: its line comes from the element blamed.
class Reporter {
 public:
  explicit Reporter(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const XMLElement* e, const std::string& element,
                         const std::string& reason) const {
    throw Rejection{LoadError{file_, e ? e->GetLineNum() : 0, element, reason}};
  }
  [[noreturn]] void fail(int line, const std::string& element, const std::string& reason) const {
    throw Rejection{LoadError{file_, line, element, reason}};
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// An element a rejection points at, and how the message names it.
struct Blame {
  const XMLElement* where = nullptr;
  std::string element;  ///< e.g. "<rpr> of leg 3", "<joint leg2_theta1>"
};

/// Names of the serial-chain joints and links of one leg, found by walking the URDF.
struct LegJoints {
  std::string hip, theta1, theta2, foot;
  std::string hip_link, thigh, shank, foot_link;
};

/// A loaded description: the model, and what the writer rewrites.
struct Parsed {
  RobotModel model;
  std::array<LegJoints, kNumLegs> joints;
  XMLElement* mechanism = nullptr;
  XMLElement* defaults = nullptr;
  std::array<XMLElement*, kNumLegs> leg_elements{};
  /// Where each leg's R1..R7 come from: its own <rpr> if it overrides any, else
  /// <leg_defaults>'s (the validation blames it for a mechanism that does not assemble).
  std::array<Blame, kNumLegs> rpr{};
};

// ------------------------------------------------------------------ number_ranges.cpp
/// The physical range of one description number (docs/robot-description.md, "Number
/// ranges"): [lo, hi], or (lo, hi] when `lo_open`.
struct NumberRange {
  double lo = 0.0, hi = 0.0;
  bool lo_open = false;
  const char* unit = "";
  const char* why = "";
};

/// Rejects `v` (of `attribute` of `element`, written at `where`) if it is subnormal or
/// outside `r`.  Throws Rejection.
void check_range(const Reporter& report, const XMLElement* where, const std::string& element,
                 const std::string& attribute, double v, const NumberRange& r);

/// Checks every number of the standard URDF elements <origin>, <axis>, <inertia>,
/// <dynamics>, <cylinder>, <sphere>, <box>, <mesh> and <color> under `robot` (not the
/// extension): finite, normal and in range; those of <mass> and <limit> finite and normal
/// (their ranges follow their sign checks in the URDF reader).  Runs before urdfdom, which would otherwise read NaN or
/// refuse a subnormal without naming the attribute.  Throws Rejection.
void check_urdf_numbers(const Reporter& report, const XMLElement* robot);

// ------------------------------------------------------------------ urdf_reader.cpp
/// The standard part of the description, read with urdfdom; line numbers from tinyxml2.
class UrdfReader {
 public:
  /// Parses `xml` with urdfdom (quietly: its complaints become the rejection's reason,
  /// at the line of the joint or link they name) and indexes `robot`'s <joint> and <link>
  /// elements.  Throws Rejection.
  UrdfReader(const Reporter& report, const XMLElement* robot, const std::string& xml);
  ~UrdfReader();
  UrdfReader(const UrdfReader&) = delete;
  UrdfReader& operator=(const UrdfReader&) = delete;

  std::string robot_name() const;
  /// The root link's mass properties (the body), in thesis axes.
  Inertial body_inertial() const;

  /// Follows leg `number`'s chain hip θ3 → θ1 → θ2 − θ1 → foot spring from `hip_joint`
  /// (named by `leg_element`), checks it against `leg.geometry`'s R1, R2, R6, R7 and `rho`,
  /// and fills the URDF's part of `leg`: the θ3 range, the hip's speed and torque, δ, the
  /// link inertials, the foot spring and its sphere.  Throws Rejection.
  LegJoints read_leg(LegNumber number, const XMLElement* leg_element, const std::string& hip_joint,
                     double rho, LegModel& leg) const;

  /// The <limit> of a joint `read_leg` has checked, and where it is written.
  struct Limit {
    double lower = 0.0, upper = 0.0;
    Blame blame;
  };
  Limit limit(const std::string& joint) const;
  /// The <origin> of a joint, and how messages name the joint.
  Blame origin(const std::string& joint) const;

 private:
  const XMLElement* joint_element(const std::string& name) const;
  const XMLElement* link_element(const std::string& name) const;
  /// The child `tag` of a joint's element (its <origin>, <limit>, <axis>), or the joint.
  const XMLElement* joint_child(const std::string& joint, const char* tag) const;
  [[noreturn]] void reject_urdf(const std::string& errors) const;
  const urdf::Joint& only_child_joint(const std::string& link, const std::string& want,
                                      int leg) const;
  void expect_type(const urdf::Joint& j, int type, const char* type_name) const;
  void expect_axis(const urdf::Joint& j, double x, double y, double z) const;
  void expect_no_rotation(const urdf::Joint& j) const;
  void expect_origin(const urdf::Joint& j, double x, double y, double z,
                     const std::string& formula, int leg) const;
  void expect_origin_hip(const urdf::Joint& hip, double rho, double delta) const;
  void expect_limits(const urdf::Joint& j) const;
  /// A passive joint's <limit effort velocity> (theta1, theta2, the foot spring).
  void check_passive_drive(const urdf::Joint& j) const;
  /// The <sphere> of a link's `n`-th <collision> (or the best element there is).
  const XMLElement* collision_sphere(const std::string& link, std::size_t n) const;
  Inertial read_inertial(const std::string& link) const;
  /// The rpy of a joint's <origin> as written (δ_i is its yaw, kept verbatim).
  std::array<double, 3> written_rpy(const std::string& joint) const;

  const Reporter& report_;
  std::shared_ptr<urdf::ModelInterface> urdf_;
  std::map<std::string, const XMLElement*> joint_elements_, link_elements_;
};

// ------------------------------------------------------------------ mechanism_reader.cpp
/// The <hexplorer:mechanism> extension element, read with tinyxml2.
class MechanismReader {
 public:
  MechanismReader(const Reporter& report, XMLElement* robot) : report_(report), robot_(robot) {}

  /// Finds the element (by its namespace URI), reads <body> and <gait> into `p.model`, and
  /// finds <leg_defaults> and the six <leg>s (`p.mechanism`, `p.defaults`,
  /// `p.leg_elements`).  Throws Rejection.
  void read_robot(Parsed& p);
  /// Reads leg `index`'s numbers (its own elements over <leg_defaults>) into
  /// `p.model.legs[index − 1]` and `p.rpr`; returns the name of its hip joint.  Throws
  /// Rejection.
  std::string read_leg(Parsed& p, LegNumber number);

 private:
  XMLElement* find_mechanism() const;
  /// Rejects attributes not in `allowed` (typos must not be silently ignored).
  void check_attributes(const XMLElement* e, const std::string& desc,
                        const std::vector<std::string>& allowed) const;
  /// Children of <leg_defaults> or <leg>, keyed "rpr", "screw L1", "screw L2", "hip", …
  std::map<std::string, const XMLElement*> leg_children(const XMLElement* parent,
                                                        const std::string& owner) const;
  /// A positive attribute of <body> or <gait>, within `range`.
  double positive_attr(const XMLElement* e, const std::string& desc, const char* name,
                       const NumberRange& range) const;

  const Reporter& report_;
  XMLElement* robot_;
  std::map<std::string, const XMLElement*> defaults_;
  std::set<std::string> hip_joints_;
};

// ------------------------------------------------------------------ validation.cpp
/// Assembles leg `number` at its home pose (the home joint coordinates, `geometry.home` and
/// its branch) and checks that what the leg can reach lies within the URDF's limits of its
/// modelling joints.  Throws Rejection.
void validate_leg(Parsed& p, LegNumber number, const UrdfReader& urdf, const Reporter& report);

// ------------------------------------------------------------------ robot_description.cpp
/// Parses `xml` into `doc` and reads the whole description; throws Rejection.
Parsed parse(const std::string& xml, const std::string& name, tinyxml2::XMLDocument& doc);

LoadError internal_error(const std::string& name, const char* what);

}  // namespace hexplorer::description::detail
