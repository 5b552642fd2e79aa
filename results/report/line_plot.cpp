#include "results/report/line_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace stancesweep::results::report {

namespace {

// Layout in SVG user units (px at 100 %): 880 wide fills the page's column on
// a screen and prints across an A4 page (17 cm) with 12 px text at about 7 pt.
constexpr double kWidth = 880.0;
constexpr double kMinHeight = 420.0;
constexpr double kPlotLeft = 82.0;          // y tick labels and the rotated y label
constexpr double kPlotTop = 46.0;           // the title above
constexpr double kPlotBottomMargin = 62.0;  // x tick labels and the x label below
constexpr double kLegendWidth = 240.0;
constexpr std::size_t kLegendCharacters = 32;  // what fits beside the swatch at 12 px
constexpr double kLegendRow = 18.0;
constexpr double kPlotRight = kWidth - kLegendWidth - 14.0;
constexpr double kTickLength = 5.0;
constexpr std::size_t kLongTitle = 70;  // characters that fit above the plot at 16 px; longer titles get 12 px

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void include(double v) {
    if (!std::isfinite(v)) return;
    min = std::min(min, v);
    max = std::max(max, v);
  }
  bool empty() const { return !(min <= max); }
};

// A range with room to draw: a single value gets a tenth of itself (or 1) on either side.
Range widened(Range r) {
  if (r.empty()) return {0.0, 1.0};
  if (r.max > r.min) return r;
  double half_width = r.min == 0.0 ? 1.0 : 0.1 * std::abs(r.min);
  return {r.min - half_width, r.max + half_width};
}

// Decimals that print every multiple of `step` exactly (0.25 -> 2, 50 -> 0).
int decimals_for(double step) {
  for (int d = 0; d < 12; ++d) {
    double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * scaled) return d;
  }
  return 12;
}

std::string tick_text(double value, int decimals) {
  std::string text = fmt::format("{:.{}f}", value, decimals);
  return text.find_first_not_of("-0.") == std::string::npos ? std::string("0") : text;  // never "-0"
}

const char* dash_array(LineStyle style) {
  switch (style) {
    case LineStyle::Solid:
      return "";
    case LineStyle::Dashed:
      return " stroke-dasharray=\"7 4\"";
    case LineStyle::Dotted:
      return " stroke-dasharray=\"2 3\"";
  }
  return "";
}

// Maps data coordinates to SVG user units inside the plot frame.
struct Frame {
  Range x, y;
  double left = kPlotLeft, right = kPlotRight, top = kPlotTop, bottom = 0.0;
  double sx(double v) const { return left + (v - x.min) / (x.max - x.min) * (right - left); }
  double sy(double v) const { return bottom - (v - y.min) / (y.max - y.min) * (bottom - top); }
};

struct Axes {
  Frame frame;
  std::vector<double> x_ticks, y_ticks;
  std::vector<std::string> x_tick_labels;  // categories; empty for numeric ticks
};

Range data_range(const LinePlot& plot, bool along_x) {
  Range r;
  for (const PlotSeries& s : plot.series)
    for (const PlotPoint& p : s.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) r.include(along_x ? p.x : p.y);
  // Points without a value still mark where the grid extends.
  if (along_x)
    for (const PlotSeries& s : plot.series)
      for (const PlotPoint& p : s.points) r.include(p.x);
  ReferenceLine::Axis crossing = along_x ? ReferenceLine::Axis::Vertical : ReferenceLine::Axis::Horizontal;
  for (const ReferenceLine& line : plot.references)
    if (line.axis == crossing) r.include(line.value);
  return widened(r);
}

Axes make_axes(const LinePlot& plot, double height) {
  Axes a;
  a.frame.bottom = height - kPlotBottomMargin;
  if (!plot.x_categories.empty()) {
    a.frame.x = {-0.5, static_cast<double>(plot.x_categories.size()) - 0.5};
    for (std::size_t i = 0; i < plot.x_categories.size(); ++i) a.x_ticks.push_back(static_cast<double>(i));
    a.x_tick_labels = plot.x_categories;
  } else {
    // The data's own range: a grid from -0.3 to 0.3 m is not drawn out to the next round tick.
    a.frame.x = data_range(plot, true);
    a.x_ticks = nice_ticks(a.frame.x.min, a.frame.x.max);
    std::erase_if(a.x_ticks, [&](double t) {
      double slack = 1e-9 * (a.frame.x.max - a.frame.x.min);
      return t < a.frame.x.min - slack || t > a.frame.x.max + slack;
    });
  }
  Range y = plot.y_range ? Range{plot.y_range->min, plot.y_range->max} : data_range(plot, false);
  a.y_ticks = nice_ticks(y.min, y.max);
  a.frame.y = plot.y_range ? y : Range{a.y_ticks.front(), a.y_ticks.back()};
  std::erase_if(a.y_ticks, [&](double t) { return t < a.frame.y.min - 1e-12 || t > a.frame.y.max + 1e-12; });
  return a;
}

