#pragma once
/// \file leg_node.hpp
/// The leg node: one leg's 100 Hz state machine (thesis §5.1, Fig. 5.1; SPEC §2, §6) on a
/// `hal::LegHardwareComponent`, talking to the brain through a `Transport`.
///
///     UNHOMED --home cmd--> HOMING --ok--> HOMED --stand--> STANDING --arrived--> READY
///                             |                                                   | 1st broadcast
///                             +--fault--+                 HALTED <--halt-- WALKING <+
///                                       v                   ^ (brain's order, or no broadcast
///     any mode --fault--> FAULTED (brakes, reports, no more φ_i)   for brain_timeout)
///
/// Homing (§2.2.4), velocity-controlled at the homing speeds, each stage with a timeout:
///  1. both screws retract until their under-travel switches (L = L_min);
///  2. the hip retracts until its under-travel IR limit (θ3_min, the span check);
///  3. the hip protracts until its over-travel IR limit, which defines θ3_max.
/// The count at each switch is taken where the switch was crossed (the sampled count
/// corrected by half a period of the estimated velocity).  A switch not reached within
/// its stage's timeout is a fault (kHomingTimeout), never a hang; a measured hip span
/// more than `hip_span_tolerance` off the model's is kHomingInconsistent.
///
/// Each tick: encoder counts → velocity estimates (edge-timing Kalman on all three joints,
/// velocity_estimator.hpp) → joint coordinates (the homing offsets) → forward kinematics
/// (warm start) → mode logic → PWM.  Walking: on each broadcast `leg_gait_step` and a
/// phase estimate back; between broadcasts `leg_motion_command`:
///  - support (or planted): eq. 3.26 at the reference foot (eq. 3.26 integrated from the
///    foot at the start of support) plus `support_position_gain` × the horizontal error
///    (position feedback: the thesis had none), and the gait's body-height loop (§5.2.1, its
///    vertical foot velocity) → joint velocities through the Jacobian (eq. 4.20), each rate
///    toward the nearer end of its range at most (distance to `target_clearance` inside it)
///    / τ_m (a foot put down outside the workspace at the support height is held there
///    instead of driving a screw onto its switch) → velocity PI + feed-forward per joint.
///    A support that begins with the foot in the air (a squeezed transfer) first puts it on
///    its foothold at the support height under position control, until it is down (contact,
///    or at that height);
///  - transfer: the foot target → closed-form IK (kept `target_clearance` inside the joint
///    range) → position PI per joint.  At each broadcast the gait's transfer re-anchoring is
///    moved from the measured foot to the target this node was commanding (see
///    handle_messages), so a trailing foot does not pull its own target back.
///
/// Faults (reason codes in messages.hpp), each braking all three motors, stopping the
/// phase estimates and reporting (FaultMsg, repeated every `fault_repeat`):
///  - the E-stop latch set (outside the reset at the start of homing);
///  - a limit switch: any in READY/WALKING; one newly reached while STANDING;
///  - an encoder (`encoder_watch`): (a) no edge although bounds of the joint's motion since
///    the last edge (the controller's velocity reference and the map's speed for the PWM,
///    through the slowest motor lag) say it must have crossed `edge_watch_counts` cells,
///    plus the backlash after a reversal — the fast rule, ≈ 1.2·res/|v| (hip at 0.09 rad/s:
///    41 ms); (b) a stall rule for any speed (driven above the dead zone for
///    `encoder_stall_time`, or the map's open-loop travel past backlash + a margin).  In a
///    LOADED leg (its foot's contact switch closed) both take the map's speed less what the
///    largest load a self-locking drive may carry (`edge_watch_load`) takes off it: a loaded
///    screw or hip legitimately stalls at a PWM its map says moves it (on the physics: screw
///    loads up to 150 N, the hip's up to 2.4 N m), and no rule on the counts can tell that
///    stall from a dead encoder until the PWM beats the load;
///  - kinematics (kKinematics, with a FaultDetail): a joint reading more than
///    `reading_margin` outside its range (impossible: the hard stops are closer), Newton not
///    converging (the readings do not assemble), a singular Jacobian, an IK target outside
///    the workspace or more than `ik_limit_tolerance` beyond a joint limit (less is
///    rounding: clamped);
///  - contact lost in support, only with `expect_ground_contact` (off on a stand: the legs
///    "swim" and contact is never expected), for φ_S inside the contact window;
///  - a HAL read/write failure.
///
/// Model apart from state (`LegNodeModel` immutable, `LegNodeState` mutable).
/// `leg_node_update` is the pure step (sensors in, commands out, messages through the
/// transport); `LegNode` wraps it with the HAL read/write.  Real-time safe: no allocation,
/// no exceptions, no locks, bounded loops (message drains are bounded by the queue
/// capacity).  `make_leg_node_model` runs at configuration and may allocate.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/position_pi.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/control/velocity_estimator.hpp"
#include "hexplorer/control/velocity_pi.hpp"
#include "hexplorer/gait/leg_gait.hpp"
#include "hexplorer/hal/leg_hardware_component.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"
#include "hexplorer/kinematics/inverse_kinematics.hpp"
#include "hexplorer/kinematics/jacobian.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::control {

