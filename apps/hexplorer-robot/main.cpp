// hexplorer-robot: the brain as the robot binary.  The brain node (control/brain_node.hpp)
// on a SocketCAN interface, talking to six leg boards (or hexplorer-legnode) in frames of
// can/hexplorer.dbc: homes the legs one at a time, stands, walks the supervisory input of a
// commands file, constants, standard input (--stdin: "vx vz wy [heave]" a line, "quit")
// or a Linux joystick (--joystick /dev/input/jsN) for --duration (live input: until
// "quit", the end of standard input, or Ctrl-C), then halts them safely and reports.
//
// Real-time loop: mlockall and SCHED_FIFO when permitted (--no-rt: neither), 100 Hz on
// absolute CLOCK_MONOTONIC deadlines; the period jitter (p50/p99/max) is printed on exit
// and written to --report.  --record FILE.log writes the bus traffic as a candump log
// (its own socket and thread, outside the loop).  A bus-off reported by the controller
// halts the robot with that reason.
//
// --time-scale K (tests only) runs the robot's clock K times faster than the wall clock
// during the bring-up, with the loop period shortened to match, so that ≈ 2 min of homing
// fits in a test; from READY on (all legs at the start pose) the robot runs in real time,
// and the jitter report covers that part.  hexplorer-legnode must be given the same K (it
// returns to real time once its six legs are ready).  --ready-fd N (tests) says "ready" on
// descriptor N once the robot is on the bus (ready_fd.hpp), so a test never sleeps for it.
//
// A SIGINT or SIGTERM halts the legs safely (the halt sent three times), closes the
// recording in whole lines and the report saying "interrupted": true, and exits with 130 or
// 143; a second signal ends the process at once and removes the files being written
// (cli::StopSignals).  Every output is written whole or not at all (cli::OutputFile); every
// number is checked against its range before anything starts (cli::finite_in, integer_in);
// --check stops there, before the bus.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include "hexplorer/sim/command_schedule.hpp"
#include "hexplorer/control/brain_node.hpp"
#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/gait/five_leg_models.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/can/socketcan_transport.hpp"
#include "hexplorer/cli/options.hpp"
#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/sim/command_limits.hpp"
#include "hexplorer/sim/live_input.hpp"
#include "ready_fd.hpp"
#include "realtime_loop.hpp"

using namespace hexplorer;

namespace {

int fail(const std::string& why) {
  std::fprintf(stderr, "hexplorer-robot: %s\n", why.c_str());
  return 2;
}

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

struct ModeEvent {
  double t;
  control::BrainMode mode;
};

}  // namespace

