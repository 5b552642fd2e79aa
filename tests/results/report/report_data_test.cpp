// Every point `stancesweep report` plots is the store's value: the embedded
// data block is compared with the store read back through results::Store, and
// the SVG with the data block (results/report/, runner/cli/report.cpp).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <tuple>

#include "results/store.h"
#include "tests/results/report/report_fixture.h"
#include "tests/results/report/report_page.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

using nlohmann::json;

struct RenderedReport {
  test::SyntheticStudy study;
  std::string html;
  json data;
};

RenderedReport render(test::SyntheticStudy study, const std::string& folder) {
  std::string page = folder + "/report.html";
  test::CommandResult r = test::run_stancesweep("report " + test::shell_quoted(study.store_path) + " -o " + test::shell_quoted(page));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::string html = test::read_text(page);
  return {std::move(study), html, test::report_data(html)};
}

const RenderedReport& complete_report() {
  static const RenderedReport report = [] {
    std::string folder = test::temp_dir("report-data-complete");
    return render(test::write_complete_store(folder), folder);
  }();
  return report;
}

const RenderedReport& partial_report() {
  static const RenderedReport report = [] {
    std::string folder = test::temp_dir("report-data-partial");
    return render(test::write_partial_store(folder), folder);
  }();
  return report;
}

double y_of(const json& point) {
  return point[1].is_null() ? kNotANumber : point[1].get<double>();
}

// The plotted value must be the stored one, bit for bit (NaN for "not done").
void expect_same(double plotted, double stored, const std::string& what) {
  if (std::isnan(stored)) EXPECT_TRUE(std::isnan(plotted)) << what << ": plotted " << plotted << " where the store has no value";
  else EXPECT_EQ(plotted, stored) << what;
}

const json& series_with_key(const json& plot, const std::string& key) {
  for (const json& s : plot["series"])
    if (s["key"] == key) return s;
  static const json none = json::object({{"points", json::array()}});
  ADD_FAILURE() << "no series " << key << " in " << plot["title"];
  return none;
}

// Targets ascending, as every "vs target" plot's x.
std::vector<LevelRecord> target_levels(const Store& store) {
  std::vector<LevelRecord> levels;
  for (const LevelRecord& l : store.levels())
    if (!l.definition.is_base) levels.push_back(l);
  std::sort(levels.begin(), levels.end(), [](const LevelRecord& a, const LevelRecord& b) {
    return a.definition.target_stiffness_Nm_per_rad < b.definition.target_stiffness_Nm_per_rad;
  });
  return levels;
}

double level_value(const LevelRecord& level, double value) {
  return level.state.status == RowStatus::Done ? value : kNotANumber;
}

// A "vs target" series: x the targets ascending, y value(level) where the level is done.
template <typename Value>
void expect_over_targets(const json& series, const std::vector<LevelRecord>& levels, Value value) {
  ASSERT_EQ(series["points"].size(), levels.size()) << series["key"];
  for (std::size_t i = 0; i < levels.size(); ++i) {
    std::string what = fmt::format("{} at {}", series["key"].get<std::string>(), levels[i].definition.level_id);
    EXPECT_EQ(series["points"][i][0].get<double>(), levels[i].definition.target_stiffness_Nm_per_rad) << what;
    expect_same(y_of(series["points"][i]), value(levels[i]), what);
  }
}

// What the SVG draws for every series of a plot: a polyline per run of points with values.
void expect_svg_draws_the_data(const RenderedReport& r, const std::string& plot_id) {
  std::string svg = test::svg_element(r.html, plot_id);
  ASSERT_FALSE(svg.empty()) << plot_id;
  for (const json& s : r.data["plots"][plot_id]["series"])
    EXPECT_EQ(test::polyline_vertex_counts(svg, s["key"]), test::runs_with_values(s["points"])) << plot_id << " " << s["key"];
}

