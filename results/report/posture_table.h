#pragma once
// The report's table of the standing posture beside the one the specification
// gives (method.md 2.2's table with its overrides): per coordinate, both values
// and their difference, for each distinct posture of the study's configurations
// (docs/optimisation.md, "Posture optimisation").
#include <string>

#include "results/report/study_view.h"

namespace stancesweep::results::report {

// The section <section id="posture">; empty when the store holds no postures.
std::string posture_html(const StudyView& study);

}  // namespace stancesweep::results::report
