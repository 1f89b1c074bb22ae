// The parts and their dependency directions (docs/architecture.md), checked on the source
// tree: every folder under include/hexplorer/ is a known part made by one
// hexplorer_add_part() call, declares one namespace, and includes only the parts and the
// third-party libraries the architecture allows it.  Libraries never include apps, tests,
// benchmarks or the Python bindings; nothing includes across folders with a relative path.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = HEXPLORER_SOURCE_DIR;

/// One part: the folder of its public headers (include/hexplorer/<name>/), the folders of
/// its compiled sources, its namespace, the parts it may include, and the third-party
/// libraries its public headers and its sources may include.
struct Part {
  std::string name;
  std::vector<std::string> source_dirs;  ///< relative to the root; "" = none
  std::string ns;
  std::set<std::string> parts;
  std::set<std::string> header_libs;
  std::set<std::string> source_libs;
};

// The table docs/architecture.md draws.  "std" is the C++ and C standard library, "posix"
// the operating system's headers.
const std::vector<Part>& parts() {
  static const std::vector<Part> p = {
      {"kinematics", {"src/kinematics"}, "hexplorer", {}, {"std", "eigen"}, {"std", "eigen"}},
      {"gait", {"src/gait"}, "hexplorer::gait", {"kinematics"}, {"std", "eigen"}, {"std", "eigen"}},
      {"hal", {}, "hexplorer::hal", {}, {"std"}, {"std"}},
      {"control", {}, "hexplorer::control", {"kinematics", "gait", "hal"}, {"std", "eigen"}, {"std", "eigen"}},
      {"description", {"src/description"}, "hexplorer::description", {"kinematics"}, {"std", "eigen"},
       {"std", "eigen", "urdfdom", "tinyxml2"}},
      {"plant", {"src/plant"}, "hexplorer::plant", {"kinematics", "hal", "control"}, {"std", "eigen"},
       {"std", "eigen"}},
      {"can", {"src/can"}, "hexplorer::can", {"kinematics", "gait", "hal", "control"}, {"std", "eigen"},
       {"std", "eigen", "posix"}},
      {"cli", {"src/cli"}, "hexplorer::cli", {}, {"std", "cli11"}, {"std", "posix"}},
      {"plot", {"src/plot"}, "hexplorer::plot", {"cli"}, {"std"}, {"std", "cairo"}},
      {"sim", {"sim"}, "hexplorer::sim", {"kinematics", "gait", "hal", "control", "plant", "plot", "description", "cli"},
       {"std", "eigen", "posix"}, {"std", "eigen", "fmt", "json", "posix"}},
      {"bullet", {"sim/bullet"}, "hexplorer::bullet", {"kinematics", "gait", "hal", "control", "plant", "sim"},
       {"std", "eigen"}, {"std", "eigen", "fmt", "bullet"}},
      {"render", {"sim/render"}, "hexplorer::render", {"kinematics", "gait", "sim", "cli"}, {"std", "eigen"},
       {"std", "eigen", "fmt", "gl", "ffmpeg", "cairo"}},
      {"calib", {"calib"}, "hexplorer::calib",
       {"kinematics", "gait", "hal", "control", "plant", "can", "plot", "description", "cli"}, {"std", "eigen"},
       {"std", "eigen", "fmt", "ceres", "yaml"}},
      {"campaign", {"src/campaign"}, "hexplorer::campaign", {"sim", "plot"}, {"std"}, {"std", "json", "posix"}},
  };
  return p;
}

/// The third-party library an angle-bracket include names, "std" for the standard library,
/// or "" when unknown (a new dependency must be added to the table on purpose).
std::string library_of(const std::string& inc) {
  static const std::vector<std::pair<std::string, std::string>> prefixes = {
      {"Eigen/", "eigen"},         {"fmt/", "fmt"},           {"nlohmann/", "json"},
      {"ceres/", "ceres"},         {"glog/", "ceres"},        {"yaml-cpp/", "yaml"},
      {"urdf_model/", "urdfdom"},  {"urdf_parser/", "urdfdom"}, {"console_bridge/", "urdfdom"},
      {"tinyxml2.h", "tinyxml2"},  {"cairo", "cairo"},        {"GL/", "gl"},
      {"CLI/", "cli11"},       {"libavcodec/", "ffmpeg"},   {"libavformat/", "ffmpeg"}, {"libavutil/", "ffmpeg"},
      {"btBulletDynamicsCommon.h", "bullet"}, {"BulletDynamics/", "bullet"},
      {"BulletCollision/", "bullet"},         {"LinearMath/", "bullet"},
      {"linux/", "posix"},         {"sys/", "posix"},         {"net/", "posix"},
      {"arpa/", "posix"},          {"unistd.h", "posix"},     {"fcntl.h", "posix"},
      {"poll.h", "posix"},         {"time.h", "posix"},       {"sched.h", "posix"},
      {"signal.h", "posix"},       {"pthread.h", "posix"},    {"spawn.h", "posix"},
      {"png.h", "png"},
  };
  for (const auto& [prefix, lib] : prefixes)
    if (inc.rfind(prefix, 0) == 0) return lib;
  // <vector>, <cmath>, <cstdint>: no slash, no extension.
  if (inc.find('/') == std::string::npos && inc.find('.') == std::string::npos) return "std";
  return "";
}