/// What a user chooses for a leg node (the rest comes from the robot and gait models).
struct LegNodeConfig {
  double dt = 0.01;                  ///< control period [s] (100 Hz)
  // Homing (§2.2.4).
  double screw_home_speed = 0.005;   ///< [m/s]: 43 mm of travel in 8.6 s
  double hip_home_speed = 0.1;       ///< [rad/s]: 60° in 10.5 s
  double screw_home_timeout = 15.0;  ///< stage 1 [s]
  double hip_home_timeout = 15.0;    ///< each of stages 2 and 3 [s]
  double hip_span_tolerance = 0.05;  ///< |measured − model θ3 span| [rad]
  // Encoder watch.
  double encoder_duty_margin = 0.10;   ///< above the map's dead-zone edge [duty]
  double encoder_stall_time = 0.15;    ///< [s]
  double encoder_travel_factor = 1.5;  ///< × G, G = backlash + margin counts
  std::array<double, 3> encoder_margin_counts{400.0, 400.0, 2.0};  ///< counts in G {L1, L2, hip} (screws: 0.44 mm, a few ticks at full speed)
  /// Edge watch (the fast rule): counts of EXPECTED motion with no edge {L1, L2, hip}, on
  /// top of the backlash when the motion is against the last edge's direction.
  std::array<double, 3> edge_watch_counts{20.0, 20.0, 1.2};
  /// Encoder watch of a LOADED leg (its foot's contact switch closed this tick or the last):
  /// the largest load {L1 [N], L2 [N], hip [N m]} a drive may carry beyond what its map holds.
  /// A self-locking drive's load only resists, so it slows the drive by at most
  /// load × max_speed / max_force (the motor's speed–torque line) and never reverses it: the
  /// lower bound of a driven joint's speed is the map's speed less that, not less than zero
  /// (encoder_watch).  Measured on the Bullet physics (forward 0.01 m/s, seeds 1–8, 30 s):
  /// support screw loads up to 150 N, up to 136 N off the standing load the maps hold (a
  /// tripod taking over, touch-downs); hip up to 2.4 N m.  The smallest allowances with no
  /// false fault: screws 60 N (peak reach up to 8.5 of the 20 counts; 45 N faulted a live L1
  /// in 5 of 8 walks), hip 0.5 N m (peak 0.99 of 1.2 counts; none: up to 1.21, a fault in 1
  /// of 8).  So 80 N (16 mm/s of the 80 mm/s screws; peak 0.4–0.7 counts).  The hip's 1 N m
  /// chosen from those walks halted the 60 s scripted walk (translation with rotation, where
  /// the hips carry the yaw) on a live hip in 5 of seeds 1–8; 1.5 N m none, so 2 N m
  /// (0.107 rad/s of the 0.8 rad/s hip): seeds 1–16 of the scripted walk without a halt.
  /// Larger costs latency for a dead encoder in a loaded leg (see encoder_watch); 0 = the map
  /// bounds the speed.  Unused on a stand (no contact).
  std::array<double, 3> edge_watch_load{80.0, 80.0, 2.0};
  bool encoder_watch = true;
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
  // Contact.
  bool expect_ground_contact = false;  ///< false on a stand ("swimming")
  double contact_debounce = 0.05;      ///< [s]
  double contact_window_lo = 0.15, contact_window_hi = 0.85;  ///< φ_S window
  // Brain link.
  double brain_timeout = 0.35;  ///< no broadcast this long while walking → halt [s]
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
  /// [unit/s], capped at 0.9 × the map's full-PWM speed (the cap is what binds with the
  /// shipped drives: 80 mm/s screws, 0.8 rad/s hip).
  std::array<double, 3> position_v_max{0.08, 0.08, 0.8};
  /// [unit/s²]: a moving transfer target is chased with a lag of v²/(2 a_max).  Screws 0.5:
  /// a transfer target that stops while the screw runs at 40 mm/s is met by a setpoint that
  /// brakes over ≥ 80 ms (longer than the slowest drive lag, 50 ms), so the screw does not
  /// coast 2 mm past it onto its under-travel switch (measured: 1.7 mm at 1 m/s²).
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
  /// The slowest a loaded drive can be below its map's speed: edge_watch_load × max_speed /
  /// max_force [unit/s] (the speed–torque line; viscous friction only makes it less).
  std::array<double, 3> load_speed{};
  std::array<VelocityPiModel, 3> velocity{};
  std::array<PositionPiModel, 3> position{};
  std::array<EdgeKalmanModel, 3> estimator{};
  JointCoords q_start{};               ///< start pose: the CWV centre at the support height
  Vec3<double> p_start = Vec3<double>::Zero();
  LegNodeConfig config;
};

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
    m.load_speed[j] =
        acts[j]->max_force > 0.0 ? cfg.edge_watch_load[j] * acts[j]->max_speed / acts[j]->max_force : 0.0;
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
  m.p_start = Vec3<double>(gait_model.centre(0), gait_model.y_support, gait_model.centre(1));
  if (inverse_kinematics(m.geometry, m.p_start, m.q_start) != IkStatus::kOk)
    return fail("the start pose (CWV centre at the support height) is not reachable");
  out = m;
  return true;
}

enum class HomingStage : std::uint8_t { kEStopReset, kScrews, kHipRetract, kHipProtract };

/// Mutable state of one leg node.
struct LegNodeState {
  LegMode mode = LegMode::kUnhomed;
  // The fault (kFaulted) or the reason of a halt (kHalted).
  FaultReason fault = FaultReason::kNone;
  FaultDetail fault_detail = FaultDetail::kNone;
  std::uint8_t fault_joint = kNoJoint;
  double fault_value = 0.0;
  hal::Time fault_time{};
  LegMode mode_at_fault = LegMode::kUnhomed;

  hal::Time now{};
  bool started = false;
  hal::Time t_mode{};              ///< entry into the current mode
  hal::Time t_stage{};             ///< entry into the current homing stage
  hal::Time t_broadcast{};         ///< receipt of the last broadcast
  hal::Time t_fault_sent{}, t_heartbeat{};

  // Homing.
  HomingStage stage = HomingStage::kEStopReset;
  std::array<bool, 2> screw_done{};
  std::array<double, 3> home_count{};  ///< count at the switch {L1, L2 under; hip over}
  double hip_under_count = 0.0;
  double homing_duration = 0.0;        ///< [s]
  double hip_span = 0.0;               ///< measured [rad]
  bool homed = false;

  // Estimation and kinematics.
  std::array<EdgeKalmanState, 3> estimator{};
  std::array<double, 3> v_meas{};  ///< [unit/s]
  JointCoords q{};
  LegKinematicState kin{};

  // Control.
  std::array<VelocityPiState, 3> vpi{};
  std::array<PositionPiState, 3> ppi{};
  bool velocity_controlled = false;  ///< the last walking tick used velocity control
  /// Support: where the foot should be — eq. 3.26 integrated from the foot at the start of
  /// support (x, z; y is the height loop's), {L} [m].
  Vec3<double> p_support_ref = Vec3<double>::Zero();
  Vec3<double> v_LegFoot_cmd = Vec3<double>::Zero();  ///< the foot velocity commanded this tick
  Vec3<double> qdot_ref = Vec3<double>::Zero();
  JointCoords q_target{};
  bool transfer_target_valid = false;  ///< the last walking tick commanded a transfer target (motion.p_target)

  // Gait.
  gait::LegGaitState gait{};
  gait::LegMotionCommand motion{};
  double phi_estimate = 0.0;
  std::uint32_t last_tick = 0;
  std::uint64_t broadcasts = 0, estimates_sent = 0;

  // Encoder watch.
  std::array<std::int32_t, 3> last_count{};
  std::array<double, 3> driven_time{}, predicted_travel{}, predicted_speed{};
  bool counts_primed = false;
  // Edge watch: the joint velocity the controller asked for this tick (0 when braked);
  // lower and upper bounds of the joint's velocity and of its travel since the last edge;
  // the direction of that edge (+1, −1; 0 none yet); the largest reach seen [counts] (what
  // `edge_watch_counts` is compared with; < 1 for a live encoder when the bounds hold).
  std::array<double, 3> v_reference{}, v_lo{}, v_hi{}, travel_lo{}, travel_hi{}, edge_reach_peak{};
  std::array<std::int8_t, 3> edge_dir{};
  bool contact_prev = false;  ///< the foot's contact switch at the last tick (a loaded leg)

