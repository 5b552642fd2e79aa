#pragma once
// Colours of the report's figures, as "#rrggbb" for SVG presentation attributes.
#include <cstddef>
#include <string>

#include "results/report/line_plot.h"

namespace stancesweep::results::report {

// A colour of one hue whose lightness falls with `darkness` in [0, 1]: 0 is a
// pale tint, 1 nearly black. Co-activation levels use it (darker = higher).
std::string shade(double hue_deg, double darkness);

// The hue of a muscle model's lines: hill blue, srs vermilion, others apart.
double muscle_model_hue(const std::string& muscle_model);
// A mid-dark shade of that hue, for one line per muscle model.
std::string muscle_model_colour(const std::string& muscle_model);

// Ten well-separated colours; series past the tenth reuse them with another
// line style, so up to thirty lines stay distinguishable.
std::string categorical_colour(std::size_t index);
LineStyle categorical_style(std::size_t index);

// hip green, knee blue, ankle orange.
std::string joint_colour(const std::string& joint);

}  // namespace stancesweep::results::report
