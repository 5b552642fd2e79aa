#include "results/report/posture_table.h"

#include <fmt/format.h>

#include <cmath>

#include "results/report/line_plot.h"

namespace stancesweep::results::report {

namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

// Rotations in degrees (as method.md's table), translations in metres.
std::string value(double v, const std::string& unit) {
  if (!std::isfinite(v)) return "&ndash;";
  return unit == "rad" ? fmt::format("{:.2f}", v * kDegreesPerRadian) : fmt::format("{:.4f}", v);
}

bool same_posture(const ConfigPosture& a, const ConfigPosture& b) {
  return a.specified_q == b.specified_q && a.q == b.q && a.optimised == b.optimised;
}

}  // namespace

std::string posture_html(const StudyView& s) {
  const std::vector<ConfigPosture>& postures = s.definition.postures;
  const std::vector<std::string>& coordinates = s.definition.coordinate_names;
  if (postures.empty() || postures.size() != s.definition.configs.size()) return {};
  std::string out =
      "<section id=\"posture\"><h2>Standing posture: specified vs optimised</h2><p>The posture the simulations start from beside "
      "the one the specification gives (method.md 2.2's table with the [model] posture overrides): the standing equilibrium, "
      "leaned at the ankles until the COM is over the BOS centroid, or with [model] optimise_posture the optimised posture "
      "(the knee as given; the angles chosen to minimise the sum of squared joint torques of standing). Angles in degrees, "
      "translations in metres; coordinates at 0 in both are left out.</p>";
  std::vector<bool> shown(postures.size(), false);
  for (std::size_t first = 0; first < postures.size(); ++first) {
    if (shown[first]) continue;
    std::string configs;
    for (std::size_t r = first; r < postures.size(); ++r)
      if (!shown[r] && same_posture(postures[first], postures[r])) {
        shown[r] = true;
        configs += (configs.empty() ? "" : ", ") + escape_xml(s.definition.configs[r].config_id);
      }
    const ConfigPosture& p = postures[first];
    out += fmt::format("<p>Configurations {}: {}.", configs, p.optimised ? "optimised posture" : "standing equilibrium (not optimised)");
    if (p.optimised)
      out += fmt::format(" Sum of squared joint torques {:.1f} N<sup>2</sup> m<sup>2</sup> at the specified posture, {:.1f} at the "
                         "optimised one. {}",
                         p.objective_specified_Nm2, p.objective_Nm2, escape_xml(p.note));
    out += fmt::format(
        "</p><div class=\"table-wrap\"><table class=\"posture-table\" id=\"posture-table-{}\"><thead><tr><th class=\"text\">coordinate</th>"
        "<th class=\"text\">unit</th><th>specified</th><th>{}</th><th>{} &minus; specified</th></tr></thead><tbody>",
        first, p.optimised ? "optimised" : "standing", p.optimised ? "optimised" : "standing");
    for (std::size_t k = 0; k < coordinates.size() && k < p.q.size(); ++k) {
      if (p.specified_q[k] == 0.0 && p.q[k] == 0.0) continue;
      const std::string unit = k < p.units.size() ? p.units[k] : "";
      out += fmt::format("<tr><td class=\"text\">{}</td><td class=\"text\">{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                         escape_xml(coordinates[k]), unit == "rad" ? "deg" : escape_xml(unit), value(p.specified_q[k], unit),
                         value(p.q[k], unit), value(p.q[k] - p.specified_q[k], unit));
    }
    out += "</tbody></table></div>";
  }
  return out + "</section>";
}

}  // namespace stancesweep::results::report
