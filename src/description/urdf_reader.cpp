// The standard part of the robot description, read with urdfdom: the serial modelling chain
// of each leg (joints, origins, axes, limits) and the links' inertials
// (description_internal.hpp, `UrdfReader`).  tinyxml2's elements give the line numbers.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "description_internal.hpp"

namespace hexplorer::description::detail {
namespace {

constexpr double kPi = std::numbers::pi;

// The ranges of the numbers urdfdom reads and this file checks after their sign
// (docs/robot-description.md, "Number ranges").
constexpr NumberRange kMass{0.001, 50.0, false, "kg", "a link of a 9 kg walking robot"};
constexpr NumberRange kJointAngle{-kPi, kPi, false, "rad",
                                  "a joint limit beyond half a turn either way means none"};
constexpr NumberRange kHipEffort{0.0, 500.0, true, "N m", "a hip gearmotor's stall torque"};
constexpr NumberRange kHipSpeed{0.0, 10.0, true, "rad/s", "a hip gearmotor's no-load speed"};
constexpr NumberRange kPassiveEffort{0.0, 500.0, false, "N m", "a passive joint transmits no drive"};
constexpr NumberRange kPassiveSpeed{0.0, 100.0, false, "rad/s or m/s", "an envelope for simulators"};
constexpr NumberRange kTravel{0.0, 0.1, true, "m", "the foot spring's travel, about 1 cm (§2.1)"};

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

std::string fmt3(double a, double b, double c) {
  std::string s = "(";  // appended: GCC 12 at -O3 warns (-Wrestrict, a false positive) on "(" + …
  s += fmt(a);
  s += ", ";
  s += fmt(b);
  s += ", ";
  s += fmt(c);
  s += ')';
  return s;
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

}  // namespace

UrdfReader::UrdfReader(const Reporter& report, const XMLElement* robot, const std::string& xml)
    : report_(report) {
  for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const std::string tag = e->Name();
    if (tag == "joint") joint_elements_[name] = e;
    if (tag == "link") link_elements_[name] = e;
  }
  check_urdf_numbers(report_, robot);
  std::string errors;
  urdf_ = parse_urdf_quietly(xml, errors);
  if (!urdf_) reject_urdf(errors);
}

UrdfReader::~UrdfReader() = default;

std::string UrdfReader::robot_name() const { return urdf_->getName(); }

const XMLElement* UrdfReader::joint_element(const std::string& name) const {
  const auto it = joint_elements_.find(name);
  return it == joint_elements_.end() ? nullptr : it->second;
}

const XMLElement* UrdfReader::link_element(const std::string& name) const {
  const auto it = link_elements_.find(name);
  return it == link_elements_.end() ? nullptr : it->second;
}

const XMLElement* UrdfReader::joint_child(const std::string& joint, const char* tag) const {
  const XMLElement* j = joint_element(joint);
  if (!j) return nullptr;
  const XMLElement* c = j->FirstChildElement(tag);
  return c ? c : j;
}

void UrdfReader::reject_urdf(const std::string& errors) const {
  std::string reason = errors.empty() ? std::string("urdfdom could not build a model") : errors;
  // urdfdom names the offending joint or link in brackets: point at its line.
  for (auto b = reason.find('['); b != std::string::npos; b = reason.find('[', b + 1)) {
    const auto e = reason.find(']', b);
    if (e == std::string::npos) break;
    const std::string name = reason.substr(b + 1, e - b - 1);
    if (const XMLElement* j = joint_element(name)) report_.fail(j, "<joint " + name + ">", reason);
    if (const XMLElement* l = link_element(name)) report_.fail(l, "<link " + name + ">", reason);
  }
  report_.fail(0, "<robot>", "invalid URDF: " + reason);
}

UrdfReader::Limit UrdfReader::limit(const std::string& joint) const {
  const auto& lim = urdf_->getJoint(joint)->limits;
  return Limit{lim->lower, lim->upper, Blame{joint_child(joint, "limit"), "<joint " + joint + ">"}};
}

const urdf::Joint& UrdfReader::only_child_joint(const std::string& link, const std::string& want,
                                                int leg) const {
  const auto l = urdf_->getLink(link);
  std::vector<urdf::JointSharedPtr> moving;
  for (const auto& j : l->child_joints)
    if (j->type != urdf::Joint::FIXED) moving.push_back(j);
  if (moving.size() != 1)
    report_.fail(link_element(link), "<link " + link + ">",
                 "leg " + std::to_string(leg) + " expects exactly one moving child joint here (the " +
                     want + " joint), found " + std::to_string(moving.size()));
  return *moving.front();
}

void UrdfReader::expect_type(const urdf::Joint& j, int type, const char* type_name) const {
  if (j.type != type)
    report_.fail(joint_element(j.name), "<joint " + j.name + ">",
                 std::string("must be of type ") + type_name);
}

void UrdfReader::expect_axis(const urdf::Joint& j, double x, double y, double z) const {
  const urdf::Vector3& a = j.axis;
  const double n = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  if (!(n > 0.0) || std::abs(a.x / n - x) > kAngleTol || std::abs(a.y / n - y) > kAngleTol ||
      std::abs(a.z / n - z) > kAngleTol)
    report_.fail(joint_child(j.name, "axis"), "<joint " + j.name + ">",
                 "axis must be " + fmt3(x, y, z) + " (got " + fmt3(a.x, a.y, a.z) + ")");
}

void UrdfReader::expect_no_rotation(const urdf::Joint& j) const {
  double r = 0, pt = 0, y = 0;
  j.parent_to_joint_origin_transform.rotation.getRPY(r, pt, y);
  if (std::abs(r) > kAngleTol || std::abs(pt) > kAngleTol || std::abs(y) > kAngleTol)
    report_.fail(joint_child(j.name, "origin"), "<joint " + j.name + ">",
                 "origin rpy must be (0, 0, 0) (got " + fmt3(r, pt, y) + ")");
}

void UrdfReader::expect_origin(const urdf::Joint& j, double x, double y, double z,
                               const std::string& formula, int leg) const {
  const urdf::Vector3& o = j.parent_to_joint_origin_transform.position;
  if (!near3(o, x, y, z, kLengthTol))
    report_.fail(joint_child(j.name, "origin"), "<joint " + j.name + ">",
                 "origin xyz " + fmt3(o.x, o.y, o.z) + " disagrees with <rpr> of leg " +
                     std::to_string(leg) + ": expected " + formula + " = " + fmt3(x, y, z));
}

void UrdfReader::expect_origin_hip(const urdf::Joint& hip, double rho, double delta) const {
  const double x = rho * std::cos(delta), y = rho * std::sin(delta);
  const urdf::Vector3& o = hip.parent_to_joint_origin_transform.position;
  if (!near3(o, x, y, 0.0, kLengthTol))
    report_.fail(joint_child(hip.name, "origin"), "<joint " + hip.name + ">",
                 "origin xyz " + fmt3(o.x, o.y, o.z) +
                     " disagrees with rho of <body> and the origin's yaw δ = " + fmt(delta) +
                     ": expected rho (cos δ, sin δ, 0) = " + fmt3(x, y, 0.0));
}

void UrdfReader::expect_limits(const urdf::Joint& j) const {
  const auto& lim = j.limits;
  const std::string desc = "<joint " + j.name + ">";
  if (!lim) report_.fail(joint_element(j.name), desc, "missing <limit>");
  const XMLElement* le = joint_child(j.name, "limit");
  if (!(lim->lower < lim->upper))
    report_.fail(le, desc,
                 "limit lower must be less than upper (got lower " + fmt(lim->lower) +
                     ", upper " + fmt(lim->upper) + ")");
  if (j.type == urdf::Joint::REVOLUTE) {
    check_range(report_, le, desc, "limit lower", lim->lower, kJointAngle);
    check_range(report_, le, desc, "limit upper", lim->upper, kJointAngle);
  }
}

void UrdfReader::check_passive_drive(const urdf::Joint& j) const {
  const XMLElement* le = joint_child(j.name, "limit");
  const std::string desc = "<joint " + j.name + ">";
  check_range(report_, le, desc, "limit effort", j.limits->effort, kPassiveEffort);
  check_range(report_, le, desc, "limit velocity", j.limits->velocity, kPassiveSpeed);
}

Blame UrdfReader::origin(const std::string& joint) const {
  return Blame{joint_child(joint, "origin"), "<joint " + joint + ">"};
}

Inertial UrdfReader::read_inertial(const std::string& link) const {
  const auto l = urdf_->getLink(link);
  const std::string desc = "<link " + link + ">";
  const XMLElement* le = link_element(link);
  if (!l->inertial)
    report_.fail(le, desc, "no <inertial>: every body and leg link needs mass properties");
  const urdf::Inertial& in = *l->inertial;
  const XMLElement* ie = le ? le->FirstChildElement("inertial") : nullptr;
  const XMLElement* me = ie ? ie->FirstChildElement("mass") : nullptr;
  if (!(in.mass > 0.0))
    report_.fail(me ? me : le, desc, "mass must be positive (got " + fmt(in.mass) + ")");
  check_range(report_, me ? me : le, desc, "mass value", in.mass, kMass);
  Eigen::Matrix3d I_in;
  I_in << in.ixx, in.ixy, in.ixz,  //
      in.ixy, in.iyy, in.iyz,      //
      in.ixz, in.iyz, in.izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I_in);
  const Eigen::Vector3d ev = es.eigenvalues();
  const double tol = 1e-9 * std::max(1e-12, ev.cwiseAbs().maxCoeff());
  if (!(ev.minCoeff() > 0.0) || ev(2) > ev(0) + ev(1) + tol) {
    const XMLElement* te = ie ? ie->FirstChildElement("inertia") : nullptr;
    report_.fail(te ? te : le, desc,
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

const XMLElement* UrdfReader::collision_sphere(const std::string& link, std::size_t n) const {
  const XMLElement* le = link_element(link);
  std::size_t i = 0;
  for (const XMLElement* c = le ? le->FirstChildElement("collision") : nullptr; c;
       c = c->NextSiblingElement("collision"), ++i) {
    if (i != n) continue;
    const XMLElement* g = c->FirstChildElement("geometry");
    const XMLElement* s = g ? g->FirstChildElement("sphere") : nullptr;
    return s ? s : c;
  }
  return le;
}

Inertial UrdfReader::body_inertial() const { return read_inertial(urdf_->getRoot()->name); }

std::array<double, 3> UrdfReader::written_rpy(const std::string& joint) const {
  const XMLElement* o = joint_child(joint, "origin");
  const char* t = (o && std::string(o->Name()) == "origin") ? o->Attribute("rpy") : nullptr;
  if (!t) return {0.0, 0.0, 0.0};
  const auto v = parse_doubles(t);
  if (!v || v->size() != 3)
    report_.fail(o, "<joint " + joint + ">",
                 std::string("origin rpy must be three numbers (got \"") + t + "\")");
  return {(*v)[0], (*v)[1], (*v)[2]};
}

LegJoints UrdfReader::read_leg(LegNumber number, const XMLElement* leg_element,
                               const std::string& hip_name, double rho, LegModel& leg) const {
  const int index = number.value();
  LegGeometry& g = leg.geometry;
  LegJoints lj;
  const auto hip_ptr = urdf_->getJoint(hip_name);
  if (!hip_ptr)
    report_.fail(leg_element, "<leg> " + std::to_string(index),
                 "hip_joint \"" + hip_name + "\" is not a joint of this URDF");
  const urdf::Joint& hip = *hip_ptr;
  const std::string hd = "<joint " + hip_name + ">";
  const std::string root = urdf_->getRoot()->name;
  if (hip.parent_link_name != root)
    report_.fail(joint_child(hip_name, "parent"), hd,
                 "the hip's parent must be the root link \"" + root + "\" (got \"" +
                     hip.parent_link_name + "\")");
  expect_type(hip, urdf::Joint::REVOLUTE, "revolute");
  expect_axis(hip, 0, 0, 1);
  expect_limits(hip);
  if (!(hip.limits->effort > 0.0))
    report_.fail(joint_child(hip_name, "limit"), hd,
                 "limit effort (the hip's stall torque) must be positive (got " +
                     fmt(hip.limits->effort) + ")");
  if (!(hip.limits->velocity > 0.0))
    report_.fail(joint_child(hip_name, "limit"), hd,
                 "limit velocity (the hip's full-PWM speed) must be positive (got " +
                     fmt(hip.limits->velocity) + ")");
  check_range(report_, joint_child(hip_name, "limit"), hd, "limit effort", hip.limits->effort,
              kHipEffort);
  check_range(report_, joint_child(hip_name, "limit"), hd, "limit velocity",
              hip.limits->velocity, kHipSpeed);
  g.theta3_min = hip.limits->lower;
  g.theta3_max = hip.limits->upper;
  leg.hip.max_speed = hip.limits->velocity;
  leg.hip.max_force = hip.limits->effort;

  // δ_i: the yaw of the hip origin, the one place it is written.
  const auto rpy = written_rpy(hip_name);
  if (std::abs(rpy[0]) > kAngleTol || std::abs(rpy[1]) > kAngleTol)
    report_.fail(joint_child(hip_name, "origin"), hd,
                 "origin roll and pitch must be 0 (the hip axis is vertical; got " +
                     fmt3(rpy[0], rpy[1], rpy[2]) + ")");
  leg.delta = rpy[2];
  expect_origin_hip(hip, rho, leg.delta);

  lj.hip = hip_name;
  lj.hip_link = hip.child_link_name;
  leg.hip_link = read_inertial(lj.hip_link);

  const urdf::Joint& t1 = only_child_joint(lj.hip_link, "theta1", index);
  expect_type(t1, urdf::Joint::REVOLUTE, "revolute");
  expect_axis(t1, 0, -1, 0);
  expect_no_rotation(t1);
  expect_origin(t1, g.R7, 0.0, g.R6, "(R7, 0, R6)", index);
  expect_limits(t1);
  check_passive_drive(t1);
  lj.theta1 = t1.name;
  lj.thigh = t1.child_link_name;
  leg.thigh = read_inertial(lj.thigh);

  const urdf::Joint& t2 = only_child_joint(lj.thigh, "theta2", index);
  expect_type(t2, urdf::Joint::REVOLUTE, "revolute");
  expect_axis(t2, 0, -1, 0);
  expect_no_rotation(t2);
  expect_origin(t2, g.R1, 0.0, 0.0, "(R1, 0, 0)", index);
  expect_limits(t2);
  check_passive_drive(t2);
  lj.theta2 = t2.name;
  lj.shank = t2.child_link_name;
  leg.shank = read_inertial(lj.shank);

  const urdf::Joint& fs = only_child_joint(lj.shank, "foot spring", index);
  expect_type(fs, urdf::Joint::PRISMATIC, "prismatic");
  expect_axis(fs, 0, 0, -1);
  expect_no_rotation(fs);
  expect_origin(fs, 0.0, 0.0, -g.R2, "(0, 0, -R2)", index);
  expect_limits(fs);
  if (fs.limits->lower != 0.0)
    report_.fail(joint_child(fs.name, "limit"), "<joint " + fs.name + ">",
                 "limit lower must be 0 (the spring fully compressed; got " +
                     fmt(fs.limits->lower) + ")");
  check_range(report_, joint_child(fs.name, "limit"), "<joint " + fs.name + ">", "limit upper",
              fs.limits->upper, kTravel);
  check_passive_drive(fs);
  leg.foot.travel = fs.limits->upper;
  leg.foot.damping = fs.dynamics ? fs.dynamics->damping : 0.0;
  if (!(leg.foot.damping >= 0.0))
    report_.fail(joint_child(fs.name, "dynamics"), "<joint " + fs.name + ">",
                 "damping must not be negative (got " + fmt(leg.foot.damping) + ")");
  lj.foot = fs.name;
  lj.foot_link = fs.child_link_name;
  leg.foot_link = read_inertial(lj.foot_link);

  // The foot's contact sphere, centred on the kinematic foot point.
  const auto fl = urdf_->getLink(lj.foot_link);
  double radius = -1.0;
  std::size_t sphere_index = 0;
  for (std::size_t i = 0; i < fl->collision_array.size(); ++i) {
    const auto& c = fl->collision_array[i];
    if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
    if (!near3(c->origin.position, 0, 0, 0, kLengthTol)) continue;
    radius = std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius;
    sphere_index = i;
    break;
  }
  const std::string fd = "<link " + lj.foot_link + ">";
  if (!(radius > 0.0))
    report_.fail(link_element(lj.foot_link), fd,
                 "the foot needs a <collision> sphere of positive radius centred on the link origin");
  const XMLElement* se = collision_sphere(lj.foot_link, sphere_index);
  // The sphere's centre is the foot point R2 below the coupler (eqs. 4.12–4.14): a pad as
  // large as the strut would swallow the leg.
  if (!(radius < g.R2))
    report_.fail(se, fd, "sphere radius " + fmt(radius) + " m must be smaller than R2 = " +
                             fmt(g.R2) + " m of leg " + std::to_string(index) +
                             " (the foot strut it sits on)");
  leg.foot.radius = radius;
  return lj;
}

}  // namespace hexplorer::description::detail
