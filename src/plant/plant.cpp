// The plant backend (include/hexplorer/plant/plant.hpp): drive, encoder and switch models of
// Hexplorer's legs behind the HAL.
#include "hexplorer/plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hexplorer::plant {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// splitmix64: tiny, fully specified, the same sequence on every platform (the standard
/// library's distributions are not).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(Range r) { return r.lo + (r.hi - r.lo) * uniform(); }
  std::uint64_t state() const { return s_; }

 private:
  std::uint64_t s_;
};

bool check_range(const char* name, Range r, double lo, double hi, std::string* why) {
  if (!(r.lo <= r.hi) || !(r.lo >= lo) || !(r.hi <= hi)) {
    if (why) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "PlantConfig::%s = [%g, %g] must be an interval within [%g, %g]",
                    name, r.lo, r.hi, lo, hi);
      *why = buf;
    }
    return false;
  }
  return true;
}

bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

}  // namespace

// ------------------------------------------------------------------------ JointParams

double JointParams::steady_speed(double u, bool is_loaded) const noexcept {
  double ue = 0.0;
  if (u > dead_band_forward) ue = gain_forward * (u - dead_band_forward) / (1.0 - dead_band_forward);
  else if (u < -dead_band_reverse) ue = gain_reverse * (u + dead_band_reverse) / (1.0 - dead_band_reverse);
  const int k = is_loaded ? 1 : 0;
  const double drive = max_force * ue;
  const double fc = coulomb[static_cast<std::size_t>(k)];
  if (std::abs(drive) <= fc) return 0.0;
  const double s = drive > 0 ? 1.0 : -1.0;
  const double v = (drive - s * fc) / (max_force / max_speed + viscous[static_cast<std::size_t>(k)]);
  return std::clamp(v, -max_speed, max_speed);
}

double JointParams::breakaway_duty(int direction, bool is_loaded) const noexcept {
  const double fc = coulomb[is_loaded ? 1 : 0];
  const double d = direction > 0 ? dead_band_forward : dead_band_reverse;
  const double g = direction > 0 ? gain_forward : gain_reverse;
  return d + (1.0 - d) * fc / (g * max_force);
}

// ------------------------------------------------------------------------ Plant

