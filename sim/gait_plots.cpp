#include "hexplorer/sim/gait_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/gait/stability_margin.hpp"
#include "hexplorer/plot/plot.hpp"

namespace hexplorer::sim {

namespace {

/// The figure as a PNG at `path`, whole or not at all (cli::OutputFile).
bool save(const plot::Figure& fig, const std::string& path, std::string* why) {
  cli::OutputFile out;
  return out.open(path, "plot", why, /*stream=*/false) && fig.save_png(out.writing_path(), why) && out.commit(why);
}

/// The five-leg degraded mode's transition on a time axis: the fault (the leg parked from
/// then on) and the five-leg walk's start, as labelled vertical lines; nothing without one.
void mark_degraded(plot::Axes& ax, const std::vector<TelemetryRow>& rows) {
  for (const TelemetryRow& r : rows)
    if (r.parked_leg != 0) {
      ax.vline(r.t, {.color = plot::kOrange, .width = 1.5, .dash = plot::Dash::kDashed,
                     .label = fmt::format("leg {} fault: parking", r.parked_leg)});
      break;
    }
  for (const TelemetryRow& r : rows)
    if (r.legs_active == 5) {
      ax.vline(r.t, {.color = plot::kGreen, .width = 1.5, .dash = plot::Dash::kDashed, .label = "five legs walk"});
      break;
    }
}

bool gait_diagram(const std::string& path, const std::vector<TelemetryRow>& rows,
                  const std::string& title, std::string* why) {
  plot::Figure fig(1100, 520);
  plot::Axes& ax = fig.axes();
  ax.title("Gait diagram: support phases (bars) — " + title).xlabel("t [s]").ylabel("");
  std::vector<double> at;
  std::vector<std::string> labels;
  for (LegSlot i : kLegSlots) {
    const double y = kNumLegs - i.value();  // the top row is leg 1
    at.push_back(y);
    labels.push_back(fmt::format("leg {}", i.number().value()));
    double start = 0.0;
    bool in = false;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const bool s = rows[k].legs[i.index()].support;
      if (s && !in) {
        start = rows[k].t;
        in = true;
      }
      if ((!s || k + 1 == rows.size()) && in) {
        ax.rect(start, rows[k].t, y - 0.35, y + 0.35,
                {.fill = plot::with_alpha(plot::kRed, 0.75), .edge = plot::kRed, .edge_width = 0.6});
        in = false;
      }
    }
  }
  // The parked leg, from its fault on: a grey bar (no support).
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].parked_leg != 0) {
      const double y = kNumLegs - (rows[k].parked_leg - 1);
      ax.rect(rows[k].t, rows.back().t, y - 0.12, y + 0.12,
              {.fill = plot::with_alpha(plot::kGrey, 0.6), .edge = plot::kGrey, .edge_width = 0.6});
      break;
    }
  mark_degraded(ax, rows);
  const bool degraded = !rows.empty() && rows.back().parked_leg != 0;
  ax.yticks(at, labels).ylim(0.4, 6.6).legend(degraded ? plot::LegendPosition::kTopRight : plot::LegendPosition::kNone);
  if (!rows.empty()) ax.xlim(rows.front().t, rows.back().t);
  return save(fig, path, why);
}

bool foot_in_leg_frame(const std::string& path, const std::vector<TelemetryRow>& rows,
                       const RobotModel& robot, std::string* why) {
  std::vector<double> t, x, y, z;
  const LegModel& leg = robot.legs[0];
  for (const TelemetryRow& r : rows) {
    BodyPose X;
    X.x = r.body_x;
    X.z = r.body_z;
    X.yaw = r.body_yaw;
    X.height = r.body_y;
    const Eigen::Vector3d p = leg_from_body(leg, robot.rho, body_from_world(X, r.legs[0].foot_W));
    t.push_back(r.t);
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
  }
  plot::Figure fig(1100, 800, 3, 1);
  fig.axes(0).title("Foot 1 in the leg-1 frame").ylabel("x [m]").line(t, x, {.color = plot::kBlue});
  fig.axes(1).ylabel("y [m]").line(t, y, {.color = plot::kGreen});
  fig.axes(2).ylabel("z [m]").xlabel("t [s]").line(t, z, {.color = plot::kOrange});
  // Shade the support phases on each panel.
  for (int a = 0; a < 3; ++a) {
    plot::Axes& ax = fig.axes(a);
    ax.legend(plot::LegendPosition::kNone);
    double start = 0.0;
    bool in = false;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const bool s = rows[k].legs[0].support;
      if (s && !in) {
        start = rows[k].t;
        in = true;
      }
      if ((!s || k + 1 == rows.size()) && in) {
        ax.vline(start, {.color = plot::with_alpha(plot::kRed, 0.35), .width = 1.0, .dash = plot::Dash::kDotted});
        ax.vline(rows[k].t, {.color = plot::with_alpha(plot::kGrey, 0.35), .width = 1.0, .dash = plot::Dash::kDotted});
        in = false;
      }
    }
  }
  return save(fig, path, why);
}