  double no_contact_time = 0.0;
  std::uint8_t prev_switches = 0;
  bool estop_seen = false;
  hal::LegCommands commands{};  ///< what the last update returned
  std::uint32_t heartbeat_counter = 0;
  std::uint64_t ticks = 0;
};

namespace detail_node {

inline double seconds_between(hal::Time a, hal::Time b) noexcept { return hal::to_seconds(b - a); }

inline std::uint8_t switch_bits(const hal::LegSensors& s) noexcept {
  std::uint8_t b = 0;
  if (s.screw_under_travel[0]) b |= kSwitchL1Under;
  if (s.screw_under_travel[1]) b |= kSwitchL2Under;
  if (s.hip_under_travel) b |= kSwitchHipUnder;
  if (s.hip_over_travel) b |= kSwitchHipOver;
  if (s.estop_line) b |= kSwitchEStopLine;
  if (s.estop_latched) b |= kSwitchEStopLatched;
  if (s.foot_contact) b |= kSwitchContact;
  return b;
}

/// The joint named by a limit-switch bit set (first of L1, L2, hip).
inline std::uint8_t joint_of_switches(std::uint8_t bits) noexcept {
  if (bits & kSwitchL1Under) return 0;
  if (bits & kSwitchL2Under) return 1;
  if (bits & (kSwitchHipUnder | kSwitchHipOver)) return 2;
  return kNoJoint;
}

inline hal::LegCommands braked() noexcept {
  hal::LegCommands c;
  c.brake = true;
  return c;
}

inline void send_fault(const LegNodeModel& m, const LegNodeState& st, Transport& tx) noexcept {
  FaultMsg f{};
  f.time = hal::to_seconds(st.fault_time);
  f.value = st.fault_value;
  f.leg = static_cast<std::uint8_t>(m.index);
  f.reason = st.fault;
  f.joint = st.fault_joint;
  f.mode = st.mode_at_fault;
  f.detail = st.fault_detail;
  send_message(tx, leg_endpoint(m.index), kBrainEndpoint, f);
}

inline void send_home_result(const LegNodeModel& m, const LegNodeState& st, Transport& tx, bool ok) noexcept {
  HomeResultMsg r{};
  r.duration = st.homing_duration;
  r.hip_span = st.hip_span;
  for (std::size_t j = 0; j < 3; ++j) r.counts_at_home[j] = static_cast<std::int32_t>(std::lround(st.home_count[j]));
  r.leg = static_cast<std::uint8_t>(m.index);
  r.ok = ok;
  r.reason = ok ? FaultReason::kNone : st.fault;
  r.joint = ok ? kNoJoint : st.fault_joint;
  send_message(tx, leg_endpoint(m.index), kBrainEndpoint, r);
}

inline void send_state(const LegNodeModel& m, const LegNodeState& st, const hal::LegSensors& s,
                       std::uint32_t tick, Transport& tx) noexcept {
  LegStateMsg r{};
  const double nan = std::nan("");
  r.L1 = st.homed ? st.q.L1 : nan;
  r.L2 = st.homed ? st.q.L2 : nan;
  r.theta3 = st.homed ? st.q.theta3 : nan;
  r.x = st.kin.p_LegFoot(0);
  r.y = st.kin.p_LegFoot(1);
  r.z = st.kin.p_LegFoot(2);
  r.phi_L = st.gait.phase.phi_L;
  r.tick = tick;
  r.leg = static_cast<std::uint8_t>(m.index);
  r.mode = st.mode;
  r.support = st.gait.phase.support;
  r.switches = switch_bits(s);
  r.fault = st.fault;
  send_message(tx, leg_endpoint(m.index), kBrainEndpoint, r);
}

inline void enter(LegNodeState& st, LegMode mode) noexcept {
  st.mode = mode;
  st.t_mode = st.now;
}

}  // namespace detail_node

/// Resets the node to power-on (UNHOMED, braked).
inline void leg_node_reset(const LegNodeModel& m, LegNodeState& st) noexcept {
  st = LegNodeState{};
  reset_to_home(m.geometry, st.kin);
  st.commands = detail_node::braked();
}

/// Faults the leg: brakes from this tick on, reports at once (and again every
/// `fault_repeat`), stops the phase estimates.  A second fault does not overwrite the first.
inline void leg_node_fault(const LegNodeModel& m, LegNodeState& st, Transport& tx, FaultReason reason,
                           std::uint8_t joint = kNoJoint, double value = 0.0,
                           FaultDetail detail = FaultDetail::kNone) noexcept {
  if (st.mode == LegMode::kFaulted) return;
  st.fault_detail = detail;
  const bool homing = st.mode == LegMode::kHoming;
  st.mode_at_fault = st.mode;
  st.fault = reason;
  st.fault_joint = joint;
  st.fault_value = value;
  st.fault_time = st.now;
  detail_node::enter(st, LegMode::kFaulted);
  st.commands = detail_node::braked();
  if (homing) {
    st.homing_duration = detail_node::seconds_between(st.t_stage, st.now);
    detail_node::send_home_result(m, st, tx, false);
  }
  detail_node::send_fault(m, st, tx);
  st.t_fault_sent = st.now;
}