std::unique_ptr<Plant> Plant::create(const RobotModel& model, const PlantConfig& c,
                                     std::string* why) {
  using std::chrono::milliseconds;
  if (!(c.physics_step > hal::Duration::zero() && c.physics_step <= milliseconds(10))) {
    fail(why, "PlantConfig::physics_step must be in (0, 10 ms]");
    return nullptr;
  }
  if (!check_range("dead_band", c.dead_band, 0.0, 0.5, why) ||
      !check_range("gain_forward", c.gain_forward, 1e-3, 1.0, why) ||
      !check_range("reverse_ratio", c.reverse_ratio, 1e-3, 1.0 / c.gain_forward.hi, why) ||
      !check_range("tau", c.tau, 1e-4, 1.0, why) ||
      !check_range("screw_coulomb_unloaded", c.screw_coulomb_unloaded, 0.0, 0.9, why) ||
      !check_range("screw_coulomb_loaded", c.screw_coulomb_loaded, 0.0, 0.9, why) ||
      !check_range("hip_coulomb_unloaded", c.hip_coulomb_unloaded, 0.0, 0.9, why) ||
      !check_range("hip_coulomb_loaded", c.hip_coulomb_loaded, 0.0, 0.9, why) ||
      !check_range("viscous_unloaded", c.viscous_unloaded, 0.0, 10.0, why) ||
      !check_range("viscous_loaded", c.viscous_loaded, 0.0, 10.0, why))
    return nullptr;
  if (!(c.self_locking_lowering >= 0.0) || !(c.backlash_gap_friction >= 0.0 && c.backlash_gap_friction <= 1.0)) {
    fail(why, "PlantConfig: self_locking_lowering must be >= 0, backlash_gap_friction in [0, 1]");
    return nullptr;
  }
  if (!(c.screw_estop_margin > 0) || !(c.hip_estop_margin > 0) ||
      !(c.screw_stop_margin > c.screw_estop_margin) || !(c.hip_stop_margin > c.hip_estop_margin)) {
    fail(why, "PlantConfig: E-stop margins must be positive and smaller than the stop margins");
    return nullptr;
  }
  if (!(c.encoder_jitter >= 0.0 && c.encoder_jitter <= 1.0) ||
      !(c.contact_bounce >= hal::Duration::zero() && c.contact_bounce <= std::chrono::seconds(1))) {
    fail(why, "PlantConfig: encoder_jitter must be in [0, 1] counts, contact_bounce in [0, 1 s]");
    return nullptr;
  }
  for (double f : c.support_load)
    if (!std::isfinite(f)) {
      fail(why, "PlantConfig::support_load must be finite");
      return nullptr;
    }

  std::unique_ptr<Plant> p(new Plant());
  p->config_ = c;
  p->h_ = hal::to_seconds(c.physics_step);
  for (LegSlot i : kLegSlots) {
    const LegModel& leg = model.legs[i.index()];
    const LegGeometry& g = leg.geometry;
    const ActuatorModel* acts[3] = {&leg.screw1, &leg.screw2, &leg.hip};
    const double lo[3] = {g.L1_min, g.L2_min, g.theta3_min};
    const double hi[3] = {g.L1_max, g.L2_max, g.theta3_max};
    // One stream per leg, so a leg's parameters do not depend on the other legs'.
    SplitMix64 rng(c.seed * 0x100000001B3ULL + static_cast<std::uint64_t>(i.number().value()) * 0x9E3779B97F4A7C15ULL);
    for (int j = 0; j < 3; ++j) {
      const ActuatorModel& a = *acts[j];
      const bool hip = j == 2;
      char prefix[64];
      std::snprintf(prefix, sizeof prefix, "leg %d %s: ", leg.index, hal::joint_name(static_cast<Joint>(j)));
      if (!(a.counts_per_unit > 0) || !(a.max_speed > 0) || !(a.max_force > 0) || !(a.backlash >= 0)) {
        fail(why, std::string(prefix) + "counts_per_unit, max_speed and max_force must be positive, backlash >= 0");
        return nullptr;
      }
      if (!(lo[j] < hi[j]) || !(a.backlash < 0.25 * (hi[j] - lo[j]))) {
        fail(why, std::string(prefix) + "empty joint range or backlash larger than a quarter of it");
        return nullptr;
      }
      JointParams& jp = p->params_[i.index()][static_cast<std::size_t>(j)];
      jp.max_speed = a.max_speed;
      jp.max_force = a.max_force;
      jp.backlash = a.backlash;
      jp.counts_per_unit = a.counts_per_unit;
      jp.back_drivable = a.back_drivable;
      jp.encoder_at_output = hip;
      jp.range_lo = lo[j];
      jp.range_hi = hi[j];
      jp.dead_band_forward = rng.uniform(c.dead_band);
      jp.dead_band_reverse = rng.uniform(c.dead_band);
      jp.gain_forward = rng.uniform(c.gain_forward);
      jp.gain_reverse = jp.gain_forward * rng.uniform(c.reverse_ratio);
      jp.tau = rng.uniform(c.tau);
      const Range cu = hip ? c.hip_coulomb_unloaded : c.screw_coulomb_unloaded;
      const Range cl = hip ? c.hip_coulomb_loaded : c.screw_coulomb_loaded;
      jp.coulomb = {rng.uniform(cu) * a.max_force, rng.uniform(cl) * a.max_force};
      const double bscale = a.max_force / a.max_speed;
      jp.viscous = {rng.uniform(c.viscous_unloaded) * bscale, rng.uniform(c.viscous_loaded) * bscale};
      jp.support_load = c.support_load[static_cast<std::size_t>(j)];
      const double em = hip ? c.hip_estop_margin : c.screw_estop_margin;
      const double sm = hip ? c.hip_stop_margin : c.screw_stop_margin;
      jp.switch_lo = lo[j];
      jp.switch_hi = hip ? hi[j] : kInf;  // the screws have under-travel switches only
      jp.estop_lo = lo[j] - em;
      jp.estop_hi = (hip || c.screw_over_travel_estop) ? hi[j] + em : kInf;
      jp.stop_lo = lo[j] - sm;
      jp.stop_hi = hi[j] + sm;

      // Power-on state.
      JointState& s = p->legs_[i.index()].joints[static_cast<std::size_t>(j)];
      double q0 = 0.5 * (lo[j] + hi[j]);
      if (c.initial_pose == InitialPose::kRandom) q0 = lo[j] + (hi[j] - lo[j]) * rng.uniform();
      else if (c.initial_pose == InitialPose::kHome) q0 = hip ? hi[j] : lo[j];
      const double gap = (rng.uniform() - 0.5) * a.backlash;  // where in the gap the motor is
      s.q = q0;
      s.x = q0 + gap;
      s.v = 0.0;
      s.phase = rng.uniform();
      s.raw0 = 0;
      s.raw0 = static_cast<std::int64_t>(std::floor((jp.encoder_at_output ? s.q : s.x) * jp.counts_per_unit + s.phase));
    }
    LegState& ls = p->legs_[i.index()];
    ls.noise_state = ~c.seed * 0xD1B54A32D192ED03ULL + static_cast<std::uint64_t>(i.number().value());
    ls.cmd = hal::LegCommands{};  // braked, zero duty
    ls.latched = p->switches_open(i);
  }
  return p;
}

