// The report's walk metrics from telemetry rows (sim/walk_metrics.cpp): the rotation is the
// yaw turned, counted once through the ±π seam of a backend whose yaw is an angle in
// (−π, π] (Bullet's), and both ways when the body turns back.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hexplorer/sim/walk_metrics.hpp"

namespace {

using hexplorer::sim::TelemetryRow;
using hexplorer::sim::WalkMetricsAccumulator;

constexpr double kPi = std::numbers::pi;

/// The rotation of rows whose yaw goes `yaw(k)` for k = 0 … n, reported wrapped into
/// (−π, π] when `wrapped`.
template <class Yaw>
double rotation(int n, Yaw yaw, bool wrapped) {
  WalkMetricsAccumulator acc;
  for (int k = 0; k <= n; ++k) {
    TelemetryRow r;
    r.t = 0.01 * k;
    const double a = yaw(k);
    r.body_yaw = wrapped ? std::remainder(a, 2.0 * kPi) : a;
    acc.add(r);
  }
  return acc.result().rotation_rad;
}

TEST(WalkMetrics, ATurnThroughTheSeamAtPlusMinusPiCountsTheYawTurnedOnce) {
  // 7 rad at 0.15 rad/s (0.0015 rad a row), both ways, from several starting yaws: the
  // wrapped yaw gives what the unwrapped one does.
  for (double start : {0.0, 3.0, -3.1, kPi}) {
    for (double sense : {1.0, -1.0}) {
      const auto yaw = [&](int k) { return start + sense * 0.0015 * k; };
      EXPECT_NEAR(rotation(4667, yaw, true), 0.0015 * 4667, 1e-9) << start << " " << sense;
      EXPECT_NEAR(rotation(4667, yaw, false), 0.0015 * 4667, 1e-9) << start << " " << sense;
    }
  }
}

TEST(WalkMetrics, AWobbleAcrossTheSeamCountsBothWays) {
  // ±0.2 rad about π, 10 rows a swing: 0.4 rad a swing, 20 swings.
  const auto yaw = [](int k) {
    const int s = (k / 10) % 2, i = k % 10;
    return kPi + (s == 0 ? -0.2 + 0.04 * i : 0.2 - 0.04 * i);
  };
  EXPECT_NEAR(rotation(199, yaw, true), rotation(199, yaw, false), 1e-9);
  EXPECT_NEAR(rotation(199, yaw, false), 19 * 0.4 + 9 * 0.04, 1e-9);
}

}  // namespace