std::size_t muscle_index(const Store& store, const std::string& name) {
  const std::vector<std::string>& names = store.definition().muscle_names;
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

void expect_stability_points(const RenderedReport& r) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  std::size_t points = 0;
  for (const char* model : {"hill", "srs"}) {
    const json& plot = r.data["plots"][std::string("plot-stability-") + model];
    for (const json& s : plot["series"]) {
      if (s["key"].get<std::string>().starts_with("margin-")) continue;  // the margin markers: expect_margin_points
      ASSERT_EQ(s["task_ids"].size(), s["points"].size());
      for (std::size_t i = 0; i < s["points"].size(); ++i, ++points) {
        TaskRecord task = store.task(s["task_ids"][i].get<std::int64_t>());
        std::string what = fmt::format("task {} of {}", task.definition.task_id, task.definition.config_id);
        EXPECT_EQ(task.definition.config_id, s["key"]) << what;
        EXPECT_EQ(s["points"][i][0].get<double>(), task.definition.displacement_m) << what;
        expect_same(y_of(s["points"][i]), task.state.status == RowStatus::Done ? task.result.stability_index : kNotANumber, what);
        if (i > 0) {
          EXPECT_LT(s["points"][i - 1][0].get<double>(), s["points"][i][0].get<double>()) << "displacements ascending";
        }
      }
    }
    expect_svg_draws_the_data(r, std::string("plot-stability-") + model);
  }
  EXPECT_EQ(points, store.definition().tasks.size()) << "every task is a point of its configuration's curve";
}

void expect_overall_points(const RenderedReport& r) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  std::map<std::string, double> area_m;
  for (const OverallRecord& o : store.overall()) area_m[o.config_id] = o.stability.area_m;
  const json& plot = r.data["plots"]["plot-overall"];
  for (const char* model : {"hill", "srs"}) {
    expect_over_targets(series_with_key(plot, model), target_levels(store),
                        [&](const LevelRecord& l) { return area_m.at(std::string(model) + "-" + l.definition.level_id); });
    double base_m = area_m.at(std::string(model) + "-base");
    auto base_line = std::find_if(plot["references"].begin(), plot["references"].end(),
                                  [&](const json& line) { return line["label"] == std::string(model) + " base level"; });
    if (std::isnan(base_m)) {
      EXPECT_EQ(base_line, plot["references"].end()) << "a base level whose tasks are not all done is not marked";
    } else {
      ASSERT_NE(base_line, plot["references"].end()) << model;
      EXPECT_EQ((*base_line)["value"].get<double>(), base_m);
    }
  }
  expect_svg_draws_the_data(r, "plot-overall");
}

// The levels as the level plots order them: the base first, then the targets ascending.
std::vector<LevelRecord> levels_base_first(const Store& store) {
  std::vector<LevelRecord> levels;
  for (const LevelRecord& l : store.levels())
    if (l.definition.is_base) levels.push_back(l);
  for (const LevelRecord& l : target_levels(store)) levels.push_back(l);
  return levels;
}

