#include "results/report/heat_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "results/report/colours.h"

namespace stancesweep::results::report {

namespace {

constexpr double kWidth = 880.0;
constexpr double kLeft = 170.0;  // row labels
constexpr double kTop = 66.0;  // title, subtitle and the rows' label above the cells
constexpr double kRight = kWidth - 130.0;  // the colour bar beside
constexpr double kBottomMargin = 70.0;
constexpr double kMaxCellHeight = 34.0;
constexpr double kMinHeight = 260.0;
constexpr std::size_t kLabelCharacters = 24;
// Cell values are written in cells at least this wide and tall.
constexpr double kMinTextCellWidth = 34.0, kMinTextCellHeight = 16.0;
constexpr std::size_t kMaxTitledCells = 2500;
// Column labels are at least this far apart (px).
constexpr double kMinLabelSpacing = 38.0;

AxisRange value_range(const HeatMap& m) {
  if (m.value_range) return *m.value_range;
  AxisRange r{INFINITY, -INFINITY};
  for (const auto& row : m.values)
    for (double v : row)
      if (std::isfinite(v)) r = {std::min(r.min, v), std::max(r.max, v)};
  if (!(r.min <= r.max)) return {0.0, 1.0};
  if (r.min == r.max) return {r.min - 0.5, r.max + 0.5};
  return r;
}

std::string short_label(const std::string& label) {
  if (label.size() <= kLabelCharacters) return escape_xml(label);
  return escape_xml(label.substr(0, kLabelCharacters - 1)) + "\u2026";
}

// Dark text on pale cells, white on dark ones.
const char* text_colour(double fraction) { return fraction > 0.55 ? "#ffffff" : "#111111"; }

// A category's colour: the ten of the line plots, then ten paler ones, then again.
std::string category_colour(std::size_t index) {
  static const std::array<const char*, 10> pale{"#8fb4e3", "#f4a582", "#92d08f", "#e6cf6e", "#c2a5cf",
                                                "#f1a7c3", "#80cdc1", "#bf9f8c", "#b0bec5", "#d4d36e"};
  return (index / 10) % 2 == 0 ? categorical_colour(index % 10) : std::string(pale[index % 10]);
}

}  // namespace

std::string heat_colour(double fraction) {
  // Stops of a yellow-green-blue ramp whose lightness falls monotonically.
  static const std::array<std::array<double, 3>, 5> stops{
      {{255, 255, 204}, {161, 218, 180}, {65, 182, 196}, {44, 127, 184}, {37, 52, 148}}};
  double f = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0) * static_cast<double>(stops.size() - 1);
  std::size_t i = std::min(static_cast<std::size_t>(f), stops.size() - 2);
  double t = f - static_cast<double>(i);
  std::array<int, 3> rgb{};
  for (std::size_t c = 0; c < 3; ++c) rgb[c] = static_cast<int>(std::lround(stops[i][c] + t * (stops[i + 1][c] - stops[i][c])));
  return fmt::format("#{:02x}{:02x}{:02x}", rgb[0], rgb[1], rgb[2]);
}

