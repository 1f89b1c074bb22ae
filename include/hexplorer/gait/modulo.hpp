#pragma once
/// \file modulo.hpp
/// The mathematical modulo the gait laws are written with, and circular distances.
///
/// `mod(x, y)` is the mathematical modulo with its result in [0, y) for every real x
/// (SPEC §3).  Erratum, thesis eq. 3.4: for x < 0 the printed branch
/// ⌈|x|/y⌉·y − x lies outside [0, y) (x = −0.25, y = 1 gives 1.25); the intended branch is
/// ⌈|x|/y⌉·y + x, which equals x − ⌊x/y⌋·y, the single formula used here.
///
/// π enters as S(kPi<double>): `kPi<S>` is constexpr and so cannot hold a ceres::Jet.
/// Real-time safe: no allocation, no exceptions, no loops.  Templated on the scalar S
/// (double, float, ceres::Jet: `floor` is found by ADL, branches use `value_of`).
#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::gait {

/// x mod y in [0, y) for y > 0 (eq. 3.4, corrected).
/// Rounding can make x − ⌊x/y⌋·y equal to y for x a hair below a multiple of y
/// (e.g. x = −1e-17, y = 1); that case is folded to 0 so the result is always < y.
/// A non-finite x or y gives a non-finite result (no NaN is hidden).
template <typename S>
S mod(const S& x, const S& y) noexcept {
  using std::floor;
  S r = x - floor(x / y) * y;
  if (value_of(r) >= value_of(y)) r = r - y;   // rounding at the top edge
  if (value_of(r) < 0.0) r = r + y;            // and, for safety, at the bottom
  return r;
}

/// x mod 1 in [0, 1): the phase wrap of eqs. 3.14–3.20.
template <typename S>
S mod1(const S& x) noexcept {
  return mod(x, S(1));
}

/// x mod 2π in [0, 2π): the angle wrap of eq. 3.17.
template <typename S>
S mod2pi(const S& x) noexcept {
  return mod(x, S(2) * S(kPi<double>));
}

/// Signed shortest difference a − b on the unit circle of phases, in [−½, ½).
template <typename S>
S phase_difference(const S& a, const S& b) noexcept {
  return mod1(a - b + S(0.5)) - S(0.5);
}

/// Shortest distance between two phases on the unit circle, in [0, ½].
template <typename S>
S phase_distance(const S& a, const S& b) noexcept {
  using std::abs;
  return abs(phase_difference(a, b));
}

}  // namespace hexplorer::gait
