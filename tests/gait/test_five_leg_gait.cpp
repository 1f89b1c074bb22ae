// The five-leg wave gait's phases (gait/five_leg_phase.hpp) and models
// (gait/five_leg_models.hpp): properties over every parked leg, the duty-factor range and
// the whole cycle.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "gait_fixture.hpp"
#include "hexplorer/gait/five_leg_models.hpp"
#include "hexplorer/gait/five_leg_phase.hpp"
#include "hexplorer/gait/phase.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace {

using namespace hexplorer;
using namespace hexplorer::gait;

// For every parked leg, β ∈ [4/5, 1) and φ over the cycle: at most one of the five legs is
// in transfer (eq. 3.21 on the five-leg ψ), so four feet are down, and the parked leg is
// never among them.
TEST(FiveLegPhase, AtMostOneLegInTransferForEveryDutyFactorAndPhase) {
  for (int sense : {1, -1})
  for (int g = 1; g <= 6; ++g)
    for (double beta = kFiveLegMinDutyFactor; beta < 1.0; beta += 0.005)
      for (int n = 0; n < 2000; ++n) {
        const double phi = n / 2000.0 + 17.0;
        int transfer = 0;
        for (int i = 1; i <= 6; ++i) {
          if (i == g) continue;
          const LegPhaseState<double> s =
              calc_leg_phase_state(phi, five_leg_relative_phase<double>(i, g, sense), beta);
          if (!s.support) ++transfer;
        }
        ASSERT_LE(transfer, 1) << "parked " << g << " sense " << sense << " beta " << beta << " phi " << phi;
      }
}

// Below 4/5 two transfers overlap somewhere in the cycle: the bound is tight.
TEST(FiveLegPhase, BelowFourFifthsTwoTransfersOverlap) {
  const double beta = kFiveLegMinDutyFactor - 0.01;
  int worst = 0;
  for (int n = 0; n < 2000; ++n) {
    int transfer = 0;
    for (int i = 2; i <= 6; ++i)
      if (!calc_leg_phase_state(n / 2000.0, five_leg_relative_phase<double>(i, 1), beta).support) ++transfer;
    worst = std::max(worst, transfer);
  }
  EXPECT_EQ(worst, 2);
}

// The sequence runs once round the ring from the gap: places 0 … 4 are the five other legs,
// each once, and the start phase has every leg in support with the first about to lift.
TEST(FiveLegPhase, SequenceVisitsTheFiveOtherLegsOnceAndStartsWithAllDown) {
  for (int sense : {1, -1})
    for (int g = 1; g <= 6; ++g) {
      std::array<int, 7> seen{};
      for (int k = 0; k < 5; ++k) {
        const int leg = five_leg_sequence_leg(k, g, sense);
        ASSERT_NE(leg, g);
        ASSERT_EQ(five_leg_sequence_index(leg, g, sense), k);
        ++seen[static_cast<std::size_t>(leg)];
      }
      // Place 0 is the gap's neighbour on the sense's side.
      EXPECT_EQ(five_leg_sequence_leg(0, g, sense), sense > 0 ? g % 6 + 1 : (g + 4) % 6 + 1);
      for (int i = 1; i <= 6; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i == g ? 0 : 1);
      for (int i = 1; i <= 6; ++i) {
        if (i == g) continue;
        EXPECT_TRUE(calc_leg_phase_state(kFiveLegStartPhase, five_leg_relative_phase<double>(i, g, sense),
                                         kFiveLegMinDutyFactor).support);
      }
    }
}

class FiveLegModels : public ::testing::Test {
 protected:
  void SetUp() override {
    six = test::shipped_gait();
    std::string why;
    ASSERT_TRUE(make_five_leg_plans(test::shipped_robot(), six, config, plans, &why)) << why;
  }
  GaitModels six;
  FiveLegConfig config;
  std::array<FiveLegPlan, 6> plans;
};

// Every remaining leg's five-leg CWV lies inside its six-leg CWV (so the five-leg footholds
// and strokes are reachable) and keeps at least min_cwv_scale of it.
TEST_F(FiveLegModels, ShrunkWorkspacesLieInsideTheSixLegOnes) {
  for (const FiveLegPlan& p : plans)
    for (int j = 1; j <= 6; ++j) {
      const std::size_t k = static_cast<std::size_t>(j - 1);
      EXPECT_EQ(p.models.legs[k].parked_leg, p.parked);
      if (j == p.parked) continue;
      EXPECT_GE(p.cwv_scale[k], config.min_cwv_scale - 1e-12);
      for (int v = 0; v < kWorkspaceVertices; ++v)
        EXPECT_TRUE(contains(six.legs[k].cwv, Eigen::Vector2d(p.models.legs[k].cwv.vertex.col(v)), 1e-12))
            << "parked " << p.parked << " leg " << j << " vertex " << v;
      EXPECT_TRUE(contains(p.models.legs[k].cwv, p.models.legs[k].centre));
    }
}

// The body offset points away from the gap (toward the centroid of the five remaining
// workspace centres) and the brain lets through only β ≥ 4/5 plus its margin.
TEST_F(FiveLegModels, BodyShiftPointsTowardTheFiveFootholdCentroid) {
  for (const FiveLegPlan& p : plans) {
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int j = 1; j <= 6; ++j)
      if (j != p.parked)
        centroid += five_leg_body_from_leg(six.legs[static_cast<std::size_t>(j - 1)],
                                           six.legs[static_cast<std::size_t>(j - 1)].centre) / 5.0;
    ASSERT_GT(p.body_shift.norm(), 0.0);
    EXPECT_GT(p.body_shift.normalized().dot(centroid.normalized()), std::cos(1e-6));
    EXPECT_LE(p.body_shift.norm(), centroid.norm() + 1e-12);
    EXPECT_DOUBLE_EQ(p.models.brain.beta_min, kFiveLegDutyFactorFloor);
    EXPECT_GT(p.models.brain.beta_min, kFiveLegMinDutyFactor);
  }
}

// With the feet on the shifted centres, the COM (body axis) lies inside every four-leg
// support polygon; the plan's own figure is the conservative (anywhere in the CWVs) one, so
// the centres' margin is at least it.
TEST_F(FiveLegModels, EveryFourLegPolygonHoldsTheComOnTheCentres) {
  double length = 0.0;
  for (const LegGaitModel& m : six.legs) length += five_leg_body_from_leg(m, m.centre).norm() / 6.0;
  for (const FiveLegPlan& p : plans)
    for (int lifted = 1; lifted <= 6; ++lifted) {
      if (lifted == p.parked) continue;
      std::array<GroundPoint<double>, kMaxSupportFeet> feet{};
      std::array<bool, kMaxSupportFeet> on{};
      for (int j = 1; j <= 6; ++j) {
        const std::size_t k = static_cast<std::size_t>(j - 1);
        feet[k] = five_leg_body_from_leg(p.models.legs[k], p.models.legs[k].centre);
        on[k] = j != p.parked && j != lifted;
      }
      const double sm = stability_margin(support_polygon(feet, on), GroundPoint<double>(0, 0), length);
      EXPECT_GT(sm, 0.0) << "parked " << p.parked << " lifted " << lifted;
      EXPECT_GE(sm, p.design_margin - 1e-12) << "parked " << p.parked << " lifted " << lifted;
    }
}

}  // namespace
