// Cairo back end of hexplorer/plot/plot.hpp.
#include "hexplorer/plot/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <utility>

namespace hexplorer::plot {

enum class ItemKind { kLine, kPolygon, kPoints, kRect, kHLine, kVLine };

struct Axes::Item {
  ItemKind kind = ItemKind::kLine;
  std::vector<double> x, y;
  LineStyle line;
  FillStyle fill;
  PointStyle point;
};

struct Axes::Label {
  double x = 0, y = 0;
  std::string text;
  TextStyle style;
};

Axes::Axes() = default;
Axes::~Axes() = default;
Axes::Axes(const Axes&) = default;
Axes::Axes(Axes&&) noexcept = default;
Axes& Axes::operator=(const Axes&) = default;
Axes& Axes::operator=(Axes&&) noexcept = default;

Color cycle_color(int i) {
  static constexpr Color kCycle[] = {kBlue, kOrange, kGreen, kRed, kPurple, kBrown, kGrey};
  const int n = static_cast<int>(sizeof(kCycle) / sizeof(kCycle[0]));
  return kCycle[((i % n) + n) % n];
}

Axes& Axes::title(std::string t) { title_ = std::move(t); return *this; }
Axes& Axes::xlabel(std::string t) { xlabel_ = std::move(t); return *this; }
Axes& Axes::ylabel(std::string t) { ylabel_ = std::move(t); return *this; }
Axes& Axes::xlim(double lo, double hi) { xlim_set_ = true; x0_ = lo; x1_ = hi; return *this; }
Axes& Axes::ylim(double lo, double hi) { ylim_set_ = true; y0_ = lo; y1_ = hi; return *this; }
Axes& Axes::equal_aspect(bool on) { equal_ = on; return *this; }
Axes& Axes::grid(bool on) { grid_ = on; return *this; }
Axes& Axes::legend(LegendPosition p) { legend_ = p; return *this; }
Axes& Axes::yticks(std::vector<double> at, std::vector<std::string> labels) {
  yt_at_ = std::move(at);
  yt_lab_ = std::move(labels);
  return *this;
}
Axes& Axes::xticks(std::vector<double> at, std::vector<std::string> labels) {
  xt_at_ = std::move(at);
  xt_lab_ = std::move(labels);
  return *this;
}

Axes& Axes::line(const std::vector<double>& x, const std::vector<double>& y, LineStyle s) {
  Item it;
  it.kind = ItemKind::kLine;
  it.x = x;
  it.y = y;
  it.line = std::move(s);
  items_.push_back(std::move(it));
  return *this;
}
Axes& Axes::polygon(const std::vector<double>& x, const std::vector<double>& y, FillStyle s) {
  Item it;
  it.kind = ItemKind::kPolygon;
  it.x = x;
  it.y = y;
  it.fill = std::move(s);
  items_.push_back(std::move(it));
  return *this;
}
Axes& Axes::points(const std::vector<double>& x, const std::vector<double>& y, PointStyle s) {
  Item it;
  it.kind = ItemKind::kPoints;
  it.x = x;
  it.y = y;
  it.point = std::move(s);
  items_.push_back(std::move(it));
  return *this;
}
Axes& Axes::text(double x, double y, std::string t, TextStyle s) {
  texts_.push_back(Label{x, y, std::move(t), s});
  return *this;
}
Axes& Axes::rect(double x0, double x1, double y0, double y1, FillStyle s) {
  Item it;
  it.kind = ItemKind::kRect;
  it.x = {x0, x1};
  it.y = {y0, y1};
  it.fill = std::move(s);
  items_.push_back(std::move(it));
  return *this;
}
Axes& Axes::hline(double y, LineStyle s) {
  Item it;
  it.kind = ItemKind::kHLine;
  it.y = {y};
  it.line = std::move(s);
  items_.push_back(std::move(it));
  return *this;
}
Axes& Axes::vline(double x, LineStyle s) {
  Item it;
  it.kind = ItemKind::kVLine;
  it.x = {x};
  it.line = std::move(s);
  items_.push_back(std::move(it));
  return *this;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return out;
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int k = 0; k < 1000; ++k) {
    const double t = first + k * step;
    if (t > hi + 1e-9 * step) break;
    out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return out;
}

std::string format_tick(double value, double step) {
  int decimals = 0;
  if (step > 0) {
    const double s = std::abs(step);
    while (decimals < 9 && std::abs(s * std::pow(10.0, decimals) -
                                    std::round(s * std::pow(10.0, decimals))) > 1e-6)
      ++decimals;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(value) < 1e-15 ? 0.0 : value);
  return buf;
}

Figure::Figure(int width_px, int height_px, int rows, int cols)
    : width_(std::max(width_px, 50)),
      height_(std::max(height_px, 50)),
      rows_(std::max(rows, 1)),
      cols_(std::max(cols, 1)),
      axes_(static_cast<std::size_t>(rows_ * cols_)) {}

Axes& Figure::axes(int row, int col) {
  row = std::clamp(row, 0, rows_ - 1);
  col = std::clamp(col, 0, cols_ - 1);
  return axes_[static_cast<std::size_t>(row * cols_ + col)];
}

Figure& Figure::suptitle(std::string t) {
  suptitle_ = std::move(t);
  return *this;
}

namespace {

void set_color(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void set_dash(cairo_t* cr, Dash d, double width) {
  const double w = std::max(width, 1.0);
  switch (d) {
    case Dash::kSolid: cairo_set_dash(cr, nullptr, 0, 0); break;
    case Dash::kDashed: {
      const double p[] = {6 * w, 4 * w};
      cairo_set_dash(cr, p, 2, 0);
      break;
    }
    case Dash::kDotted: {
      const double p[] = {1 * w, 2.5 * w};
      cairo_set_dash(cr, p, 2, 0);
      break;
    }
    case Dash::kDashDot: {
      const double p[] = {6 * w, 3 * w, 1 * w, 3 * w};
      cairo_set_dash(cr, p, 4, 0);
      break;
    }
  }
}

void draw_text(cairo_t* cr, double x, double y, const std::string& s, const TextStyle& st) {
  if (s.empty()) return;
  cairo_save(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, st.size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -st.rotation);
  const double tx = -ext.x_bearing - st.anchor_x * ext.width;
  const double ty = -ext.y_bearing - ext.height + st.anchor_y * ext.height;  // baseline
  if (st.background) {
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_rectangle(cr, tx + ext.x_bearing - 2, ty + ext.y_bearing - 2, ext.width + 4,
                    ext.height + 4);
    cairo_fill(cr);
  }
  set_color(cr, st.color);
  cairo_move_to(cr, tx, ty);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

void draw_marker(cairo_t* cr, Marker m, double x, double y, double size) {
  const double r = 0.5 * size;
  switch (m) {
    case Marker::kNone: return;
    case Marker::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
      return;
    case Marker::kSquare:
      cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r);
      cairo_fill(cr);
      return;
    case Marker::kTriangle:
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_line_to(cr, x - r, y + r);
      cairo_close_path(cr);
      cairo_fill(cr);
      return;
    case Marker::kCross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
      return;
    case Marker::kPlus:
      cairo_move_to(cr, x - r, y);
      cairo_line_to(cr, x + r, y);
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x, y + r);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
      return;
  }
}

struct Frame {  // data → pixels within one axes cell
  double px0, py0, pw, ph;  // plot rectangle (top-left origin)
  double x0, x1, y0, y1;
  double X(double x) const { return px0 + (x - x0) / (x1 - x0) * pw; }
  double Y(double y) const { return py0 + ph - (y - y0) / (y1 - y0) * ph; }
};

}  // namespace

// Draws one axes into the cell (cx, cy, cw, ch).  A friend through Figure.
struct AxesPainter {
  static void paint(cairo_t* cr, const Axes& a, double cx, double cy, double cw, double ch) {
    const double left = 82, right = 18, top = a.title_.empty() ? 16 : 40, bottom = 58;
    Frame f{cx + left, cy + top, std::max(cw - left - right, 10.0),
            std::max(ch - top - bottom, 10.0), 0, 1, 0, 1};
    // Data limits.
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const auto& it : a.items_) {
      if (it.kind != ItemKind::kHLine)
        for (double v : it.x)
          if (std::isfinite(v)) xmin = std::min(xmin, v), xmax = std::max(xmax, v);
      if (it.kind != ItemKind::kVLine)
        for (double v : it.y)
          if (std::isfinite(v)) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
    }
    if (!(xmax >= xmin)) xmin = 0, xmax = 1;
    if (!(ymax >= ymin)) ymin = 0, ymax = 1;
    if (xmax - xmin < 1e-12) xmin -= 0.5, xmax += 0.5;
    if (ymax - ymin < 1e-12) ymin -= 0.5, ymax += 0.5;
    const double padx = 0.05 * (xmax - xmin), pady = 0.05 * (ymax - ymin);
    f.x0 = a.xlim_set_ ? a.x0_ : xmin - padx;
    f.x1 = a.xlim_set_ ? a.x1_ : xmax + padx;
    f.y0 = a.ylim_set_ ? a.y0_ : ymin - pady;
    f.y1 = a.ylim_set_ ? a.y1_ : ymax + pady;
    if (a.equal_) {
      const double sx = f.pw / (f.x1 - f.x0), sy = f.ph / (f.y1 - f.y0);
      if (sx > sy) {  // widen x
        const double half = 0.5 * f.pw / sy, mid = 0.5 * (f.x0 + f.x1);
        f.x0 = mid - half;
        f.x1 = mid + half;
      } else {
        const double half = 0.5 * f.ph / sx, mid = 0.5 * (f.y0 + f.y1);
        f.y0 = mid - half;
        f.y1 = mid + half;
      }
    }
    // Background, grid, ticks.
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
    cairo_fill(cr);
    TextStyle tick_style;
    tick_style.size = 11;
    std::vector<double> xt = a.xt_at_.empty() ? nice_ticks(f.x0, f.x1, 7) : a.xt_at_;
    std::vector<double> yt = a.yt_at_.empty() ? nice_ticks(f.y0, f.y1, 6) : a.yt_at_;
    const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
    const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
    cairo_set_dash(cr, nullptr, 0, 0);
    for (std::size_t i = 0; i < xt.size(); ++i) {
      const double X = f.X(xt[i]);
      if (X < f.px0 - 0.5 || X > f.px0 + f.pw + 0.5) continue;
      if (a.grid_) {
        cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
        cairo_set_line_width(cr, 1);
        cairo_move_to(cr, X, f.py0);
        cairo_line_to(cr, X, f.py0 + f.ph);
        cairo_stroke(cr);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1);
      cairo_move_to(cr, X, f.py0 + f.ph);
      cairo_line_to(cr, X, f.py0 + f.ph + 5);
      cairo_stroke(cr);
      TextStyle s = tick_style;
      s.anchor_x = 0.5;
      s.anchor_y = 1.0;
      const std::string lab = a.xt_at_.empty() ? format_tick(xt[i], xstep)
                                               : (i < a.xt_lab_.size() ? a.xt_lab_[i] : "");
      draw_text(cr, X, f.py0 + f.ph + 8, lab, s);
    }
    for (std::size_t i = 0; i < yt.size(); ++i) {
      const double Y = f.Y(yt[i]);
      if (Y < f.py0 - 0.5 || Y > f.py0 + f.ph + 0.5) continue;
      if (a.grid_) {
        cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
        cairo_set_line_width(cr, 1);
        cairo_move_to(cr, f.px0, Y);
        cairo_line_to(cr, f.px0 + f.pw, Y);
        cairo_stroke(cr);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1);
      cairo_move_to(cr, f.px0 - 5, Y);
      cairo_line_to(cr, f.px0, Y);
      cairo_stroke(cr);
      TextStyle s = tick_style;
      s.anchor_x = 1.0;
      s.anchor_y = 0.5;
      const std::string lab = a.yt_at_.empty() ? format_tick(yt[i], ystep)
                                               : (i < a.yt_lab_.size() ? a.yt_lab_[i] : "");
      draw_text(cr, f.px0 - 8, Y, lab, s);
    }
    // Series, clipped to the plot rectangle.
    cairo_save(cr);
    cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
    cairo_clip(cr);
    for (const auto& it : a.items_) {
      switch (it.kind) {
        case ItemKind::kLine: {
          set_color(cr, it.line.color);
          cairo_set_line_width(cr, it.line.width);
          set_dash(cr, it.line.dash, it.line.width);
          cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
          bool pen = false;
          const std::size_t n = std::min(it.x.size(), it.y.size());
          for (std::size_t i = 0; i < n; ++i) {
            if (!std::isfinite(it.x[i]) || !std::isfinite(it.y[i])) {  // NaN breaks a line
              pen = false;
              continue;
            }
            if (pen) {
              cairo_line_to(cr, f.X(it.x[i]), f.Y(it.y[i]));
            } else {
              cairo_move_to(cr, f.X(it.x[i]), f.Y(it.y[i]));
              pen = true;
            }
          }
          cairo_stroke(cr);
          if (it.line.marker != Marker::kNone) {
            set_color(cr, it.line.color);
            for (std::size_t i = 0; i < n; ++i)
              if (std::isfinite(it.x[i]) && std::isfinite(it.y[i]))
                draw_marker(cr, it.line.marker, f.X(it.x[i]), f.Y(it.y[i]),
                            it.line.marker_size);
          }
          break;
        }
        case ItemKind::kPolygon:
        case ItemKind::kRect: {
          std::vector<double> xs = it.x, ys = it.y;
          if (it.kind == ItemKind::kRect)
            xs = {it.x[0], it.x[1], it.x[1], it.x[0]}, ys = {it.y[0], it.y[0], it.y[1], it.y[1]};
          const std::size_t n = std::min(xs.size(), ys.size());
          if (n < 2) break;
          cairo_move_to(cr, f.X(xs[0]), f.Y(ys[0]));
          for (std::size_t i = 1; i < n; ++i) cairo_line_to(cr, f.X(xs[i]), f.Y(ys[i]));
          cairo_close_path(cr);
          set_color(cr, it.fill.fill);
          cairo_fill_preserve(cr);
          if (it.fill.edge_width > 0) {
            set_color(cr, it.fill.edge);
            cairo_set_line_width(cr, it.fill.edge_width);
            set_dash(cr, it.fill.dash, it.fill.edge_width);
            cairo_stroke(cr);
          } else {
            cairo_new_path(cr);
          }
          break;
        }
        case ItemKind::kPoints: {
          set_color(cr, it.point.color);
          const std::size_t n = std::min(it.x.size(), it.y.size());
          for (std::size_t i = 0; i < n; ++i)
            if (std::isfinite(it.x[i]) && std::isfinite(it.y[i]))
              draw_marker(cr, it.point.marker, f.X(it.x[i]), f.Y(it.y[i]), it.point.size);
          break;
        }
        case ItemKind::kHLine:
        case ItemKind::kVLine: {
          set_color(cr, it.line.color);
          cairo_set_line_width(cr, it.line.width);
          set_dash(cr, it.line.dash, it.line.width);
          if (it.kind == ItemKind::kHLine) {
            cairo_move_to(cr, f.px0, f.Y(it.y[0]));
            cairo_line_to(cr, f.px0 + f.pw, f.Y(it.y[0]));
          } else {
            cairo_move_to(cr, f.X(it.x[0]), f.py0);
            cairo_line_to(cr, f.X(it.x[0]), f.py0 + f.ph);
          }
          cairo_stroke(cr);
          break;
        }
      }
    }
    for (const auto& t : a.texts_) draw_text(cr, f.X(t.x), f.Y(t.y), t.text, t.style);
    cairo_restore(cr);
    // Frame, labels, title.
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.2);
    cairo_rectangle(cr, f.px0, f.py0, f.pw, f.ph);
    cairo_stroke(cr);
    TextStyle ls;
    ls.size = 13;
    ls.anchor_x = 0.5;
    ls.anchor_y = 1.0;
    draw_text(cr, f.px0 + 0.5 * f.pw, f.py0 + f.ph + 30, a.xlabel_, ls);
    TextStyle ys = ls;
    ys.rotation = 0.5 * std::numbers::pi;
    ys.anchor_y = 0.0;
    draw_text(cr, cx + 18, f.py0 + 0.5 * f.ph, a.ylabel_, ys);
    TextStyle ts;
    ts.size = 15;
    ts.anchor_x = 0.5;
    ts.anchor_y = 0.0;
    draw_text(cr, f.px0 + 0.5 * f.pw, f.py0 - 12, a.title_, ts);
    paint_legend(cr, a, f);
  }

  static void paint_legend(cairo_t* cr, const Axes& a, const Frame& f) {
    if (a.legend_ == LegendPosition::kNone) return;
    std::vector<const Axes::Item*> entries;
    for (const auto& it : a.items_) {
      const std::string& l = it.kind == ItemKind::kPoints
                                 ? it.point.label
                                 : ((it.kind == ItemKind::kPolygon || it.kind == ItemKind::kRect)
                                        ? it.fill.label
                                        : it.line.label);
      if (!l.empty()) entries.push_back(&it);
    }
    if (entries.empty()) return;
    auto label_of = [](const Axes::Item& it) -> const std::string& {
      if (it.kind == ItemKind::kPoints) return it.point.label;
      if (it.kind == ItemKind::kPolygon || it.kind == ItemKind::kRect) return it.fill.label;
      return it.line.label;
    };
    cairo_save(cr);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 11.5);
    double wmax = 0;
    for (const auto* e : entries) {
      cairo_text_extents_t ext;
      cairo_text_extents(cr, label_of(*e).c_str(), &ext);
      wmax = std::max(wmax, ext.x_advance);
    }
    const double row = 18, sample = 30, pad = 7;
    const double bw = pad + sample + 6 + wmax + pad, bh = pad + row * static_cast<double>(entries.size()) + pad - 4;
    double bx = f.px0 + f.pw - bw - 8, by = f.py0 + 8;
    if (a.legend_ == LegendPosition::kTopLeft || a.legend_ == LegendPosition::kBottomLeft)
      bx = f.px0 + 8;
    if (a.legend_ == LegendPosition::kBottomLeft || a.legend_ == LegendPosition::kBottomRight)
      by = f.py0 + f.ph - bh - 8;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
    cairo_rectangle(cr, bx, by, bw, bh);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_stroke(cr);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Axes::Item& it = *entries[i];
      const double yc = by + pad + row * static_cast<double>(i) + 0.5 * row - 2;
      const double x0 = bx + pad, x1 = bx + pad + sample;
      switch (it.kind) {
        case ItemKind::kPoints:
          set_color(cr, it.point.color);
          draw_marker(cr, it.point.marker, 0.5 * (x0 + x1), yc, it.point.size);
          break;
        case ItemKind::kPolygon:
        case ItemKind::kRect:
          cairo_rectangle(cr, x0, yc - 6, sample, 12);
          set_color(cr, it.fill.fill);
          cairo_fill_preserve(cr);
          if (it.fill.edge_width > 0) {
            set_color(cr, it.fill.edge);
            cairo_set_line_width(cr, it.fill.edge_width);
            set_dash(cr, it.fill.dash, it.fill.edge_width);
            cairo_stroke(cr);
          } else {
            cairo_new_path(cr);
          }
          break;
        default:
          set_color(cr, it.line.color);
          cairo_set_line_width(cr, it.line.width);
          set_dash(cr, it.line.dash, std::min(it.line.width, 1.5));
          cairo_move_to(cr, x0, yc);
          cairo_line_to(cr, x1, yc);
          cairo_stroke(cr);
          if (it.line.marker != Marker::kNone)
            draw_marker(cr, it.line.marker, 0.5 * (x0 + x1), yc, it.line.marker_size);
          break;
      }
      TextStyle s;
      s.size = 11.5;
      s.anchor_y = 0.5;
      draw_text(cr, x1 + 6, yc, label_of(it), s);
    }
    cairo_restore(cr);
  }
};

bool Figure::save_png(const std::string& path, std::string* error) const {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_), &cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    if (error) *error = cairo_status_to_string(cairo_surface_status(surface.get()));
    return false;
  }
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                        &cairo_destroy);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  double top = 0;
  if (!suptitle_.empty()) {
    TextStyle s;
    s.size = 17;
    s.anchor_x = 0.5;
    s.anchor_y = 0.0;
    draw_text(cr.get(), 0.5 * width_, 28, suptitle_, s);
    top = 36;
  }
  const double cw = static_cast<double>(width_) / cols_;
  const double ch = (height_ - top) / rows_;
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c)
      AxesPainter::paint(cr.get(), axes_[static_cast<std::size_t>(r * cols_ + c)], c * cw,
                         top + r * ch, cw, ch);
  cairo_surface_flush(surface.get());
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), path.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    if (error) *error = path + ": " + cairo_status_to_string(st);
    return false;
  }
  return true;
}

}  // namespace hexplorer::plot
