// The one line-plot renderer (results/report/line_plot.h): ticks, where points
// land, gaps, markers, legends, notes and escaping.
#include "results/report/line_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>

#include "tests/results/report/report_page.h"

namespace stancesweep::results::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

LinePlot plot_of(std::vector<PlotPoint> points, std::string label = "series a") {
  LinePlot plot;
  plot.id = "plot-test";
  plot.title = "A test plot";
  plot.x_label = "x (m)";
  plot.y_label = "y (s)";
  plot.series.push_back({"a", std::move(label), "#123456", LineStyle::Solid, std::move(points), {}});
  return plot;
}

struct Box {
  double x, y, width, height;
};

// The plot frame: the unfilled rectangle with the dark outline.
Box frame_of(const std::string& svg) {
  std::smatch m;
  std::regex frame(R"re(<rect x="([-0-9.]+)" y="([-0-9.]+)" width="([-0-9.]+)" height="([-0-9.]+)" fill="none" stroke="#333333"/>)re");
  EXPECT_TRUE(std::regex_search(svg, m, frame));
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
}

std::vector<std::pair<double, double>> polyline_vertices(const std::string& svg) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(svg, m, std::regex(R"re(<polyline[^>]* points="([^"]*)")re")));
  std::vector<std::pair<double, double>> vertices;
  std::string points = m[1];
  std::regex vertex(R"(([-0-9.]+),([-0-9.]+))");
  for (auto it = std::sregex_iterator(points.begin(), points.end(), vertex); it != std::sregex_iterator(); ++it)
    vertices.push_back({std::stod((*it)[1]), std::stod((*it)[2])});
  return vertices;
}

TEST(NiceTicks, AreRoundEvenlySpacedAndEncloseTheRange) {
  for (auto [lo, hi] : {std::pair{0.0, 1.0}, std::pair{-0.5, 0.5}, std::pair{150.0, 900.0}, std::pair{-0.25, 1.97},
                        std::pair{0.0123, 0.0456}, std::pair{-1234.0, -17.0}}) {
    std::vector<double> ticks = nice_ticks(lo, hi);
    ASSERT_GE(ticks.size(), 4u) << lo << ".." << hi;
    EXPECT_LE(ticks.size(), 13u) << lo << ".." << hi;
    EXPECT_LE(ticks.front(), lo);
    EXPECT_GE(ticks.back(), hi);
    double step = ticks[1] - ticks[0];
    double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 2.5) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9)
        << "step " << step;
    for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-9 * step);
    EXPECT_GT(ticks[1], lo) << "no empty interval below the range";
    EXPECT_LT(ticks[ticks.size() - 2], hi) << "no empty interval above the range";
  }
  EXPECT_EQ(nice_ticks(0.0, 1.0), (std::vector<double>{0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0}));
}

TEST(LinePlot, PointsLandWhereTheAxesSayTheyAre) {
  LinePlot plot = plot_of({{0.0, 0.0}, {0.5, 0.25}, {1.0, 1.0}});
  plot.y_range = AxisRange{0.0, 1.0};
  std::string svg = render_line_plot(plot);
  Box frame = frame_of(svg);
  std::vector<std::pair<double, double>> v = polyline_vertices(svg);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v[0].first, frame.x, 0.11);
  EXPECT_NEAR(v[0].second, frame.y + frame.height, 0.11) << "y = 0 at the bottom";
  EXPECT_NEAR(v[1].first, frame.x + 0.5 * frame.width, 0.11);
  EXPECT_NEAR(v[1].second, frame.y + 0.75 * frame.height, 0.11);
  EXPECT_NEAR(v[2].first, frame.x + frame.width, 0.11);
  EXPECT_NEAR(v[2].second, frame.y, 0.11) << "y = 1 at the top";
  for (const char* tick : {">0<", ">0.2<", ">0.4<", ">0.6<", ">0.8<", ">1.0<"}) EXPECT_NE(svg.find(tick), std::string::npos) << tick;
}