// The S(D) panels mark exactly the stored margins (standing at S = 1, fall during the move at S = 0),
// each an isolated point; the margin and overall plots per level are the overall table's values.
void expect_margin_points(const RenderedReport& r) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  std::vector<LevelRecord> levels = levels_base_first(store);
  for (const char* model : {"hill", "srs"}) {
    std::vector<double> standing, fall;
    std::map<std::string, OverallRecord> of_level;
    for (const OverallRecord& o : store.overall()) {
      if (!o.config_id.starts_with(std::string(model) + "-")) continue;
      of_level[o.config_id.substr(std::string(model).size() + 1)] = o;
      for (double m : {o.margins.standing_forward_m, -o.margins.standing_backward_m})
        if (std::isfinite(m)) standing.push_back(m);
      for (double m : {o.margins.fall_forward_m, -o.margins.fall_backward_m})
        if (std::isfinite(m)) fall.push_back(m);
    }
    std::sort(standing.begin(), standing.end());
    std::sort(fall.begin(), fall.end());
    const std::string stability_id = std::string("plot-stability-") + model;
    const json& plot = r.data["plots"][stability_id];
    bool marked = std::any_of(plot["series"].begin(), plot["series"].end(), [](const json& s) { return s["key"] == "margin-standing"; });
    ASSERT_EQ(marked, !standing.empty() || !fall.empty()) << model;
    for (const auto& [key, y, expected] : {std::tuple{"margin-standing", 1.0, standing}, std::tuple{"margin-fall", 0.0, fall}}) {
      if (!marked) break;
      std::vector<double> xs;
      for (const json& p : series_with_key(plot, key)["points"]) {
        if (p[1].is_null()) continue;
        EXPECT_EQ(p[1].get<double>(), y) << key;
        xs.push_back(p[0].get<double>());
      }
      EXPECT_EQ(xs, expected) << model << " " << key;
      EXPECT_TRUE(test::runs_with_values(series_with_key(plot, key)["points"]).empty()) << "each margin is a marker of its own";
    }
    expect_svg_draws_the_data(r, stability_id);
    // Overall stability and margins per level, x = the level's index.
    auto expect_per_level = [&](const std::string& plot_id, const std::string& key, auto value) {
      const json& series = series_with_key(r.data["plots"][plot_id], key);
      ASSERT_EQ(series["points"].size(), levels.size()) << plot_id << " " << key;
      for (std::size_t i = 0; i < levels.size(); ++i) {
        EXPECT_EQ(series["points"][i][0].get<double>(), static_cast<double>(i));
        expect_same(y_of(series["points"][i]), value(of_level.at(levels[i].definition.level_id)),
                    fmt::format("{} {} at {}", plot_id, key, levels[i].definition.level_id));
      }
    };
    const std::string os_id = std::string("plot-os-refined-") + model, margins_id = std::string("plot-margins-") + model;
    expect_per_level(os_id, "grid", [](const OverallRecord& o) { return o.stability.area_m; });
    expect_per_level(os_id, "refined", [](const OverallRecord& o) { return o.refined_m; });
    expect_per_level(margins_id, "standing_forward", [](const OverallRecord& o) { return o.margins.standing_forward_m; });
    expect_per_level(margins_id, "standing_backward", [](const OverallRecord& o) { return o.margins.standing_backward_m; });
    expect_per_level(margins_id, "fall_forward", [](const OverallRecord& o) { return o.margins.fall_forward_m; });
    expect_per_level(margins_id, "fall_backward", [](const OverallRecord& o) { return o.margins.fall_backward_m; });
    expect_svg_draws_the_data(r, os_id);
    expect_svg_draws_the_data(r, margins_id);
  }
}