namespace detail_node {

inline void start_homing(const LegNodeModel& m, LegNodeState& st) noexcept {
  enter(st, LegMode::kHoming);
  st.stage = HomingStage::kEStopReset;
  st.t_stage = st.now;
  st.screw_done = {false, false};
  st.homed = false;
  for (auto& v : st.vpi) velocity_pi_reset(v);
  (void)m;
}

inline void start_stage(LegNodeState& st, HomingStage s) noexcept {
  st.stage = s;
  st.t_stage = st.now;
  for (auto& v : st.vpi) velocity_pi_reset(v);
}

/// The count where the switch was crossed: the sample corrected by half a period of motion.
inline double crossing_count(const LegNodeModel& m, const LegNodeState& st, const hal::LegSensors& s,
                             std::size_t j) noexcept {
  return static_cast<double>(s.counts[j]) - st.v_meas[j] * 0.5 * m.config.dt / m.resolution[j];
}

inline void joints_from_counts(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s) noexcept {
  const LegGeometry& g = m.geometry;
  st.q.L1 = g.L1_min + (static_cast<double>(s.counts[0]) - st.home_count[0]) * m.resolution[0];
  st.q.L2 = g.L2_min + (static_cast<double>(s.counts[1]) - st.home_count[1]) * m.resolution[1];
  st.q.theta3 = g.theta3_max + (static_cast<double>(s.counts[2]) - st.home_count[2]) * m.resolution[2];
}

/// Homing, one tick: returns the commands.
inline hal::LegCommands homing_step(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                    Transport& tx) noexcept {
  const LegNodeConfig& c = m.config;
  hal::LegCommands cmd;
  cmd.brake = false;
  const double t_stage = seconds_between(st.t_stage, st.now);
  switch (st.stage) {
    case HomingStage::kEStopReset:
      if (s.estop_latched) {
        if (s.estop_line) {
          leg_node_fault(m, st, tx, FaultReason::kEStopLatched);
          return braked();
        }
        cmd = braked();
        cmd.estop_reset = true;
        if (t_stage > 0.1) {  // the latch did not clear
          leg_node_fault(m, st, tx, FaultReason::kEStopLatched);
          return braked();
        }
        return cmd;
      }
      start_stage(st, HomingStage::kScrews);
      st.t_mode = st.now;
      return braked();
    case HomingStage::kScrews: {
      for (std::size_t j = 0; j < 2; ++j) {
        if (!st.screw_done[j] && s.screw_under_travel[j]) {
          st.screw_done[j] = true;
          st.home_count[j] = crossing_count(m, st, s, j);
        }
        if (!st.screw_done[j]) {
          cmd.pwm[j] = velocity_pi_step(m.velocity[j], st.vpi[j], -c.screw_home_speed, st.v_meas[j]).pwm;
          st.v_reference[j] = -c.screw_home_speed;
        }
      }
      if (st.screw_done[0] && st.screw_done[1]) {
        start_stage(st, HomingStage::kHipRetract);
        return braked();
      }
      if (t_stage > c.screw_home_timeout) {
        leg_node_fault(m, st, tx, FaultReason::kHomingTimeout, st.screw_done[0] ? 1 : 0, t_stage);
        return braked();
      }
      return cmd;
    }
    case HomingStage::kHipRetract:
      if (s.hip_under_travel) {
        st.hip_under_count = crossing_count(m, st, s, 2);
        start_stage(st, HomingStage::kHipProtract);
        return braked();
      }
      if (t_stage > c.hip_home_timeout) {
        leg_node_fault(m, st, tx, FaultReason::kHomingTimeout, 2, t_stage);
        return braked();
      }
      cmd.pwm[2] = velocity_pi_step(m.velocity[2], st.vpi[2], -c.hip_home_speed, st.v_meas[2]).pwm;
      st.v_reference[2] = -c.hip_home_speed;
      return cmd;
    case HomingStage::kHipProtract:
      if (s.hip_over_travel) {
        st.home_count[2] = crossing_count(m, st, s, 2);
        st.hip_span = (st.home_count[2] - st.hip_under_count) * m.resolution[2];
        st.homing_duration = seconds_between(st.t_mode, st.now);
        const double span_model = m.geometry.theta3_max - m.geometry.theta3_min;
        if (std::fabs(st.hip_span - span_model) > c.hip_span_tolerance) {
          leg_node_fault(m, st, tx, FaultReason::kHomingInconsistent, 2, st.hip_span);
          return braked();
        }
        st.homed = true;
        joints_from_counts(m, st, s);
        reset_to_home(m.geometry, st.kin);
        forward_kinematics(m.geometry, st.q, st.kin, c.fk);
        enter(st, LegMode::kHomed);
        send_home_result(m, st, tx, true);
        return braked();
      }
      if (t_stage > c.hip_home_timeout) {
        leg_node_fault(m, st, tx, FaultReason::kHomingTimeout, 2, t_stage);
        return braked();
      }
      cmd.pwm[2] = velocity_pi_step(m.velocity[2], st.vpi[2], c.hip_home_speed, st.v_meas[2]).pwm;
      st.v_reference[2] = c.hip_home_speed;
      return cmd;
  }
  return braked();
}

inline void start_standing(const LegNodeModel& m, LegNodeState& st) noexcept {
  enter(st, LegMode::kStanding);
  position_pi_reset(st.ppi[0], st.q.L1);
  position_pi_reset(st.ppi[1], st.q.L2);
  position_pi_reset(st.ppi[2], st.q.theta3);
  (void)m;
}

/// A joint target kept `target_clearance` inside each joint's range (the switches sit on the
/// range ends: a target on an end would trip one however well the joint arrives).
inline JointCoords inside_clearance(const LegNodeModel& m, JointCoords q) noexcept {
  const LegGeometry& g = m.geometry;
  const std::array<double, 3>& cl = m.config.target_clearance;
  q.L1 = std::fmin(std::fmax(q.L1, g.L1_min + cl[0]), g.L1_max - cl[0]);
  q.L2 = std::fmin(std::fmax(q.L2, g.L2_min + cl[1]), g.L2_max - cl[1]);
  q.theta3 = std::fmin(std::fmax(q.theta3, g.theta3_min + cl[2]), g.theta3_max - cl[2]);
  return q;
}

/// Position control of the three joints toward `target`; true when all have arrived.
inline bool position_step(const LegNodeModel& m, LegNodeState& st, const JointCoords& target,
                          hal::LegCommands& cmd) noexcept {
  const double t[3] = {target.L1, target.L2, target.theta3};
  const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
  bool arrived = true;
  for (std::size_t j = 0; j < 3; ++j) {
    const PositionPiOutput o = position_pi_step(m.position[j], st.ppi[j], t[j], q[j]);
    cmd.pwm[j] = o.pwm;
    st.v_reference[j] = o.v_command;
    arrived = arrived && o.arrived;
  }
  return arrived;
}

inline void start_walking(const LegNodeModel& m, LegNodeState& st) noexcept {
  enter(st, LegMode::kWalking);
  gait::leg_gait_reset(m.gait, st.gait, st.kin.p_LegFoot);
  st.velocity_controlled = false;
  position_pi_reset(st.ppi[0], st.q.L1);
  position_pi_reset(st.ppi[1], st.q.L2);
  position_pi_reset(st.ppi[2], st.q.theta3);
  st.no_contact_time = 0.0;
}

/// One walking control tick (support velocity control or transfer position control).
inline hal::LegCommands walking_step(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                     double dt, Transport& tx) noexcept {
  const double since = seconds_between(st.t_broadcast, st.now);
  st.gait.since_broadcast = since;
  const bool contact = s.foot_contact;
  st.motion = gait::leg_motion_command(m.gait, st.gait, st.kin.p_LegFoot, since, contact);
  hal::LegCommands cmd;
  cmd.brake = false;
  // A leg whose support begins while its foot is still in the air — more than the gait's
  // early-touch-down height above the ground — has a transfer to finish, not a ground point
  // to hold: the drives trailed a transfer squeezed by a fast phase (plant start-up: 20 mm up
  // and 8.6 mm beyond its foothold).  Switched to the support velocity there, the height loop
  // lowers it where it is, outside the workspace at the ground (measured: L1 onto its
  // under-travel switch 0.5 s later).  It keeps position control on the transfer's end — the
  // foothold at the support height, inside the joint ranges — until it is down (its contact
  // switch closed, or at that height); the support reference then starts where it landed.
  // The foothold itself, not the transfer's last joint target: that is the re-anchored target
  // of the last broadcast, and a broadcast after the trajectory's end re-anchors it on the
  // foot wherever it is (measured on the physics: leg 1 in every cycle, its target frozen
  // 9 mm above the support height — the foot hovered through its whole support phase and was
  // dragged 53 mm along the ground whenever the body dipped onto it).  Contact ends it too:
  // a foot on ground higher than planned is down, and position control on a fixed joint
  // target would drag it along the ground as the body moves.
  if (st.motion.support && !st.motion.planted && !st.velocity_controlled && st.transfer_target_valid &&
      !contact && st.kin.p_LegFoot(1) > m.gait.y_support - st.gait.I.heave + m.gait.early_touchdown_height) {
    st.no_contact_time = 0.0;
    const Vec3<double> p_end(st.gait.foothold(0), m.gait.y_support - st.gait.I.heave, st.gait.foothold(1));
    JointCoords qt = st.q_target;
    const IkStatus ik = inverse_kinematics(m.geometry, p_end, qt, st.q.theta3);
    if (ik == IkStatus::kOk || ik == IkStatus::kOutsideLimits) {
      st.q_target = inside_clearance(m, qt);
    }
    position_step(m, st, st.q_target, cmd);
    return cmd;
  }
  if (st.motion.support) {
    st.transfer_target_valid = false;
    if (!st.velocity_controlled) {
      for (auto& v : st.vpi) velocity_pi_reset(v);
      st.p_support_ref = st.kin.p_LegFoot;
    }
    st.velocity_controlled = true;
    // Position feedback in support (the thesis has none, §5.2.1): the foot velocity of eq.
    // 3.26 at the REFERENCE foot, plus k_p × the horizontal error (bounded), so joint-rate
    // errors (the coarse hip, its backlash, the PIs' transients) do not add up over a stroke;
    // y keeps the gait's height loop.  The reference advances by the midpoint rule.
    const gait::BodyInputs& I = st.gait.I;
    const Vec3<double> v_ref = gait::support_foot_velocity(I, m.gait.delta, m.gait.rho, st.p_support_ref);
    Vec3<double> corr = m.config.support_position_gain * (st.p_support_ref - st.kin.p_LegFoot);
    corr(1) = 0.0;
    const double cn = corr.norm();
    if (cn > m.config.support_correction_max) corr *= m.config.support_correction_max / cn;
    st.v_LegFoot_cmd = v_ref + corr;
    st.v_LegFoot_cmd(1) = st.motion.v_LegFoot(1);
    const Vec3<double> p_mid = st.p_support_ref + 0.5 * dt * v_ref;
    st.p_support_ref += dt * gait::support_foot_velocity(I, m.gait.delta, m.gait.rho, p_mid);
    st.p_support_ref(1) = st.kin.p_LegFoot(1);
    if (joint_velocities(m.geometry, st.kin, st.v_LegFoot_cmd, st.qdot_ref) == JacobianStatus::kSingular) {
      leg_node_fault(m, st, tx, FaultReason::kKinematics, kNoJoint, 0.0, FaultDetail::kJacobianSingular);
      return braked();
    }
    // The joint ranges bound the support motion too: a joint rate toward the nearer end of
    // its range is at most (distance to `target_clearance` inside that end) / τ_m, so the
    // joint slows to a stop that far inside — and is pushed back if it is closer — instead
    // of running onto its switch (a fault).  Inactive in the range's interior.  What it is
    // for: a foot put down outside the workspace at the support height (on the physics a
    // transfer foot trails its target outward and meets ground that is higher than planned,
    // because the body sits lower on fewer legs; measured 4.5 mm beyond its foothold with
    // the foothold itself at L1_min + 0.3 mm): the body-height loop then asks L1 to go below
    // L_min (the switch faulted the leg within 0.2 s, halting 3 of 5 walks at 3.2 s).  Held,
    // the foot stays a few millimetres above the support height until the stroke carries it
    // back inside.
    {
      const LegGeometry& g = m.geometry;
      const std::array<double, 3>& cl = m.config.target_clearance;
      const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
      const double lo[3] = {g.L1_min, g.L2_min, g.theta3_min}, hi[3] = {g.L1_max, g.L2_max, g.theta3_max};
      const double tau = m.config.motor_tau;
      for (std::size_t j = 0; j < 3; ++j) {
        double& r = st.qdot_ref(static_cast<Eigen::Index>(j));
        r = std::fmax(r, (lo[j] + cl[j] - q[j]) / tau);
        r = std::fmin(r, (hi[j] - cl[j] - q[j]) / tau);
      }
    }
    for (std::size_t j = 0; j < 3; ++j) {
      st.v_reference[j] = st.qdot_ref(static_cast<Eigen::Index>(j));
      cmd.pwm[j] = velocity_pi_step(m.velocity[j], st.vpi[j], st.v_reference[j], st.v_meas[j]).pwm;
    }
    // Contact: only where the gait expects the foot loaded.
    const double phi_S = st.gait.phase.phi_S;
    if (m.config.expect_ground_contact && !st.motion.planted && st.gait.phase.support &&
        phi_S > m.config.contact_window_lo && phi_S < m.config.contact_window_hi && !contact) {
      st.no_contact_time += dt;
      if (st.no_contact_time > m.config.contact_debounce) {
        leg_node_fault(m, st, tx, FaultReason::kContactLost, kNoJoint, st.no_contact_time);
        return braked();
      }
    } else {
      st.no_contact_time = 0.0;
    }
  } else {
    if (st.velocity_controlled) {
      position_pi_reset(st.ppi[0], st.q.L1);
      position_pi_reset(st.ppi[1], st.q.L2);
      position_pi_reset(st.ppi[2], st.q.theta3);
    }
    st.velocity_controlled = false;
    st.no_contact_time = 0.0;
    st.transfer_target_valid = true;
    JointCoords qt = st.q_target;
    const IkStatus ik = inverse_kinematics(m.geometry, st.motion.p_target, qt, st.q.theta3);
    if (ik == IkStatus::kUnreachable || ik == IkStatus::kInvalidInput) {
      leg_node_fault(m, st, tx, FaultReason::kKinematics, kNoJoint, 0.0,
                     ik == IkStatus::kUnreachable ? FaultDetail::kIkUnreachable : FaultDetail::kIkInvalidTarget);
      return braked();
    }
    if (ik == IkStatus::kOutsideLimits) {
      // A target on the CWV boundary lands on a limit only to rounding: clamp that.  More
      // than `ik_limit_tolerance` beyond a limit is a target the leg must not chase (it
      // would drive the joint onto its switch): a fault naming the joint and the excess.
      const LegGeometry& g = m.geometry;
      const double q[3] = {qt.L1, qt.L2, qt.theta3};
      const double lo[3] = {g.L1_min, g.L2_min, g.theta3_min}, hi[3] = {g.L1_max, g.L2_max, g.theta3_max};
      for (std::size_t j = 0; j < 3; ++j) {
        const double excess = std::fmax(lo[j] - q[j], q[j] - hi[j]);
        if (excess > m.config.ik_limit_tolerance[j]) {
          leg_node_fault(m, st, tx, FaultReason::kKinematics, static_cast<std::uint8_t>(j), excess,
                         FaultDetail::kIkJointLimit);
          return braked();
        }
      }
    }
    qt = inside_clearance(m, qt);
    st.q_target = qt;
    position_step(m, st, qt, cmd);
  }
  return cmd;
}

/// Encoder watch over the period just ended (driven by the previous commands).
///
/// Two rules; either faults the leg (kEncoder, the joint, a figure):
///  (a) the EDGE WATCH (fast).  The joint was asked to move at v_ref (support: the
///      Jacobian's joint rate; transfer/standing: the position PI's velocity command; homing:
///      the homing speed) and the PWM applied drives it at v_map (the feed-forward map, which
///      is the steady speed including friction and the dead zone).  Bounds of its velocity:
///      v_lo moves toward min(v_ref, v_map) no faster than the slowest motor lag τ_m
///      (`motor_tau`) when that is above it and drops to it at once otherwise; v_hi mirrors
///      it toward max(v_ref, v_map).  (A drive approaches its steady speed with a lag ≤ τ_m,
///      and friction only stops it sooner, so v_lo ≤ v ≤ v_hi; a reversal is bounded by the
///      deceleration from the old speed, not only by the new one.)  Their integrals since
///      the last edge bound the travel: s_lo ≤ Δx ≤ s_hi.  With d the last edge's
///      direction, a live encoder must have shown an edge once
///          d = +1:  s_lo > n·res  (on past the next boundary)  or  −s_hi > b + n·res
///                   (back through the gap b and the boundary just crossed);
///          d = −1:  the mirror;   no edge yet: either way beyond b + n·res,
///      n = `edge_watch_counts` per joint (hip 1.2, screws 20 of their 1.1 µm counts).  At an
///      edge the bounds restart from the boundary, the upper one a period's motion past it.
///      With exact bounds the reach (the left sides over res) stays below 1 count; the
///      margin n − 1 covers a map that overstates the speed by up to (n − 1)/n.
///      LOADED (the foot's contact switch closed this tick or the last): the map holds the
///      drive's friction and (on the ground) its standing load, not the load of the moment,
///      and a self-locking drive's load only resists: it slows the drive by at most
///      ΔF·v_nl/F_s (the speed–torque line, F_s = max_force, v_nl = max_speed; viscous
///      friction only makes it less) and never reverses it.  So v_lo's target also takes
///      v_slow = the map's speed moved toward zero by that (`load_speed`, from
///      `edge_watch_load`), not past it (v_hi's likewise for reverse motion).  This is the
///      bound, not a longer horizon: a loaded drive is held by its load for as long as its
///      PI has not wound the PWM past the load (on the physics up to 240 ms), and an
///      allowance in counts or time long enough for that would blunt the rule everywhere.
///      The price: in a loaded leg a dead encoder is told only once the PI has wound the
///      PWM past the largest load (Bullet, forward walk, leg 5 in support, all braked after:
///      hip 100–130 ms with 2 N m (1 N m: 70–130 ms; none: 30–110 ms); L1 at ≤ 2 mm/s 240–570 ms
///      with 80 N instead of 80–150 ms) — no fall in any case; on a stand (swimming, no
///      contact) nothing changes.  Latency
///      ≈ n·res/|v|: 41 ms for the hip at 0.09 rad/s, 79 ms at 0.047 rad/s; after a reversal
///      add the gap and the deceleration.  No rule on the edges can beat res/|v| — a live
///      encoder is silent that long (62 ms at 0.05 rad/s) — so a hip slower than
///      ≈ 0.045 rad/s cannot be judged within 100 ms, nor any joint inside its backlash.
///      `edge_reach_peak` keeps the largest reach of a run (the measured margin).
///  (b) the STALL rule (slow, any speed): since its last count change, with G = backlash +
///      `encoder_margin_counts` counts and P the open-loop travel the map predicts for the
///      PWM applied (signed, through τ_m): driven above the dead zone + `encoder_duty_margin`
///      for more than `encoder_stall_time` with P > G, or P > `encoder_travel_factor` × G.
///      Loaded, P follows v_slow and only a PWM with v_slow ≠ 0 counts as driven (a loaded
///      L2 held 240 ms at duty −0.21, where its map said 3 mm/s, tripped P > 1.5 G).
inline void encoder_watch(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s, double dt,
                          Transport& tx) noexcept {
  // Loaded over some of the period: its foot's contact switch closed now or at its start.
  const bool loaded = s.foot_contact || st.contact_prev;
  st.contact_prev = s.foot_contact;
  if (!st.counts_primed) {
    st.last_count = s.counts;
    st.counts_primed = true;
    return;
  }
  const bool driven = !st.commands.brake && !s.estop_latched;
  const double tau = m.config.motor_tau;
  const double e = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
  for (std::size_t j = 0; j < 3; ++j) {
    const FeedforwardMap& ff = m.velocity[j].feedforward;
    const double u = st.commands.pwm[j];
    const double v_map = feedforward_velocity(ff, u);
    // Loaded, the drive runs anywhere between the map's speed and that less the speed its
    // largest load takes off (toward zero, never past it: the load only resists).
    const double slow = loaded ? m.load_speed[j] : 0.0;
    const double v_slow = v_map > 0.0 ? std::fmax(v_map - slow, 0.0) : std::fmin(v_map + slow, 0.0);
    // (a) The edge watch: bounds of the joint's velocity and of its travel since the last
    // edge over the period just ended.
    const std::int32_t dc = s.counts[j] - st.last_count[j];
    double dS_lo = 0.0, dS_hi = 0.0;
    if (driven) {
      const double v_ref = st.v_reference[j];
      const double lo_target = std::fmin(v_ref, std::fmin(v_map, v_slow));
      const double hi_target = std::fmax(v_ref, std::fmax(v_map, v_slow));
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
    } else {
      st.v_lo[j] = st.v_hi[j] = 0.0;
      st.travel_lo[j] = st.travel_hi[j] = 0.0;
    }
    if (dc != 0) {
      // The edge came at some instant of the period: the joint is on the boundary or up to
      // one period's motion past it (taken at its bound).
      st.edge_dir[j] = dc > 0 ? 1 : -1;
      st.travel_lo[j] = dc > 0 ? 0.0 : std::fmin(dS_lo, 0.0);
      st.travel_hi[j] = dc > 0 ? std::fmax(dS_hi, 0.0) : 0.0;
    } else if (driven) {
      const double res = m.resolution[j], gap = m.backlash[j];
      const double lo = st.travel_lo[j], hi = st.travel_hi[j];
      double reach;  // counts, compared with edge_watch_counts
      if (st.edge_dir[j] > 0) reach = std::fmax(lo, -hi - gap) / res;
      else if (st.edge_dir[j] < 0) reach = std::fmax(-hi, lo - gap) / res;
      else reach = std::fmax(lo - gap, -hi - gap) / res;
      if (reach > st.edge_reach_peak[j]) st.edge_reach_peak[j] = reach;
      if (m.config.encoder_watch && reach > m.config.edge_watch_counts[j]) {
        leg_node_fault(m, st, tx, FaultReason::kEncoder, static_cast<std::uint8_t>(j), reach * res);
        return;
      }
    }
    // (b) The stall rule.
    if (dc != 0 || !driven) {
      st.last_count[j] = s.counts[j];
      st.driven_time[j] = 0.0;
      st.predicted_travel[j] = 0.0;
      if (!driven) st.predicted_speed[j] = 0.0;
      continue;
    }
    const double d0 = u >= 0.0 ? ff.forward.duty[0] : ff.reverse.duty[0];
    // Loaded, only a PWM that moves the drive under its largest load counts (v_slow ≠ 0).
    if (std::fabs(u) >= d0 + m.config.encoder_duty_margin && v_slow != 0.0) st.driven_time[j] += dt;
    // The predicted speed follows the map (loaded: less its largest load) through the motor
    // lag τ_m.
    const double a = dt / (m.config.motor_tau + dt);
    // Signed: a PWM that dithers across zero moves the joint back and forth in one cell.
    st.predicted_speed[j] += a * (v_slow - st.predicted_speed[j]);
    st.predicted_travel[j] += st.predicted_speed[j] * dt;
    const double travel = std::fabs(st.predicted_travel[j]);
    // No edge is due before the motor has crossed the backlash gap (the hip encoder is on
    // the axle) and a few cells; then either rule fires.
    const double gap = m.backlash[j] + m.config.encoder_margin_counts[j] * m.resolution[j];
    const bool stalled = st.driven_time[j] > m.config.encoder_stall_time && travel > gap;
    if (m.config.encoder_watch && (stalled || travel > m.config.encoder_travel_factor * gap)) {
      leg_node_fault(m, st, tx, FaultReason::kEncoder, static_cast<std::uint8_t>(j),
                     stalled ? st.driven_time[j] : travel);
      return;
    }
  }
}

inline void handle_messages(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                            Transport& tx, hal::LegCommands& extra) noexcept {
  const Endpoint me = leg_endpoint(m.index);
  constexpr int kMaxDrain = 16;  // ≥ the queue capacity: bounded
  for (int k = 0; k < kMaxDrain; ++k) {
    ModeChangeMsg mc{};
    if (!receive_message(tx, me, mc)) break;
    switch (mc.request) {
      case ModeRequest::kHalt:
        if (st.mode != LegMode::kFaulted && st.mode != LegMode::kHalted) {
          st.fault = FaultReason::kNone;
          enter(st, LegMode::kHalted);
        }
        break;
      case ModeRequest::kStand:
        if (st.mode == LegMode::kHomed) start_standing(m, st);
        break;
      case ModeRequest::kWalk:
        break;  // the first broadcast starts the walk
      case ModeRequest::kEStopReset:
        extra.estop_reset = true;
        break;
    }
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    HomeCommandMsg hc{};
    if (!receive_message(tx, me, hc)) break;
    if (hc.leg != m.index) continue;
    if (st.mode == LegMode::kUnhomed) start_homing(m, st);
    else if (st.homed && st.mode != LegMode::kFaulted) send_home_result(m, st, tx, true);  // a repeat
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    SendUpdateMsg su{};
    if (!receive_message(tx, me, su)) break;
    send_state(m, st, s, su.tick, tx);
  }
  for (int k = 0; k < kMaxDrain; ++k) {
    HeartbeatMsg h{};
    if (!receive_message(tx, me, h)) break;  // the brain's: its liveness shows in the broadcasts
  }
  bool have = false;
  GaitBroadcastMsg b{};
  for (int k = 0; k < kMaxDrain; ++k) {
    GaitBroadcastMsg x{};
    if (!receive_message(tx, me, x)) break;
    b = x;  // only the newest matters
    have = true;
  }
  if (!have) return;
  if (st.mode == LegMode::kReady) start_walking(m, st);
  if (st.mode != LegMode::kWalking) return;
  gait::GaitBroadcast gb;
  gb.I = gait::BodyInputs{b.vx, b.vz, b.wy, b.heave};
  gb.alpha = b.alpha;
  gb.beta = b.beta;
  gb.phi = b.phi;
  gb.dt = b.dt;
  gb.direction = b.direction;
  gb.tick = b.tick;
  const bool was_transfer = !st.gait.phase.support && st.transfer_target_valid;
  const gait::LegGaitOutput o = gait::leg_gait_step(m.gait, st.gait, gb, st.kin.p_LegFoot, s.foot_contact);
  // Transfer re-anchoring on the COMMAND, not on the lagging foot.  The gait re-anchors its
  // three-stage target at each broadcast to the foot it is given (leg_gait.hpp:
  // transfer_offset = foot − nominal).  With real drives the foot trails the target that
  // moved on since the last broadcast, so anchoring to the measured foot pulls the target
  // back to the foot ten times a second: a sawtooth that kept plant transfers to 5–7 mm of
  // the 40 mm lift.  Mid-transfer (a transfer leg before and after this broadcast) the
  // anchor is moved to the target this node was commanding, so the target is continuous
  // and the position loop catches up; lift-off and touch-down still use the measured foot.
  if (was_transfer && !o.support) st.gait.transfer_offset += st.motion.p_target - st.kin.p_LegFoot;
  st.t_broadcast = st.now;
  st.phi_estimate = o.phi_estimate;
  st.last_tick = b.tick;
  ++st.broadcasts;
  PhaseEstimateMsg e{};
  e.phi_estimate = o.phi_estimate;
  e.tick = b.tick;
  e.leg = static_cast<std::uint8_t>(m.index);
  e.support = o.support;
  send_message(tx, me, kBrainEndpoint, e);
  ++st.estimates_sent;
}

}  // namespace detail_node

