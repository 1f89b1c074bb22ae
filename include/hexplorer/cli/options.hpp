#pragma once
/// \file options.hpp
/// Numeric command-line options that hold physical quantities: CLI11 validators that accept
/// only a finite number inside a stated range, and say the range and unit in the help and in
/// the error, and the apps' way of parsing with them (header-only; needs CLI11, the apps' parser).
///
/// CLI::Range and CLI::PositiveNumber let NaN through (every comparison with NaN is false),
/// and an infinite or 1e300 duration or speed is no quantity a robot meets: every numeric
/// option of the apps uses these instead.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

namespace hexplorer::cli {

/// "[lo, hi] unit" with numbers in shortest form (%g).
inline std::string range_text(double lo, double hi, const std::string& unit) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%g, %g]", lo, hi);
  return unit.empty() ? std::string(buf) : std::string(buf) + " " + unit;
}

/// A finite number x with lo ≤ x ≤ hi; the help shows "in [lo, hi] unit".
inline CLI::Validator finite_in(double lo, double hi, const std::string& unit = "") {
  const std::string range = range_text(lo, hi, unit);
  return CLI::Validator(
      [lo, hi, range](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v)) return "'" + input + "' is not a number (want one in " + range + ")";
        if (!std::isfinite(v)) return "'" + input + "' is not a finite number (want one in " + range + ")";
        if (v < lo || v > hi) return input + " is outside " + range;
        return std::string();
      },
      "in " + range);
}

/// A whole number n with lo ≤ n ≤ hi, written in decimal digits with an optional sign and no
/// leading zero: CLI11 converts with strtoll's base 0 (which reads "010" as 8 and "0x10" as 16)
/// and strtoll clamps an overflow to the largest number without a word, so only a form that
/// means the same in every base, checked for overflow, passes.
inline CLI::Validator integer_in(std::int64_t lo, std::int64_t hi, const std::string& unit = "") {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [lo, hi, range](std::string& input) -> std::string {
        const std::size_t sign = !input.empty() && (input[0] == '+' || input[0] == '-') ? 1 : 0;
        bool decimal = input.size() > sign && (input[sign] != '0' || input.size() == sign + 1);
        for (std::size_t k = sign; k < input.size(); ++k) decimal = decimal && input[k] >= '0' && input[k] <= '9';
        if (!decimal) return "'" + input + "' is not a whole number in decimal digits (want one in " + range + ")";
        errno = 0;
        const long long v = std::strtoll(input.c_str(), nullptr, 10);
        if (errno == ERANGE || v < lo || v > hi) return input + " is outside " + range;
        return std::string();
      },
      "in " + range);
}

/// Parses the command line the apps' way: −1 to go on; otherwise the exit status to return
/// (0 after --help; 2 on a usage error, said on stderr after the app's `name`, with the
/// option and, for a number, its range).
inline int parse_command_line(CLI::App& app, int argc, char** argv, const char* name) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    std::fprintf(stderr, "%s: %s\nRun with --help for the options and their ranges.\n", name, e.what());
    return 2;
  }
  return -1;
}

}  // namespace hexplorer::cli
