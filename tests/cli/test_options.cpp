// Numeric options (include/hexplorer/cli/options.hpp): only finite numbers inside the stated
// range pass; NaN, infinities, out-of-range and non-numbers are refused with the option's
// name and the range.  A property test runs the validator over random inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "hexplorer/cli/options.hpp"

namespace hexplorer::cli {
namespace {

/// Parses `--x VALUE` with the validator; the error text, "" when accepted.
std::string parse(const CLI::Validator& v, const std::string& value, double* out = nullptr) {
  CLI::App app{"t"};
  double x = -1.0;
  app.add_option("--x", x, "a quantity")->check(v);
  std::vector<std::string> args{value, "--x"};  // CLI11 takes them reversed
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  if (out) *out = x;
  return "";
}

TEST(Options, FiniteNumbersInsideTheRangePass) {
  const CLI::Validator v = finite_in(0.0, 10.0, "s");
  double x = 0.0;
  EXPECT_EQ(parse(v, "0", &x), "");
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(parse(v, "10", &x), "");
  EXPECT_EQ(x, 10.0);
  EXPECT_EQ(parse(v, "2.5e0", &x), "");
  EXPECT_EQ(x, 2.5);
}

TEST(Options, NanInfinityAndOutOfRangeAreRefusedWithTheOptionAndTheRange) {
  const CLI::Validator v = finite_in(0.01, 86400.0, "s");
  EXPECT_EQ(parse(v, "nan"), "--x: 'nan' is not a finite number (want one in [0.01, 86400] s)");
  EXPECT_EQ(parse(v, "-nan"), "--x: '-nan' is not a finite number (want one in [0.01, 86400] s)");
  EXPECT_EQ(parse(v, "inf"), "--x: 'inf' is not a finite number (want one in [0.01, 86400] s)");
  EXPECT_EQ(parse(v, "1e300"), "--x: 1e300 is outside [0.01, 86400] s");
  EXPECT_EQ(parse(v, "-1"), "--x: -1 is outside [0.01, 86400] s");
  EXPECT_EQ(parse(v, "fast"), "--x: 'fast' is not a number (want one in [0.01, 86400] s)");
  EXPECT_EQ(parse(v, ""), "--x: '' is not a number (want one in [0.01, 86400] s)");
}

TEST(Options, TheHelpStatesTheRange) {
  CLI::App app{"t"};
  double x = 0.0;
  app.add_option("--duration", x, "simulated time")->check(finite_in(0.01, 86400.0, "s"));
  EXPECT_NE(app.help().find("in [0.01, 86400] s"), std::string::npos) << app.help();
}

TEST(Options, WholeNumbersInsideTheRangePass) {
  CLI::App app{"t"};
  long n = 0;
  app.add_option("--runs", n, "runs")->check(integer_in(1, 100000));
  std::vector<std::string> ok{"500", "--runs"};
  EXPECT_NO_THROW(app.parse(ok));
  EXPECT_EQ(n, 500);
  for (const char* bad : {"0", "100001", "1.5", "nan", "-3"}) {
    CLI::App a{"t"};
    long m = 0;
    a.add_option("--runs", m, "runs")->check(integer_in(1, 100000));
    std::vector<std::string> args{bad, "--runs"};
    EXPECT_THROW(a.parse(args), CLI::ParseError) << bad;
  }
}

TEST(Options, WholeNumbersThatOverflowOrReadDifferentlyInAnotherBaseAreRefused) {
  // strtoll clamps 2^64 − 1 to 2^63 − 1 without a word, and CLI11's base 0 reads "010" as 8.
  const std::int64_t max = std::numeric_limits<std::int64_t>::max();
  for (const char* bad : {"18446744073709551615", "9223372036854775808", "-9223372036854775809", "010", "0x10",
                          "00", "+", "-", " 5", "5 ", "1e3"}) {
    CLI::App a{"t"};
    std::uint64_t m = 0;
    a.add_option("--seed", m, "seed")->check(integer_in(0, max));
    std::vector<std::string> args{bad, "--seed"};
    EXPECT_THROW(a.parse(args), CLI::ParseError) << bad;
  }
  const std::pair<const char*, std::uint64_t> good[] = {{"9223372036854775807", max}, {"0", 0}, {"+7", 7}, {"-0", 0}};
  for (const auto& ok : good) {
    CLI::App a{"t"};
    std::uint64_t m = 1;
    a.add_option("--seed", m, "seed")->check(integer_in(0, max));
    std::vector<std::string> args{ok.first, "--seed"};
    EXPECT_NO_THROW(a.parse(args)) << ok.first;
    EXPECT_EQ(m, ok.second) << ok.first;
  }
}

TEST(Options, PropertyAcceptedExactlyWhenFiniteAndInside) {
  // Random doubles over every exponent and sign, NaN and infinities among them, printed the
  // ways a user might type them: accepted iff finite and within the range.
  std::mt19937_64 rng(20261224);
  const double lo = -0.15, hi = 0.15;
  const CLI::Validator v = finite_in(lo, hi, "rad/s");
  std::uniform_int_distribution<std::uint64_t> bits;
  int accepted = 0;
  for (int k = 0; k < 4000; ++k) {
    double d;
    const std::uint64_t b = bits(rng);
    if (k % 4 == 0) {
      d = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    } else {
      static_assert(sizeof d == sizeof b);
      std::memcpy(&d, &b, sizeof d);
    }
    char text[64];
    std::snprintf(text, sizeof text, k % 2 ? "%.17g" : "%g", d);
    double parsed = 0.0;
    const bool ok = parse(v, text, &parsed).empty();
    const double typed = std::strtod(text, nullptr);
    EXPECT_EQ(ok, std::isfinite(typed) && typed >= lo && typed <= hi) << text;
    accepted += ok;
  }
  EXPECT_GT(accepted, 500);  // the property was exercised on both sides
}

}  // namespace
TEST(Options, ParseCommandLineGoesOnStopsAfterHelpAndGivesTwoOnAUsageError) {
  const auto status = [](std::vector<std::string> args) {
    CLI::App app{"test"};
    double v = 0.0;
    app.add_option("--speed", v)->check(hexplorer::cli::finite_in(0.0, 1.0, "m/s"));
    args.insert(args.begin(), "app");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    return hexplorer::cli::parse_command_line(app, static_cast<int>(argv.size()), argv.data(), "app");
  };
  EXPECT_EQ(status({"--speed", "0.5"}), -1);
  EXPECT_EQ(status({"--speed", "nan"}), 2);
  EXPECT_EQ(status({"--speed", "2"}), 2);
  EXPECT_EQ(status({"--nope"}), 2);
  testing::internal::CaptureStdout();
  EXPECT_EQ(status({"--help"}), 0);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("--speed"), std::string::npos);
}

}  // namespace hexplorer::cli