/// One control tick at `now` with the sensors just read: messages in, state machine, PWM
/// out (returned; also kept in `st.commands`).  Real-time safe.
inline hal::LegCommands leg_node_update(const LegNodeModel& m, LegNodeState& st, const hal::LegSensors& s,
                                        hal::Time now, Transport& tx) noexcept {
  using namespace detail_node;
  const LegNodeConfig& c = m.config;
  double dt = c.dt;
  if (st.started) {
    const double d = seconds_between(st.now, now);
    if (d > 0.0 && std::isfinite(d)) dt = d;
  } else {
    st.t_mode = now;
    st.t_heartbeat = now;
  }
  st.now = now;
  st.started = true;
  ++st.ticks;
  const double t_s = hal::to_seconds(now);

  // Encoder counts → velocity estimates (offset-free: they run before homing too).
  for (std::size_t j = 0; j < 3; ++j)
    st.v_meas[j] = edge_kalman_step(m.estimator[j], st.estimator[j], t_s, static_cast<std::int64_t>(s.counts[j]));

  // The encoder watch judges the period just ended, driven by the previous commands.
  if (st.mode != LegMode::kFaulted) encoder_watch(m, st, s, dt, tx);

  // Joint coordinates (checked against the mechanical range) and forward kinematics (warm
  // start).
  if (st.homed) {
    joints_from_counts(m, st, s);
    const bool used = st.mode == LegMode::kStanding || st.mode == LegMode::kWalking || st.mode == LegMode::kReady;
    const LegGeometry& g = m.geometry;
    const double q[3] = {st.q.L1, st.q.L2, st.q.theta3};
    const double lo[3] = {g.L1_min, g.L2_min, g.theta3_min}, hi[3] = {g.L1_max, g.L2_max, g.theta3_max};
    bool plausible = true;
    for (std::size_t j = 0; j < 3 && plausible; ++j) {
      const double excess = std::fmax(lo[j] - q[j], q[j] - hi[j]);
      if (used && excess > c.reading_margin[j]) {
        plausible = false;
        leg_node_fault(m, st, tx, FaultReason::kKinematics, static_cast<std::uint8_t>(j), excess,
                       FaultDetail::kReadingOutOfRange);
      }
    }
    if (plausible) {
      const FkResult fk = forward_kinematics(m.geometry, st.q, st.kin, c.fk);
      if (!fk.converged() && used)
        leg_node_fault(m, st, tx, FaultReason::kKinematics, kNoJoint, fk.residual, FaultDetail::kFkNotConverged);
    }
  }

  hal::LegCommands extra;  // flags requested by messages (E-stop reset)
  extra.brake = true;
  if (st.mode != LegMode::kFaulted) handle_messages(m, st, s, tx, extra);

  // Safety checks.
  const std::uint8_t sw = switch_bits(s);
  const std::uint8_t limits = sw & (kSwitchL1Under | kSwitchL2Under | kSwitchHipUnder | kSwitchHipOver);
  if (st.mode != LegMode::kFaulted) {
    if (s.estop_latched && !st.estop_seen) {
      EStopMsg e{};
      e.leg = static_cast<std::uint8_t>(m.index);
      e.line = s.estop_line;
      e.latched = true;
      send_message(tx, leg_endpoint(m.index), kBrainEndpoint, e);
    }
    const bool resetting = st.mode == LegMode::kHoming && st.stage == HomingStage::kEStopReset;
    if (s.estop_latched && st.mode != LegMode::kUnhomed && !resetting)
      leg_node_fault(m, st, tx, FaultReason::kEStopLatched);
    else if ((st.mode == LegMode::kReady || st.mode == LegMode::kWalking) && limits != 0)
      leg_node_fault(m, st, tx, FaultReason::kLimitSwitch, joint_of_switches(limits));
    else if (st.mode == LegMode::kStanding && (limits & ~st.prev_switches) != 0)
      leg_node_fault(m, st, tx, FaultReason::kLimitSwitch, joint_of_switches(limits & ~st.prev_switches));
  }
  st.estop_seen = s.estop_latched;
  st.prev_switches = limits;

  // Brain link: a walking leg with no broadcast for brain_timeout halts itself.
  if (st.mode == LegMode::kWalking && seconds_between(st.t_broadcast, now) > c.brain_timeout) {
    st.fault = FaultReason::kBrainSilent;
    st.fault_time = now;
    st.mode_at_fault = LegMode::kWalking;
    enter(st, LegMode::kHalted);
    send_fault(m, st, tx);
  }

  hal::LegCommands cmd = braked();
  st.v_reference = {};
  switch (st.mode) {
    case LegMode::kHoming: cmd = homing_step(m, st, s, tx); break;
    case LegMode::kStanding:
      cmd.brake = false;
      if (position_step(m, st, m.q_start, cmd)) {
        enter(st, LegMode::kReady);
        cmd = braked();
        send_state(m, st, s, 0, tx);
      }
      break;
    case LegMode::kWalking: cmd = walking_step(m, st, s, dt, tx); break;
    default: break;  // unhomed, homed, ready, halted, faulted: braked
  }
  if (st.mode == LegMode::kFaulted || st.mode == LegMode::kHalted) cmd = braked();
  if (cmd.brake) st.v_reference = {};
  if (extra.estop_reset) cmd.estop_reset = true;

  // Reports.
  if (st.mode == LegMode::kFaulted && seconds_between(st.t_fault_sent, now) >= c.fault_repeat - 1e-9) {
    send_fault(m, st, tx);
    st.t_fault_sent = now;
  }
  if (seconds_between(st.t_heartbeat, now) >= c.heartbeat_period - 1e-9) {
    HeartbeatMsg h{};
    h.counter = st.heartbeat_counter++;
    h.source = leg_endpoint(m.index);
    h.mode = static_cast<std::uint8_t>(st.mode);
    h.fault = st.fault;
    send_message(tx, leg_endpoint(m.index), kBrainEndpoint, h);
    st.t_heartbeat = now;
  }
  st.commands = cmd;
  return cmd;
}