struct Include {
  bool angle = false;
  std::string target;
  int line = 0;
};

std::vector<Include> includes_of(const fs::path& file) {
  static const std::regex re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  std::ifstream in(file);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::smatch m;
    if (std::regex_search(line, m, re)) out.push_back({m[1] == "<", m[2], n});
  }
  return out;
}

bool is_code(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".hpp" || e == ".cpp" || e == ".h";
}

/// Code files directly in `dir` (not its subfolders: sim/ holds the sim part, sim/bullet/ the
/// bullet part).
std::vector<fs::path> code_in(const fs::path& dir, bool recursive) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && is_code(e.path())) out.push_back(e.path());
  } else {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && is_code(e.path())) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string rel(const fs::path& p) { return fs::relative(p, kRoot).string(); }

/// The part a quoted include "hexplorer/<part>/..." names, or "" if it names none.
std::string part_of(const std::string& inc) {
  static const std::regex re(R"(^hexplorer/([a-z_]+)/)");
  std::smatch m;
  return std::regex_search(inc, m, re) ? m[1].str() : std::string();
}

std::string join(const std::vector<std::string>& v) {
  std::ostringstream s;
  for (const std::string& x : v) s << "\n  " << x;
  return s.str();
}

/// Checks one part's file against its allowances; appends violations.
void check_file(const Part& part, const fs::path& file, bool public_header, std::vector<std::string>& bad) {
  for (const Include& inc : includes_of(file)) {
    const std::string where = rel(file) + ":" + std::to_string(inc.line) + ": ";
    if (inc.target.find("..") != std::string::npos) {
      bad.push_back(where + "relative include across folders: " + inc.target);
      continue;
    }
    if (inc.angle) {
      const std::string lib = library_of(inc.target);
      const auto& allowed = public_header ? part.header_libs : part.source_libs;
      if (lib.empty())
        bad.push_back(where + "<" + inc.target + "> is a library the architecture does not list");
      else if (!allowed.count(lib))
        bad.push_back(where + "part " + part.name + (public_header ? " (public header)" : " (source)") +
                      " may not include " + lib + " (<" + inc.target + ">)");
      continue;
    }
    if (inc.target == "hexplorer/hexplorer.hpp") {
      bad.push_back(where + "the umbrella header is for users, not for parts");
      continue;
    }
    const std::string other = part_of(inc.target);
    if (other.empty()) {
      // A private header of the same source folder ("jet.hpp", "renderer_scene.hpp").
      if (public_header) bad.push_back(where + "a public header includes a private one: " + inc.target);
      else if (!fs::exists(file.parent_path() / inc.target))
        bad.push_back(where + "\"" + inc.target + "\" is not beside the file");
      continue;
    }
    if (other != part.name && !part.parts.count(other))
      bad.push_back(where + "part " + part.name + " may not include part " + other + " (" + inc.target + ")");
  }
}

TEST(Architecture, EveryHeaderFolderIsAKnownPart) {
  std::set<std::string> known;
  for (const Part& p : parts()) known.insert(p.name);
  std::vector<std::string> bad;
  for (const auto& e : fs::directory_iterator(kRoot / "include/hexplorer")) {
    if (e.is_directory() && !known.count(e.path().filename().string()))
      bad.push_back(rel(e.path()) + ": not a part of docs/architecture.md");
    if (e.is_regular_file() && e.path().filename() != "hexplorer.hpp")
      bad.push_back(rel(e.path()) + ": a header outside any part's folder");
  }
  for (const Part& p : parts())
    if (!fs::is_directory(kRoot / "include/hexplorer" / p.name))
      bad.push_back("include/hexplorer/" + p.name + ": the part's folder is missing");
  EXPECT_TRUE(bad.empty()) << join(bad);
}

TEST(Architecture, EachPartIsOneTarget) {
  // hexplorer_add_part(<name> ...) in the CMake files: exactly one call per part.
  static const std::regex re(R"(hexplorer_add_part\(\s*([a-z_]+))");
  std::map<std::string, int> calls;
  for (const auto& e : fs::recursive_directory_iterator(kRoot)) {
    const std::string top = rel(e.path());
    if (top.rfind("build", 0) == 0 || top.rfind(".git", 0) == 0) continue;
    if (!e.is_regular_file() || e.path().filename() != "CMakeLists.txt") continue;
    std::ifstream in(e.path());
    std::stringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
      ++calls[(*it)[1].str()];
  }
  std::vector<std::string> bad;
  for (const Part& p : parts())
    if (calls[p.name] != 1)
      bad.push_back(p.name + ": " + std::to_string(calls[p.name]) + " hexplorer_add_part() calls (want 1)");
  for (const auto& call : calls)
    if (std::none_of(parts().begin(), parts().end(), [&](const Part& p) { return p.name == call.first; }))
      bad.push_back(call.first + ": a target that is not a part of docs/architecture.md");
  EXPECT_TRUE(bad.empty()) << join(bad);
}

