// BM_RenderFrame: one 1280×720 frame of the walking robot drawn off-screen with OSMesa
// (the scene of hexplorer-sim --video: grid, rings, legs and screws, support polygon,
// projected COM, overlay), from consecutive 30 fps frames of the kinematic walk; items = frames, so
// items_per_second is the renderer's frame rate on this machine (llvmpipe, no GPU).
// BM_EncodeFrame: one such frame through the H.264 encoder (libavcodec) into an MP4.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "hexplorer/description/robot_description.hpp"
#include "shipped_model.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/render/video_encoder.hpp"

namespace hexplorer {
namespace {

const RobotModel& model() { return bench::shipped_robot(); }

/// CPU time of the whole process (every thread: llvmpipe's rasterizer threads, x264's
/// frame threads, an encoder worker) [s].  Wall time on these shared 2 cores depends on
/// the load; the CPU a frame costs much less.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Reports the process CPU per frame since `cpu0` as the counter cpu_ms_per_frame.
void report_cpu(benchmark::State& state, double cpu0) {
  state.counters["cpu_ms_per_frame"] =
      benchmark::Counter(1e3 * (process_cpu_s() - cpu0) / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations())));
}

constexpr int kFps = 30;

/// The rows of consecutive 30 fps video frames of a walk (2 s from t = 4 s, the body and
/// the legs moving).  The benchmarks play them forward then backward (`pingpong`), so the
/// loop never jumps: the encoder sees what --video gives it (each frame a small step from
/// the last), not a scene cut every frame.
std::vector<sim::TelemetryRow> walk_rows() {
  std::vector<sim::TelemetryRow> rows;
  sim::KinematicSimulation s;
  std::string why;
  if (!s.init(model(), {}, &why)) return rows;
  const gait::BodyInputs cmd{0.02, 0.0, 0.1, 0.0};
  constexpr double t0 = 4.0, span = 2.0;
  long next = 0;
  while (s.time() < t0 + span) {
    s.gait_tick(cmd, {});
    if (s.time() + 1e-9 >= t0 + static_cast<double>(next) / kFps) {
      rows.push_back(s.last_row());
      ++next;
    }
  }
  return rows;
}

/// Index of iteration k into n frames played 0, 1, …, n − 1, n − 2, …, 1, 0, 1, …
std::size_t pingpong(std::size_t k, std::size_t n) {
  if (n < 2) return 0;
  const std::size_t p = k % (2 * n - 2);
  return p < n ? p : 2 * n - 2 - p;
}

/// The walk's rows and a renderer at the video's default size; false (the benchmark
/// skipped with the reason) when either cannot be had.
bool set_up(benchmark::State& state, std::vector<sim::TelemetryRow>& rows, render::Renderer& r) {
  rows = walk_rows();
  std::string why;
  if (rows.empty() || !r.init(model(), render::RenderOptions{}, &why)) {
    state.SkipWithError(("renderer: " + why).c_str());
    return false;
  }
  return true;
}

/// A 30 fps encoder of the renderer's frame size at `path` with the default options and
/// `depth` frames queued to its worker thread (0: encoded in write()); false (the
/// benchmark skipped) when it does not open.
bool open_encoder(benchmark::State& state, render::VideoEncoder& enc, const std::string& path,
                  const render::RenderOptions& o, int depth) {
  std::string why;
  render::VideoOptions vo;
  vo.pipeline_depth = depth;
  if (enc.open(path, o.width, o.height, kFps, &why, vo)) return true;
  state.SkipWithError(("encoder: " + why).c_str());
  return false;
}

void BM_RenderFrame(benchmark::State& state) {
  std::vector<sim::TelemetryRow> rows;
  render::Renderer r;
  if (!set_up(state, rows, r)) return;
  std::string why;
  std::size_t k = 0;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    if (!r.render(rows[pingpong(k++, rows.size())], "", &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
    benchmark::DoNotOptimize(r.frame());
  }
  report_cpu(state, cpu0);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(r.gl_renderer());
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeFrame(benchmark::State& state) {
  std::vector<sim::TelemetryRow> rows;
  render::Renderer r;
  if (!set_up(state, rows, r)) return;
  const render::RenderOptions& o = r.options();
  std::string why;
  // Pre-render the poses: only the encoder is timed.
  std::vector<render::Image> frames;
  for (const auto& row : rows) {
    if (!r.render(row, "", &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
    frames.push_back(r.frame());
  }
  const std::string path = "/tmp/hexplorer-bench-encode.mp4";
  render::VideoEncoder enc;
  if (!open_encoder(state, enc, path, o, 0)) return;
  std::size_t k = 0;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    if (!enc.write(frames[pingpong(k++, frames.size())], &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  }
  report_cpu(state, cpu0);
  enc.close(&why);  // (after the timed loop: the flush is not counted)
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// Render plus encode of one 1280×720 frame, one after the other on one thread (the encoder
// with no worker; x264's own threads still run).
void BM_RenderAndEncodeFrame(benchmark::State& state) {
  std::vector<sim::TelemetryRow> rows;
  render::Renderer r;
  if (!set_up(state, rows, r)) return;
  const render::RenderOptions& o = r.options();
  std::string why;
  const std::string path = "/tmp/hexplorer-bench-render-encode.mp4";
  render::VideoEncoder enc;
  if (!open_encoder(state, enc, path, o, 0)) return;
  std::size_t k = 0;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    if (!r.render(rows[pingpong(k++, rows.size())], "", &why) || !enc.write(r.frame(), &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  }
  report_cpu(state, cpu0);
  enc.close(&why);
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(r.gl_renderer());
}
BENCHMARK(BM_RenderAndEncodeFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The video's figure (target ≥ 60 frames/s): render plus encode as hexplorer-sim --video
// runs them, a whole clip per iteration from open() to close() (the encoder's flush and
// its last frames counted): 118 frames, the walk's 2 s forward and back.  Arg: frames
// queued to the encoder's worker (0: none, the sequential figure; 2: --video's default,
// frame k encoded while frame k + 1 renders).  items_per_second = frames/s; MB_per_60s:
// the file's size scaled to a 60 s video.
void BM_RenderAndEncodeVideo(benchmark::State& state) {
  std::vector<sim::TelemetryRow> rows;
  render::Renderer r;
  if (!set_up(state, rows, r)) return;
  const render::RenderOptions& o = r.options();
  std::string why;
  const std::string path = "/tmp/hexplorer-bench-video.mp4";
  const std::size_t n = 2 * rows.size() - 2;
  double bytes = 0.0;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    render::VideoEncoder enc;
    if (!open_encoder(state, enc, path, o, static_cast<int>(state.range(0)))) return;
    for (std::size_t k = 0; k < n; ++k)
      if (!r.render(rows[pingpong(k, rows.size())], "", &why) || !enc.write(r.frame(), &why)) {
        state.SkipWithError(why.c_str());
        return;
      }
    if (!enc.close(&why)) {
      state.SkipWithError(why.c_str());
      return;
    }
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f) {
      std::fseek(f, 0, SEEK_END);
      bytes = static_cast<double>(std::ftell(f));
      std::fclose(f);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<benchmark::IterationCount>(n));
  state.counters["cpu_ms_per_frame"] =
      benchmark::Counter(1e3 * (process_cpu_s() - cpu0) / static_cast<double>(state.iterations() * n));
  state.counters["MB_per_60s"] = benchmark::Counter(bytes / static_cast<double>(n) * 60.0 * kFps / 1e6);
  std::remove(path.c_str());
  state.SetLabel(r.gl_renderer());
}
BENCHMARK(BM_RenderAndEncodeVideo)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hexplorer