// Each cell of the fall-mode map is the stored fall_mode of the grid task at that level and displacement;
// the columns are the grid's displacements, refined tasks apart.
void expect_fall_mode_cells(const RenderedReport& r) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  std::vector<LevelRecord> levels = levels_base_first(store);
  for (const char* model : {"hill", "srs"}) {
    const std::string id = std::string("heatmap-fall-mode-") + model;
    const json& map = r.data["heat_maps"][id];
    ASSERT_EQ(map["y_categories"].size(), levels.size()) << id;
    if (map["categories"].empty()) {  // no task has a fall mode: no cells, a note saying so
      EXPECT_TRUE(map["x_categories"].empty()) << id;
      EXPECT_FALSE(map["note"].get<std::string>().empty()) << id;
      for (const TaskRecord& t : store.tasks()) {
        if (t.definition.config_id.starts_with(std::string(model) + "-") && t.state.status == RowStatus::Done) {
          EXPECT_TRUE(t.result.fall_mode.empty()) << id << " task " << t.definition.task_id;
        }
      }
      continue;
    }
    std::size_t cells = 0;
    for (const TaskRecord& t : store.tasks()) {
      if (!t.definition.config_id.starts_with(std::string(model) + "-") || t.definition.refined) continue;
      std::string level_id = t.definition.config_id.substr(std::string(model).size() + 1);
      auto row = std::find_if(levels.begin(), levels.end(), [&](const LevelRecord& l) { return l.definition.level_id == level_id; });
      ASSERT_NE(row, levels.end());
      auto column = std::find(map["x_categories"].begin(), map["x_categories"].end(), fmt::format("{:g}", t.definition.displacement_m));
      ASSERT_NE(column, map["x_categories"].end()) << id << " has no column for D = " << t.definition.displacement_m;
      const json& cell = map["values"][row - levels.begin()][column - map["x_categories"].begin()];
      std::string what = fmt::format("{} task {}", id, t.definition.task_id);
      if (t.state.status != RowStatus::Done || t.result.fall_mode.empty()) {
        EXPECT_TRUE(cell.is_null()) << what;
      } else {
        ASSERT_TRUE(cell.is_number()) << what;
        EXPECT_EQ(map["categories"][cell.get<std::size_t>()], t.result.fall_mode) << what;
      }
      ++cells;
    }
    EXPECT_EQ(cells, map["x_categories"].size() * levels.size()) << id << ": a cell per grid task";
    EXPECT_FALSE(test::svg_element(r.html, id).empty()) << id;
  }
}

// The muscles shown are exactly those above 10 % at the highest level done.
void expect_activation_points(const RenderedReport& r, const std::string& highest_done) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  LevelRecord highest = store.level(highest_done);
  ASSERT_EQ(highest.state.status, RowStatus::Done);
  std::vector<std::string> expected;
  for (std::size_t m = 0; m < highest.result.activations.size(); ++m)
    if (highest.result.activations[m] > 0.10) expected.push_back(store.definition().muscle_names[m]);
  ASSERT_FALSE(expected.empty());
  const json& plot = r.data["plots"]["plot-activations"];
  std::vector<std::string> shown;
  for (const json& s : plot["series"]) shown.push_back(s["key"]);
  EXPECT_EQ(shown, expected);
  for (const std::string& muscle : expected) {
    std::size_t m = muscle_index(store, muscle);
    expect_over_targets(series_with_key(plot, muscle), target_levels(store), [m](const LevelRecord& l) {
      return level_value(l, l.result.activations.empty() ? kNotANumber : l.result.activations[m]);
    });
  }
  expect_svg_draws_the_data(r, "plot-activations");
}

void expect_group_force_points(const RenderedReport& r) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  const json& groups = r.data["muscle_groups"]["groups"];
  ASSERT_EQ(groups.size(), 6u) << r.data["muscle_groups"].dump();
  EXPECT_EQ(r.data["muscle_groups"]["source"], "store") << "the report reads the stored groups, not the model";
  const StudyDefinition stored = store.definition();
  for (std::size_t k = 0; k < groups.size(); ++k)
    EXPECT_EQ(groups[k]["muscles"].get<std::vector<std::string>>(), stored.muscle_groups.members(0, k, stored.muscle_names));
  for (const json& g : groups) {
    ASSERT_FALSE(g["muscles"].empty()) << g["key"];
    std::vector<std::size_t> members;
    for (const json& name : g["muscles"]) members.push_back(muscle_index(store, name));
    const json& series = series_with_key(r.data["plots"]["plot-group-forces"], g["key"]);
    for (std::size_t i = 0; i < series["points"].size(); ++i) {
      LevelRecord level = target_levels(store)[i];
      if (level.state.status != RowStatus::Done) {
        EXPECT_TRUE(series["points"][i][1].is_null()) << g["key"];
        continue;
      }
      double sum_N = 0.0;
      for (std::size_t m : members) sum_N += level.result.tendon_forces_N.at(m);
      EXPECT_DOUBLE_EQ(y_of(series["points"][i]), sum_N / static_cast<double>(members.size()))
          << g["key"] << " at " << level.definition.level_id;
    }
  }
  expect_svg_draws_the_data(r, "plot-group-forces");
}

