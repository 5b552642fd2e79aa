#pragma once
// The study report (docs/report.md): every figure of shared/docs/method.md 8
// built from a store, as one self-contained HTML page (inline SVG and CSS, the
// plotted numbers embedded as JSON) or as one SVG file per plot.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "results/report/axis_plots.h"
#include "results/report/balance.h"
#include "results/report/muscle_groups.h"
#include "results/report/study_plots.h"
#include "results/report/study_view.h"

namespace stancesweep::results::report {

struct ReportOptions {
  std::optional<std::int64_t> balance_task_id;  // unset: the first task that fell
  // For a store without muscle_groups (written before the store kept them):
  // found by the caller, which may read the model; a store's own come first.
  MuscleGroupsInfo muscle_groups;
  std::string generator_version;                // of the stancesweep writing the report
  // The axes of the axis figures by name (axes.h), empty for the defaults.
  std::string x_axis, group_axis, heatmap_axes;  // heatmap_axes: "X,Y"
};

struct Report {
  StudyView study;                       // the first store's study (with the other parts of it folded in)
  std::vector<StudyView> other_studies;  // further studies given, drawn in the axis figures only
  std::vector<std::string> axis_names;   // every axis of the axis figures
  AxisChoice axes;
  MuscleGroupsInfo muscle_groups;
  BalanceTask balance;
  std::vector<Figure> figures;  // in page order
  std::string generator_version;
};

// Reads each store once; InputError for a bad --task (balance.h) or axis
// (axis_plots.h). Stores of one study (the same specification SHA-256) are
// combined into one; stores of other studies join the axis figures, told apart
// by the `store` axis; the other figures are of the first study.
Report build_report(const std::vector<const Store*>& stores, ReportOptions options);
Report build_report(const Store& store, ReportOptions options);

// The plotted data: every plot's series and points (NaN as null), the muscle
// groups and the task of the balance figure, as the page embeds it.
std::string report_data_json(const Report& report);

// Each writes beside the target under a temporary name and renames it into
// place, so a failure never leaves half a file. InputError naming the path
// when it cannot be written.
void write_report_html(const Report& report, const std::string& path);
// One <plot id>.svg per plot into `folder` (created if missing); the paths written.
std::vector<std::string> write_report_svgs(const Report& report, const std::string& folder);

}  // namespace stancesweep::results::report
