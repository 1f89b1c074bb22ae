// hexplorer-legnode: the six leg boards, emulated.  The robot runtime's six leg nodes
// (control/robot_runtime.hpp, legs only: the brain is hexplorer-robot) on the plant backend
// (hexplorer/plant/plant.hpp: motors, screws, encoders, switches; body on a stand, the legs
// swim), on a SocketCAN interface, so the distributed robot runs as separate processes
// exchanging real frames with hexplorer-robot.
//
// Runs until SIGINT/SIGTERM, --duration, or (--exit-after-halt S) once every leg has been
// halted or faulted for S seconds — the end of a robot run.  Same real-time loop as the
// robot (mlockall / SCHED_FIFO when permitted, absolute deadlines, jitter on exit) and
// the same --time-scale (tests: both processes must be given the same K; it applies until
// all six legs are ready at the start pose, then the legs run in real time).  --ready-fd N
// (tests) says "ready" on descriptor N once the boards are on the bus (ready_fd.hpp).
//
// A SIGINT or SIGTERM ends the loop at its next tick; the summary is printed and the exit
// status is 130 or 143 (a second signal ends the process at once: cli::StopSignals).  Every
// number is checked against its range before anything starts (cli::finite_in, integer_in);
// --check stops there, before the bus.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "hexplorer/control/robot_runtime.hpp"
#include "hexplorer/hal/hal.hpp"
#include "hexplorer/gait/gait_builder.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/can/socketcan_transport.hpp"
#include "hexplorer/cli/options.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/sim/command_limits.hpp"
#include "ready_fd.hpp"
#include "realtime_loop.hpp"

using namespace hexplorer;

namespace {
int fail(const std::string& why) {
  std::fprintf(stderr, "hexplorer-legnode: %s\n", why.c_str());
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  using cli::finite_in;
  using cli::integer_in;
  cli::StopSignals::install();
  CLI::App app{"Hexplorer leg-board emulator: six leg nodes on the plant over SocketCAN"};
  std::string iface, model_path = HEXPLORER_DEFAULT_MODEL;
  double duration = 0.0, exit_after_halt = 0.0, u_max = 0.025, time_scale = 1.0;
  std::uint64_t seed = 1;
  int priority = 70;
  bool no_rt = false, quiet = false, check = false;
  app.add_option("--can", iface, "CAN interface (can0, vcan0)")->required();
  app.add_option("--model", model_path, "robot description (URDF)")->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "plant: seed of the drive parameters and the power-on pose")
      ->check(integer_in(0, std::numeric_limits<std::int64_t>::max()))->capture_default_str();
  app.add_option("--u-max", u_max, "transfer-foot speed U_max of the gait [m/s] (the brain must agree)")
      ->check(finite_in(1e-3, sim::kMaxTransferSpeed, "m/s"))->capture_default_str();
  app.add_option("--duration", duration, "stop after this long [s] (0: until a signal)")
      ->check(finite_in(0.0, sim::kMaxRunTime, "s"))->capture_default_str();
  app.add_option("--exit-after-halt", exit_after_halt, "exit once every leg is halted or faulted for S seconds (0: never)")
      ->check(finite_in(0.0, 3600.0, "s"))->capture_default_str();
  app.add_option("--time-scale", time_scale, "tests: the bring-up runs K times faster (hexplorer-robot the same)")
      ->check(finite_in(1.0, 20.0))->capture_default_str();
  app.add_option("--priority", priority, "SCHED_FIFO priority")->check(integer_in(1, 99))->capture_default_str();
  app.add_flag("--no-rt", no_rt, "neither mlockall nor SCHED_FIFO");
  app.add_flag("--quiet", quiet, "no progress output");
  app.add_flag("--check", check, "check the options and the model, then exit (0) before the bus");
  int ready_fd = -1;
  app.add_option("--ready-fd", ready_fd, "tests: write \"ready\" to this open descriptor once on the bus, then close it")
      ->check(integer_in(3, 1023));
  if (const int status = cli::parse_command_line(app, argc, argv, "hexplorer-legnode"); status >= 0) return status;
  if (std::string why_fd; ready_fd >= 0 && !apps::check_ready_fd(ready_fd, why_fd)) return fail(why_fd);

  // ---------------------------------------------------------------- set-up (not real-time)
  std::string why;
  description::LoadResult loaded = description::load_robot_model(model_path);
  if (!loaded) return fail(loaded.error.message());
  RobotModel robot = *loaded.model;
  robot.u_max = u_max;
  gait::GaitModels gait;
  if (!gait::make_gait_models(robot, gait::GaitConfig{}, gait, &why)) return fail(why);
  plant::PlantConfig pc;
  pc.seed = seed;
  std::unique_ptr<plant::Plant> plant = plant::Plant::create(robot, pc, &why);
  if (!plant) return fail(why);
  plant->set_on_stand();
  if (check) {
    if (!quiet) std::printf("hexplorer-legnode: the options and the model are good\n");
    return 0;
  }

  auto opened = can::SocketCanTransport::open(iface, can::kAllLegsLocal);
  if (!opened.ok()) return fail(opened.error);
  can::SocketCanTransport& tx = *opened.transport;

