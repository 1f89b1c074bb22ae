// Recording calibration logs from a simulated robot (include/hexplorer/calib/record.hpp).
#include "hexplorer/calib/record.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include "hexplorer/plant/plant.hpp"
#include "hexplorer/kinematics/forward_kinematics.hpp"

namespace hexplorer::calib {

OpenLoopProgram default_open_loop_program(control::Joint joint) {
  OpenLoopProgram p;
  p.levels = {0.04, 0.08, 0.12, 0.16, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  p.distance = joint == control::Joint::kTheta3 ? 0.25 : 0.010;
  p.timeout = 2.0;
  return p;
}

OpenLoopRun::OpenLoopRun(OpenLoopProgram program, double counts_per_unit, int leg, control::Joint joint)
    : program_(std::move(program)), cpu_(counts_per_unit), leg_(leg), joint_(joint) {
  plan_.push_back({Stage::kHold, 0.0, 0.0, program_.pause, false});
  for (double u : program_.levels) {
    plan_.push_back({Stage::kRun, u, program_.distance, program_.timeout, false});
    plan_.push_back({Stage::kHold, 0.0, 0.0, program_.pause, false});
    plan_.push_back({Stage::kRun, -u, program_.distance, program_.timeout, false});
    plan_.push_back({Stage::kHold, 0.0, 0.0, program_.pause, true});
  }
}

void OpenLoopRun::start(double t, double x) {
  seg_ = plan_[next_++];
  seg_t0_ = t;
  seg_x0_ = x;
  in_segment_ = true;
}

double OpenLoopRun::step(double t, std::int64_t count) {
  if (done_) return 0.0;
  const double x = static_cast<double>(count) / cpu_;
  if (!have_start_) {
    x_mid_ = x;
    have_start_ = true;
  }
  // Close the segment the previous ticks were in when its end condition holds now.
  const double eps = 1e-9;
  if (in_segment_) {
    const double elapsed = t - seg_t0_;
    const bool over = seg_.stage == Stage::kHold ? elapsed + eps >= seg_.duration
                                                 : elapsed + eps >= seg_.duration ||
                                                       std::abs(x - seg_x0_) >= seg_.distance;
    if (over) {
      in_segment_ = false;
      if (seg_.recentre_check && std::abs(x - x_mid_) > program_.recentre_after * program_.distance) {
        // Back toward the start, then a pause: insert both before the next planned segment.
        const double dir = x > x_mid_ ? -1.0 : 1.0;
        plan_.insert(plan_.begin() + static_cast<std::ptrdiff_t>(next_),
                     {{Stage::kRun, program_.recentre_duty * dir, std::abs(x - x_mid_), 5.0, false},
                      {Stage::kHold, 0.0, 0.0, program_.pause, false}});
      }
    }
  }
  if (!in_segment_) {
    if (next_ >= plan_.size()) {
      done_ = true;
      return 0.0;
    }
    start(t, x);
  }
  const double duty = seg_.stage == Stage::kRun ? seg_.duty : 0.0;
  JointRunSample s;
  s.t = t;
  s.leg = leg_;
  s.joint = joint_;
  s.pwm = duty;
  s.count = count;
  s.line = static_cast<int>(samples_.size()) + 2;  // the CSV line it will be written on
  samples_.push_back(s);
  return duty;
}

std::vector<JointRunSample> record_open_loop(plant::Plant& plant, LegSlot slot, control::Joint joint,
                                             const OpenLoopProgram& program) {
  const auto j = static_cast<std::size_t>(joint);
  const auto hj = static_cast<hal::Joint>(static_cast<int>(joint));
  OpenLoopRun run(program, plant.params(slot, hj).counts_per_unit, slot.number().value(), joint);
  const auto tick = std::chrono::duration_cast<hal::Duration>(std::chrono::duration<double>(program.dt));
  hal::Time t = plant.time(slot);
  const hal::Time t0 = t;
  // Bounded: the plan's segments all end by their timeouts.
  while (!run.done()) {
    plant.advance(slot, t);
    const hal::LegSensors s = plant.sense(slot);
    hal::LegCommands c;
    c.brake = false;
    c.estop_reset = true;
    c.pwm[j] = run.step(std::chrono::duration<double>(t - t0).count(), s.counts[j]);
    plant.set_commands(slot, c);
    t += tick;
  }
  plant.advance(slot, t);
  hal::LegCommands rest;
  rest.estop_reset = true;
  plant.set_commands(slot, rest);
  return run.samples();
}

std::vector<GeometrySample> record_geometry_run(const LegModel& believed, const LegModel& truth, int leg_no,
                                                std::mt19937_64& rng, const GeometryRunSpec& spec) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, spec.noise > 0 ? spec.noise : 1.0);
  const LegGeometry& gt = truth.geometry;
  const LegGeometry& gb = believed.geometry;
  const double cpu[3] = {believed.screw1.counts_per_unit, believed.screw2.counts_per_unit,
                         believed.hip.counts_per_unit};
  // Homing references: the switch each joint's count is zeroed at, true and believed.
  const double zero_true[3] = {gt.L1_min, gt.L2_min, gt.theta3_max};
  const double zero_read[3] = {gb.L1_min, gb.L2_min, gb.theta3_max};
  std::vector<GeometrySample> out;
  NaturalCoords x;
  const int max_draws = 100 * spec.samples + 1000;
  for (int draw = 0; static_cast<int>(out.size()) < spec.samples && draw < max_draws; ++draw) {
    const bool home = spec.include_home && out.empty() && draw == 0;
    const double q[3] = {
        home ? zero_true[0] : gt.L1_min + (gt.L1_max - gt.L1_min) * u(rng),
        home ? zero_true[1]
        : spec.move_L2 ? gt.L2_min + (gt.L2_max - gt.L2_min) * u(rng)
                       : 0.5 * (gt.L2_min + gt.L2_max),
        home ? zero_true[2]
        : spec.move_hip ? gt.theta3_min + (gt.theta3_max - gt.theta3_min) * u(rng)
                        : 0.5 * (gt.theta3_min + gt.theta3_max)};
    if (!assemble(gt, q[0], q[1], x)) continue;
    LegKinematicState st;
    st.natural = x;
    st.valid = true;
    if (!forward_kinematics(gt, JointCoords{q[0], q[1], q[2]}, st).converged()) continue;
    GeometrySample s;
    s.t = spec.dt * static_cast<double>(out.size());
    s.leg = leg_no;
    double r[3];
    for (int j = 0; j < 3; ++j) r[j] = zero_read[j] + std::round((q[j] - zero_true[j]) * cpu[j]) / cpu[j];
    s.L1 = r[0];
    s.L2 = r[1];
    s.theta3 = r[2];
    s.p_LegFoot = st.p_LegFoot;
    if (spec.noise > 0) s.p_LegFoot += Eigen::Vector3d(n(rng), n(rng), n(rng));
    if (u(rng) < spec.outlier_fraction) {
      Eigen::Vector3d d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      s.p_LegFoot += d.normalized() * (spec.outlier_min + (spec.outlier_max - spec.outlier_min) * u(rng));
    }
    s.line = static_cast<int>(out.size()) + 2;
    out.push_back(s);
  }
  return out;
}

std::optional<LegModel> perturb_leg(const LegModel& nominal, std::mt19937_64& rng, const Perturbation& p,
                                    GeometryParams* delta) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double cpu[3] = {nominal.screw1.counts_per_unit, nominal.screw2.counts_per_unit, nominal.hip.counts_per_unit};
  for (int attempt = 0; attempt < 100; ++attempt) {
    GeometryParams d{};
    for (int i = 0; i < 7; ++i) d[static_cast<std::size_t>(i)] = p.max_length * u(rng);
    for (int j = 0; j < 3; ++j) d[static_cast<std::size_t>(7 + j)] = p.max_counts[static_cast<std::size_t>(j)] * u(rng) / cpu[j];
    GeometryParams full = geometry_params_of(nominal);
    for (std::size_t i = 0; i < full.size(); ++i) full[i] += d[i];
    LegModel truth = nominal;
    if (!apply_geometry_params(full, truth)) continue;
    if (delta) *delta = d;
    return truth;
  }
  return std::nullopt;
}

}  // namespace hexplorer::calib