TEST(LinePlot, APointWithoutValueBreaksTheLine) {
  std::string svg = render_line_plot(plot_of({{0, 1}, {1, 2}, {2, kNaN}, {3, 1}, {4, 2}, {5, 3}}));
  EXPECT_EQ(test::polyline_vertex_counts(svg, "a"), (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(count(svg, "<circle"), 5u) << "a marker per point with a value";
}

TEST(LinePlot, DenseSeriesAreLinesOnlyExceptForIsolatedPoints) {
  std::vector<PlotPoint> points;
  for (int i = 0; i < 100; ++i) points.push_back({double(i), std::sin(0.1 * i)});
  EXPECT_EQ(count(render_line_plot(plot_of(points)), "<circle"), 0u);
  points[50].y = points[52].y = kNaN;  // point 51 has no neighbour: only a marker shows it
  std::string svg = render_line_plot(plot_of(points));
  EXPECT_EQ(count(svg, "<circle"), 1u);
  EXPECT_EQ(test::polyline_vertex_counts(svg, "a"), (std::vector<std::size_t>{50, 47}));
}

TEST(LinePlot, TheLegendNamesEverySeriesAndLabelledReference) {
  LinePlot plot = plot_of({{0, 1}, {1, 2}}, "hill, 150 Nm/rad");
  plot.series.push_back({"b", "srs, 150 Nm/rad", "#654321", LineStyle::Dashed, {{0, 2}, {1, 3}}, {}});
  plot.references.push_back({ReferenceLine::Axis::Horizontal, 1.5, "base level", "#999999", LineStyle::Dashed});
  plot.references.push_back({ReferenceLine::Axis::Vertical, 0.5, "", "#999999", LineStyle::Dotted});
  plot.legend_title = "configuration";
  std::string svg = render_line_plot(plot);
  for (const char* text : {">configuration<", ">hill, 150 Nm/rad<", ">srs, 150 Nm/rad<", ">base level<"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  EXPECT_EQ(count(svg, "stroke-dasharray=\"7 4\""), 4u) << "the dashed series and the dashed reference, each in the plot and the legend";
  EXPECT_EQ(count(svg, "stroke-dasharray=\"2 3\""), 1u) << "the unlabelled reference is drawn but has no legend entry";
}

TEST(LinePlot, LongLegendLabelsAreCutButKeptInTheirTitle) {
  std::string label = "a label far too long to fit beside the plot in the legend";
  std::string svg = render_line_plot(plot_of({{0, 1}, {1, 2}}, label));
  EXPECT_NE(svg.find("\u2026<title>" + label + "</title>"), std::string::npos);
}

TEST(LinePlot, AnEmptyPlotDrawsItsAxesAndItsNote) {
  LinePlot plot = plot_of({});
  plot.series.clear();
  plot.note = "no simulation is done yet";
  std::string svg = render_line_plot(plot);
  EXPECT_NE(svg.find(">no simulation is done yet<"), std::string::npos);
  EXPECT_NE(svg.find(">x (m)<"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 0u);
}

TEST(LinePlot, TextIsEscaped) {
  LinePlot plot = plot_of({{0, 1}, {1, 2}}, "<b>&\"'");
  plot.title = "a < b & c";
  std::string svg = render_line_plot(plot);
  EXPECT_EQ(svg.find("<b>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;b&gt;&amp;&quot;&#39;"), std::string::npos);
  EXPECT_NE(svg.find(">a &lt; b &amp; c<"), std::string::npos);
  EXPECT_EQ(escape_xml("plain"), "plain");
}

TEST(LinePlot, IsAStandaloneSvgWithItsIdAndNothingToFetch) {
  std::string svg = render_line_plot(plot_of({{0, 1}, {1, 2}}));
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"plot-test\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 6), "</svg>");
  EXPECT_EQ(svg.find("href"), std::string::npos);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_EQ(svg.find("<style"), std::string::npos);
  EXPECT_NE(svg.find("clip-path=\"url(#plot-test-clip)\""), std::string::npos) << "clip ids carry the plot id, unique in a page";
}

}  // namespace
}  // namespace stancesweep::results::report