/// A leg node on its hardware: read → `leg_node_update` → write, once per 100 Hz tick.
/// The model, the hardware component and the transport must outlive it.
class LegNode {
 public:
  LegNode(const LegNodeModel& model, hal::LegHardwareComponent& hardware, Transport& transport) noexcept
      : model_(&model), hw_(&hardware), tx_(&transport) {
    leg_node_reset(model, state_);
  }

  /// One cycle at `now` (`period` since the last).  A failed read or write faults the leg
  /// (kHardware); the component's own error handling has braked the backend by then.
  void tick(hal::Time now, hal::Duration period) noexcept {
    if (hw_->read(now, period, sensors_) != hal::ReturnType::kOk) {
      state_.now = now;
      leg_node_fault(*model_, state_, *tx_, FaultReason::kHardware);
      return;
    }
    const hal::LegCommands cmd = leg_node_update(*model_, state_, sensors_, now, *tx_);
    if (hw_->write(now, period, cmd) != hal::ReturnType::kOk)
      leg_node_fault(*model_, state_, *tx_, FaultReason::kHardware);
  }

  const LegNodeState& state() const noexcept { return state_; }
  LegNodeState& state() noexcept { return state_; }
  const LegNodeModel& model() const noexcept { return *model_; }
  const hal::LegSensors& sensors() const noexcept { return sensors_; }

 private:
  const LegNodeModel* model_;
  hal::LegHardwareComponent* hw_;
  Transport* tx_;
  LegNodeState state_{};
  hal::LegSensors sensors_{};
};

}  // namespace hexplorer::control