const JointParams& Plant::params(LegSlot leg, Joint j) const noexcept {
  return params_[leg.index()][hal::idx(j)];
}

void Plant::advance(LegSlot leg, hal::Time to) noexcept {
  LegState& ls = legs_[leg.index()];
  if (to <= ls.t) return;
  const hal::Duration dt = config_.physics_step;
  hal::Duration span = to - ls.t;
  const std::int64_t n = span / dt;
  const std::int64_t n_max = config_.max_catch_up / dt;
  for (std::int64_t k = 0; k < std::min(n, n_max); ++k) step(leg, h_);
  if (n > n_max) ls.t = to - (span % dt);  // skipped time: nothing integrated
  else ls.t += n * dt;
}

void Plant::advance_all(hal::Time to) noexcept {
  for (LegSlot s : kLegSlots) advance(s, to);
}

void Plant::sync_time(LegSlot leg, hal::Time t) noexcept {
  legs_[leg.index()].t = t;
}

hal::Time Plant::time(LegSlot leg) const noexcept { return legs_[leg.index()].t; }

void Plant::step(LegSlot leg, double h) noexcept {
  LegState& ls = legs_[leg.index()];
  const bool braked = ls.cmd.brake || ls.latched;
  for (std::size_t j = 0; j < 3; ++j) {
    JointState& s = ls.joints[j];
    if (braked) {
      s.v = 0.0;  // the brake holds the joint
      continue;
    }
    step_joint(params_[leg.index()][j], s, ls.cmd.pwm[j], ls.loaded, h);
  }
  // The latch (Fig. 2.10): set by the line, whatever the controller does.
  if (switches_open(leg) || ls.estop_injected || ls.wire_broken) ls.latched = true;
}