std::size_t legend_rows(const LinePlot& plot) {
  std::size_t rows = plot.series.size() + (plot.legend_title.empty() ? 0 : 1);
  for (const ReferenceLine& line : plot.references) rows += line.label.empty() ? 0 : 1;
  return rows;
}

double plot_height(const LinePlot& plot) {
  return std::max(kMinHeight, kPlotTop + 10.0 + kLegendRow * static_cast<double>(legend_rows(plot)) + 20.0);
}

std::string axes_svg(const LinePlot& plot, const Axes& a) {
  const Frame& f = a.frame;
  std::string out = "<g stroke=\"#e2e2e2\" stroke-width=\"1\">";
  for (double t : a.x_ticks)
    out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>", f.sx(t), f.top, f.bottom);
  for (double t : a.y_ticks)
    out += fmt::format("<line x1=\"{1:.1f}\" y1=\"{0:.1f}\" x2=\"{2:.1f}\" y2=\"{0:.1f}\"/>", f.sy(t), f.left, f.right);
  out += "</g>";
  out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#333333\"/>", f.left, f.top,
                     f.right - f.left, f.bottom - f.top);
  int x_decimals = decimals_for(a.x_ticks.size() > 1 ? a.x_ticks[1] - a.x_ticks[0] : 1.0);
  int y_decimals = decimals_for(a.y_ticks.size() > 1 ? a.y_ticks[1] - a.y_ticks[0] : 1.0);
  out += "<g font-size=\"12\" fill=\"#222222\" stroke=\"#333333\">";
  for (std::size_t i = 0; i < a.x_ticks.size(); ++i)
    out += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/><text x=\"{0:.1f}\" y=\"{3:.1f}\" "
        "text-anchor=\"middle\" stroke=\"none\">{4}</text>",
        f.sx(a.x_ticks[i]), f.bottom, f.bottom + kTickLength, f.bottom + 19.0,
        a.x_tick_labels.empty() ? tick_text(a.x_ticks[i], x_decimals) : escape_xml(a.x_tick_labels[i]));
  for (double t : a.y_ticks)
    out += fmt::format(
        "<line x1=\"{1:.1f}\" y1=\"{0:.1f}\" x2=\"{2:.1f}\" y2=\"{0:.1f}\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\" "
        "text-anchor=\"end\" stroke=\"none\">{5}</text>",
        f.sy(t), f.left - kTickLength, f.left, f.left - 8.0, f.sy(t) + 4.0, tick_text(t, y_decimals));
  out += "</g>";
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"14\" text-anchor=\"middle\" fill=\"#111111\">{}</text>",
                     (f.left + f.right) / 2.0, f.bottom + 44.0, escape_xml(plot.x_label));
  out +=
      fmt::format("<text transform=\"translate(20 {:.1f}) rotate(-90)\" font-size=\"14\" text-anchor=\"middle\" fill=\"#111111\">{}</text>",
                  (f.top + f.bottom) / 2.0, escape_xml(plot.y_label));
  return out;
}

std::string reference_svg(const ReferenceLine& line, const Frame& f) {
  bool vertical = line.axis == ReferenceLine::Axis::Vertical;
  double x1 = vertical ? f.sx(line.value) : f.left, x2 = vertical ? x1 : f.right;
  double y1 = vertical ? f.top : f.sy(line.value), y2 = vertical ? f.bottom : y1;
  return fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.5\"{}/>", x1, y1, x2, y2,
                     line.colour, dash_array(line.style));
}

bool has_value(const PlotPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// One polyline per run of consecutive points that have values.
std::string polylines_svg(const PlotSeries& s, const Frame& f) {
  std::string out, run;
  std::size_t run_points = 0;
  auto close_run = [&] {
    if (run_points > 1)
      out += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2\" stroke-linejoin=\"round\"{} points=\"{}\"/>", s.colour,
                         dash_array(s.style), run);
    run.clear();
    run_points = 0;
  };
  for (const PlotPoint& p : s.points) {
    if (!has_value(p)) {
      close_run();
      continue;
    }
    run += fmt::format("{}{:.1f},{:.1f}", run.empty() ? "" : " ", f.sx(p.x), f.sy(p.y));
    ++run_points;
  }
  close_run();
  return out;
}

bool isolated(const std::vector<PlotPoint>& points, std::size_t i) {
  bool before = i > 0 && has_value(points[i - 1]);
  bool after = i + 1 < points.size() && has_value(points[i + 1]);
  return !before && !after;
}

// Markers with a hover title on sparse series; a point with no neighbour is
// marked in any series, since no line shows it.
std::string markers_svg(const PlotSeries& s, const Frame& f) {
  std::size_t with_values = std::count_if(s.points.begin(), s.points.end(), has_value);
  bool mark_all = with_values <= kMaxMarkedPoints;
  std::string out;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const PlotPoint& p = s.points[i];
    if (!has_value(p) || !(mark_all || isolated(s.points, i))) continue;
    out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"><title>{}: {:.6g}, {:.6g}</title></circle>", f.sx(p.x),
                       f.sy(p.y), s.colour, escape_xml(s.label), p.x, p.y);
  }
  return out;
}

