#pragma once
// Inline SVG charts of the design report (private; no script needed): horizontal bar charts,
// small vertical bar panels for small multiples, and a Pareto scatter.
#include <string>
#include <vector>

namespace graspmap::report {

/// A colour per design, cycling through a 10-colour palette.
std::string series_color(std::size_t i);

struct Bar {
  std::string label;
  double value = 0;  ///< NaN: no bar, "–"
  std::string color;
};

/// One bar per entry, labelled, values printed, scaled to [min(0, values), max(values)].
std::string bar_chart_svg(const std::string& title, const std::vector<Bar>& bars);

/// A small panel: vertical bars (labels as tooltips) on a fixed scale [0, top] shared by the
/// panels of one metric, the title above.
std::string small_bars_svg(const std::string& title, const std::vector<Bar>& bars, double top);

struct ParetoPoint {
  std::string label;
  double x = 0, y = 0;  ///< x: smaller is better; y: larger is better
};

/// Whether each point is non-dominated: no other point has x <= and y >= with one strict. NaN
/// coordinates are never on the front and dominate nothing.
std::vector<bool> pareto_front(const std::vector<ParetoPoint>& points);

/// A scatter of the points, the non-dominated ones filled, labelled and joined by the front line.
std::string pareto_svg(const std::string& title, const std::string& x_label, const std::string& y_label,
                       const std::vector<ParetoPoint>& points);

}  // namespace graspmap::report
