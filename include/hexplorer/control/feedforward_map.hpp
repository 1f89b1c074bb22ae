#pragma once
/// \file feedforward_map.hpp
/// Piecewise-linear feed-forward map between PWM duty and joint velocity (thesis §5.2.1,
/// Fig. 5.3): each joint was run open loop, forward and in reverse, at fixed PWM; the
/// average velocities, interpolated linearly, give the feed-forward term of the velocity
/// controller.
///
/// Model.  Two branches, each a monotone list of knots (|duty|, |velocity|):
///   - `forward`: PWM > 0 drives the joint at velocity > 0;
///   - `reverse`: PWM < 0 drives it at velocity < 0, stored as MAGNITUDES (a reverse knot
///     (0.3, 0.01) means PWM −0.3 gives −0.01 unit/s), so both branches read alike.
/// Knot 0 of each branch is the dead-zone edge: speed 0 at duty d₀ (the joint does not move
/// for |PWM| ≤ d₀, friction and H-bridge dead band together).  Then duty and speed are both
/// STRICTLY increasing (so the map is invertible) and duty ≤ 1.  Between knots the map is
/// linear; beyond the last knot it extends the last segment up to |duty| = 1.  Units: m/s
/// for the lead screws (L1, L2), rad/s for the hip (θ3).
///
///     velocity → PWM (the feed-forward term):  v = 0 → 0;  v > 0 → duty ≥ d₀ (the dead zone is
///                                             jumped over), clamped to 1
///     PWM → velocity (the plant's open-loop model): |PWM| ≤ d₀ → 0
///
/// Validation (`feedforward_map_error`) runs at load; the lookups assume a valid map.
/// Real-time safe: fixed-size storage (kMaxFeedforwardKnots per branch), lookups are one
/// bounded scan over ≤ 16 knots, no allocation, no exceptions.  Templated on the scalar S.
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "hexplorer/kinematics/scalar.hpp"

