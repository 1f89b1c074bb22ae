// What a description must satisfy that neither part can check alone: the mechanism of the
// extension assembles, and every pose it can reach lies inside the URDF's limits of the
// modelling joints (description_internal.hpp `validate_leg`; `modelling_joint_ranges` of
// robot_description.hpp).
#include <array>
#include <cmath>
#include <vector>

#include "description_internal.hpp"
#include "hexplorer/kinematics/coordinates.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::description {
namespace {

// Where the extremes are.  On the leg's branch the map (L1, L2) → (θ1, θ2) is smooth and
// its Jacobian is invertible: it is the inverse of ∂(L1, L2)/∂(θ1, θ2), whose determinant
// keeps one sign on the branch (checked at every pose solved here).  θ1 and θ2 − θ1 are
// linear in (θ1, θ2) with a nonzero gradient c, so their gradient in (L1, L2), Jᵀc, never
// vanishes: no point inside the box is an extremum, and the extremes (the box is compact)
// lie on its boundary.  On an edge they are at a corner or where the derivative along the
// edge vanishes: each edge is sampled every kEdgeStep (172 samples over the 43 mm stroke;
// the angles bend on the scale of the links, tens of centimetres, so between a sample's
// neighbours an angle has one extremum at most) and the best sample inside it refined by
// golden-section search over its two neighbouring intervals,
// to kRefineTol in the screw lengths.  Every pose is solved to kSolveTol (the loop
// closure's residual as a length), so an angle is good to ≈ 1e-13 rad.  A grid over the
// whole box (kGridStep) checks the premise: should a grid pose go beyond the boundary's
// extremes, it is the extreme reported.
constexpr double kEdgeStep = 2.5e-4;  // [m]
constexpr double kGridStep = 1e-3;    // [m]
constexpr double kRefineTol = 1e-12;  // [m]
constexpr double kSolveTol = 1e-14;   // [m]

/// The k-th of n + 1 points from a to b, b itself exactly at k = n (a corner is a corner).
double lerp(double a, double b, int k, int n) {
  return k == n ? b : a + (b - a) * k / n;
}

/// One pose of the joint box on the leg's branch.
struct Pose {
  double L1 = 0.0, L2 = 0.0;
  NaturalCoords x;
  std::array<double, 2> q{};  ///< the modelling joints: θ1, θ2 − θ1
};

/// Solves the pose at (L1, L2) by Newton from `start` (a neighbouring pose's solution);
/// false if it does not converge or lands on the other side of the lock-up fold.
bool solve_pose(const LegGeometry& g, double L1, double L2, const NaturalCoords& start,
                Pose& out) {
  NaturalCoords x = start;
  FkOptions o;
  o.max_iterations = 20;
  o.tolerance = kSolveTol;
  if (!solve_natural(g, L1, L2, x, o).converged()) return false;
  if (!(actuation_determinant(g, x) * g.assembly_sign > 0.0)) return false;
  const ModellingCoords m = modelling_from_natural(g, x, 0.0);
  out = Pose{L1, L2, x, {m.theta1, m.theta2 - m.theta1}};
  return true;
}

/// The running extremes: [joint][0] the minimum, [joint][1] the maximum.
class Extremes {
 public:
  explicit Extremes(const Pose& first) {
    for (int j = 0; j < 2; ++j)
      for (int e = 0; e < 2; ++e) at(j, e) = JointExtreme{first.q[uz(j)], first.L1, first.L2};
  }
  /// +1 for a maximum, −1 for a minimum: sense(e) · value is what extreme e maximizes.
  static double sense(int e) { return e == 0 ? -1.0 : 1.0; }
  JointExtreme& at(int j, int e) { return x_[uz(j)][uz(e)]; }
  const JointExtreme& at(int j, int e) const { return x_[uz(j)][uz(e)]; }
  void take(const Pose& p) {
    for (int j = 0; j < 2; ++j)
      for (int e = 0; e < 2; ++e)
        if (sense(e) * p.q[uz(j)] > sense(e) * at(j, e).value)
          at(j, e) = JointExtreme{p.q[uz(j)], p.L1, p.L2};
  }
  ModellingJointRanges ranges() const {
    return ModellingJointRanges{at(0, 0), at(0, 1), at(1, 0), at(1, 1)};
  }

