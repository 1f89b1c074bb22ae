#pragma once
/// \file scalar.hpp
/// Scalar customization points shared by the templated kinematics and gait code.
///
/// Everything in the header-only core is templated on a scalar `S` (`double` on a PC,
/// `float` on a microcontroller, `ceres::Jet` inside calibration).  Branches such as
/// convergence tests or pivot choices need the plain value of a scalar; `value_of(s)`
/// gives it.  A non-arithmetic scalar provides an overload of `value_of` found by ADL
/// (e.g. `calib/` defines one for `ceres::Jet`).
#include <cmath>
#include <limits>
#include <type_traits>

namespace hexplorer {

/// Plain value of an arithmetic scalar (identity).
template <typename S>
  requires std::is_arithmetic_v<S>
constexpr double value_of(S s) noexcept {
  return static_cast<double>(s);
}

/// The value of pi in an arithmetic type.  Generic code that may run on autodiff scalars
/// (not constexpr-constructible) writes S(kPi<double>).
template <typename S>
  requires std::is_arithmetic_v<S>
constexpr S kPi = S(3.14159265358979323846);

/// Machine epsilon of the scalar's value type (double for autodiff scalars).
template <typename S>
constexpr double epsilon_of() noexcept {
  if constexpr (std::is_arithmetic_v<S>) {
    return static_cast<double>(std::numeric_limits<S>::epsilon());
  } else {
    return std::numeric_limits<double>::epsilon();
  }
}

namespace detail {
template <typename S>
bool finite_value(const S& s) {
  return std::isfinite(value_of(s));
}
template <typename S>
double abs_value(const S& s) {
  const double v = value_of(s);
  return v < 0 ? -v : v;
}
}  // namespace detail

}  // namespace hexplorer