void Plant::step_joint(const JointParams& p, JointState& s, double u, bool is_loaded,
                       double h) const noexcept {
  if (!std::isfinite(u)) u = 0.0;
  u = std::clamp(u, -1.0, 1.0);
  double ue = 0.0;
  if (u > p.dead_band_forward)
    ue = p.gain_forward * (u - p.dead_band_forward) / (1.0 - p.dead_band_forward);
  else if (u < -p.dead_band_reverse)
    ue = p.gain_reverse * (u + p.dead_band_reverse) / (1.0 - p.dead_band_reverse);

  const std::size_t k = is_loaded ? 1 : 0;
  const double Fs = p.max_force, vnl = p.max_speed;
  const double M = p.tau * Fs / vnl;          // effective mass/inertia at the joint
  const double kk = (Fs / vnl + p.viscous[k]) / M;  // velocity decay rate [1/s]
  const double drive = Fs * ue;
  const double load = (is_loaded ? p.support_load : 0.0) + s.external_load;
  const double half = 0.5 * p.backlash;
  constexpr double kEps = 1e-12;

  // Resistance (≥ 0, opposing direction sd) and the back-driving force for motion in sd.
  auto forces = [&](double sd, double& resist, double& backdrive) {
    const bool engaged = p.backlash <= 0.0 || sd * (s.x - s.q) >= half - kEps;
    if (!engaged) {
      resist = config_.backlash_gap_friction * p.coulomb[k];
      backdrive = 0.0;
      return;
    }
    resist = p.coulomb[k];
    backdrive = 0.0;
    if (p.back_drivable) {
      backdrive = load;
    } else if (load != 0.0) {
      // Self-locking: the load only ever resists; fully when the motor works against it.
      resist += (load * sd < 0.0) ? std::abs(load) : config_.self_locking_lowering * std::abs(load);
    }
  };

  double rem = h;
  for (int iter = 0; iter < 3 && rem > 0.0; ++iter) {
    double sd;
    double resist, backdrive;
    if (s.v == 0.0) {
      // At rest: does the drive overcome static friction, and which way?
      forces(+1.0, resist, backdrive);
      if (drive + backdrive - resist > 0.0) {
        sd = +1.0;
      } else {
        forces(-1.0, resist, backdrive);
        if (drive + backdrive + resist < 0.0) sd = -1.0;
        else break;  // stuck for the rest of the step
      }
    } else {
      sd = s.v > 0.0 ? 1.0 : -1.0;
      forces(sd, resist, backdrive);
    }
    const double a = (drive + backdrive - sd * resist) / M;
    const double v_inf = a / kk;
    const double v0 = s.v;
    double t_end = rem;
    bool stops = false;
    if (sd * v_inf < 0.0) {
      // v(t) = v_inf + (v0 − v_inf) e^{−kk t} reaches 0 at t0.
      const double t0 = std::log((v0 - v_inf) / (-v_inf)) / kk;
      if (t0 < rem) {
        t_end = std::max(t0, 0.0);
        stops = true;
      }
    }
    const double e = std::exp(-kk * t_end);
    s.x += v_inf * t_end + (v0 - v_inf) * (1.0 - e) / kk;
    s.v = stops ? 0.0 : v_inf + (v0 - v_inf) * e;
    s.v = std::clamp(s.v, -vnl, vnl);
    rem -= t_end;
    if (!stops) break;
  }
  // Backlash: the joint follows the motor within the gap.
  if (s.x - s.q > half) s.q = s.x - half;
  else if (s.x - s.q < -half) s.q = s.x + half;
  clamp_to_stops(p, s);
}

void Plant::clamp_to_stops(const JointParams& p, JointState& s) const noexcept {
  double shift = 0.0;
  if (s.q > p.stop_hi) shift = p.stop_hi - s.q;
  else if (s.q < p.stop_lo) shift = p.stop_lo - s.q;
  if (shift != 0.0) {
    s.q += shift;
    s.x += shift;
    s.v = 0.0;
  }
}

std::int32_t Plant::count(const JointParams& p, const JointState& s, double jitter) const noexcept {
  if (s.stuck) return s.frozen;
  const double pos = p.encoder_at_output ? s.q : s.x;
  const double cell = pos * p.counts_per_unit + s.phase;
  const auto raw = static_cast<std::int64_t>(std::floor(jitter == 0.0 ? cell : cell + jitter));
  return static_cast<std::int32_t>(raw - s.raw0 + s.offset);
}

bool Plant::switches_open(LegSlot leg) const noexcept {
  const LegState& ls = legs_[leg.index()];
  for (std::size_t j = 0; j < 3; ++j) {
    const JointParams& p = params_[leg.index()][j];
    const double q = ls.joints[j].q;
    if (q <= p.estop_lo || q >= p.estop_hi) return true;
  }
  return false;
}

void Plant::set_commands(LegSlot leg, const hal::LegCommands& c) noexcept {
  LegState& ls = legs_[leg.index()];
  ls.cmd = c;
  for (double& u : ls.cmd.pwm)
    if (!std::isfinite(u)) u = 0.0;
  if (c.estop_reset && !estop_line(leg)) ls.latched = false;
}

const hal::LegCommands& Plant::commands(LegSlot leg) const noexcept { return legs_[leg.index()].cmd; }

hal::LegSensors Plant::sense(LegSlot leg) const noexcept {
  hal::LegSensors out;
  const LegState& ls = legs_[leg.index()];
  const auto& P = params_[leg.index()];
  out.stamp = ls.t;
  for (std::size_t j = 0; j < 3; ++j) out.counts[j] = count(P[j], ls.joints[j]);
  for (std::size_t j = 0; j < 2; ++j) out.screw_under_travel[j] = ls.joints[j].q <= P[j].switch_lo;
  out.hip_under_travel = ls.joints[2].q <= P[2].switch_lo;
  out.hip_over_travel = ls.joints[2].q >= P[2].switch_hi;
  out.estop_line = estop_line(leg);
  out.estop_latched = ls.latched;
  out.foot_contact = ls.loaded;
  return out;
}

