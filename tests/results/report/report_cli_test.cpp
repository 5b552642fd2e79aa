// `stancesweep report` on the command line (runner/cli/report.cpp): bad stores
// and bad --task values are bad input (exit 2) and write nothing, --task and
// --format svg do what they say, and a store missing parts (trajectories, its
// model) still gives a report that says what is missing.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "results/store.h"
#include "tests/results/report/report_fixture.h"
#include "tests/results/report/report_page.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

CommandResult report(const std::string& store, const std::string& output, const std::string& more = "") {
  return run_stancesweep("report " + shell_quoted(store) + " -o " + shell_quoted(output) + (more.empty() ? "" : " " + more));
}

const SyntheticStudy& complete_store() {
  static const SyntheticStudy study = write_complete_store(temp_dir("report-cli-complete"));
  return study;
}

const SyntheticStudy& partial_store() {
  static const SyntheticStudy study = write_partial_store(temp_dir("report-cli-partial"));
  return study;
}

json data_of(const std::string& page) {
  return report_data(read_text(page));
}

void expect_bad_input(const CommandResult& r, const std::string& output, const std::string& message_part) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(message_part), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(output)) << "nothing is written for bad input";
}

TEST(ReportCommand, AMissingStoreIsBadInput) {
  std::string folder = temp_dir("report-cli-missing");
  expect_bad_input(report(folder + "/nowhere.h5", folder + "/r.html"), folder + "/r.html", folder + "/nowhere.h5");
}

TEST(ReportCommand, AFileThatIsNotAStoreIsBadInput) {
  std::string folder = temp_dir("report-cli-foreign");
  write_text(folder + "/notes.h5", "these are notes, not an HDF5 file\n");
  expect_bad_input(report(folder + "/notes.h5", folder + "/r.html"), folder + "/r.html", "notes.h5");
}

TEST(ReportCommand, AnUnknownTaskIsBadInput) {
  std::string output = temp_dir("report-cli-unknown-task") + "/r.html";
  expect_bad_input(report(complete_store().store_path, output, "--task 12345"), output, "no task 12345");
}

TEST(ReportCommand, APendingTaskIsBadInput) {
  results::Store store = results::Store::open(partial_store().store_path, results::Store::Access::ReadOnly);
  std::vector<results::TaskRecord> tasks = store.tasks();
  auto pending =
      std::find_if(tasks.begin(), tasks.end(), [](const results::TaskRecord& t) { return t.state.status == results::RowStatus::Pending; });
  ASSERT_NE(pending, tasks.end());
  std::string output = temp_dir("report-cli-pending-task") + "/r.html";
  expect_bad_input(report(partial_store().store_path, output, "--task " + std::to_string(pending->definition.task_id)), output, "pending");
}

TEST(ReportCommand, ATaskThatIsNotANumberIsBadInput) {
  std::string output = temp_dir("report-cli-text-task") + "/r.html";
  expect_bad_input(report(complete_store().store_path, output, "--task first"), output, "--task");
}

TEST(ReportCommand, MissingOutputIsBadInput) {
  CommandResult r = run_stancesweep("report " + shell_quoted(complete_store().store_path));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
}

TEST(ReportCommand, AnOutputInAMissingFolderIsBadInput) {
  std::string output = temp_dir("report-cli-no-folder") + "/absent/r.html";
  expect_bad_input(report(complete_store().store_path, output), output, "absent/r.html");
}

TEST(ReportCommand, TheChosenTaskIsTheOnePlottedOverTime) {
  results::Store store = results::Store::open(complete_store().store_path, results::Store::Access::ReadOnly);
  std::vector<results::TaskRecord> tasks = store.tasks();
  auto standing = std::find_if(tasks.begin(), tasks.end(), [](const results::TaskRecord& t) { return !t.result.fell; });
  ASSERT_NE(standing, tasks.end());
  std::string output = temp_dir("report-cli-chosen-task") + "/r.html";
  CommandResult r = report(complete_store().store_path, output, "--task " + std::to_string(standing->definition.task_id));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json data = data_of(output);
  EXPECT_EQ(data["balance_task"]["task_id"].get<std::int64_t>(), standing->definition.task_id);
  EXPECT_EQ(data["balance_task"]["chosen_because"], "chosen with --task");
  EXPECT_EQ(data["plots"]["plot-balance-ap"]["series"][0]["points"].size(), store.trajectory(standing->definition.task_id).samples);
}

