// The report's walk metrics from telemetry rows (sim/walk_metrics.cpp): the rotation is the
// yaw turned, counted once through the ±π seam of a backend whose yaw is an angle in
// (−π, π] (Bullet's), and both ways when the body turns back; the time without static
// support is the rows' time with fewer than 3 grounded feet or S_M ≤ 0 over them.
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

/// A row at time `t` with feet 1 … `grounded` grounded and S_M `margin` over them.
TelemetryRow support_row(double t, int grounded, double margin) {
  TelemetryRow r;
  r.t = t;
  for (int i = 0; i < 6; ++i) r.legs[static_cast<std::size_t>(i)].grounded = i < grounded;
  r.ground_margin = margin;
  return r;
}

TEST(WalkMetrics, TheTimeWithoutStaticSupportCountsRowsWithFewerThanThreeFeetOrNoMargin) {
  WalkMetricsAccumulator acc;
  int k = 0;
  const auto add = [&](int n, int grounded, double margin) {
    for (int i = 0; i < n; ++i) acc.add(support_row(0.01 * k++, grounded, margin));
  };
  add(100, 4, 0.3);   // supported (the first row is the reference and counts no time)
  add(7, 2, 0.0);     // 2 feet grounded: 70 ms
  add(50, 3, 0.05);   // 3 feet, the centre of mass inside
  add(4, 4, -0.02);   // 4 feet, the centre of mass outside them: 40 ms
  add(3, 3, 0.0);     // on an edge: not inside, 30 ms
  add(20, 5, 0.4);
  const auto m = acc.result();
  EXPECT_NEAR(m.unsupported_time, 0.14, 1e-9);
  EXPECT_EQ(m.min_grounded_legs, 2);
}

TEST(WalkMetrics, AWalkOnSupportThroughoutHasNoTimeWithoutIt) {
  WalkMetricsAccumulator acc;
  for (int k = 0; k < 500; ++k) acc.add(support_row(0.01 * k, 3 + k % 4, 0.01 + 0.001 * (k % 7)));
  EXPECT_EQ(acc.result().unsupported_time, 0.0);
}

}  // namespace
