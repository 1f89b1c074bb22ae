#pragma once
/// \file robot_runtime.hpp
/// `RobotRuntime`: the robot composed once, for any backend.  The brain node
/// (brain_node.hpp), six leg nodes (leg_node.hpp) on six `hal::LegHardwareComponent`s, and
/// the transport between them (transport.hpp) — an owned `InProcessTransport`, or the
/// caller's (SocketCAN: the brain and the legs in separate processes, §2.3).  The backend
/// comes in through a factory of `hal::LegHardware` per leg slot, so the plant, Bullet, CAN
/// remote I/O and test doubles all run the same assembly.  The factories and hooks take a
/// `LegSlot`; the accessors (`leg`, `hardware`, `set_leg_enabled`, `make_leg_model`) the
/// thesis's `LegNumber`, as the nodes and their messages count (kinematics/leg_id.hpp).
///
///     RobotRuntimeConfig c;
///     c.hardware = [&](LegSlot slot) { return std::make_unique<plant::PlantLegHardware>(plant, slot); };
///     c.feedforward = [&](LegSlot slot) { return plant::ideal_feedforward(plant, slot); };
///     RobotRuntime robot;
///     if (!robot.init(robot_model, gait_models, c, &why)) log(why);   // "leg 3: ..."
///     brain_node_request_home(robot.brain());
///     brain_node_request_walk(robot.brain());
///     for (hal::Time t{};;) robot.step(t += RobotRuntime::kPeriod, input);
///
/// ### One step (lock-step, 10 ms)
///  1. `before_legs(now)` (optional): e.g. remote-I/O boards sample their sensors;
///  2. the brain node (unless disabled: a legs-only runtime, the brain runs elsewhere);
///  3. the leg nodes 1..6, each read → update → write on its component (a disabled leg —
///     its board switched off — is not ticked);
///  4. `after_legs(now)` (optional): e.g. the boards apply the commands, the physics advances;
///  5. from `start_walk` on: the walk's bookkeeping (first fault, all braked).
/// The brain runs before the legs so that a gait broadcast is received in the same tick
/// (§5.1: the legs answer each broadcast at once).
///
/// ### Real time
/// `init` and `make_leg_model` allocate (configuration); `step` allocates nothing, locks
/// nothing, throws nothing, and its loops are bounded (six legs) — as long as the hooks
/// and callbacks it calls do the same.  `halt_reason` formats a string: not real time.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/control/feedforward_map.hpp"
#include "hexplorer/control/leg_node.hpp"
#include "hexplorer/control/messages.hpp"
#include "hexplorer/control/transport.hpp"
#include "hexplorer/gait/five_leg_models.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/hal/leg_hardware.hpp"
#include "hexplorer/hal/leg_hardware_component.hpp"
#include "hexplorer/kinematics/leg_id.hpp"
#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::control {

/// The HAL backend of leg slot `slot`; never null.
using LegHardwareFactory = std::function<std::unique_ptr<hal::LegHardware>(LegSlot slot)>;
/// The open-loop PWM → velocity maps of leg slot `slot`.
using LegFeedforwardFactory = std::function<LegFeedforward(LegSlot slot)>;

struct RobotRuntimeConfig {
  LegNodeConfig leg{};
  BrainNodeConfig brain{};
  LegHardwareFactory hardware;        ///< required
  LegFeedforwardFactory feedforward;  ///< required
  /// False: legs only (the brain is another process, on the other end of `transport`).
  /// `set_brain_enabled` changes it later.
  bool brain_enabled = true;
  /// The legs' (and the brain's) transport; null: an owned InProcessTransport.  The
  /// caller's must outlive the runtime.
  Transport* transport = nullptr;
  /// The brain's own transport, when it is not the legs' (one process, two CAN sockets).
  Transport* brain_transport = nullptr;
  /// Called at the start of every step (before the brain and the legs) and after the legs.
  std::function<void(hal::Time now)> before_legs, after_legs;
  /// Whether leg slot `slot`'s motors are held (commanded brake or E-stop latch), for
  /// `all_braked_time`.  Unset: what the leg node last commanded and sensed.
  std::function<bool(LegSlot slot)> braked;
  /// The five-leg gaits (make_five_leg_plans), built when brain.on_leg_fault is walk-on or
  /// the runtime is legs only.
  gait::FiveLegConfig five_leg{};
};

