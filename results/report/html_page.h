#pragma once
// The report as one self-contained HTML page: inline CSS and SVG, the plotted
// data as <script type="application/json" id="report-data">, no scripts to
// run and nothing to fetch (a Content-Security-Policy forbids every load).
#include <string>

#include "results/report/report.h"

namespace stancesweep::results::report {

std::string render_html(const Report& report);

}  // namespace stancesweep::results::report
