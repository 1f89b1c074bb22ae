// BM_RenderFrame: one 1280×720 frame of the walking robot drawn off-screen with OSMesa
// (the scene of hexplorer-sim --video: grid, rings, legs and screws, support polygon,
// projected COM, overlay), from a telemetry row of the kinematic walk; items = frames, so
// items_per_second is the renderer's frame rate on this machine (llvmpipe, no GPU).
// BM_EncodeFrame: one such frame through the H.264 encoder (libavcodec) into an MP4.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "hexplorer/io/robot_description.hpp"
#include "shipped_model.hpp"
#include "kinematic_simulation.hpp"
#include "render/renderer.hpp"
#include "video/video_encoder.hpp"

namespace hexplorer {
namespace {

const RobotModel& model() { return bench::shipped_robot(); }

/// Rows of a forward walk, 2 s apart (the robot in different poses).
std::vector<sim::TelemetryRow> walk_rows() {
  std::vector<sim::TelemetryRow> rows;
  sim::KinematicSimulation s;
  std::string why;
  if (!s.init(model(), {}, &why)) return rows;
  const gait::BodyInputs cmd{0.02, 0.0, 0.0, 0.0};
  while (s.time() < 20.0) {
    s.gait_tick(cmd, {});
    if (static_cast<long>(s.time() * 10.0 + 0.5) % 20 == 0) rows.push_back(s.last_row());
  }
  return rows;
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

/// A 30 fps encoder of the renderer's frame size at `path`; false (the benchmark skipped)
/// when it does not open.
bool open_encoder(benchmark::State& state, video::VideoEncoder& enc, const std::string& path,
                  const render::RenderOptions& o) {
  std::string why;
  if (enc.open(path, o.width, o.height, 30, &why)) return true;
  state.SkipWithError(("encoder: " + why).c_str());
  return false;
}

void BM_RenderFrame(benchmark::State& state) {
  std::vector<sim::TelemetryRow> rows;
  render::Renderer r;
  if (!set_up(state, rows, r)) return;
  std::string why;
  std::size_t k = 0;
  for (auto _ : state) {
    if (!r.render(rows[k++ % rows.size()], "", &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
    benchmark::DoNotOptimize(r.frame());
  }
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
  video::VideoEncoder enc;
  if (!open_encoder(state, enc, path, o)) return;
  std::size_t k = 0;
  for (auto _ : state) {
    if (!enc.write(frames[k++ % frames.size()], &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  }
  enc.close(&why);  // (after the timed loop: the flush is not counted)
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The figure: render plus encode of one 1280×720 frame, one after the other as
// hexplorer-sim --video runs them (target ≥ 60 frames/s).
void BM_RenderAndEncodeFrame(benchmark::State& state) {
  std::vector<sim::TelemetryRow> rows;
  render::Renderer r;
  if (!set_up(state, rows, r)) return;
  const render::RenderOptions& o = r.options();
  std::string why;
  const std::string path = "/tmp/hexplorer-bench-render-encode.mp4";
  video::VideoEncoder enc;
  if (!open_encoder(state, enc, path, o)) return;
  std::size_t k = 0;
  for (auto _ : state) {
    if (!r.render(rows[k++ % rows.size()], "", &why) || !enc.write(r.frame(), &why)) {
      state.SkipWithError(why.c_str());
      return;
    }
  }
  enc.close(&why);
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(r.gl_renderer());
}
BENCHMARK(BM_RenderAndEncodeFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hexplorer
