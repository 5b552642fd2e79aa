#include "tests/results/report/report_page.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace stancesweep::test {

nlohmann::json report_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  std::size_t begin = html.find(open);
  std::size_t end = begin == std::string::npos ? begin : html.find("</script>", begin);
  if (end == std::string::npos) {
    ADD_FAILURE() << "the page has no report-data block";
    return nlohmann::json::object();
  }
  begin += open.size();
  return nlohmann::json::parse(html.substr(begin, end - begin));
}

std::string svg_element(const std::string& html, const std::string& id) {
  std::size_t at = html.find("id=\"" + id + "\"");
  if (at == std::string::npos) return {};
  std::size_t begin = html.rfind("<svg", at), end = html.find("</svg>", at);
  if (begin == std::string::npos || end == std::string::npos) return {};
  return html.substr(begin, end + 6 - begin);
}

std::vector<std::size_t> polyline_vertex_counts(const std::string& svg, const std::string& key) {
  std::vector<std::size_t> counts;
  const std::string open = "<g data-series=\"" + key + "\">", points_attribute = " points=\"";
  std::size_t begin = svg.find(open);
  if (begin == std::string::npos) return counts;
  std::size_t end = svg.find("</g>", begin);
  for (std::size_t at = svg.find("<polyline", begin); at < end; at = svg.find("<polyline", at + 1)) {
    std::size_t first = svg.find(points_attribute, at) + points_attribute.size();
    std::size_t last = svg.find('"', first);
    counts.push_back(static_cast<std::size_t>(std::count(svg.begin() + first, svg.begin() + last, ' ')) + 1);
  }
  return counts;
}

std::vector<std::size_t> runs_with_values(const nlohmann::json& points) {
  std::vector<std::size_t> runs;
  std::size_t run = 0;
  for (const nlohmann::json& p : points) {
    if (!p[1].is_null()) {
      ++run;
      continue;
    }
    if (run > 1) runs.push_back(run);
    run = 0;
  }
  if (run > 1) runs.push_back(run);
  return runs;
}

}  // namespace stancesweep::test
