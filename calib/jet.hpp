#pragma once
/// \file jet.hpp
/// ceres::Jet as a scalar of the header-only kinematics (private to calib/).
///
/// The templated core branches on plain values through `value_of(s)` (scalar.hpp); a
/// non-arithmetic scalar provides an overload found by argument-dependent lookup.  This one
/// lives in namespace ceres, the Jet's own, so ADL finds it from inside hexplorer's templates.
/// Nested jets (Jet<Jet<double, M>, N>) recurse to the innermost value.
#include <ceres/jet.h>

#include "hexplorer/kinematics/scalar.hpp"

namespace ceres {

template <typename T, int N>
double value_of(const Jet<T, N>& j) noexcept {
  using hexplorer::value_of;
  return value_of(j.a);
}

}  // namespace ceres
