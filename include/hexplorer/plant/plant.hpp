#pragma once
/// \file plant.hpp
/// The plant: a model of Hexplorer's eighteen drives, their encoders and switches, behind
/// the HAL (`hal::LegHardware`), so controllers can be tested before a physics engine
/// exists.  A model, not a mock: PWM drives a DC motor and gearbox with dead band, direction
/// asymmetry, Coulomb + viscous friction, first-order dynamics, backlash, self-locking lead
/// screws, brakes, end stops and the E-stop latch; the encoders quantize at the robot's
/// resolutions relative to an unknown power-on position.  It has no body: legs are
/// independent, and whether a leg carries the body is a flag (`set_loaded`; all flags clear
/// = the body on a stand, the legs "swimming").  Bullet (sim/) models the body.
///
/// A part of its own, not in `hal/`, because it is a *backend*: controllers include only
/// `hexplorer/hal/*.hpp`; the runtime's backend factory, apps and tests construct backends.
/// Compiled: target `hexplorer::plant` (src/plant/).
///
/// Legs are addressed by `LegSlot` (kinematics/leg_id.hpp): `RobotModel::legs[slot.index()]`,
/// the thesis's leg `slot.number()`.  Joints by `hal::Joint` {L1, L2, hip}.  SI units.
///
/// ### The drive model (per leg, per joint; JointParams)
/// Forces are generalized forces at the joint (N on a screw, N m on the hip); x is the
/// motor-side joint coordinate, q the joint (the axle for the hip), v = dx/dt.
///
///  - H-bridge and motor: effective duty u_e = g_fwd (u − d_fwd)/(1 − d_fwd) for u > d_fwd,
///    g_rev (u + d_rev)/(1 − d_rev) for u < −d_rev, else 0 (dead band d, direction gains g);
///  - DC motor speed-torque line: drive force F_s (u_e − v / v_nl), F_s = `max_force`,
///    v_nl = `max_speed` (ActuatorModel): the motor's back-EMF limits the speed to
///    g · v_nl at full duty, and |v| ≤ `max_speed` always;
///  - first-order dynamics: M dv/dt = F_s (u_e − v/v_nl) − b v − F_c sign(v) − F_load, with
///    M chosen so that the no-friction time constant M v_nl / F_s is `tau` (20–50 ms: the
///    electrical time constant L/R ≈ 1 ms of such motors is folded into the mechanical
///    one; the thesis gives no figure, §2.2.4 only says it is "large compared to" the PWM
///    period).  Integrated in closed form over each physics step (the ODE is linear
///    between friction-sign changes; a stop inside the step is found exactly, and the joint
///    then sticks unless the drive overcomes static friction), so the result does not depend
///    on the step size except through events (backlash engagement, end stops, switches)
///    resolved at step boundaries;
///  - Coulomb F_c and viscous b friction differ per leg and joint (sampled from the seed)
///    and between unloaded (transfer / on a stand) and loaded (support) — thesis §2.1: the
///    hip washers' friction depends on the load and on the leg;
///  - loads: a loaded leg feels `PlantConfig::support_load` on each joint plus any
///    `set_joint_load`.  A non-back-drivable joint (ActuatorModel::back_drivable = false:
///    the self-locking lead screws, §2.1) is never moved by its load: the load adds to the
///    friction — all of it when the motor works against it, `self_locking_lowering` of it
///    when the motor goes with it.  A back-drivable joint's load enters the force balance;
///  - backlash (ActuatorModel::backlash, hip 0.01 rad): the joint q follows x within a dead
///    band of that width; inside the gap the motor turns against `backlash_gap_friction` of
///    its friction and no load;
///  - brake (LegCommands::brake or the E-stop latch): the joint is held, v = 0;
///  - hard end stops `*_stop_margin` beyond the E-stop switches.
///
/// ### Sensors
///  - encoders: counts = floor(x · counts_per_unit + φ) − (the same at power-on), φ a random
///    quantization phase; the screws' encoder is on the motor (x, 0.0011 mm/count), the hip's
///    on the axle after the gearbox (q, 0.0031 rad/count: it sees the backlash);
///  - lead-screw under-travel switches at L ≤ L_min, hip IR limits at θ3 ≤ θ3_min and
///    θ3 ≥ θ3_max (LegGeometry): homing (§2.2.4) finds them; θ3_max is the home angle;
///  - mechanical E-stop switches `hip_estop_margin` (2°) outside the IR limits and
///    `screw_estop_margin` (1 mm) below L_min (and above L_max unless
///    `screw_over_travel_estop` is false: the thesis shows hip E-stops only; a screw running
///    off its top end needs one too).  Any switch open, or `inject_estop_pressed`, or
///    `inject_estop_wire_broken`, makes the E-stop line active; the line sets the latch; the
///    latch brakes all three motors of that leg until the line is inactive and the
///    controller sends `estop_reset` (Fig. 2.10).  A braked joint stops *on* its switch, so
///    recovery needs an operator: `operator_move` (the leg pushed back by hand);
///  - foot contact = the leg's load flag;
///  - sensor noise (off by default): `encoder_jitter` adds a position jitter, uniform in
///    ±that many counts, to every encoder's position before it is quantized, afresh at every
///    `read_sensors` (a shaft vibrating on its bearings, an edge that flickers: within
///    jitter of a cell boundary the count reads either side; ≤ 1 count, so a count is never
///    more than one off); after each change of
///    the load flag the contact switch reads at random (each read ½) for `contact_bounce`.
///    Drawn from a stream of `seed` of its own, one per leg, so it leaves the drive
///    parameters alone; the limit and E-stop switches are exact.
///
/// ### Time
/// Each leg keeps its own physics time and is integrated in whole physics steps
/// (`physics_step`, 1 ms) up to the time of each HAL `read`/`write` (100 Hz: ten steps).
/// Different legs may be driven from different threads; the `set_*`, `inject_*` and
/// `operator_*` hooks are not synchronized — call them from the thread that drives that
/// leg, or between cycles.
///
/// Real time: `advance`, `sense`, `set_commands` and PlantLegHardware's read/write allocate
/// nothing, lock nothing and never throw.  `create` allocates and reports bad input.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/hal/leg_hardware.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::plant {

