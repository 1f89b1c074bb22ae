// The leg's gait step in float (a microcontroller leg board) beside the same step in double,
// fed the same broadcasts: one leg's float state runs along with the six double legs of a
// walking gait (brain in double, ideal feet in the leg frame: support feet move with their
// commanded velocity, transfer feet are where their target is).  The float leg must make
// the same support/transfer decisions at the same ticks and keep its foot and its phase
// estimate within float's resolution of the double one (bounds below).  What it took: the
// models' defaults as S(...) (float-conversion), and a phase switch asked 1e-5 cycles past
// the boundary (kPhaseNudge): the 1e-9 before vanished in the float broadcast's rounding.
//
// Limitation (docs/gait.md): φ is unbounded; a float φ past ≈ 200 cycles (≈ 12 minutes of
// walking) resolves only 1.5e-5 cycles, below kPhaseNudge.  A float board must take φ
// relative to a recent reference.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gait_fixture.hpp"
#include "hexplorer/gait/cast.hpp"

namespace hexplorer {
namespace {

using gait::BodyInputs;

struct Drift {
  double max_foot = 0, max_phi = 0;
  int ticks = 0, support_mismatch = 0;
};

Drift run_float_beside_double(const BodyInputs& cmd, double seconds, int leg) {
  test::IdealFeetGait w;
  const gait::GaitModels& g = w.g;
  const std::size_t k1 = LegNumber(leg).slot().index();
  const gait::LegGaitModelTpl<float> mf = gait::gait_cast<float>(g.legs[k1]);
  gait::LegGaitStateTpl<float> sf;
  Vec3<float> foot_f = w.foot[k1].cast<float>();
  gait::leg_gait_reset(mf, sf, foot_f);
  const auto contact_f = [&] {
    return test::IdealFeetGait::contact(static_cast<double>(foot_f(1)), static_cast<double>(mf.y_support));
  };
  Drift d;
  const int gait_ticks = static_cast<int>(std::lround(seconds / g.brain.dt));
  for (int n = 0; n < gait_ticks; ++n) {
    const gait::GaitBroadcast b = gait::brain_step(g.brain, w.brain, cmd);
    std::array<double, 6> est{};
    std::array<bool, 6> valid{};
    for (std::size_t k = 0; k < 6; ++k) {
      est[k] = gait::leg_gait_step(g.legs[k], w.st[k], b, w.foot[k], w.contact(k)).phi_estimate;
      valid[k] = true;
    }
    const gait::LegGaitOutputTpl<float> of =
        gait::leg_gait_step(mf, sf, gait::gait_cast<float>(b), foot_f, contact_f());
    d.max_phi = std::max(d.max_phi, std::abs(static_cast<double>(of.phi_estimate) - est[k1]));
    gait::brain_collect(g.brain, w.brain, est, valid);
    for (int c = 0; c < 10; ++c) {
      const double t = 0.01 * (c + 1);
      w.move_feet(t);
      const gait::LegMotionCommandTpl<float> mcf =
          gait::leg_motion_command(mf, sf, foot_f, static_cast<float>(t), contact_f());
      foot_f = mcf.support ? Vec3<float>(foot_f + 0.01f * mcf.v_LegFoot) : mcf.p_target;
      d.max_foot = std::max(d.max_foot, (foot_f.cast<double>() - w.foot[k1]).norm());
      ++d.ticks;
      if (sf.phase.support != w.st[k1].phase.support) ++d.support_mismatch;
    }
  }
  return d;
}

TEST(GaitFloat, FloatLegFollowsTheDoubleLeg) {
  struct Case {
    const char* name;
    BodyInputs cmd;
  };
  const Case cases[] = {{"forward 2 cm/s", {0.02, 0, 0, 0}},
                        {"crab 60 deg", {0.01, 0.0173, 0, 0}},
                        {"rotate 0.1 rad/s", {0, 0, 0.1, 0}},
                        {"combined", {0.015, 0.005, 0.05, 0}}};
  for (const Case& c : cases)
    for (int leg : {1, 4}) {
      const Drift d = run_float_beside_double(c.cmd, 60.0, leg);
      std::printf("%-18s leg %d: foot drift max %.3g m, phase estimate %.3g cycles, support mismatch %d of %d "
                  "ticks\n",
                  c.name, leg, d.max_foot, d.max_phi, d.support_mismatch, d.ticks);
      // float resolves 0.2 m to 1.5e-8 m and φ ≈ 20 cycles to 2e-6 (the broadcast's φ is
      // rounded to that): measured ≤ 1.3 µm and 1.3e-6 cycles over 60 s; the bounds allow
      // 8× that, and no decision made apart (a switch a tick apart drifts by centimetres).
      EXPECT_LT(d.max_foot, 1e-5) << c.name << " leg " << leg;
      EXPECT_LT(d.max_phi, 1e-5) << c.name << " leg " << leg;
      EXPECT_EQ(d.support_mismatch, 0) << c.name << " leg " << leg;
    }
}

}  // namespace
}  // namespace hexplorer
