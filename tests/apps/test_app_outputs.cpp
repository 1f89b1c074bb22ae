// The apps' output files as a user points them (cli/output_file.hpp through hexplorer-sim,
// hexplorer-kinematics and hexplorer-tables): a link keeps its link and its file is
// replaced, a FIFO stays a FIFO and gets the bytes (the MP4 fragmented there, and playable),
// "-" is standard output, and a path that names no file is refused before anything runs.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_runner.hpp"
#include "video_probe.hpp"

namespace hexplorer::test {
namespace {

const std::string kSim = HEXPLORER_SIM_APP;
const std::string kKinematics = HEXPLORER_KINEMATICS_APP;
const std::string kTables = HEXPLORER_TABLES_APP;

/// A FIFO in `dir` and a thread that reads everything written to it.
class FifoReader {
 public:
  explicit FifoReader(const fs::path& path) : path_(path) {
    ok_ = mkfifo(path.c_str(), 0600) == 0;
    if (ok_) reader_ = std::thread([this] { bytes_ = read_text(path_); });
  }
  ~FifoReader() { finish(); }
  bool ok() const { return ok_; }
  /// Waits for the writer's end; if the writer never opened the FIFO, opens and closes it so
  /// the reader sees the end.
  const std::string& finish() {
    if (reader_.joinable()) {
      const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
      reader_.join();
    }
    return bytes_;
  }

