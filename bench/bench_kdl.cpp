// Reference: KDL's recursive FK on the serial equivalent of the leg (hip θ3 about the
// vertical, then θ1 and θ2 in the leg plane: thigh R1, coupler-and-shank R2), the solver a
// serial-chain library would use.  Our parallel-leg FK (a Newton solve) should still beat
// it by 2×.
#include <benchmark/benchmark.h>

#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "hexplorer/kinematics/kinematics.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

KDL::Chain serial_leg(const LegGeometry& g) {
  using KDL::Frame;
  using KDL::Joint;
  using KDL::Segment;
  using KDL::Vector;
  KDL::Chain c;
  // Thesis axes: y up, leg plane (v, w) = (x, y) at θ3 = 0, θ1/θ2 about +z.
  c.addSegment(Segment(Joint(Joint::RotY), Frame(Vector(g.R7, g.R6, 0))));
  c.addSegment(Segment(Joint(Joint::RotZ), Frame(Vector(g.R1, 0, 0))));
  c.addSegment(Segment(Joint(Joint::RotZ), Frame(Vector(0, -g.R2, 0))));
  return c;
}

void BM_KdlChainFkSolverPos(benchmark::State& state) {
  const LegGeometry g = bench::shipped_robot().legs[0].geometry;
  const KDL::Chain chain = serial_leg(g);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray q(3);
  KDL::Frame out;
  int i = 0;
  for (auto _ : state) {
    const double s = 1e-3 * (i++ & 255);
    q(0) = 0.1 + s;
    q(1) = 0.05 + s;
    q(2) = 0.02 - s;  // relative angle θ2 − θ1 in the serial chain
    const int rc = fk.JntToCart(q, out);
    benchmark::DoNotOptimize(rc);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_KdlChainFkSolverPos);

}  // namespace
}  // namespace hexplorer
