#include "results/report/html_page.h"

#include <fmt/format.h>

#include <cmath>

#include "results/report/level_diagnostics.h"
#include "results/report/posture_table.h"
#include "results/report/stability_warnings.h"

namespace stancesweep::results::report {

namespace {

// Plain, print-friendly styles; the SVGs carry their own presentation attributes.
constexpr const char* kStyle = R"(
body { font-family: Helvetica, Arial, sans-serif; color: #111; max-width: 1000px; margin: 24px auto; padding: 0 16px; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { font-size: 1.3em; margin-top: 2em; border-bottom: 1px solid #bbb; }
nav a { margin-right: 1em; }
.banner { padding: 12px 16px; border-radius: 4px; margin: 16px 0; }
.banner.partial { background: #fff3dd; border: 2px solid #e08a00; }
.banner.failed { background: #fdeaea; border: 2px solid #c62828; }
figure { margin: 28px 0; break-inside: avoid; }
svg.plot, svg.plot-choice { display: block; max-width: 100%; height: auto; margin: 8px 0; }
.choice-alt { display: none; }
.choice-caption { font-size: 0.92em; color: #333; }
figcaption { font-size: 0.92em; color: #333; }
.table-wrap { overflow-x: auto; }
table { border-collapse: collapse; font-size: 0.85em; margin: 8px 0; }
th, td { border: 1px solid #c8c8c8; padding: 3px 7px; text-align: right; white-space: nowrap; }
th { background: #f0f0f0; }
td.text, th.text { text-align: left; white-space: normal; }
pre { background: #f6f6f6; padding: 10px; overflow-x: auto; font-size: 0.85em; }
code { font-size: 0.95em; }
@media print {
  body { max-width: none; margin: 0; }
  nav { display: none; }
  h2 { break-after: avoid; }
  .table-wrap { overflow: visible; }
}
)";

std::string esc(const std::string& text) {
  return escape_xml(text);
}

std::string cell_text(const Column& c, std::size_t row) {
  switch (c.kind) {
    case ColumnKind::Float64: {
      double v = std::get<std::vector<double>>(c.values)[row];
      return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("&ndash;");
    }
    case ColumnKind::Int64:
      return fmt::format("{}", std::get<std::vector<std::int64_t>>(c.values)[row]);
    case ColumnKind::Bool:
      return std::get<std::vector<std::int64_t>>(c.values)[row] ? "yes" : "no";
    case ColumnKind::String:
      return esc(std::get<std::vector<std::string>>(c.values)[row]);
  }
  return {};
}

// Text columns align left, numbers right.
const char* text_class(const Column& c) {
  return c.kind == ColumnKind::String ? " class=\"text\"" : "";
}

// A store table as it is stored (every column, in order); NaN shows as a dash.
std::string table_html(const Table& table, const std::string& id) {
  std::string out = fmt::format("<div class=\"table-wrap\"><table id=\"{}\"><thead><tr>", id);
  for (const Column& c : table.columns()) out += fmt::format("<th{}>{}</th>", text_class(c), esc(c.name));
  out += "</tr></thead><tbody>";
  for (std::size_t row = 0; row < table.rows(); ++row) {
    out += "<tr>";
    for (const Column& c : table.columns()) out += fmt::format("<td{}>{}</td>", text_class(c), cell_text(c, row));
    out += "</tr>";
  }
  return out + "</tbody></table></div>";
}

std::string key_value_rows(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string out = "<table><tbody>";
  for (const auto& [key, value] : rows)
    out += fmt::format("<tr><th class=\"text\">{}</th><td class=\"text\">{}</td></tr>", esc(key), esc(value));
  return out + "</tbody></table>";
}

std::string counts_text(const StageCounts& c, const char* what) {
  return fmt::format("{} of {} {} done ({} failed, {} pending)", c.done, c.total, what, c.failed, c.pending);
}

std::string header_html(const Report& r) {
  const StudyView& s = r.study;
  std::string out = fmt::format(
      "<header><h1>StanceSweep study report</h1><p>Study <code>{}</code>, store <code>{}</code>: {} configurations, "
      "{} simulation tasks, {} co-activation levels.</p>",
      esc(s.definition.provenance.spec_file), esc(s.store_path), s.definition.configs.size(), s.definition.tasks.size(),
      s.definition.levels.size());
  out += "<nav>";
  for (const auto& [id, name] : std::vector<std::pair<std::string, std::string>>{{"store-status", "Status"},
                                                                                 {"figure-stability", "Stability"},
                                                                                 {"figure-stability-heatmap", "S heat maps"},
                                                                                 {"figure-time-to-fall", "Time to fall"},
                                                                                 {"figure-overall", "Overall"},
                                                                                 {"figure-overall-heatmap", "Overall heat maps"},
                                                                                 {"figure-margins", "Margins"},
                                                                                 {"figure-fall-modes", "Fall modes"},
                                                                                 {"figure-activations", "Activations"},
                                                                                 {"figure-group-forces", "Group forces"},
                                                                                 {"figure-joint-stiffness", "Joint stiffness"},
                                                                                 {"figure-balance", "COM and BOS"},
                                                                                 {"summary", "Summary tables"},
                                                                                 {"level-diagnostics", "Optimisation diagnostics"},
                                                                                 {"muscle-groups", "Muscle groups"},
                                                                                 {"specification", "Specification"},
                                                                                 {"provenance", "Provenance"}})
    out += fmt::format("<a href=\"#{}\">{}</a>", id, name);
  return out + "</nav></header>";
}

std::string banners_html(const StudyView& s) {
  std::string out;
  if (s.partial())
    out += fmt::format(
        "<div id=\"partial-banner\" class=\"banner partial\" role=\"status\"><strong>Partial sweep: the study is not finished.</strong> "
        "So far {}, and {}. The figures show only what is committed; <code>stancesweep resume {}</code> continues the "
        "sweep.{}</div>",
        counts_text(s.level_counts, "optimisation levels"), counts_text(s.task_counts, "simulation tasks"), esc(s.store_path),
        s.writer_active ? " A sweep is writing this store now." : "");
  if (s.level_counts.failed + s.task_counts.failed > 0)
    out += fmt::format(
        "<div id=\"failures-banner\" class=\"banner failed\" role=\"status\"><strong>{} optimisation levels and {} simulation tasks "
        "failed.</strong> Their points are missing from the figures; the error of each is in <code>stancesweep query {} "
        "--table tasks --where 'status == \"failed\"'</code> (and <code>--table levels</code>).</div>",
        s.level_counts.failed, s.task_counts.failed, esc(s.store_path));
  return out + few_points_banner_html(s);
}

std::string status_html(const StudyView& s) {
  std::string out =
      "<section id=\"store-status\"><h2>Status of the store</h2><table><thead><tr><th class=\"text\">stage</th><th>total</th>"
      "<th>done</th><th>pending</th><th>failed</th></tr></thead><tbody>";
  for (const auto& [stage, c] : {std::pair{"optimisation levels", s.level_counts}, std::pair{"simulation tasks", s.task_counts}})
    out += fmt::format("<tr><td class=\"text\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", stage, c.total, c.done, c.pending,
                       c.failed);
  out += "</tbody></table>";
  out += fmt::format("<p>Healthy: {}. Last commit: {}. Writer: {}.</p>", s.health_problems.empty() ? "yes" : "no",
                     s.metadata.updated_utc.empty() ? std::string("never") : esc(s.metadata.updated_utc),
                     s.writer_active ? "a process is writing this store now" : "none");
  if (!s.health_problems.empty()) {
    out += "<ul>";
    for (const std::string& p : s.health_problems) out += fmt::format("<li>{}</li>", esc(p));
    out += "</ul>";
  }
  return out + "</section>";
}

// A figure's selector without scripts: the chosen <option> is :checked, and the
// figure shows the view whose option is (CSS :has). Where :has is unknown the
// default view stays and the selector does nothing.
std::string choice_picker_html(const Figure& f) {
  std::string options = fmt::format("<option value=\"0\" selected>{}</option>", esc(f.default_choice)), rules;
  for (std::size_t i = 1; i <= f.choices.size(); ++i) {
    options += fmt::format("<option value=\"{0}\" id=\"{1}-option-{0}\" class=\"alt\">{2}</option>", i, esc(f.id),
                           esc(f.choices[i - 1].label));
    rules += fmt::format("#{0}:has(#{0}-option-{1}:checked) #{0}-choice-{1} {{ display: block; }}\n", f.id, i);
  }
  // The figure's caption describes the default view; each other view has its own.
  rules += fmt::format("#{0}:has(option.alt:checked) .choice-default, #{0}:has(option.alt:checked) > figcaption {{ display: none; }}\n",
                       f.id);
  return fmt::format("<p class=\"choice-picker\"><label for=\"{0}-select\">Task shown: </label><select id=\"{0}-select\">{1}</select> "
                     "(each configuration's largest |D| that falls after the platform stopped)</p><style>{2}</style>",
                     esc(f.id), options, rules);
}

std::string choice_views_html(const Figure& f) {
  std::string views;
  for (std::size_t i = 1; i <= f.choices.size(); ++i) {
    const FigureChoice& c = f.choices[i - 1];
    views += fmt::format("<div class=\"choice-alt\" id=\"{}-choice-{}\"><p class=\"choice-caption\">{}</p>", esc(f.id), i, esc(c.caption));
    for (const LinePlot& panel : c.panels) {
      // Hidden views are not plots of the page (svg.plot): only the shown view lays out.
      std::string svg = render_line_plot(panel);
      const std::string plot_class = "class=\"plot\"";
      if (std::size_t at = svg.find(plot_class); at != std::string::npos) svg.replace(at, plot_class.size(), "class=\"plot-choice\"");
      views += svg;
    }
    views += "</div>";
  }
  return views;
}

std::string figure_html(const Figure& f) {
  std::string out = fmt::format("<figure id=\"{}\"><h2>{}</h2>", esc(f.id), esc(f.heading));
  const bool choices = !f.choices.empty();
  if (choices) out += choice_picker_html(f) + "<div class=\"choice-default\">";
  for (const LinePlot& panel : f.panels) out += render_line_plot(panel);
  if (choices) out += "</div>" + choice_views_html(f);
  for (const HeatMap& map : f.heat_maps) out += render_heat_map(map);
  return out + fmt::format("<figcaption>{}</figcaption></figure>", esc(f.caption));
}

std::string summary_html(const StudyView& s) {
  return "<section id=\"summary\"><h2>Summary tables</h2><p>Overall stability per configuration (<code>overall</code>): the area under "
         "S(D) in metres, its forward (D &ge; 0) and backward (D &le; 0) parts, and the area over the grid's width (the mean of S). "
         "A dash means not every task of the configuration is done.</p>" +
         table_html(s.overall_table, "summary-table") +
         "<p>Static optimisation per co-activation level (<code>levels</code>): stiffness in Nm/rad with SRS and with Hill muscle "
         "stiffness.</p>" +
         table_html(s.levels_table, "levels-table") + "</section>";
}

std::string groups_html(const MuscleGroupsInfo& g) {
  std::string out =
      "<section id=\"muscle-groups\"><h2>Muscle groups</h2><p>A muscle is a flexor of a joint when its moment arm r = -dl/dq about the "
      "joint's coordinate (either leg) has the sign of flexion and exceeds 1 mm at the initial posture, an extensor when it has the "
      "opposite sign; bi-articular muscles count at each joint they cross. gait2354's conventions: hip_flexion positive = flexion, "
      "knee_angle positive = extension, ankle_angle positive = dorsiflexion (dorsiflexors are the ankle flexors, plantarflexors the "
      "ankle extensors).</p>";
  if (!g.unavailable.empty()) return out + fmt::format("<p><strong>Unavailable:</strong> {}</p></section>", esc(g.unavailable));
  if (!g.warning.empty()) out += fmt::format("<p><strong>Warning:</strong> {}</p>", esc(g.warning));
  out += fmt::format(
      "<p>Model <code>{}</code>, posture {}.</p><table><thead><tr><th class=\"text\">group</th><th>count</th>"
      "<th class=\"text\">muscles</th></tr></thead><tbody>",
      esc(g.model_file), esc(g.posture));
  for (const MuscleGroup& group : g.groups)
    out += fmt::format("<tr><td class=\"text\">{} {}</td><td>{}</td><td class=\"text\">{}</td></tr>", group.joint, group.action,
                       group.muscles.size(), esc(join(group.muscles)));
  return out + "</tbody></table></section>";
}

std::string specification_html(const StudyView& s) {
  const Provenance& p = s.definition.provenance;
  std::string overrides = p.overrides.empty() ? std::string("none") : join(p.overrides, "  ");
  return fmt::format(
      "<section id=\"specification\"><h2>Specification</h2><p>File <code>{}</code>; <code>--set</code> overrides: <code>{}</code>. "
      "The effective specification (after overrides, every default filled in), whose SHA-256 is the study's identity:</p>"
      "<pre id=\"effective-spec\">{}</pre><details><summary>The specification file as written</summary><pre>{}</pre></details>"
      "</section>",
      esc(p.spec_file), esc(overrides), esc(p.effective_toml), esc(p.spec_text));
}

std::string provenance_html(const Report& r) {
  const Provenance& p = r.study.definition.provenance;
  const StoreMetadata& m = r.study.metadata;
  return "<section id=\"provenance\"><h2>Versions and hashes</h2>" +
         key_value_rows({{"specification SHA-256", p.spec_sha256},
                         {"model file", p.model_file},
                         {"model SHA-256", p.model_sha256},
                         {"store written by", "stancesweep " + m.tool_version},
                         {"store format version", fmt::format("{}", m.format_version)},
                         {"store created (UTC)", m.created_utc},
                         {"last commit (UTC)", m.updated_utc.empty() ? std::string("never") : m.updated_utc},
                         {"report written by", "stancesweep " + r.generator_version}}) +
         "</section>";
}

// JSON inside <script>: "<" only occurs within strings there, so \u003c keeps
// any "</script" in a name or specification from ending the block early.
std::string data_block(const Report& r) {
  std::string json = report_data_json(r), safe;
  safe.reserve(json.size());
  for (char c : json) {
    if (c == '<') safe += "\\u003c";
    else safe += c;
  }
  return "<script type=\"application/json\" id=\"report-data\">" + safe + "</script>";
}

}  // namespace

std::string render_html(const Report& r) {
  std::string page = fmt::format(
      "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'\">"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><meta name=\"generator\" content=\"stancesweep {}\">"
      "<title>StanceSweep report: {}</title><style>{}</style></head><body>",
      esc(r.generator_version), esc(r.study.definition.provenance.spec_file), kStyle);
  page += header_html(r) + banners_html(r.study) + status_html(r.study);
  for (const Figure& f : r.figures) page += figure_html(f);
  page += summary_html(r.study) + level_diagnostics_html(r.study) + posture_html(r.study) + groups_html(r.muscle_groups) + specification_html(r.study) + provenance_html(r);
  return page + data_block(r) + "</body></html>\n";
}

}  // namespace stancesweep::results::report
