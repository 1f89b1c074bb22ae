#pragma once
// Writing an output file whole or not at all (the apps' rule: no partial output left behind
// as if it were complete).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace hexplorer::apps {

/// Writes `text` to `path` through a temporary file renamed into place (no partial output).
inline bool write_atomically(const std::string& path, const std::string& text, std::string& why) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) {
      why = path + ": cannot open the file for writing";
      return false;
    }
    o << text;
    o.close();
    if (!o) {
      std::remove(tmp.c_str());
      why = path + ": write failed";
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    why = path + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace hexplorer::apps
