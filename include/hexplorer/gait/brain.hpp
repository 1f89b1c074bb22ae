#pragma once
/// \file brain.hpp
/// The brain's 10 Hz gait step (thesis §5.1, Fig. 5.1; SPEC §2): filter the supervisory
/// input I(t), compute α (3.2) and β (3.12), broadcast {I, α, β, φ} to the legs, then take
/// the maximum of the legs' phase estimates φ_i as the new kinematic phase.
///
/// Shaped f(const Model&, State&, inputs…): the same functions run in one process (the
/// simulation) and across CAN (the brain board), where the broadcast and the estimates
/// become frames.  Real-time safe: no allocation, no exceptions, loops over six legs.
///
/// Signed kinematic period (Orin, §3.2; option): when the filtered command turns against
/// the reference command of the current cycle (the support-foot velocity field reverses),
/// the gait keeps its α and leg sequence and runs φ backwards, so a back-and-forth command
/// retraces the same footholds instead of stepping.  The reference is the last command
/// that moved φ forward; the test is the sign of I·I_ref with yaw weighted by r_max².
#include <array>
#include <cstdint>

#include "hexplorer/gait/butterworth.hpp"
#include "hexplorer/gait/crab_angle.hpp"
#include "hexplorer/gait/duty_factor.hpp"
#include "hexplorer/gait/leg_numbering.hpp"
#include "hexplorer/gait/modulo.hpp"
#include "hexplorer/gait/phase.hpp"
#include "hexplorer/gait/relative_phase.hpp"
#include "hexplorer/gait/support_velocity.hpp"

