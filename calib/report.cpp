// Summaries and plots of the fits (include/hexplorer/calib/report.hpp).
#include "hexplorer/calib/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hexplorer/plot/plot.hpp"

namespace hexplorer::calib {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string pad(std::string s, std::size_t n) {
  if (s.size() < n) s.insert(0, n - s.size(), ' ');
  return s;
}

const char* unit(control::Joint j) { return j == control::Joint::kTheta3 ? "rad/s" : "m/s"; }

}  // namespace

std::string geometry_summary(const GeometryFitResult& r) {
  std::string s;
  for (const auto& f : r.legs) {
    s += "leg " + std::to_string(f.leg) + ": " + std::to_string(f.samples) + " samples, " +
         std::to_string(f.outliers) + " outliers, " + std::to_string(f.unconverged) + " unassembled; foot RMS " +
         fmt("%.3f", f.rms_before * 1e3) + " mm -> " + fmt("%.4f", f.rms_after * 1e3) + " mm (robust sigma " +
         fmt("%.4f", f.robust_sigma * 1e3) + " mm per axis; accepted up to " + fmt("%.4f", f.rms_bound * 1e3) +
         " mm)\n";
    if (!f.note.empty()) s += "  " + f.note + "\n";
    s += "  parameter       before        after       change        sigma\n";
    for (int k = 0; k < kNumGeometryParams; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const bool hip = k == static_cast<int>(GeometryParam::kOffsetTheta3);
      const double scale = 1e3;  // mm or mrad
      const char* u = hip ? "mrad" : "mm";
      std::string line = "  " + std::string(geometry_param_name(static_cast<GeometryParam>(k)));
      line.resize(12, ' ');
      line += pad(fmt("%.4f", f.before[i] * scale), 13) + pad(fmt("%.4f", f.after[i] * scale), 13) +
              pad(fmt("%+.4f", (f.after[i] - f.before[i]) * scale), 13) +
              (f.held[i] ? std::string("         held") : pad(fmt("%.4f", f.sigma[i] * scale), 13)) + " " + u +
              (f.weak[i] ? " (weak)" : "");
      if (k >= static_cast<int>(GeometryParam::kOffsetL1)) {
        const double cpu = f.counts_per_unit[k - static_cast<int>(GeometryParam::kOffsetL1)];
        line += "   = " + fmt("%+.2f", f.after[i] * cpu) + " counts" +
                (f.held[i] ? std::string() : " (sigma " + fmt("%.2f", f.sigma[i] * cpu) + ")");
      }
      s += line + "\n";
    }
    if (!f.observability_note.empty()) s += "  unobservable: " + f.observability_note + "\n";
    if (!f.weak_note.empty()) s += "  weakly observable: " + f.weak_note + "\n";
  }
  return s;
}

std::string pwm_summary(const PwmFitResult& r) {
  std::string s;
  for (const auto& f : r.joints) {
    s += "leg " + std::to_string(f.leg) + " " + control::kJointNames[static_cast<std::size_t>(f.joint)] + " (" +
         (f.method == PwmFitMethod::kTrace ? "trace" : "thesis") + "): " + std::to_string(f.rows) + " rows, " +
         std::to_string(f.segments) + " segments, rms " + fmt("%.3g", f.rms) + " " + unit(f.joint) +
         (f.method == PwmFitMethod::kTrace ? ", tau " + fmt("%.4f", f.tau) + " s" : std::string()) + "\n";
    s += std::string("  branch   knot    |duty|    |velocity|      residual   support  [") + unit(f.joint) + "]\n";
    for (int dir = 0; dir < 2; ++dir)
      for (std::size_t k = 0; k < f.knots[static_cast<std::size_t>(dir)].size(); ++k) {
        const KnotResidual& q = f.knots[static_cast<std::size_t>(dir)][k];
        s += std::string("  ") + (dir == 0 ? "forward" : "reverse") + pad(std::to_string(k), 6) +
             pad(fmt("%.4f", q.duty), 10) + pad(fmt("%.6g", q.speed), 14) + pad(fmt("%.3g", q.rms), 14) +
             pad(fmt("%.1f", q.support), 10) + "\n";
      }
  }
  return s;
}

