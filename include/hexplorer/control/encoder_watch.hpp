#pragma once
/// \file encoder_watch.hpp
/// The encoder watch: tells a dead encoder from a live one on a driven joint, from the
/// counts alone, once per control period (the leg node's kEncoder fault, leg_node.hpp).
/// Why: the thesis robot lost leg 5's hip encoder in support (chapter 5, §5.4), and a hip
/// count is 0.0031 rad (§2.2.4), so a live hip is silent for res/|v| between its edges.
///
/// Over the period just ended (driven by the previous commands), two rules; either gives a
/// verdict (the joint, the rule, a figure):
///  (a) the EDGE WATCH (fast).  The joint was asked to move at v_ref (support: the
///      Jacobian's joint rate; transfer/standing: the position PI's velocity command; homing:
///      the homing speed) and the PWM applied drives it at v_map (the feed-forward map, the
///      steady speed including friction and the dead zone, §5.2.1).  Bounds of its velocity:
///      v_lo moves toward min(v_ref, v_map) no faster than the slowest motor lag τ_m
///      (`motor_tau`) when that is above it and drops to it at once otherwise; v_hi mirrors
///      it toward max(v_ref, v_map); for a joint with a backlash gap the targets also take
///      u·v_nl, the speed without friction (the motor crosses its gap against a fraction of
///      its friction, faster than the map).  (A drive approaches its steady speed with a lag ≤ τ_m,
///      and friction only stops it sooner, so v_lo ≤ v ≤ v_hi; a reversal is bounded by the
///      deceleration from the old speed, not only by the new one.)  Their exact integrals
///      since the last edge bound the travel: s_lo ≤ Δx ≤ s_hi.  With d the last edge's
///      direction, a live encoder must have shown an edge once
///          d = +1:  s_lo > n·res  (on past the next boundary)  or  −s_hi > b + n·res
///                   (back through the gap b and the boundary just crossed);
///          d = −1:  the mirror;   no edge yet (d = 0, also after a brake: the brake
///                   leaves the joint free in its gap): either way beyond b + n·res,
///      n = `edge_counts` per joint.  At an edge the bounds restart from the boundary, the
///      upper one a period's motion past it.  With exact bounds the reach (the left sides
///      over res) stays below 1 count; the margin n − 1 covers a map that overstates the
///      speed by up to (n − 1)/n.
///      JITTER: a reading is the count of the position moved by up to ±J counts
///      (`jitter_counts`; a quadrature encoder vibrating at an edge toggles across it).  An
///      edge then says only that the joint is within J of its boundary, and a cell is left
///      for certain only J past its far boundary: between the last edge and the one that
///      must follow lie up to 1 + 2J counts (forward; against the edge 2J + b, inside the
///      same allowance).  So the reach is judged against n·(1 + 2J): the same margin n over
///      the travel a live jittering encoder may be silent for.  A TOGGLE, a reading back in
///      either of the two cells about the boundary the bounds restarted at, is no new edge
///      for them (live, the joint is within J of that boundary, and the allowance holds from
///      it), so an encoder that toggles on one edge while its joint is driven away is told
///      like a frozen one; any other edge restarts them.  Only an edge that jitter cannot
///      explain tells the way the joint was last pushed, which decides the side of the gap b:
///      the reading moved by ≥ 1 + 2J counts from the one before it or, while the way is
///      unknown, from the farthest reading the other way since it became unknown (then the
///      joint's counted position has moved); it restarts the bounds.  An edge against d that
///      jitter can explain (a toggle, or a reading two cells back at J ≥ 0.5) sets d = 0
///      (the gap allowed either way), which an edge along d does not undo.  J = 0: every
///      edge is a proof or leaves the two cells, the rule above unchanged.  The reach is
///      judged at every driven tick the bounds did not restart.  A dead (frozen) count
///      shows no edge at all, so it is still told, n·(1 + 2J)·res/|v| past the last restart
///      (at or before its last edge; + b/|v| when the way was unknown then).
///      LOADED (the foot's contact switch closed this tick or the last): the map holds the
///      drive's friction and (on the ground) its standing load, not the load of the moment,
///      and a self-locking drive's load only resists: it slows the drive by at most
///      ΔF·v_nl/F_s (the speed–torque line, F_s = max_force, v_nl = max_speed; viscous
///      friction only makes it less) and never reverses it.  The load of the moment is seen
///      in the counts while they move: the LOAD OBSERVER takes, at each edge along the way
///      the joint was going, the shortfall of its travel since the bounds last restarted
///      (|dc| + 2J counts) behind the map's (its speed through τ_m, integrated exactly) over
///      that time: d = the speed the load takes off the map now (≥ 0; 0 unloaded).  Between
///      edges the load may still grow, by at most `load` (ΔF·v_nl/F_s = `load_speed`).  So
///      v_lo's target also takes v_slow = the map's speed moved toward zero by d +
///      `load_speed`, not past it (v_hi's likewise for reverse motion): a bound on the speed
///      rather than a longer horizon, which would blunt the rule for unloaded joints too.
///      A dead count shows no edge, so d stays what the load took off while it was live.
///      The price: in a loaded leg a dead encoder is told only once the PI has wound the PWM
///      past the load it last carried and the allowance.
///      BREAKAWAY BAND: under a position loop (a transfer target), a PWM less than
///      `edge_duty_margin` past the map's dead-zone edge bounds the joint's slow side by 0,
///      not by the map: a screw creeping onto its target there stops, live, when its own
///      breakaway lies above the map's edge (static friction, the hanging leg's weight), with
///      its PWM unchanged, as a dead count would look.  A dead encoder there is told once the
///      loop has wound its PWM past the band.  (The stall rule's prediction P takes the band
///      too.)  Not under velocity control (a support stroke): there the PI tracks a rate and
///      a slow support screw is told within its count bound.
///      Latency ≈ n·(1 + 2J)·res/|v| past the last edge, judged at the control ticks; after
///      a reversal add the gap and the deceleration.  No rule on the edges can beat res/|v| (a live
///      encoder is silent that long), so a hip slower than ≈ 0.045 rad/s cannot be judged
///      within 100 ms, nor any joint inside its backlash.  `edge_reach_peak` keeps the
///      largest reach of a run (the measured margin).
///  (b) the STALL rule (slow, any speed): with G = backlash + `margin_counts` counts and P
///      the open-loop travel the map predicts since the last count change — its speed
///      follows the map's speed for the PWM applied (signed) through τ_m, a = dt/(τ_m + dt)
///      per driven period without an edge, and P sums it × dt — a joint driven above the
///      dead zone + `duty_margin` for more than `stall_time` with P > G, or with
///      P > `travel_factor` × G.  Loaded, P follows v_slow and only a PWM with v_slow ≠ 0
///      counts as driven (a load may hold the drive at any PWM its allowance covers).
///
/// Model apart from state (`EncoderWatchModel` immutable, `EncoderWatchState` mutable);
/// `encoder_watch_step` is the step.  Real-time safe: no allocation, no exceptions, no
/// locks, one bounded loop over the three joints.  `make_encoder_watch_model` runs at
/// configuration and may allocate (the reason string).  The tuned allowances and the runs
/// that chose them: docs/tuning.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/hal/leg_io.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::control {