/// The halt in words: "leg L: reason[: detail][, joint J][ (figure V)]", or for a loss of
/// support "brain: reason: S_M M over the N feet down" / "...: N feet down".  Not real time.
inline std::string describe_halt(const HaltReport& h) {
  if (h.reason == FaultReason::kSupportLost && h.leg == 0) {
    char why[160];
    if (h.feet_down < 3)
      std::snprintf(why, sizeof why, "brain: %s: %d feet down", to_string(h.reason), h.feet_down);
    else
      std::snprintf(why, sizeof why, "brain: %s: S_M %.3f over the %d feet down", to_string(h.reason), h.value,
                    h.feet_down);
    return why;
  }
  std::string s = "leg " + std::to_string(h.leg) + ": " + to_string(h.reason);
  if (h.detail != FaultDetail::kNone) s += std::string(": ") + to_string(h.detail);
  if (h.joint != kNoJoint) s += std::string(", joint ") + fault_joint_name(h.joint);
  // The leg's figure (FaultMsg::value): for an encoder fault the time driven without an
  // edge [s] or the predicted travel [m | rad].
  if (h.reason == FaultReason::kEncoder) {
    char figure[48];
    std::snprintf(figure, sizeof figure, " (figure %.3g)", h.value);
    s += figure;
  }
  if (h.reason == FaultReason::kSupportLost) {  // a lift the five-leg transition refused
    char figure[64];
    std::snprintf(figure, sizeof figure, ": lifting it would leave S_M %.3f", h.value);
    s += figure;
  }
  if (h.parked_leg != 0) {
    char parked[96];
    std::snprintf(parked, sizeof parked, " (leg %d parked after its hip-encoder fault %.2f s before)", h.parked_leg,
                  h.time - h.parked_since);
    s += h.parked_leg == h.leg ? std::string(" while changing to five legs") : std::string(parked);
  }
  return s;
}

/// The brain's part of the five-leg plans (BrainNodeModel::five_leg) and the guard's
/// margin, from `plans` (gait::make_five_leg_plans).  Not real time.
inline void set_brain_five_leg(const std::array<gait::FiveLegPlan, 6>& plans, const gait::FiveLegConfig& c,
                               BrainNodeModel& model) {
  for (std::size_t g = 0; g < 6; ++g) {
    model.five_leg[g].valid = true;
    model.five_leg[g].brain = plans[g].models.brain;
  }
  model.config.transition_margin = c.margin_threshold;
}

class RobotRuntime {
 public:
  static constexpr hal::Duration kPeriod = std::chrono::milliseconds(10);

  RobotRuntime() = default;
  RobotRuntime(const RobotRuntime&) = delete;
  RobotRuntime& operator=(const RobotRuntime&) = delete;
  /// Legs first, then their components (which brake their backends), then the transport.
  ~RobotRuntime() { clear(); }

  /// Builds the leg models, the components (configured and activated, leg by leg: model,
  /// backend, lifecycle, node) and the nodes, and resets the brain.  False with `why`
  /// naming the leg ("leg 3: ...") on a bad model, map or backend; the runtime is then
  /// empty.  Callable again (rebuilds everything).
  bool init(const RobotModel& robot, const gait::GaitModels& gait, const RobotRuntimeConfig& config,
            std::string* why) {
    clear();
    const auto fail = [&](int index, const std::string& e) {
      if (why != nullptr) *why = index > 0 ? "leg " + std::to_string(index) + ": " + e : e;
      clear();
      return false;
    };
    if (!config.hardware || !config.feedforward) return fail(0, "robot runtime: no hardware or feed-forward factory");
    robot_ = robot;
    gait_ = gait;
    config_ = config;
    if (config.transport == nullptr) owned_tx_ = std::make_unique<InProcessTransport>();
    tx_ = config.transport != nullptr ? config.transport : owned_tx_.get();
    brain_tx_ = config.brain_transport != nullptr ? config.brain_transport : tx_;
    for (LegSlot s : kLegSlots) {
      const std::size_t k = s.index();
      const LegNumber n = s.number();
      if (robot_.legs[k].index != n.value()) return fail(0, "leg slots are not in thesis order");
      std::string e;
      if (!make_leg_model(n, config.feedforward(s), leg_models_[k], &e)) return fail(0, e);
      std::unique_ptr<hal::LegHardware> backend = config.hardware(s);
      if (!backend) return fail(n.value(), "no hardware backend");
      hw_[k] = std::make_unique<hal::LegHardwareComponent>(std::move(backend));
      if (hw_[k]->configure() != hal::LifecycleState::kInactive ||
          hw_[k]->activate() != hal::LifecycleState::kActive)
        return fail(n.value(), std::string(hw_[k]->last_error()));
      legs_[k] = std::make_unique<LegNode>(leg_models_[k], *hw_[k], *tx_);
    }
    brain_model_.brain = gait_.brain;
    brain_model_.config = config.brain;
    brain_model_.legs = brain_leg_frames(gait_.legs, gait_.r_max);
    brain_model_.five_leg = {};
    // The legs take the five-leg gaits whenever the brain may order them (walk-on; a
    // legs-only runtime: the brain across the bus decides).
    if (config.brain.on_leg_fault == LegFaultPolicy::kWalkOn || !config.brain_enabled) {
      std::string e;
      if (!make_five_leg_models(&e)) return fail(0, e);
    }
    brain_node_reset(brain_model_, brain_);
    brain_enabled_ = config.brain_enabled;
    leg_enabled_.fill(true);
    walk_started_ = false;
    first_fault_time_ = all_braked_time_ = kNaN;
    ready_ = true;
    return true;
  }