 private:
  static std::size_t uz(int i) { return static_cast<std::size_t>(i); }
  std::array<std::array<JointExtreme, 2>, 2> x_{};
};

/// Golden-section search of sense · q[j] over the edge a + s (b − a), s ∈ [s0, s1], warm-
/// started from `near` (a sample inside the bracket); false if a pose fails to solve.
bool refine(const LegGeometry& g, const std::array<double, 2>& a, const std::array<double, 2>& b,
            double s0, double s1, int j, double sense, const Pose& near, Extremes& out) {
  const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  const auto solve = [&](double s, Pose& p) {
    return solve_pose(g, a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), near.x, p);
  };
  double c = s1 - r * (s1 - s0), d = s0 + r * (s1 - s0);
  Pose pc, pd;
  if (!solve(c, pc) || !solve(d, pd)) return false;
  for (int it = 0; it < 200 && (s1 - s0) * length > kRefineTol; ++it) {
    if (sense * pc.q[static_cast<std::size_t>(j)] > sense * pd.q[static_cast<std::size_t>(j)]) {
      s1 = d, d = c, pd = pc;
      c = s1 - r * (s1 - s0);
      if (!solve(c, pc)) return false;
    } else {
      s0 = c, c = d, pc = pd;
      d = s0 + r * (s1 - s0);
      if (!solve(d, pd)) return false;
    }
  }
  out.take(pc);
  out.take(pd);
  return true;
}

}  // namespace

std::optional<ModellingJointRanges> modelling_joint_ranges(const LegGeometry& g) {
  if (g.assembly_sign == 0) return std::nullopt;
  Pose home;
  if (!solve_pose(g, g.L1_min, g.L2_min, g.home, home)) return std::nullopt;
  Extremes ext(home);

  // The boundary: the four edges from the home corner, each walked warm-started.
  const std::array<std::array<double, 2>, 5> corners{{{g.L1_min, g.L2_min},
                                                      {g.L1_max, g.L2_min},
                                                      {g.L1_max, g.L2_max},
                                                      {g.L1_min, g.L2_max},
                                                      {g.L1_min, g.L2_min}}};
  NaturalCoords x = home.x;
  std::vector<Pose> samples;
  for (std::size_t edge = 0; edge < 4; ++edge) {
    const auto& a = corners[edge];
    const auto& b = corners[edge + 1];
    const int n = 1 + static_cast<int>(std::ceil(std::hypot(b[0] - a[0], b[1] - a[1]) / kEdgeStep));
    if (n > 100000) return std::nullopt;  // not a leg of this robot
    samples.assign(static_cast<std::size_t>(n) + 1, Pose{});
    for (int k = 0; k <= n; ++k) {
      Pose& p = samples[static_cast<std::size_t>(k)];
      if (!solve_pose(g, lerp(a[0], b[0], k, n), lerp(a[1], b[1], k, n), x, p))
        return std::nullopt;
      x = p.x;
      ext.take(p);
    }
    for (int j = 0; j < 2; ++j) {
      for (int e = 0; e < 2; ++e) {
        const double sense = Extremes::sense(e);
        int best = 0;
        for (int k = 1; k <= n; ++k)
          if (sense * samples[static_cast<std::size_t>(k)].q[static_cast<std::size_t>(j)] >
              sense * samples[static_cast<std::size_t>(best)].q[static_cast<std::size_t>(j)])
            best = k;
        if (best == 0 || best == n) continue;  // a corner: exact as it is
        if (!refine(g, a, b, static_cast<double>(best - 1) / n, static_cast<double>(best + 1) / n,
                    j, sense, samples[static_cast<std::size_t>(best)], ext))
          return std::nullopt;
      }
    }
  }

  // The whole box, row by row in a snake so each pose starts from its neighbour's.
  const int n1 = 1 + static_cast<int>(std::ceil((g.L1_max - g.L1_min) / kGridStep));
  const int n2 = 1 + static_cast<int>(std::ceil((g.L2_max - g.L2_min) / kGridStep));
  if (n1 > 100000 || n2 > 100000) return std::nullopt;
  x = home.x;
  for (int i = 0; i <= n1; ++i) {
    const double L1 = lerp(g.L1_min, g.L1_max, i, n1);
    for (int jj = 0; jj <= n2; ++jj) {
      const int j = i % 2 == 0 ? jj : n2 - jj;
      Pose p;
      if (!solve_pose(g, L1, lerp(g.L2_min, g.L2_max, j, n2), x, p))
        return std::nullopt;
      x = p.x;
      ext.take(p);
    }
  }
  return ext.ranges();
}