namespace hexplorer::gait {

/// Immutable brain parameters.
template <typename S>
struct BrainModelTpl {
  ButterworthLowpass2<S> input_filter;  ///< 0.6 Hz at 10 Hz by default (§3.2, eq. 3.31)
  S dt{S(0.1)};                            ///< gait period [s] (10 Hz)
  S u_max{S(0.05)};                        ///< transfer-foot speed U_max [m/s] (§3.1.3)
  S r_max{S(0.3)};                         ///< largest foot radius from the body axis [m] (3.12)
  /// Below this translation speed [m/s] α is held: atan2 of the input filter's decaying
  /// residue after a stop (10⁻⁶ m/s after a few seconds) flips at random, and ψ_i(α) with
  /// it.  0.5 mm/s: 1 % of U_max, a foot stroke's worth of travel per 100 s.
  S speed_deadband{S(5e-4)};
  /// ... and while the translation is below this fraction of the yaw's foot speed |ω| r_max:
  /// the filter overshoots a stop by ≈ 4 % backwards (0.8 mm/s after 2 cm/s), which in a
  /// turn on the spot would swing α by π.
  S heading_yaw_fraction{S(0.1)};
  bool signed_period = false;           ///< Orin's signed kinematic period (§3.2)
  /// Smallest duty factor the brain lets through: commands that would give less are
  /// scaled down (½, the tripod; 0 disables the guard).
  S beta_min{S(0.5)};
  /// Fastest rise of β the brain lets through [1/s] (see brain_step).
  S max_beta_rise{S(0.02)};
  /// Fastest change of α the brain lets through [rad/s] (see brain_step; 0 disables).
  S max_alpha_rate{S(0.5)};
  /// Speed governor (see brain_collect): φ advances by at most this fraction of a
  /// transfer phase per gait tick, Δφ ≤ f (1 − β), so no transfer is squeezed into fewer
  /// than 1/f ticks (steady walking takes ≈ 10; 0 disables the governor).
  S max_transfer_step{S(0.2)};
  /// ... but never less than this per tick (the builder: 2ε; near standstill the transfer
  /// legs' ε alone moves φ and must not read as a race).
  S min_phase_cap{S(0.01)};
  S governor_recovery{S(0.5)};  ///< how fast the speed comes back once the legs keep up [1/s]
  S governor_floor{S(0.2)};     ///< the slowest the governor makes the body (fraction)
  /// β (3.12) from the command before the governor's scale (the five-leg gait: see
  /// docs/gait.md, "Walking on five legs"); false: from the governed command.
  bool beta_before_governor = false;
};
using BrainModel = BrainModelTpl<double>;

/// Builds the brain model: the Butterworth input filter at `cutoff_hz` sampled at
/// 1/dt (thesis: 0.6 Hz at 10 Hz).
template <typename S>
BrainModelTpl<S> make_brain_model(S dt, S u_max, S r_max, S cutoff_hz = S(0.6),
                                  bool signed_period = false) {
  BrainModelTpl<S> m;
  m.dt = dt;
  m.u_max = u_max;
  m.r_max = r_max;
  m.signed_period = signed_period;
  m.input_filter = design_butterworth_lowpass(cutoff_hz, S(1) / dt);
  return m;
}

/// What the brain broadcasts each gait tick (and what a CAN frame carries).
template <typename S>
struct GaitBroadcastTpl {
  BodyInputsTpl<S> I{};    ///< filtered supervisory input, body frame
  S alpha{};               ///< crab angle α [rad] (3.2)
  S beta{1};               ///< duty factor β (3.12)
  S phi{};                 ///< kinematic phase φ (cycles; unbounded, φ mod 1 is the phase)
  S dt{S(0.1)};               ///< gait period [s]
  int direction = 1;       ///< +1, or −1 while a signed period runs the gait backwards
  std::uint32_t tick = 0;  ///< gait tick counter
};
using GaitBroadcast = GaitBroadcastTpl<double>;

/// Mutable brain state.
template <typename S>
struct BrainStateTpl {
  ButterworthBank<S, 4> filter{};  ///< memory of the four input channels
  BodyInputsTpl<S> filtered{};     ///< last filtered input
  BodyInputsTpl<S> commanded{};    ///< what was broadcast: filtered, scaled so β ≥ β_min
  S input_scale{1};                ///< the β ≥ β_min scale applied (1: none)
  S governor_scale{1};             ///< the speed governor's scale (1: none; brain_collect)
  BodyInputsTpl<S> reference{};    ///< the command that last moved φ forward (signed mode)
  S phi{};                         ///< kinematic phase φ
  S alpha{};                       ///< last crab angle (held at standstill)
  S heading{};                     ///< heading of the last translation that defined one
  bool heading_valid = false;      ///< the last command's translation defined a heading
  bool heading_set = false;        ///< `heading` holds a heading (one was defined since the reset)
  S beta{1};
  int direction = 1;
  std::uint32_t tick = 0;
};
using BrainState = BrainStateTpl<double>;

/// Resets the brain at standstill with phase φ0 and the filter settled at `I0`.
template <typename S>
void brain_reset(const BrainModelTpl<S>& m, BrainStateTpl<S>& st, const BodyInputsTpl<S>& I0 = {},
                 S phi0 = S(0)) {
  st = BrainStateTpl<S>{};
  const std::array<S, 4> x{I0.vx, I0.vz, I0.wy, I0.heave};
  butterworth_reset(m.input_filter, st.filter, x);
  st.filtered = I0;
  st.commanded = I0;
  st.phi = phi0;
}

/// Whether some leg is in transfer at kinematic phase φ, crab angle α and duty factor β:
/// φ_Li = [φ − ψ_i(α, β)] mod 1 > β for some i (eqs. 3.18, 3.20, 3.21).
template <typename S>
bool leg_in_transfer(const S& phi, const S& alpha, const S& beta) noexcept {
  const std::array<S, kNumGaitLegs> psi = relative_phases(alpha, beta);
  for (const S& p : psi)
    if (!is_support(leg_phase(phi, p), beta)) return true;
  return false;
}

/// The first half of a gait tick: filter the raw command, compute α and β, and return
/// the broadcast.  `raw` is the supervisory input I(t) for this tick.
template <typename S>
GaitBroadcastTpl<S> brain_step(const BrainModelTpl<S>& m, BrainStateTpl<S>& st,
                               const BodyInputsTpl<S>& raw) {
  // From rest α is taken as it comes: there is no sequence to keep.  At rest means at the
  // start, or nothing moved the body last tick AND no leg is mid-transfer at the last
  // broadcast's φ, α, β (eqs. 3.18, 3.20, 3.21).  After a stop with β < 1 the legs stand
  // mid-cycle: a new α would re-map ψ_i at once, throwing feet in the air into support and
  // support feet into transfer together (the input filter overshoots a stop by ≈ 4 %
  // backwards, enough to reverse the heading); the sequence in flight turns instead, α and
  // the translation's heading at `max_alpha_rate` as while moving.
  const bool still =
      !(value_of(support_foot_speed_bound(st.commanded.vx, st.commanded.vz, st.commanded.wy, m.r_max)) >
        value_of(m.speed_deadband));
  const bool in_flight = st.tick > 0 && leg_in_transfer(st.phi, st.alpha, st.beta);
  const bool from_rest = st.tick == 0 || (still && !in_flight);
  const std::array<S, 4> x{raw.vx, raw.vz, raw.wy, raw.heave};
  const std::array<S, 4> y = butterworth_step(m.input_filter, st.filter, x);
  st.filtered = BodyInputsTpl<S>{y[0], y[1], y[2], y[3]};
  BodyInputsTpl<S> I = st.filtered;
  // A statically stable wave gait needs β ≥ ½ (§3.1.1): scale the whole command down
  // when eq. 3.12 would give less (the thesis does not guard this).
  st.input_scale = S(1);
  if (value_of(m.beta_min) > 0.0) {
    st.input_scale = input_scale_for_duty_factor(I.vx, I.vz, I.wy, m.r_max, m.u_max, m.beta_min);
    I.vx *= st.input_scale;
    I.vz *= st.input_scale;
    I.wy *= st.input_scale;
  }
  // The heading of the body's translation turns at most `max_alpha_rate` from the last
  // one that defined a heading (not with the signed period, whose reversals keep α and run
  // φ backwards instead): see the α comment below.
  using std::sqrt;
  const S speed = sqrt(I.vx * I.vx + I.vz * I.vz);
  const double yaw_speed = value_of(I.wy) < 0.0 ? -value_of(I.wy) * value_of(m.r_max)
                                                 : value_of(I.wy) * value_of(m.r_max);
  const bool heading_valid = value_of(speed) > value_of(m.speed_deadband) &&
                             value_of(speed) > value_of(m.heading_yaw_fraction) * yaw_speed;
  if (heading_valid) {
    S h = crab_angle(I.vx, I.vz);
    if (!m.signed_period && (st.heading_valid || (in_flight && st.heading_set)) &&
        value_of(m.max_alpha_rate) > 0.0) {
      S d = h - st.heading;  // shortest way round
      if (value_of(d) > kPi<double>) d -= S(2 * kPi<double>);
      if (value_of(d) < -kPi<double>) d += S(2 * kPi<double>);
      const S step = m.max_alpha_rate * m.dt;
      if (value_of(d) > value_of(step) || value_of(d) < -value_of(step)) {
        using std::cos;
        using std::sin;
        h = mod2pi(st.heading + (value_of(d) > 0.0 ? step : -step));
        I.vx = speed * cos(h);
        I.vz = speed * sin(h);
      }
    }
    st.heading = h;
    st.heading_set = true;
  }
  st.heading_valid = heading_valid;
  // The speed governor's scale from the last collect: when the legs asked φ to run faster
  // than transfers can follow, the body slows instead (brain_collect).
  const BodyInputsTpl<S> ungoverned = I;
  I.vx *= st.governor_scale;
  I.vz *= st.governor_scale;
  I.wy *= st.governor_scale;
  st.commanded = I;
  int direction = 1;
  if (m.signed_period) {
    const S dot = I.vx * st.reference.vx + I.vz * st.reference.vz +
                  I.wy * st.reference.wy * m.r_max * m.r_max;
    if (value_of(dot) < 0.0) {
      direction = -1;  // run the current cycle backwards: same α, reversed foot motion
    } else if (value_of(I.vx * I.vx + I.vz * I.vz + I.wy * I.wy * m.r_max * m.r_max) > 0.0) {
      st.reference = I;
    }
  }
  // α from the command that defines the leg sequence: in a reversed cycle, the reference.
  const BodyInputsTpl<S>& heading = direction > 0 ? I : st.reference;
  // α, rate-limited (§3.2): the Butterworth filter smooths v_x and v_z, but a heading
  // reversal passes through low speed where atan2 swings fast (120° in ≈ 0.5 s for the
  // thesis's 0.6 Hz filter), and ψ_i(α) with it: legs are thrown between support and
  // transfer.  The leg sequence follows α at most `max_alpha_rate`.  The translation's
  // heading is limited the same way above (not in the thesis), so the support feet move
  // the way the sequence assumes: footholds placed for one heading that the body then
  // leaves at 3.5 rad/s (the filter's speed through a 120° step) end up on the wrong side
  // of their workspaces, and the phase races to lift them (the measurement:
  // docs/tuning.md, max_alpha_rate).  The body turns onto the new heading in a curve of the
  // filtered speed instead of passing through the filter's slow diagonal.
  // (No heading — standing, or a turn on the spot with the filter's residue — holds α.)
  const S alpha_target = direction > 0 ? (heading_valid ? st.heading : st.alpha)
                                       : crab_angle_or_hold(heading.vx, heading.vz, st.alpha,
                                                            value_of(m.speed_deadband));
  if (from_rest || !(value_of(m.max_alpha_rate) > 0.0)) {
    st.alpha = alpha_target;
  } else {
    S d = alpha_target - st.alpha;  // shortest way round
    if (value_of(d) > kPi<double>) d -= S(2 * kPi<double>);
    if (value_of(d) < -kPi<double>) d += S(2 * kPi<double>);
    const S step = m.max_alpha_rate * m.dt;
    if (value_of(d) > value_of(step)) d = step;
    if (value_of(d) < -value_of(step)) d = -step;
    st.alpha = mod2pi(st.alpha + d);
  }
  // (3.12), with its rises rate-limited: a rising β turns transfer legs into support legs
  // (φ_L ≤ β), and one swept in high above the ground needs ≈ 1 s at U_max to land; the
  // thesis's 0.6 Hz filter lets β rise by 0.1 in 0.3 s when a heading reversal passes
  // through low speed (§3.2).  A β below eq. 3.12's only makes transfers slower than
  // U_max requires, so falls pass at once.  `max_beta_rise` is slow enough that the dip of
  // the filtered speed a 120° heading step causes (a third, for half a second, even
  // through the heading limiter) cannot push a landing foot's φ_T to its end in one tick
  // (the values tried: docs/tuning.md).
  // (With beta_before_governor, from the command the governor slowed: a β above the governed
  // command's would only make the transfers slower than U_max, and a governed β that rises
  // as the body slows shortens the transfers the governor's cap allows, which slows it more.)
  const BodyInputsTpl<S>& I_beta = m.beta_before_governor ? ungoverned : I;
  const S beta_eq = duty_factor(I_beta.vx, I_beta.vz, I_beta.wy, m.r_max, m.u_max);
  const S beta_cap = st.tick == 0 ? beta_eq : st.beta + m.max_beta_rise * m.dt;
  st.beta = value_of(beta_eq) < value_of(beta_cap) ? beta_eq : beta_cap;
  st.direction = direction;
  GaitBroadcastTpl<S> b;
  b.I = I;
  b.alpha = st.alpha;
  b.beta = st.beta;
  b.phi = st.phi;
  b.dt = m.dt;
  b.direction = direction;
  b.tick = st.tick++;
  return b;
}

/// The second half of a gait tick (§5.1): the new kinematic phase is the maximum of the
/// legs' estimates φ_i (the minimum when running backwards).  Legs that sent nothing this
/// tick (`valid[i]` false: faulted or silent) are left out; with no estimate at all φ
/// stays.  Returns the new φ.
///
/// Speed governor (not in the thesis).  When the command changes (a heading step, a yaw
/// rate that stops), support feet placed for the old command can find their boundary close
/// under the new one; each asks for the phase rate that lifts it in time, the maximum races
/// (the measurement: docs/tuning.md, max_transfer_step), every transfer is squeezed and for
/// a tick two feet are down.
/// So the advance is capped at Δφ ≤ max(f (1 − β), min_phase_cap) — no transfer shorter than
/// 1/f ticks — and the body is slowed for the next tick in proportion, s ← s · cap / asked
/// (not below governor_floor): a support leg's need scales with the body's speed, so the one
/// that asked too much is within its margin at the rate granted.  Once the requests fit, s
/// recovers at governor_recovery.  A leg denied a boundary advance runs on, slowed, into
/// the CWV's margin (the CWV is the workspace scaled by 0.95).
template <typename S>
S brain_collect(const BrainModelTpl<S>& m, BrainStateTpl<S>& st, const std::array<S, kNumGaitLegs>& phi_estimate,
                const std::array<bool, kNumGaitLegs>& valid) {
  bool any = false;
  S best = st.phi;
  for (int i = 0; i < kNumGaitLegs; ++i) {
    if (!valid[i]) continue;
    const double e = value_of(phi_estimate[i]);
    if (!any || (st.direction > 0 ? e > value_of(best) : e < value_of(best))) best = phi_estimate[i];
    any = true;
  }
  if (any && value_of(m.max_transfer_step) > 0.0) {
    S cap = m.max_transfer_step * (S(1) - st.beta);
    if (value_of(cap) < value_of(m.min_phase_cap)) cap = m.min_phase_cap;
    const S asked = st.direction > 0 ? best - st.phi : st.phi - best;
    if (value_of(asked) > value_of(cap)) {
      best = st.phi + S(st.direction) * cap;
      S s = st.governor_scale * cap / asked;
      if (value_of(s) < value_of(m.governor_floor)) s = m.governor_floor;
      st.governor_scale = s;
    } else {
      const S s = st.governor_scale + m.governor_recovery * m.dt;
      st.governor_scale = value_of(s) < 1.0 ? s : S(1);
    }
  }
  st.phi = best;
  return st.phi;
}

}  // namespace hexplorer::gait