void expect_joint_stiffness_points(const RenderedReport& r) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  const json& plot = r.data["plots"]["plot-joint-stiffness"];
  std::vector<LevelRecord> levels = target_levels(store);
  expect_over_targets(series_with_key(plot, "hip_SRS"), levels,
                      [](const LevelRecord& l) { return level_value(l, l.result.hip_stiffness_srs); });
  expect_over_targets(series_with_key(plot, "knee_SRS"), levels,
                      [](const LevelRecord& l) { return level_value(l, l.result.knee_stiffness_srs); });
  expect_over_targets(series_with_key(plot, "ankle_SRS"), levels,
                      [](const LevelRecord& l) { return level_value(l, l.result.ankle_stiffness_srs); });
  expect_over_targets(series_with_key(plot, "hip_Hill"), levels,
                      [](const LevelRecord& l) { return level_value(l, l.result.hip_stiffness_hill); });
  expect_over_targets(series_with_key(plot, "knee_Hill"), levels,
                      [](const LevelRecord& l) { return level_value(l, l.result.knee_stiffness_hill); });
  expect_over_targets(series_with_key(plot, "ankle_Hill"), levels,
                      [](const LevelRecord& l) { return level_value(l, l.result.ankle_stiffness_hill); });
  expect_over_targets(series_with_key(plot, "target"), levels,
                      [](const LevelRecord& l) { return l.definition.target_stiffness_Nm_per_rad; });
  expect_svg_draws_the_data(r, "plot-joint-stiffness");
}

