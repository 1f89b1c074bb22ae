// The renderer's text overlay (overlay.hpp): Cairo on the frame the scene drew.
#include "overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "foot_marking.hpp"
#include "palette.hpp"

namespace hexplorer::render {
namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

void draw_overlay(cairo_surface_t* surface, const RenderOptions& opt, const sim::TelemetryRow& row,
                  const std::string& command) {
  cairo_surface_mark_dirty(surface);
  cairo_t* cr = cairo_create(surface);
  const double fs = std::max(9.0, opt.height / 34.0);
  cairo_select_font_face(cr, "DejaVu Sans Mono", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, fs);
  char buf[256];
  std::array<std::string, 5> lines;
  std::size_t n = 0;
  if (!opt.title.empty()) lines[n++] = opt.title;
  std::snprintf(buf, sizeof buf, "t = %7.2f s", row.t);
  lines[n++] = buf;
  if (command.empty()) {
    std::snprintf(buf, sizeof buf, "command  vx %+.3f m/s  vz %+.3f m/s  \u03c9y %+.3f rad/s",
                  row.cmd_vx, row.cmd_vz, row.cmd_wy);
    lines[n++] = buf;
  } else {
    lines[n++] = "command  " + command;
  }
  std::snprintf(buf, sizeof buf, "\u03b2 = %.3f   \u03b1 = %+6.1f\u00b0   S_M = %+.3f", row.beta,
                std::remainder(row.alpha, 2.0 * kPi) * 180.0 / kPi, row.stability_margin);  // (−180°, 180°]
  lines[n++] = buf;
  if (row.parked_leg != 0) {
    std::snprintf(buf, sizeof buf, row.legs_active == 5 ? "leg %d parked: walking on five legs"
                                                        : "leg %d fault: changing to five legs", row.parked_leg);
    lines[n++] = buf;
  }
  double wmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, lines[i].c_str(), &ext);
    wmax = std::max(wmax, ext.x_advance);
  }
  const double pad = 0.5 * fs, lh = 1.35 * fs;
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.55);
  cairo_rectangle(cr, pad, pad, wmax + 2 * pad, static_cast<double>(n) * lh + pad);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    cairo_move_to(cr, 2 * pad, pad + (static_cast<double>(i) + 1.0) * lh - 0.25 * fs);
    cairo_show_text(cr, lines[i].c_str());
  }
  // Legend, bottom left.
  const double lx = pad, ly = opt.height - pad - 1.5 * lh;
  // Red and blue feet and the polygon, named by the rule that picked them.
  const FootLegend words = foot_legend(opt.feet);
  const char* bearing = words.bearing;
  const char* not_bearing = words.not_bearing;
  const char* polygon = words.polygon;
  const char* com = "projected COM";
  // A parked leg (walking on five legs) is drawn in its own colour: named once one is.
  const bool parked = row.parked_leg != 0;
  const char* parked_words = "parked leg";
  cairo_text_extents_t e1, e2, e3, e4, e5{};
  cairo_text_extents(cr, bearing, &e1);
  cairo_text_extents(cr, not_bearing, &e2);
  cairo_text_extents(cr, polygon, &e3);
  cairo_text_extents(cr, com, &e4);
  if (parked) cairo_text_extents(cr, parked_words, &e5);
  const double sw = 1.6 * fs;  // swatch and gap
  const double total = 4 * sw + e1.x_advance + e2.x_advance + e3.x_advance + e4.x_advance + 3 * fs;
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.7);
  cairo_rectangle(cr, lx, ly, total + 2 * pad, 1.5 * lh);
  cairo_fill(cr);
  double x = lx + pad;
  const double cy = ly + 0.75 * lh;
  const auto label = [&](const char* s, const cairo_text_extents_t& e) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x, cy + 0.35 * fs);
    cairo_show_text(cr, s);
    x += e.x_advance + fs;
  };
  cairo_set_source_rgb(cr, kBearingFoot.r, kBearingFoot.g, kBearingFoot.b);
  cairo_arc(cr, x + 0.5 * fs, cy, 0.4 * fs, 0, 2 * kPi);
  cairo_fill(cr);
  x += sw;
  label(bearing, e1);
  cairo_set_source_rgb(cr, kFreeFoot.r, kFreeFoot.g, kFreeFoot.b);
  cairo_arc(cr, x + 0.5 * fs, cy, 0.4 * fs, 0, 2 * kPi);
  cairo_fill(cr);
  x += sw;
  label(not_bearing, e2);
  cairo_set_source_rgba(cr, kPolygon.r, kPolygon.g, kPolygon.b, 0.4);
  cairo_rectangle(cr, x, cy - 0.4 * fs, fs, 0.8 * fs);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, kPolygon.r, kPolygon.g, kPolygon.b);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  x += sw;
  label(polygon, e3);
  cairo_set_source_rgb(cr, kCom.r, kCom.g, kCom.b);
  cairo_arc(cr, x + 0.5 * fs, cy, 0.3 * fs, 0, 2 * kPi);
  cairo_fill(cr);
  x += sw;
  label(com, e4);
  if (parked) {  // its own row above the legend: the row below fills a 1280-pixel frame
    const double py = ly - 1.5 * lh - 0.5 * pad;
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.7);
    cairo_rectangle(cr, lx, py, sw + e5.x_advance + 2 * pad, 1.5 * lh);
    cairo_fill(cr);
    x = lx + pad;
    const double pcy = py + 0.75 * lh;
    cairo_set_source_rgb(cr, kParkedLeg.r, kParkedLeg.g, kParkedLeg.b);
    cairo_rectangle(cr, x, pcy - 0.2 * fs, fs, 0.4 * fs);
    cairo_fill(cr);
    x += sw;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x, pcy + 0.35 * fs);
    cairo_show_text(cr, parked_words);
  }
  cairo_destroy(cr);
  cairo_surface_flush(surface);
}

}  // namespace hexplorer::render
