// The robot description (models/hexplorer.urdf) and its loader (hexplorer::description).
//
// The shipped model: every RobotModel field against the file's own extension numbers, the
// conventions (δ_i, ρ, axes), the encoder resolutions and the home pose.  Then one broken
// description per validation rule, asserting the message's file, line, element and
// reason.  Then write → reload round trips.
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/kinematics/kinematics.hpp"

namespace hexplorer {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kShipped = HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf";
const std::string kData = HEXPLORER_TEST_DATA_DIR;
constexpr double kPiD = 3.14159265358979323846;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string& shipped_text() {
  static const std::string text = read_text(kShipped);
  return text;
}

int line_of(const std::string& text, std::size_t pos) {
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

/// A copy of the shipped text with the first `from` after `anchor` replaced by `to`;
/// `line` is the line of the replacement.
struct Edit {
  std::string xml;
  int line = 0;
};
Edit edit(const std::string& anchor, const std::string& from, const std::string& to,
          const std::string& base = shipped_text()) {
  const auto a = base.find(anchor);
  EXPECT_NE(a, std::string::npos) << "anchor not found: " << anchor;
  const auto f = base.find(from, a == std::string::npos ? 0 : a);
  EXPECT_NE(f, std::string::npos) << "text not found: " << from;
  if (a == std::string::npos || f == std::string::npos) return {base, 0};
  Edit e;
  e.xml = base.substr(0, f) + to + base.substr(f + from.size());
  e.line = line_of(e.xml, f);
  return e;
}

/// Loads `xml` named "broken.urdf" and expects it rejected.
description::LoadError rejected(const std::string& xml) {
  const description::LoadResult r = description::load_robot_model_from_string(xml, "broken.urdf");
  EXPECT_FALSE(r.ok()) << "expected a rejection";
  EXPECT_EQ(r.error.file, "broken.urdf");
  return r.error;
}

// The <leg_defaults> attributes of the shipped file, read independently of the loader.
std::map<std::string, double> shipped_defaults() {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(shipped_text().c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, double> out;
  const tinyxml2::XMLElement* d = doc.RootElement()
                                      ->FirstChildElement("hexplorer:mechanism")
                                      ->FirstChildElement("leg_defaults");
  for (const tinyxml2::XMLElement* c = d->FirstChildElement(); c; c = c->NextSiblingElement()) {
    std::string prefix = c->Name();
    if (const char* n = c->Attribute("name")) prefix += std::string(".") + n;
    for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next())
      out[prefix + "." + a->Name()] = a->DoubleValue();
  }
  return out;
}

// The attributes of one element of the shipped file's <hexplorer:mechanism> (e.g. <body>),
// read independently of the loader.
std::map<std::string, double> shipped_mechanism(const char* element) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(shipped_text().c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, double> out;
  const tinyxml2::XMLElement* e =
      doc.RootElement()->FirstChildElement("hexplorer:mechanism")->FirstChildElement(element);
  EXPECT_NE(e, nullptr) << element;
  if (e == nullptr) return out;
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
    out[a->Name()] = a->DoubleValue();
  return out;
}

// One attribute of the shipped file's <body>, as written (for edits anchored on its text).
std::string shipped_body_text(const char* attribute) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(shipped_text().c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* b =
      doc.RootElement()->FirstChildElement("hexplorer:mechanism")->FirstChildElement("body");
  const char* v = b ? b->Attribute(attribute) : nullptr;
  EXPECT_NE(v, nullptr) << attribute;
  return v ? v : "";
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// The <inertial> of a link of the shipped file in URDF axes, read independently of the
// loader: "mass", "ixx" … "izz", and the origin as "X", "Y", "Z".
std::map<std::string, double> shipped_inertial(const std::string& link) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(shipped_text().c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, double> out;
  const tinyxml2::XMLElement* l = doc.RootElement()->FirstChildElement("link");
  while (l && link != l->Attribute("name")) l = l->NextSiblingElement("link");
  EXPECT_NE(l, nullptr) << "no link " << link;
  if (l == nullptr) return out;
  const tinyxml2::XMLElement* in = l->FirstChildElement("inertial");
  out["mass"] = in->FirstChildElement("mass")->DoubleAttribute("value");
  const tinyxml2::XMLElement* i = in->FirstChildElement("inertia");
  for (const char* k : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) out[k] = i->DoubleAttribute(k);
  std::istringstream xyz(in->FirstChildElement("origin")->Attribute("xyz"));
  xyz >> out["X"] >> out["Y"] >> out["Z"];
  return out;
}

// The <limit lower upper> of a joint of the shipped file, read independently of the loader.
std::pair<double, double> shipped_limit(const std::string& joint) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(shipped_text().c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* j = doc.RootElement()->FirstChildElement("joint");
  while (j && joint != j->Attribute("name")) j = j->NextSiblingElement("joint");
  EXPECT_NE(j, nullptr) << "no joint " << joint;
  if (j == nullptr) return {0.0, 0.0};
  const tinyxml2::XMLElement* l = j->FirstChildElement("limit");
  return {l->DoubleAttribute("lower"), l->DoubleAttribute("upper")};
}

/// The shipped model (an empty one, after a failed expectation, if it does not load).
const RobotModel& shipped() {
  static const description::LoadResult r = description::load_robot_model(kShipped);
  static const RobotModel empty{};
  EXPECT_TRUE(r.ok()) << r.error.message();
  return r.ok() ? *r.model : empty;
}

// ================================================================ the shipped model
TEST(RobotDescription, ShippedModelLoads) {
  const description::LoadResult r = description::load_robot_model(kShipped);
  ASSERT_TRUE(r.ok()) << r.error.message();
  const RobotModel& m = *r.model;
  EXPECT_EQ(m.name, "hexplorer");
  EXPECT_EQ(m.source, kShipped);
  const auto body = shipped_mechanism("body");
  EXPECT_DOUBLE_EQ(m.rho, body.at("rho"));
  EXPECT_DOUBLE_EQ(m.ring_radius, body.at("ring_radius"));
  EXPECT_DOUBLE_EQ(m.ring_separation, body.at("ring_separation"));
  EXPECT_GT(m.ring_radius, m.rho);  // the rings enclose the hip axes
  EXPECT_DOUBLE_EQ(m.u_max, 0.05);  // thesis §3.1.3: 5 cm/s
  const double body_mass = shipped_inertial("base_link").at("mass");
  EXPECT_DOUBLE_EQ(m.body.mass, body_mass);
  // ≈ 1 kg a leg incl. the two 0.12 kg screws.
  EXPECT_NEAR(m.total_mass(), body_mass + 6 * 0.99, 1e-9);
}

TEST(RobotDescription, EveryLegMatchesTheExtension) {
  const RobotModel& m = shipped();
  const auto d = shipped_defaults();
  for (LegSlot slot : kLegSlots) {
    SCOPED_TRACE("leg " + std::to_string(slot.number().value()));
    const LegModel& leg = m.legs[slot.index()];
    const LegGeometry& g = leg.geometry;
    EXPECT_EQ(leg.index, slot.number().value());
    EXPECT_DOUBLE_EQ(g.R1, d.at("rpr.R1"));
    EXPECT_DOUBLE_EQ(g.R2, d.at("rpr.R2"));
    EXPECT_DOUBLE_EQ(g.R3, d.at("rpr.R3"));
    EXPECT_DOUBLE_EQ(g.R4, d.at("rpr.R4"));
    EXPECT_DOUBLE_EQ(g.R5, d.at("rpr.R5"));
    EXPECT_DOUBLE_EQ(g.R6, d.at("rpr.R6"));
    EXPECT_DOUBLE_EQ(g.R7, d.at("rpr.R7"));
    EXPECT_DOUBLE_EQ(g.L1_min, d.at("screw.L1.min"));
    EXPECT_DOUBLE_EQ(g.L1_max, d.at("screw.L1.max"));
    EXPECT_DOUBLE_EQ(g.L2_min, d.at("screw.L2.min"));
    EXPECT_DOUBLE_EQ(g.L2_max, d.at("screw.L2.max"));
    // The nominal leg, the set the kinematics tests verify (tests/kinematics/leg_fixture.hpp,
    // docs/geometry.md). It replaces the SPEC §4 feasibility-study set, whose home pose sits
    // next to an assembly fold and which does not assemble across its joint box.
    EXPECT_DOUBLE_EQ(g.R1, 0.222);
    EXPECT_DOUBLE_EQ(g.R2, 0.276);
    EXPECT_DOUBLE_EQ(g.R3, 0.075);
    EXPECT_DOUBLE_EQ(g.R4, 0.157);
    EXPECT_DOUBLE_EQ(g.R5, 0.183);
    EXPECT_DOUBLE_EQ(g.R6, 0.053);
    EXPECT_DOUBLE_EQ(g.R7, -0.109);
    EXPECT_NEAR(g.L1_max - g.L1_min, 0.043, 1e-12);  // 39,000 counts × 0.0011 mm
    EXPECT_NEAR(g.L2_max - g.L2_min, 0.043, 1e-12);
    // Hip: ±30°, 60° range (§2.2.4).
    EXPECT_NEAR(g.theta3_min, -kPiD / 6, 1e-9);
    EXPECT_NEAR(g.theta3_max, kPiD / 6, 1e-9);
    // δ_i = −(i − 1)π/3: the sign is fixed by the thesis's Table 3.2 and eq. 3.4, see
    // include/hexplorer/gait/leg_numbering.hpp (the loader checks the hip origin is
    // ρ (cos δ_i, sin δ_i, 0)).
    EXPECT_NEAR(leg.delta, -slot.value() * kPiD / 3, 1e-9);
    // Encoders: 2048 counts/rev; 0.0011 mm/count on the screws, 0.0031 rad/count at the hip.
    EXPECT_NEAR(leg.screw1.counts_per_unit, 1.0 / (0.0011e-3), 1e-6);
    EXPECT_NEAR(leg.screw2.counts_per_unit, 1.0 / (0.0011e-3), 1e-6);
    EXPECT_NEAR(leg.hip.counts_per_unit, 1.0 / 0.0031, 1e-9);
    EXPECT_NEAR(leg.screw1.counts_per_unit, 1.0 / (d.at("screw.L1.mm_per_count") * 1e-3), 1e-6);
    EXPECT_EQ(leg.screw1.counts_per_motor_rev, 2048);
    EXPECT_EQ(leg.screw2.counts_per_motor_rev, 2048);
    EXPECT_EQ(leg.hip.counts_per_motor_rev, 2048);
    // The 60° hip range is ≈ 340 counts ("approximately 350", §2.2.4).
    EXPECT_NEAR((g.theta3_max - g.theta3_min) * leg.hip.counts_per_unit, 350.0, 15.0);
    EXPECT_NEAR((g.L1_max - g.L1_min) * leg.screw1.counts_per_unit, 39000.0, 100.0);
    EXPECT_FALSE(leg.screw1.back_drivable);
    EXPECT_FALSE(leg.screw2.back_drivable);
    EXPECT_FALSE(leg.hip.back_drivable);
    EXPECT_DOUBLE_EQ(leg.screw1.max_speed, d.at("screw.L1.max_speed"));
    EXPECT_DOUBLE_EQ(leg.screw1.max_force, d.at("screw.L1.max_force"));
    EXPECT_DOUBLE_EQ(leg.screw2.max_speed, d.at("screw.L2.max_speed"));
    EXPECT_DOUBLE_EQ(leg.hip.backlash, d.at("hip.backlash"));
    EXPECT_DOUBLE_EQ(leg.hip.max_speed, 0.8);   // URDF <limit velocity>
    EXPECT_DOUBLE_EQ(leg.hip.max_force, 15.0);  // URDF <limit effort>
    EXPECT_DOUBLE_EQ(leg.foot.stiffness, d.at("foot.stiffness"));
    EXPECT_DOUBLE_EQ(leg.foot.preload, d.at("foot.preload"));
    EXPECT_DOUBLE_EQ(leg.foot.travel, 0.01);   // ≈ 1 cm (§2.1, Fig. 2.5)
    EXPECT_DOUBLE_EQ(leg.foot.radius, 0.015);
    EXPECT_DOUBLE_EQ(leg.foot.damping, 20.0);
    // Home: screws at their under-travel switches, hip at its over-travel limit.
    EXPECT_EQ(leg.home_L1, g.L1_min);
    EXPECT_EQ(leg.home_L2, g.L2_min);
    EXPECT_EQ(leg.home_theta3, g.theta3_max);
    // About 1 kg a leg with the screws (they are in the hip link and the shank).
    const double leg_mass = leg.hip_link.mass + leg.thigh.mass + leg.shank.mass +
                            leg.foot_link.mass;
    EXPECT_NEAR(leg_mass, 1.0, 0.05);
  }
}

TEST(RobotDescription, LeadScrewsAreInTheHipLinkAndShankInertials) {
  // Each link: its own part (the numbers of docs/robot-description.md, "Masses") plus half
  // of each 0.12 kg screw as a point mass at the screw's end, by the parallel-axis theorem,
  // in URDF axes (the leg plane's (v, w) is URDF (X, Z)).
  const auto compose = [](double m, const Eigen::Vector3d& com, const Eigen::Matrix3d& I,
                          const std::array<Eigen::Vector3d, 2>& points) {
    const double mp = 0.06;
    const auto shift = [](double mass, const Eigen::Vector3d& r) {
      return Eigen::Matrix3d(mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
    };
    double M = m;
    Eigen::Vector3d c = com;
    Eigen::Matrix3d J = I;
    for (const Eigen::Vector3d& p : points) {
      const double M2 = M + mp;
      const Eigen::Vector3d c2 = (M * c + mp * p) / M2;
      J = J + shift(M, c - c2) + shift(mp, p - c2);
      M = M2, c = c2;
    }
    return std::tuple<double, Eigen::Vector3d, Eigen::Matrix3d>{M, c, J};
  };
  const auto expect_inertial = [](const std::string& link, double m, const Eigen::Vector3d& c,
                                  const Eigen::Matrix3d& I) {
    SCOPED_TRACE(link);
    const auto f = shipped_inertial(link);
    EXPECT_NEAR(f.at("mass"), m, 1e-15);
    EXPECT_NEAR(f.at("X"), c.x(), 1e-15);
    EXPECT_NEAR(f.at("Y"), c.y(), 1e-15);
    EXPECT_NEAR(f.at("Z"), c.z(), 1e-15);
    EXPECT_NEAR(f.at("ixx"), I(0, 0), 1e-15);
    EXPECT_NEAR(f.at("ixy"), I(0, 1), 1e-15);
    EXPECT_NEAR(f.at("ixz"), I(0, 2), 1e-15);
    EXPECT_NEAR(f.at("iyy"), I(1, 1), 1e-15);
    EXPECT_NEAR(f.at("iyz"), I(1, 2), 1e-15);
    EXPECT_NEAR(f.at("izz"), I(2, 2), 1e-15);
  };
  const auto d = shipped_defaults();
  const double R3 = d.at("rpr.R3"), R4 = d.at("rpr.R4"), R5 = d.at("rpr.R5");
  Eigen::Matrix3d bracket, strut;
  bracket << 0.0002278, 0, 0.0002748, 0, 0.002069, 0, 0.0002748, 0, 0.00185;
  strut << 0.002613, 0, 0, 0, 0.003095, 0, 0, 0, 0.0004932;
  // hip link: the 0.25 kg bracket, screw 1's end at f = (R3, 0), screw 2's at h = (R4, 0).
  const auto [mh, ch, Ih] = compose(0.25, Eigen::Vector3d(0.04016, 0, 0.0195), bracket,
                                    {Eigen::Vector3d(R3, 0, 0), Eigen::Vector3d(R4, 0, 0)});
  // shank: the 0.30 kg coupler and strut, the screws' other ends at c, e = ∓R5/2 along X.
  const auto [ms, cs, Is] = compose(0.3, Eigen::Vector3d(0, 0, -0.0843), strut,
                                    {Eigen::Vector3d(-0.5 * R5, 0, 0), Eigen::Vector3d(0.5 * R5, 0, 0)});
  for (int i = 1; i <= kNumLegs; ++i) {
    expect_inertial("leg" + std::to_string(i) + "_hip_link", mh, ch, Ih);
    expect_inertial("leg" + std::to_string(i) + "_shank", ms, cs, Is);
  }
  EXPECT_DOUBLE_EQ(mh, 0.37);
  EXPECT_DOUBLE_EQ(ms, 0.42);
}

TEST(RobotDescription, InertialsAreInThesisAxes) {
  // URDF (X, Y, Z) → thesis (x, y, z) = (X, Z, −Y).
  const LegModel& leg = shipped().legs[0];
  // hip link: URDF com (0.0648, 0, 0.0132), ixz = 0.000395, iyy 0.00277, izz 0.00252.
  const auto h = shipped_inertial("leg1_hip_link");
  ASSERT_NE(h.at("Z"), 0.0);    // the mapping is visible only off the X axis …
  ASSERT_NE(h.at("ixz"), 0.0);  // … and with a product of inertia
  EXPECT_NEAR(leg.hip_link.com.x(), h.at("X"), 1e-12);
  EXPECT_NEAR(leg.hip_link.com.y(), h.at("Z"), 1e-12);
  EXPECT_NEAR(leg.hip_link.com.z(), -h.at("Y"), 1e-12);
  EXPECT_NEAR(leg.hip_link.inertia(1, 1), h.at("izz"), 1e-12);  // about y (up) = URDF Z
  EXPECT_NEAR(leg.hip_link.inertia(2, 2), h.at("iyy"), 1e-12);  // about z = URDF −Y
  EXPECT_NEAR(leg.hip_link.inertia(0, 1), h.at("ixz"), 1e-12);  // xy = URDF XZ
  EXPECT_NEAR(leg.hip_link.inertia(1, 0), h.at("ixz"), 1e-12);
  // shank: its mass is below the coupler (URDF −Z → thesis −y).
  const auto s = shipped_inertial("leg1_shank");
  ASSERT_LT(s.at("Z"), 0.0);
  EXPECT_NEAR(leg.shank.com.y(), s.at("Z"), 1e-12);
  // body: the rings' axis is URDF Z = thesis y.
  const auto bf = shipped_inertial("base_link");
  const Inertial& b = shipped().body;
  EXPECT_NEAR(b.inertia(1, 1), bf.at("izz"), 1e-12);
  EXPECT_NEAR(b.inertia(0, 0), bf.at("ixx"), 1e-12);
  EXPECT_NEAR(b.inertia(2, 2), bf.at("iyy"), 1e-12);
  EXPECT_GT(b.inertia(1, 1), b.inertia(0, 0));  // a flat body: largest about its axis
}

TEST(RobotDescription, HomePoseMatchesAssembleAndForwardKinematics) {
  for (const LegModel& leg : shipped().legs) {
    SCOPED_TRACE("leg " + std::to_string(leg.index));
    const LegGeometry& g = leg.geometry;
    // A fresh assembly of the same numbers gives the stored home pose …
    LegGeometry fresh = g;
    fresh.home = {};
    ASSERT_TRUE(assemble_home(fresh));
    EXPECT_NEAR(fresh.home.vc, g.home.vc, 1e-12);
    EXPECT_NEAR(fresh.home.ve, g.home.ve, 1e-12);
    EXPECT_NEAR(fresh.home.wc, g.home.wc, 1e-12);
    EXPECT_NEAR(fresh.home.we, g.home.we, 1e-12);
    // … and so does assembling at the home lengths.
    NaturalCoords n;
    ASSERT_TRUE(assemble(g, g.L1_min, g.L2_min, n));
    EXPECT_NEAR(n.vc, g.home.vc, 1e-12);
    EXPECT_NEAR(n.ve, g.home.ve, 1e-12);
    EXPECT_NEAR(n.wc, g.home.wc, 1e-12);
    EXPECT_NEAR(n.we, g.home.we, 1e-12);
    // The stored home satisfies the closure (eq. 4.6) at (L1_min, L2_min).
    const Eigen::Vector4d phi = natural_constraints(g, g.home, g.L1_min, g.L2_min);
    EXPECT_LT(phi.cwiseAbs().maxCoeff(), 1e-12);
    // The cold start solves at once (§4.1.1) and the foot agrees with eqs. 4.12–4.14.
    LegKinematicState s;
    reset_to_home(g, s);
    const FkResult r =
        forward_kinematics(g, JointCoords{leg.home_L1, leg.home_L2, leg.home_theta3}, s);
    ASSERT_TRUE(r.converged());
    EXPECT_LE(r.iterations, 1);
    const ModellingCoords q = modelling_from_natural(g, s.natural, leg.home_theta3);
    const Eigen::Vector3d p = foot_from_modelling(g, q);
    EXPECT_NEAR((p - s.p_LegFoot).norm(), 0.0, 1e-9);
    // The home pose is the lowest point of the nominal geometry, y ≈ −0.258 m
    // (docs/geometry.md, vertical workspace).
    EXPECT_NEAR(s.p_LegFoot.y(), -0.2584, 1e-3);
    // Screw lengths of the assembled pose are the home lengths.
    const JointCoords j = joint_from_natural(g, g.home, 0.0);
    EXPECT_NEAR(j.L1, g.L1_min, 1e-9);
    EXPECT_NEAR(j.L2, g.L2_min, 1e-9);
  }
}

TEST(RobotDescription, ShippedJointBoxStaysWithinTheModellingJointLimits) {
  // The reported ranges, against the file's limits and against an independent 2 mm grid of
  // the joint box assembled pose by pose on the leg's branch.
  for (const LegModel& leg : shipped().legs) {
    SCOPED_TRACE("leg " + std::to_string(leg.index));
    const LegGeometry& g = leg.geometry;
    const std::optional<description::ModellingJointRanges> r = description::modelling_joint_ranges(g);
    ASSERT_TRUE(r.has_value());
    const std::string i = std::to_string(leg.index);
    const auto [t1_lower, t1_upper] = shipped_limit("leg" + i + "_theta1");
    const auto [t2_lower, t2_upper] = shipped_limit("leg" + i + "_theta2");
    EXPECT_GE(r->theta1_min.value, t1_lower);
    EXPECT_LE(r->theta1_max.value, t1_upper);
    EXPECT_GE(r->theta2_rel_min.value, t2_lower);
    EXPECT_LE(r->theta2_rel_max.value, t2_upper);
    // The nominal leg's ranges (docs/robot-description.md): each extreme at a corner.
    EXPECT_NEAR(r->theta1_min.value, -0.1604, 1e-4);
    EXPECT_NEAR(r->theta1_max.value, 0.1321, 1e-4);
    EXPECT_NEAR(r->theta2_rel_min.value, -0.3880, 1e-4);
    EXPECT_NEAR(r->theta2_rel_max.value, 0.2586, 1e-4);
    EXPECT_EQ(r->theta2_rel_min.L1, g.L1_max);
    EXPECT_EQ(r->theta2_rel_min.L2, g.L2_min);
    EXPECT_EQ(r->theta1_max.L1, g.L1_max);
    EXPECT_EQ(r->theta1_max.L2, g.L2_max);
    // The closest approach: θ2 − θ1 to its lower limit.
    EXPECT_NEAR(r->theta2_rel_min.value - t2_lower, -0.3880 - t2_lower, 1e-4);
    const auto angles = [&](double L1, double L2) {
      NaturalCoords n;
      EXPECT_TRUE(assemble(g, L1, L2, n)) << L1 << ", " << L2;
      const ModellingCoords q = modelling_from_natural(g, n, 0.0);
      return std::pair<double, double>{q.theta1, q.theta2 - q.theta1};
    };
    // Each extreme is the value at its pose …
    EXPECT_NEAR(angles(r->theta2_rel_min.L1, r->theta2_rel_min.L2).second, r->theta2_rel_min.value, 1e-9);
    EXPECT_NEAR(angles(r->theta1_max.L1, r->theta1_max.L2).first, r->theta1_max.value, 1e-9);
    // … and no pose of the box goes beyond it.
    for (int a = 0; a <= 20; ++a) {
      for (int b = 0; b <= 20; ++b) {
        const double L1 = g.L1_min + (g.L1_max - g.L1_min) * a / 20.0;
        const double L2 = g.L2_min + (g.L2_max - g.L2_min) * b / 20.0;
        const auto [t1, t21] = angles(L1, L2);
        EXPECT_GE(t1, r->theta1_min.value - 1e-9);
        EXPECT_LE(t1, r->theta1_max.value + 1e-9);
        EXPECT_GE(t21, r->theta2_rel_min.value - 1e-9);
        EXPECT_LE(t21, r->theta2_rel_max.value + 1e-9);
      }
    }
  }
}

TEST(RobotDescription, ModellingJointRangesFindAnExtremeInsideAnEdge) {
  // A leg (not Hexplorer's) whose θ2 − θ1 peaks inside the edge L1 = L1_min: the reported
  // maximum is no lower than a 1 µm walk along that edge finds, and sits where it does.
  LegGeometry g;
  g.R1 = 0.158, g.R2 = 0.276, g.R3 = -0.021, g.R4 = 0.219, g.R5 = 0.228, g.R6 = 0.019, g.R7 = -0.003;
  g.L1_min = 0.076, g.L1_max = 0.116, g.L2_min = 0.061, g.L2_max = 0.117;
  g.theta3_min = -0.5, g.theta3_max = 0.5;
  ASSERT_TRUE(assemble_home(g));
  const std::optional<description::ModellingJointRanges> r = description::modelling_joint_ranges(g);
  ASSERT_TRUE(r.has_value());
  NaturalCoords x = g.home;
  FkOptions o;
  o.max_iterations = 20;
  o.tolerance = 1e-14;
  double best = -1e9, best_L2 = 0.0;
  const int n = 56000;
  for (int k = 0; k <= n; ++k) {
    const double L2 = g.L2_min + (g.L2_max - g.L2_min) * k / n;
    ASSERT_TRUE(solve_natural(g, g.L1_min, L2, x, o).converged());
    const ModellingCoords q = modelling_from_natural(g, x, 0.0);
    if (q.theta2 - q.theta1 > best) best = q.theta2 - q.theta1, best_L2 = L2;
  }
  ASSERT_GT(best_L2, g.L2_min + 0.01);  // well inside the edge
  ASSERT_LT(best_L2, g.L2_max - 0.001);
  EXPECT_EQ(r->theta2_rel_max.L1, g.L1_min);
  EXPECT_NEAR(r->theta2_rel_max.L2, best_L2, 2e-6);
  EXPECT_GE(r->theta2_rel_max.value, best - 1e-13);
  EXPECT_LE(r->theta2_rel_max.value, best + 1e-10);
}

// ================================================================ rejections
TEST(RobotDescription, ErrorMessageFormat) {
  const description::LoadError e{"models/x.urdf", 42, "<rpr> of leg 3", "R2 must be positive (got -0.1)"};
  EXPECT_EQ(e.message(), "models/x.urdf:42: <rpr> of leg 3: R2 must be positive (got -0.1)");
  const description::LoadError no_line{"a.urdf", 0, "", "cannot open the file"};
  EXPECT_EQ(no_line.message(), "a.urdf: cannot open the file");
}

TEST(RobotDescription, RejectsMissingFile) {
  const description::LoadResult r = description::load_robot_model(kData + "/does_not_exist.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error.message(), HasSubstr("does_not_exist.urdf: cannot open the file"));
}

TEST(RobotDescription, RejectsMalformedXml) {
  const std::string path = kData + "/malformed.urdf";
  const description::LoadResult r = description::load_robot_model(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.file, path);
  EXPECT_EQ(r.error.line, 4);  // <link name="body"> is closed by </joint>
  EXPECT_THAT(r.error.reason, HasSubstr("malformed XML"));
  EXPECT_THAT(r.error.message(), StartsWith(path + ":4: malformed XML"));
}

TEST(RobotDescription, RejectsMissingMechanismElement) {
  const std::string path = kData + "/no_mechanism.urdf";
  const description::LoadResult r = description::load_robot_model(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.line, 2);
  EXPECT_EQ(r.error.element, "<robot>");
  EXPECT_THAT(r.error.reason, HasSubstr("no <hexplorer:mechanism"));
}

TEST(RobotDescription, RejectsAMechanismInAnotherNamespace) {
  const Edit e = edit("<hexplorer:mechanism xmlns", "https://hexplorer.dev/urdf", "https://example.com");
  const description::LoadError err = rejected(e.xml);
  EXPECT_THAT(err.reason, HasSubstr("no <hexplorer:mechanism"));
}

TEST(RobotDescription, RejectsMissingLeg) {
  const Edit e = edit("<leg index=\"5\"", "<leg index=\"5\" hip_joint=\"leg5_hip\"/>", "");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.element, "<hexplorer:mechanism>");
  EXPECT_EQ(err.line, line_of(e.xml, e.xml.find("<hexplorer:mechanism xmlns")));
  EXPECT_EQ(err.reason, "missing <leg index=\"5\">");
}

TEST(RobotDescription, RejectsDuplicateLegIndex) {
  const Edit e = edit("<leg index=\"6\"", "index=\"6\"", "index=\"2\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<leg> 2");
  EXPECT_THAT(err.reason, HasSubstr("duplicate leg index 2 (first defined on line"));
}

TEST(RobotDescription, RejectsLegIndexOutOfRange) {
  const Edit e = edit("<leg index=\"6\"", "index=\"6\"", "index=\"7\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_THAT(err.reason, HasSubstr("index must be an integer 1..6 (got \"7\")"));
}

TEST(RobotDescription, RejectsMissingHipJoint) {
  const Edit e = edit("<leg index=\"3\"", "hip_joint=\"leg3_hip\"", "hip_joint=\"leg3_hipp\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.message(), "broken.urdf:" + std::to_string(e.line) +
                               ": <leg> 3: hip_joint \"leg3_hipp\" is not a joint of this URDF");
}

TEST(RobotDescription, RejectsTwoLegsOnOneHip) {
  const Edit e = edit("<leg index=\"4\"", "hip_joint=\"leg4_hip\"", "hip_joint=\"leg1_hip\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_THAT(err.reason, HasSubstr("already used by another leg"));
}

TEST(RobotDescription, RejectsNonPositiveLength) {
  // A per-leg override, as calibration writes them.
  const Edit e = edit("<leg index=\"3\"", "<leg index=\"3\" hip_joint=\"leg3_hip\"/>",
                      "<leg index=\"3\" hip_joint=\"leg3_hip\"><rpr R2=\"-0.1\"/></leg>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.message(), "broken.urdf:" + std::to_string(e.line) +
                               ": <rpr> of leg 3: R2 must be positive (got -0.1)");
}

TEST(RobotDescription, RejectsZeroLengthInDefaults) {
  const Edit e = edit("<leg_defaults>", "R5=\"0.183\"", "R5=\"0\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<rpr> of <leg_defaults> (used by leg 1)");
  EXPECT_EQ(err.reason, "R5 must be positive (got 0)");
}

TEST(RobotDescription, RejectsANumberThatIsNot) {
  const Edit e = edit("<leg_defaults>", "R3=\"0.075\"", "R3=\"0.075m\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.reason, "R3 is not a number (got \"0.075m\")");
}

TEST(RobotDescription, RejectsScrewLimitsOutOfOrder) {
  const Edit e = edit("<leg index=\"2\"", "<leg index=\"2\" hip_joint=\"leg2_hip\"/>",
                      "<leg index=\"2\" hip_joint=\"leg2_hip\"><screw name=\"L1\" min=\"0.11\"/></leg>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.message(), "broken.urdf:" + std::to_string(e.line) +
                               ": <screw name=\"L1\"> of leg 2: min must be less than max "
                               "(got min 0.11, max 0.102)");
}

TEST(RobotDescription, RejectsEqualScrewLimits) {
  const Edit e = edit("<screw name=\"L2\"", "max=\"0.091\"", "max=\"0.048\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<screw name=\"L2\"> of <leg_defaults> (used by leg 1)");
  EXPECT_THAT(err.reason, HasSubstr("min must be less than max"));
}

TEST(RobotDescription, RejectsHipLimitsOutOfOrder) {
  const Edit e = edit("<joint name=\"leg4_hip\"", "lower=\"-0.5235987756\"", "lower=\"0.6\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<joint leg4_hip>");
  EXPECT_EQ(err.reason,
            "limit lower must be less than upper (got lower 0.6, upper 0.5235987756)");
}

TEST(RobotDescription, RejectsMechanismThatCannotAssembleAtHome) {
  // h moved far out: screw 2 at L2_min cannot reach the coupler.
  const Edit e = edit("<leg index=\"1\"", "<leg index=\"1\" hip_joint=\"leg1_hip\"/>",
                      "<leg index=\"1\" hip_joint=\"leg1_hip\"><rpr R4=\"0.6\"/></leg>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<rpr> of leg 1");
  EXPECT_THAT(err.reason,
              HasSubstr("cannot assemble at its home pose (L1 = 0.059, L2 = 0.048)"));
}

TEST(RobotDescription, RejectsThetaOriginDisagreeingWithExtension) {
  const Edit e = edit("<joint name=\"leg3_theta1\"", "xyz=\"-0.109 0 0.053\"",
                      "xyz=\"-0.109 0 0.06\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.message(), "broken.urdf:" + std::to_string(e.line) +
                               ": <joint leg3_theta1>: origin xyz (-0.109, 0, 0.06) disagrees "
                               "with <rpr> of leg 3: expected (R7, 0, R6) = (-0.109, 0, 0.053)");
}

TEST(RobotDescription, RejectsExtensionDisagreeingWithThetaOrigin) {
  // Calibration changed R1 of leg 5 but not the URDF: the θ2 joint origin now disagrees.
  const Edit e = edit("<leg index=\"5\"", "<leg index=\"5\" hip_joint=\"leg5_hip\"/>",
                      "<leg index=\"5\" hip_joint=\"leg5_hip\"><rpr R1=\"0.225\"/></leg>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.element, "<joint leg5_theta2>");
  EXPECT_EQ(err.line, line_of(e.xml, e.xml.find("<origin", e.xml.find("name=\"leg5_theta2\""))));
  EXPECT_THAT(err.reason, HasSubstr("expected (R1, 0, 0) = (0.225, 0, 0)"));
}

TEST(RobotDescription, RejectsFootOriginDisagreeingWithR2) {
  const Edit e = edit("<joint name=\"leg6_foot_spring\"", "xyz=\"0 0 -0.276\"", "xyz=\"0 0 -0.27\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<joint leg6_foot_spring>");
  EXPECT_THAT(err.reason, HasSubstr("expected (0, 0, -R2) = (0, 0, -0.276)"));
}

TEST(RobotDescription, RejectsHipOriginDisagreeingWithRho) {
  // Leg 1 (δ_1 = 0) sits at ρ (1, 0, 0), the shipped file's own ρ;
  // move it 2 cm inward.
  const std::string rho = shipped_body_text("rho");
  const Edit e = edit("<joint name=\"leg1_hip\"", "xyz=\"" + rho + " 0 0\"",
                      "xyz=\"" + number_text(std::stod(rho) - 0.02) + " 0 0\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<joint leg1_hip>");
  EXPECT_THAT(err.reason, HasSubstr("disagrees with rho of <body>"));
}

TEST(RobotDescription, RejectsWrongJointAxis) {
  const Edit e = edit("<joint name=\"leg2_theta2\"", "xyz=\"0 -1 0\"", "xyz=\"0 1 0\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.reason, "axis must be (0, -1, 0) (got (0, 1, 0))");
}

TEST(RobotDescription, RejectsNegativeMass) {
  const Edit e = edit("<link name=\"leg2_shank\"", "<mass value=\"0.42\"/>", "<mass value=\"-0.42\"/>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.message(), "broken.urdf:" + std::to_string(e.line) +
                               ": <link leg2_shank>: mass must be positive (got -0.42)");
}

TEST(RobotDescription, RejectsUnphysicalInertia) {
  const Edit e = edit("<link name=\"leg1_thigh\"", "izz=\"0.0003722\"", "izz=\"0.01\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<link leg1_thigh>");
  EXPECT_THAT(err.reason, HasSubstr("inertia is not physical"));
}

TEST(RobotDescription, RejectsUnknownAttribute) {
  const Edit e = edit("<screw name=\"L1\"", "mm_per_count=", "mm_per_cont=");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, line_of(e.xml, e.xml.find("<screw name=\"L1\"")));
  EXPECT_EQ(err.element, "<screw name=\"L1\"> of <leg_defaults>");
  EXPECT_THAT(err.reason, StartsWith("unknown attribute 'mm_per_cont' (allowed: name, min, max, "
                                     "mm_per_count,"));
}

TEST(RobotDescription, RejectsUnknownAttributeOnALeg) {
  const Edit e = edit("<leg index=\"4\"", "<leg index=\"4\" hip_joint=\"leg4_hip\"/>",
                      "<leg index=\"4\" hip_joint=\"leg4_hip\"><rpr R8=\"0.1\"/></leg>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.message(), "broken.urdf:" + std::to_string(e.line) +
                               ": <rpr> of leg 4: unknown attribute 'R8' (allowed: R1, R2, R3, "
                               "R4, R5, R6, R7)");
}

TEST(RobotDescription, RejectsUnknownElement) {
  const Edit e = edit("<leg_defaults>", "<encoder counts_per_rev=\"2048\"/>",
                      "<encoders counts_per_rev=\"2048\"/>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<encoders> of <leg_defaults>");
  EXPECT_THAT(err.reason, HasSubstr("unknown element"));
}

TEST(RobotDescription, RejectsMissingAttribute) {
  // No default and no override: nothing is silently defaulted.
  const Edit e = edit("<leg_defaults>", " preload=\"5\"", "");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.element, "<foot> of leg 1");
  EXPECT_EQ(err.line, line_of(e.xml, e.xml.find("<leg index=\"1\"")));
  EXPECT_THAT(err.reason, HasSubstr("missing attribute preload"));
}

TEST(RobotDescription, RejectsBadBoolean) {
  const Edit e = edit("<hip rad_per_count", "back_drivable=\"false\"", "back_drivable=\"no\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.reason, "back_drivable must be true or false (got \"no\")");
}

TEST(RobotDescription, RejectsRingsInsideTheHipAxes) {
  // The rings (the shipped file's ring_radius) shrunk to 1 cm inside its ρ.
  const std::string rho = shipped_body_text("rho");
  const Edit e = edit("<body rho", "ring_radius=\"" + shipped_body_text("ring_radius") + "\"",
                      "ring_radius=\"" + number_text(std::stod(rho) - 0.01) + "\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<body>");
  EXPECT_THAT(err.reason, HasSubstr("must exceed rho"));
}

TEST(RobotDescription, ReportsUrdfdomErrorsWithTheirElement) {
  // A revolute joint without <limit>: urdfdom itself refuses it.
  const Edit e = edit("<joint name=\"leg2_theta1\"",
                      "<limit lower=\"-0.6\" upper=\"0.2\" effort=\"0\" velocity=\"10\"/>", "");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.element, "<joint leg2_theta1>");
  EXPECT_EQ(err.line, line_of(e.xml, e.xml.find("<joint name=\"leg2_theta1\"")));
  EXPECT_THAT(err.reason, HasSubstr("does not specify limits"));
}

TEST(RobotDescription, RejectsHomePoseOutsidePassiveJointLimits) {
  const Edit e = edit("<joint name=\"leg3_theta1\"", "lower=\"-0.6\"", "lower=\"-0.1\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<joint leg3_theta1>");
  // The home pose has θ1 ≈ −0.16 rad, now below the lower limit.
  EXPECT_THAT(err.reason, HasSubstr("the home pose has θ1 = "));
}

TEST(RobotDescription, RejectsAJointBoxLeavingTheCouplerJointLimit) {
  // θ2 − θ1 reaches −0.388 rad at full L1, short L2: a lower limit of −0.38 admits the home
  // pose but not the whole box.
  const Edit e = edit("<joint name=\"leg3_theta2\"", "lower=\"-0.6\"", "lower=\"-0.38\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<joint leg3_theta2>");
  EXPECT_THAT(err.reason, StartsWith("θ2 − θ1 reaches -0.388"));
  EXPECT_THAT(err.reason, HasSubstr(" rad at L1 = 0.102, L2 = 0.048 m, below the lower limit -0.38 by 0.008"));
  EXPECT_THAT(err.reason, HasSubstr("the joint box L1 ∈ [0.059, 0.102], L2 ∈ [0.048, 0.091] must stay "
                                    "within the joint limits [-0.38, 0.8]"));
}

TEST(RobotDescription, RejectsALegWhoseJointBoxLeavesTheThighJointLimit) {
  // Leg 4's screw 2 made 3 cm longer: θ1 reaches 0.209 rad at the far corner, past 0.2.
  const Edit e = edit("<leg index=\"4\"", "<leg index=\"4\" hip_joint=\"leg4_hip\"/>",
                      "<leg index=\"4\" hip_joint=\"leg4_hip\"><screw name=\"L2\" max=\"0.121\"/></leg>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.element, "<joint leg4_theta1>");
  EXPECT_EQ(err.line, line_of(e.xml, e.xml.find("<limit", e.xml.find("name=\"leg4_theta1\""))));
  EXPECT_THAT(err.reason, StartsWith("θ1 reaches 0.209"));
  EXPECT_THAT(err.reason, HasSubstr(" rad at L1 = 0.102, L2 = 0.121 m, above the upper limit 0.2 by 0.009"));
  EXPECT_THAT(err.reason, HasSubstr("L2 ∈ [0.048, 0.121]"));
}

TEST(RobotDescription, RejectsAScrewMass) {
  // The screws' masses are in the link inertials: a mass on <screw> would count them twice
  // (or not at all), so it is refused with where they belong.
  const Edit e = edit("<screw name=\"L2\"", "backlash=\"0\"", "backlash=\"0\" mass=\"0.12\"");
  const description::LoadError err = rejected(e.xml);
  // tinyxml2 knows the line an element starts on, not its attribute's.
  EXPECT_EQ(err.line, line_of(e.xml, e.xml.find("<screw name=\"L2\"")));
  EXPECT_EQ(err.element, "<screw name=\"L2\"> of <leg_defaults>");
  EXPECT_THAT(err.reason, StartsWith("a screw has no mass attribute: its mass belongs in the URDF "
                                     "link inertials"));
}

// ================================================================ writing
TEST(RobotDescription, WriteUnchangedModelReproducesIt) {
  const description::WriteResult w = description::write_robot_model(shipped(), shipped_text(), "out.urdf");
  ASSERT_TRUE(w.ok()) << w.error.message();
  const description::LoadResult r = description::load_robot_model_from_string(*w.xml, "out.urdf");
  ASSERT_TRUE(r.ok()) << r.error.message();
  for (int i = 0; i < kNumLegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const LegGeometry& a = shipped().legs[k].geometry;
    const LegGeometry& b = r.model->legs[k].geometry;
    EXPECT_EQ(a.R1, b.R1);
    EXPECT_EQ(a.R7, b.R7);
    EXPECT_EQ(a.L2_max, b.L2_max);
    EXPECT_EQ(shipped().legs[k].delta, r.model->legs[k].delta);
  }
  // No overrides were invented, and the comments survive.
  EXPECT_EQ(w.xml->find("<rpr", w.xml->find("<leg index=")), std::string::npos);
  EXPECT_NE(w.xml->find("Hexplorer: six-legged"), std::string::npos);
  // Writing is idempotent.
  const description::WriteResult again = description::write_robot_model(*r.model, *w.xml, "out.urdf");
  ASSERT_TRUE(again.ok()) << again.error.message();
  EXPECT_EQ(*again.xml, *w.xml);
}

TEST(RobotDescription, WriteReloadRoundTripOfCalibratedLengths) {
  RobotModel m = shipped();
  const auto d = shipped_defaults();
  // What a calibration run would produce: per-leg lengths off by up to a few mm.
  m.legs[1].geometry.R1 = 0.2234;           // moves the θ2 joint origin of leg 2
  m.legs[2].geometry.R2 = 0.27715;          // moves the foot-spring origin of leg 3
  m.legs[2].geometry.R6 = 0.0542;           // and the θ1 origin
  m.legs[3].geometry.R7 = -0.1081;
  m.legs[4].geometry.R3 = 0.0763;
  m.legs[4].geometry.R5 = 0.1821;
  m.legs[5].geometry.L1_min = 0.0598;
  m.legs[5].geometry.L2_max = 0.0905;
  m.legs[0].geometry.R4 = 0.14 + 0.017;     // not bit-equal to 0.157: an override
  ASSERT_NE(m.legs[0].geometry.R4, d.at("rpr.R4"));
  const description::WriteResult w = description::write_robot_model(m, shipped_text(), "calibrated.urdf");
  ASSERT_TRUE(w.ok()) << w.error.message();
  const description::LoadResult r = description::load_robot_model_from_string(*w.xml, "calibrated.urdf");
  ASSERT_TRUE(r.ok()) << r.error.message();
  for (LegSlot slot : kLegSlots) {
    SCOPED_TRACE("leg " + std::to_string(slot.number().value()));
    const auto k = slot.index();
    const LegGeometry& a = m.legs[k].geometry;
    const LegModel& lb = r.model->legs[k];
    const LegGeometry& b = lb.geometry;
    EXPECT_EQ(a.R1, b.R1);
    EXPECT_EQ(a.R2, b.R2);
    EXPECT_EQ(a.R3, b.R3);
    EXPECT_EQ(a.R4, b.R4);
    EXPECT_EQ(a.R5, b.R5);
    EXPECT_EQ(a.R6, b.R6);
    EXPECT_EQ(a.R7, b.R7);
    EXPECT_EQ(a.L1_min, b.L1_min);
    EXPECT_EQ(a.L1_max, b.L1_max);
    EXPECT_EQ(a.L2_min, b.L2_min);
    EXPECT_EQ(a.L2_max, b.L2_max);
    EXPECT_EQ(lb.home_L1, b.L1_min);
    // The reloaded home pose is the assembly of the new geometry.
    LegGeometry ga = a;
    ga.home = {};
    ASSERT_TRUE(assemble_home(ga));
    EXPECT_NEAR(ga.home.vc, b.home.vc, 1e-12);
    EXPECT_NEAR(ga.home.we, b.home.we, 1e-12);
    // Everything else is untouched.
    EXPECT_EQ(m.legs[k].delta, lb.delta);
    EXPECT_EQ(m.legs[k].screw1.counts_per_unit, lb.screw1.counts_per_unit);
    EXPECT_EQ(m.legs[k].shank.mass, lb.shank.mass);
  }
  // The overrides sit on the legs; the defaults are unchanged.
  EXPECT_NE(w.xml->find("<rpr R1=\"0.2234\""), std::string::npos) << *w.xml;
  EXPECT_NE(w.xml->find("<origin xyz=\"0.2234 0 0\""), std::string::npos);
  EXPECT_NE(w.xml->find("<origin xyz=\"0 0 -0.27715\""), std::string::npos);
  EXPECT_EQ(r.model->legs[0].geometry.R1, d.at("rpr.R1"));

  // Back to the defaults: the overrides disappear again.
  const description::WriteResult back = description::write_robot_model(shipped(), *w.xml, "calibrated.urdf");
  ASSERT_TRUE(back.ok()) << back.error.message();
  EXPECT_EQ(back.xml->find("<rpr", back.xml->find("<leg index=")), std::string::npos);
  EXPECT_EQ(back.xml->find("<screw", back.xml->find("<leg index=")), std::string::npos);
  const description::LoadResult r2 = description::load_robot_model_from_string(*back.xml, "calibrated.urdf");
  ASSERT_TRUE(r2.ok()) << r2.error.message();
  EXPECT_EQ(r2.model->legs[1].geometry.R1, d.at("rpr.R1"));
}

TEST(RobotDescription, WriteRefusesAModelThatCannotAssemble) {
  RobotModel m = shipped();
  m.legs[3].geometry.R4 = 0.6;
  const description::WriteResult w = description::write_robot_model(m, shipped_text(), "bad.urdf");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error.element, "<rpr> of leg 4");
  EXPECT_THAT(w.error.reason, HasSubstr("cannot assemble at its home pose"));
}

TEST(RobotDescription, WriteRefusesACalibrationThatTakesTheJointBoxPastALimit) {
  // R1 of leg 2 calibrated 1.4 mm longer turns the coupler 14 mrad further: with a lower
  // limit of −0.4 on θ2 − θ1 the calibrated leg's box leaves it, and the writer says so.
  const Edit tight = edit("<joint name=\"leg2_theta2\"", "lower=\"-0.6\"", "lower=\"-0.4\"");
  ASSERT_TRUE(description::load_robot_model_from_string(tight.xml, "tight.urdf").ok());
  RobotModel m = shipped();
  m.legs[1].geometry.R1 = 0.2234;
  const description::WriteResult w = description::write_robot_model(m, tight.xml, "tight.urdf");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error.line, tight.line);
  EXPECT_EQ(w.error.element, "<joint leg2_theta2>");
  EXPECT_THAT(w.error.reason, StartsWith("θ2 − θ1 reaches -0.4015"));
  EXPECT_THAT(w.error.reason, HasSubstr("below the lower limit -0.4 by 0.0015"));
}

TEST(RobotDescription, WriteRejectsABrokenOriginal) {
  const description::WriteResult w = description::write_robot_model(shipped(), "<robot name=\"x\">", "orig.urdf");
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.error.message(), StartsWith("orig.urdf:"));
  EXPECT_THAT(w.error.reason, HasSubstr("malformed XML"));
}

}  // namespace
}  // namespace hexplorer
