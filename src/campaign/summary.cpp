#include "hexplorer/campaign/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include "hexplorer/campaign/command_line.hpp"

namespace hexplorer::campaign {

namespace {

namespace fs = std::filesystem;

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string opt_fixed(const std::optional<double>& v, int decimals, double scale = 1.0) {
  return v ? fixed(*v * scale, decimals) : "—";
}

/// Table cells: a '|' would end the cell.
std::string cell(std::string s) {
  for (std::size_t k = s.find('|'); k != std::string::npos; k = s.find('|', k + 2)) s.replace(k, 1, "\\|");
  return s;
}

/// The last non-empty line of a run's stderr (what a failed process said last).
std::string last_stderr_line(const Result& r, const std::string& campaign_dir) {
  for (const auto& [name, path] : r.files) {
    if (name != "stderr") continue;
    std::ifstream f(fs::path(campaign_dir) / path);
    std::string line, last;
    while (std::getline(f, line))
      // CLI11 ends its refusals with this line; the one before says what was refused.
      if (line.find_first_not_of(" \t\r") != std::string::npos && line.rfind("Run with --help", 0) != 0) last = line;
    if (last.size() > 160) last = last.substr(0, 157) + "...";
    return last;
  }
  return std::string();
}

std::string exit_detail(const Result& r) {
  switch (r.exit.kind) {
    case Exit::Kind::kTimeout: return "killed at the time limit";
    case Exit::Kind::kSignal: return "ended by signal " + std::to_string(r.exit.value);
    case Exit::Kind::kCode: break;
  }
  return "exit " + std::to_string(r.exit.value);
}

bool by_ground(const ReportFacts& f, const CleanRule& rule) {
  return !rule.over_switches && f.min_ground_stability_margin && f.min_grounded_legs;
}

}  // namespace

const std::optional<double>& rule_margin(const ReportFacts& f, const CleanRule& rule) {
  return by_ground(f, rule) ? f.min_ground_stability_margin : f.min_stability_margin;
}

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kClean: return "clean";
    case Outcome::kMarginal: return "marginal";
    case Outcome::kHalted: return "halted";
    case Outcome::kFell: return "fell";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kCrash: return "crash";
    case Outcome::kError: return "error";
  }
  return "?";
}

Outcome classify(const Result& r, std::string* detail, const CleanRule& rule) {
  const auto say = [&](Outcome o, const std::string& d) {
    if (detail) *detail = d;
    return o;
  };
  const ReportFacts& f = r.report;
  if (r.exit.kind == Exit::Kind::kTimeout) return say(Outcome::kTimeout, exit_detail(r));
  if (r.exit.kind == Exit::Kind::kSignal) return say(Outcome::kCrash, exit_detail(r));
  // A fall or a halt is the walk's outcome whatever the exit code says about it.
  if (f.present && f.fell) return say(Outcome::kFell, f.halt_reason.empty() ? "fell" : "fell: " + f.halt_reason);
  if (f.present && f.halted && r.exit.value <= 1)
    return say(Outcome::kHalted, f.halt_reason + (f.halt_time ? " at t = " + fixed(*f.halt_time, 2) + " s" : ""));
  if (r.exit.value != 0 || !f.present || f.interrupted)
    return say(Outcome::kError, exit_detail(r) + (!f.present ? ", no report" : f.interrupted ? ", interrupted" : ""));
  // A leg fault the run did not inject is a verdict of the robot's own watches: a false one,
  // or a drive the world overloads; the walk may go on (a parked leg, on five), never clean.
  if (f.first_fault_time && f.injected_faults && *f.injected_faults == 0)
    return say(Outcome::kMarginal, "a leg fault told at t = " + fixed(*f.first_fault_time, 2) + " s, none injected");
  const bool grounded = by_ground(f, rule);
  const std::optional<double>& margin = rule_margin(f, rule);
  const std::optional<int>& feet = grounded ? f.min_grounded_legs : f.min_support_legs;
  const std::string over = grounded ? " (grounded feet)" : " (closed switches)";
  if (!margin || !(*margin > 0.0)) return say(Outcome::kMarginal, "min S_M " + opt_fixed(margin, 3) + " <= 0" + over);
  // The plant backend holds the body on a stand: no foot touches a ground, none can slip.
  const bool ground = r.run.backend != "plant";
  if (ground && feet && *feet < rule.min_support_legs)
    return say(Outcome::kMarginal, std::to_string(*feet) + " feet down at a tick (want >= " +
                                       std::to_string(rule.min_support_legs) + ")" + over);
  if (ground && f.mean_support_slip_m && *f.mean_support_slip_m > rule.max_mean_slip_m)
    return say(Outcome::kMarginal, "slip " + fixed(*f.mean_support_slip_m * 1e3, 2) + " mm a step (want <= " +
                                       fixed(rule.max_mean_slip_m * 1e3, 1) + " mm)");
  return say(Outcome::kClean, "");
}