/// What a user chooses for the encoder watch, per joint {L1, L2, hip} where an array.
struct EncoderWatchConfig {
  double duty_margin = 0.10;   ///< stall rule: driven means |PWM| ≥ the map's dead-zone edge + this [duty]
  double stall_time = 0.15;    ///< stall rule: driven this long with P > G [s]
  double travel_factor = 1.5;  ///< stall rule: P > this × G whatever the time
  /// Counts in G = backlash + margin (screws: 0.44 mm, a few ticks at full speed).
  std::array<double, 3> margin_counts{400.0, 400.0, 2.0};
  /// Edge watch: n, the counts of least motion with no edge {L1, L2, hip}, on top of the
  /// backlash when the motion is against the last edge's direction (screws: 20 of their
  /// 1.1 µm counts).
  std::array<double, 3> edge_counts{20.0, 20.0, 1.2};
  /// Edge watch: J, the largest jitter of a reading [counts, 0 to 1] {L1, L2, hip}, a
  /// property of the encoder and its mounting: the position is counted after a disturbance
  /// of up to ±J counts, so the allowance is n·(1 + 2J) counts and the latency grows by the
  /// same factor (0: counts taken as exact; the simulations set their
  /// --sensor-noise jitter).
  std::array<double, 3> jitter_counts{0.0, 0.0, 0.0};
  /// Load allowance of a LOADED leg: the largest load {L1 [N], L2 [N], hip [N m]} a drive
  /// may take on beyond the load it was last seen to carry (the load observer: the map's
  /// speed less the speed it ran at between its last two edges).  A self-locking drive's
  /// load only resists, so it slows the drive by at most load × max_speed / max_force (the
  /// motor's speed–torque line) and never reverses it: the least speed of a driven joint is
  /// the map's speed less the observed load's share and that, not less than zero.  Larger
  /// costs latency for a dead encoder in a loaded leg; 0: the map and the observed load
  /// bound the speed.  Unused on a stand (no contact).
  std::array<double, 3> load{80.0, 80.0, 2.0};
  /// Edge watch: the breakaway band {L1, L2, hip} [duty], under a position loop only.  A PWM
  /// less than this past the map's dead-zone edge is not taken to move the drive (the slow
  /// side of its bounds is 0): a live screw creeping onto a transfer target stops there when
  /// its own breakaway lies above the map's (static friction, the leg's weight); the band
  /// covers the creeps measured on the physics (docs/tuning.md).  0 on the hip: its encoder
  /// is the one the thesis lost (§5.4), told at its count bound.
  std::array<double, 3> edge_duty_margin{0.03, 0.03, 0.0};
};

