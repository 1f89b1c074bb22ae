// Every number of a robot description is finite and within its documented physical range
// (docs/robot-description.md, "Number ranges"), else refused with the file, the line and
// the attribute.  First one nonsense value per rule with its message, then a property
// over every numeric attribute of the shipped model: NaN, ±inf, ±1e300, 0, a negative,
// a subnormal and a random value in range are either refused at the attribute's element
// naming it, or accepted only inside the documented range.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "hexplorer/description/robot_description.hpp"

namespace hexplorer {
namespace {

using ::testing::HasSubstr;

const std::string kShipped = HEXPLORER_SOURCE_DIR "/models/hexplorer.urdf";
constexpr double kPi = std::numbers::pi;

const std::string& shipped_text() {
  static const std::string text = [] {
    std::ifstream in(kShipped, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

int line_of(const std::string& text, std::size_t pos) {
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

struct Edit {
  std::string xml;
  int line = 0;
};
/// The shipped text with the first `from` after `anchor` replaced by `to`.
Edit edit(const std::string& anchor, const std::string& from, const std::string& to) {
  const std::string& base = shipped_text();
  const auto a = base.find(anchor);
  EXPECT_NE(a, std::string::npos) << anchor;
  const auto f = base.find(from, a == std::string::npos ? 0 : a);
  EXPECT_NE(f, std::string::npos) << from;
  if (a == std::string::npos || f == std::string::npos) return {base, 0};
  return {base.substr(0, f) + to + base.substr(f + from.size()), line_of(base, f)};
}

description::LoadError rejected(const std::string& xml) {
  const description::LoadResult r = description::load_robot_model_from_string(xml, "broken.urdf");
  EXPECT_FALSE(r.ok()) << "expected a rejection";
  EXPECT_EQ(r.error.file, "broken.urdf");
  return r.error;
}

std::string prefix(const Edit& e) { return "broken.urdf:" + std::to_string(e.line) + ": "; }

// ------------------------------------------------------------------ one nonsense value each
TEST(DescriptionNumbers, RejectsAnAbsurdFootSpeed) {
  const Edit e = edit("<gait", "u_max=\"0.05\"", "u_max=\"1e300\"");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<gait>: u_max 1e+300 is outside (0, 0.5] m/s (a walking foot; the "
                        "thesis uses 0.05 (§3.1.3))");
}

TEST(DescriptionNumbers, RejectsASubnormalEncoderResolution) {
  const Edit e = edit("<screw name=\"L1\"", "mm_per_count=\"0.0011\"", "mm_per_count=\"1e-310\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<screw name=\"L1\"> of <leg_defaults> (used by leg 1)");
  EXPECT_THAT(err.reason, HasSubstr("mm_per_count 1e-310 is subnormal"));
}

TEST(DescriptionNumbers, RejectsAnEncoderCoarserThanATenthPerCount) {
  const Edit e = edit("<hip rad_per_count", "rad_per_count=\"0.0031\"", "rad_per_count=\"0.5\"");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<hip> of <leg_defaults> (used by leg 1): rad_per_count 0.5 is outside "
                        "[1e-07, 0.1] rad/count (finer than any encoder, coarser is no encoder)");
}

TEST(DescriptionNumbers, RejectsTwoLegsAtTheSameAngle) {
  // Leg 2's hip moved onto leg 1's: origin and yaw agree with each other and with ρ.
  const Edit e = edit("<joint name=\"leg2_hip\"", "xyz=\"0.09 -0.155884572681 0\" rpy=\"0 0 -1.0471975512\"",
                      "xyz=\"0.18 0 0\" rpy=\"0 0 0\"");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<joint leg2_hip>: origin yaw δ = 0 rad puts leg 2 0 rad from leg 1 "
                        "(δ = 0): legs must be at least π/6 rad (30°) apart");
}

TEST(DescriptionNumbers, RejectsAFiveMetreFoot) {
  const Edit e = edit("<link name=\"leg4_foot\"", "<sphere radius=\"0.015\"/>", "<sphere radius=\"5\"/>");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<link leg4_foot>: sphere radius 5 is outside (0, 1] m (the robot is "
                        "under 1 m across)");
}

TEST(DescriptionNumbers, RejectsAFootLargerThanItsStrut) {
  // The contact sphere is the foot link's <collision> (its <visual> is cosmetic).
  const std::string head = "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry>\n";
  const Edit e = edit("<link name=\"leg4_foot\"", head + "        <sphere radius=\"0.015\"/>",
                      head + "        <sphere radius=\"0.3\"/>");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line + 3);  // the <sphere>
  EXPECT_EQ(err.element, "<link leg4_foot>");
  EXPECT_EQ(err.reason,
            "sphere radius 0.3 m must be smaller than R2 = 0.276 m of leg 4 (the foot strut it "
            "sits on)");
}

TEST(DescriptionNumbers, RejectsAHeavyLink) {
  const Edit e = edit("<link name=\"leg2_shank\"", "<mass value=\"0.42\"/>", "<mass value=\"420\"/>");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<link leg2_shank>: mass value 420 is outside [0.001, 50] kg (a link of a "
                        "9 kg walking robot)");
}

TEST(DescriptionNumbers, RejectsAnAbsurdInertia) {
  const Edit e = edit("<link name=\"leg1_thigh\"", "izz=\"0.0003722\"", "izz=\"1e300\"");
  const description::LoadError err = rejected(e.xml);
  EXPECT_EQ(err.line, e.line);
  EXPECT_EQ(err.element, "<link leg1_thigh>");
  EXPECT_THAT(err.reason, HasSubstr("inertia izz 1e+300 is outside [1e-09, 10] kg m^2"));
}

TEST(DescriptionNumbers, RejectsNaNInAnOrigin) {
  const Edit e = edit("<joint name=\"leg3_theta1\"", "xyz=\"-0.109 0 0.053\"", "xyz=\"-0.109 nan 0.053\"");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<joint leg3_theta1>: origin xyz is not a finite number (got \"nan\")");
}

TEST(DescriptionNumbers, RejectsALegLongerThanAMetre) {
  const Edit e = edit("<leg_defaults>", "R1=\"0.222\"", "R1=\"5\"");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<rpr> of <leg_defaults> (used by leg 1): R1 5 is outside (0, 1] m (a "
                        "link of a leg under 1 m long)");
}

TEST(DescriptionNumbers, RejectsAnAbsurdHipSpeed) {
  const Edit e = edit("<joint name=\"leg5_hip\"", "velocity=\"0.8\"", "velocity=\"1e300\"");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<joint leg5_hip>: limit velocity 1e+300 is outside (0, 10] rad/s (a hip "
                        "gearmotor's no-load speed)");
}

TEST(DescriptionNumbers, RejectsAFastScrew) {
  const Edit e = edit("<screw name=\"L2\"", "max_speed=\"0.08\"", "max_speed=\"3\"");
  EXPECT_THAT(rejected(e.xml).message(),
              HasSubstr(prefix(e) + "<screw name=\"L2\"> of <leg_defaults> (used by leg 1): "
                                    "max_speed 3 is outside (0, 0.5] m/s"));
}

TEST(DescriptionNumbers, RejectsARigidSpringAndAHugePreload) {
  const Edit s = edit("<foot stiffness", "stiffness=\"2500\"", "stiffness=\"1e9\"");
  EXPECT_THAT(rejected(s.xml).message(),
              HasSubstr(prefix(s) + "<foot> of <leg_defaults> (used by leg 1): stiffness 1e+09 "
                                    "is outside [10, 1e+06] N/m"));
  const Edit p = edit("<foot stiffness", "preload=\"5\"", "preload=\"1e4\"");
  EXPECT_THAT(rejected(p.xml).message(), HasSubstr("preload 10000 is outside [0, 500] N"));
}

TEST(DescriptionNumbers, RejectsAMetreOfSpringTravel) {
  const Edit e = edit("<joint name=\"leg6_foot_spring\"", "upper=\"0.01\"", "upper=\"1\"");
  EXPECT_EQ(rejected(e.xml).message(),
            prefix(e) + "<joint leg6_foot_spring>: limit upper 1 is outside (0, 0.1] m (the foot "
                        "spring's travel, about 1 cm (§2.1))");
}

// ------------------------------------------------------------------ the property
/// The documented range of each attribute (docs/robot-description.md, "Number ranges"),
/// keyed "element attribute"; the loosest where the loader narrows by joint type.
struct Range {
  double lo, hi;
  bool lo_open;
};
const std::map<std::string, Range>& documented() {
  static const std::map<std::string, Range> t = {
      {"origin xyz", {-1, 1, false}},        {"origin rpy", {-2 * kPi, 2 * kPi, false}},
      {"axis xyz", {-1, 1, false}},          {"mass value", {0.001, 50, false}},
      {"inertia ixx", {1e-9, 10, false}},    {"inertia iyy", {1e-9, 10, false}},
      {"inertia izz", {1e-9, 10, false}},    {"inertia ixy", {-10, 10, false}},
      {"inertia ixz", {-10, 10, false}},     {"inertia iyz", {-10, 10, false}},
      {"limit lower", {-kPi, kPi, false}},   {"limit upper", {-kPi, kPi, false}},
      {"limit effort", {0, 500, false}},     {"limit velocity", {0, 100, false}},
      {"dynamics damping", {0, 1e4, false}}, {"cylinder radius", {0, 1, true}},
      {"cylinder length", {0, 1, true}},     {"sphere radius", {0, 1, true}},
      {"box size", {0, 1, true}},            {"color rgba", {0, 1, false}},
      {"hexplorer:mechanism version", {1, 1, false}},
      {"body rho", {0, 1, true}},            {"body ring_radius", {0, 1, true}},
      {"body ring_separation", {0, 1, true}}, {"gait u_max", {0, 0.5, true}},
      {"leg index", {1, 6, false}},
      {"rpr R1", {0, 1, true}},              {"rpr R2", {0, 1, true}},
      {"rpr R5", {0, 1, true}},              {"rpr R3", {-1, 1, false}},
      {"rpr R4", {-1, 1, false}},            {"rpr R6", {-1, 1, false}},
      {"rpr R7", {-1, 1, false}},            {"screw min", {0, 1, true}},
      {"screw max", {0, 1, true}},           {"screw mm_per_count", {1e-4, 100, false}},
      {"screw max_speed", {0, 0.5, true}},   {"screw max_force", {0, 1e4, true}},
      {"screw backlash", {0, 0.01, false}},  {"hip rad_per_count", {1e-7, 0.1, false}},
      {"hip backlash", {0, 0.2, false}},     {"encoder counts_per_rev", {1, 1e6, false}},
      {"foot stiffness", {10, 1e6, false}},  {"foot preload", {0, 500, false}},
  };
  return t;
}

bool inside(double v, const Range& r) {
  return std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
}

/// One numeric attribute of the shipped text: where its value is, its element's line.
struct Attribute {
  std::string key;   ///< "origin xyz"
  std::string name;  ///< "xyz"
  std::string tag;   ///< "origin"
  std::size_t value_pos = 0, value_len = 0;
  int element_line = 0;
  int tokens = 0;
  double first = 0.0;
};

std::vector<Attribute> numeric_attributes() {
  const std::string& text = shipped_text();
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.Parse(text.c_str(), text.size()), tinyxml2::XML_SUCCESS);
  std::vector<std::size_t> line_start{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_start.push_back(i + 1);
  std::vector<Attribute> out;
  std::vector<const tinyxml2::XMLElement*> stack{doc.RootElement()};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    for (const tinyxml2::XMLElement* c = e->LastChildElement(); c; c = c->PreviousSiblingElement())
      stack.push_back(c);
    // appended: GCC 12 at -O3 warns (-Wrestrict, a false positive) on "<" + std::string(…)
    const std::size_t open = text.find(std::string("<").append(e->Name()),
                                       line_start[static_cast<std::size_t>(e->GetLineNum() - 1)]);
    const std::size_t close = text.find('>', open);
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      std::istringstream in(a->Value());
      std::string tok;
      int n = 0;
      double first = 0.0;
      bool numeric = true;
      while (in >> tok) {
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        if (end != tok.c_str() + tok.size()) numeric = false;
        if (n++ == 0) first = v;
      }
      if (!numeric || n == 0) continue;
      const std::string needle = std::string(" ").append(a->Name()).append("=\"");
      const std::size_t at = text.find(needle, open);
      EXPECT_LT(at, close) << e->Name() << " " << a->Name() << " at line " << e->GetLineNum();
      Attribute attr;
      attr.tag = e->Name();
      attr.name = a->Name();
      attr.key = attr.tag + " " + attr.name;
      attr.value_pos = at + needle.size();
      attr.value_len = std::string(a->Value()).size();
      attr.element_line = e->GetLineNum();
      attr.tokens = n;
      attr.first = first;
      out.push_back(attr);
    }
  }
  return out;
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

constexpr int kShards = 8;

class EveryNumber : public ::testing::TestWithParam<int> {};

TEST_P(EveryNumber, IsRefusedAtItsAttributeOrAcceptedInsideItsRange) {
  const std::vector<Attribute> attributes = numeric_attributes();
  ASSERT_GT(attributes.size(), 500u);  // the shipped model has ~600
  const std::string& text = shipped_text();
  for (std::size_t i = static_cast<std::size_t>(GetParam()); i < attributes.size();
       i += kShards) {
    const Attribute& a = attributes[i];
    const auto it = documented().find(a.key);
    ASSERT_NE(it, documented().end()) << "no documented range for " << a.key << " (line "
                                      << a.element_line << ")";
    const Range& range = it->second;
    std::mt19937_64 rng(i);
    const double lo = range.lo_open ? std::nextafter(range.lo, range.hi) : range.lo;
    const double random = std::uniform_real_distribution<double>(lo, range.hi)(rng);
    const double negative = a.first != 0.0 ? -std::abs(a.first) : -0.5;
    const double inf = std::numeric_limits<double>::infinity();
    for (const double v : {std::numeric_limits<double>::quiet_NaN(), inf, -inf, 1e300, -1e300,
                           0.0, negative, 1e-310, random}) {
      std::string value = number(v);
      for (int t = 1; t < a.tokens; ++t) value.append(" ").append(number(v));
      const std::string xml =
          text.substr(0, a.value_pos) + value + text.substr(a.value_pos + a.value_len);
      const description::LoadResult r =
          description::load_robot_model_from_string(xml, "broken.urdf");
      const std::string what = a.key + " = \"" + value + "\" at line " +
                               std::to_string(a.element_line);
      if (r.ok()) {
        EXPECT_TRUE(inside(v, range)) << what << " accepted outside its documented range";
        continue;
      }
      EXPECT_EQ(r.error.file, "broken.urdf") << what;
      EXPECT_GT(r.error.line, 0) << what << ": " << r.error.message();
      if (!inside(v, range)) {
        // Out of range: refused at the attribute's own element, naming it (a <mass value>
        // by its element's name).
        EXPECT_EQ(r.error.line, a.element_line) << what << ": " << r.error.message();
        const bool named = r.error.reason.find(a.name) != std::string::npos ||
                           (a.name == "value" && r.error.reason.find(a.tag) != std::string::npos);
        EXPECT_TRUE(named) << what << ": " << r.error.message();
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shards, EveryNumber, ::testing::Range(0, kShards));

}  // namespace
}  // namespace hexplorer
