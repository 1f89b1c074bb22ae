// The lift-off lead of leg_gait_step: a support foot given a lead L lifts off with about L of
// its temporal kinematic margin (3.27) left, where without one it lifts at its boundary.  The
// shipped robot's gait walked kinematically (brain in double, ideal feet: support feet move
// with their commanded velocity, transfer feet are where their target is) for 30 s under
// rotations, translations at headings round the circle and a combined motion, every leg given
// the same lead; at each lift-off the foot's margin is measured where it stands.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gait_fixture.hpp"

namespace hexplorer {
namespace {

using gait::BodyInputs;

struct LiftOffs {
  int count = 0;
  double min_margin = 1e9;  ///< the smallest margin left at a lift-off [s]
};

LiftOffs walk(const BodyInputs& cmd, double lead, double seconds) {
  test::IdealFeetGait w;
  const gait::GaitModels& g = w.g;
  LiftOffs out;
  const int ticks = static_cast<int>(std::lround(seconds / g.brain.dt));
  for (int n = 0; n < ticks; ++n) {
    const gait::GaitBroadcast b = gait::brain_step(g.brain, w.brain, cmd);
    std::array<double, 6> est{};
    std::array<bool, 6> valid{};
    for (std::size_t k = 0; k < 6; ++k) {
      const bool was_support = !w.st[k].started || w.st[k].phase.support;
      est[k] = gait::leg_gait_step(g.legs[k], w.st[k], b, w.foot[k], w.contact(k), lead).phi_estimate;
      valid[k] = true;
      // Lift-offs of the walk (after the first 5 s: the start from rest lifts legs at will).
      if (was_support && !w.st[k].phase.support && b.tick > 50) {
        const gait::LegGaitModel& m = g.legs[k];
        const gait::MarginResult r = gait::temporal_margin(m.margin, gait::foot_motion(b.I, m.delta, m.rho), m.cwv,
                                                           Vec2<double>(w.foot[k](0), w.foot[k](2)), m.horizon,
                                                           m.boundary_tolerance);
        if (r.bounded && !r.outside) {
          ++out.count;
          out.min_margin = std::min(out.min_margin, r.t);
        }
      }
    }
    gait::brain_collect(g.brain, w.brain, est, valid);
    for (int c = 0; c < 10; ++c) w.move_feet(0.01 * (c + 1));
  }
  return out;
}

std::array<BodyInputs, 10> commands() {
  std::array<BodyInputs, 10> c{};
  for (int h = 0; h < 8; ++h) {
    const double a = h * M_PI / 4.0 + 0.2;  // headings round the circle, off the legs' axes
    c[static_cast<std::size_t>(h)] = BodyInputs{0.01 * std::cos(a), 0.01 * std::sin(a), 0.0, 0.0};
  }
  c[8] = BodyInputs{0.0, 0.0, 0.1, 0.0};
  c[9] = BodyInputs{0.006, -0.004, -0.05, 0.0};
  return c;
}

TEST(LiftOffLead, ASupportFootLiftsOffWithTheLeadOfItsMarginLeft) {
  constexpr double kLead = 0.2;
  for (const BodyInputs& cmd : commands()) {
    const LiftOffs with = walk(cmd, kLead, 30.0), without = walk(cmd, 0.0, 30.0);
    ASSERT_GT(with.count, 20) << cmd.vx << ", " << cmd.vz << ", " << cmd.wy;
    // The lead grows with the support's progress φ_S, a little short of 1 at the broadcast
    // that asks for the lift-off (measured: 0.197 s at least of 0.2): a twentieth of slack.
    EXPECT_GE(with.min_margin, 0.95 * kLead) << cmd.vx << ", " << cmd.vz << ", " << cmd.wy;
    // Without it the tightest foot lifts at its boundary, within two ticks of it.
    EXPECT_LT(without.min_margin, 0.05) << cmd.vx << ", " << cmd.vz << ", " << cmd.wy;
    std::printf("command (%.4f, %.4f, %.3f): %d lift-offs, least margin left %.3f s (without the lead %.3f s)\n",
                cmd.vx, cmd.vz, cmd.wy, with.count, with.min_margin, without.min_margin);
  }
}

}  // namespace
}  // namespace hexplorer
