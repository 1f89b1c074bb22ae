#pragma once
/// \file leg_node_model.hpp
/// What a leg node is: the user's choices (`LegNodeConfig`) and the immutable model built
/// from them, the robot model, the leg's gait model and its feed-forward maps
/// (`LegNodeModel`, `make_leg_node_model`).  The state is leg_node_state.hpp's; the node,
/// leg_node.hpp.  `make_leg_node_model` runs at configuration and may allocate.
#include <array>
#include <cmath>
#include <string>

#include "hexplorer/control/encoder_watch.hpp"
#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/velocity_estimator.hpp"
#include "hexplorer/control/velocity_pi.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"
#include "hexplorer/kinematics/inverse_kinematics.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::control {

/// The deepest ground search a leg node accepts (LegNodeConfig::contact_search_depth) [m].
inline constexpr double kMaxContactSearchDepth = 0.03;
/// The fastest (LegNodeConfig::contact_search_rate) [m/s]: U_max, the speed a foot comes
/// down at touch-down (§3.1.3); the height loop's saturation bounds the foot anyway.
inline constexpr double kMaxContactSearchRate = 0.05;

/// The longest light-foot hold a leg node accepts (LegNodeConfig::light_foot_hold) [s].
inline constexpr double kMaxLightFootHold = 5.0;
/// The longest lift hold a leg node accepts (LegNodeConfig::lift_hold_time) [s].
inline constexpr double kMaxLiftHoldTime = 1.0;
/// The furthest into its transfer a held leg may get (LegNodeConfig::lift_hold_phase).
inline constexpr double kMaxLiftHoldPhase = 0.5;
/// The fastest lift-off unload (LegNodeConfig::lift_unload_rate) [m/s]: U_max, the height
/// loop's cap; the longest [s]; the furthest into the transfer it may run.
inline constexpr double kMaxLiftUnloadRate = 0.05;
inline constexpr double kMaxLiftUnloadTime = 1.0;
inline constexpr double kMaxLiftUnloadPhase = 0.5;