  bool ready() const noexcept { return ready_; }

  /// Empties the runtime: the nodes, then the components (braking their backends), then
  /// the owned transport.  Call it before destroying what the backends drive.
  void clear() noexcept {
    ready_ = false;
    for (auto& l : legs_) l.reset();
    for (auto& h : hw_) h.reset();
    owned_tx_.reset();
    tx_ = brain_tx_ = nullptr;
  }

  /// The model leg `n` would have with the maps `ff` (its geometry, gait model and node
  /// configuration otherwise): a recalibration.  Install it through `leg_models()`.  Not
  /// real time.
  bool make_leg_model(LegNumber n, const LegFeedforward& ff, LegNodeModel& out, std::string* why) const {
    const std::size_t k = n.slot().index();
    return make_leg_node_model(robot_.legs[k], gait_.legs[k], ff, config_.leg, out, why);
  }

  /// One lock-step period at `now` (see the file comment); `raw` is the brain's raw
  /// supervisory input, `period` the time since the last step.  Real time.
  void step(hal::Time now, const gait::BodyInputs& raw, hal::Duration period = kPeriod) noexcept {
    if (!ready_) return;
    if (config_.before_legs) config_.before_legs(now);
    if (brain_enabled_) brain_node_update(brain_model_, brain_, now, raw, *brain_tx_);
    for (std::size_t k = 0; k < 6; ++k)
      if (leg_enabled_[k]) legs_[k]->tick(now, period);
    if (config_.after_legs) config_.after_legs(now);
    if (walk_started_) keep_books(now);
  }

  /// A standing start: the state a bring-up (homing, standing) leaves, set directly, for a
  /// robot whose backends already hold every leg at its start pose (LegNodeModel::q_start)
  /// — a plant with its drives placed there, a physics with the robot standing.  Each leg
  /// node reads its sensors at `now` and takes the encoder zeros homing would have found
  /// (LegNode::assume_standing: READY, braked); the brain marks every leg homed and ready and
  /// is READY, so with a walk requested its next step broadcasts the first gait round.  Call
  /// after `init` and before the first `step`.  False with `why` ("leg 3: ...") if a leg's
  /// read fails or its start pose does not assemble; the runtime is then as `init` left it
  /// but for the legs already set.  Not real-time.
  bool assume_standing(hal::Time now, std::string* why) {
    if (!ready_) {
      if (why != nullptr) *why = "robot runtime: not initialised";
      return false;
    }
    for (LegSlot s : kLegSlots) {
      LegNode& l = *legs_[s.index()];
      if (l.state().started) {
        if (why != nullptr) *why = "leg " + std::to_string(s.number().value()) + ": has ticked already";
        return false;
      }
      if (!l.assume_standing(now)) {
        if (why != nullptr)
          *why = "leg " + std::to_string(s.number().value()) + ": no sensors, or the start pose does not assemble";
        return false;
      }
    }
    brain_node_assume_ready(brain_, now);
    return true;
  }

  void set_brain_enabled(bool on) noexcept { brain_enabled_ = on; }
  bool brain_enabled() const noexcept { return brain_enabled_; }
  /// A disabled leg is not ticked (its board is off: it reads, writes and sends nothing).
  void set_leg_enabled(LegNumber n, bool on) noexcept { leg_enabled_[n.slot().index()] = on; }