using hal::Joint;

/// A closed interval [lo, hi] a parameter is sampled from (uniformly).
struct Range {
  double lo = 0.0, hi = 0.0;
};

/// Where the joints are at power-on.
enum class InitialPose {
  kRandom,  ///< anywhere in the joint range, from the seed (the robot wherever it was left)
  kMiddle,  ///< the middle of every range
  kHome,    ///< the home pose (L_min, L_min, θ3_max): on the switches
};

/// Configuration of the plant; every random parameter is sampled per leg and joint from
/// `seed` (a fixed, platform-independent generator: the same seed gives the same plant
/// everywhere).  Fractions are of the drive's `max_force` (friction) or
/// `max_force / max_speed` (viscous) from the robot model.
struct PlantConfig {
  std::uint64_t seed = 1;
  hal::Duration physics_step = std::chrono::milliseconds(1);  ///< (0, 10 ms]

  Range dead_band{0.03, 0.08};        ///< PWM dead band of each direction [duty]
  Range gain_forward{0.90, 1.00};     ///< u_e per unit duty, forward
  Range reverse_ratio{0.80, 0.95};    ///< g_rev / g_fwd (asymmetry)
  Range tau{0.020, 0.050};            ///< motor time constant [s]
  Range screw_coulomb_unloaded{0.03, 0.06};  ///< × max_force
  Range screw_coulomb_loaded{0.06, 0.10};   ///< (ranges meet: loaded ≥ unloaded)
  Range hip_coulomb_unloaded{0.06, 0.12};    ///< × max_force (§2.1: the hip washers)
  Range hip_coulomb_loaded{0.12, 0.22};
  Range viscous_unloaded{0.02, 0.06};        ///< × max_force / max_speed
  Range viscous_loaded{0.06, 0.12};

  /// Generalized force on {L1, L2, hip} of a loaded leg, positive pushing toward +
  /// [N, N, N m].  Default: ≈ a third of a 6 kg robot's weight on each screw, pushing them
  /// longer (the foot toward the body), none on the hip.  A sim that knows the pose should
  /// set J^T F with `set_joint_load` instead.
  std::array<double, 3> support_load{20.0, 20.0, 0.0};
  double self_locking_lowering = 0.3;  ///< resisting fraction of a load the motor goes with
  double backlash_gap_friction = 0.2;  ///< friction fraction while crossing the backlash gap

  double screw_estop_margin = 0.001;           ///< [m] beyond the screw range
  double hip_estop_margin = 0.0349065850398866;  ///< [rad] (2°) beyond the IR limits
  double screw_stop_margin = 0.002;            ///< hard stop beyond the range [m]
  double hip_stop_margin = 0.0698131700797732;   ///< [rad] (4°)
  bool screw_over_travel_estop = true;

  double encoder_jitter = 0.0;            ///< [0, 1] counts: ± position jitter at every read (0: exact)
  hal::Duration contact_bounce{};         ///< [0, 1 s]: the contact switch bounces this long

  InitialPose initial_pose = InitialPose::kRandom;
  /// A read or write more than this after the previous one integrates only this much
  /// (a paused process must not spin through hours of physics).
  hal::Duration max_catch_up = std::chrono::seconds(2);
};

