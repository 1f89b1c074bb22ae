#pragma once
// Tests that write files: a fresh folder under the system's temporary folder, and a file's
// whole text.  The folders are removed when the test program ends, unless a test failed:
// then they are kept for a look and the program says where.
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

namespace hexplorer::test {

namespace detail_temp {
/// The folders fresh_temp_dir made in this program.
class Made {
 public:
  void add(const std::filesystem::path& d) {
    const std::lock_guard<std::mutex> lock(mutex_);
    dirs_.push_back(d);
  }
  ~Made() {
    const ::testing::UnitTest* u = ::testing::UnitTest::GetInstance();
    const bool keep = u != nullptr && u->failed_test_count() > 0;
    for (const std::filesystem::path& d : dirs_) {
      if (keep) {
        std::fprintf(stderr, "kept for a look (a test failed): %s\n", d.c_str());
      } else {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    }
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

inline Made& made() {
  static Made m;
  return m;
}
}  // namespace detail_temp

/// A new folder <tmp>/<prefix>-<name>-XXXXXX (mkdtemp: unique, also for one name asked twice
/// or by programs running at once); removed when the program ends (kept if a test failed).
/// Fails the test (and returns an empty path) when the folder cannot be made.
inline std::filesystem::path fresh_temp_dir(const std::string& prefix, const std::string& name) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "-" + name + "-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    ADD_FAILURE() << "cannot make a temporary folder " << tmpl;
    return {};
  }
  const std::filesystem::path d = tmpl;
  detail_temp::made().add(d);
  return d;
}

/// The file's contents, byte for byte ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace hexplorer::test
