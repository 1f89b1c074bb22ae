// hexplorer-sim under SIGINT and SIGTERM (apps/hexplorer-sim/main.cpp, cli/stop_signals.hpp),
// as a child process: the first signal stops the walk at the next gait tick and every output
// is closed whole (telemetry in whole lines, the report saying "interrupted", the MP4 with its
// index, playable up to the last frame, the plots of what ran), exit 128 + signal; a second
// signal ends the process at once and leaves no file behind.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_runner.hpp"
#include "video_probe.hpp"

namespace hexplorer::test {
namespace {

const std::string kSim = HEXPLORER_SIM_APP;

/// Waits until `path` holds at least `bytes` (the run has written rows); false after `timeout_s`.
bool wait_for_bytes(const fs::path& path, std::uintmax_t bytes, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    std::error_code ec;
    if (fs::exists(path, ec) && fs::file_size(path, ec) >= bytes) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int count_fields(const std::string& line) {
  int n = 1;
  for (char c : line) n += c == ',';
  return n;
}

TEST(SimAppSignals, ASigintStopsAtTheNextTickAndLeavesEveryOutputWholeAndPlayable) {
  TempDir d("sigint");
  constexpr int fps = 10;
  Child app(kSim,
            {"--backend", "kinematic", "--vx", "0.02", "--duration", "86400", "--telemetry", (d / "t.csv").string(),
             "--report", (d / "r.json").string(), "--video", (d / "v.mp4").string(), "--size", "160x120", "--fps",
             std::to_string(fps), "--plots", (d / "plots").string(), "--quiet"},
            d / "out.txt", d / "err.txt");
  ASSERT_TRUE(app.started());
  ASSERT_TRUE(wait_for_bytes(d / "t.csv.partial", 100000, 120.0)) << read_text(d / "err.txt");
  app.signal(SIGINT);
  EXPECT_EQ(app.status(60.0), 130) << read_text(d / "err.txt");
  const std::string err = read_text(d / "err.txt");
  EXPECT_NE(err.find("SIGINT at t = "), std::string::npos) << err;

  // Telemetry: whole lines, each with the header's fields.
  const std::string csv = read_text(d / "t.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::istringstream lines(csv);
  std::string header, line, last;
  std::getline(lines, header);
  const int fields = count_fields(header);
  long rows = 0;
  while (std::getline(lines, line)) {
    ASSERT_EQ(count_fields(line), fields) << "row " << rows + 1 << ": " << line;
    last = line;
    ++rows;
  }
  EXPECT_GT(rows, 100);
  const double last_t = std::stod(last.substr(0, last.find(',')));

  // The report: interrupted, at the time the telemetry reached.
  const nlohmann::json r = nlohmann::json::parse(read_text(d / "r.json"), nullptr, false);
  ASSERT_TRUE(r.is_object()) << read_text(d / "r.json");
  EXPECT_EQ(r["interrupted"], true);
  EXPECT_EQ(r["interrupted_by"], "SIGINT");
  ASSERT_TRUE(r["interrupted_at"].is_number());
  const double t_stop = r["interrupted_at"].get<double>();
  EXPECT_NEAR(t_stop, last_t, 0.006);
  EXPECT_NEAR(r["duration_s"].get<double>(), t_stop, 0.006);
  EXPECT_GT(r["distance_m"].get<double>(), 0.0);

  // The video: its index (moov) in place before the media, every frame decodes, one frame
  // per 1/fps up to the stop.
  const std::vector<std::string> boxes = mp4_top_level_boxes(read_text(d / "v.mp4"));
  ASSERT_FALSE(boxes.empty()) << "the MP4's boxes do not tile the file";
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov"), mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin());
  const DecodedVideo v = decode_video((d / "v.mp4").string());
  EXPECT_TRUE(v.error.empty()) << v.error;
  EXPECT_EQ(v.width, 160);
  EXPECT_EQ(v.height, 120);
  EXPECT_NEAR(static_cast<double>(v.frames), std::floor(t_stop * fps + 0.5) + 1.0, 1.0);

  // The plots of what ran, and no temporary left.
  for (const char* png : {"gait_diagram.png", "foot1_leg_frame.png", "body_path.png", "stability_margin.png"})
    EXPECT_TRUE(fs::exists(d / "plots" / png)) << png;
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
}

TEST(SimAppSignals, ASigtermStopsTheRunWithExitStatus143AndAReportThatSaysSo) {
  TempDir d("sigterm");
  Child app(kSim,
            {"--backend", "kinematic", "--vx", "0.02", "--duration", "86400", "--telemetry", (d / "t.csv").string(),
             "--report", (d / "r.json").string(), "--quiet"},
            d / "out.txt", d / "err.txt");
  ASSERT_TRUE(app.started());
  ASSERT_TRUE(wait_for_bytes(d / "t.csv.partial", 50000, 120.0)) << read_text(d / "err.txt");
  app.signal(SIGTERM);
  EXPECT_EQ(app.status(60.0), 143) << read_text(d / "err.txt");
  const nlohmann::json r = nlohmann::json::parse(read_text(d / "r.json"), nullptr, false);
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["interrupted"], true);
  EXPECT_EQ(r["interrupted_by"], "SIGTERM");
  EXPECT_EQ(read_text(d / "t.csv").back(), '\n');
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
}

TEST(SimAppSignals, ASecondSigtermEndsAtOnceAndLeavesNoFileBehind) {
  TempDir d("sigterm2");
  Child app(kSim,
            {"--backend", "bullet", "--vx", "0.01", "--duration", "86400", "--telemetry", (d / "t.csv").string(),
             "--report", (d / "r.json").string(), "--video", (d / "v.mp4").string(), "--size", "160x120", "--fps",
             "10", "--plots", (d / "plots").string(), "--no-homing-telemetry", "--quiet"},
            d / "out.txt", d / "err.txt");
  ASSERT_TRUE(app.started());
  // Walking (the bring-up's rows are left out): its telemetry and video frames are being written.
  ASSERT_TRUE(wait_for_bytes(d / "t.csv.partial", 100000, 300.0)) << read_text(d / "err.txt");
  // Two SIGTERMs, both pending before the first is handled (the process stopped meanwhile),
  // that cannot merge into one: the first to the main thread, the second to the process.
  ASSERT_TRUE(app.stop());
  app.signal_main_thread(SIGTERM);
  app.signal(SIGTERM);
  app.resume();
  // At once: without the graceful close, which would leave the files checked below (the
  // bound is only against a hang: a loaded machine schedules the exit seconds late).
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(app.status(30.0), 143) << read_text(d / "err.txt");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 20.0);
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
  for (const char* f : {"t.csv", "r.json", "v.mp4", "plots/gait_diagram.png"}) EXPECT_FALSE(fs::exists(d / f)) << f;
}

}  // namespace
}  // namespace hexplorer::test