/// The parameters of one drive, as the plant uses them.
struct JointParams {
  // From the robot model (ActuatorModel, LegGeometry).
  double max_speed = 0.0;        ///< v_nl [m/s | rad/s]
  double max_force = 0.0;        ///< F_s [N | N m]
  double backlash = 0.0;         ///< [m | rad]
  double counts_per_unit = 0.0;  ///< [counts/m | counts/rad]
  bool back_drivable = false;
  bool encoder_at_output = false;  ///< hip: on the axle (after the backlash); screws: motor
  double range_lo = 0.0, range_hi = 0.0;  ///< L_min..L_max or θ3_min..θ3_max
  // Sampled from the seed.
  double dead_band_forward = 0.0, dead_band_reverse = 0.0;  ///< [duty]
  double gain_forward = 1.0, gain_reverse = 1.0;
  double tau = 0.03;                      ///< [s]
  std::array<double, 2> coulomb{};        ///< {unloaded, loaded} [N | N m]
  std::array<double, 2> viscous{};        ///< {unloaded, loaded} [N s/m | N m s/rad]
  double support_load = 0.0;              ///< from PlantConfig::support_load
  // Switch and stop positions (± infinity where there is none).
  double switch_lo = 0.0, switch_hi = 0.0;  ///< under-/over-travel switch positions
  double estop_lo = 0.0, estop_hi = 0.0;    ///< E-stop switch positions
  double stop_lo = 0.0, stop_hi = 0.0;      ///< hard end stops

  /// Steady-state speed at duty `u`, unloaded or loaded, no external load, engaged
  /// (the open-loop PWM→velocity curve, §5.2.1).
  double steady_speed(double u, bool loaded) const noexcept;
  /// The smallest |duty| that starts the joint moving, forward (+1) or reverse (−1).
  double breakaway_duty(int direction, bool loaded) const noexcept;
};

/// The true state of one drive (for telemetry and tests; a controller sees only counts).
struct JointTruth {
  double position = 0.0;        ///< q: the joint (L or θ3, the hip axle) [m | rad]
  double motor_position = 0.0;  ///< x: motor side, before the backlash [m | rad]
  double velocity = 0.0;        ///< dx/dt [m/s | rad/s]
};

class Plant {
 public:
  /// Builds the plant of `model` (every leg's ActuatorModel and LegGeometry), or returns
  /// null with the reason in `*why`.  Not real-time.
  static std::unique_ptr<Plant> create(const RobotModel& model, const PlantConfig& config = {},
                                       std::string* why = nullptr);

  const PlantConfig& config() const noexcept { return config_; }
  const JointParams& params(LegSlot leg, Joint j) const noexcept;

  // ---------------------------------------------------------------- time
  /// Integrates leg `leg` in whole physics steps up to `to` (no-op if `to` is not later).
  void advance(LegSlot leg, hal::Time to) noexcept;
  /// `advance` for all legs.
  void advance_all(hal::Time to) noexcept;
  /// Sets the leg's physics time to `t` without integrating (after an idle period).
  void sync_time(LegSlot leg, hal::Time t) noexcept;
  hal::Time time(LegSlot leg) const noexcept;

  // ---------------------------------------------------------------- the leg board
  /// Applies commands from the leg's current time on (and a latch reset, if asked for and
  /// the E-stop line is inactive).  Non-finite duties are taken as 0.
  void set_commands(LegSlot leg, const hal::LegCommands& commands) noexcept;
  const hal::LegCommands& commands(LegSlot leg) const noexcept;
  /// The sensors as the leg board reads them now (without the noise).
  hal::LegSensors sense(LegSlot leg) const noexcept;
  /// `sense` with the configured noise (encoder counts, contact bounce), drawing the next
  /// numbers of the leg's noise stream: what a HAL read returns.  Equal to `sense` when
  /// the noise is off.
  hal::LegSensors read_sensors(LegSlot leg) noexcept;

  // ---------------------------------------------------------------- truth
  JointTruth truth(LegSlot leg, Joint j) const noexcept;
  bool estop_line(LegSlot leg) const noexcept;   ///< any E-stop switch open, or injected
  bool estop_latched(LegSlot leg) const noexcept;
  bool brake_engaged(LegSlot leg) const noexcept;  ///< commanded or latched

  // ---------------------------------------------------------------- environment
  /// All legs unloaded: the body on a stand, feet off the ground.
  void set_on_stand() noexcept;
  /// Leg `leg` carries the body (support) or not (transfer); also its foot contact.
  void set_loaded(LegSlot leg, bool loaded) noexcept;
  bool loaded(LegSlot leg) const noexcept;
  /// An extra generalized force on a joint, positive toward + [N | N m] (0 to remove).
  void set_joint_load(LegSlot leg, Joint j, double force) noexcept;