namespace hexplorer::control {

inline constexpr std::size_t kMaxFeedforwardKnots = 16;  ///< knots per branch, at most

/// The three joints of a leg, in the order of every per-joint array in control/.
enum class Joint : std::size_t { kL1 = 0, kL2 = 1, kTheta3 = 2 };
inline constexpr std::array<const char*, 3> kJointNames{"L1", "L2", "theta3"};

/// One direction of a joint: `n` knots (|duty|, |velocity|), knot 0 the dead-zone edge.
template <typename S>
struct FeedforwardBranchTpl {
  std::size_t n{0};                              ///< knots in use, 2..kMaxFeedforwardKnots
  std::array<S, kMaxFeedforwardKnots> duty{};    ///< |PWM| in [0, 1], strictly increasing
  std::array<S, kMaxFeedforwardKnots> speed{};   ///< |velocity| [unit/s]; speed[0] = 0, strictly increasing
};

/// The PWM ↔ velocity map of one joint.
template <typename S>
struct FeedforwardMapTpl {
  FeedforwardBranchTpl<S> forward;  ///< PWM > 0 → velocity > 0
  FeedforwardBranchTpl<S> reverse;  ///< PWM < 0 → velocity < 0 (magnitudes)
};
using FeedforwardBranch = FeedforwardBranchTpl<double>;
using FeedforwardMap = FeedforwardMapTpl<double>;
using FeedforwardMapf = FeedforwardMapTpl<float>;

/// The maps of one leg's three joints, indexed by `Joint` (L1, L2, θ3).
template <typename S>
struct LegFeedforwardTpl {
  std::array<FeedforwardMapTpl<S>, 3> joint{};
};
using LegFeedforward = LegFeedforwardTpl<double>;

// ------------------------------------------------------------------ validation (load time)

/// Why a branch is invalid, or nullptr.  `*knot` (if given) receives the offending knot.
template <typename S>
const char* feedforward_branch_error(const FeedforwardBranchTpl<S>& b, std::size_t* knot = nullptr) {
  auto fail = [&](std::size_t k, const char* why) {
    if (knot != nullptr) *knot = k;
    return why;
  };
  if (b.n < 2) return fail(0, "a branch needs at least 2 knots (the dead-zone edge and one more)");
  if (b.n > kMaxFeedforwardKnots) return fail(kMaxFeedforwardKnots, "more than 16 knots");
  for (std::size_t k = 0; k < b.n; ++k) {
    const double d = value_of(b.duty[k]), s = value_of(b.speed[k]);
    if (!std::isfinite(d) || !std::isfinite(s)) return fail(k, "non-finite duty or speed");
    if (d < 0.0 || d > 1.0) return fail(k, "duty outside [0, 1] (reverse knots are magnitudes)");
    if (s < 0.0) return fail(k, "negative speed (reverse knots are magnitudes)");
    if (k == 0) {
      if (s != 0.0) return fail(0, "the first knot is the dead-zone edge and must have speed 0");
      if (!(d < 1.0)) return fail(0, "dead zone covers the whole duty range");
      continue;
    }
    if (!(d > value_of(b.duty[k - 1]))) return fail(k, "duty not strictly increasing");
    if (!(s > value_of(b.speed[k - 1])))
      return fail(k, "speed not strictly increasing (the map must be monotone and invertible)");
  }
  return nullptr;
}

/// Why a map is invalid ("forward: ..." / "reverse: ..." in `why`), or true.
template <typename S>
bool is_valid_feedforward_map(const FeedforwardMapTpl<S>& m, std::string* why = nullptr) {
  std::size_t knot = 0;
  for (int dir = 0; dir < 2; ++dir) {
    const FeedforwardBranchTpl<S>& b = dir == 0 ? m.forward : m.reverse;
    if (const char* e = feedforward_branch_error(b, &knot)) {
      if (why != nullptr)
        *why = std::string(dir == 0 ? "forward" : "reverse") + " knot " + std::to_string(knot) + ": " + e;
      return false;
    }
  }
  return true;
}

// ------------------------------------------------------------------ lookups (real time)

/// |duty| for |velocity| `speed` ≥ 0 on one branch: 0 for speed ≤ 0, ≥ duty[0] otherwise,
/// the last segment extended beyond the last knot, clamped to 1.
template <typename S>
S branch_duty_for_speed(const FeedforwardBranchTpl<S>& b, const S& speed) noexcept {
  if (!(value_of(speed) > 0.0) || b.n < 2) return S(0);
  std::size_t k = 1;
  while (k + 1 < b.n && value_of(speed) > value_of(b.speed[k])) ++k;  // segment [k−1, k]
  const S t = (speed - b.speed[k - 1]) / (b.speed[k] - b.speed[k - 1]);
  const S d = b.duty[k - 1] + t * (b.duty[k] - b.duty[k - 1]);
  return value_of(d) > 1.0 ? S(1) : d;
}

/// |velocity| for |duty| `duty` ≥ 0 on one branch: 0 inside the dead zone (duty ≤ duty[0]);
/// |duty| above 1 is read as 1.
template <typename S>
S branch_speed_for_duty(const FeedforwardBranchTpl<S>& b, const S& duty) noexcept {
  if (b.n < 2 || !(value_of(duty) > value_of(b.duty[0]))) return S(0);
  const S d = value_of(duty) > 1.0 ? S(1) : duty;
  std::size_t k = 1;
  while (k + 1 < b.n && value_of(d) > value_of(b.duty[k])) ++k;
  const S t = (d - b.duty[k - 1]) / (b.duty[k] - b.duty[k - 1]);
  return b.speed[k - 1] + t * (b.speed[k] - b.speed[k - 1]);
}

/// The feed-forward PWM in [−1, 1] for the joint velocity v [unit/s].
template <typename S>
S feedforward_pwm(const FeedforwardMapTpl<S>& m, const S& v) noexcept {
  if (value_of(v) > 0.0) return branch_duty_for_speed(m.forward, v);
  if (value_of(v) < 0.0) return -branch_duty_for_speed(m.reverse, S(-v));
  return S(0);
}

/// The open-loop joint velocity [unit/s] the map predicts for the PWM `pwm` (read in [−1, 1]).
template <typename S>
S feedforward_velocity(const FeedforwardMapTpl<S>& m, const S& pwm) noexcept {
  if (value_of(pwm) > 0.0) return branch_speed_for_duty(m.forward, pwm);
  if (value_of(pwm) < 0.0) return -branch_speed_for_duty(m.reverse, S(-pwm));
  return S(0);
}

/// The largest |velocity| the map reaches in both directions (at |PWM| = 1) [unit/s].
template <typename S>
S feedforward_max_speed(const FeedforwardMapTpl<S>& m) noexcept {
  const S f = branch_speed_for_duty(m.forward, S(1));
  const S r = branch_speed_for_duty(m.reverse, S(1));
  return value_of(f) < value_of(r) ? f : r;
}

/// A two-knot branch: dead zone up to `dead_zone` [duty], then linear to `speed_at_full`
/// [unit/s] at duty 1 (a default before calibration, and for tests).
template <typename S>
FeedforwardBranchTpl<S> make_linear_branch(const S& dead_zone, const S& speed_at_full) {
  FeedforwardBranchTpl<S> b;
  b.n = 2;
  b.duty[0] = dead_zone;
  b.speed[0] = S(0);
  b.duty[1] = S(1);
  b.speed[1] = speed_at_full;
  return b;
}

/// A map of two linear branches (see make_linear_branch).
template <typename S>
FeedforwardMapTpl<S> make_linear_feedforward_map(const S& dead_zone_forward, const S& speed_forward,
                                                 const S& dead_zone_reverse, const S& speed_reverse) {
  FeedforwardMapTpl<S> m;
  m.forward = make_linear_branch(dead_zone_forward, speed_forward);
  m.reverse = make_linear_branch(dead_zone_reverse, speed_reverse);
  return m;
}

/// The maps of the six legs, index 0..5 = legs 1..6.
using RobotFeedforward = std::array<LegFeedforward, 6>;

}  // namespace hexplorer::control