/// What a user chooses for a leg node (the rest comes from the robot and gait models).
struct LegNodeConfig {
  double dt = 0.01;                  ///< control period [s] (100 Hz)
  // Homing (§2.2.4).
  double screw_home_speed = 0.005;   ///< [m/s]: 43 mm of travel in 8.6 s
  double hip_home_speed = 0.1;       ///< [rad/s]: 60° in 10.5 s
  double screw_home_timeout = 15.0;  ///< stage 1 [s]
  double hip_home_timeout = 15.0;    ///< each of stages 2 and 3 [s]
  double hip_span_tolerance = 0.05;  ///< |measured − model θ3 span| [rad]
  // Encoder watch: the defaults and their rules are EncoderWatchConfig's (encoder_watch.hpp).
  double encoder_duty_margin = EncoderWatchConfig{}.duty_margin;      ///< EncoderWatchConfig::duty_margin
  double encoder_stall_time = EncoderWatchConfig{}.stall_time;        ///< EncoderWatchConfig::stall_time
  double encoder_travel_factor = EncoderWatchConfig{}.travel_factor;  ///< EncoderWatchConfig::travel_factor
  std::array<double, 3> encoder_margin_counts = EncoderWatchConfig{}.margin_counts;  ///< EncoderWatchConfig::margin_counts
  std::array<double, 3> edge_watch_counts = EncoderWatchConfig{}.edge_counts;        ///< EncoderWatchConfig::edge_counts
  std::array<double, 3> edge_watch_load = EncoderWatchConfig{}.load;                 ///< EncoderWatchConfig::load
  std::array<double, 3> edge_watch_jitter = EncoderWatchConfig{}.jitter_counts;     ///< EncoderWatchConfig::jitter_counts
  std::array<double, 3> edge_watch_duty_margin = EncoderWatchConfig{}.edge_duty_margin;  ///< EncoderWatchConfig::edge_duty_margin
  bool encoder_watch = true;  ///< false: the watch runs but faults nothing (read at every tick)
  /// A transfer target's IK beyond a joint limit by more than this is a fault (kIkJointLimit);
  /// less is rounding on the CWV boundary and is clamped {L1 [m], L2 [m], hip [rad]}.
  std::array<double, 3> ik_limit_tolerance{5e-4, 5e-4, 0.005};
  /// Transfer joint targets are kept this far inside the joint range {m, m, rad}: the
  /// under-travel and IR switches sit exactly at the range ends, so a target on an end
  /// would trip a switch (a fault outside homing) however well the joint arrives.
  std::array<double, 3> target_clearance{3e-4, 3e-4, 0.01};
  /// A joint reading (homed) further than this outside its range is impossible — the hard
  /// stops sit 2 mm / 4° beyond the limits — so the reading is wrong: a fault
  /// (kReadingOutOfRange) before the kinematics use it {L1 [m], L2 [m], hip [rad]}.
  std::array<double, 3> reading_margin{3e-3, 3e-3, 0.08};
  /// A limit switch sits at its joint's range end; one that closes with the joint's count
  /// further than this from that end says the count is wrong, not the joint (a frozen or
  /// slipped encoder, whose live joint ran on): an encoder fault of that joint
  /// (kCountAwayFromSwitch), not a limit-switch fault {L1 [m], L2 [m], hip [rad]}.  Above the
  /// switch's and the homing's spread (a count, the hip's 0.01 rad backlash); each finite and > 0.
  std::array<double, 3> switch_count_tolerance{2e-3, 2e-3, 0.05};
  // Contact.
  bool expect_ground_contact = false;  ///< false on a stand ("swimming")
  double contact_debounce = 0.05;      ///< [s]
  double contact_window_lo = 0.15, contact_window_hi = 0.85;  ///< φ_S window
  /// Ground search (§3.2, lost contact in support; §5.2.1's height loop): a foot that should
  /// be down — a support foot, or a transfer foot planted on its foothold (late touch-down) —
  /// whose contact switch is open lowers its height-loop target below the support height at
  /// `contact_search_rate` [m/s], up to `contact_search_depth` [m]; the depth found is held
  /// for the rest of the support and dropped at lift-off.  The switch is a threshold on load
  /// (1 mm of spring), not on ground: a foot on the ground but light (the foot opposite a
  /// lone transfer leg carries W/9) closes it again within 1–2 mm.  Contact lost in support
  /// is a fault only once the search is exhausted (the depth reached and the switch still
  /// open for `contact_debounce`).  The joint range guard of the support step still bounds
  /// the foot.  Range: rate in (0, 0.05] (U_max); depth in [0, 0.03] (0: no
  /// search, the fault after the debounce; 30 mm is most of the 40 mm lift: deeper is a
  /// hole, not a light foot).  Values tried: docs/tuning.md.
  double contact_search_rate = 0.02;
  double contact_search_depth = 0.01;
  /// A light foot of the five-leg walk (leg_ground_search.hpp): a support foot whose switch
  /// opens after it has closed in this stance holds its height and counts as down for up to
  /// this long [s] before it searches.  Range [0, 5] (0: it searches at once).
  double light_foot_hold = 1.0;
  /// Lift hold (leg_lift_hold.hpp; walking on the ground): a leg due to lift off (φ_L past
  /// β, eq. 3.21) whose bit in the brain's lift-permit mask is clear keeps its foot in
  /// support until the bit is set, for at most `lift_hold_time` [s] and while φ_T ≤
  /// `lift_hold_phase`; then it lifts anyway (the brain's support watch judges what
  /// follows).  Range: time [0, 1] (0: no hold, the default: on the physics the hold
  /// removes most hand-over dips at 2 cm/s but halts more walks and slows them, see
  /// docs/campaigns.md, "The lift hold"; 0.3 s is the bound measured there); phase [0, 0.5]
  /// (the brain counts a foot down in the first half of its transfer as about to lift,
  /// brain_lift_permit.hpp; what is left, ≥ 0.4 of the transfer before touchdown_phase, is
  /// the trajectory's).  Values tried: docs/tuning.md.
  double lift_hold_time = 0.0;
  double lift_hold_phase = 0.3;
  /// Lift-off unload (leg_lift_unload.hpp; walking on the ground): a lift-off whose foot's
  /// switch is closed first rises at `lift_unload_rate` [m/s] under the support step's
  /// velocity control, moving with the ground, until the switch opens — for at most
  /// `lift_unload_time` [s] and while φ_T ≤ `lift_unload_phase`.  Range: rate [0, 0.05]
  /// (0: off; U_max, the height loop's cap); time [0, 1]; phase [0, 0.5] (as the lift
  /// hold's).  Values tried: docs/tuning.md.
  double lift_unload_rate = 0.05;
  double lift_unload_time = 0.3;
  double lift_unload_phase = 0.3;
  /// ... and in a turn the support ends up to `lift_unload_lead` [s] before the CWV's
  /// boundary, so that the unload has room to follow the ground (leg_lift_unload.hpp,
  /// liftoff_lead).  Range [0, 1] (the unload time's; 0: at the boundary).  Values tried:
  /// docs/tuning.md.
  double lift_unload_lead = 0.2;
  /// The lift-off unload and the late touch-down carried with the ground run only at
  /// β ≥ `ground_carry_min_beta` (leg_lift_unload.hpp: near the gait's limit the transfer has
  /// no time to spare).  Range [0.5, 1] (β's own range at U_max; 1: only standing).  0.65:
  /// |v| + |ω| r ≤ 0.54 U_max.  Values tried: docs/tuning.md.
  double ground_carry_min_beta = 0.65;
  // Brain link.
  double brain_timeout = 0.35;  ///< no broadcast this long while walking → halt [s]
  /// The five-leg transition (leg_transition.hpp): the foot speed U of its steps (peak
  /// 2.5 U, as the gait's transfers peak at 2.5 U_max) and of the park [m/s] — the gait's
  /// U_max (the sims set it) — and how long a move may overrun before the leg stops it [s].
  double transition_speed = 0.025;
  double transition_timeout = 2.0;
  double fault_repeat = 0.1;    ///< fault report repeat period [s]
  double heartbeat_period = 0.1;
  // Support position feedback: the foot tracks the integral of eq. 3.26 from where the
  // support began (the ground point's path in {L}), with a P term on the horizontal error.
  double support_position_gain = 4.0;     ///< [1/s] (≤ 1/(4 τ_m) = 5: critically damped over the drive lag)
  double support_correction_max = 0.01;   ///< bound of the correction's horizontal speed [m/s]
  // Velocity PI (support and homing), {L1, L2, hip}.
  std::array<double, 3> velocity_kp{10.0, 10.0, 1.0};   ///< [PWM per unit/s]
  std::array<double, 3> velocity_ki{200.0, 200.0, 6.0}; ///< [PWM per unit]
  std::array<double, 3> velocity_integral_limit{0.3, 0.3, 0.3};
  // Position PI (standing, transfer).
  double motor_tau = 0.05;  ///< upper bound of the drives' τ_m [s] (kp ≤ 1/(4 τ_m))
  /// [unit/s], capped at 0.9 × the map's full-PWM speed (headroom for the PI above the
  /// feed-forward).
  std::array<double, 3> position_v_max{0.08, 0.08, 0.8};
  /// [unit/s²]: a moving transfer target is chased with a lag of v²/(2 a_max).  A target
  /// that stops under a screw at 40 mm/s is met by a setpoint braking over v/a_max ≥ 80 ms,
  /// longer than the slowest drive lag τ_m, so the screw does not coast past it onto its
  /// under-travel switch (§5.2.2: no overshoot).
  std::array<double, 3> position_a_max{0.5, 0.5, 5.0};
  std::array<double, 3> position_tolerance{5e-6, 5e-6, 0.005};
  std::array<double, 3> position_integral_band{5e-4, 5e-4, 0.02};
  std::array<double, 3> position_integral_limit{2e-3, 2e-3, 0.03};
  // Velocity estimators: accel PSD per joint.
  std::array<double, 3> estimator_psd{7e-5, 7e-5, 0.01};
  FkOptions fk{8, 1e-7};
};