TEST(Architecture, EachPartDeclaresOneNamespace) {
  // The outermost namespace a part's files open is the part's (nested helper namespaces
  // inside it, and anonymous ones, are the file's own business).
  static const std::regex re(R"(^namespace\s+([A-Za-z_:]+)\s*\{)");
  std::vector<std::string> bad;
  for (const Part& p : parts()) {
    std::vector<fs::path> files = code_in(kRoot / "include/hexplorer" / p.name, true);
    for (const std::string& d : p.source_dirs)
      for (const fs::path& f : code_in(kRoot / d, false)) files.push_back(f);
    for (const fs::path& f : files) {
      std::ifstream in(f);
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        std::smatch m;
        if (!std::regex_search(line, m, re)) continue;
        const std::string ns = m[1];
        if (ns == p.ns || ns.rfind(p.ns + "::", 0) == 0) continue;
        // Helper namespaces written at column 0 inside the part's ("namespace detail {"), and
        // specializations of another library's traits in a source (namespace ceres), are the
        // file's own business: only another hexplorer namespace, or std, is a second one.
        if (ns.rfind("hexplorer", 0) != 0 && ns != "std") continue;
        // A forward declaration of a part this one may include ("namespace hexplorer::plant
        // { class Plant; }").
        if (ns.rfind("hexplorer::", 0) == 0 && p.parts.count(ns.substr(11, ns.find("::", 11) - 11))) continue;
        bad.push_back(rel(f) + ":" + std::to_string(n) + ": namespace " + ns + " in part " + p.name +
                      " (want " + p.ns + ")");
      }
    }
  }
  EXPECT_TRUE(bad.empty()) << join(bad);
}

TEST(Architecture, PartsIncludeOnlyWhatTheArchitectureAllows) {
  std::vector<std::string> bad;
  for (const Part& p : parts()) {
    for (const fs::path& f : code_in(kRoot / "include/hexplorer" / p.name, true)) check_file(p, f, true, bad);
    for (const std::string& d : p.source_dirs)
      for (const fs::path& f : code_in(kRoot / d, false)) check_file(p, f, false, bad);
  }
  EXPECT_TRUE(bad.empty()) << join(bad);
}

TEST(Architecture, NoLibraryAppOrBenchIncludesTestsOrApps) {
  // Apps, tests, benchmarks and the Python bindings may include any part; no part includes
  // them (the table above already rejects it for parts), and neither benchmarks, tests nor
  // the bindings reach into apps/ or into another test folder's fixtures with a relative path.
  // A quoted include that names no part is a header beside the file (or one of tests/support/
  // for tests, apps/common/ for apps).
  std::vector<std::string> bad;
  for (const char* dir : {"apps", "bench", "tests", "python"})
    for (const fs::path& f : code_in(kRoot / dir, true))
      for (const Include& inc : includes_of(f)) {
        const std::string where = rel(f) + ":" + std::to_string(inc.line) + ": ";
        if (inc.target.find("..") != std::string::npos || inc.target.rfind("apps/", 0) == 0 ||
            inc.target.rfind("tests/", 0) == 0) {
          bad.push_back(where + inc.target);
          continue;
        }
        if (inc.angle || !part_of(inc.target).empty() || inc.target == "hexplorer/hexplorer.hpp") continue;
        const bool beside = fs::exists(f.parent_path() / inc.target);
        const bool support = std::string(dir) == "tests" && fs::exists(kRoot / "tests/support" / inc.target);
        const bool common = std::string(dir) == "apps" && fs::exists(kRoot / "apps/common" / inc.target);
        if (!beside && !support && !common) bad.push_back(where + "\"" + inc.target + "\" is not beside the file");
      }
  EXPECT_TRUE(bad.empty()) << join(bad);
}

TEST(Architecture, TheCheckRejectsAForbiddenInclude) {
  // The checker itself: a controller header that includes a backend, and a core header that
  // includes Bullet, are reported.
  const fs::path dir = hexplorer::test::fresh_temp_dir("hexplorer-architecture", "probe");
  const fs::path f = dir / "probe.hpp";
  {
    std::ofstream out(f);
    out << "#pragma once\n#include \"hexplorer/plant/plant.hpp\"\n#include <btBulletDynamicsCommon.h>\n";
  }
  const Part& control = *std::find_if(parts().begin(), parts().end(), [](const Part& p) { return p.name == "control"; });
  std::vector<std::string> bad;
  check_file(control, f, true, bad);
  fs::remove_all(dir);
  ASSERT_EQ(bad.size(), 2u) << join(bad);
  EXPECT_NE(bad[0].find("may not include part plant"), std::string::npos) << bad[0];
  EXPECT_NE(bad[1].find("may not include bullet"), std::string::npos) << bad[1];
}

}  // namespace