 private:
  fs::path path_;
  bool ok_ = false;
  std::thread reader_;
  std::string bytes_;
};

bool names_a_fifo(const fs::path& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

TEST(AppOutputs, AReportToASymlinkKeepsTheLinkAndReplacesTheFileItNames) {
  TempDir d("link");
  fs::create_directories(d / "real");
  { std::ofstream(d / "real" / "r.json") << "old"; }
  fs::create_symlink(d / "real" / "r.json", d / "r.json");
  std::string out, err;
  ASSERT_EQ(run_app(kSim, {"--backend", "kinematic", "--vx", "0.02", "--duration", "1", "--report",
                           (d / "r.json").string(), "--quiet"}, d.dir, out, err), 0) << err;
  EXPECT_TRUE(fs::is_symlink(d / "r.json"));
  const nlohmann::json r = nlohmann::json::parse(read_text(d / "real" / "r.json"), nullptr, false);
  ASSERT_TRUE(r.is_object()) << read_text(d / "real" / "r.json");
  EXPECT_EQ(r["interrupted"], false);
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
}

TEST(AppOutputs, AReportToAFifoStaysAFifoAndGetsTheReport) {
  TempDir d("fifo");
  FifoReader fifo(d / "r.json");
  ASSERT_TRUE(fifo.ok());
  std::string out, err;
  EXPECT_EQ(run_app(kSim, {"--backend", "kinematic", "--vx", "0.02", "--duration", "1", "--report",
                           (d / "r.json").string(), "--quiet"}, d.dir, out, err), 0) << err;
  const nlohmann::json r = nlohmann::json::parse(fifo.finish(), nullptr, false);
  EXPECT_TRUE(r.is_object());
  EXPECT_TRUE(names_a_fifo(d / "r.json"));
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
}

TEST(AppOutputs, TelemetryAndVideoIntoFifosArriveWholeAndTheVideoPlays) {
  TempDir d("fifos");
  FifoReader csv(d / "t.csv"), mp4(d / "v.mp4");
  ASSERT_TRUE(csv.ok() && mp4.ok());
  std::string out, err;
  EXPECT_EQ(run_app(kSim, {"--backend", "kinematic", "--vx", "0.02", "--duration", "2", "--telemetry",
                           (d / "t.csv").string(), "--video", (d / "v.mp4").string(), "--size", "160x120", "--fps",
                           "10", "--quiet"}, d.dir, out, err), 0) << err;
  const std::string rows = csv.finish();
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 1 + 201);  // header, t = 0 … 2 s at 100 Hz
  const std::string video = mp4.finish();
  EXPECT_TRUE(names_a_fifo(d / "t.csv") && names_a_fifo(d / "v.mp4"));
  // A FIFO cannot be rewritten: the index comes first (empty) and each fragment indexes itself.
  const std::vector<std::string> boxes = mp4_top_level_boxes(video);
  ASSERT_FALSE(boxes.empty()) << video.size() << " bytes";
  EXPECT_EQ(boxes[0], "ftyp");
  EXPECT_EQ(boxes[1], "moov");
  EXPECT_NE(std::find(boxes.begin(), boxes.end(), "moof"), boxes.end());
  { std::ofstream(d / "copy.mp4", std::ios::binary) << video; }
  const DecodedVideo v = decode_video((d / "copy.mp4").string());
  EXPECT_TRUE(v.error.empty()) << v.error;
  EXPECT_EQ(v.frames, 20);  // 2 s at 10 fps
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
}

TEST(AppOutputs, DashIsStandardOutputAndTheSummaryMovesToStandardError) {
  TempDir d("dash");
  std::string out, err;
  ASSERT_EQ(run_app(kSim, {"--backend", "kinematic", "--vx", "0.02", "--duration", "1", "--report", "-"}, d.dir,
                    out, err), 0) << err;
  EXPECT_TRUE(nlohmann::json::parse(out, nullptr, false).is_object()) << out;
  EXPECT_NE(err.find("distance"), std::string::npos) << err;
  EXPECT_EQ(run_app(kSim, {"--backend", "kinematic", "--duration", "1", "--report", "-", "--telemetry", "-"}, d.dir,
                    out, err), 2);
  EXPECT_NE(err.find("only one output can go to standard output"), std::string::npos) << err;
}

TEST(AppOutputs, PathsThatNameNoFileAreRefusedBeforeTheRunNamingTheOption) {
  TempDir d("refuse");
  fs::create_directories(d / "adir");
  const std::string missing = (d / "no" / "such" / "r.json").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--report", ""},     {"--telemetry", ""},       {"--video", ""},     {"--report", "/"},
      {"--report", "/r.json"}, {"--telemetry", missing}, {"--report", (d / "adir").string()},
      {"--plots", ""},      {"--video", "/v.mp4"}};
  for (const auto& [option, path] : cases) {
    std::string out, err;
    const auto t0 = std::chrono::steady_clock::now();
    // A long run: refused at once, not after it.
    EXPECT_EQ(run_app(kSim, {"--backend", "bullet", "--duration", "86400", option, path, "--quiet"}, d.dir, out, err),
              2) << option << " '" << path << "'";
    EXPECT_NE(err.find(option + " '" + path + "'"), std::string::npos) << option << " '" << path << "': " << err;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  }
  std::string out, err;
  EXPECT_EQ(run_app(kSim, {"--backend", "kinematic", "--duration", "1", "--telemetry", (d / "x").string(), "--report",
                           (d / "x").string()}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--telemetry writes the same file"), std::string::npos) << err;
  // Nothing was created (the folder holds only what the test made).
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(d.dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"adir"});
  EXPECT_FALSE(fs::exists("/r.json"));
  EXPECT_FALSE(fs::exists("/v.mp4"));
}

TEST(AppOutputs, KinematicsRefusesAnEmptyOrRootOutAndWritesWholePictures) {
  TempDir d("kin");
  const bool had = fs::exists("/vertical_workspace.png");
  std::string out, err;
  EXPECT_EQ(run_app(kKinematics, {"--out", ""}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--out '': an empty path names no directory"), std::string::npos) << err;
  EXPECT_EQ(run_app(kKinematics, {"--out", "/"}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--out '/': refusing to write at the root"), std::string::npos) << err;
  EXPECT_EQ(fs::exists("/vertical_workspace.png"), had);
  EXPECT_EQ(run_app(kKinematics, {"--out", (d / "pics").string(), "--leg", "0"}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--leg"), std::string::npos) << err;
  ASSERT_EQ(run_app(kKinematics, {"--out", (d / "pics").string()}, d.dir, out, err), 0) << err;
  for (const char* png : {"vertical_workspace.png", "horizontal_workspace.png", "workspace_slices.png"})
    EXPECT_GT(fs::file_size(d / "pics" / png), 1000u) << png;
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
}

TEST(AppOutputs, TablesWritesThroughALinkAndRefusesAnEmptyOut) {
  TempDir d("tables");
  { std::ofstream(d / "real.md") << "old"; }
  fs::create_symlink(d / "real.md", d / "results.md");
  std::string out, err;
  ASSERT_EQ(run_app(kTables, {"--out", (d / "results.md").string()}, d.dir, out, err), 0) << err;
  EXPECT_TRUE(fs::is_symlink(d / "results.md"));
  EXPECT_EQ(read_text(d / "real.md").rfind("# ", 0), 0u);
  EXPECT_EQ(run_app(kTables, {"--out", ""}, d.dir, out, err), 2);
  EXPECT_NE(err.find("--out ''"), std::string::npos) << err;
  EXPECT_EQ(files_ending(d.dir, ".partial"), std::vector<std::string>{});
}

}  // namespace
}  // namespace hexplorer::test
