#include "results/report/axis_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/common/input_error.h"
#include "results/report/colours.h"

namespace stancesweep::results::report {

namespace {

struct Facet {
  std::string label;  // "" when the figure has one panel
  std::vector<const AxisPoint*> points;
};

// The position of a point's value on an axis, for ordering.
std::size_t rank_of(const StudyAxes& axes, std::size_t axis, const std::string& value) {
  const std::vector<std::string>& v = axes.values[axis];
  return static_cast<std::size_t>(std::find(v.begin(), v.end(), value) - v.begin());
}

// The points grouped by their values on `facet_axes`, in the axes' value order.
std::vector<Facet> facets(const StudyAxes& axes, const std::vector<std::size_t>& facet_axes) {
  std::map<std::vector<std::size_t>, Facet> by_key;
  for (const AxisPoint& p : axes.points) {
    std::vector<std::size_t> key;
    for (std::size_t a : facet_axes) key.push_back(rank_of(axes, a, p.values[a]));
    Facet& f = by_key[key];
    if (f.points.empty()) f.label = facet_label(axes, facet_axes, p);
    f.points.push_back(&p);
  }
  std::vector<Facet> out;
  for (auto& [key, f] : by_key) out.push_back(std::move(f));
  return out;
}

const AxisPoint* point_at(const Facet& f, std::size_t axis_a, const std::string& a, std::size_t axis_b, const std::string& b) {
  for (const AxisPoint* p : f.points)
    if (p->values[axis_a] == a && p->values[axis_b] == b) return p;
  return nullptr;
}

std::string numbered(const std::string& id, std::size_t index, std::size_t count) {
  return count == 1 ? id : fmt::format("{}-{}", id, index + 1);
}

std::string series_colour(const StudyAxes& axes, std::size_t group, std::size_t index, const std::string& value) {
  return axes.names[group] == kMuscleModelAxis ? muscle_model_colour(value) : categorical_colour(index);
}

std::string facet_note(const std::vector<std::size_t>& facet_axes, const StudyAxes& axes) {
  if (facet_axes.empty()) return "";
  std::vector<std::string> names;
  for (std::size_t a : facet_axes) names.push_back(axes.names[a]);
  return fmt::format(" One panel per combination of {}, the axes not drawn.", join(names));
}

}  // namespace

std::string axis_title(const std::string& name) {
  if (name == kMuscleModelAxis) return "muscle model";
  if (name == kTargetAxis) return "target knee stiffness (Nm/rad)";
  if (name == kStoreAxis) return "store";
  if (name == "contact.stiffness") return "contact stiffness (Pa)";
  if (name.ends_with("_s")) return name.substr(0, name.size() - 2) + " (s)";
  return name;
}

AxisChoice choose_axes(const StudyAxes& axes, const std::string& x, const std::string& group, const std::string& heatmap) {
  AxisChoice c;
  if (!x.empty()) c.x = axes.index(x, "--x");
  if (!group.empty()) c.group = axes.index(group, "--group");
  if (c.x == c.group)
    throw InputError({"", 0, "--group"}, fmt::format("--x and --group both name the axis {}; choose two axes", axes.names[c.x]));
  c.heat_x = c.x;
  std::vector<std::size_t> rest = axes.others({c.x, c.group});
  c.heat_y = rest.empty() ? c.group : rest.front();
  if (!heatmap.empty()) {
    auto comma = heatmap.find(',');
    if (comma == std::string::npos)
      throw InputError({"", 0, "--heatmap"}, fmt::format("expected two axes as X,Y, found '{}'", heatmap));
    c.heat_x = axes.index(heatmap.substr(0, comma), "--heatmap");
    c.heat_y = axes.index(heatmap.substr(comma + 1), "--heatmap");
    if (c.heat_x == c.heat_y) throw InputError({"", 0, "--heatmap"}, "names the same axis twice; choose two axes");
  }
  return c;
}

Figure overall_axis_figure(const StudyAxes& axes, const AxisChoice& choice) {
  std::size_t x = choice.x, g = choice.group;
  std::vector<std::size_t> facet_axes = axes.others({x, g});
  std::vector<Facet> panels = facets(axes, facet_axes);
  // Text values on a numeric axis (the base level on the target axis) are horizontal lines, not points.
  std::vector<std::string> x_numbers, x_text;
  for (const std::string& v : axes.values[x]) (axes.numeric[x] && std::isnan(axis_number(v)) ? x_text : x_numbers).push_back(v);
  Figure f{"figure-overall", fmt::format("Overall stability versus {}", axis_title(axes.names[x])), "", {}, {}};
  for (std::size_t i = 0; i < panels.size(); ++i) {
    LinePlot plot;
    plot.id = numbered("plot-overall", i, panels.size());
    plot.title = panels[i].label.empty() ? fmt::format("Overall stability vs {}", axis_title(axes.names[x]))
                                          : "Overall stability: " + panels[i].label;
    plot.x_label = axis_title(axes.names[x]);
    plot.y_label = "overall stability (m): area under S(D)";
    plot.legend_title = axis_title(axes.names[g]);
    if (!axes.numeric[x]) plot.x_categories = x_numbers;
    for (std::size_t s = 0; s < axes.values[g].size(); ++s) {
      const std::string& gv = axes.values[g][s];
      std::string colour = series_colour(axes, g, s, gv);
      PlotSeries series{gv, axes.names[g] == kMuscleModelAxis ? muscle_model_label(gv) : gv, colour, LineStyle::Solid};
      bool any_point = false;
      for (std::size_t k = 0; k < x_numbers.size(); ++k) {
        const AxisPoint* p = point_at(panels[i], x, x_numbers[k], g, gv);
        any_point = any_point || p;
        series.points.push_back({axes.numeric[x] ? axis_number(x_numbers[k]) : static_cast<double>(k), p ? p->overall_m : kNotANumber});
      }
      if (any_point) plot.series.push_back(std::move(series));
      for (const std::string& text : x_text)
        if (const AxisPoint* p = point_at(panels[i], x, text, g, gv); p && std::isfinite(p->overall_m))
          plot.references.push_back({ReferenceLine::Axis::Horizontal, p->overall_m, fmt::format("{} {} level", gv, text), colour, LineStyle::Dashed});
    }
    bool any = plot.references.size() > 0;
    for (const PlotSeries& s : plot.series)
      for (const PlotPoint& p : s.points) any = any || std::isfinite(p.y);
    if (!any) plot.note = "no configuration has all of its tasks done yet";
    f.panels.push_back(std::move(plot));
  }
  f.caption = fmt::format(
      "Area under S(D) over the displacement grid (trapezoid rule, D in metres), for configurations whose tasks are all done; one line "
      "per {}.{}{}",
      axis_title(axes.names[g]), x_text.empty() ? "" : " The base level (minimum activation, no stiffness target) is a dashed horizontal line.",
      facet_note(facet_axes, axes));
  return f;
}

Figure overall_heat_figure(const StudyAxes& axes, const AxisChoice& choice) {
  std::size_t x = choice.heat_x, y = choice.heat_y;
  std::vector<std::size_t> facet_axes = axes.others({x, y});
  std::vector<Facet> panels = facets(axes, facet_axes);
  Figure f{"figure-overall-heatmap",
           fmt::format("Overall stability over {} and {}", axis_title(axes.names[x]), axis_title(axes.names[y])),
           fmt::format("Each cell is the area under S(D) (m) of one configuration; grey cells are configurations not done (pending or "
                       "failed tasks). One colour scale for every panel.{}",
                       facet_note(facet_axes, axes)),
           {},
           {}};
  AxisRange range{INFINITY, -INFINITY};
  for (const AxisPoint& p : axes.points)
    if (std::isfinite(p.overall_m)) range = {std::min(range.min, p.overall_m), std::max(range.max, p.overall_m)};
  for (std::size_t i = 0; i < panels.size(); ++i) {
    HeatMap m;
    m.id = numbered("heatmap-overall", i, panels.size());
    m.title = "Overall stability";
    m.subtitle = panels[i].label;
    m.x_label = axis_title(axes.names[x]);
    m.y_label = axis_title(axes.names[y]);
    m.value_label = "overall stability (m)";
    m.x_categories = axes.values[x];
    m.y_categories = axes.values[y];
    if (range.min < range.max) m.value_range = range;
    for (const std::string& yv : m.y_categories) {
      std::vector<double> row;
      for (const std::string& xv : m.x_categories) {
        const AxisPoint* p = point_at(panels[i], x, xv, y, yv);
        row.push_back(p ? p->overall_m : kNotANumber);
      }
      m.values.push_back(std::move(row));
    }
    if (!(range.min <= range.max)) m.note = "no configuration has all of its tasks done yet";
    f.heat_maps.push_back(std::move(m));
  }
  return f;
}

Figure stability_heat_figure(const StudyAxes& axes) {
  const std::size_t target = 1;
  std::vector<std::size_t> facet_axes{0};  // always a panel per muscle model
  for (std::size_t a : axes.others({0, target})) facet_axes.push_back(a);
  std::vector<double> displacements;
  for (const AxisPoint& p : axes.points)
    for (const TaskRecord* t : p.study->tasks_of(p.config->config_id)) displacements.push_back(t->definition.displacement_m);
  std::sort(displacements.begin(), displacements.end());
  displacements.erase(std::unique(displacements.begin(), displacements.end()), displacements.end());
  Figure f{"figure-stability-heatmap", "Stability index over level and displacement",
           "Each cell is the stability index S of one task (0: falls during the perturbation, 1: still standing at the end); rows are "
           "the co-activation levels, columns the platform displacements; grey cells are tasks not done. A panel per muscle model" +
               std::string(facet_axes.size() > 1 ? " and combination of the other axes." : "."),
           {},
           {}};
  std::vector<Facet> panels = facets(axes, facet_axes);
  std::map<std::string, std::size_t> per_model;
  for (const Facet& facet : panels) ++per_model[facet.points.front()->values[0]];
  std::map<std::string, std::size_t> seen;
  for (const Facet& facet : panels) {
    const std::string& model = facet.points.front()->values[0];
    HeatMap m;
    m.id = numbered("heatmap-stability-" + model, seen[model]++, per_model[model]);
    m.title = "Stability index, " + muscle_model_label(model);
    m.subtitle = facet.label;
    m.x_label = "platform displacement D (m)";
    m.y_label = axis_title(kTargetAxis);
    m.value_label = "stability index S";
    m.value_range = AxisRange{0.0, 1.0};
    for (double d : displacements) m.x_categories.push_back(fmt::format("{:g}", d));
    for (const std::string& level : axes.values[target]) {
      const AxisPoint* p = nullptr;
      for (const AxisPoint* candidate : facet.points)
        if (candidate->values[target] == level) p = candidate;
      if (!p) continue;
      m.y_categories.push_back(level);
      std::vector<double> row(displacements.size(), kNotANumber);
      for (const TaskRecord* t : p->study->tasks_of(p->config->config_id)) {
        auto at = std::lower_bound(displacements.begin(), displacements.end(), t->definition.displacement_m);
        if (is_done(t->state)) row[static_cast<std::size_t>(at - displacements.begin())] = t->result.stability_index;
      }
      m.values.push_back(std::move(row));
    }
    f.heat_maps.push_back(std::move(m));
  }
  return f;
}

}  // namespace stancesweep::results::report
