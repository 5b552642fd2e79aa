#pragma once
// Figures over any axis of the study (docs/report.md, "Axes"): overall
// stability against one axis with a line per value of another, as heat maps
// over two axes, and the stability index over level x displacement. Axes not
// drawn and holding more than one value split a figure into panels, one per
// combination of their values, so no point stands for several configurations.
#include <cstddef>

#include "results/report/axes.h"
#include "results/report/study_plots.h"

namespace stancesweep::results::report {

// The axes a report draws; defaults: x the level's target stiffness, a line
// per muscle model; the heat map over x and the first other axis with several
// values (or the group axis).
struct AxisChoice {
  std::size_t x = 1, group = 0;
  std::size_t heat_x = 1, heat_y = 0;
};

// --x, --group, --heatmap X,Y as given (empty: the default); InputError naming
// the option for an unknown axis, or the same axis twice.
AxisChoice choose_axes(const StudyAxes& axes, const std::string& x, const std::string& group, const std::string& heatmap);

// The axis' name as an axis label, with units where known.
std::string axis_title(const std::string& name);

// `plot-overall` (or `plot-overall-1` ... with several panels).
Figure overall_axis_figure(const StudyAxes& axes, const AxisChoice& choice);
// `heatmap-overall` (or `heatmap-overall-1` ...).
Figure overall_heat_figure(const StudyAxes& axes, const AxisChoice& choice);
// `heatmap-stability-<muscle model>` (numbered with further axes): S per task,
// rows the levels, columns the displacements.
Figure stability_heat_figure(const StudyAxes& axes);

}  // namespace stancesweep::results::report
