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

struct TickRun {
  long allocations = 0;
  double sink = 0.0;
  double phi = 0.0;
};

/// A thousand gait ticks (brain step, the legs' steps and motion commands, the brain's
/// collect) with the feet following the commands crudely, leg `parked` (0: none) left out,
/// under a command of speed `v` and yaw amplitude `w` that turns and changes heading (legs
/// switch, footholds move); the allocations counted over the ticks only.
TickRun thousand_ticks(const gait::GaitModels& g, int parked, double v, double w) {
  gait::BrainState brain;
  gait::brain_reset(g.brain, brain);
  std::array<gait::LegGaitState, 6> legs{};
  std::array<Eigen::Vector3d, 6> feet{};
  for (std::size_t i = 0; i < 6; ++i) {
    const gait::LegGaitModel& m = g.legs[i];
    feet[i] = Eigen::Vector3d(m.centre(0), m.y_support, m.centre(1));
    gait::leg_gait_reset(m, legs[i], feet[i]);
  }
  TickRun r;
  g_allocations = 0;
  g_counting = true;
  for (int tick = 0; tick < 1000; ++tick) {
    const double s = 0.001 * tick;
    const gait::BodyInputs raw{v * std::cos(s), v * std::sin(s), w * std::cos(3 * s), 0.0};
    const gait::GaitBroadcast b = gait::brain_step(g.brain, brain, raw);
    std::array<double, 6> est{};
    std::array<bool, 6> valid{};
    for (std::size_t i = 0; i < 6; ++i) {
      if (static_cast<int>(i) + 1 == parked) continue;  // parked: no estimate
      const gait::LegGaitOutput o = gait::leg_gait_step(g.legs[i], legs[i], b, feet[i], false);
      est[i] = o.phi_estimate;
      valid[i] = true;
      const gait::LegMotionCommand cmd = gait::leg_motion_command(g.legs[i], legs[i], feet[i], 0.05);
      if (cmd.support) feet[i] += cmd.v_LegFoot * b.dt;
      else feet[i] = cmd.p_target;
      r.sink += feet[i].sum();
    }
    gait::brain_collect(g.brain, brain, est, valid);
  }
  g_counting = false;
  r.allocations = static_cast<long>(g_allocations.load());
  r.phi = brain.phi;
  return r;
}

TEST(GaitTick, ThousandTicksAllocateNothing) {
  for (gait::MarginMethod margin :
       {gait::MarginMethod::kFirstOrder, gait::MarginMethod::kQuadratic, gait::MarginMethod::kExact})
    for (gait::FootholdMethod foothold : {gait::FootholdMethod::kCircle, gait::FootholdMethod::kMargin}) {
      gait::GaitConfig c;
      c.margin = margin;
      c.foothold = foothold;
      const TickRun r = thousand_ticks(test::shipped_gait(c), 0, 0.015, 0.05);
      EXPECT_EQ(r.allocations, 0) << gait::margin_method_name(margin) << " / " << gait::foothold_method_name(foothold);
      EXPECT_TRUE(std::isfinite(r.sink));
      EXPECT_GT(r.phi, 1.0);  // the gait really cycled
    }
}

// The same with the five-leg models (leg 5 parked: the five-leg ψ, the shrunk CWVs, the
// six-leg CWV as the transfer targets' region, β from the ungoverned command).
TEST(GaitTick, FiveLegTicksAllocateNothing) {
  std::array<gait::FiveLegPlan, 6> plans;
  std::string why;
  ASSERT_TRUE(gait::make_five_leg_plans(test::shipped_robot(), test::shipped_gait(), {}, plans, &why)) << why;
  const TickRun r = thousand_ticks(plans[4].models, 5, 0.01, 0.02);
  EXPECT_EQ(r.allocations, 0);
  EXPECT_TRUE(std::isfinite(r.sink));
  EXPECT_GT(r.phi, 1.0);
}

}  // namespace
}  // namespace hexplorer