/// Immutable model of the watch over one leg's three joints {L1, L2, hip}.
struct EncoderWatchModel {
  std::array<double, 3> resolution{};  ///< joint units per count
  std::array<double, 3> backlash{};    ///< [joint units]
  /// The most a loaded drive can slow below its map's speed, beyond the load it was last
  /// seen to carry, before its next edge: load × max_speed / max_force [unit/s] (the
  /// speed–torque line; viscous friction only makes it less).
  std::array<double, 3> load_speed{};
  /// The no-load speed v_nl of each drive [unit/s]: u·v_nl bounds its speed at duty u under
  /// any friction, the least inside a backlash gap.
  std::array<double, 3> free_speed{};
  /// The edge watch's allowance n·(1 + 2J) [counts] (`edge_counts`, `jitter_counts`).
  std::array<double, 3> edge_allowance{};
  std::array<FeedforwardMap, 3> feedforward{};  ///< PWM → steady speed of each drive
  double motor_tau = 0.05;  ///< upper bound of the drives' lag τ_m [s]
  EncoderWatchConfig config;
};

/// Mutable state of the watch.
struct EncoderWatchState {
  std::array<std::int32_t, 3> last_count{};
  std::array<double, 3> driven_time{}, predicted_travel{}, predicted_speed{};
  bool counts_primed = false;
  // Edge watch: lower and upper bounds of the joint's velocity and of its travel since the
  // last edge; the direction of that edge (+1, −1; 0 none yet); the largest reach seen
  // [counts] (what n·(1 + 2J) is compared with; < 1 + 2J for a live encoder when the bounds
  // hold).
  std::array<double, 3> v_lo{}, v_hi{}, travel_lo{}, travel_hi{}, edge_reach_peak{};
  std::array<std::int8_t, 3> edge_dir{};
  // While the way is unknown (edge_dir 0): the lowest and highest readings since then.
  std::array<std::int32_t, 3> band_lo{}, band_hi{};
  // The reading the bounds restarted at and the way of that edge (+1 up, −1 down; 0 none
  // yet): the boundary below it (up) or above it (down) is the one a toggle crosses.
  std::array<std::int32_t, 3> anchor{};
  std::array<std::int8_t, 3> anchor_way{};
  bool contact_prev = false;  ///< the foot's contact switch at the last tick (a loaded leg)
  // The load observer of a loaded leg: the map's speed through the lag τ_m and its travel
  // since the bounds last restarted, the time since then, and the speed the load was seen
  // to take off the map at the last edge along the motion (≥ 0; 0 unloaded).
  std::array<double, 3> map_speed{}, map_travel{}, since_restart{}, load_deficit{};
};