  // ---------------------------------------------------------------- faults
  /// The encoder stops counting (its count freezes while the joint moves); clearing it
  /// resumes counting from the frozen value (the counts in between are lost).
  void inject_encoder_stuck(LegSlot leg, Joint j, bool stuck) noexcept;
  void inject_estop_pressed(LegSlot leg, bool pressed) noexcept;
  void inject_estop_wire_broken(LegSlot leg, bool broken) noexcept;
  void clear_faults(LegSlot leg) noexcept;

  // ---------------------------------------------------------------- operator
  /// Someone moves the joint by hand to `position` (motor and joint together, at rest):
  /// getting a leg off an E-stop switch, test set-ups.  The encoder counts the motion
  /// (unless stuck); a switch crossed sets the latch on the next step.
  void operator_move(LegSlot leg, Joint j, double position) noexcept;

 private:
  struct JointState {
    double x = 0.0, q = 0.0, v = 0.0;
    double phase = 0.0;            ///< encoder quantization phase [counts]
    std::int64_t raw0 = 0;         ///< raw count at power-on
    std::int64_t offset = 0;       ///< added after an encoder fault clears
    bool stuck = false;
    std::int32_t frozen = 0;
    double external_load = 0.0;
  };
  struct LegState {
    std::array<JointState, 3> joints{};
    hal::LegCommands cmd{};
    hal::Time t{};
    bool latched = false;
    bool loaded = false;
    bool estop_injected = false;
    bool wire_broken = false;
    std::uint64_t noise_state = 0;  ///< the leg's noise stream (splitmix64)
    hal::Time bounce_until{};       ///< the contact switch bounces until then
  };

  Plant() = default;
  void step(LegSlot leg, double h) noexcept;
  void step_joint(const JointParams& p, JointState& s, double u, bool loaded, double h) const noexcept;
  void clamp_to_stops(const JointParams& p, JointState& s) const noexcept;
  std::int32_t count(const JointParams& p, const JointState& s, double jitter = 0.0) const noexcept;
  bool switches_open(LegSlot leg) const noexcept;

  PlantConfig config_;
  double h_ = 0.001;  ///< physics step [s]
  std::array<std::array<JointParams, 3>, kNumLegs> params_{};
  std::array<LegState, kNumLegs> legs_{};
};

/// The HAL backend of one plant leg.  read: integrate to `time`, then sample; write: integrate
/// to `time`, then apply.  on_activate refuses while the leg's E-stop line is active;
/// on_deactivate and on_error brake the leg; write returns ERROR on a non-finite duty.
/// The plant must outlive it.
class PlantLegHardware final : public hal::LegHardware {
 public:
  PlantLegHardware(Plant& plant, LegSlot leg) noexcept;

  const char* name() const noexcept override { return name_.data(); }
  hal::CallbackReturn on_configure(hal::Reason& why) noexcept override;
  hal::CallbackReturn on_activate(hal::Reason& why) noexcept override;
  hal::CallbackReturn on_deactivate(hal::Reason& why) noexcept override;
  hal::CallbackReturn on_error(hal::LifecycleState previous, const hal::Reason& cause,
                               hal::Reason& why) noexcept override;
  hal::ReturnType read(hal::Time time, hal::Duration period, hal::LegSensors& sensors,
                       hal::Reason& why) noexcept override;
  hal::ReturnType write(hal::Time time, hal::Duration period, const hal::LegCommands& commands,
                        hal::Reason& why) noexcept override;

  LegSlot leg() const noexcept { return leg_; }

 private:
  void brake() noexcept;

  Plant* plant_;
  LegSlot leg_;
  bool resync_ = true;
  std::array<char, 32> name_{};
};

/// `c` with every drive-parameter range (dead band, gains, τ, Coulomb and viscous
/// friction) `f` × as wide about its middle: 0 gives eighteen identical drives, 1 `c` itself
/// (unchanged, bit for bit), up to 1.5.  Two physical bounds hold at any f: a forward gain
/// stays ≤ 1 (the model's motor is the strongest one) and a loaded friction range starts no
/// lower than the unloaded one ends (a load only adds friction), as PlantConfig's defaults
/// have it; a range that would cross them stops at them.  Not real-time.
PlantConfig scale_drive_spread(const PlantConfig& c, double f);

/// The feed-forward map a perfect open-loop sweep (thesis §5.2.1) of leg `slot`'s joints
/// would measure: per branch the breakaway duty and four steady speeds up to full duty, for
/// the unloaded ("swimming") or loaded friction.  Until a calibration is measured
/// (hexplorer-calibrate pwm-map), controllers driving the plant use this.
control::LegFeedforward ideal_feedforward(const Plant& plant, LegSlot slot, bool loaded = false);

}  // namespace hexplorer::plant