bool body_path(const std::string& path, const std::vector<TelemetryRow>& rows, std::string* why) {
  plot::Figure fig(1000, 900);
  plot::Axes& ax = fig.axes();
  // Seen from above (+y toward the viewer) z = x × y points down the page: plot −z upward.
  ax.title("Body path seen from above, support polygons at six instants")
      .xlabel("x [m]")
      .ylabel("-z [m]");
  ax.equal_aspect(true);
  std::vector<double> bx, bz;
  for (const TelemetryRow& r : rows) {
    bx.push_back(r.body_x);
    bz.push_back(-r.body_z);
  }
  const int n_snap = 6;
  for (int s = 0; s < n_snap && !rows.empty(); ++s) {
    const TelemetryRow& r = rows[(rows.size() - 1) * static_cast<std::size_t>(s) / (n_snap - 1)];
    std::array<gait::GroundPoint<double>, 6> feet{};
    std::array<bool, 6> sup{};
    std::vector<double> fx, fz, tx, tz;
    for (std::size_t i = 0; i < 6; ++i) {
      feet[i] = gait::GroundPoint<double>(r.legs[i].foot_W.x(), -r.legs[i].foot_W.z());
      sup[i] = r.legs[i].contact;
      (sup[i] ? fx : tx).push_back(feet[i](0));
      (sup[i] ? fz : tz).push_back(feet[i](1));
    }
    const gait::SupportPolygon<double> poly = gait::support_polygon(feet, sup);
    std::vector<double> px, pz;
    for (std::size_t k = 0; k < poly.size; ++k) {
      px.push_back(poly.vertex[k](0));
      pz.push_back(poly.vertex[k](1));
    }
    const bool first = s == 0;
    if (px.size() >= 3)
      ax.polygon(px, pz, {.fill = plot::with_alpha(plot::kRed, 0.10), .edge = plot::kRed,
                          .edge_width = 1.0, .label = first ? "support polygon" : ""});
    ax.points(fx, fz, {.color = plot::kRed, .marker = plot::Marker::kCircle, .size = 6,
                       .label = first ? "foot on the ground" : ""});
    ax.points(tx, tz, {.color = plot::kBlue, .marker = plot::Marker::kTriangle, .size = 6,
                       .label = first ? "foot in the air" : ""});
    ax.points({r.body_x}, {-r.body_z}, {.color = plot::kBlack, .marker = plot::Marker::kCross, .size = 8,
                                       .label = first ? "body centre (COM)" : ""});
    ax.text(r.body_x, -r.body_z, fmt::format(" t={:.1f}s", r.t), {.size = 11});
  }
  ax.line(bx, bz, {.color = plot::kBlack, .width = 1.5, .label = "body path"});
  ax.legend(plot::LegendPosition::kTopLeft);
  return save(fig, path, why);
}

bool stability(const std::string& path, const std::vector<TelemetryRow>& rows, std::string* why) {
  std::vector<double> t, s;
  for (const TelemetryRow& r : rows) {
    t.push_back(r.t);
    s.push_back(r.stability_margin);
  }
  plot::Figure fig(1100, 450);
  fig.axes().title("Stability margin S_M (distance from COM to the support polygon's nearest edge / foothold radius)")
      .xlabel("t [s]").ylabel("S_M").line(t, s, {.color = plot::kPurple, .label = "S_M"})
      .hline(0.0, {.color = plot::kRed, .width = 1.0, .dash = plot::Dash::kDashed, .label = "0 (unstable)"});
  mark_degraded(fig.axes(), rows);
  return save(fig, path, why);
}

}  // namespace

bool write_gait_plots(const std::string& dir, const std::vector<TelemetryRow>& rows,
                      const RobotModel& robot, const std::string& title, std::string* why) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    if (why) *why = dir + ": cannot create: " + ec.message();
    return false;
  }
  const std::filesystem::path d(dir);
  return gait_diagram((d / "gait_diagram.png").string(), rows, title, why) &&
         foot_in_leg_frame((d / "foot1_leg_frame.png").string(), rows, robot, why) &&
         body_path((d / "body_path.png").string(), rows, why) &&
         stability((d / "stability_margin.png").string(), rows, why);
}

}  // namespace hexplorer::sim
