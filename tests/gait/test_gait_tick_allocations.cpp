// The 10 Hz gait tick (brain step, six leg steps with margins and footholds, the brain's
// phase update) and the 100 Hz motion commands allocate nothing: counted by replacing the
// global operator new for this test binary.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "gait_fixture.hpp"
#include "hexplorer/gait/five_leg_models.hpp"

using hexplorer::test::g_allocations;
using hexplorer::test::g_counting;



namespace hexplorer {
namespace {

TEST(GaitTick, ThousandTicksAllocateNothing) {
  for (gait::MarginMethod margin :
       {gait::MarginMethod::kFirstOrder, gait::MarginMethod::kQuadratic, gait::MarginMethod::kExact})
    for (gait::FootholdMethod foothold : {gait::FootholdMethod::kCircle, gait::FootholdMethod::kMargin}) {
      gait::GaitConfig c;
      c.margin = margin;
      c.foothold = foothold;
      const gait::GaitModels g = test::shipped_gait(c);
      gait::BrainState brain;
      gait::brain_reset(g.brain, brain);
      std::array<gait::LegGaitState, 6> legs{};
      std::array<Eigen::Vector3d, 6> feet{};
      for (int i = 0; i < 6; ++i) {
        const gait::LegGaitModel& m = g.legs[static_cast<std::size_t>(i)];
        feet[static_cast<std::size_t>(i)] = Eigen::Vector3d(m.centre(0), m.y_support, m.centre(1));
        gait::leg_gait_reset(m, legs[static_cast<std::size_t>(i)], feet[static_cast<std::size_t>(i)]);
      }
      g_allocations = 0;
      g_counting = true;
      double sink = 0.0;
      for (int tick = 0; tick < 1000; ++tick) {
        // A command that turns and changes heading, so legs switch and footholds move.
        const double s = 0.001 * tick;
        const gait::BodyInputs raw{0.015 * std::cos(s), 0.015 * std::sin(s), 0.05 * std::cos(3 * s), 0.0};
        const gait::GaitBroadcast b = gait::brain_step(g.brain, brain, raw);
        std::array<double, 6> est{};
        std::array<bool, 6> valid{};
        for (std::size_t i = 0; i < 6; ++i) {
          const gait::LegGaitOutput o = gait::leg_gait_step(g.legs[i], legs[i], b, feet[i], false);
          est[i] = o.phi_estimate;
          valid[i] = true;
          const gait::LegMotionCommand cmd = gait::leg_motion_command(g.legs[i], legs[i], feet[i], 0.05);
          // Follow the command crudely so the feet move through the workspace.
          if (cmd.support) feet[i] += cmd.v_LegFoot * b.dt;
          else feet[i] = cmd.p_target;
          sink += feet[i].sum();
        }
        gait::brain_collect(g.brain, brain, est, valid);
      }
      g_counting = false;
      EXPECT_EQ(g_allocations.load(), 0) << gait::margin_method_name(margin) << " / "
                                         << gait::foothold_method_name(foothold);
      EXPECT_TRUE(std::isfinite(sink));
      EXPECT_GT(brain.phi, 1.0);  // the gait really cycled
    }
}

// The same with the five-leg models (leg 5 parked: the five-leg ψ, the shrunk CWVs, the
// six-leg CWV as the transfer targets' region, β from the ungoverned command).
TEST(GaitTick, FiveLegTicksAllocateNothing) {
  const gait::GaitModels six = test::shipped_gait();
  std::array<gait::FiveLegPlan, 6> plans;
  std::string why;
  ASSERT_TRUE(gait::make_five_leg_plans(test::shipped_robot(), six, {}, plans, &why)) << why;
  const gait::GaitModels& g = plans[4].models;
  gait::BrainState brain;
  gait::brain_reset(g.brain, brain);
  std::array<gait::LegGaitState, 6> legs{};
  std::array<Eigen::Vector3d, 6> feet{};
  for (std::size_t i = 0; i < 6; ++i) {
    const gait::LegGaitModel& m = g.legs[i];
    feet[i] = Eigen::Vector3d(m.centre(0), m.y_support, m.centre(1));
    gait::leg_gait_reset(m, legs[i], feet[i]);
  }
  g_allocations = 0;
  g_counting = true;
  double sink = 0.0;
  for (int tick = 0; tick < 1000; ++tick) {
    const double s = 0.001 * tick;
    const gait::BodyInputs raw{0.01 * std::cos(s), 0.01 * std::sin(s), 0.02 * std::cos(3 * s), 0.0};
    const gait::GaitBroadcast b = gait::brain_step(g.brain, brain, raw);
    std::array<double, 6> est{};
    std::array<bool, 6> valid{};
    for (std::size_t i = 0; i < 6; ++i) {
      if (i == 4) continue;  // parked: no estimate
      const gait::LegGaitOutput o = gait::leg_gait_step(g.legs[i], legs[i], b, feet[i], false);
      est[i] = o.phi_estimate;
      valid[i] = true;
      const gait::LegMotionCommand cmd = gait::leg_motion_command(g.legs[i], legs[i], feet[i], 0.05);
      if (cmd.support) feet[i] += cmd.v_LegFoot * b.dt;
      else feet[i] = cmd.p_target;
      sink += feet[i].sum();
    }
    gait::brain_collect(g.brain, brain, est, valid);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GT(brain.phi, 1.0);
}

}  // namespace
}  // namespace hexplorer
