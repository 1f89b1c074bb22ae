#pragma once
/// \file plot.hpp
/// A small plotting helper for figures written as PNG (hexplorer::plot, Cairo inside; this
/// header does not include Cairo).  Not real-time: it allocates and draws on demand.
///
/// A `Figure` holds a grid of `Axes`; each axes collects series in data units (SI: label
/// axes "v [m]", "t [s]") and draws them at `save_png` time, so limits can be automatic.
/// Series: polylines, filled polygons, points, text labels, horizontal/vertical bars (gait
/// diagrams).  A legend lists every series given a label.
///
///   hexplorer::plot::Figure fig(900, 700);
///   auto& ax = fig.axes();
///   ax.title("Vertical workspace"); ax.xlabel("v [m]"); ax.ylabel("w [m]");
///   ax.line(v, w, {.color = plot::kBlue, .label = "boundary"});
///   ax.equal_aspect(true);
///   std::string err; if (!fig.save_png("out.png", &err)) …
#include <string>
#include <vector>

namespace hexplorer::plot {

struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;  ///< components in [0, 1]
};
inline constexpr Color kBlack{0, 0, 0, 1};
inline constexpr Color kGrey{0.5, 0.5, 0.5, 1};
inline constexpr Color kBlue{0.12, 0.47, 0.71, 1};
inline constexpr Color kOrange{1.0, 0.50, 0.05, 1};
inline constexpr Color kGreen{0.17, 0.63, 0.17, 1};
inline constexpr Color kRed{0.84, 0.15, 0.16, 1};
inline constexpr Color kPurple{0.58, 0.40, 0.74, 1};
inline constexpr Color kBrown{0.55, 0.34, 0.29, 1};
/// The colour of series i in the default cycle.
Color cycle_color(int i);
/// `c` with alpha a.
constexpr Color with_alpha(Color c, double a) { return Color{c.r, c.g, c.b, a}; }

enum class Dash { kSolid, kDashed, kDotted, kDashDot };
enum class Marker { kNone, kCircle, kSquare, kCross, kPlus, kTriangle };

/// How a line (or outline) is drawn.  A label adds a legend entry.
struct LineStyle {
  Color color = kBlue;
  double width = 1.8;  ///< [px]
  Dash dash = Dash::kSolid;
  Marker marker = Marker::kNone;
  double marker_size = 6.0;  ///< [px]
  std::string label;
};

/// How a filled polygon (or bar) is drawn: fill, then an optional outline.
struct FillStyle {
  Color fill = with_alpha(kBlue, 0.3);
  Color edge = kBlue;
  double edge_width = 1.2;  ///< [px]; 0 for no outline
  Dash dash = Dash::kSolid;
  std::string label;
};

/// How points are drawn.
struct PointStyle {
  Color color = kRed;
  Marker marker = Marker::kCircle;
  double size = 7.0;  ///< [px]
  std::string label;
};

struct TextStyle {
  Color color = kBlack;
  double size = 12.0;      ///< [px]
  double rotation = 0.0;   ///< [rad], counter-clockwise on the page
  /// Anchor of (x, y) on the text box: 0 left/bottom, 0.5 centre, 1 right/top.
  double anchor_x = 0.0, anchor_y = 0.0;
  bool background = false;  ///< draw a translucent white box behind it
};

enum class LegendPosition { kTopRight, kTopLeft, kBottomRight, kBottomLeft, kNone };

/// One set of axes: data series in data units, ticks and labels, title, legend.
class Axes {
 public:
  Axes& title(std::string t);
  Axes& xlabel(std::string t);
  Axes& ylabel(std::string t);
  /// Fixed limits; without them the data range plus 5 % is used.
  Axes& xlim(double lo, double hi);
  Axes& ylim(double lo, double hi);
  /// Same scale on both axes (a metre is as long on x as on y): for geometry.
  Axes& equal_aspect(bool on = true);
  Axes& grid(bool on = true);
  Axes& legend(LegendPosition p);
  /// Explicit y ticks with text (e.g. "leg 1" … "leg 6" for a gait diagram).
  Axes& yticks(std::vector<double> at, std::vector<std::string> labels);
  Axes& xticks(std::vector<double> at, std::vector<std::string> labels);

  Axes& line(const std::vector<double>& x, const std::vector<double>& y, LineStyle s = {});
  /// Closed polygon, filled.
  Axes& polygon(const std::vector<double>& x, const std::vector<double>& y, FillStyle s = {});
  Axes& points(const std::vector<double>& x, const std::vector<double>& y, PointStyle s = {});
  Axes& text(double x, double y, std::string t, TextStyle s = {});
  /// Axis-aligned filled rectangle [x0, x1] × [y0, y1] (gait-diagram bars).
  Axes& rect(double x0, double x1, double y0, double y1, FillStyle s = {});
  Axes& hline(double y, LineStyle s = {});
  Axes& vline(double x, LineStyle s = {});

 private:
  friend class Figure;
  friend struct AxesPainter;
  struct Item;
  struct Label;
  std::vector<Item> items_;
  std::vector<Label> texts_;
  std::string title_, xlabel_, ylabel_;
  bool xlim_set_ = false, ylim_set_ = false, equal_ = false, grid_ = true;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  LegendPosition legend_ = LegendPosition::kTopRight;
  std::vector<double> xt_at_, yt_at_;
  std::vector<std::string> xt_lab_, yt_lab_;

 public:
  Axes();
  ~Axes();
  Axes(const Axes&);
  Axes(Axes&&) noexcept;
  Axes& operator=(const Axes&);
  Axes& operator=(Axes&&) noexcept;
};

/// A figure of rows × cols axes, drawn to a PNG of width × height pixels.
class Figure {
 public:
  explicit Figure(int width_px = 900, int height_px = 700, int rows = 1, int cols = 1);
  Axes& axes(int row = 0, int col = 0);
  Figure& suptitle(std::string t);
  /// Renders and writes the PNG; false with `error` set on failure (never throws).
  bool save_png(const std::string& path, std::string* error = nullptr) const;

 private:
  int width_, height_, rows_, cols_;
  std::string suptitle_;
  std::vector<Axes> axes_;
};

/// "Nice" tick positions (1, 2, 5 × 10^k) covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
/// Tick label text with as many decimals as the tick step needs ("0.05", "-0.2", "120").
std::string format_tick(double value, double step);

}  // namespace hexplorer::plot
