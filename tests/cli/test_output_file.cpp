// Output files (include/hexplorer/cli/output_file.hpp): whole or not at all, never
// replacing a link, FIFO or device the user pointed at, refusing paths that name no file.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "hexplorer/cli/output_file.hpp"
#include "temp_files.hpp"

namespace hexplorer::cli {
namespace {

namespace fs = std::filesystem;

/// A fresh folder (fresh_temp_dir: removed when the program ends, kept if a test failed).
struct TempDir {
  fs::path dir = hexplorer::test::fresh_temp_dir("hexplorer-output", "file");
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OutputFile, ANewFileAppearsOnlyOnCommit) {
  TempDir t;
  const fs::path out = t.dir / "report.json";
  OutputFile f;
  std::string why;
  ASSERT_TRUE(f.open(out.string(), "--report", &why)) << why;
  EXPECT_FALSE(f.direct());
  ASSERT_TRUE(f.write("{}\n", &why)) << why;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(f.writing_path()));
  ASSERT_TRUE(f.commit(&why)) << why;
  EXPECT_EQ(read(out), "{}\n");
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST(OutputFile, AnAbandonedRunLeavesTheOldFileAndNoPartialFile) {
  TempDir t;
  const fs::path out = t.dir / "t.csv";
  std::ofstream(out) << "old\n";
  {
    OutputFile f;
    std::string why;
    ASSERT_TRUE(f.open(out.string(), "--telemetry", &why)) << why;
    ASSERT_TRUE(f.write("half a li", &why));
  }  // destroyed without commit
  EXPECT_EQ(read(out), "old\n");
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST(OutputFile, ALinkStaysALinkAndItsFileIsReplaced) {
  TempDir t;
  const fs::path real = t.dir / "real.json", link = t.dir / "link.json";
  std::ofstream(real) << "old";
  fs::create_symlink(real, link);
  OutputFile f;
  std::string why;
  ASSERT_TRUE(f.open(link.string(), "--report", &why)) << why;
  ASSERT_TRUE(f.write("new", &why));
  ASSERT_TRUE(f.commit(&why)) << why;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read(real), "new");
}

TEST(OutputFile, AFifoIsWrittenDirectlyAndStaysAFifo) {
  TempDir t;
  const fs::path fifo = t.dir / "pipe";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read(fifo); });
  OutputFile f;
  std::string why;
  ASSERT_TRUE(f.open(fifo.string(), "--telemetry", &why)) << why;
  EXPECT_TRUE(f.direct());
  ASSERT_TRUE(f.write("row\n", &why));
  ASSERT_TRUE(f.commit(&why)) << why;
  reader.join();
  EXPECT_EQ(got, "row\n");
  struct stat st {};
  ASSERT_EQ(stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(OutputFile, ALinkToADeviceIsWrittenDirectly) {
  TempDir t;
  const fs::path link = t.dir / "sink";
  fs::create_symlink("/dev/null", link);
  OutputFile f;
  std::string why;
  ASSERT_TRUE(f.open(link.string(), "--report", &why)) << why;
  EXPECT_TRUE(f.direct());
  EXPECT_EQ(f.writing_path(), "/dev/null");
  ASSERT_TRUE(f.write("x", &why));
  ASSERT_TRUE(f.commit(&why)) << why;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::exists("/dev/null"));
}

TEST(OutputFile, DashIsStandardOutput) {
  OutputFile f;
  std::string why;
  ASSERT_TRUE(f.open("-", "--report", &why)) << why;
  EXPECT_TRUE(f.direct());
  EXPECT_EQ(f.stream(), stdout);
  EXPECT_TRUE(f.commit(&why)) << why;
}

TEST(OutputFile, PathsThatNameNoFileAreRefusedWithTheOption) {
  TempDir t;
  const auto refused = [](const std::string& path) {
    std::string why;
    OutputFile f;
    EXPECT_FALSE(f.open(path, "--out", &why)) << path;
    EXPECT_FALSE(check_output_path(path, "--out", nullptr)) << path;
    return why;
  };
  EXPECT_EQ(refused(""), "--out '': an empty path names no file");
  EXPECT_EQ(refused("/"), "--out '/': refusing to write at the root of the file system");
  EXPECT_EQ(refused("/report.json"), "--out '/report.json': refusing to write at the root of the file system");
  EXPECT_EQ(refused(t.dir.string()), "--out '" + t.dir.string() + "': is a directory");
  const std::string missing = (t.dir / "no" / "such" / "x.csv").string();
  EXPECT_EQ(refused(missing), "--out '" + missing + "': the folder " + (t.dir / "no" / "such").string() + " does not exist");
  EXPECT_TRUE(fs::is_empty(t.dir));
}

}  // namespace
}  // namespace hexplorer::cli