int CleanCount::required(double fraction) const {
  // The 1e-9 keeps a product that is a whole number in exact arithmetic (0.99 · 500) whole.
  return static_cast<int>(std::ceil(fraction * runs - 1e-9));
}

bool CleanCount::meets(double fraction) const { return runs > 0 && clean >= required(fraction); }

CleanCount count_clean(const std::vector<Result>& results, const CleanRule& rule) {
  CleanCount c;
  for (const Result& r : results) {
    ++c.runs;
    std::string detail;
    const Outcome o = classify(r, &detail, rule);
    if (o == Outcome::kClean)
      ++c.clean;
    else
      c.not_clean.emplace_back(r.id, std::string(outcome_name(o)) + (detail.empty() ? "" : ": " + detail));
  }
  return c;
}

CommandRow dominant_command(const Run& run) {
  if (run.commands.empty()) return CommandRow{};
  std::size_t best = 0;
  double best_len = -1.0;
  for (std::size_t k = 0; k < run.commands.size(); ++k) {
    const double end = k + 1 < run.commands.size() ? run.commands[k + 1].t : run.duration;
    const double len = end - run.commands[k].t;
    if (len > best_len) {
      best_len = len;
      best = k;
    }
  }
  return run.commands[best];
}

double heading_deg(const CommandRow& c) {
  double a = std::atan2(c.vz, c.vx) * 180.0 / std::numbers::pi;
  if (a < 0.0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

double speed(const CommandRow& c) { return std::hypot(c.vx, c.vz); }

bool load_campaign_results(const std::string& dir, CampaignResults& out, std::string* why) {
  CampaignResults c;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (why) *why = dir + ": not a folder";
    return false;
  }
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (e.is_regular_file() && n.rfind("results", 0) == 0 && n.size() > 6 && n.substr(n.size() - 6) == ".jsonl")
      paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) {
    if (why) *why = dir + ": no results*.jsonl (run the campaign first: hexplorer-campaign run MANIFEST --out " + dir + ")";
    return false;
  }
  std::set<std::string> seen;
  for (const fs::path& p : paths) {
    std::vector<Result> rs;
    std::size_t torn = 0;
    if (!load_results(p.string(), rs, &torn, why)) return false;
    if (torn > 0) ++c.torn;
    c.sources.push_back(p.filename().string());
    for (Result& r : rs) {
      if (!seen.insert(r.id).second) {
        ++c.duplicates;
        continue;
      }
      c.results.push_back(std::move(r));
    }
  }
  out = std::move(c);
  return true;
}

GroupStats group_stats(const std::string& name, const std::vector<const Result*>& runs, const CleanRule& rule) {
  GroupStats g;
  g.name = name;
  double slip_sum = 0.0, dist_sum = 0.0;
  int slips = 0, dists = 0;
  for (const Result* r : runs) {
    ++g.runs;
    switch (classify(*r, nullptr, rule)) {
      case Outcome::kClean: ++g.clean; break;
      case Outcome::kMarginal: ++g.marginal; break;
      case Outcome::kHalted: ++g.halted; break;
      case Outcome::kFell: ++g.fell; break;
      case Outcome::kTimeout: ++g.timeout; break;
      case Outcome::kCrash: ++g.crash; break;
      case Outcome::kError: ++g.error; break;
    }
    const ReportFacts& f = r->report;
    if (const std::optional<double>& m = rule_margin(f, rule))
      g.min_stability_margin = std::min(g.min_stability_margin.value_or(*m), *m);
    if (f.min_stability_margin)
      g.min_switch_margin = std::min(g.min_switch_margin.value_or(*f.min_stability_margin), *f.min_stability_margin);
    if (f.mean_support_slip_m) {
      slip_sum += *f.mean_support_slip_m;
      ++slips;
    }
    if (f.distance_m) {
      dist_sum += *f.distance_m;
      ++dists;
    }
    g.wall_s += r->wall_s;
    g.cpu_s += r->cpu_s;
    g.wall_max_s = std::max(g.wall_max_s, r->wall_s);
  }
  if (slips > 0) g.mean_slip_m = slip_sum / slips;
  if (dists > 0) g.mean_distance_m = dist_sum / dists;
  return g;
}