TEST(ReportCommand, TheTaskMayBeNamedByItsConfigurationAndDisplacement) {
  results::Store store = results::Store::open(complete_store().store_path, results::Store::Access::ReadOnly);
  const results::TaskDefinition task = store.definition().tasks.back();
  const std::string key = fmt::format("{}@{}", task.config_id, task.displacement_m);
  for (const std::string& how : {"--task " + key, fmt::format("--config {} --displacement {}", task.config_id, task.displacement_m)}) {
    std::string output = temp_dir("report-cli-task-key") + "/r.html";
    CommandResult r = report(complete_store().store_path, output, how);
    ASSERT_EQ(r.exit_code, 0) << how << ": " << r.err;
    EXPECT_EQ(data_of(output)["balance_task"]["task_id"].get<std::int64_t>(), task.task_id) << how;
  }
  std::string output = temp_dir("report-cli-task-key-bad") + "/r.html";
  expect_bad_input(report(complete_store().store_path, output, "--task " + task.config_id + "@9.5"), output, "no task at D = 9.5 m");
}

TEST(ReportCommand, SvgFormatWritesEachPlotOfThePageAsAFile) {
  std::string folder = temp_dir("report-cli-svg");
  ASSERT_EQ(report(complete_store().store_path, folder + "/r.html").exit_code, 0);
  CommandResult r = report(complete_store().store_path, folder + "/figures", "--format svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string html = read_text(folder + "/r.html");
  json data = report_data(html);
  std::set<std::string> expected, written;
  for (const auto& [id, plot] : data["plots"].items()) expected.insert(id + ".svg");
  for (const auto& [id, map] : data["heat_maps"].items()) expected.insert(id + ".svg");
  EXPECT_FALSE(data["heat_maps"].empty()) << "the heat maps are files too";
  for (const fs::directory_entry& e : fs::directory_iterator(folder + "/figures")) written.insert(e.path().filename().string());
  EXPECT_EQ(written, expected);
  for (const std::string& file : written) {
    std::string svg = read_text(folder + "/figures/" + file), id = file.substr(0, file.size() - 4);
    EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"" + id + "\"", 0), 0u)
        << file;
    EXPECT_NE(svg.find(svg_element(html, id)), std::string::npos) << file << " draws what the page draws";
  }
}

TEST(ReportCommand, AStoreWithoutTrajectoriesSaysSoWhereTheyWouldBe) {
  std::string folder = temp_dir("report-cli-no-trajectories");
  ReportStudyShape shape;
  shape.keep_trajectories = false;
  SyntheticStudy study = write_complete_store(folder, shape);
  CommandResult r = report(study.store_path, folder + "/r.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json data = data_of(folder + "/r.html");
  for (const char* id : {"plot-balance-ap", "plot-balance-ml"}) {
    EXPECT_EQ(data["plots"][id]["note"], "this store keeps no trajectories ([output] trajectories = false)");
    EXPECT_TRUE(data["plots"][id]["series"].empty());
    EXPECT_NE(svg_element(read_text(folder + "/r.html"), id).find("keeps no trajectories"), std::string::npos) << "the note is drawn";
  }
}

TEST(ReportCommand, AMovedModelLeavesTheGroupsOutAndSaysWhy) {
  // A store without stored groups: the report poses the model it names.
  std::string folder = temp_dir("report-cli-moved-model");
  ReportStudyShape shape;
  shape.store_muscle_groups = false;
  shape.model_file = folder + "/gait2354.osim";
  fs::copy_file(bundled_model(), shape.model_file);
  SyntheticStudy study = write_complete_store(folder, shape);
  fs::remove(shape.model_file);
  ASSERT_EQ(report(study.store_path, folder + "/r.html").exit_code, 0);
  json groups = data_of(folder + "/r.html")["muscle_groups"];
  EXPECT_TRUE(groups["groups"].empty());
  EXPECT_NE(groups["unavailable"].get<std::string>().find(shape.model_file), std::string::npos) << groups;
  EXPECT_NE(read_text(folder + "/r.html").find("--model FILE"), std::string::npos) << "the page says how to name the model";

  ASSERT_EQ(report(study.store_path, folder + "/named.html", "--model " + shell_quoted(bundled_model())).exit_code, 0);
  json named = data_of(folder + "/named.html")["muscle_groups"];
  EXPECT_EQ(named["groups"].size(), 6u);
  EXPECT_EQ(named["warning"], "") << "the bundled model has the bytes the study ran with";

  expect_bad_input(report(study.store_path, folder + "/absent.html", "--model " + shell_quoted(shape.model_file)), folder + "/absent.html",
                   "model file not found");
}

TEST(ReportCommand, TheGroupsOfASweepsStoreComeFromTheStoreNotTheModel) {
  // A store written by `run` keeps the study's groups (/muscle_groups): the
  // report shows them with the model file gone, and --model is not needed.
  std::string folder = temp_dir("report-cli-stored-groups");
  std::string model = folder + "/gait2354.osim";
  fs::copy_file(bundled_model(), model);
  CommandResult run = run_stancesweep("run " + shell_quoted(source_path("examples/quick.toml")) + " -o " + shell_quoted(folder + "/s.h5") +
                                      " --dry-physics --set " + shell_quoted("model.file=" + model));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  fs::remove(model);
  ASSERT_EQ(report(folder + "/s.h5", folder + "/r.html").exit_code, 0);
  json groups = data_of(folder + "/r.html")["muscle_groups"];
  EXPECT_EQ(groups["source"], "store");
  EXPECT_EQ(groups["unavailable"], "") << groups;
  ASSERT_EQ(groups["groups"].size(), 6u) << groups;
  results::StudyDefinition stored = results::Store::open(folder + "/s.h5", results::Store::Access::ReadOnly).definition();
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(groups["groups"][k]["key"], stored.muscle_groups.group_names[k]);
    EXPECT_EQ(groups["groups"][k]["muscles"].get<std::vector<std::string>>(), stored.muscle_groups.members(0, k, stored.muscle_names));
  }
  CommandResult named = report(folder + "/s.h5", folder + "/named.html", "--model " + shell_quoted(bundled_model()));
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_NE(named.err.find("is not used"), std::string::npos) << named.err;
  EXPECT_EQ(data_of(folder + "/named.html")["muscle_groups"], groups) << "the store's groups, whatever --model names";
}

