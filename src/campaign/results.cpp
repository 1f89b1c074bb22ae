#include "hexplorer/campaign/results.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "json_text.hpp"

namespace hexplorer::campaign {

namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;


std::optional<double> number_at(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

}  // namespace

std::string Exit::text() const {
  switch (kind) {
    case Kind::kTimeout: return "timeout";
    case Kind::kSignal: return "signal " + std::to_string(value);
    case Kind::kCode: break;
  }
  return std::to_string(value);
}

ReportFacts report_facts(const std::string& report_json) {
  ReportFacts f;
  json j;
  if (!parse_json(report_json, j, nullptr) || !j.is_object()) return f;
  f.present = true;
  const auto flag = [&](const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_boolean() && it->get<bool>();
  };
  f.fell = flag("fell");
  f.halted = flag("halted");
  f.interrupted = flag("interrupted");
  if (const auto it = j.find("halt_reason"); it != j.end() && it->is_string()) f.halt_reason = it->get<std::string>();
  f.halt_time = number_at(j, "halt_time");
  f.min_stability_margin = number_at(j, "min_stability_margin");
  f.mean_stability_margin = number_at(j, "mean_stability_margin");
  f.distance_m = number_at(j, "distance_m");
  f.rotation_rad = number_at(j, "rotation_rad");
  f.cycles = number_at(j, "cycles");
  f.mean_support_slip_m = number_at(j, "mean_support_slip_m");
  f.max_support_slip_m = number_at(j, "max_support_slip_m");
  if (const auto legs = number_at(j, "min_support_legs")) f.min_support_legs = static_cast<int>(*legs);
  f.min_ground_stability_margin = number_at(j, "min_ground_stability_margin");
  if (const auto legs = number_at(j, "min_grounded_legs")) f.min_grounded_legs = static_cast<int>(*legs);
  f.first_fault_time = number_at(j, "first_fault_time");
  if (const auto it = j.find("injected_faults"); it != j.end() && it->is_array())
    f.injected_faults = static_cast<int>(it->size());
  return f;
}

std::string result_to_json(const Result& r) {
  ordered_json j;
  j["id"] = r.id;
  if (r.exit.kind == Exit::Kind::kCode) j["exit"] = r.exit.value;
  else j["exit"] = r.exit.text();
  j["wall_s"] = r.wall_s;
  j["cpu_s"] = r.cpu_s;
  ordered_json report;
  if (!parse_json(r.report_json, report, nullptr) || !report.is_object()) report = nullptr;
  j["report"] = report;
  if (!r.report_error.empty()) j["report_error"] = r.report_error;
  ordered_json files = ordered_json::object();
  files["dir"] = r.dir;
  for (const auto& [name, path] : r.files) files[name] = path;
  j["files"] = files;
  j["command"] = r.command;
  j["host"] = r.host;
  j["run"] = ordered_json::parse(run_to_json(r.run));
  return j.dump();
}

bool parse_result(const std::string& line, Result& out, std::string* why) {
  ordered_json j;
  std::string err;
  if (!parse_json(line, j, &err)) {
    if (why) *why = "not JSON: " + err;
    return false;
  }
  if (!j.is_object()) {
    if (why) *why = "a result is a JSON object, got " + json_excerpt(j);
    return false;
  }
  Result r;
  for (const char* key : {"id", "exit", "wall_s", "cpu_s", "report", "files", "command", "run"})
    if (!j.contains(key)) return bad(why, key, "missing");
  if (!j["id"].is_string()) return bad(why, "id", "wants a string, got " + json_excerpt(j["id"]));
  r.id = j["id"].get<std::string>();
  const ordered_json& e = j["exit"];
  if (e.is_number_integer()) {
    r.exit = {Exit::Kind::kCode, e.get<int>()};
  } else if (e.is_string() && e.get<std::string>() == "timeout") {
    r.exit = {Exit::Kind::kTimeout, 0};
  } else if (e.is_string() && e.get<std::string>().rfind("signal ", 0) == 0) {
    const std::string n = e.get<std::string>().substr(7);
    char* end = nullptr;
    const long s = std::strtol(n.c_str(), &end, 10);
    if (n.empty() || *end != '\0' || s < 1 || s > 64) return bad(why, "exit", "'" + e.get<std::string>() + "' names no signal");
    r.exit = {Exit::Kind::kSignal, static_cast<int>(s)};
  } else {
    return bad(why, "exit", "wants an exit code, \"timeout\" or \"signal N\", got " + json_excerpt(e));
  }
  for (const char* key : {"wall_s", "cpu_s"})
    if (!j[key].is_number()) return bad(why, key, "wants a number of seconds, got " + json_excerpt(j[key]));
  r.wall_s = j["wall_s"].get<double>();
  r.cpu_s = j["cpu_s"].get<double>();
  const ordered_json& rep = j["report"];
  if (!rep.is_null() && !rep.is_object()) return bad(why, "report", "wants an object or null, got " + json_excerpt(rep));
  r.report_json = rep.dump();
  r.report = report_facts(r.report_json);
  if (const auto it = j.find("report_error"); it != j.end() && it->is_string()) r.report_error = it->get<std::string>();
  const ordered_json& files = j["files"];
  if (!files.is_object()) return bad(why, "files", "wants an object, got " + json_excerpt(files));
  for (auto it = files.begin(); it != files.end(); ++it) {
    if (!it->is_string()) return bad(why, "files." + it.key(), "wants a path, got " + json_excerpt(*it));
    if (it.key() == "dir") r.dir = it->get<std::string>();
    else r.files.emplace_back(it.key(), it->get<std::string>());
  }
  if (!j["command"].is_string()) return bad(why, "command", "wants a string, got " + json_excerpt(j["command"]));
  r.command = j["command"].get<std::string>();
  if (const auto it = j.find("host"); it != j.end() && it->is_string()) r.host = it->get<std::string>();
  std::string run_err;
  if (!parse_run(j["run"].dump(), r.run, &run_err)) {
    if (why) *why = "run: " + run_err;
    return false;
  }
  if (r.run.id != r.id) return bad(why, "run.id", "'" + r.run.id + "' is not the result's id '" + r.id + "'");
  out = std::move(r);
  return true;
}

bool parse_results(const std::string& text, const std::string& name, std::vector<Result>& out,
                   std::size_t* torn_bytes, std::string* why) {
  std::vector<Result> results;
  if (torn_bytes) *torn_bytes = 0;
  std::size_t pos = 0;
  int n = 0;
  while (pos < text.size()) {
    ++n;
    const std::size_t nl = text.find('\n', pos);
    const bool last = nl == std::string::npos;
    std::string line = text.substr(pos, last ? std::string::npos : nl - pos);
    const std::size_t begin = pos;
    pos = last ? text.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    Result r;
    std::string err;
    if (!parse_result(line, r, &err)) {
      if (last) {  // a write cut short: the run is not done
        if (torn_bytes) *torn_bytes = text.size() - begin;
        break;
      }
      if (why) *why = name + ":" + std::to_string(n) + ": " + err;
      return false;
    }
    results.push_back(std::move(r));
  }
  out = std::move(results);
  return true;
}

bool load_results(const std::string& path, std::vector<Result>& out, std::size_t* torn_bytes, std::string* why) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    out.clear();
    if (torn_bytes) *torn_bytes = 0;
    return true;
  }
  std::string text;
  if (!read_text_file(path, text, why)) return false;
  return parse_results(text, path, out, torn_bytes, why);
}

std::set<std::string> result_ids(const std::vector<Result>& results) {
  std::set<std::string> ids;
  for (const Result& r : results) ids.insert(r.id);
  return ids;
}

}  // namespace hexplorer::campaign