std::string replay_line(const Result& r, const std::string& campaign_dir) {
  const std::string dir = (fs::path(campaign_dir) / (r.dir.empty() ? r.id : r.dir)).lexically_normal().string();
  return "(cd " + shell_quote(dir) + " && " + r.command + ")";
}

std::string summary_markdown(const CampaignResults& c, const SummaryOptions& o) {
  const CleanRule& rule = o.rule;
  std::string md = "# Campaign summary\n\n";
  md += std::to_string(c.results.size()) + " runs from ";
  for (std::size_t k = 0; k < c.sources.size(); ++k) md += (k ? ", " : "") + std::string("`") + c.sources[k] + "`";
  md += " in `" + o.campaign_dir + "`";
  if (c.duplicates > 0) md += "; " + std::to_string(c.duplicates) + " repeated ids left out (the first result kept)";
  if (c.torn > 0) md += "; " + std::to_string(c.torn) + " torn last lines left out";
  md += ".\n\n";
  md += "A run is **clean** when its process exited 0, its report says it neither fell nor halted, its smallest "
        "stability margin S_M was above 0, and, where the report carries them and the robot walks on a ground (not the "
        "plant backend's stand), at least " +
        std::to_string(rule.min_support_legs) + " feet were down at every tick and the feet slipped at most " +
        fixed(rule.max_mean_slip_m * 1e3, 1) + " mm a step on average (`mean_support_slip_m`). " +
        (rule.over_switches
             ? std::string("S_M and the feet down are over the closed contact switches (`min_stability_margin`, "
                           "`min_support_legs`). ")
             : std::string("S_M and the feet down are over the feet the ground carries (`min_ground_stability_margin`, "
                           "`min_grounded_legs`) where the report has them, else over the closed contact switches; "
                           "the table's last S_M column is the switches' for every run. ")) +
        "*Marginal*: exit 0, "
        "no fall or halt, but one of those bounds missed. *Timeout*: killed at the time limit. *Crash*: ended by "
        "a signal. *Error*: any other exit, no report, or interrupted (2, or 100–114 from its option parser: the "
        "simulation refused its arguments; 127: it could not be started; 130, 143: it was stopped).\n\n";

  // Groups: all, by backend, by command kind.
  std::vector<const Result*> all;
  std::map<std::string, std::vector<const Result*>> by_backend, by_kind;
  for (const Result& r : c.results) {
    all.push_back(&r);
    by_backend["backend " + r.run.backend].push_back(&r);
    by_kind[r.run.schedule ? "schedules" : "constant commands"].push_back(&r);
  }
  std::vector<GroupStats> groups{group_stats("all runs", all, rule)};
  for (const auto* m : {&by_backend, &by_kind})
    if (m->size() > 1)
      for (const auto& [name, rs] : *m) groups.push_back(group_stats(name, rs, rule));
  md += "## Outcomes\n\n";
  md += "| group | runs | clean | marginal | halted | fell | timeout | crash | error | min S_M | mean slip per step [mm] "
        "| mean distance [m] | min S_M, switches |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const GroupStats& g : groups)
    md += "| " + g.name + " | " + std::to_string(g.runs) + " | " + std::to_string(g.clean) + " | " +
          std::to_string(g.marginal) + " | " + std::to_string(g.halted) + " | " + std::to_string(g.fell) + " | " +
          std::to_string(g.timeout) + " | " + std::to_string(g.crash) + " | " + std::to_string(g.error) + " | " +
          opt_fixed(g.min_stability_margin, 3) + " | " + opt_fixed(g.mean_slip_m, 3, 1e3) + " | " +
          opt_fixed(g.mean_distance_m, 3) + " | " + opt_fixed(g.min_switch_margin, 3) + " |\n";
  md += "\n";

  std::map<std::string, std::vector<std::string>> halts;
  for (const Result& r : c.results)
    if (classify(r, nullptr, rule) == Outcome::kHalted)
      halts[r.report.halt_reason.empty() ? "(no reason given)" : r.report.halt_reason].push_back(r.id);
  md += "## Halts by reason\n\n";
  if (halts.empty()) {
    md += "No run halted.\n\n";
  } else {
    md += "| reason | runs | ids |\n|---|---|---|\n";
    for (const auto& [reason, ids] : halts) {
      std::string list;
      for (std::size_t k = 0; k < ids.size() && k < 8; ++k) list += (k ? ", " : "") + ids[k];
      if (ids.size() > 8) list += ", …";
      md += "| " + cell(reason) + " | " + std::to_string(ids.size()) + " | " + list + " |\n";
    }
    md += "\n";
  }

  md += "## Cost\n\n| group | runs | wall mean [s] | wall max [s] | CPU mean [s] | CPU total [s] |\n|---|---|---|---|---|---|\n";
  for (const GroupStats& g : groups) {
    if (g.name.rfind("backend ", 0) != 0 && g.name != "all runs") continue;
    const double n = std::max(1, g.runs);
    md += "| " + g.name + " | " + std::to_string(g.runs) + " | " + fixed(g.wall_s / n, 2) + " | " +
          fixed(g.wall_max_s, 2) + " | " + fixed(g.cpu_s / n, 2) + " | " + fixed(g.cpu_s, 1) + " |\n";
  }
  md += "\n";

  // The worst runs: the ones that did not end clean, worst outcome first; the lowest margins.
  struct Row {
    const Result* r;
    Outcome o;
    std::string detail;
  };
  std::vector<Row> rows;
  for (const Result& r : c.results) {
    Row row{&r, Outcome::kClean, ""};
    row.o = classify(r, &row.detail, rule);
    rows.push_back(row);
  }
  const auto margin = [&](const Row& x) { return rule_margin(x.r->report, rule).value_or(1e9); };
  std::vector<Row> bad;
  for (const Row& x : rows)
    if (x.o != Outcome::kClean) bad.push_back(x);
  std::stable_sort(bad.begin(), bad.end(), [&](const Row& a, const Row& b) {
    if (a.o != b.o) return static_cast<int>(a.o) > static_cast<int>(b.o);
    return margin(a) < margin(b);
  });
  std::vector<Row> low;
  for (const Row& x : rows)
    if (rule_margin(x.r->report, rule)) low.push_back(x);
  std::stable_sort(low.begin(), low.end(), [&](const Row& a, const Row& b) { return margin(a) < margin(b); });
  const std::size_t n_worst = static_cast<std::size_t>(std::max(0, o.worst));
  if (bad.size() > n_worst) bad.resize(n_worst);
  if (low.size() > n_worst) low.resize(n_worst);
  const auto describe = [](const Row& x) {
    const CommandRow cmd = dominant_command(x.r->run);
    return x.r->run.backend + ", " + (x.r->run.schedule ? "schedule, mostly " : "") + "heading " +
           fixed(heading_deg(cmd), 0) + "°, " + fixed(speed(cmd) * 1e3, 1) + " mm/s, ω_y " + fixed(cmd.wy, 3) +
           " rad/s";
  };
  md += "## Worst runs\n\n### Not clean\n\n";
  if (bad.empty()) {
    md += "Every run was clean.\n\n";
  } else {
    md += "| id | outcome | why | min S_M | run |\n|---|---|---|---|---|\n";
    for (const Row& x : bad) {
      std::string why = x.detail;
      if (x.o == Outcome::kError || x.o == Outcome::kCrash || x.o == Outcome::kTimeout) {
        const std::string said = last_stderr_line(*x.r, o.campaign_dir);
        if (!said.empty()) why += ": " + said;
      }
      md += "| " + x.r->id + " | " + outcome_name(x.o) + " | " + cell(why) + " | " +
            opt_fixed(rule_margin(x.r->report, rule), 3) + " | " + describe(x) + " |\n";
    }
    md += "\n";
  }
  md += "### Lowest min S_M\n\n";
  if (low.empty()) {
    md += "No run left a report with S_M.\n\n";
  } else {
    md += "| id | min S_M | outcome | run |\n|---|---|---|---|\n";
    for (const Row& x : low)
      md += "| " + x.r->id + " | " + opt_fixed(rule_margin(x.r->report, rule), 3) + " | " + outcome_name(x.o) +
            " | " + describe(x) + " |\n";
    md += "\n";
  }
  md += "### Replay\n\nEach line runs the run again in its folder, exactly as the campaign ran it (the run's files "
        "are written again).\n\n```sh\n";
  std::set<std::string> listed;
  for (const auto* list : {&bad, &low})
    for (const Row& x : *list) {
      if (!listed.insert(x.r->id).second) continue;
      md += "# " + x.r->id + ": " + outcome_name(x.o) + (x.detail.empty() ? "" : " (" + x.detail + ")") + ", min S_M " +
            opt_fixed(rule_margin(x.r->report, rule), 3) + "\n" + replay_line(*x.r, o.campaign_dir) + "\n";
    }
  md += "```\n";
  if (!o.plots.empty()) {
    md += "\n## Plots\n\n";
    for (const PlotLink& p : o.plots) md += "![" + p.title + "](" + p.path + ")\n\n";
  }
  return md;
}

}  // namespace hexplorer::campaign
