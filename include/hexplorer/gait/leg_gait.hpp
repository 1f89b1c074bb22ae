#pragma once
/// \file leg_gait.hpp
/// A leg node's gait logic (thesis §3.1.5–3.1.6, §3.2, §5.1; SPEC §2):
///  * `leg_gait_step` (10 Hz, on each broadcast): ψ_i(α, β) (3.18), φ_Li and the support/
///    transfer state (3.20–3.23); a support leg computes its temporal kinematic margin t_Si
///    (3.27) against the constrained working volume and its estimate φ_i = φ + Δt/τ_i
///    (3.28–3.30), or, at the boundary, the phase that makes it a transfer leg; a transfer
///    leg picks its foothold and sends φ_i = φ + ε (§5.1); an early touch-down at the end
///    of transfer advances φ to the leg's touch-down (§3.2).
///  * `leg_motion_command` (100 Hz, between broadcasts): a support foot's velocity in its
///    leg frame (3.26) plus a height correction (§5.2.1); a transfer foot's position target
///    (transfer_trajectory.hpp: the thesis's three stages, §5.2.2, or lift and move overlapped).
/// Shaped f(const Model&, State&, inputs…) so the same code runs in the simulation and on
/// a leg board.  Real-time safe: no allocation, no exceptions, bounded loops.
#include <cmath>
#include <limits>
#include <type_traits>
#include <cstdint>

#include "hexplorer/gait/brain.hpp"
#include "hexplorer/gait/five_leg_phase.hpp"
#include "hexplorer/gait/foothold.hpp"
#include "hexplorer/gait/phase.hpp"
#include "hexplorer/gait/relative_phase.hpp"
#include "hexplorer/gait/support_velocity.hpp"
#include "hexplorer/gait/temporal_margin.hpp"
#include "hexplorer/gait/transfer_trajectory.hpp"
#include "hexplorer/kinematics/workspace.hpp"

