#include "results/report/report.h"

#include <algorithm>
#include <cerrno>
#include <iterator>
#include <stdexcept>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "results/durable_file.h"
#include "results/report/html_page.h"
#include "results/report/refinement_plots.h"

namespace stancesweep::results::report {

namespace {

using nlohmann::ordered_json;

ordered_json number(double v) {
  return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr);
}

ordered_json series_json(const PlotSeries& s) {
  ordered_json points = ordered_json::array();
  for (const PlotPoint& p : s.points) points.push_back({number(p.x), number(p.y)});
  ordered_json out = {{"key", s.key}, {"label", s.label}, {"points", std::move(points)}};
  if (!s.task_ids.empty()) out["task_ids"] = s.task_ids;
  return out;
}

ordered_json plot_json(const LinePlot& plot) {
  ordered_json series = ordered_json::array(), references = ordered_json::array();
  for (const PlotSeries& s : plot.series) series.push_back(series_json(s));
  for (const ReferenceLine& r : plot.references)
    references.push_back(
        {{"axis", r.axis == ReferenceLine::Axis::Horizontal ? "horizontal" : "vertical"}, {"value", number(r.value)}, {"label", r.label}});
  return {{"title", plot.title},
          {"x_label", plot.x_label},
          {"y_label", plot.y_label},
          {"series", std::move(series)},
          {"references", std::move(references)},
          {"note", plot.note}};
}

ordered_json heat_map_json(const HeatMap& m) {
  ordered_json values = ordered_json::array();
  for (const std::vector<double>& row : m.values) {
    ordered_json cells = ordered_json::array();
    for (double v : row) cells.push_back(number(v));
    values.push_back(std::move(cells));
  }
  return {{"title", m.title},         {"subtitle", m.subtitle}, {"x_label", m.x_label},           {"y_label", m.y_label},
          {"value_label", m.value_label}, {"x_categories", m.x_categories}, {"y_categories", m.y_categories},
          {"values", std::move(values)},  {"note", m.note}, {"categories", m.categories}};
}

ordered_json counts_json(const StageCounts& c) {
  return {{"total", c.total}, {"done", c.done}, {"pending", c.pending}, {"failed", c.failed}};
}

ordered_json groups_json(const MuscleGroupsInfo& info) {
  ordered_json groups = ordered_json::array();
  for (const MuscleGroup& g : info.groups)
    groups.push_back({{"key", g.key()}, {"joint", g.joint}, {"action", g.action}, {"muscles", g.muscles}});
  return {{"source", info.source},
          {"model_file", info.model_file},
          {"posture", info.posture},
          {"unavailable", info.unavailable},
          {"warning", info.warning},
          {"groups", std::move(groups)}};
}

ordered_json balance_json(const BalanceTask& b) {
  if (!b.task) return nullptr;
  const TaskDefinition& d = b.task->definition;
  // The selector's other tasks, in its order (their panels: plot-balance-ap-choice-N ...).
  ordered_json choices = ordered_json::array();
  for (const BalanceTask& c : b.choices)
    choices.push_back({{"task_id", c.task->definition.task_id},
                       {"config_id", c.task->definition.config_id},
                       {"displacement_m", c.task->definition.displacement_m},
                       {"samples", c.trajectory.samples}});
  return {{"task_id", d.task_id},
          {"config_id", d.config_id},
          {"displacement_m", d.displacement_m},
          {"chosen_because", b.chosen_because},
          {"samples", b.trajectory.samples},
          {"choices", choices}};
}

// Writes `text` to a temporary file beside `path` and renames it over `path`.
void replace_file(const std::string& path, const std::string& text) {
  std::string temp = sibling_temp_path(path, "writing");
  std::ofstream out(temp, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  std::error_code ignored;
  if (!out) {
    std::string reason = std::strerror(errno);
    std::filesystem::remove(temp, ignored);
    throw InputError({path, 0, {}}, "cannot write the report: " + reason);
  }
  try {
    rename_replacing(temp, path);
  } catch (const InputError&) {
    std::filesystem::remove(temp, ignored);
    throw;
  }
}

}  // namespace

Report build_report(const std::vector<const Store*>& stores, ReportOptions options) {
  std::vector<StudyView> studies;
  for (const Store* store : stores) {
    StudyView view = read_study_view(*store);
    auto same = std::find_if(studies.begin(), studies.end(), [&](const StudyView& s) {
      return s.definition.provenance.spec_sha256 == view.definition.provenance.spec_sha256;
    });
    if (same == studies.end()) {
      studies.push_back(std::move(view));
      continue;
    }
    try {
      absorb_split_part(*same, view);
    } catch (const std::invalid_argument& e) {
      throw InputError({store->path(), 0, "STORE"}, e.what());
    }
  }
  Report r;
  r.study = std::move(studies.front());
  r.other_studies.assign(std::make_move_iterator(studies.begin() + 1), std::make_move_iterator(studies.end()));
  std::vector<const StudyView*> all{&r.study};
  for (const StudyView& s : r.other_studies) all.push_back(&s);
  StudyAxes axes = study_axes(all);
  r.axis_names = axes.names;
  r.axes = choose_axes(axes, options.x_axis, options.group_axis, options.heatmap_axes);
  std::vector<const Store*> parts;  // the first study's stores (its shards, when split)
  for (const Store* store : stores)
    if (store->definition().provenance.spec_sha256 == r.study.definition.provenance.spec_sha256) parts.push_back(store);
  r.balance = choose_balance_task(parts, r.study, options.balance_task_id);
  // The store's own groups; the caller's only for a store written before the store kept them.
  std::optional<MuscleGroupsInfo> stored = stored_muscle_groups(r.study.definition);
  r.muscle_groups = stored ? std::move(*stored) : std::move(options.muscle_groups);
  r.generator_version = std::move(options.generator_version);
  r.figures = {stability_figure(r.study),
               stability_heat_figure(axes),
               time_to_fall_figure(r.study),
               overall_axis_figure(axes, r.axes),
               overall_heat_figure(axes, r.axes),
               margins_figure(r.study),
               fall_mode_figure(r.study),
               activation_figure(r.study),
               group_force_figure(r.study, r.muscle_groups),
               joint_stiffness_figure(r.study),
               balance_figure(r.study, r.balance)};
  mark_margins(r.figures.front(), r.study);
  return r;
}

Report build_report(const Store& store, ReportOptions options) {
  return build_report(std::vector<const Store*>{&store}, std::move(options));
}

std::string report_data_json(const Report& report) {
  ordered_json figures = ordered_json::array(), plots = ordered_json::object(), heat_maps = ordered_json::object();
  for (const Figure& f : report.figures) {
    ordered_json panel_ids = ordered_json::array(), map_ids = ordered_json::array();
    for (const LinePlot& p : f.panels) {
      panel_ids.push_back(p.id);
      plots[p.id] = plot_json(p);
    }
    for (const HeatMap& m : f.heat_maps) {
      map_ids.push_back(m.id);
      heat_maps[m.id] = heat_map_json(m);
    }
    figures.push_back({{"id", f.id}, {"panels", std::move(panel_ids)}, {"heat_maps", std::move(map_ids)}});
  }
  ordered_json other_stores = ordered_json::array();
  for (const StudyView& o : report.other_studies) other_stores.push_back({{"path", o.store_path}, {"parts", o.part_paths}});
  const std::vector<std::string>& names = report.axis_names;
  const StudyView& s = report.study;
  ordered_json data = {{"format", "stancesweep-report-data"},
                       {"version", 1},
                       {"generator_version", report.generator_version},
                       {"store",
                        {{"path", s.store_path},
                         {"spec_sha256", s.definition.provenance.spec_sha256},
                         {"parts", s.part_paths},
                         {"partial", s.partial()},
                         {"levels", counts_json(s.level_counts)},
                         {"tasks", counts_json(s.task_counts)}}},
                       {"other_stores", std::move(other_stores)},
                       {"axes",
                        {{"names", names},
                         {"x", names.at(report.axes.x)},
                         {"group", names.at(report.axes.group)},
                         {"heatmap", {names.at(report.axes.heat_x), names.at(report.axes.heat_y)}}}},
                       {"figures", std::move(figures)},
                       {"plots", std::move(plots)},
                       {"heat_maps", std::move(heat_maps)},
                       {"muscle_groups", groups_json(report.muscle_groups)},
                       {"balance_task", balance_json(report.balance)}};
  return data.dump();
}

void write_report_html(const Report& report, const std::string& path) {
  replace_file(path, render_html(report));
}

std::vector<std::string> write_report_svgs(const Report& report, const std::string& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw InputError({folder, 0, "-o"}, "cannot create the folder for the SVG files: " + error.message());
  std::vector<std::string> written;
  auto write = [&](const std::string& id, const std::string& svg) {
    std::string path = (std::filesystem::path(folder) / (id + ".svg")).string();
    replace_file(path, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg + "\n");
    written.push_back(path);
  };
  for (const Figure& f : report.figures) {
    for (const LinePlot& p : f.panels) write(p.id, render_line_plot(p));
    for (const HeatMap& m : f.heat_maps) write(m.id, render_heat_map(m));
  }
  return written;
}

}  // namespace stancesweep::results::report