hal::LegSensors Plant::read_sensors(LegSlot leg) noexcept {
  hal::LegSensors out = sense(leg);
  LegState& ls = legs_[leg.index()];
  SplitMix64 rng(ls.noise_state);
  if (const double a = config_.encoder_jitter; a > 0.0)
    for (std::size_t j = 0; j < 3; ++j)
      out.counts[j] = count(params_[leg.index()][j], ls.joints[j], a * (2.0 * rng.uniform() - 1.0));
  if (ls.t < ls.bounce_until) out.foot_contact = (rng.next() >> 63) != 0;
  ls.noise_state = rng.state();
  return out;
}

JointTruth Plant::truth(LegSlot leg, Joint j) const noexcept {
  const JointState& s = legs_[leg.index()].joints[hal::idx(j)];
  return {s.q, s.x, s.v};
}

bool Plant::estop_line(LegSlot leg) const noexcept {
  const LegState& ls = legs_[leg.index()];
  return switches_open(leg) || ls.estop_injected || ls.wire_broken;
}
bool Plant::estop_latched(LegSlot leg) const noexcept { return legs_[leg.index()].latched; }
bool Plant::brake_engaged(LegSlot leg) const noexcept {
  return legs_[leg.index()].latched || legs_[leg.index()].cmd.brake;
}

void Plant::set_on_stand() noexcept {
  for (auto& ls : legs_) ls.loaded = false;
}
void Plant::set_loaded(LegSlot leg, bool is_loaded) noexcept {
  LegState& ls = legs_[leg.index()];
  if (is_loaded != ls.loaded && config_.contact_bounce > hal::Duration::zero())
    ls.bounce_until = ls.t + config_.contact_bounce;
  ls.loaded = is_loaded;
}
bool Plant::loaded(LegSlot leg) const noexcept { return legs_[leg.index()].loaded; }
void Plant::set_joint_load(LegSlot leg, Joint j, double force) noexcept {
  if (std::isfinite(force)) legs_[leg.index()].joints[hal::idx(j)].external_load = force;
}

void Plant::inject_encoder_stuck(LegSlot leg, Joint j, bool stuck) noexcept {
  JointState& s = legs_[leg.index()].joints[hal::idx(j)];
  const JointParams& p = params_[leg.index()][hal::idx(j)];
  if (stuck && !s.stuck) {
    s.frozen = count(p, s);
    s.stuck = true;
  } else if (!stuck && s.stuck) {
    s.stuck = false;
    s.offset = 0;
    s.offset = static_cast<std::int64_t>(s.frozen) - count(p, s);  // resume from the frozen count
  }
}
void Plant::inject_estop_pressed(LegSlot leg, bool pressed) noexcept {
  legs_[leg.index()].estop_injected = pressed;
  if (pressed) legs_[leg.index()].latched = true;
}
void Plant::inject_estop_wire_broken(LegSlot leg, bool broken) noexcept {
  legs_[leg.index()].wire_broken = broken;
  if (broken) legs_[leg.index()].latched = true;
}
void Plant::clear_faults(LegSlot leg) noexcept {
  for (int j = 0; j < 3; ++j) inject_encoder_stuck(leg, static_cast<Joint>(j), false);
  inject_estop_pressed(leg, false);
  inject_estop_wire_broken(leg, false);
}

void Plant::operator_move(LegSlot leg, Joint j, double position) noexcept {
  if (!std::isfinite(position)) return;
  JointState& s = legs_[leg.index()].joints[hal::idx(j)];
  const double d = position - s.q;
  s.q += d;
  s.x += d;
  s.v = 0.0;
  clamp_to_stops(params_[leg.index()][hal::idx(j)], s);
}

// ------------------------------------------------------------------------ PlantLegHardware

PlantLegHardware::PlantLegHardware(Plant& plant, LegSlot leg) noexcept : plant_(&plant), leg_(leg) {
  std::snprintf(name_.data(), name_.size(), "plant leg slot %d", leg.value());
}

hal::CallbackReturn PlantLegHardware::on_configure(hal::Reason&) noexcept {
  brake();
  return hal::CallbackReturn::kOk;
}

hal::CallbackReturn PlantLegHardware::on_activate(hal::Reason& why) noexcept {
  if (plant_->estop_line(leg_)) {
    why.set("E-stop line active (a switch pressed or its wire broken): release it first");
    return hal::CallbackReturn::kFailure;
  }
  brake();
  resync_ = true;  // the plant idled while inactive: do not integrate the gap
  return hal::CallbackReturn::kOk;
}