namespace detail {
namespace {

void check_home_within(const UrdfReader& urdf, const Reporter& report, const std::string& joint,
                       double value, const char* what) {
  const UrdfReader::Limit lim = urdf.limit(joint);
  if (value < lim.lower || value > lim.upper)
    report.fail(lim.blame.where, lim.blame.element,
                std::string("the home pose has ") + what + " = " + fmt(value) +
                    " rad, outside the joint limits [" + fmt(lim.lower) + ", " + fmt(lim.upper) +
                    "]");
}

void check_box_within(const UrdfReader& urdf, const Reporter& report, const LegGeometry& g,
                      const std::string& joint, const JointExtreme& lo, const JointExtreme& hi,
                      const char* what) {
  const UrdfReader::Limit lim = urdf.limit(joint);
  const bool below = lo.value < lim.lower;
  if (!below && !(hi.value > lim.upper)) return;
  const JointExtreme& e = below ? lo : hi;
  const double limit = below ? lim.lower : lim.upper;
  report.fail(lim.blame.where, lim.blame.element,
              std::string(what) + " reaches " + fmt(e.value) + " rad at L1 = " + fmt(e.L1) +
                  ", L2 = " + fmt(e.L2) + " m, " + (below ? "below the lower" : "above the upper") +
                  " limit " + fmt(limit) + " by " + fmt(std::abs(e.value - limit)) +
                  " rad: the joint box L1 ∈ [" + fmt(g.L1_min) + ", " + fmt(g.L1_max) +
                  "], L2 ∈ [" + fmt(g.L2_min) + ", " + fmt(g.L2_max) +
                  "] must stay within the joint limits [" + fmt(lim.lower) + ", " +
                  fmt(lim.upper) + "]");
}

}  // namespace

void validate_leg(Parsed& p, LegNumber number, const UrdfReader& urdf, const Reporter& report) {
  const auto k = number.slot().index();
  LegModel& leg = p.model.legs[k];
  LegGeometry& g = leg.geometry;
  const Blame& rpr = p.rpr[k];
  // The home pose: both screws on their under-travel switches; the hip at the end of
  // homing, its over-travel limit (§2.2.4).
  leg.home_L1 = g.L1_min;
  leg.home_L2 = g.L2_min;
  leg.home_theta3 = g.theta3_max;
  if (!assemble_home(g)) {
    report.fail(rpr.where, rpr.element,
                "the mechanism cannot assemble at its home pose (L1 = " + fmt(g.L1_min) +
                    ", L2 = " + fmt(g.L2_min) + ") on the robot's branch, or cannot reach its "
                    "whole screw range from there without crossing a lock-up (assemble_home "
                    "failed); R1..R7 = " + fmt(g.R1) + ", " + fmt(g.R2) +
                    ", " + fmt(g.R3) + ", " + fmt(g.R4) + ", " + fmt(g.R5) + ", " + fmt(g.R6) +
                    ", " + fmt(g.R7));
  }
  // The home pose must lie inside the URDF limits of the passive modelling joints …
  const ModellingCoords q = modelling_from_natural(g, g.home, 0.0);
  const LegJoints& lj = p.joints[k];
  check_home_within(urdf, report, lj.theta1, q.theta1, "θ1");
  check_home_within(urdf, report, lj.theta2, q.theta2 - q.theta1, "θ2 − θ1");
  // … and so must every pose the screws can reach: a simulator or planner reading the URDF
  // takes its limits as the truth.  The URDF's other limited joints need no check here:
  // the hip's range is its own <limit>, and the foot spring's travel is independent of
  // the screws.
  const std::optional<ModellingJointRanges> r = modelling_joint_ranges(g);
  if (!r)
    report.fail(rpr.where, rpr.element,
                "the mechanism cannot reach every pose of its joint box L1 ∈ [" + fmt(g.L1_min) +
                    ", " + fmt(g.L1_max) + "], L2 ∈ [" + fmt(g.L2_min) + ", " + fmt(g.L2_max) +
                    "] on the robot's branch (a pose does not assemble or lies past a lock-up)");
  check_box_within(urdf, report, g, lj.theta1, r->theta1_min, r->theta1_max, "θ1");
  check_box_within(urdf, report, g, lj.theta2, r->theta2_rel_min, r->theta2_rel_max, "θ2 − θ1");
}

}  // namespace detail
}  // namespace hexplorer::description