  control::RobotRuntimeConfig rc;
  rc.brain_enabled = false;  // legs only: the brain is hexplorer-robot, across the bus
  rc.transport = &tx;
  rc.hardware = [&](LegSlot slot) { return std::make_unique<plant::PlantLegHardware>(*plant, slot); };
  rc.feedforward = [&](LegSlot slot) { return plant::ideal_feedforward(*plant, slot, false); };
  control::RobotRuntime runtime;
  if (!runtime.init(robot, gait, rc, &why)) return fail(why);
  const auto mode = [&](LegNumber n) { return runtime.leg(n).state().mode; };

  const apps::RealtimeSetup rt = no_rt ? apps::RealtimeSetup{} : apps::enter_realtime(priority);
  if (!quiet && !no_rt && !rt.notes.empty())
    std::fprintf(stderr, "hexplorer-legnode: running without %s\n", rt.notes.c_str());

  const hal::Duration period = std::chrono::milliseconds(10);
  const auto period_wall_ns = static_cast<std::int64_t>(std::llround(1e7 / time_scale));
  apps::PeriodicLoop loop(period_wall_ns, duration > 0.0 ? static_cast<std::size_t>(duration / 0.01) + 16 : 200'000);

  // ---------------------------------------------------------------- the loop (real-time)
  std::int64_t wall_base = apps::monotonic_ns(), robot_base = 0;
  double scale = time_scale;
  hal::Time last{};
  double t_all_stopped = -1.0;
  apps::notify_ready(ready_fd);  // on the bus: the six legs' socket is bound and filtered
  loop.start();
  while (!cli::StopSignals::requested()) {
    loop.wait();
    const hal::Time now(hal::Duration(
        robot_base + static_cast<std::int64_t>(std::llround(static_cast<double>(apps::monotonic_ns() - wall_base) * scale))));
    const hal::Duration dt = last.time_since_epoch().count() == 0 ? period : now - last;
    last = now;
    runtime.step(now, gait::BodyInputs{}, dt);
    const double t = hal::to_seconds(now);
    if (duration > 0.0 && t >= duration) break;
    bool all_stopped = true;
    for (LegNumber i : kLegNumbers)
      all_stopped = all_stopped && (mode(i) == control::LegMode::kHalted || mode(i) == control::LegMode::kFaulted);
    if (scale != 1.0) {  // real time once every leg is at the start pose (or beyond)
      bool all_ready = true;
      for (LegNumber i : kLegNumbers) {
        const control::LegMode m = mode(i);
        all_ready = all_ready && (m == control::LegMode::kReady || m == control::LegMode::kWalking ||
                                  m == control::LegMode::kHalted || m == control::LegMode::kFaulted);
      }
      if (all_ready) {
        robot_base = now.time_since_epoch().count();
        wall_base = apps::monotonic_ns();
        scale = 1.0;
        loop.set_period(10'000'000);
        loop.reset_statistics();
      }
    }
    if (!all_stopped) t_all_stopped = -1.0;
    else if (t_all_stopped < 0.0) t_all_stopped = t;
    if (exit_after_halt > 0.0 && t_all_stopped >= 0.0 && t - t_all_stopped >= exit_after_halt) break;
  }
  const apps::JitterReport jitter = loop.report();

  // ---------------------------------------------------------------- summary (not real-time)
  int faulted = 0;
  for (LegNumber n : kLegNumbers) {
    const auto& s = runtime.leg(n).state();
    faulted += s.mode == control::LegMode::kFaulted;
    if (!quiet)
      std::printf("leg %d: %s%s%s, %llu broadcasts, %llu estimates sent\n", n.value(), control::to_string(s.mode),
                  s.fault != control::FaultReason::kNone ? ", fault: " : "",
                  s.fault != control::FaultReason::kNone ? control::to_string(s.fault) : "",
                  static_cast<unsigned long long>(s.broadcasts), static_cast<unsigned long long>(s.estimates_sent));
  }
  if (!quiet) {
    const auto& s = tx.statistics();
    std::printf("loop (from all legs ready on, real time): period %.2f ms (bring-up time scale %g), %llu periods, jitter p50 %.1f us, p99 %.1f us, max %.1f us;"
                " %llu overruns; SCHED_FIFO %s, mlockall %s\n",
                scale == 1.0 ? 10.0 : 1e-6 * static_cast<double>(period_wall_ns), time_scale,
                static_cast<unsigned long long>(jitter.periods), jitter.p50_us, jitter.p99_us, jitter.max_us,
                static_cast<unsigned long long>(jitter.overruns),
                rt.sched_fifo ? "yes" : "no", rt.memory_locked ? "yes" : "no");
    std::printf("bus %s: %llu frames sent, %llu received, %llu undecodable, %llu incomplete, %llu error frames\n",
                iface.c_str(), static_cast<unsigned long long>(s.frames_sent),
                static_cast<unsigned long long>(s.frames_received), static_cast<unsigned long long>(s.decode_failures),
                static_cast<unsigned long long>(s.incomplete), static_cast<unsigned long long>(s.bus_errors));
  }
  if (cli::StopSignals::requested()) return cli::StopSignals::exit_code();
  return faulted == 0 ? 0 : 1;
}