int main(int argc, char** argv) {
  using cli::finite_in;
  using cli::integer_in;
  cli::StopSignals::install();
  CLI::App app{"Hexplorer robot: the brain over SocketCAN"};
  std::string iface, commands_path, record_path, report_path, model_path = HEXPLORER_DEFAULT_MODEL;
  std::string on_leg_fault_spec = "walk-on";
  double vx = 0.0, vz = 0.0, wy = 0.0, heave = 0.0, duration = 0.0, bring_up_timeout = 400.0;
  double u_max = 0.025, time_scale = 1.0;
  int priority = 80;
  bool no_rt = false, quiet = false, check = false;
  app.add_option("--can", iface, "CAN interface (can0, vcan0)")->required();
  app.add_option("--commands", commands_path, "commands CSV (t,vx,vz,wy[,heave]; t from the start of the walk)")
      ->check(CLI::ExistingFile);
  std::string joystick_path;
  bool use_stdin = false;
  auto* stdin_opt = app.add_flag("--stdin", use_stdin, "live input from standard input: \"vx vz wy [heave]\" a line, \"quit\"");
  auto* js_opt = app.add_option("--joystick", joystick_path, "live input from a Linux joystick (/dev/input/jsN)");
  stdin_opt->excludes(js_opt);
  app.add_option("--vx", vx, "constant body velocity along x_B [m/s] (without --commands)")
      ->check(finite_in(-sim::kMaxCommandSpeed, sim::kMaxCommandSpeed, "m/s"));
  app.add_option("--vz", vz, "constant body velocity along z_B [m/s]")
      ->check(finite_in(-sim::kMaxCommandSpeed, sim::kMaxCommandSpeed, "m/s"));
  app.add_option("--wy", wy, "constant yaw rate [rad/s]")
      ->check(finite_in(-sim::kMaxCommandYawRate, sim::kMaxCommandYawRate, "rad/s"));
  app.add_option("--heave", heave, "constant body heave [m]")
      ->check(finite_in(-sim::kMaxCommandHeave, sim::kMaxCommandHeave, "m"));
  app.add_option("--duration", duration, "walking time, then a safe halt [s] (default: the commands' last row)")
      ->check(finite_in(0.01, sim::kMaxRunTime, "s"));
  app.add_option("--bring-up-timeout", bring_up_timeout, "give up when not walking after this long [s]")
      ->check(finite_in(1.0, 3600.0, "s"))->capture_default_str();
  app.add_option("--record", record_path, "write the bus traffic as a candump log (a file, a FIFO, a device, or -)");
  app.add_option("--report", report_path, "report JSON output (a file, a FIFO, a device, or -)");
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--u-max", u_max, "transfer-foot speed U_max of the gait [m/s] (the leg boards must agree)")
      ->check(finite_in(1e-3, sim::kMaxTransferSpeed, "m/s"))->capture_default_str();
  app.add_option("--on-leg-fault", on_leg_fault_spec,
                 "a fault that leaves the leg able to lift (a dead hip encoder) parks the leg and walks on five "
                 "legs (walk-on) or halts (halt); every other fault halts")
      ->check(CLI::IsMember({"halt", "walk-on"}))->capture_default_str();
  app.add_option("--time-scale", time_scale, "tests: the bring-up runs K times faster (legnode the same)")
      ->check(finite_in(1.0, 20.0))->capture_default_str();
  app.add_option("--priority", priority, "SCHED_FIFO priority")->check(integer_in(1, 99))->capture_default_str();
  app.add_flag("--no-rt", no_rt, "neither mlockall nor SCHED_FIFO");
  app.add_flag("--quiet", quiet, "no progress output");
  app.add_flag("--check", check, "check the options, the model, the commands file and the output paths, then exit "
                                 "(0) before the bus");
  int ready_fd = -1;
  app.add_option("--ready-fd", ready_fd, "tests: write \"ready\" to this open descriptor once on the bus, then close it")
      ->check(integer_in(3, 1023));
  if (const int status = cli::parse_command_line(app, argc, argv, "hexplorer-robot"); status >= 0) return status;
  if (std::string why_fd; ready_fd >= 0 && !apps::check_ready_fd(ready_fd, why_fd)) return fail(why_fd);
  const bool live = use_stdin || !joystick_path.empty();
  if (live && !commands_path.empty()) return fail("--commands and live input (--stdin, --joystick) exclude each other");
  for (const auto& [path, option] : {std::pair{&record_path, "--record"}, std::pair{&report_path, "--report"}})
    if (std::string why_out; !path->empty() && !cli::check_output_path(*path, option, &why_out)) return fail(why_out);
  if (!record_path.empty() && record_path == report_path) return fail("--record and --report name the same file");

  // ---------------------------------------------------------------- set-up (not real-time)
  sim::CommandSchedule schedule = sim::CommandSchedule::constant(gait::BodyInputs{vx, vz, wy, heave});
  std::string why;
  if (!commands_path.empty() && !sim::CommandSchedule::load_csv(commands_path, schedule, &why)) return fail(why);
  if (duration <= 0.0 && !live) duration = schedule.last_time();
  if (duration <= 0.0 && !live) return fail("give --duration S, or --commands FILE (the walk ends at its last row)");
  int joystick_fd = -1;
  if (!joystick_path.empty()) {
    joystick_fd = ::open(joystick_path.c_str(), O_RDONLY | O_CLOEXEC);
    if (joystick_fd < 0) return fail(joystick_path + ": cannot open: " + std::strerror(errno));
  }

  description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) return fail(loaded.error.message());
  RobotModel robot = *loaded.model;
  robot.u_max = u_max;
  gait::GaitModels gait;
  if (!gait::make_gait_models(robot, gait::GaitConfig{}, gait, &why)) return fail(why);
  if (check) {
    if (joystick_fd >= 0) ::close(joystick_fd);
    if (!quiet) std::printf("hexplorer-robot: the options, the model and the outputs are good\n");
    return 0;
  }
  control::BrainNodeModel model;
  model.brain = gait.brain;
  if (!control::parse_leg_fault_policy(on_leg_fault_spec, model.config.on_leg_fault))
    return fail("--on-leg-fault wants halt or walk-on (got '" + on_leg_fault_spec + "')");
  if (model.config.on_leg_fault == control::LegFaultPolicy::kWalkOn) {
    std::array<gait::FiveLegPlan, 6> plans{};
    const gait::FiveLegConfig five;
    if (!gait::make_five_leg_plans(robot, gait, five, plans, &why)) return fail(why);
    control::set_brain_five_leg(plans, five, model);
  }
  model.legs = control::brain_leg_frames(gait.legs, gait.r_max);
  control::BrainNodeState brain;
  control::brain_node_reset(model, brain);

  auto opened = can::SocketCanTransport::open(iface, can::kBrainOnly);
  if (!opened.ok()) return fail(opened.error);
  can::SocketCanTransport& tx = *opened.transport;

  // The recorder: its own socket sees every frame on the bus, the brain's included.
  std::atomic<bool> stop_recording{false};
  std::thread recorder;
  can::RecordResult recorded;
  cli::OutputFile record_out;  // whole lines or nothing: the library's writer streams to its temporary
  std::ofstream record_file;
  std::optional<can::SocketCanBus> record_bus;
  std::optional<can::CandumpWriter> record_writer;
  if (!record_path.empty()) {
    if (!record_out.open(record_path, "--record", &why, false)) return fail(why);
    record_file.open(record_out.writing_path(), std::ios::trunc);
    if (!record_file) return fail(record_path + ": cannot open for writing");
    can::SocketCanOptions ro;
    ro.receive_buffer_bytes = 1 << 20;
    auto rb = can::SocketCanBus::open(iface, ro);
    if (!rb.ok()) return fail(rb.error);
    record_bus.emplace(std::move(*rb.bus));
    record_writer.emplace(record_file);
    recorder = std::thread([&] {  // created before SCHED_FIFO: it stays SCHED_OTHER
      can::RecordOptions o;
      o.duration = std::chrono::hours(24 * 365);
      o.stop = &stop_recording;
      recorded = can::record_candump(*record_bus, *record_writer, o);
    });
  }

  // Live input: a reader thread (SCHED_OTHER: created before the loop's SCHED_FIFO).
  sim::InputMailbox mailbox;
  std::atomic<bool> stop_input{false}, input_done{false};
  std::thread input_reader;
  if (use_stdin)
    input_reader = std::thread([&] { sim::run_line_reader(0, "stdin", mailbox, stop_input, input_done, stderr, "hexplorer-robot"); });
  else if (joystick_fd >= 0)
    input_reader = std::thread([&] { sim::run_joystick_reader(joystick_fd, sim::JoystickMap{}, mailbox, stop_input); });

  const apps::RealtimeSetup rt = no_rt ? apps::RealtimeSetup{} : apps::enter_realtime(priority);
  if (!quiet && !no_rt && !rt.notes.empty()) std::fprintf(stderr, "hexplorer-robot: running without %s\n", rt.notes.c_str());

  const double period_s = model.config.control_dt;
  const auto period_wall_ns = static_cast<std::int64_t>(std::llround(period_s * 1e9 / time_scale));
  const double max_run = bring_up_timeout + (duration > 0.0 ? duration : 3600.0) + 2.0;  // samples kept
  apps::PeriodicLoop loop(period_wall_ns, static_cast<std::size_t>(max_run / period_s) + 16);
  std::array<ModeEvent, 16> events{};
  std::size_t n_events = 0;
  control::BrainMode last_mode = brain.mode;

  // ---------------------------------------------------------------- the loop (real-time)
  std::int64_t wall_base = apps::monotonic_ns(), robot_base = 0;
  double scale = time_scale;
  auto robot_time = [&] {
    return hal::Time(hal::Duration(
        robot_base + static_cast<std::int64_t>(std::llround(static_cast<double>(apps::monotonic_ns() - wall_base) * scale))));
  };
  double t_walk0 = -1.0, phi0 = 0.0, t_end = -1.0;
  gait::BodyInputs live_input{};
  bool walk_completed = false, bus_off = false, timed_out = false, interrupted = false;
  char bus_reason[256] = "";
  control::brain_node_request_home(brain);
  control::brain_node_request_walk(brain);
  apps::notify_ready(ready_fd);  // on the bus: the transport's and the recorder's sockets are bound
  loop.start();
  for (;;) {
    loop.wait();
    const hal::Time now = robot_time();
    const double t = hal::to_seconds(now);
    gait::BodyInputs input{};
    if (live) mailbox.read(live_input);  // the latest command (kept when none is new)
    if (t_walk0 >= 0.0 && !brain.halt.halted) input = live ? live_input : schedule.at(t - t_walk0);
    control::brain_node_update(model, brain, now, input, tx);

    if (brain.mode != last_mode) {
      if (n_events < events.size()) events[n_events++] = ModeEvent{t, brain.mode};
      last_mode = brain.mode;
      if (scale != 1.0 && (brain.mode == control::BrainMode::kReady || brain.mode == control::BrainMode::kWalking ||
                           brain.mode == control::BrainMode::kHalted)) {  // real time from here on
        robot_base = robot_time().time_since_epoch().count();
        wall_base = apps::monotonic_ns();
        scale = 1.0;
        loop.set_period(static_cast<std::int64_t>(std::llround(period_s * 1e9)));
        loop.reset_statistics();
      }
      if (brain.mode == control::BrainMode::kWalking) {
        t_walk0 = t;
        phi0 = brain.gait.phi;
      }
    }
    if (!bus_off && tx.bus_state() == can::BusState::kBusOff) {  // the controller gave up: halt, say why
      bus_off = true;
      can::describe(tx.last_bus_error(), bus_reason, sizeof bus_reason);
      control::detail_brain::halt(brain, tx, 0, control::FaultReason::kHardware);
    }
    if (t_end < 0.0) {
      // the walk ends after --duration, or (live input without one) on "quit" / end of stdin
      const bool walked = t_walk0 >= 0.0 && (duration > 0.0 ? t - t_walk0 >= duration
                                                               : input_done.load(std::memory_order_relaxed));
      timed_out = t_walk0 < 0.0 && t > bring_up_timeout;
      interrupted = cli::StopSignals::requested();
      if (walked && brain.mode == control::BrainMode::kWalking) walk_completed = true;
      if (walked || timed_out || interrupted) {
        control::detail_brain::halt(brain, tx, 0, control::FaultReason::kNone);  // the end of the walk
      }
      if (brain.mode == control::BrainMode::kHalted) t_end = t;
    } else {
      // A signal during the last halt resends restarts them: the halt goes out three times
      // after it, and a second signal finds the outputs still being written.
      if (!interrupted && cli::StopSignals::requested()) {
        interrupted = true;
        t_end = t;
      }
      if (t - t_end >= 0.3) break;  // the halt went out three times (halt_resend 0.1 s)
    }
  }
  const double t_stop = hal::to_seconds(robot_time());
  const apps::JitterReport jitter = loop.report();
  stop_input = true;
  if (input_reader.joinable()) input_reader.join();
  if (joystick_fd >= 0) ::close(joystick_fd);

  // ---------------------------------------------------------------- report (not real-time)
  if (recorder.joinable()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the last frames reach the recorder
    stop_recording = true;
    recorder.join();
    record_file.close();
    // a recording that failed is not whole: its temporary is removed (the report says so)
    if (!recorded.ok()) record_out.abandon();
    else if (!record_file) recorded.error = record_path + ": cannot write the recording";
    else if (!record_out.commit(&why)) recorded.error = why;
    if (!recorded.error.empty()) record_out.abandon();
  }
  interrupted = cli::StopSignals::requested();  // a signal during the last halt resends counts too
  if (interrupted)
    std::fprintf(stderr, "hexplorer-robot: %s at t = %.2f s: the legs were halted; closing the outputs (a second "
                 "signal removes them and ends at once)\n", signal_name(cli::StopSignals::signal()), t_stop);
  const bool fault_halt = brain.halt.halted && brain.halt.reason != control::FaultReason::kNone;
  const double walking_time = t_walk0 >= 0.0 ? t_end - t_walk0 : 0.0;
  std::string halt_text = walk_completed ? "end of the walk"
                          : bus_off      ? std::string("bus-off: ") + bus_reason
                          : fault_halt   ? std::string(control::to_string(brain.halt.reason))
                          : timed_out    ? "not walking after the bring-up timeout"
                          : interrupted  ? "interrupted"
                                         : "halted";
  // With an output on standard output, the summary goes to stderr.
  std::FILE* summary = record_path == "-" || report_path == "-" ? stderr : stdout;
  if (!quiet) {
    for (std::size_t i = 0; i < n_events; ++i)
      std::fprintf(summary, "t %8.2f s  brain %s\n", events[i].t, control::to_string(events[i].mode));
    std::fprintf(summary, "walked %.2f s: phi %.4f -> %.4f, %llu gait rounds, %llu estimates missed; stopped: %s",
                walking_time, phi0, brain.gait.phi, static_cast<unsigned long long>(brain.rounds),
                static_cast<unsigned long long>(brain.estimates_missed), halt_text.c_str());
    if (fault_halt && brain.halt.leg > 0)
      std::fprintf(summary, " (leg %d, joint %s)", brain.halt.leg, control::fault_joint_name(brain.halt.joint));
    std::fprintf(summary, "\nloop (from READY on, real time): period %.2f ms (bring-up time scale %g), %llu periods, jitter p50 %.1f us, p99 %.1f us, max %.1f us;"
                " wake-up latency p99 %.1f us, max %.1f us; %llu overruns; SCHED_FIFO %s, mlockall %s\n",
                1e3 * period_s * (scale == 1.0 ? 1.0 : 1.0 / time_scale), time_scale,
                static_cast<unsigned long long>(jitter.periods), jitter.p50_us, jitter.p99_us, jitter.max_us,
                jitter.latency_p99_us, jitter.latency_max_us,
                static_cast<unsigned long long>(jitter.overruns), rt.sched_fifo ? "yes" : "no",
                rt.memory_locked ? "yes" : "no");
    const auto& s = tx.statistics();
    std::fprintf(summary, "bus %s: %llu frames sent, %llu received, %llu undecodable, %llu incomplete, %llu error frames\n",
                iface.c_str(), static_cast<unsigned long long>(s.frames_sent),
                static_cast<unsigned long long>(s.frames_received), static_cast<unsigned long long>(s.decode_failures),
                static_cast<unsigned long long>(s.incomplete), static_cast<unsigned long long>(s.bus_errors));
    if (!record_path.empty())
      std::fprintf(summary, "recorded %zu frames to %s%s%s\n", recorded.frames, record_path.c_str(),
                  recorded.ok() ? "" : ": ", recorded.error.c_str());
  }
  if (!report_path.empty()) {
    const auto& s = tx.statistics();
    nlohmann::json j;
    j["interface"] = iface;
    j["time_scale"] = time_scale;
    j["walk_completed"] = walk_completed;
    j["walking_time_s"] = walking_time;
    j["bring_up_time_s"] = t_walk0;
    j["run_time_s"] = t_stop;
    j["phi_start"] = phi0;
    j["phi_end"] = brain.gait.phi;
    j["gait_rounds"] = brain.rounds;
    j["estimates_missed"] = brain.estimates_missed;
    j["halted_by_fault"] = fault_halt || bus_off;
    j["halt_reason"] = halt_text;
    j["halt_leg"] = brain.halt.leg;
    j["halt_joint"] = control::fault_joint_name(brain.halt.joint);
    j["bus_state"] = can::to_string(tx.bus_state());
    j["frames_sent"] = s.frames_sent;
    j["frames_received"] = s.frames_received;
    j["decode_failures"] = s.decode_failures;
    j["incomplete"] = s.incomplete;
    j["send_failures"] = s.send_failures;
    j["error_frames"] = s.bus_errors;
    j["recorded_frames"] = recorded.frames;
    j["record_error"] = recorded.error;
    j["period_s"] = scale == 1.0 ? period_s : period_s / time_scale;  // of the jitter figures
    j["jitter_us"] = {{"p50", jitter.p50_us}, {"p99", jitter.p99_us}, {"max", jitter.max_us}};
    j["wake_latency_us"] = {{"p50", jitter.latency_p50_us}, {"p99", jitter.latency_p99_us},
                            {"max", jitter.latency_max_us}};
    j["periods"] = jitter.periods;
    j["overruns"] = jitter.overruns;
    j["sched_fifo"] = rt.sched_fifo;
    j["mlockall"] = rt.memory_locked;
    j["interrupted"] = interrupted;
    j["interrupted_at"] = interrupted ? nlohmann::json(t_stop) : nlohmann::json(nullptr);
    j["interrupted_by"] = interrupted ? nlohmann::json(signal_name(cli::StopSignals::signal())) : nlohmann::json(nullptr);
    cli::OutputFile out;
    if (!out.open(report_path, "--report", &why) || !out.write(j.dump(2) + '\n', &why) || !out.commit(&why))
      return fail(why);
  }
  if (!recorded.error.empty()) return fail(recorded.error);
  if (interrupted) return cli::StopSignals::exit_code();
  return walk_completed ? 0 : 1;
}
