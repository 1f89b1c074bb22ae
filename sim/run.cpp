#include "hexplorer/sim/run.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "hexplorer/gait/duty_factor.hpp"
#include "hexplorer/gait/five_leg_phase.hpp"
#include "hexplorer/sim/gait_plots.hpp"

namespace hexplorer::sim {

void CommandScaling::add(double t, double scale) {
  if (!(scale < 1.0)) return;
  if (ticks++ == 0) first_t = t, first_scale = scale;
  min_scale = std::min(min_scale, scale);
}

std::unique_ptr<Run> Run::make(const std::vector<Backend>& backends, const RobotModel& robot, const RunOptions& o,
                               bool keep_rows, std::string* why) {
  const Backend* b = find_backend(backends, o.backend, why);
  if (!b) return nullptr;
  SimulationOptions options;
  if (!simulation_options(*b, o, options, why)) return nullptr;
  std::unique_ptr<Simulation> s = b->make(robot, options, why);
  if (!s) return nullptr;
  return std::unique_ptr<Run>(new Run(std::move(s), o, options.gait, keep_rows));
}

Run::Run(std::unique_ptr<Simulation> s, const RunOptions& o, const gait::GaitConfig& gait, bool keep_rows)
    : s_(std::move(s)),
      o_(o),
      gait_(gait),
      row_sink_([this](const TelemetryRow& r) { sink(r); }),
      keep_rows_(keep_rows),
      every_(kControlRateHz / o.telemetry_rate),
      beta_min_(s_->gait_models().brain.beta_min),
      u_max_(s_->gait_models().brain.u_max) {}

// The telemetry on the ticks that are multiples of `every_` (bring-up rows included); the
// walk's rows from t = 0 on, the first of them the metrics' reference.
void Run::sink(const TelemetryRow& r) {
  if (hooks_.telemetry && (every_ == 1 || std::llround(r.t * kControlRateHz) % every_ == 0)) hooks_.telemetry(r);
  if (r.t < -1e-9) return;  // the bring-up: not part of the walk
  walk_started_ = true;
  metrics_.add(r);
  if (keep_rows_) rows_.push_back(r);
  if (hooks_.walk) hooks_.walk(r);
}

bool Run::bring_up() {
  if (brought_up_) return s_->walking();
  brought_up_ = true;
  s_->bring_up(row_sink_);
  if (!walk_started_) sink(s_->last_row());
  return s_->walking();
}

void Run::gait_tick(const gait::BodyInputs& command) {
  bring_up();
  const double t = s_->time();
  const bool walking = !s_->halt().halted;  // a halted brain broadcasts no more commands
  s_->gait_tick(command, row_sink_);
  if (walking) (s_->last_row().legs_active == 5 ? five_leg_scaling_ : scaling_).add(t, s_->gait_state().input_scale);
}

void Run::run(const CommandSchedule& schedule, double t_end, int cycles) {
  bring_up();
  while (s_->time() + 1e-9 < t_end) {
    if (hooks_.stop && hooks_.stop()) break;
    if (s_->halt().halted) {
      // The nodes keep running braked after a halt: show it for after_halt.
      // (Bullet: also after a fall, the robot lying where it fell.)
      if (!s_->runs_after_halt() || s_->time() + 1e-9 >= s_->halt().time + o_.after_halt) break;
    } else if (cycles > 0 && s_->phi() - s_->start_phi() >= cycles) {
      break;
    }
    gait_tick(schedule.at(s_->time()));
    if (hooks_.on_tick) hooks_.on_tick();
  }
}

double Run::speed_limit() const { return gait::support_speed_limit(u_max_, beta_min_); }

double Run::five_leg_speed_limit() const { return gait::support_speed_limit(u_max_, gait::kFiveLegDutyFactorFloor); }

std::string Run::report_fields(const Interruption& i) const {
  std::string extra = fmt::format(
      R"({{"backend":{},"margin":{},"foothold":{},"cwv_scale":{},"step_height":{},"transfer":"{}","signed_period":{})",
      json_string(o_.backend), json_string(o_.margin), json_string(o_.foothold), json_number(o_.cwv_scale),
      json_number(gait_.step_height), gait_.transfer.shape == gait::TransferShape::kStages ? "stages" : "overlapped",
      o_.signed_period ? "true" : "false");
  for (const ReportField& f : s_->report_fields()) extra += fmt::format(R"(,"{}":{})", f.key, f.json);
  extra += fmt::format(R"(,"telemetry_rate_hz":{})", o_.telemetry_rate);
  extra += fmt::format(R"(,"interrupted":{},"interrupted_at":{},"interrupted_by":{})", i.interrupted ? "true" : "false",
                       i.interrupted ? json_number(i.at) : "null", i.interrupted ? json_string(i.by) : "null");
  const auto scaled = [](const CommandScaling& c, double beta_min, double limit, const std::string& more) {
    return fmt::format(R"({{"ticks":{},"first_t":{},"first_scale":{},"min_scale":{},"beta_min":{},"speed_limit_mps":{}{}}})",
                       c.ticks, json_number(c.first_t), json_number(c.first_scale), json_number(c.min_scale),
                       json_number(beta_min), json_number(limit), more);
  };
  const std::string five = scaled(five_leg_scaling_, gait::kFiveLegDutyFactorFloor, five_leg_speed_limit(), "");
  extra += R"(,"command_scaled":)" + scaled(scaling_, beta_min_, speed_limit(), R"(,"five_legs":)" + five);
  return extra + "}";
}

std::string Run::report_json(const Interruption& interruption) const {
  const Halt& h = s_->halt();
  return sim::report_json(metrics(), s_->fell(), h.halted, h.time, h.reason, h.leg, report_fields(interruption));
}

bool Run::write_report(const std::string& path, const Interruption& interruption, std::string* why) const {
  const Halt& h = s_->halt();
  return sim::write_report(path, metrics(), s_->fell(), h.halted, h.time, h.reason, h.leg, report_fields(interruption),
                           why);
}

bool Run::write_plots(const std::string& dir, std::string* why) const {
  const std::string title = fmt::format("{} backend, margin {}, foothold {}", o_.backend, o_.margin, o_.foothold);
  return write_gait_plots(dir, rows_, s_->robot(), title, why);
}

}  // namespace hexplorer::sim
