// The feed-forward map file (include/hexplorer/calib/feedforward_file.hpp): round trip and
// error messages that name the file, the line and the field.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "hexplorer/calib/feedforward_file.hpp"

namespace hexplorer::calib {
namespace {

control::RobotFeedforward sample_maps() {
  control::RobotFeedforward maps{};
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      const double speed = j == 2 ? 0.3 : 0.025;
      control::FeedforwardMap m = control::make_linear_feedforward_map(0.1 + 0.01 * static_cast<double>(i), speed * (1.0 + 0.01 * static_cast<double>(j)),
                                                     0.11, speed * 0.97);
      // Give the forward branch a curved middle with awkward decimals.
      m.forward.n = 4;
      m.forward.duty = {m.forward.duty[0], 0.3 + 1.0 / 3.0 * 0.1, 0.7, 1.0};
      m.forward.speed = {0.0, speed * 0.2 + 1e-7 * static_cast<double>(i), speed * 0.65, speed};
      maps[i].joint[j] = m;
    }
  return maps;
}

std::string temp_path(const char* name) { return ::testing::TempDir() + name; }

void expect_equal(const control::RobotFeedforward& a, const control::RobotFeedforward& b) {
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      for (int dir = 0; dir < 2; ++dir) {
        const control::FeedforwardBranch& x = dir == 0 ? a[i].joint[j].forward : a[i].joint[j].reverse;
        const control::FeedforwardBranch& y = dir == 0 ? b[i].joint[j].forward : b[i].joint[j].reverse;
        ASSERT_EQ(x.n, y.n);
        for (std::size_t k = 0; k < x.n; ++k) {
          EXPECT_EQ(x.duty[k], y.duty[k]);  // bit for bit
          EXPECT_EQ(x.speed[k], y.speed[k]);
        }
      }
}

TEST(FeedforwardFile, RoundTripIsExact) {
  const control::RobotFeedforward maps = sample_maps();
  const std::string path = temp_path("ff_roundtrip.yaml");
  std::string why;
  ASSERT_TRUE(write_feedforward_file(path, maps, &why)) << why;
  control::RobotFeedforward back{};
  ASSERT_TRUE(load_feedforward_file(path, back, &why)) << why;
  expect_equal(maps, back);
  // Writing what was read gives the same text.
  EXPECT_EQ(format_feedforward_yaml(back), format_feedforward_yaml(maps));
  std::remove(path.c_str());
}

TEST(FeedforwardFile, ShippedExampleLoads) {
  control::RobotFeedforward maps{};
  std::string why;
  ASSERT_TRUE(load_feedforward_file(std::string(HEXPLORER_TEST_DATA_DIR) + "/feedforward_example.yaml", maps, &why))
      << why;
  EXPECT_NEAR(feedforward_pwm(maps[0].joint[0], 0.011), 0.5, 1e-12);
  EXPECT_LT(feedforward_velocity(maps[5].joint[2], -0.5), 0.0);
}

struct BadCase {
  const char* what;
  std::string from, to;       ///< replace `from` by `to` in the valid text
  const char* expect;         ///< substring of the message (file:line:col: field: reason)
};

TEST(FeedforwardFile, ErrorsNameFileLineFieldAndReason) {
  const std::string good = format_feedforward_yaml(sample_maps());
  // Line numbers of the writer's layout: header 2 comments, format, version, legs (5 lines),
  // then per leg 1 + per joint (1 + 1 + 4 + 1 + 2) = 28 lines.
  const BadCase cases[] = {
      {"non-monotone duty", "        - [0.7, 0.01625]\n", "        - [0.2, 0.01625]\n",
       "bad.yaml:11:11: legs[0].L1.forward[2]: duty not strictly increasing"},
      {"not a number", "  - leg: 2\n", "  - leg: two\n", "bad.yaml:34:10: legs[1].leg: expected a number, got 'two'"},
      {"duplicate leg", "  - leg: 2\n", "  - leg: 1\n", "legs[1].leg: leg 1 appears twice"},
      {"wrong format", "format: hexplorer-feedforward", "format: something", "bad.yaml:3:9: format: must be"},
      {"version", "version: 1", "version: 2", "version: unsupported version"},
      {"unknown key", "    L2:  # m/s\n", "    L3:  # m/s\n", "legs[0]: unknown key 'L3'"},
      {"moving dead-zone edge", "      reverse:\n        - [0.11, 0.0]\n", "      reverse:\n        - [0.11, 0.001]\n",
       "legs[0].L1.reverse[0]: the first knot is the dead-zone edge"},
      {"short knot", "        - [1.0, 0.02425]\n", "        - [1.0]\n", "legs[0].L1.reverse[1]: expected a knot"},
      {"YAML syntax", "legs:\n", "legs: [\n", "bad.yaml:"},
  };
  for (const BadCase& c : cases) {
    std::string text = good;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.what;
    text.replace(at, c.from.size(), c.to);
    control::RobotFeedforward out = sample_maps();
    std::string why;
    EXPECT_FALSE(parse_feedforward_yaml(text, "bad.yaml", out, &why)) << c.what;
    EXPECT_NE(why.find(c.expect), std::string::npos) << c.what << ": got \"" << why << "\"";
    expect_equal(out, sample_maps());  // untouched on failure
  }
}

TEST(FeedforwardFile, MissingLegAndMissingFile) {
  std::string text = format_feedforward_yaml(sample_maps());
  text = text.substr(0, text.find("  - leg: 6\n"));
  control::RobotFeedforward out{};
  std::string why;
  EXPECT_FALSE(parse_feedforward_yaml(text, "five.yaml", out, &why));
  EXPECT_NE(why.find("five.yaml:6:3: legs: expected 6 legs, got 5"), std::string::npos) << why;
  EXPECT_FALSE(load_feedforward_file(temp_path("does_not_exist.yaml"), out, &why));
  EXPECT_NE(why.find("cannot open"), std::string::npos);
}

TEST(FeedforwardFile, WriterRefusesInvalidMaps) {
  control::RobotFeedforward maps = sample_maps();
  maps[3].joint[1].reverse.speed[1] = -0.01;
  std::string why;
  EXPECT_FALSE(write_feedforward_file(temp_path("ff_bad.yaml"), maps, &why));
  EXPECT_NE(why.find("leg 4 L2: reverse knot 1"), std::string::npos) << why;
}

}  // namespace
}  // namespace hexplorer::calib
