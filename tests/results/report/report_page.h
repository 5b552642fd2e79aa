#pragma once
// Reading a report page the way a test checks it: the embedded data block and
// what the SVG of each plot draws.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stancesweep::test {

// The JSON of <script type="application/json" id="report-data">; a failed
// gtest assertion (and an empty object) when the page has none.
nlohmann::json report_data(const std::string& html);

// The <svg ...>...</svg> element whose id is `id`; empty when there is none.
std::string svg_element(const std::string& html, const std::string& id);

// Vertices of each polyline the plot draws for the series `key`, in order.
std::vector<std::size_t> polyline_vertex_counts(const std::string& svg, const std::string& key);

// Lengths of the runs of consecutive points with a value (y not null):
// the polylines a series must draw (runs of one point draw only a marker).
std::vector<std::size_t> runs_with_values(const nlohmann::json& points);

}  // namespace stancesweep::test
