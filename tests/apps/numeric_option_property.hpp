#pragma once
// The property every numeric option of the apps holds, through the real binaries: a value is
// accepted exactly when it is a number (all of the text; for a whole number, decimal digits
// with no leading zero) that is finite and inside the option's range; anything else is refused
// with exit status 2 and the option's name on stderr; and the help states the range.
#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app_runner.hpp"

namespace hexplorer::test {

/// One numeric option, its range, and the arguments that make a run it belongs to.
struct NumericOption {
  std::string app, name;
  double lo, hi;
  bool integer;
  std::vector<std::string> base;  ///< the rest of a run's command line (a dry run: --check)
  bool list = false;              ///< comma-separated values, each in the range
  int accepted_status = 0;        ///< the exit status of a run that accepted the value
  std::vector<std::string> help = {"--help"};  ///< the arguments that print the option's help
};

/// "{scratch}" in a base argument: the runner's own folder.
inline const std::string kScratch = "{scratch}";

/// What the option should do with `text`: accept it exactly when it is a number (all of the
/// text; for a whole number, decimal digits with no leading zero) that is finite and inside.
inline bool acceptable(const NumericOption& o, const std::string& text) {
  if (o.list && text.find(',') != std::string::npos) {
    NumericOption one = o;
    one.list = false;
    std::istringstream parts(text);
    std::string part;
    bool all = true;
    while (std::getline(parts, part, ',')) all = all && acceptable(one, part);
    return all && text.back() != ',';
  }
  if (text.empty()) return false;
  if (o.integer) {
    const std::size_t sign = text[0] == '+' || text[0] == '-' ? 1 : 0;
    if (text.size() == sign || (text[sign] == '0' && text.size() > sign + 1)) return false;
    for (std::size_t k = sign; k < text.size(); ++k)
      if (text[k] < '0' || text[k] > '9') return false;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), nullptr, 10);
    return errno != ERANGE && static_cast<double>(v) >= o.lo && static_cast<double>(v) <= o.hi;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(v) && v >= o.lo && v <= o.hi;
}

inline std::string print(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

/// Hostile values for every option, the edges of its range, and random ones.
inline std::vector<std::string> values_for(const NumericOption& o, std::mt19937_64& rng) {
  std::vector<std::string> v = {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e308", "-1e308", "1e155",
                                "1e400", "", "fast", "0.1.2", "1e", "0x", "--", "1,5", "5 "};
  const double span = o.hi - o.lo;
  for (double x : {o.lo, o.hi, o.lo + 0.5 * span, o.lo - std::max(1e-6, 1e-6 * span), o.hi + std::max(1e-6, 1e-6 * span)})
    v.push_back(o.integer ? print("%.0f", std::round(x)) : print("%.17g", x));
  if (o.integer) v.insert(v.end(), {"1.5", "1e3", "010", "0x10", "18446744073709551615", "-1"});
  std::uniform_int_distribution<std::uint64_t> bits;
  std::uniform_real_distribution<double> near(o.lo - span, o.hi + span);
  for (int k = 0; k < 8; ++k) {
    double d = 0.0;
    if (k % 2 == 0) {
      const std::uint64_t b = bits(rng);
      std::memcpy(&d, &b, sizeof d);  // any exponent, any sign, NaN and infinities among them
    } else {
      d = near(rng);
    }
    v.push_back(o.integer && k % 4 == 1 ? print("%.0f", std::round(d)) : print(k % 3 ? "%.17g" : "%g", d));
  }
  return v;
}

/// Runs every hostile, edge and random value of every option (two processes at a time) and
/// expects each refused or accepted as `acceptable` says; also that both happened often.
inline void expect_each_value_accepted_exactly_when_in_range(const std::vector<NumericOption>& options,
                                                             const std::string& tag, std::uint64_t seed) {
  TempDir d(tag);
  std::mt19937_64 rng(seed);
  struct Case {
    const NumericOption* o;
    std::string value;
  };
  std::vector<Case> cases;
  for (const NumericOption& o : options)
    for (const std::string& v : values_for(o, rng)) cases.push_back({&o, v});
  std::mutex mu;
  std::vector<std::string> failures;
  int accepted = 0, refused = 0;
  const auto worker = [&](int which) {
    const fs::path scratch = d / (which == 0 ? "w0" : "w1");
    fs::create_directories(scratch);
    for (std::size_t k = static_cast<std::size_t>(which); k < cases.size(); k += 2) {
      const Case& c = cases[k];
      std::vector<std::string> args;
      for (std::string a : c.o->base) {
        if (a.rfind(kScratch, 0) == 0) a = scratch.string() + a.substr(kScratch.size());
        args.push_back(a);
      }
      args.push_back(c.o->name + "=" + c.value);  // one token: the value is never read as an option
      std::string out, err;
      const int rc = run_app(c.o->app, args, scratch, out, err, 120.0);
      const bool want = acceptable(*c.o, c.value);
      std::lock_guard lock(mu);
      (rc == c.o->accepted_status ? accepted : refused)++;
      if (want && rc != c.o->accepted_status)
        failures.push_back(c.o->name + "=" + c.value + " refused (" + std::to_string(rc) + "): " + err);
      if (!want && (rc != 2 || err.find(c.o->name) == std::string::npos))
        failures.push_back(c.o->name + "=" + c.value + " not refused with exit 2 and its name (" + std::to_string(rc) +
                           "): " + err);
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  std::ostringstream all;
  for (const std::string& f : failures) all << "\n  " << f;
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << cases.size() << all.str();
  EXPECT_GE(accepted, static_cast<int>(3 * options.size()));  // both sides exercised
  EXPECT_GE(refused, static_cast<int>(15 * options.size()));
}

/// Each option's line of its app's help says "in [lo, hi]".
inline void expect_help_states_each_range(const std::vector<NumericOption>& options) {
  TempDir d("help");
  std::map<std::vector<std::string>, std::string> helps;  // each help printed once
  for (const NumericOption& o : options) {
    std::vector<std::string> key = o.help;
    key.insert(key.begin(), o.app);
    if (!helps.count(key)) {
      std::string err;
      ASSERT_EQ(run_app(o.app, o.help, d.dir, helps[key], err), 0) << err;
    }
    const std::string& help = helps[key];
    const std::size_t at = help.find("  " + o.name + " ");
    ASSERT_NE(at, std::string::npos) << o.name;
    const char* f = o.integer ? "%.0f" : "%g";
    const std::string hi = o.hi > 1e15 ? std::string("9223372036854775807") : print(f, o.hi);
    const std::string range = "in [" + print(f, o.lo) + ", " + hi + "]";
    const std::string line = help.substr(at, help.find('\n', at) - at);
    EXPECT_NE(line.find(range), std::string::npos) << o.app << " " << range << " not in: " << line;
  }
}

}  // namespace hexplorer::test
