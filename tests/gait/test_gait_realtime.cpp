// Real-time contract of the gait laws: no heap allocation on the tick path.
// Global operator new is replaced to count allocations inside a guarded scope.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <array>
#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include <gtest/gtest.h>

#include "hexplorer/gait/butterworth.hpp"
#include "hexplorer/gait/crab_angle.hpp"
#include "hexplorer/gait/duty_factor.hpp"
#include "hexplorer/gait/phase.hpp"
#include "hexplorer/gait/relative_phase.hpp"
#include "hexplorer/gait/stability_margin.hpp"

using hexplorer::test::g_allocations;
using hexplorer::test::g_counting;



namespace {

using namespace hexplorer::gait;  // NOLINT: test brevity

TEST(GaitRealtime, CounterSeesAllocations) {
  const long before = g_allocations.load();
  std::string s(100, 'x');  // beyond the small-string buffer
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_EQ(s.size(), 100u);
}

TEST(GaitRealtime, TickPathDoesNotAllocate) {
  const auto input_filter = design_butterworth_lowpass(0.6, 10.0);  // configuration time
  ButterworthBank<double, 4> bank;
  butterworth_reset(input_filter, bank, {0.0, 0.0, 0.0, -0.24});
  std::array<GroundPoint<double>, kMaxSupportFeet> feet{};
  for (std::size_t k = 0; k < kMaxSupportFeet; ++k)
    feet[k] = GroundPoint<double>(0.3 * std::cos(static_cast<double>(k) * 1.0471975511965976),
                                  0.3 * std::sin(static_cast<double>(k) * 1.0471975511965976));
  double phi = 0.0, checksum = 0.0;

  const long before = g_allocations.load();
  for (int tick = 0; tick < 1000; ++tick) {
    const std::array<double, 4> input{0.02, 0.01 * std::sin(0.01 * tick), 0.05, -0.24};
    const std::array<double, 4> I = butterworth_step(input_filter, bank, input);
    const double alpha = crab_angle_or_hold(I[0], I[1], 0.0, 1e-4);
    const double beta = duty_factor(I[0], I[1], I[2], 0.35, 0.05);
    const std::array<double, 6> psi = relative_phases(alpha, beta);
    std::array<bool, kMaxSupportFeet> support{};
    for (std::size_t k = 0; k < 6; ++k) {
      const LegPhaseState<double> st = calc_leg_phase_state(phi, psi[k], beta);
      support[k] = st.support;
      checksum += st.phi_S + st.phi_T;
    }
    checksum += stability_margin(support_polygon(feet, support), GroundPoint<double>(0, 0), 0.3);
    phi = advance_kinematic_phase(phi, 0.1, 8.0);
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