std::string data_svg(const LinePlot& plot, const Frame& f) {
  std::string out = fmt::format("<clipPath id=\"{}-clip\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/></clipPath>",
                                escape_xml(plot.id), f.left - 4.0, f.top - 4.0, f.right - f.left + 8.0, f.bottom - f.top + 8.0);
  out += fmt::format("<g clip-path=\"url(#{}-clip)\">", escape_xml(plot.id));
  for (const ReferenceLine& line : plot.references) out += reference_svg(line, f);
  for (const PlotSeries& s : plot.series)
    out += fmt::format("<g data-series=\"{}\">{}{}</g>", escape_xml(s.key), polylines_svg(s, f), markers_svg(s, f));
  return out + "</g>";
}

// A label longer than the legend is wide is cut with an ellipsis; its hover title keeps all of it.
std::string legend_text(const std::string& label) {
  if (label.size() <= kLegendCharacters) return escape_xml(label);
  std::size_t cut = kLegendCharacters - 1;
  while (cut > 0 && (static_cast<unsigned char>(label[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
  return fmt::format("{}\u2026<title>{}</title>", escape_xml(label.substr(0, cut)), escape_xml(label));
}

std::string legend_entry(double y, const std::string& colour, LineStyle style, const std::string& label) {
  double x = kPlotRight + 16.0;
  return fmt::format(
      "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2.5\"{}/>"
      "<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>",
      x, y - 4.0, x + 24.0, y - 4.0, colour, dash_array(style), x + 30.0, y, legend_text(label));
}

std::string legend_svg(const LinePlot& plot) {
  std::string out = "<g font-size=\"12\" fill=\"#222222\">";
  double y = kPlotTop + 10.0;
  if (!plot.legend_title.empty()) {
    out +=
        fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-weight=\"bold\">{}</text>", kPlotRight + 16.0, y, escape_xml(plot.legend_title));
    y += kLegendRow;
  }
  for (const PlotSeries& s : plot.series) {
    out += legend_entry(y, s.colour, s.style, s.label);
    y += kLegendRow;
  }
  for (const ReferenceLine& line : plot.references) {
    if (line.label.empty()) continue;
    out += legend_entry(y, line.colour, line.style, line.label);
    y += kLegendRow;
  }
  return out + "</g>";
}

std::string note_svg(const LinePlot& plot, const Frame& f) {
  if (plot.note.empty()) return {};
  return fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"14\" text-anchor=\"middle\" fill=\"#8a4b00\">{}</text>",
                     (f.left + f.right) / 2.0, (f.top + f.bottom) / 2.0, escape_xml(plot.note));
}

}  // namespace

std::vector<double> nice_ticks(double min, double max, int target_count) {
  double raw_step = (max - min) / target_count;
  double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  double mantissa = raw_step / magnitude;
  double step = magnitude * (mantissa <= 1.0 ? 1.0 : mantissa <= 2.0 ? 2.0 : mantissa <= 2.5 ? 2.5 : mantissa <= 5.0 ? 5.0 : 10.0);
  // The small slack keeps a bound that is already a multiple of the step
  // (up to rounding) from adding an empty interval.
  double first = std::floor(min / step + 1e-9), last = std::ceil(max / step - 1e-9);
  std::vector<double> ticks;
  for (double i = first; i <= last; i += 1.0) ticks.push_back(std::abs(i) < 1e-9 ? 0.0 : i * step);
  return ticks;
}

std::string svg_opening(const std::string& id, const char* css_class, double width, double height, const std::string& title) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{0}\" class=\"{4}\" viewBox=\"0 0 {1:.0f} {2:.0f}\" width=\"{1:.0f}\" "
      "height=\"{2:.0f}\" font-family=\"Helvetica, Arial, sans-serif\" role=\"img\" aria-labelledby=\"{0}-title\">"
      "<title id=\"{0}-title\">{3}</title><rect width=\"{1:.0f}\" height=\"{2:.0f}\" fill=\"#ffffff\"/>",
      id, width, height, title, css_class);
}

std::string escape_xml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string render_line_plot(const LinePlot& plot) {
  double height = plot_height(plot);
  Axes axes = make_axes(plot, height);
  std::string id = escape_xml(plot.id);
  std::string title = escape_xml(plot.title);
  std::string out = svg_opening(id, "plot", kWidth, height, title);
  out += fmt::format("<text x=\"{:.1f}\" y=\"26\" font-size=\"{}\" font-weight=\"bold\" fill=\"#111111\">{}</text>", kPlotLeft,
                     plot.title.size() > kLongTitle ? 12 : 16, title);
  out += axes_svg(plot, axes);
  out += data_svg(plot, axes.frame);
  out += legend_svg(plot);
  out += note_svg(plot, axes.frame);
  return out + "</svg>";
}

}  // namespace stancesweep::results::report
