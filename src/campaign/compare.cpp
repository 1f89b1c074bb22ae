#include "hexplorer/campaign/compare.hpp"

#include <map>

#include "json_text.hpp"

namespace hexplorer::campaign {

namespace {

nlohmann::json comparable_json(const Result& r) {
  nlohmann::json j = nlohmann::json::parse(result_to_json(r));
  for (const char* k : {"wall_s", "cpu_s", "host"}) j.erase(k);
  return j;
}

void differences(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                 std::vector<std::string>& out) {
  if (out.size() >= 5) return;
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      if (!b.contains(it.key())) out.push_back(p + ": only in the first");
      else differences(*it, b[it.key()], p, out);
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) out.push_back((path.empty() ? it.key() : path + "." + it.key()) + ": only in the second");
    return;
  }
  if (a != b) out.push_back(path + ": " + json_excerpt(a) + " vs " + json_excerpt(b));
}

}  // namespace

std::string comparable_result(const Result& r) { return comparable_json(r).dump(); }

Comparison compare_results(const std::vector<Result>& first, const std::vector<Result>& second) {
  std::map<std::string, std::string> a, b;
  for (const Result& r : first) a.emplace(r.id, comparable_result(r));
  for (const Result& r : second) b.emplace(r.id, comparable_result(r));
  Comparison c;
  for (const auto& [id, text] : a) {
    const auto it = b.find(id);
    if (it == b.end()) c.only_first.push_back(id);
    else if (it->second == text) ++c.same;
    else c.different.push_back(id);
  }
  for (const auto& [id, text] : b)
    if (a.count(id) == 0) c.only_second.push_back(id);
  return c;
}

std::string result_difference(const Result& a, const Result& b) {
  std::vector<std::string> d;
  differences(comparable_json(a), comparable_json(b), "", d);
  std::string s;
  for (const std::string& x : d) s += (s.empty() ? "" : "; ") + x;
  return s;
}

}  // namespace hexplorer::campaign
