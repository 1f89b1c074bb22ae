#include "hexplorer/campaign/summary_plots.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <utility>

#include "hexplorer/plot/plot.hpp"

namespace hexplorer::campaign {

namespace {

constexpr int kOutcomes = 7;

plot::Color outcome_color(Outcome o) {
  switch (o) {
    case Outcome::kClean: return plot::kGreen;
    case Outcome::kMarginal: return plot::kBlue;
    case Outcome::kHalted: return plot::kOrange;
    case Outcome::kFell: return plot::kRed;
    case Outcome::kTimeout: return plot::kPurple;
    case Outcome::kCrash: return plot::kBrown;
    case Outcome::kError: return plot::kGrey;
  }
  return plot::kBlack;
}

plot::Marker outcome_marker(Outcome o) {
  return o == Outcome::kClean ? plot::Marker::kCircle : o == Outcome::kMarginal ? plot::Marker::kSquare
                                                                               : plot::Marker::kCross;
}

/// Points (x, y) of each outcome, drawn as one labelled series an outcome.
struct Scatter {
  std::array<std::vector<double>, kOutcomes> x, y;
  void add(Outcome o, double px, double py) {
    x[static_cast<std::size_t>(o)].push_back(px);
    y[static_cast<std::size_t>(o)].push_back(py);
  }
  bool empty() const {
    for (const auto& v : x)
      if (!v.empty()) return false;
    return true;
  }
  void draw(plot::Axes& ax) const {
    for (int k = 0; k < kOutcomes; ++k) {
      const auto o = static_cast<Outcome>(k);
      const auto i = static_cast<std::size_t>(k);
      if (x[i].empty()) continue;
      ax.points(x[i], y[i],
                {.color = outcome_color(o), .marker = outcome_marker(o), .size = 7.0,
                 .label = std::string(outcome_name(o)) + " (" + std::to_string(x[i].size()) + ")"});
    }
  }
};

/// y limits [lo, hi] of `y` (and 0) with room above for the legend (top right).
std::pair<double, double> with_legend_room(const std::array<std::vector<double>, kOutcomes>& y) {
  double lo = 0.0, hi = 0.0;
  for (const auto& v : y)
    for (double x : v) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  const double span = std::max(hi - lo, 1e-3);
  return {lo - 0.05 * span, hi + 0.4 * span};
}

/// An axes with nothing to show says so instead of drawing empty.
void say_empty(plot::Axes& ax, const std::string& text) {
  ax.xlim(0.0, 1.0).ylim(0.0, 1.0).legend(plot::LegendPosition::kNone);
  ax.text(0.5, 0.5, text, {.size = 14.0, .anchor_x = 0.5, .anchor_y = 0.5});
}

}  // namespace

bool write_summary_plots(const std::vector<Result>& results, const std::string& dir, std::vector<PlotLink>& written,
                         std::string* why, const CleanRule& rule) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    if (why) *why = dir + ": cannot make the plots folder: " + ec.message();
    return false;
  }
  Scatter hs, hm, fw, fm;
  double top_speed = 0.0;  // the speed axis starts at 0
  for (const Result& r : results) {
    const Outcome o = classify(r, nullptr, rule);
    const CommandRow c = dominant_command(r.run);
    hs.add(o, heading_deg(c), speed(c));
    top_speed = std::max(top_speed, speed(c));
    const std::optional<double>& sm = rule_margin(r.report, rule);
    if (sm) hm.add(o, heading_deg(c), *sm);
    if (r.run.world.friction) {
      fw.add(o, *r.run.world.friction, r.run.world.mass_scale.value_or(1.0));
      if (sm) fm.add(o, *r.run.world.friction, *sm);
    }
  }
  {
    plot::Figure fig(1400, 560, 1, 2);
    fig.suptitle("Outcome against the command (" + std::to_string(results.size()) + " runs)");
    plot::Axes& a = fig.axes(0, 0);
    a.title("Heading and speed").xlabel("heading atan2(v_z, v_x) [deg]").ylabel("speed [m/s]").xlim(-10.0, 370.0);
    a.ylim(0.0, std::max(1e-3, 1.4 * top_speed));
    a.xticks({0, 60, 120, 180, 240, 300, 360}, {"0", "60", "120", "180", "240", "300", "360"});
    hs.draw(a);
    plot::Axes& b = fig.axes(0, 1);
    b.title("Smallest stability margin").xlabel("heading [deg]").ylabel("min S_M").xlim(-10.0, 370.0);
    b.xticks({0, 60, 120, 180, 240, 300, 360}, {"0", "60", "120", "180", "240", "300", "360"});
    if (hm.empty()) say_empty(b, "no run left a report with S_M");
    else {
      const auto [lo, hi] = with_legend_room(hm.y);
      b.ylim(lo, hi);
      hm.draw(b);
      b.hline(0.0, {.color = plot::kGrey, .width = 1.0, .dash = plot::Dash::kDashed});
    }
    const std::string path = (fs::path(dir) / "outcome_heading_speed.png").string();
    if (!fig.save_png(path, why)) return false;
    written.push_back({"Outcome against heading and speed", path});
  }
  {
    plot::Figure fig(1400, 560, 1, 2);
    fig.suptitle("Outcome against the world (runs that set world.friction)");
    plot::Axes& a = fig.axes(0, 0);
    a.title("Friction and mass scale").xlabel("friction coefficient").ylabel("mass scale");
    plot::Axes& b = fig.axes(0, 1);
    b.title("Smallest stability margin").xlabel("friction coefficient").ylabel("min S_M");
    if (fw.empty()) {
      say_empty(a, "no run sets world.friction");
      say_empty(b, "no run sets world.friction");
    } else {
      a.xlim(ranges::kFriction.lo - 0.05, ranges::kFriction.hi + 0.05)
          .ylim(ranges::kMassScale.lo - 0.05, ranges::kMassScale.hi + 0.2);
      fw.draw(a);
      b.xlim(ranges::kFriction.lo - 0.05, ranges::kFriction.hi + 0.05);
      if (fm.empty()) {
        say_empty(b, "no such run left a report with S_M");
      } else {
        const auto [lo, hi] = with_legend_room(fm.y);
        b.ylim(lo, hi);
        fm.draw(b);
      }
    }
    const std::string path = (fs::path(dir) / "outcome_world.png").string();
    if (!fig.save_png(path, why)) return false;
    written.push_back({"Outcome against friction and mass scale", path});
  }
  return true;
}

}  // namespace hexplorer::campaign