TEST(ReportCommand, AStoreOfAnOlderFormatStillRendersWithGroupsFromTheModel) {
  // Stores written before /muscle_groups (tests/data): the report poses the model
  // the store names, or --model, at the specification's initial posture.
  for (const char* store : {"tests/data/format_v1.h5", "tests/data/format_v2.h5"}) {
    std::string folder = temp_dir("report-cli-old-groups-" + fs::path(store).stem().string());
    CommandResult r = report(source_path(store), folder + "/r.html", "--model " + shell_quoted(bundled_model()));
    ASSERT_EQ(r.exit_code, 0) << store << ": " << r.err;
    json groups = data_of(folder + "/r.html")["muscle_groups"];
    EXPECT_EQ(groups["source"], "model") << store;
    ASSERT_EQ(groups["groups"].size(), 6u) << store << ": " << groups;
    EXPECT_FALSE(groups["groups"][3]["muscles"].empty()) << store << ": knee extensors";
    EXPECT_NE(read_text(folder + "/r.html").find("id=\"plot-group-forces\""), std::string::npos) << store;
  }
}

TEST(ReportCommand, AnotherModelFileIsUsedWithAWarning) {
  std::string folder = temp_dir("report-cli-other-model");
  write_text(folder + "/edited.osim", read_text(bundled_model()) + "\n<!-- edited -->\n");
  ReportStudyShape shape;
  shape.store_muscle_groups = false;
  SyntheticStudy study = write_complete_store(folder, shape);
  CommandResult r = report(study.store_path, folder + "/r.html", "--model " + shell_quoted(folder + "/edited.osim"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json groups = data_of(folder + "/r.html")["muscle_groups"];
  EXPECT_EQ(groups["groups"].size(), 6u);
  EXPECT_NE(groups["warning"].get<std::string>().find("differs from the store's model"), std::string::npos) << groups;
}

TEST(ReportCommand, ReportsAStoreWhileASweepWritesIt) {
  std::string folder = temp_dir("report-cli-writer");
  SyntheticStudy study = write_partial_store(folder);
  results::Store writer = results::Store::open(study.store_path, results::Store::Access::ReadWrite);
  CommandResult r = report(study.store_path, folder + "/r.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(folder + "/r.html").find("A sweep is writing this store now."), std::string::npos);
}

}  // namespace
}  // namespace stancesweep::test