// The balance task is the most informative one of the first muscle model: of its tasks
// that fell after the platform stopped (T > 0), the largest |D| (the first in store
// order on a tie); its COM and BOS are the trajectory's.
void expect_balance_points(const RenderedReport& r) {
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  std::vector<TaskRecord> tasks = store.tasks();
  const std::string first_model = store.definition().configs.front().muscle_model;
  auto model_of = [&](const TaskRecord& t) {
    for (const ConfigDefinition& c : store.definition().configs)
      if (c.config_id == t.definition.config_id) return c.muscle_model;
    return std::string();
  };
  auto fell = tasks.end();
  bool fell_during_the_move = false;
  for (auto t = tasks.begin(); t != tasks.end(); ++t) {
    if (t->state.status != RowStatus::Done || !t->result.fell || model_of(*t) != first_model) continue;
    if (!(t->result.time_to_fall_s > 0)) {
      fell_during_the_move = true;
      continue;
    }
    if (fell == tasks.end() || std::abs(t->definition.displacement_m) > std::abs(fell->definition.displacement_m)) fell = t;
  }
  ASSERT_NE(fell, tasks.end());
  EXPECT_TRUE(fell_during_the_move) << "the study has a larger |D| falling during the move, which the default passes over";
  ASSERT_EQ(r.data["balance_task"]["task_id"].get<std::int64_t>(), fell->definition.task_id);
  EXPECT_EQ(r.data["balance_task"]["chosen_because"], "the largest |D| that falls after the platform stopped");
  simulate::Trajectory t = store.trajectory(fell->definition.task_id);
  std::size_t max_vertices = static_cast<std::size_t>(store.definition().trajectory_layout.max_bos_vertices);
  const json& ap = r.data["plots"]["plot-balance-ap"];
  const json& ml = r.data["plots"]["plot-balance-ml"];
  ASSERT_EQ(series_with_key(ap, "com")["points"].size(), t.samples);
  for (std::size_t i = 0; i < t.samples; ++i) {
    double front_m = -INFINITY, right_m = -INFINITY;
    for (std::size_t v = 0; v < static_cast<std::size_t>(t.bos_vertices[i]); ++v) {
      front_m = std::max(front_m, t.bos_m[(i * max_vertices + v) * 2]);
      right_m = std::max(right_m, t.bos_m[(i * max_vertices + v) * 2 + 1]);
    }
    EXPECT_EQ(series_with_key(ap, "com")["points"][i][0].get<double>(), t.time_s[i]);
    expect_same(y_of(series_with_key(ap, "com")["points"][i]), t.com_m[3 * i], "COM x");
    expect_same(y_of(series_with_key(ml, "com")["points"][i]), t.com_m[3 * i + 2], "COM z");
    expect_same(y_of(series_with_key(ap, "bos_max")["points"][i]), front_m, "BOS front edge");
    expect_same(y_of(series_with_key(ml, "bos_max")["points"][i]), right_m, "BOS right edge");
    expect_same(y_of(series_with_key(ap, "platform")["points"][i]), t.platform_m[i], "platform");
  }
  auto fall_line = std::find_if(ap["references"].begin(), ap["references"].end(),
                                [](const json& l) { return l["axis"] == "vertical" && l["value"] != 0.0; });
  ASSERT_NE(fall_line, ap["references"].end());
  EXPECT_EQ((*fall_line)["value"].get<double>(), fell->result.time_to_fall_s);
  expect_svg_draws_the_data(r, "plot-balance-ap");
  // The selector's other tasks: per configuration (in order) its largest |D| that falls
  // after the platform stopped, the shown task left out; each drawn from its trajectory.
  std::vector<std::int64_t> expected_choices;
  for (const ConfigDefinition& c : store.definition().configs) {
    const TaskRecord* best = nullptr;
    for (const TaskRecord& t : tasks)
      if (t.definition.config_id == c.config_id && t.state.status == RowStatus::Done && t.result.fell && t.result.time_to_fall_s > 0 &&
          (!best || std::abs(t.definition.displacement_m) > std::abs(best->definition.displacement_m)))
        best = &t;
    if (best && best->definition.task_id != fell->definition.task_id) expected_choices.push_back(best->definition.task_id);
  }
  const json& choices = r.data["balance_task"]["choices"];
  ASSERT_EQ(choices.size(), expected_choices.size());
  ASSERT_GE(choices.size(), 2u) << "the synthetic study has several configurations that fall after the platform stopped";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    EXPECT_EQ(choices[i]["task_id"].get<std::int64_t>(), expected_choices[i]) << i;
    EXPECT_EQ(choices[i]["samples"].get<std::size_t>(), store.trajectory(expected_choices[i]).samples) << i;
    std::string id = "id=\"plot-balance-ap-choice-" + std::to_string(i + 1) + "\"";
    EXPECT_NE(r.html.find(id), std::string::npos) << id;
  }
}

TEST(ReportData, StabilityPointsAreTheStoredStabilityIndices) {
  expect_stability_points(complete_report());
}
// T of each task that fell, no value where it stands or is not done; a panel per muscle model.
TEST(ReportData, TimeToFallPointsAreTheStoredTimesOfTheTasksThatFell) {
  const RenderedReport& r = complete_report();
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  std::size_t points = 0, with_value = 0;
  for (const char* model : {"hill", "srs"}) {
    const json& plot = r.data["plots"][std::string("plot-time-to-fall-") + model];
    for (const json& s : plot["series"])
      for (std::size_t i = 0; i < s["points"].size(); ++i, ++points) {
        TaskRecord task = store.task(s["task_ids"][i].get<std::int64_t>());
        bool fell = task.state.status == RowStatus::Done && task.result.fell;
        expect_same(y_of(s["points"][i]), fell ? task.result.time_to_fall_s : kNotANumber, s["key"].get<std::string>());
        with_value += fell;
      }
    expect_svg_draws_the_data(r, std::string("plot-time-to-fall-") + model);
  }
  EXPECT_EQ(points, store.definition().tasks.size());
  EXPECT_GT(with_value, 0u) << "the fixture has tasks that fall";
  EXPECT_LT(with_value, points) << "and tasks that stand";
}

