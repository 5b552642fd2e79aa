#include "results/report/study_plots.h"

#include <fmt/format.h>

#include <array>

#include <algorithm>
#include <cmath>
#include <functional>

#include "results/report/colours.h"
#include "results/report/muscle_pairs.h"

namespace stancesweep::results::report {

namespace {

constexpr const char* kTargetAxis = "target knee stiffness (Nm/rad)";

std::string muscle_model_name(const std::string& muscle_model) {
  if (muscle_model == "hill") return "Hill-type muscles (hill)";
  if (muscle_model == "srs") return "short-range-stiffness springs (srs)";
  if (muscle_model == "hill-srs") return "Hill-type muscles with short-range stiffness (hill-srs)";
  return muscle_model;
}

// The base level first (least co-activation), then the targets ascending.
std::vector<const LevelRecord*> levels_by_coactivation(const StudyView& study) {
  std::vector<const LevelRecord*> levels;
  if (const LevelRecord* base = study.base_level()) levels.push_back(base);
  for (const LevelRecord* l : study.target_levels()) levels.push_back(l);
  return levels;
}

bool any_value(const std::vector<PlotSeries>& series) {
  for (const PlotSeries& s : series)
    for (const PlotPoint& p : s.points)
      if (std::isfinite(p.y)) return true;
  return false;
}

// `value` of a level, or NaN unless the level's optimisation is done.
double if_done(const LevelRecord& level, const std::function<double(const LevelResult&)>& value) {
  return is_done(level.state) ? value(level.result) : kNotANumber;
}

// One point per target level at x = its target.
PlotSeries over_targets(PlotSeries series, const std::vector<const LevelRecord*>& levels,
                        const std::function<double(const LevelRecord&)>& value) {
  for (const LevelRecord* l : levels) series.points.push_back({l->definition.target_stiffness_Nm_per_rad, value(*l)});
  return series;
}

LinePlot target_plot(std::string id, std::string title, std::string y_label) {
  LinePlot plot;
  plot.id = std::move(id);
  plot.title = std::move(title);
  plot.x_label = kTargetAxis;
  plot.y_label = std::move(y_label);
  return plot;
}

// A panel per muscle model of a per-task value against D, a curve per configuration.
LinePlot per_task_panel(const StudyView& study, const std::string& muscle_model, const std::string& id_prefix,
                        const std::function<double(const TaskRecord&)>& value) {
  LinePlot plot;
  plot.id = id_prefix + muscle_model;
  plot.x_label = "platform displacement D (m), forward positive";
  plot.legend_title = "target knee stiffness";
  std::vector<const LevelRecord*> levels = levels_by_coactivation(study);
  for (std::size_t rank = 0; rank < levels.size(); ++rank) {
    const ConfigDefinition* config = study.config(muscle_model, levels[rank]->definition.level_id);
    if (!config) continue;
    double darkness = levels.size() > 1 ? static_cast<double>(rank) / static_cast<double>(levels.size() - 1) : 1.0;
    PlotSeries s{config->config_id, level_label(levels[rank]->definition), shade(muscle_model_hue(muscle_model), darkness),
                 LineStyle::Solid};
    for (const TaskRecord* t : study.tasks_of(config->config_id)) {
      s.points.push_back({t->definition.displacement_m, is_done(t->state) ? value(*t) : kNotANumber});
      s.task_ids.push_back(t->definition.task_id);
    }
    plot.series.push_back(std::move(s));
  }
  if (!any_value(plot.series)) plot.note = "no simulation of this muscle model is done yet";
  return plot;
}

LinePlot stability_panel(const StudyView& study, const std::string& muscle_model) {
  LinePlot plot = per_task_panel(study, muscle_model, "plot-stability-", [](const TaskRecord& t) { return t.result.stability_index; });
  plot.title = "Stability index vs displacement: " + muscle_model_name(muscle_model);
  plot.y_label = "stability index S (dimensionless)";
  plot.y_range = AxisRange{0.0, 1.0};
  return plot;
}

// The level with the highest target whose optimisation is done; nullptr if none.
const LevelRecord* highest_done_level(const StudyView& study) {
  std::vector<const LevelRecord*> levels = study.target_levels();
  auto done = std::find_if(levels.rbegin(), levels.rend(), [](const LevelRecord* l) { return is_done(l->state); });
  return done == levels.rend() ? nullptr : *done;
}

double mean_of(const std::vector<double>& values, const std::vector<std::size_t>& indices) {
  if (indices.empty()) return kNotANumber;
  double sum = 0.0;
  for (std::size_t i : indices) sum += values.at(i);
  return sum / static_cast<double>(indices.size());
}

std::vector<std::size_t> muscle_indices(const StudyView& study, const std::vector<std::string>& muscles) {
  std::vector<std::size_t> indices;
  const std::vector<std::string>& names = study.definition.muscle_names;
  for (const std::string& m : muscles) {
    auto it = std::find(names.begin(), names.end(), m);
    if (it != names.end()) indices.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  return indices;
}

}  // namespace

std::string muscle_model_label(const std::string& muscle_model) {
  if (muscle_model == "hill") return "Hill-type (hill)";
  if (muscle_model == "srs") return "SRS springs (srs)";
  if (muscle_model == "hill-srs") return "Hill + SRS (hill-srs)";
  return muscle_model;
}

std::string level_label(const LevelDefinition& level) {
  return level.is_base ? std::string("base") : fmt::format("{} Nm/rad", level.target_stiffness_Nm_per_rad);
}

Figure stability_figure(const StudyView& study) {
  std::vector<LinePlot> panels;
  for (const std::string& model : study.muscle_models()) panels.push_back(stability_panel(study, model));
  return {"figure-stability", "Stability index versus platform displacement",
          "S = 0 when the model falls during the perturbation, 1 - exp(-T^2) when it falls T seconds after it, 1 when it still "
          "stands at the end. One curve per configuration; darker curves have a higher target knee stiffness (more co-activation), "
          "the palest is the base level. Gaps are tasks not done (pending or failed).",
          std::move(panels),
          {}};
}

Figure time_to_fall_figure(const StudyView& study) {
  std::vector<LinePlot> panels;
  for (const std::string& model : study.muscle_models()) {
    LinePlot plot = per_task_panel(study, model, "plot-time-to-fall-", [](const TaskRecord& t) {
      return t.result.fell ? t.result.time_to_fall_s : kNotANumber;
    });
    plot.title = "Time to fall vs displacement: " + muscle_model_name(model);
    plot.y_label = "time to fall T (s), after the platform stops";
    plot.references.push_back({ReferenceLine::Axis::Horizontal, 0.0, "platform stops (T = 0)", "#777777", LineStyle::Dotted});
    panels.push_back(std::move(plot));
  }
  return {"figure-time-to-fall", "Time to fall versus platform displacement",
          "T, the first instant the COM's vertical projection leaves the base of support, counted from the moment the platform stops "
          "(negative: a fall during the perturbation). Tasks still standing at the end have no T: the curve breaks there (their S is "
          "1). One curve per configuration, darker for more co-activation.",
          std::move(panels),
          {}};
}

Figure activation_figure(const StudyView& study) {
  const LevelRecord* highest = highest_done_level(study);
  std::string at = highest ? level_label(highest->definition) : std::string("the highest level");
  LinePlot plot = target_plot("plot-activations", fmt::format("Muscles above {:g} % activation at {}", 100 * kActivationShown, at),
                              "activation (0 to 1)");
  plot.legend_title = "muscle";
  plot.y_range = AxisRange{0.0, 1.0};
  std::vector<const LevelRecord*> levels = study.target_levels();
  const std::vector<std::string>& muscles = study.definition.muscle_names;
  std::vector<std::size_t> above;
  for (std::size_t m = 0; highest && m < muscles.size(); ++m)
    if (highest->result.activations.at(m) > kActivationShown) above.push_back(m);
  auto activation_of = [](std::size_t m) {
    return [m](const LevelRecord& l) { return if_done(l, [m](const LevelResult& r) { return r.activations.at(m); }); };
  };
  auto activations = [&](std::size_t m) {
    std::vector<double> values;
    for (const LevelRecord* l : levels) values.push_back(activation_of(m)(*l));
    return values;
  };
  for (const MuscleEntry& entry : merge_equal_pairs(muscles, above, activations)) {
    std::size_t shown = plot.series.size();
    PlotSeries style{muscles[entry.muscle], entry.label, categorical_colour(shown), categorical_style(shown)};
    plot.series.push_back(over_targets(style, levels, activation_of(entry.muscle)));
  }
  if (!highest) plot.note = "no co-activation level is optimised yet";
  return {"figure-activations",
          "Muscle activations versus target knee stiffness",
          fmt::format("Optimised activation of every muscle whose activation exceeds {:g} % at the highest level done ({}), at each "
                      "target. Activations are held constant during the simulations. A left/right pair whose activations agree "
                      "within {:g} at every target is drawn once, as \"NAME (r = l)\".",
                      100 * kActivationShown, at, kPairTolerance),
          {plot},
          {}};
}

Figure group_force_figure(const StudyView& study, const MuscleGroupsInfo& groups) {
  LinePlot plot = target_plot("plot-group-forces", "Mean muscle force of flexor and extensor groups", "mean tendon force (N)");
  plot.legend_title = "muscle group (muscles)";
  std::vector<const LevelRecord*> levels = study.target_levels();
  for (const MuscleGroup& g : groups.groups) {
    std::vector<std::size_t> indices = muscle_indices(study, g.muscles);
    PlotSeries style{g.key(), fmt::format("{} {} ({})", g.joint, g.action, indices.size()), joint_colour(g.joint),
                     g.action == "flexors" ? LineStyle::Solid : LineStyle::Dashed};
    plot.series.push_back(over_targets(style, levels, [&indices](const LevelRecord& l) {
      return if_done(
          l, [&indices](const LevelResult& r) { return r.tendon_forces_N.empty() ? kNotANumber : mean_of(r.tendon_forces_N, indices); });
    }));
  }
  if (!groups.unavailable.empty()) plot.note = "muscle groups unavailable: see the muscle groups section";
  else if (!any_value(plot.series)) plot.note = "no co-activation level with muscle forces is done yet";
  return {"figure-group-forces",
          "Muscle group forces versus target knee stiffness",
          "Mean tendon force at the initial posture of the muscles in each group (both legs), from the static optimisation. "
          "Groups come from the signs of the moment arms at the initial posture (see Muscle groups below); flexors solid, "
          "extensors dashed.",
          {plot},
          {}};
}

Figure joint_stiffness_figure(const StudyView& study) {
  LinePlot plot = target_plot("plot-joint-stiffness", "Achieved joint stiffness vs target knee stiffness",
                              "flexion stiffness (Nm/rad), mean of both legs");
  plot.legend_title = "joint, estimate";
  std::vector<const LevelRecord*> levels = study.target_levels();
  using L = optimize::LevelMetrics;
  struct Estimate {
    const char* name;
    std::array<double L::*, 3> hip_knee_ankle;
    LineStyle style;
  };
  for (Estimate e : {Estimate{"SRS", {&L::hip_stiffness_srs, &L::knee_stiffness_srs, &L::ankle_stiffness_srs}, LineStyle::Solid},
                     Estimate{"Hill", {&L::hip_stiffness_hill, &L::knee_stiffness_hill, &L::ankle_stiffness_hill}, LineStyle::Dashed}})
    for (std::size_t j = 0; j < 3; ++j) {
      const char* joint = std::array{"hip", "knee", "ankle"}[j];
      double L::*member = e.hip_knee_ankle[j];
      PlotSeries style{fmt::format("{}_{}", joint, e.name), fmt::format("{}, {}", joint, e.name), joint_colour(joint), e.style};
      plot.series.push_back(over_targets(
          style, levels, [&](const LevelRecord& l) { return if_done(l, [&](const LevelResult& r) { return r.*member; }); }));
    }
  PlotSeries targets{"target", "target (knee)", "#444444", LineStyle::Dotted};
  plot.series.push_back(over_targets(targets, levels, [](const LevelRecord& l) { return l.definition.target_stiffness_Nm_per_rad; }));
  if (!any_value({plot.series.begin(), plot.series.end() - 1})) plot.note = "no co-activation level is optimised yet";
  return {"figure-joint-stiffness",
          "Achieved joint stiffness versus target knee stiffness",
          "Flexion stiffness k = -dtau/dq achieved by each optimised activation set, with fibre short-range stiffness (SRS, solid; the "
          "estimate the optimisation targets) and with Hill muscle stiffness (dashed). The dotted line marks the targets (y = x).",
          {plot},
          {}};
}

}  // namespace stancesweep::results::report