hal::CallbackReturn PlantLegHardware::on_deactivate(hal::Reason&) noexcept {
  brake();
  return hal::CallbackReturn::kOk;
}

hal::CallbackReturn PlantLegHardware::on_error(hal::LifecycleState, const hal::Reason&,
                                               hal::Reason&) noexcept {
  brake();
  return hal::CallbackReturn::kOk;
}

hal::ReturnType PlantLegHardware::read(hal::Time time, hal::Duration, hal::LegSensors& sensors,
                                       hal::Reason&) noexcept {
  if (resync_) {
    plant_->sync_time(leg_, time);
    resync_ = false;
  } else {
    plant_->advance(leg_, time);
  }
  sensors = plant_->read_sensors(leg_);
  return hal::ReturnType::kOk;
}

hal::ReturnType PlantLegHardware::write(hal::Time time, hal::Duration,
                                        const hal::LegCommands& commands,
                                        hal::Reason& why) noexcept {
  for (int j = 0; j < hal::kNumJoints; ++j)
    if (!std::isfinite(commands.pwm[static_cast<std::size_t>(j)])) {
      why.set(j == 0 ? "non-finite PWM duty on L1" : j == 1 ? "non-finite PWM duty on L2"
                                                            : "non-finite PWM duty on hip");
      return hal::ReturnType::kError;
    }
  if (resync_) {
    plant_->sync_time(leg_, time);
    resync_ = false;
  } else {
    plant_->advance(leg_, time);
  }
  plant_->set_commands(leg_, commands);
  return hal::ReturnType::kOk;
}

void PlantLegHardware::brake() noexcept {
  hal::LegCommands c;
  c.brake = true;
  plant_->set_commands(leg_, c);
}

PlantConfig scale_drive_spread(const PlantConfig& c, double f) {
  if (f == 1.0) return c;
  PlantConfig out = c;
  const auto scale = [f](Range r) {
    const double mid = 0.5 * (r.lo + r.hi), half = 0.5 * (r.hi - r.lo);
    return Range{mid - f * half, mid + f * half};
  };
  for (Range* r : {&out.dead_band, &out.gain_forward, &out.reverse_ratio, &out.tau, &out.screw_coulomb_unloaded,
                   &out.screw_coulomb_loaded, &out.hip_coulomb_unloaded, &out.hip_coulomb_loaded,
                   &out.viscous_unloaded, &out.viscous_loaded})
    *r = scale(*r);
  out.gain_forward.hi = std::min(out.gain_forward.hi, 1.0);
  out.reverse_ratio.hi = std::min(out.reverse_ratio.hi, 1.0);
  const auto above = [](Range& loaded, const Range& unloaded) { loaded.lo = std::max(loaded.lo, unloaded.hi); };
  above(out.screw_coulomb_loaded, out.screw_coulomb_unloaded);
  above(out.hip_coulomb_loaded, out.hip_coulomb_unloaded);
  above(out.viscous_loaded, out.viscous_unloaded);
  return out;
}

namespace {
control::FeedforwardBranch sweep_branch(const JointParams& p, int dir, bool loaded) {
  control::FeedforwardBranch b;
  const double d0 = p.breakaway_duty(dir, loaded);
  b.n = 1;
  b.duty[0] = d0;
  b.speed[0] = 0.0;
  for (int k = 1; k <= 4; ++k) {
    const double d = d0 + (1.0 - d0) * k / 4.0;
    const double v = std::fabs(p.steady_speed(dir * d, loaded));
    if (d > b.duty[b.n - 1] && v > b.speed[b.n - 1]) {
      b.duty[b.n] = d;
      b.speed[b.n] = v;
      ++b.n;
    }
  }
  return b;
}
}  // namespace

control::LegFeedforward ideal_feedforward(const Plant& plant, LegSlot slot, bool loaded) {
  control::LegFeedforward ff;
  for (int j = 0; j < 3; ++j) {
    const JointParams& p = plant.params(slot, static_cast<hal::Joint>(j));
    ff.joint[static_cast<std::size_t>(j)].forward = sweep_branch(p, +1, loaded);
    ff.joint[static_cast<std::size_t>(j)].reverse = sweep_branch(p, -1, loaded);
  }
  return ff;
}

}  // namespace hexplorer::plant