TEST(ReportData, OverallPointsAreTheStoredOverallStability) {
  expect_overall_points(complete_report());
}
TEST(ReportData, MarginsAndFallModesAreTheStoredOnes) {
  expect_margin_points(complete_report());
  expect_fall_mode_cells(complete_report());
}
TEST(ReportData, ActivationPointsAreTheStoredActivations) {
  expect_activation_points(complete_report(), "k900");
}
TEST(ReportData, GroupForcesAreMeansOfTheStoredTendonForces) {
  expect_group_force_points(complete_report());
}
TEST(ReportData, JointStiffnessPointsAreTheStoredAchievedStiffness) {
  expect_joint_stiffness_points(complete_report());
}
TEST(ReportData, BalancePointsAreTheStoredTrajectory) {
  expect_balance_points(complete_report());
}

// A store the runner wrote (its stand-in physics): the report plots what it stored, too.
TEST(ReportData, AStoreMadeByTheRunCommandIsPlottedAsStored) {
  std::string folder = test::temp_dir("report-data-dry-run");
  test::write_text(folder + "/dry.toml", "[model]\nfile = \"" + test::bundled_model() +
                                             "\"\n[coactivation]\nlevels_Nm_per_rad = [300, 600]\n"
                                             "[perturbation]\ndisplacements_m = {start = -0.2, stop = 0.2, step = 0.1}\n");
  test::CommandResult run = test::run_stancesweep("run " + test::shell_quoted(folder + "/dry.toml") + " -o " +
                                                  test::shell_quoted(folder + "/dry.h5") + " --dry-physics --threads 2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  RenderedReport r = render({folder + "/dry.h5", {}, {}, {}}, folder);
  // Five displacements: every configuration's OS rests on at most five non-zero points, so the page warns of each.
  std::size_t banner = r.html.find("id=\"few-points-banner\"");
  ASSERT_NE(banner, std::string::npos);
  const std::string text = r.html.substr(banner, r.html.find("</div>", banner) - banner);
  for (const OverallRecord& o : Store::open(r.study.store_path, Store::Access::ReadOnly).overall()) {
    ASSERT_LT(o.nonzero_grid_points, 6);
    EXPECT_NE(text.find(fmt::format("<code>{}</code> ({})", o.config_id, o.nonzero_grid_points)), std::string::npos) << text;
  }
  expect_stability_points(r);
  expect_overall_points(r);
  expect_activation_points(r, "k600");
  expect_group_force_points(r);
  expect_joint_stiffness_points(r);
  expect_balance_points(r);
  expect_margin_points(r);
  expect_fall_mode_cells(r);
}

// A refined sweep of the dry physics' closed-form S(D) (core/study/dry_profile.h): the S(D) curves run
// through the added displacements, the margins are marked, grid and refined OS and the fall modes are the store's.
TEST(ReportData, ARefinedStoreShowsItsMarginsRefinedOverallStabilityAndFallModes) {
  std::string folder = test::temp_dir("report-data-refined");
  test::write_text(folder + "/dry.toml", "[model]\nfile = \"" + test::bundled_model() +
                                             "\"\n[coactivation]\nlevels_Nm_per_rad = [300, 600]\n"
                                             "[perturbation]\ndisplacements_m = {start = -0.2, stop = 0.2, step = 0.05}\nrefine = true\n");
  ASSERT_EQ(setenv("STANCESWEEP_DRY_PROFILE", "margins", 1), 0);
  test::CommandResult run = test::run_stancesweep("run " + test::shell_quoted(folder + "/dry.toml") + " -o " +
                                                  test::shell_quoted(folder + "/dry.h5") + " --dry-physics --threads 2");
  unsetenv("STANCESWEEP_DRY_PROFILE");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  RenderedReport r = render({folder + "/dry.h5", {}, {}, {}}, folder);
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  std::size_t refined = 0;
  for (const TaskDefinition& t : store.definition().tasks) refined += t.refined;
  ASSERT_GT(refined, 0u) << "the refinement added displacements";
  for (const OverallRecord& o : store.overall()) {
    EXPECT_TRUE(std::isfinite(o.margins.standing_forward_m) && std::isfinite(o.margins.fall_backward_m)) << o.config_id;
    EXPECT_NE(o.refined_m, o.stability.area_m) << o.config_id << ": the refined value is plotted beside a different grid value";
  }
  expect_stability_points(r);  // every task, grid and refined, is a point of its curve
  expect_margin_points(r);
  expect_fall_mode_cells(r);
  // Nine displacements, four of them with S > 0: every configuration is warned of.
  EXPECT_NE(r.html.find("id=\"few-points-banner\""), std::string::npos);
  EXPECT_NE(r.html.find("<a href=\"#figure-fall-modes\">"), std::string::npos);
}

TEST(ReportData, ACompleteStoreIsNotReportedAsPartial) {
  const RenderedReport& r = complete_report();
  EXPECT_FALSE(r.data["store"]["partial"].get<bool>());
  EXPECT_EQ(r.html.find("id=\"partial-banner\""), std::string::npos);
  // The few-points warning appears exactly when some configuration's OS rests on fewer than 6 non-zero points.
  bool few = false;
  for (const OverallRecord& o : Store::open(r.study.store_path, Store::Access::ReadOnly).overall())
    few = few || (std::isfinite(o.stability.area_m) && o.nonzero_grid_points < 6);
  EXPECT_EQ(r.html.find("id=\"few-points-banner\"") != std::string::npos, few);
  EXPECT_EQ(r.data["store"]["tasks"]["done"].get<std::size_t>(), r.study.definition.tasks.size());
}

TEST(ReportData, APartialStoresPointsAreItsCommittedValuesAndGapsElsewhere) {
  const RenderedReport& r = partial_report();
  expect_stability_points(r);
  expect_overall_points(r);
  expect_activation_points(r, "k750");  // k900 is still pending
  expect_group_force_points(r);
  expect_joint_stiffness_points(r);
  expect_balance_points(r);
}

TEST(ReportData, APartialStoreSaysWhatIsDone) {
  const RenderedReport& r = partial_report();
  Store store = Store::open(r.study.store_path, Store::Access::ReadOnly);
  StageCounts tasks = store.task_counts(), levels = store.level_counts();
  ASSERT_GT(tasks.pending, 0u);
  ASSERT_EQ(tasks.failed, 2u);
  EXPECT_TRUE(r.data["store"]["partial"].get<bool>());
  EXPECT_EQ(r.data["store"]["tasks"]["done"].get<std::size_t>(), tasks.done);
  EXPECT_EQ(r.data["store"]["tasks"]["pending"].get<std::size_t>(), tasks.pending);
  EXPECT_EQ(r.data["store"]["levels"]["pending"].get<std::size_t>(), levels.pending);
  std::size_t banner = r.html.find("id=\"partial-banner\"");
  ASSERT_NE(banner, std::string::npos);
  std::string text = r.html.substr(banner, r.html.find("</div>", banner) - banner);
  EXPECT_NE(text.find("Partial sweep"), std::string::npos) << text;
  EXPECT_NE(text.find(fmt::format("{} of {} simulation tasks done ({} failed, {} pending)", tasks.done, tasks.total, tasks.failed,
                                  tasks.pending)),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(fmt::format("{} of {} optimisation levels done", levels.done, levels.total)), std::string::npos) << text;
  EXPECT_NE(r.html.find("id=\"failures-banner\""), std::string::npos) << "failed tasks are announced too";
}

}  // namespace
}  // namespace stancesweep::results