/// Immutable model of one leg node.
struct LegNodeModel {
  int index = 1;                 ///< thesis leg number 1..6 (= transport endpoint)
  LegGeometry geometry;
  gait::LegGaitModel gait;
  std::array<double, 3> resolution{};  ///< joint units per count {L1, L2, hip}
  std::array<double, 3> backlash{};
  /// The most a loaded drive can slow below its map's speed beyond the load it was last
  /// seen to carry: edge_watch_load × max_speed / max_force [unit/s] (the speed–torque
  /// line; viscous friction only makes it less).
  std::array<double, 3> load_speed{};
  std::array<VelocityPiModel, 3> velocity{};
  std::array<PositionPiModel, 3> position{};
  std::array<EdgeKalmanModel, 3> estimator{};
  JointCoords q_start{};               ///< start pose: the CWV centre at the support height
  Vec3<double> p_start = Vec3<double>::Zero();
  EncoderWatchModel watch;  ///< from `config` and the drives (make_leg_node_model)
  LegNodeConfig config;
};

/// The encoder watch's part of a leg node's configuration.
inline EncoderWatchConfig encoder_watch_config(const LegNodeConfig& c) noexcept {
  EncoderWatchConfig w;
  w.duty_margin = c.encoder_duty_margin;
  w.stall_time = c.encoder_stall_time;
  w.travel_factor = c.encoder_travel_factor;
  w.margin_counts = c.encoder_margin_counts;
  w.edge_counts = c.edge_watch_counts;
  w.load = c.edge_watch_load;
  w.jitter_counts = c.edge_watch_jitter;
  w.edge_duty_margin = c.edge_watch_duty_margin;
  return w;
}