  // ---------------------------------------------------------------- the walk's bookkeeping
  /// The walk's time line starts at `t0` (HAL time); from the next step on the runtime
  /// records the first fault and the all-braked time on it.
  void start_walk(hal::Time t0) noexcept {
    walk_start_ = t0;
    walk_started_ = true;
    first_fault_time_ = all_braked_time_ = kNaN;
  }
  /// Walk time of the first step ending with a leg FAULTED (NaN if none) [s].
  double first_fault_time() const noexcept { return first_fault_time_; }
  /// Walk time from which every motor of all six legs has been braked without a break
  /// (NaN while some motor runs) [s].
  double all_braked_time() const noexcept { return all_braked_time_; }
  /// The brain has halted the robot (`halt_report()` says why).
  bool halted() const noexcept { return brain_.mode == BrainMode::kHalted; }
  const HaltReport& halt_report() const noexcept { return brain_.halt; }
  /// The brain's halt time on the walk's time line [s].
  double halt_time() const noexcept { return brain_.halt.time - hal::to_seconds(walk_start_); }
  /// `describe_halt(halt_report())`.  Not real time.
  std::string halt_reason() const { return describe_halt(brain_.halt); }

  // ---------------------------------------------------------------- the parts
  LegNode& leg(LegNumber n) noexcept { return *legs_[n.slot().index()]; }
  const LegNode& leg(LegNumber n) const noexcept { return *legs_[n.slot().index()]; }
  hal::LegHardwareComponent& hardware(LegNumber n) noexcept { return *hw_[n.slot().index()]; }
  /// The leg models the nodes run on (they point at these): change them between steps only.
  std::array<LegNodeModel, 6>& leg_models() noexcept { return leg_models_; }
  const std::array<LegNodeModel, 6>& leg_models() const noexcept { return leg_models_; }
  BrainNodeState& brain() noexcept { return brain_; }
  const BrainNodeState& brain() const noexcept { return brain_; }
  const BrainNodeModel& brain_model() const noexcept { return brain_model_; }
  /// The brain's model (it points at this): change it between steps only.
  BrainNodeModel& brain_model() noexcept { return brain_model_; }
  Transport& transport() noexcept { return *tx_; }
  /// The owned transport (null when the caller gave one).
  InProcessTransport* in_process_transport() noexcept { return owned_tx_.get(); }

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  /// The five-leg plans: each leg's gait in each plan and ring sense (the nodes switch to
  /// one at a pause: LegNode::set_five_leg_gait), the brain's part of each plan.  Not real
  /// time.
  bool make_five_leg_models(std::string* why) {
    std::array<gait::FiveLegPlan, 6> plans{};
    std::string e;
    if (!gait::make_five_leg_plans(robot_, gait_, config_.five_leg, plans, &e)) {
      if (why != nullptr) *why = e;
      return false;
    }
    for (LegSlot s : kLegSlots) {
      const std::size_t k = s.index();
      for (std::size_t g = 0; g < 6; ++g)
        for (int sense : {1, -1}) {
          gait::LegGaitModel gm = plans[g].models.legs[k];
          gm.parked_sense = sense;
          legs_[k]->set_five_leg_gait(static_cast<int>(g) + 1, sense, gm);
        }
    }
    set_brain_five_leg(plans, config_.five_leg, brain_model_);
    return true;
  }

  bool braked(LegSlot s) const noexcept {
    if (config_.braked) return config_.braked(s);
    const LegNode& l = *legs_[s.index()];
    return l.state().commands.brake || l.sensors().estop_latched;
  }

  void keep_books(hal::Time now) noexcept {
    const double t = hal::to_seconds(now - walk_start_);
    if (std::isnan(first_fault_time_))
      for (const auto& l : legs_)
        if (l->state().mode == LegMode::kFaulted) {
          first_fault_time_ = t;
          break;
        }
    bool all = true;
    for (LegSlot s : kLegSlots) all = all && braked(s);
    if (!all) all_braked_time_ = kNaN;
    else if (std::isnan(all_braked_time_)) all_braked_time_ = t;
  }

  RobotModel robot_;
  gait::GaitModels gait_;
  RobotRuntimeConfig config_;
  std::unique_ptr<InProcessTransport> owned_tx_;
  Transport* tx_ = nullptr;
  Transport* brain_tx_ = nullptr;
  std::array<LegNodeModel, 6> leg_models_{};
  std::array<std::unique_ptr<hal::LegHardwareComponent>, 6> hw_{};
  std::array<std::unique_ptr<LegNode>, 6> legs_{};
  BrainNodeModel brain_model_;
  BrainNodeState brain_;
  std::array<bool, 6> leg_enabled_{true, true, true, true, true, true};
  bool brain_enabled_ = true, ready_ = false, walk_started_ = false;
  hal::Time walk_start_{};
  double first_fault_time_ = kNaN, all_braked_time_ = kNaN;
};

}  // namespace hexplorer::control
