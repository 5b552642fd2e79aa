#pragma once
// The one line-plot renderer behind every figure of the study report
// (docs/report.md). A plot is series of (x, y) points drawn as polylines, with
// optional point markers, reference lines, 1-2-5 ticks, axis labels and a
// legend, rendered as a standalone <svg> element: presentation attributes
// only (no CSS, no scripts, no fonts to fetch), so the same text works inline
// in the HTML page and as a file for a paper.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stancesweep::results::report {

struct PlotPoint {
  double x = 0.0;
  double y = 0.0;  // not finite: no value here (pending, failed); the line breaks
};

enum class LineStyle { Solid, Dashed, Dotted };

struct PlotSeries {
  std::string key;     // stable name in the data block: a config_id, muscle, group ...
  std::string label;   // legend text
  std::string colour;  // "#rrggbb"
  LineStyle style = LineStyle::Solid;
  std::vector<PlotPoint> points{};       // in drawing order (x ascending)
  std::vector<std::int64_t> task_ids{};  // empty, or the task of each point
};

// A horizontal (at y = value) or vertical (at x = value) line across the plot.
struct ReferenceLine {
  enum class Axis { Horizontal, Vertical };
  Axis axis = Axis::Horizontal;
  double value = 0.0;
  std::string label;
  std::string colour = "#555555";
  LineStyle style = LineStyle::Dashed;
};

struct AxisRange {
  double min = 0.0;
  double max = 1.0;
};

struct LinePlot {
  std::string id;  // the <svg> element's id: stable, unique in the page
  std::string title;
  std::string x_label;  // with units, e.g. "platform displacement D (m)"
  std::string y_label;
  std::string legend_title;
  std::vector<PlotSeries> series;
  std::vector<ReferenceLine> references;
  std::optional<AxisRange> y_range;  // fixed; otherwise from the data
  // Text values along x (tendon "compliant", "rigid"): point i of a series at
  // x = i, a tick labelled by each. Empty: x is a number, its range the data's.
  std::vector<std::string> x_categories;
  std::string note;                  // written across the plot area, e.g. why it is empty
};

// At most this many points per series get a marker (with a hover title);
// denser series are lines only, which keeps a 10,000-task report small.
inline constexpr std::size_t kMaxMarkedPoints = 40;

// The plot as one <svg xmlns=...> element.
std::string render_line_plot(const LinePlot& plot);

// Evenly spaced round tick values (steps of 1, 2, 2.5 or 5 times a power of
// ten) covering [min, max] with about `target_count` intervals; the first and
// last ticks enclose the range. `min` < `max`, both finite.
std::vector<double> nice_ticks(double min, double max, int target_count = 6);

// Text made safe for XML/HTML content and attribute values.
std::string escape_xml(const std::string& text);

// The opening of a standalone plot: the <svg> element (`id` and `title` already escaped), its
// accessible <title> and a white background; the caller adds the visible title and closes it.
std::string svg_opening(const std::string& id, const char* css_class, double width, double height, const std::string& title);

}  // namespace stancesweep::results::report