/// Builds the model of leg `leg` from the robot model, its gait model and its feed-forward
/// maps.  False with the reason when a map, a gain or the start pose is invalid.
inline bool make_leg_node_model(const LegModel& leg, const gait::LegGaitModel& gait_model,
                                const LegFeedforward& ff, const LegNodeConfig& cfg,
                                LegNodeModel& out, std::string* why) {
  auto fail = [&](const std::string& e) {
    if (why != nullptr) *why = "leg " + std::to_string(leg.index) + ": " + e;
    return false;
  };
  LegNodeModel m;
  m.index = leg.index;
  m.geometry = leg.geometry;
  m.gait = gait_model;
  m.config = cfg;
  const ActuatorModel* acts[3] = {&leg.screw1, &leg.screw2, &leg.hip};
  for (std::size_t j = 0; j < 3; ++j) {
    if (!(acts[j]->counts_per_unit > 0)) return fail("counts_per_unit must be positive");
    m.resolution[j] = 1.0 / acts[j]->counts_per_unit;
    m.backlash[j] = acts[j]->backlash;
    if (!(cfg.edge_watch_load[j] >= 0.0) || !std::isfinite(cfg.edge_watch_load[j]))
      return fail("edge_watch_load must be finite and >= 0");
    m.load_speed[j] = encoder_load_speed(cfg.edge_watch_load[j], *acts[j]);
    VelocityPiModel& v = m.velocity[j];
    v.feedforward = ff.joint[j];
    v.kp = cfg.velocity_kp[j];
    v.ki = cfg.velocity_ki[j];
    v.integral_limit = cfg.velocity_integral_limit[j];
    v.dt = cfg.dt;
    std::string w;
    if (!is_valid_velocity_pi(v, &w)) return fail(std::string(kJointNames[j]) + " velocity PI: " + w);
    PositionPiModel& p = m.position[j];
    p.feedforward = ff.joint[j];
    p.motor_tau = cfg.motor_tau;
    p.kp = 1.0 / (4.0 * cfg.motor_tau);
    p.ki = 0.5 * p.kp * p.kp;
    p.v_max = std::fmin(cfg.position_v_max[j], 0.9 * feedforward_max_speed(ff.joint[j]));
    p.a_max = cfg.position_a_max[j];
    p.tolerance = cfg.position_tolerance[j];
    p.integral_band = cfg.position_integral_band[j];
    p.integral_limit = cfg.position_integral_limit[j];
    p.dt = cfg.dt;
    if (!is_valid_position_pi(p, &w)) return fail(std::string(kJointNames[j]) + " position PI: " + w);
    m.estimator[j] = make_edge_kalman(m.resolution[j], cfg.dt, cfg.estimator_psd[j]);
  }
  if (!(cfg.contact_search_rate > 0.0 && cfg.contact_search_rate <= kMaxContactSearchRate))
    return fail("contact_search_rate " + std::to_string(cfg.contact_search_rate) + " m/s outside (0, " +
                std::to_string(kMaxContactSearchRate) + "]");
  if (!(cfg.contact_search_depth >= 0.0 && cfg.contact_search_depth <= kMaxContactSearchDepth))
    return fail("contact_search_depth " + std::to_string(cfg.contact_search_depth) + " m outside [0, " +
                std::to_string(kMaxContactSearchDepth) + "]");
  for (std::size_t j = 0; j < 3; ++j)
    if (!(std::isfinite(cfg.switch_count_tolerance[j]) && cfg.switch_count_tolerance[j] > 0.0))
      return fail(std::string("switch_count_tolerance of ") + kJointNames[j] + " " +
                  std::to_string(cfg.switch_count_tolerance[j]) + " must be finite and > 0");
  if (!(cfg.light_foot_hold >= 0.0 && cfg.light_foot_hold <= kMaxLightFootHold))
    return fail("light_foot_hold " + std::to_string(cfg.light_foot_hold) + " s outside [0, " +
                std::to_string(kMaxLightFootHold) + "]");
  if (!(cfg.lift_hold_time >= 0.0 && cfg.lift_hold_time <= kMaxLiftHoldTime))
    return fail("lift_hold_time " + std::to_string(cfg.lift_hold_time) + " s outside [0, " +
                std::to_string(kMaxLiftHoldTime) + "]");
  if (!(cfg.lift_hold_phase >= 0.0 && cfg.lift_hold_phase <= kMaxLiftHoldPhase))
    return fail("lift_hold_phase " + std::to_string(cfg.lift_hold_phase) + " outside [0, " +
                std::to_string(kMaxLiftHoldPhase) + "]");
  if (!(cfg.lift_unload_rate >= 0.0 && cfg.lift_unload_rate <= kMaxLiftUnloadRate))
    return fail("lift_unload_rate " + std::to_string(cfg.lift_unload_rate) + " m/s outside [0, " +
                std::to_string(kMaxLiftUnloadRate) + "]");
  if (!(cfg.lift_unload_time >= 0.0 && cfg.lift_unload_time <= kMaxLiftUnloadTime))
    return fail("lift_unload_time " + std::to_string(cfg.lift_unload_time) + " s outside [0, " +
                std::to_string(kMaxLiftUnloadTime) + "]");
  if (!(cfg.lift_unload_phase >= 0.0 && cfg.lift_unload_phase <= kMaxLiftUnloadPhase))
    return fail("lift_unload_phase " + std::to_string(cfg.lift_unload_phase) + " outside [0, " +
                std::to_string(kMaxLiftUnloadPhase) + "]");
  if (!(cfg.lift_unload_lead >= 0.0 && cfg.lift_unload_lead <= kMaxLiftUnloadTime))
    return fail("lift_unload_lead " + std::to_string(cfg.lift_unload_lead) + " s outside [0, " +
                std::to_string(kMaxLiftUnloadTime) + "]");
  if (!(cfg.ground_carry_min_beta >= 0.5 && cfg.ground_carry_min_beta <= 1.0))
    return fail("ground_carry_min_beta " + std::to_string(cfg.ground_carry_min_beta) + " outside [0.5, 1]");
  if (!(cfg.transition_speed > 0.0 && cfg.transition_speed <= 0.1) || !(cfg.transition_timeout > 0.0))
    return fail("transition_speed " + std::to_string(cfg.transition_speed) +
                " m/s outside (0, 0.1], or transition_timeout not positive");
  std::string w;
  if (!make_encoder_watch_model(encoder_watch_config(cfg), {leg.screw1, leg.screw2, leg.hip}, ff, cfg.motor_tau,
                                m.watch, &w))
    return fail(w);
  m.p_start = Vec3<double>(gait_model.centre(0), gait_model.y_support, gait_model.centre(1));
  if (inverse_kinematics(m.geometry, m.p_start, m.q_start) != IkStatus::kOk)
    return fail("the start pose (CWV centre at the support height) is not reachable");
  out = m;
  return true;
}

}  // namespace hexplorer::control
