// Inline SVG charts (svg_charts.hpp).
#include "report/svg_charts.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "graspmap/html.hpp"

namespace graspmap::report {

namespace {

std::string svg_start(double width, double height) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      width, height);
}

std::string value_text(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "–"; }

/// The finite values' range, always holding 0; [0, 1] when there is none or it is empty.
std::pair<double, double> value_range(const std::vector<double>& values) {
  double lo = 0, hi = 0;
  for (const double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (hi <= lo) hi = lo + 1;
  return {lo, hi};
}

}  // namespace

std::string series_color(std::size_t i) {
  static const char* kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                   "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  return kPalette[i % 10];
}

std::string bar_chart_svg(const std::string& title, const std::vector<Bar>& bars) {
  std::size_t longest = 8;
  for (const Bar& b : bars) longest = std::max(longest, b.label.size());
  const double label_w = std::min<double>(6.2 * double(longest) + 10, 420), plot_w = 320, row = 18;
  const double width = label_w + plot_w + 70, height = 24 + row * double(bars.size()) + 8;
  std::vector<double> values;
  for (const Bar& b : bars) values.push_back(b.value);
  const auto [lo, hi] = value_range(values);
  const auto x_of = [&, lo = lo, hi = hi](double v) { return label_w + plot_w * (v - lo) / (hi - lo); };
  std::string s = svg_start(width, height);
  s += fmt::format("<text x=\"4\" y=\"14\" font-weight=\"bold\">{}</text>\n", html_escape(title));
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const Bar& b = bars[i];
    const double y = 24 + row * double(i);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", label_w - 6, y + 12,
                     html_escape(b.label));
    if (std::isfinite(b.value)) {
      const double x0 = x_of(std::min(0.0, b.value)), x1 = x_of(std::max(0.0, b.value));
      s += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n",
                       x0, y + 2, std::max(x1 - x0, 0.5), row - 4, b.color);
    }
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", label_w + plot_w + 6, y + 12,
                     value_text(b.value));
  }
  s += fmt::format("<line x1=\"{0:.1f}\" y1=\"22\" x2=\"{0:.1f}\" y2=\"{1:.1f}\" stroke=\"#000\"/>\n",
                   x_of(0), height - 6);
  return s + "</svg>\n";
}

std::string small_bars_svg(const std::string& title, const std::vector<Bar>& bars, double top) {
  const double width = 150, height = 110, plot_top = 20, plot_h = 70, left = 6;
  const double bw = (width - 2 * left) / double(std::max<std::size_t>(bars.size(), 1));
  if (!(top > 0) || !std::isfinite(top)) top = 1;
  std::string s = svg_start(width, height);
  s += fmt::format("<text x=\"{}\" y=\"13\" text-anchor=\"middle\">{}</text>\n", width / 2,
                   html_escape(title));
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const Bar& b = bars[i];
    const double h = std::isfinite(b.value) ? plot_h * std::clamp(b.value / top, 0.0, 1.0) : 0;
    s += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"><title>{}: "
        "{}</title></rect>\n",
        left + bw * double(i) + 1, plot_top + plot_h - h, std::max(bw - 2, 1.0), std::max(h, 0.5), b.color,
        html_escape(b.label), value_text(b.value));
  }
  s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#000\"/>\n", left,
                   plot_top + plot_h, width - left);
  s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#666\">0 – {}</text>\n", left, plot_top + plot_h + 14,
                   value_text(top));
  return s + "</svg>\n";
}

std::vector<bool> pareto_front(const std::vector<ParetoPoint>& points) {
  std::vector<bool> front(points.size(), false);
  const auto finite = [](const ParetoPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y); };
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!finite(points[i])) continue;
    front[i] = std::none_of(points.begin(), points.end(), [&](const ParetoPoint& o) {
      return finite(o) && o.x <= points[i].x && o.y >= points[i].y &&
             (o.x < points[i].x || o.y > points[i].y);
    });
  }
  return front;
}

std::string pareto_svg(const std::string& title, const std::string& x_label, const std::string& y_label,
                       const std::vector<ParetoPoint>& points) {
  const double width = 520, height = 340, left = 60, top = 28, pw = 420, ph = 250;
  std::vector<double> xs, ys;
  for (const ParetoPoint& p : points) xs.push_back(p.x), ys.push_back(p.y);
  double x_lo = 1e300, x_hi = -1e300;
  for (const double x : xs)
    if (std::isfinite(x)) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
  if (!(x_hi > x_lo)) x_lo = (x_lo > 1e299 ? 0 : x_lo) - 0.01, x_hi = x_lo + 0.02;
  const double pad = 0.08 * (x_hi - x_lo);
  x_lo -= pad, x_hi += pad;
  const auto [y_lo, y_hi] = value_range(ys);
  const auto px = [&](double x) { return left + pw * (x - x_lo) / (x_hi - x_lo); };
  const auto py = [&, y_lo = y_lo, y_hi = y_hi](double y) {
    return top + ph - ph * (y - y_lo) / (y_hi - y_lo);
  };
  const std::vector<bool> front = pareto_front(points);
  std::string s = svg_start(width, height);
  s += fmt::format("<text x=\"4\" y=\"14\" font-weight=\"bold\">{}</text>\n", html_escape(title));
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000\"/>\n",
                   left, top, pw, ph);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + pw / 2, height - 8,
                   html_escape(x_label));
  s += fmt::format(
      "<text x=\"14\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {0})\">{1}</text>\n",
      top + ph / 2, html_escape(y_label));
  for (int t = 0; t <= 4; ++t) {
    const double x = x_lo + (x_hi - x_lo) * t / 4, y = y_lo + (y_hi - y_lo) * t / 4;
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", px(x), top + ph + 14,
                     value_text(x));
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", left - 4, py(y) + 4,
                     value_text(y));
  }
  std::vector<std::size_t> on_front;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (front[i]) on_front.push_back(i);
  std::sort(on_front.begin(), on_front.end(),
            [&](std::size_t a, std::size_t b) { return points[a].x < points[b].x; });
  std::string line;
  for (const std::size_t i : on_front)
    line += fmt::format("{:.1f},{:.1f} ", px(points[i].x), py(points[i].y));
  if (on_front.size() > 1)
    s += "<polyline fill=\"none\" stroke=\"#e15759\" stroke-dasharray=\"4 3\" points=\"" + line + "\"/>\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ParetoPoint& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    s += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" fill=\"{}\" stroke=\"{}\" class=\"{}\"><title>{}: {}, "
        "{}</title></circle>\n",
        px(p.x), py(p.y), front[i] ? "#e15759" : "none", front[i] ? "#e15759" : "#4e79a7",
        front[i] ? "pareto-front" : "dominated", html_escape(p.label), value_text(p.x), value_text(p.y));
    if (front[i]) {  // labels of coincident points stacked downwards, one line each
      const auto here = [&](const ParetoPoint& o) {
        return std::abs(px(o.x) - px(p.x)) < 1 && std::abs(py(o.y) - py(p.y)) < 1;
      };
      const auto stacked = std::count_if(points.begin(), points.begin() + std::ptrdiff_t(i), here);
      s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"9\">{}</text>\n", px(p.x) + 7,
                       py(p.y) - 6 + 10 * double(stacked), html_escape(p.label));
    }
  }
  return s + "</svg>\n";
}

}  // namespace graspmap::report