/// Which rule judged a joint's encoder dead.
enum class EncoderRule : std::uint8_t {
  kNone = 0,
  kEdge,         ///< (a): no edge although the joint must have crossed n·(1 + 2J) cells
  kStallTime,    ///< (b): driven for more than `stall_time` with P > G
  kStallTravel,  ///< (b): P > `travel_factor` × G
};

/// The watch's verdict over one period: a joint judged dead, or none.
struct EncoderVerdict {
  EncoderRule rule = EncoderRule::kNone;
  std::size_t joint = 0;  ///< 0 L1, 1 L2, 2 hip
  /// kEdge: the reach × res [unit]; kStallTime: the driven time [s]; kStallTravel: |P| [unit].
  double value = 0.0;
  bool dead() const noexcept { return rule != EncoderRule::kNone; }
};

/// The slowest a drive loaded by `load` can run below its map's speed (the speed–torque
/// line through max_speed and max_force; 0 for a drive without a stall force).
inline double encoder_load_speed(double load, const ActuatorModel& drive) noexcept {
  return drive.max_force > 0.0 ? load * drive.max_speed / drive.max_force : 0.0;
}

/// Builds the watch's model from its configuration, the three drives {L1, L2, hip}, their
/// feed-forward maps and the upper bound τ_m of their lags.  False with the reason when a
/// figure is invalid.
inline bool make_encoder_watch_model(const EncoderWatchConfig& cfg, const std::array<ActuatorModel, 3>& drives,
                                     const LegFeedforward& ff, double motor_tau, EncoderWatchModel& out,
                                     std::string* why) {
  auto fail = [&](const std::string& e) {
    if (why != nullptr) *why = "encoder watch: " + e;
    return false;
  };
  auto nonneg = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!nonneg(cfg.duty_margin)) return fail("duty_margin must be finite and >= 0");
  if (!nonneg(cfg.stall_time)) return fail("stall_time must be finite and >= 0");
  if (!nonneg(cfg.travel_factor)) return fail("travel_factor must be finite and >= 0");
  if (!nonneg(motor_tau)) return fail("motor_tau must be finite and >= 0");
  EncoderWatchModel m;
  m.config = cfg;
  m.motor_tau = motor_tau;
  for (std::size_t j = 0; j < 3; ++j) {
    const std::string joint = std::string(kJointNames[j]) + ": ";
    const ActuatorModel& d = drives[j];
    if (!(d.counts_per_unit > 0) || !std::isfinite(d.counts_per_unit))
      return fail(joint + "counts_per_unit must be finite and > 0");
    if (!nonneg(d.backlash)) return fail(joint + "backlash must be finite and >= 0");
    if (!nonneg(cfg.margin_counts[j])) return fail(joint + "margin_counts must be finite and >= 0");
    if (!nonneg(cfg.edge_counts[j])) return fail(joint + "edge_counts must be finite and >= 0");
    if (!nonneg(cfg.load[j])) return fail(joint + "load must be finite and >= 0");
    if (!(cfg.edge_duty_margin[j] >= 0.0 && cfg.edge_duty_margin[j] <= 1.0))
      return fail(joint + "edge_duty_margin must be in [0, 1] duty");
    if (!(cfg.jitter_counts[j] >= 0.0 && cfg.jitter_counts[j] <= 1.0))
      return fail(joint + "jitter_counts must be in [0, 1] counts");
    std::string w;
    if (!is_valid_feedforward_map(ff.joint[j], &w)) return fail(joint + "feed-forward map: " + w);
    m.resolution[j] = 1.0 / d.counts_per_unit;
    m.backlash[j] = d.backlash;
    m.load_speed[j] = encoder_load_speed(cfg.load[j], d);
    if (!nonneg(d.max_speed)) return fail(joint + "max_speed must be finite and >= 0");
    m.free_speed[j] = d.max_speed;
    m.edge_allowance[j] = cfg.edge_counts[j] * (1.0 + 2.0 * cfg.jitter_counts[j]);
    m.feedforward[j] = ff.joint[j];
  }
  out = m;
  return true;
}