bool plot_geometry_fit(const LegGeometryFit& fit, const std::string& png, std::string* why) {
  plot::Figure fig(1000, 700, 2, 1);
  fig.suptitle("Geometry fit, leg " + std::to_string(fit.leg));
  std::vector<double> i_in, b_in, a_in, i_out, b_out;
  for (std::size_t i = 0; i < fit.residual_before.size(); ++i) {
    const bool out = i < fit.is_outlier.size() && fit.is_outlier[i];
    (out ? i_out : i_in).push_back(static_cast<double>(i));
    if (out) b_out.push_back(fit.residual_after[i] * 1e3);
    else {
      b_in.push_back(fit.residual_before[i] * 1e3);
      a_in.push_back(fit.residual_after[i] * 1e3);
    }
  }
  auto& ax = fig.axes(0, 0);
  ax.title("foot residual |measured - FK| before (nominal) and after").xlabel("sample").ylabel("[mm]");
  ax.points(i_in, b_in, {.color = plot::kOrange, .marker = plot::Marker::kCircle, .size = 3, .label = "before"});
  ax.points(i_in, a_in, {.color = plot::kBlue, .marker = plot::Marker::kCircle, .size = 3, .label = "after"});
  double top = 0;
  for (double v : b_in) top = std::max(top, v);
  ax.ylim(0, top * 1.05 + 1e-6);
  auto& ax2 = fig.axes(1, 0);
  ax2.title("after, zoomed (outliers dropped from the fit in red)").xlabel("sample").ylabel("[mm]");
  ax2.points(i_in, a_in, {.color = plot::kBlue, .marker = plot::Marker::kCircle, .size = 3, .label = "inlier"});
  ax2.points(i_out, b_out, {.color = plot::kRed, .marker = plot::Marker::kCross, .size = 5, .label = "outlier"});
  double top2 = 0;
  for (double v : a_in) top2 = std::max(top2, v);
  ax2.ylim(0, top2 * 1.2 + 1e-6);
  return fig.save_png(png, why);
}

bool plot_pwm_fit(const JointPwmFit& fit, const std::string& png, std::string* why) {
  const bool trace = fit.method == PwmFitMethod::kTrace && !fit.trace_t.empty();
  plot::Figure fig(1000, trace ? 800 : 500, trace ? 2 : 1, 1);
  const std::string name = std::string("leg ") + std::to_string(fit.leg) + " " +
                           control::kJointNames[static_cast<std::size_t>(fit.joint)];
  fig.suptitle("PWM map fit, " + name);
  auto& ax = fig.axes(0, 0);
  ax.title(fit.method == PwmFitMethod::kTrace ? "steady velocity per segment vs fitted map"
                                              : "segment mean velocity (thesis 5.2.1) vs fitted map");
  ax.xlabel("PWM duty").ylabel(std::string("velocity [") + unit(fit.joint) + "]");
  std::vector<double> u, v;
  for (const auto& o : fit.observations) {
    u.push_back(o.pwm);
    v.push_back(o.velocity);
  }
  ax.points(u, v, {.color = plot::kOrange, .marker = plot::Marker::kCircle, .size = 5, .label = "data"});
  std::vector<double> mu, mv;
  for (int i = -200; i <= 200; ++i) {
    mu.push_back(i / 200.0);
    mv.push_back(control::feedforward_velocity(fit.map, i / 200.0));
  }
  ax.line(mu, mv, {.color = plot::kBlue, .label = "fitted map"});
  std::vector<double> ku, kv;
  for (int dir = 0; dir < 2; ++dir)
    for (const auto& k : fit.knots[static_cast<std::size_t>(dir)]) {
      ku.push_back(dir == 0 ? k.duty : -k.duty);
      kv.push_back(dir == 0 ? k.speed : -k.speed);
    }
  ax.points(ku, kv, {.color = plot::kBlue, .marker = plot::Marker::kSquare, .size = 6, .label = "knots"});
  ax.legend(plot::LegendPosition::kTopLeft);
  if (trace) {
    auto& a2 = fig.axes(1, 0);
    a2.title("velocity trace: finite differences of counts vs the first-order model")
        .xlabel("t [s]")
        .ylabel(std::string("velocity [") + unit(fit.joint) + "]");
    a2.points(fit.trace_t, fit.trace_v, {.color = plot::kGrey, .marker = plot::Marker::kCircle, .size = 2, .label = "measured"});
    a2.points(fit.trace_t, fit.trace_model, {.color = plot::kBlue, .marker = plot::Marker::kCircle, .size = 2, .label = "model"});
  }
  return fig.save_png(png, why);
}

}  // namespace hexplorer::calib