namespace hexplorer::gait {

inline constexpr int kWorkspaceVertices = 8;

/// How far past a phase boundary a leg asks φ to go when it switches on a tick [cycles]:
/// 1e-5 ≈ 37 µs of a 3.7 s cycle — ten steps of GAIT_PHASE's Q20 φ on the CAN bus and ≈ 40
/// of a float's at φ = 20, so the switch survives the broadcast's rounding (a smaller
/// nudge: docs/tuning.md, kPhaseNudge).
inline constexpr double kPhaseNudge = 1e-5;

namespace detail_leg {
/// A step past a phase boundary: `at_least`, or a few units in the last place of φ where
/// that is larger (φ is unbounded: at 20 cycles a float's step is 2e-6, so a 1e-9 nudge
/// would vanish and leave the estimate on the boundary instead of past it).
template <typename S>
S nudge(const S& phi, double at_least) {
  const double p = value_of(phi);
  // The scalar's own resolution (float's for float; double's for double and for Jets).
  constexpr double eps = std::is_floating_point_v<S> ? static_cast<double>(std::numeric_limits<S>::epsilon())
                                                     : static_cast<double>(std::numeric_limits<double>::epsilon());
  const double ulp4 = 4.0 * (p < 0 ? -p : p) * eps;
  return S(at_least > ulp4 ? at_least : ulp4);
}

/// The point of a convex polygon (counter-clockwise) closest to p: p itself inside.
template <typename S, int N>
Vec2<S> closest_in_polygon(const WorkspacePolygonTpl<S, N>& poly, const Vec2<S>& p) {
  bool inside = true;
  for (int k = 0; k < N; ++k) {
    const Vec2<S> a = poly.vertex.col(k), b = poly.vertex.col((k + 1) % N);
    const S cross = (b(0) - a(0)) * (p(1) - a(1)) - (b(1) - a(1)) * (p(0) - a(0));
    if (value_of(cross) < 0.0) inside = false;
  }
  if (inside) return p;
  Vec2<S> best = poly.vertex.col(0);
  double best_d = 1e300;
  for (int k = 0; k < N; ++k) {
    const Vec2<S> a = poly.vertex.col(k), b = poly.vertex.col((k + 1) % N);
    const Vec2<S> e = b - a;
    S t = (p - a).dot(e) / e.squaredNorm();
    if (value_of(t) < 0.0) t = S(0);
    if (value_of(t) > 1.0) t = S(1);
    const Vec2<S> q = a + t * e;
    const double d = value_of((q - p).squaredNorm());
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}
}  // namespace detail_leg

/// Immutable gait parameters of one leg (built from the robot model by
/// `make_leg_gait_model`, src/gait/).
template <typename S>
struct LegGaitModelTpl {
  int index = 1;          ///< leg number 1..6
  S delta{};              ///< δ_i [rad]
  S rho{};                ///< ρ [m]
  /// The constrained working volume: the linearized horizontal workspace at the support
  /// height, scaled about its centre (§4.2.1; Lee and Orin's CWV).
  WorkspacePolygonTpl<S, kWorkspaceVertices> cwv{};
  Vec2<S> centre = Vec2<S>::Zero();  ///< workspace centre (x, z) [m]
  S circle_radius{};                 ///< Yoneda's foothold circle radius [m]
  S y_support{S(-0.245)};               ///< support foot height in {L} [m]
  S y_clear{S(-0.205)};                 ///< transfer foot height in {L} [m]
  MarginMethod margin = MarginMethod::kExact;
  FootholdMethod foothold = FootholdMethod::kMargin;
  TransferPlanTpl<S> transfer{};
  S epsilon{S(0.005)};        ///< a transfer leg's phase increment (§5.1)
  S horizon{S(1000)};         ///< cap on the temporal margin [s]
  /// A foot this close to the CWV boundary counts as on it [m]: a foot put down on a
  /// boundary foothold lands there only to the kinematics' accuracy (far below the
  /// screw encoder's 1.1 µm count).
  S boundary_tolerance{S(1e-6)};
  S height_gain{S(50.0)};     ///< body-height loop gain (§5.2.1) [1/s] (stiff: ideal joints)
  S max_height_rate{S(0.05)}; ///< its saturation [m/s] (U_max)
  S touchdown_window{S(0.7)}; ///< contact at φ_T beyond this may be an early touch-down
  /// ... if the foot is this far above the support height [m] (the ground is higher than
  /// planned; 3 mm: above the foot spring's compression scatter, well below the lift, 20 mm
  /// at the least)
  S early_touchdown_height{S(0.003)};
  /// The transfer trajectory runs over φ_T ∈ [0, touchdown_phase]; the foot
  /// then waits on its foothold, so it is down before its support phase begins and the
  /// gait's 10 Hz phase steps never leave fewer feet on the ground than legs in support.
  S touchdown_phase{S(0.9)};
  /// A transfer foot this close to its final target (the foothold at support height) once
  /// the trajectory has ended counts as down (see leg_motion_command) [m]: 1 mm, twice the
  /// hip's position tolerance at the foot (0.005 rad at ≈ 0.1 m) and about its backlash.
  S planted_tolerance{S(0.001)};
  /// Footholds while the command turns (see leg_gait_step): the margin foothold is pulled
  /// toward the workspace centre by κ = 1 / (1 + ω_turn T), ω_turn [rad/s] the rate at which
  /// the support-foot velocity at the centre turns between broadcasts.  T [s]; 0 disables.
  S foothold_turn_time{S(2.0)};
  /// 0: the six-leg gait (ψ_i of eq. 3.18); 1 … 6: that leg is parked and this leg follows
  /// the five-leg wave gait (five_leg_phase.hpp).
  int parked_leg = 0;
  int parked_sense = 1;  ///< the five-leg ring's sense σ (five_leg_phase.hpp)
  /// Where transfer targets are kept (below): the CWV, or with `has_target_region` a larger
  /// reachable region (the five-leg gait's CWV'_j lies inside the six-leg CWV, and a foot
  /// the body swayed out of CWV'_j must lift where it stands, not be pulled along the ground).
  bool has_target_region = false;
  WorkspacePolygonTpl<S, kWorkspaceVertices> target_region{};
};
using LegGaitModel = LegGaitModelTpl<double>;

/// Mutable gait state of one leg.
template <typename S>
struct LegGaitStateTpl {
  LegPhaseState<S> phase{};      ///< φ_L, support flag, φ_S / φ_T at the last broadcast
  S psi{};                       ///< ψ_i at the last broadcast
  S beta{1};
  S phi{};                       ///< φ of the last broadcast
  S phi_rate{};                  ///< dφ/dt estimated from the last two broadcasts [1/s]
  S phi_step{};                  ///< the last observed increment of φ between broadcasts
  S since_broadcast{};           ///< time since the last broadcast [s]
  BodyInputsTpl<S> I{};          ///< inputs of the last broadcast
  int direction = 1;
  Vec3<S> p_liftoff = Vec3<S>::Zero();  ///< foot at the last lift-off, {L}
  /// φ_T at that lift-off: lift-offs happen on 10 Hz broadcasts, a fraction of a tick past
  /// φ_L = β, so the trajectory starts there (at rest) rather than part-way up its lift.
  S phi_T_start{};
  Vec2<S> foothold = Vec2<S>::Zero();   ///< the current foothold (x, z), {L}
  S t_S{};                       ///< last temporal kinematic margin [s]
  S tau{};                       ///< last kinematic period estimate τ_i [s]
  /// Transfer re-anchoring: at each broadcast the foot's offset from the nominal
  /// transfer target, blended out by touch-down, so that a jump of φ (another leg at
  /// its boundary, a new foothold, a transfer entered mid-way) never makes the target jump.
  Vec3<S> transfer_offset = Vec3<S>::Zero();
  S phi_T_anchor{};              ///< φ_T at that broadcast
  /// The transfer foot was on its final target at a broadcast after its trajectory ended
  /// (planted from then until its support: see leg_motion_command).
  bool arrived = false;
  bool at_boundary = false;      ///< the support foot reached the CWV boundary
  bool early_touchdown = false;  ///< contact came before the end of transfer
  bool started = false;          ///< has seen a broadcast
  bool started_beta = false;     ///< `beta` holds a broadcast's β
};
using LegGaitState = LegGaitStateTpl<double>;

/// What a leg sends back to the brain.
template <typename S>
struct LegGaitOutputTpl {
  S phi_estimate{};  ///< φ_i
  bool support = true;
};
using LegGaitOutput = LegGaitOutputTpl<double>;

/// Resets a leg's gait state with its foot at p_LegFoot (e.g. after homing and standing).
template <typename S>
void leg_gait_reset(const LegGaitModelTpl<S>& m, LegGaitStateTpl<S>& st, const Vec3<S>& p_LegFoot) {
  st = LegGaitStateTpl<S>{};
  st.p_liftoff = p_LegFoot;
  st.foothold = m.centre;
}

/// The 10 Hz gait step of leg i on receipt of a broadcast (§5.1).  `p_LegFoot` is the
/// foot from forward kinematics, `contact` the foot switch.  `liftoff_lead` [s]: a support
/// foot lifts off this long before its temporal kinematic margin (3.27) runs out (the lead
/// growing with the support's progress φ_S, below), so that a lift-off that still moves with
/// the ground for a while (the node's unload) ends inside the CWV rather than at the joint
/// ranges beyond it; 0: at the margin, as in §3.2.
template <typename S>
LegGaitOutputTpl<S> leg_gait_step(const LegGaitModelTpl<S>& m, LegGaitStateTpl<S>& st,
                                  const GaitBroadcastTpl<S>& b, const Vec3<S>& p_LegFoot,
                                  bool contact, S liftoff_lead = S(0)) {
  const bool had_broadcast = st.started;
  const bool was_support = st.started ? st.phase.support : true;
  // dφ/dt for the 100 Hz extrapolation, from consecutive broadcasts.  A jump of φ (some
  // leg at its boundary, an early touch-down) is not a rate: the increment used is capped
  // at twice the previous increment plus 2ε, so a one-tick jump does not sweep a transfer
  // target through in one tick, while a genuine speed-up (at most doubling per tick) passes.
  if (st.started) {
    const S step = b.phi - st.phi;
    const S cap = S(2) * (value_of(st.phi_step) < 0.0 ? -st.phi_step : st.phi_step) +
                  S(2) * m.epsilon;
    S used = step;
    if (value_of(used) > value_of(cap)) used = cap;
    if (value_of(used) < -value_of(cap)) used = -cap;
    st.phi_rate = used / b.dt;
    st.phi_step = step;
  }
  st.started = true;
  st.phi = b.phi;
  const S beta_before = st.started_beta ? st.beta : b.beta;
  const BodyInputsTpl<S> I_before = st.started_beta ? st.I : b.I;
  st.started_beta = true;
  st.beta = b.beta;
  st.I = b.I;
  // A reversal changes what a transfer foot's final target is (the foothold forward, the
  // lift-off point backwards): an arrival at one is not at the other.
  if (st.direction != b.direction) st.arrived = false;
  st.direction = b.direction;
  st.since_broadcast = S(0);
  st.psi = m.parked_leg == 0 ? relative_phase(b.alpha, b.beta, m.index)  // (3.18)
                             : five_leg_relative_phase<S>(m.index, m.parked_leg, m.parked_sense);
  const S phi_L_before = st.phase.phi_L;
  st.phase = calc_leg_phase_state(b.phi, st.psi, b.beta);        // (3.20–3.23)
  // ψ_i moves with α and β; when it moves faster than φ, a leg that has just touched
  // down can see φ_L run backwards past 0 and wrap into late transfer.  It has not lifted
  // off (that happens at φ_L = β, ahead of it): keep it a support leg at φ_S = 0 until
  // φ_L comes round again.
  // (Not in a reversed cycle of the signed period: there φ_L runs back past 0 on purpose,
  // and the leg goes back up the way it came down.)
  if (b.direction > 0 && had_broadcast && was_support && !st.phase.support &&
      value_of(phase_difference(st.phase.phi_L, phi_L_before)) < 0.0) {
    st.phase.support = true;
    st.phase.phi_L = S(0);
    st.phase.phi_S = S(0);
    st.phase.phi_T = S(0);
  }
  // Lift-off — forward only: a reversed cycle that runs a leg back out of its support
  // retraces its last transfer, whose lift-off point and start it keeps.
  if (was_support && !st.phase.support && b.direction > 0) {
    st.p_liftoff = p_LegFoot;
    st.phi_T_start = st.phase.phi_T;
  }
  st.at_boundary = false;
  st.early_touchdown = false;
  if (st.phase.support || (was_support && !st.phase.support)) st.arrived = false;

  // The foot's motion relative to the leg under the broadcast inputs.  In a reversed cycle
  // (signed period) the command itself points back, so the support feet retrace their
  // paths; only the phase bookkeeping runs backwards.
  const FootMotionTpl<S> motion = foot_motion(b.I, m.delta, m.rho);
  const S sgn = S(b.direction);
  LegGaitOutputTpl<S> out;
  out.support = st.phase.support;
  if (st.phase.support) {
    const Vec2<S> p_xz(p_LegFoot(0), p_LegFoot(2));
    MarginResultTpl<S> mr =
        temporal_margin(m.margin, motion, m.cwv, p_xz, m.horizon, value_of(m.boundary_tolerance));
    // A foot outside the CWV UPSTREAM — it begins its support beyond the foothold's boundary,
    // because the drives trailing a fast transfer bent its path (at the plant's start-up, for
    // one) — is moving into the CWV, not out of it.  Taken as outside it, it would ask φ to skip
    // its whole support (φ += β − φ_L), the governor would slow the body to its floor, and the
    // foot would stay out there while it lowers (a screw on its under-travel switch).  Its margin
    // is that of the boundary point it is entering through: the closest point of the CWV, if the
    // motion there points inward.  Downstream (moving out) that point is outside as well, and the
    // leg is at its boundary as before.
    if (mr.outside) {
      const Vec2<S> q = detail_leg::closest_in_polygon(m.cwv, p_xz);
      const MarginResultTpl<S> mq =
          temporal_margin(m.margin, motion, m.cwv, q, m.horizon, value_of(m.boundary_tolerance));
      if (!mq.outside) mr = mq;
    }
    st.t_S = mr.t;
    // Remaining fraction of the support phase in the direction of travel.
    const S remaining = b.direction > 0 ? S(1) - st.phase.phi_S : st.phase.phi_S;
    // At the boundary now, or before the broadcast after next: the new φ reaches the legs
    // one gait tick after this estimate, and the 100 Hz loop keeps moving the foot until
    // then, so a leg that asks only once it is within one tick would overrun.
    // Whole gait ticks before the foot reaches the boundary: the lift-off must fall on a
    // tick at which the foot is still inside, i.e. at most n = ⌊t_S/Δt⌋ ticks from now.
    // (A margin within 1e-4 of a tick, 10 µs, counts as reaching it: with lift-offs on ticks
    // the margin sits on whole ticks in steady walking, and a floor without it decides those
    // ties by the last bits of the scalar — float and double a tick apart.)
    // With a lead L, the margin less L φ_S: the lead grows with the support's progress, so the
    // foot lifts off L before its boundary while a foot that began its support short of its
    // foothold (within L of the boundary) is not asked to skip the support it has.
    const double done = b.direction > 0 ? std::fmin(std::fmax(value_of(st.phase.phi_S), 0.0), 1.0) : 0.0;
    const double t_lift = std::fmax(value_of(mr.t) - value_of(liftoff_lead) * done, 0.0);
    const double n_ticks = mr.bounded ? std::floor(t_lift / value_of(b.dt) + 1e-4) : 0.0;
    if (mr.outside || !(value_of(remaining) > 0.0) || (mr.bounded && n_ticks < 2.0)) {
      // §3.2: at the boundary early → advance φ until this leg becomes a transfer leg
      // (backwards: until it has just touched down the other way round).
      // (A leg still a whole tick inside is lifting on schedule, not at its boundary.)
      st.at_boundary = mr.outside || !(n_ticks >= 1.0) || !(value_of(remaining) > 0.0);
      // Past the switch by ε plus one tick's drift of φ_L's bounds: β and ψ_i move with the
      // filtered command (dψ_i/dβ reaches ≈ 1.5 by eq. 3.18), so a leg that asks for just
      // enough while the command changes would find itself in support again.
      const S to_switch = b.direction > 0 ? (b.beta - st.phase.phi_L) : -st.phase.phi_L;
      const S d_beta = b.beta - beta_before;
      const S drift = S(3) * (value_of(d_beta) < 0.0 ? -d_beta : d_beta);
      // A leg still a whole tick inside (n = 1, on schedule) needs no ε: it lifts off at
      // the next broadcast, where it still is inside.
      const S overshoot = n_ticks >= 1.0 && !mr.outside ? detail_leg::nudge(b.phi, kPhaseNudge) : m.epsilon;
      out.phi_estimate = b.phi + to_switch + sgn * (overshoot + drift);
      st.tau = S(0);
    } else if (!mr.bounded) {
      out.phi_estimate = b.phi;  // not moving toward any boundary: no advance requested
      st.tau = m.horizon;
    } else {
      // (3.28–3.29) with the margin rounded down to whole gait ticks: τ_i = n Δt / (remaining
      // β).  The thesis's τ_i = t_S/(remaining β) brings the leg to its boundary between two
      // ticks, so it must jump φ by up to a tick's phase at the last one (every leg's
      // support and transfer lose that time); rounded, the leg's lift-off falls exactly on
      // a tick, and while it limits the gait the rate stays constant (remaining and n fall
      // together), which is what makes each leg's support *time* fraction β.
      const S tau_S = S(n_ticks) * b.dt / remaining;  // (3.28)
      st.tau = tau_S / b.beta;                        // (3.29)
      out.phi_estimate = b.phi + sgn * b.dt / st.tau;
    }
  } else {
    // Foothold (re)selected every tick from the current inputs (§3.1.6, §4.2.3) — forward
    // only: a reversed cycle retraces the transfer toward its lift-off point, and keeps the
    // foothold it was heading for, to return to it when the command turns forward again.
    if (b.direction > 0)
      st.foothold = select_foothold(m.foothold, m.margin, motion, m.cwv, m.centre,
                                    m.circle_radius, m.horizon);
    // While the command turns (a heading step through the filter, §3.2) a foothold chosen
    // for the current direction is the worst one for the direction the foot will support
    // in: the margin foothold sits on the boundary upstream of today's motion, which after a
    // 120° turn is downstream.  Pull it toward the centre (half a stroke in any direction)
    // by κ = 1/(1 + ω_turn T); in steady walking, rotation included, the velocity field in
    // the leg frame does not turn (ω_turn = 0, κ = 1).
    if (b.direction > 0 && value_of(m.foothold_turn_time) > 0.0) {
      using std::atan2;
      const Vec2<S> v_now = foot_velocity_at(motion, m.centre);
      const Vec2<S> v_then = foot_velocity_at(foot_motion(I_before, m.delta, m.rho), m.centre);
      const S cross = v_now(0) * v_then(1) - v_now(1) * v_then(0);
      const S dot = v_now.dot(v_then);
      if (value_of(v_now.squaredNorm()) > 0.0 && value_of(v_then.squaredNorm()) > 0.0) {
        S turn = atan2(cross, dot);
        if (value_of(turn) < 0.0) turn = -turn;
        const S kappa = S(1) / (S(1) + turn / b.dt * m.foothold_turn_time);
        st.foothold = m.centre + kappa * (st.foothold - m.centre);
      }
    }
    // Early means the ground came before the trajectory put the foot at support height:
    // contact above it.  (A foot that is down on schedule — at touchdown_phase, or a little
    // before it because the 100 Hz loop extrapolates φ — is not early; advancing φ then
    // would skip up to a tenth of every transfer, for every leg, each cycle.)
    const S y_ground = m.y_support - b.I.heave;
    if (b.direction > 0 && contact && value_of(st.phase.phi_T) > value_of(m.touchdown_window) &&
        value_of(st.phase.phi_T) < value_of(m.touchdown_phase) &&
        value_of(p_LegFoot(1)) > value_of(y_ground + m.early_touchdown_height)) {
      // §3.2: early touch-down → advance φ so that this leg is a support leg.
      st.early_touchdown = true;
      out.phi_estimate = b.phi + (S(1) - st.phase.phi_L) + detail_leg::nudge(b.phi, kPhaseNudge);
    } else {
      // §5.1 sends φ + ε.  Here also the rate its next support will need (the margin from
      // its foothold over a whole support phase, in whole ticks as above): without it φ's
      // rate is set only by the legs in support, so it changes within a cycle whenever the
      // strokes differ (the margin foothold's do), and the legs supporting while it is slow
      // support for longer than β of the time.  With it the brain's maximum is the rate of
      // the cycle's tightest leg throughout.
      S step = m.epsilon;
      if (b.direction > 0 && !is_still(motion)) {
        const Vec2<S> f = st.foothold;
        const MarginResultTpl<S> next =
            temporal_margin(m.margin, motion, m.cwv, f, m.horizon, value_of(m.boundary_tolerance));
        const double n_next = std::floor(value_of(next.t) / value_of(b.dt));
        if (next.bounded && !next.outside && n_next >= 1.0) {
          // From touch-down (at touchdown_phase of the transfer, then planted, moving with
          // the ground) to lift-off: β + (1 − touchdown_phase)(1 − β) of a cycle.
          const S phase_on_ground = b.beta + (S(1) - m.touchdown_phase) * (S(1) - b.beta);
          const S need = phase_on_ground / S(n_next);
          if (value_of(need) > value_of(step)) step = need;
        }
      }
      out.phi_estimate = b.phi + sgn * step;
    }
    const S y_support = m.y_support - b.I.heave, y_clear = m.y_clear - b.I.heave;
    st.phi_T_anchor = trajectory_phase(m, st, st.phase.phi_T);
    // Forward the trajectory ends on the foothold at the support height; backwards (signed
    // period) on the lift-off point.
    const bool ended = b.direction > 0 ? !(value_of(st.phi_T_anchor) < 1.0) : !(value_of(st.phi_T_anchor) > 0.0);
    if (ended && !st.arrived) {
      const Vec3<S> end = b.direction > 0 ? Vec3<S>(st.foothold(0), y_support, st.foothold(1)) : st.p_liftoff;
      st.arrived = value_of((p_LegFoot - end).norm()) <= value_of(m.planted_tolerance);
    }
    st.transfer_offset = p_LegFoot - transfer_target(m.transfer, st.phi_T_anchor, st.p_liftoff,
                                                     st.foothold, y_support, y_clear);
  }
  return out;
}

/// What the 100 Hz loop asks of the joints.
template <typename S>
struct LegMotionCommandTpl {
  /// Velocity-controlled: a support leg, or a transfer leg whose foot has touched down
  /// (`planted`); otherwise position-controlled.
  bool support = true;
  bool planted = false;
  Vec3<S> v_LegFoot = Vec3<S>::Zero();  ///< support: foot velocity in {L} [m/s]
  Vec3<S> p_target = Vec3<S>::Zero();   ///< transfer: foot target in {L} [m]
  Vec3<S> v_target = Vec3<S>::Zero();   ///< transfer: its rate [m/s]
  S phi_T{};                            ///< transfer phase used for the target
};
using LegMotionCommand = LegMotionCommandTpl<double>;

/// Where on the transfer phase φ_T the trajectory starts: forward, at the lift-off's φ_T;
/// in a reversed cycle (signed period), 1 − touchdown_phase after it.
///
/// The reversed cycle mirrors the forward one.  Forward the foot lifts at once and is down by
/// touchdown_phase, a tenth of the transfer before its support, so the gait's 10 Hz steps of
/// φ never leave fewer feet down than legs in support.  Run backwards, the same map would
/// have the foot wait on its foothold for that tenth — at the boundary it has just reached,
/// where it can neither stay planted (it would run out of its workspace) nor be held (it
/// would drag) — and come down only as its support begins, while its neighbours lift
/// (docs/tuning.md, the reversed trajectory).  Backwards the trajectory therefore lifts at
/// φ_T = 1 at once and is down on the lift-off point a tenth early, at
/// φ_T_start + 1 − touchdown_phase; from there the foot is planted and moves with the ground
/// (inward: backwards, the lift-off point is upstream).  The path is the same curve traversed the
/// other way; at a reversal the re-anchoring offset absorbs the change of map.
template <typename S>
S trajectory_begin(const LegGaitModelTpl<S>& m, const LegGaitStateTpl<S>& st) {
  return st.direction > 0 ? st.phi_T_start : st.phi_T_start + (S(1) - m.touchdown_phase);
}

/// The span of transfer phase the trajectory runs over: forward from the lift-off's φ_T to
/// touchdown_phase; backwards from 1 down to trajectory_begin (≤ 0: it entered transfer too
/// late, the trajectory is complete).
template <typename S>
S trajectory_span(const LegGaitModelTpl<S>& m, const LegGaitStateTpl<S>& st) {
  return (st.direction > 0 ? m.touchdown_phase : S(1)) - trajectory_begin(m, st);
}

/// The trajectory's own phase ∈ [0, 1] for transfer phase φ_T (0 on the lift-off point, 1
/// on the foothold; see touchdown_phase, LegGaitState::phi_T_start, trajectory_begin).
/// A trajectory without span is complete: at the foothold forward, at the lift-off point
/// backwards.
template <typename S>
S trajectory_phase(const LegGaitModelTpl<S>& m, const LegGaitStateTpl<S>& st, S phi_T) {
  const S span = trajectory_span(m, st);
  if (!(value_of(span) > 1e-9)) return S(st.direction > 0 ? 1 : 0);
  const S s = (phi_T - trajectory_begin(m, st)) / span;
  if (value_of(s) < 0.0) return S(0);
  return value_of(s) < 1.0 ? s : S(1);
}

/// Transfer phase at time `t` after the last broadcast, extrapolated with the observed
/// rate of φ (φ itself only changes at 10 Hz).
template <typename S>
S extrapolated_transfer_phase(const LegGaitStateTpl<S>& st, S t) {
  const S phi = st.phi + st.phi_rate * t;
  const S phi_L = leg_phase(phi, st.psi);
  // (Past the end of the transfer: touch-down forward, the lift-off point backwards.)
  S phi_T = value_of(phi_L) > value_of(st.beta) ? transfer_phase(phi_L, st.beta) : S(st.direction > 0 ? 1 : 0);
  // Never run back past the broadcast's value (forward; in a reversed cycle never ahead of
  // it), never beyond touch-down.
  if (st.direction > 0 && value_of(phi_T) < value_of(st.phase.phi_T)) phi_T = st.phase.phi_T;
  if (st.direction < 0 && value_of(phi_T) > value_of(st.phase.phi_T)) phi_T = st.phase.phi_T;
  if (value_of(phi_T) > 1.0) phi_T = S(1);
  return phi_T;
}

/// A support foot's velocity in {L}: eq. 3.26 plus §5.2.1's body-height loop as a vertical
/// foot velocity, saturated at U_max so a leg that became a support leg before its foot
/// reached the ground (φ jumped) lowers it at the transfer speed instead of slamming it down.
template <typename S>
Vec3<S> support_motion_velocity(const LegGaitModelTpl<S>& m, const LegGaitStateTpl<S>& st, const Vec3<S>& p_LegFoot) {
  Vec3<S> v = support_foot_velocity(st.I, m.delta, m.rho, p_LegFoot);  // (3.26)
  const S y_support = m.y_support - st.I.heave;  // heave raises the body
  S vy = m.height_gain * (y_support - p_LegFoot(1));
  if (value_of(vy) > value_of(m.max_height_rate)) vy = m.max_height_rate;
  if (value_of(vy) < -value_of(m.max_height_rate)) vy = -m.max_height_rate;
  v(1) += vy;
  return v;
}

/// A lift-off that comes `t` seconds after the last broadcast instead of at it (a leg that
/// held its foot in support past φ_L = β, the leg node's lift hold): the transfer starts
/// afresh, at rest, from the foot where it is now and at the transfer phase φ has reached
/// (eq. 3.23, extrapolated as the 100 Hz loop does), so the trajectory runs over what is
/// left of the transfer, φ_T ∈ [φ_T now, touchdown_phase], exactly as for a lift-off a
/// fraction of a tick past β.  Forward only (a reversed cycle retraces its last transfer).
template <typename S>
void leg_gait_delayed_lift_off(const LegGaitModelTpl<S>& m, LegGaitStateTpl<S>& st, const Vec3<S>& p_LegFoot, S t) {
  if (st.phase.support || st.direction < 0) return;
  st.p_liftoff = p_LegFoot;
  st.phi_T_start = extrapolated_transfer_phase(st, t);
  st.phi_T_anchor = trajectory_phase(m, st, st.phi_T_start);
  st.arrived = false;
  const S y_support = m.y_support - st.I.heave, y_clear = m.y_clear - st.I.heave;
  st.transfer_offset = p_LegFoot - transfer_target(m.transfer, st.phi_T_anchor, st.p_liftoff, st.foothold,
                                                   y_support, y_clear);
}

/// The 100 Hz motion command of a leg, `t` seconds after the last broadcast, for its foot
/// at p_LegFoot (from forward kinematics).
template <typename S>
LegMotionCommandTpl<S> leg_motion_command(const LegGaitModelTpl<S>& m, const LegGaitStateTpl<S>& st,
                                          const Vec3<S>& p_LegFoot, S t, bool contact = false) {
  LegMotionCommandTpl<S> c;
  c.support = st.phase.support;
  const S y_support = m.y_support - st.I.heave;  // heave raises the body
  // A transfer foot that has touched down at the end of its transfer (the foot switch, as
  // on the robot) is planted: it moves as a support foot, so it does not slide on the
  // ground while its early touch-down (§3.2) reaches the brain and back.
  // Likewise a leg that entered transfer at its very end (its trajectory has no span: it
  // was complete at lift-off): it comes straight down, still over the ground.  And a leg
  // whose trajectory has run to its end (φ_T ≥ touchdown_phase, the wait on the foothold)
  // once its foot IS on that final target — the foothold at support height — to within
  // `planted_tolerance`: from there it moves with the ground.  With ideal joints the foot is
  // always on the target then; real drives trail it, and a foot switched to the support
  // velocity wherever it is starts every stroke short of its foothold: shorter strokes, a
  // faster φ than the kinematic gait's (docs/tuning.md, planted_tolerance).  Until it
  // arrives the position loop keeps taking it there.
  // (The arrival is judged at the broadcasts and latched, leg_gait_step: once planted the
  // foot leaves the foothold with the ground.)
  // Backwards (signed period) the same holds mirrored: the trajectory ends on the lift-off
  // point (trajectory_begin), and a contact counts in the last 1 − touchdown_window of it.
  const S phi_T_now = extrapolated_transfer_phase(st, t);
  const bool late_contact = contact && (st.direction > 0 ? value_of(phi_T_now) > value_of(m.touchdown_window)
                                                         : value_of(phi_T_now) < 1.0 - value_of(m.touchdown_window));
  if (!c.support && (late_contact || !(value_of(trajectory_span(m, st)) > 1e-9) || st.arrived)) {
    c.support = true;
    c.planted = true;
  }
  if (c.support) {
    c.v_LegFoot = support_motion_velocity(m, st, p_LegFoot);
    return c;
  }
  c.phi_T = extrapolated_transfer_phase(st, t);
  const S phi_T = trajectory_phase(m, st, c.phi_T);
  const S y_clear = m.y_clear - st.I.heave;
  // Nominal target plus the broadcast's offset, blended out linearly in the trajectory's
  // phase by its end (the foothold forward, the lift-off point backwards).
  const bool fwd = st.direction > 0;
  const S span = fwd ? S(1) - st.phi_T_anchor : st.phi_T_anchor;
  // No span left: the broadcast found the trajectory already at its end with the foot off its
  // final target (φ stepped further than the 100 Hz extrapolation of its rate).  Forward the
  // offset is held: the foot waits where it is, and once its support begins the height loop
  // lowers it at U_max.  Backwards (a reversed cycle speeding up) the held foot would hover
  // above the lift-off point while its neighbours lift, so it goes to the target in a
  // straight line at the height loop's rate (U_max).  Not forward: a hip driven that slowly
  // through its backlash reads as a frozen encoder (docs/tuning.md).
  const double off_norm = value_of(st.transfer_offset.norm());
  const bool at_end = !(value_of(span) > 1e-9);
  S keep = S(1);
  if (!at_end) {
    keep = fwd ? S(1) - (phi_T - st.phi_T_anchor) / span : phi_T / span;
  } else if (!fwd && off_norm > 0.0) {
    keep = S(1) - t * m.max_height_rate / S(off_norm);
    if (value_of(keep) < 0.0) keep = S(0);
  }
  c.p_target = transfer_target(m.transfer, phi_T, st.p_liftoff, st.foothold, y_support, y_clear) +
               st.transfer_offset * keep;
  // β changes move φ_T back and forth, so the anchored offset can point up while the
  // nominal path is at the clearance height: never aim above it or below the ground.
  if (value_of(c.p_target(1)) > value_of(y_clear)) c.p_target(1) = y_clear;
  if (value_of(c.p_target(1)) < value_of(y_support)) c.p_target(1) = y_support;
  // Likewise horizontally: keep it in the CWV (convex, and inside every slice between the
  // support and clearance heights).
  const Vec2<S> xz = detail_leg::closest_in_polygon(m.has_target_region ? m.target_region : m.cwv,
                                                    Vec2<S>(c.p_target(0), c.p_target(2)));
  c.p_target(0) = xz(0);
  c.p_target(2) = xz(1);
  // d(trajectory phase)/dt = (dφ/dt)/((1 − β) span), zero once at the end
  const S traj_span = trajectory_span(m, st);
  const bool moving = fwd ? value_of(phi_T) < 1.0 : value_of(phi_T) > 0.0;
  const S rate = value_of(st.beta) < 1.0 && moving && value_of(traj_span) > 1e-9
                     ? st.phi_rate / ((S(1) - st.beta) * traj_span)
                     : S(0);
  c.v_target = transfer_target_rate(m.transfer, phi_T, st.p_liftoff, st.foothold, y_support,
                                    y_clear) * rate;
  if (!at_end && fwd)
    c.v_target -= st.transfer_offset * (rate / span);
  else if (!at_end)
    c.v_target += st.transfer_offset * (rate / span);
  else if (!fwd && value_of(keep) > 0.0)
    c.v_target -= st.transfer_offset * (m.max_height_rate / S(off_norm));
  return c;
}

}  // namespace hexplorer::gait
