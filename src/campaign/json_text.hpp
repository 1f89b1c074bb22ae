#pragma once
// JSON and file helpers the campaign sources share (private to src/campaign/).
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace hexplorer::campaign {

/// False, with "field 'f': reason" in `why`: the manifest's and the results' messages.
inline bool bad(std::string* why, const std::string& field, const std::string& reason) {
  if (why) *why = "field '" + field + "': " + reason;
  return false;
}

/// Parses `text`; false with the parser's message without its "[json.exception...]" prefix.
template <class Json>
bool parse_json(const std::string& text, Json& out, std::string* why) {
  try {
    out = Json::parse(text);
    return true;
  } catch (const nlohmann::json::exception& e) {
    std::string m = e.what();
    if (const std::size_t k = m.find("] "); m.rfind("[json.exception.", 0) == 0 && k != std::string::npos)
      m = m.substr(k + 2);
    if (why) *why = m;
    return false;
  }
}

/// `j` in at most 40 characters, for messages ("string \"abc\"", "number 1.5").
template <class Json>
std::string json_excerpt(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + s;
}

/// The whole file; false with "path: cannot read: reason".
inline bool read_text_file(const std::string& path, std::string& out, std::string* why) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (why) *why = path + ": cannot read: " + std::strerror(errno);
    return false;
  }
  std::ostringstream s;
  s << f.rdbuf();
  out = s.str();
  return true;
}

}  // namespace hexplorer::campaign