/// Resets the watch (the first step then only takes the counts).
inline void encoder_watch_reset(EncoderWatchState& st) noexcept { st = EncoderWatchState{}; }

/// The watch over the period `dt` just ended.  `s`: the sensors read now; `applied`: the
/// commands of that period (a released brake drives the joints unless the E-stop latch
/// holds them); `v_reference`: the joint velocities the controller asked for over it
/// [unit/s] (0 when braked); `position_controlled`: they came from the joints' position loops
/// (a transfer target: the breakaway band applies).  With `armed` the first joint judged dead ends the step (its
/// verdict returned, the state left as at the verdict); unarmed the watch keeps its bounds,
/// timers and peak and returns no verdict.  Real-time safe.
inline EncoderVerdict encoder_watch_step(const EncoderWatchModel& m, EncoderWatchState& st, const hal::LegSensors& s,
                                         const hal::LegCommands& applied, const std::array<double, 3>& v_reference,
                                         bool position_controlled, double dt, bool armed) noexcept {
  // Loaded over some of the period: its foot's contact switch closed now or at its start.
  const bool loaded = s.foot_contact || st.contact_prev;
  st.contact_prev = s.foot_contact;
  if (!st.counts_primed) {
    st.last_count = s.counts;
    st.band_lo = st.band_hi = s.counts;
    st.counts_primed = true;
    return {};
  }
  const bool driven = !applied.brake && !s.estop_latched;
  const double tau = m.motor_tau;
  const double e = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
  for (std::size_t j = 0; j < 3; ++j) {
    const FeedforwardMap& ff = m.feedforward[j];
    const double u = applied.pwm[j];
    const double v_map = feedforward_velocity(ff, u);
    // Loaded, the drive runs anywhere between the map's speed and that less the speed the
    // load it was last seen to carry takes off and the speed a further `load` takes off
    // (toward zero, never past it: the load only resists).
    if (!loaded) st.load_deficit[j] = 0.0;
    const double slow = loaded ? m.load_speed[j] + st.load_deficit[j] : 0.0;
    const double v_slow = v_map > 0.0 ? std::fmax(v_map - slow, 0.0) : std::fmin(v_map + slow, 0.0);
    // The breakaway band: under a position loop, a PWM less than `edge_duty_margin` past the
    // map's dead-zone edge need not move the drive.
    const double edge = u >= 0.0 ? ff.forward.duty[0] : ff.reverse.duty[0];
    const bool moves = !position_controlled || std::fabs(u) >= edge + m.config.edge_duty_margin[j];
    // (a) The edge watch: bounds of the joint's velocity and of its travel since the last
    // edge over the period just ended.
    const std::int32_t dc = s.counts[j] - st.last_count[j];
    double dS_lo = 0.0, dS_hi = 0.0;
    if (driven) {
      const double v_ref = v_reference[j];
      // Inside a backlash gap the motor turns against a fraction of its friction, so the
      // map's speed is no bound there: a joint with a gap may run up to u·v_nl (the
      // speed–torque line without friction) the way its PWM points.  That widens only the
      // fast side of the bounds, in the PWM's direction.
      const double v_free = m.backlash[j] > 0.0 ? u * m.free_speed[j] : 0.0;
      // The map's two sides; inside the breakaway band the drive may stand still, so the
      // slow side (the lower for u ≥ 0, the upper for u < 0) is 0 there.
      const double map_lo = u >= 0.0 && !moves ? 0.0 : std::fmin(v_map, v_slow);
      const double map_hi = u < 0.0 && !moves ? 0.0 : std::fmax(v_map, v_slow);
      const double lo_target = std::fmin(std::fmin(v_ref, std::fmin(v_free, 0.0) < 0.0 ? v_free : v_ref), map_lo);
      const double hi_target = std::fmax(std::fmax(v_ref, std::fmax(v_free, 0.0) > 0.0 ? v_free : v_ref), map_hi);
      // v_lo rises toward its target no faster than the slowest lag and drops at once;
      // v_hi falls no faster than the slowest lag and rises at once (exact integrals of
      // the first-order lag over the period).
      auto bound = [&](double& v, double target, bool rising_slow, double& dS) {
        if (rising_slow ? target > v : target < v) {
          dS = target * dt + (v - target) * tau * (1.0 - e);
          v = target + (v - target) * e;
        } else {
          v = target;
          dS = target * dt;
        }
      };
      bound(st.v_lo[j], lo_target, true, dS_lo);
      bound(st.v_hi[j], hi_target, false, dS_hi);
      st.travel_lo[j] += dS_lo;
      st.travel_hi[j] += dS_hi;
      // The load observer's prediction: the map's speed through the lag (exact integral).
      const double v0 = st.map_speed[j];
      st.map_travel[j] += v_map * dt + (v0 - v_map) * tau * (1.0 - e);
      st.map_speed[j] = v_map + (v0 - v_map) * e;
      st.since_restart[j] += dt;
    } else {
      // Braked: the bounds restart, and so does the side of the backlash the motor is on.
      // Held by the brake, the joint is free inside its gap (the body's weight, the other
      // legs push it), so the last edge no longer says which way the motor is engaged: the
      // next edge is due only beyond the gap either way, as before any edge.
      st.v_lo[j] = st.v_hi[j] = 0.0;
      st.travel_lo[j] = st.travel_hi[j] = 0.0;
      st.map_speed[j] = st.map_travel[j] = st.since_restart[j] = 0.0;
      st.edge_dir[j] = 0;
      // Nothing before the brake proves a direction or anchors a toggle either.
      st.band_lo[j] = st.band_hi[j] = s.counts[j];
      st.anchor_way[j] = 0;
    }
    bool restarted = false;
    if (dc != 0) {
      // The edge came at some instant of the period: the joint is on the boundary or up to
      // one period's motion past it (taken at its bound).
      // The way the joint was last pushed: proven by a move of ≥ 1 + 2J counts (jitter
      // alone reads a still joint within 2J of a cell); unknown after a reading back that
      // jitter explains.
      const double proof = 1.0 + 2.0 * m.config.jitter_counts[j];
      const std::int8_t way = dc > 0 ? 1 : -1;
      const std::int32_t r = s.counts[j];
      const bool along = st.edge_dir[j] == way;  // on the way the last edge went
      bool proven = false;
      if (st.edge_dir[j] == 0) {
        st.band_lo[j] = std::min(st.band_lo[j], r);
        st.band_hi[j] = std::max(st.band_hi[j], r);
        proven = static_cast<double>(way > 0 ? r - st.band_lo[j] : st.band_hi[j] - r) >= proof;
      } else if (way != st.edge_dir[j]) {
        proven = static_cast<double>(dc > 0 ? dc : -dc) >= proof;
        if (!proven) {
          st.edge_dir[j] = 0;
          st.band_lo[j] = std::min(st.last_count[j], r);
          st.band_hi[j] = std::max(st.last_count[j], r);
        }
      }
      if (proven) st.edge_dir[j] = way;
      // The bounds restart at a proof and at a reading that leaves the two cells about the
      // anchor's boundary; a toggle across that boundary is no new edge for them (a live
      // encoder there is within J of it either way), so one that toggles while its joint is
      // driven away is still told.
      const std::int32_t a = st.anchor[j];
      const bool toggle = st.anchor_way[j] != 0 && (st.anchor_way[j] > 0 ? r >= a - 1 && r <= a : r >= a && r <= a + 1);
      restarted = proven || !toggle;
      if (restarted) {
        // The load observer: between the last restart and this edge, along the way the
        // joint was going, it moved |dc| counts (the boundaries, up to 2J of jitter) while
        // the map, driven alike, said map_travel: the shortfall over the time is the speed
        // its load takes off the map now (eq. of the speed–torque line: ΔF·v_nl/F_s).
        if (loaded && driven && along && st.since_restart[j] > 0.0) {
          const double moved = (static_cast<double>(dc > 0 ? dc : -dc) + 2.0 * m.config.jitter_counts[j]) * m.resolution[j];
          const double shortfall = way * st.map_travel[j] - moved;
          st.load_deficit[j] = std::fmax(shortfall, 0.0) / st.since_restart[j];
        }
        st.map_travel[j] = 0.0;
        st.since_restart[j] = 0.0;
        st.anchor[j] = r;
        st.anchor_way[j] = way;
        st.travel_lo[j] = dc > 0 ? 0.0 : std::fmin(dS_lo, 0.0);
        st.travel_hi[j] = dc > 0 ? std::fmax(dS_hi, 0.0) : 0.0;
      }
    }
    if (!restarted && driven) {
      const double res = m.resolution[j], gap = m.backlash[j];
      const double lo = st.travel_lo[j], hi = st.travel_hi[j];
      double reach;  // counts, compared with edge_counts
      if (st.edge_dir[j] > 0) reach = std::fmax(lo, -hi - gap) / res;
      else if (st.edge_dir[j] < 0) reach = std::fmax(-hi, lo - gap) / res;
      else reach = std::fmax(lo - gap, -hi - gap) / res;
      if (reach > st.edge_reach_peak[j]) st.edge_reach_peak[j] = reach;
      if (armed && reach > m.edge_allowance[j]) return {EncoderRule::kEdge, j, reach * res};
    }
    // (b) The stall rule.
    if (dc != 0 || !driven) {
      st.last_count[j] = s.counts[j];
      st.driven_time[j] = 0.0;
      st.predicted_travel[j] = 0.0;
      if (!driven) st.predicted_speed[j] = 0.0;
      continue;
    }
    // Loaded, only a PWM that moves the drive under its largest load counts (v_slow ≠ 0).
    if (std::fabs(u) >= edge + m.config.duty_margin && v_slow != 0.0) st.driven_time[j] += dt;
    // The predicted speed follows the map (loaded: less its largest load; 0 inside the
    // breakaway band) through the motor lag τ_m.
    const double a = dt / (m.motor_tau + dt);
    // Signed: a PWM that dithers across zero moves the joint back and forth in one cell.
    st.predicted_speed[j] += a * ((moves ? v_slow : 0.0) - st.predicted_speed[j]);
    st.predicted_travel[j] += st.predicted_speed[j] * dt;
    const double travel = std::fabs(st.predicted_travel[j]);
    // No edge is due before the motor has crossed the backlash gap (the hip encoder is on
    // the axle) and a few cells; then either rule fires.
    const double gap = m.backlash[j] + m.config.margin_counts[j] * m.resolution[j];
    const bool stalled = st.driven_time[j] > m.config.stall_time && travel > gap;
    if (armed && (stalled || travel > m.config.travel_factor * gap))
      return {stalled ? EncoderRule::kStallTime : EncoderRule::kStallTravel, j, stalled ? st.driven_time[j] : travel};
  }
  return {};
}

}  // namespace hexplorer::control