std::string render_heat_map(const HeatMap& m) {
  std::size_t columns = m.x_categories.size(), rows = m.y_categories.size();
  double cell_h = rows ? std::min(kMaxCellHeight, 400.0 / static_cast<double>(rows)) : kMaxCellHeight;
  double bottom = kTop + cell_h * static_cast<double>(rows);
  // Tall enough for the cells and, for a categorical map, a legend line of 18 px per category.
  double height = std::max({kMinHeight, bottom + kBottomMargin, kTop + 18.0 * static_cast<double>(m.categories.size()) + 20.0});
  const bool categorical = !m.categories.empty();
  // A categorical map's legend needs more room than a colour bar.
  const double right = categorical ? kWidth - 190.0 : kRight;
  double cell_w = columns ? (right - kLeft) / static_cast<double>(columns) : 0.0;
  AxisRange range = value_range(m);
  auto category = [&](double v) -> const std::string* {
    if (!std::isfinite(v) || v < 0 || v >= static_cast<double>(m.categories.size())) return nullptr;
    return &m.categories[static_cast<std::size_t>(v)];
  };
  auto fraction = [&](double v) { return (v - range.min) / (range.max - range.min); };
  std::string id = escape_xml(m.id);
  std::string title = escape_xml(m.title);
  std::string out = svg_opening(id, "plot heatmap", kWidth, height, title);
  out += fmt::format(
      "<text x=\"{0:.1f}\" y=\"22\" font-size=\"16\" font-weight=\"bold\" fill=\"#111111\">{1}</text>"
      "<text x=\"{0:.1f}\" y=\"40\" font-size=\"12\" fill=\"#333333\">{2}</text>",
      20.0, title, escape_xml(m.subtitle));
  // A categorical map of more cells than kMaxTitledCells is drawn without hover titles or cell
  // borders (its cells are then a few pixels wide; the values are in the data block), which keeps a
  // 10,000-task study's report under 5 MB.
  const bool compact = categorical && rows * columns > kMaxTitledCells;
  bool write_values = !categorical && cell_w >= kMinTextCellWidth && cell_h >= kMinTextCellHeight;
  out += "<g font-size=\"11\" text-anchor=\"middle\">";
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0, span = 1; c < columns; c += span) {
      double v = m.values.at(r).at(c);
      bool has = categorical ? category(v) != nullptr : std::isfinite(v);
      // A categorical map draws a run of equal cells in a row as one rect (data-span cells), which
      // keeps a 10,000-task study's maps small; a numeric map draws every cell.
      span = 1;
      if (categorical)
        while (c + span < columns && (has ? m.values[r][c + span] == v : category(m.values[r][c + span]) == nullptr)) ++span;
      double x = kLeft + cell_w * static_cast<double>(c), y = bottom - cell_h * static_cast<double>(r + 1);
      std::string fill = !has ? "#d6d6d6" : categorical ? category_colour(static_cast<std::size_t>(v)) : heat_colour(fraction(v));
      std::string shown = !has ? std::string("no value") : categorical ? *category(v) : fmt::format("{:.6g}", v);
      std::string at = span == 1 ? m.x_categories[c] : m.x_categories[c] + " to " + m.x_categories[c + span - 1];
      if (compact) {
        out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" data-row=\"{}\" data-column=\"{}\"{}/>",
                           x, y, cell_w * static_cast<double>(span), cell_h, fill, r, c,
                           span == 1 ? std::string() : fmt::format(" data-span=\"{}\"", span));
        continue;
      }
      out += fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" stroke=\"#ffffff\" data-row=\"{}\" "
          "data-column=\"{}\"{}><title>{} = {}, {} = {}: {}</title></rect>",
          x, y, cell_w * static_cast<double>(span), cell_h, fill, r, c, span == 1 ? std::string() : fmt::format(" data-span=\"{}\"", span),
          escape_xml(m.y_label), escape_xml(m.y_categories[r]), escape_xml(m.x_label), escape_xml(at), escape_xml(shown));
      if (write_values)
        out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"{}\">{}</text>", x + cell_w / 2.0, y + cell_h / 2.0 + 4.0,
                           has ? text_colour(fraction(v)) : "#555555", has ? fmt::format("{:.3g}", v) : std::string("\u2013"));
    }
  out += "</g><g font-size=\"12\" fill=\"#222222\">";
  // Every column's label where they fit, else every k-th, so that labels do not overrun each other.
  std::size_t label_every = cell_w > 0 ? static_cast<std::size_t>(std::ceil(kMinLabelSpacing / cell_w)) : 1;
  for (std::size_t c = 0; c < columns; c += std::max<std::size_t>(label_every, 1))
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>", kLeft + cell_w * (static_cast<double>(c) + 0.5),
                       bottom + 18.0, short_label(m.x_categories[c]));
  for (std::size_t r = 0; r < rows; ++r)
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>", kLeft - 8.0,
                       bottom - cell_h * (static_cast<double>(r) + 0.5) + 4.0, short_label(m.y_categories[r]));
  out += "</g>";
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"14\" text-anchor=\"middle\" fill=\"#111111\">{}</text>",
                     (kLeft + right) / 2.0, bottom + 44.0, escape_xml(m.x_label));
  out += fmt::format("<text x=\"20\" y=\"{:.1f}\" font-size=\"13\" fill=\"#111111\">{}</text>", kTop - 8.0,
                     escape_xml(m.y_label));
  double bar_x = right + 24.0, bar_top = kTop, bar_bottom = std::max(bottom, kTop + 120.0), steps = 20.0;
  if (categorical) {
    // The legend: a swatch and the name of each category, top down.
    out += "<g font-size=\"11\" fill=\"#222222\">";
    for (std::size_t i = 0; i < m.categories.size(); ++i) {
      double y0 = bar_top + 18.0 * static_cast<double>(i);
      out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"12\" height=\"12\" fill=\"{}\"/><text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>",
                         bar_x - 10.0, y0, category_colour(i), bar_x + 6.0, y0 + 10.0, short_label(m.categories[i]));
    }
    out += fmt::format("</g><text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" fill=\"#111111\">{}</text>", bar_x - 10.0,
                       bar_top - 8.0, escape_xml(m.value_label));
  }
  // The colour bar: the scale from its minimum (bottom) to its maximum (top).
  for (int i = 0; !categorical && i < static_cast<int>(steps); ++i) {
    double y0 = bar_bottom - (bar_bottom - bar_top) * (i + 1) / steps;
    out += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"16\" height=\"{:.1f}\" fill=\"{}\"/>", bar_x, y0,
                       (bar_bottom - bar_top) / steps + 0.5, heat_colour((i + 0.5) / steps));
  }
  if (!categorical)
    out += fmt::format(
      "<g font-size=\"11\" fill=\"#222222\"><text x=\"{0:.1f}\" y=\"{1:.1f}\">{2:.3g}</text><text x=\"{0:.1f}\" y=\"{3:.1f}\">{4:.3g}</text>"
      "</g><text transform=\"translate({5:.1f} {6:.1f}) rotate(-90)\" font-size=\"12\" text-anchor=\"middle\" fill=\"#111111\">{7}</text>",
      bar_x + 20.0, bar_top + 10.0, range.max, bar_bottom, range.min, bar_x + 62.0, (bar_top + bar_bottom) / 2.0,
      escape_xml(m.value_label));
  if (!m.note.empty())
    out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"14\" text-anchor=\"middle\" fill=\"#8a4b00\">{}</text>",
                       (kLeft + right) / 2.0, (kTop + bottom) / 2.0, escape_xml(m.note));
  return out + "</svg>";
}

}  // namespace stancesweep::results::report
