// Stores written by earlier store format versions (tests/data/format_vN.h5,
// made by the dry physics from tests/data/format_vN.toml) keep opening,
// answering queries with the numbers they were written with, and taking commits.
// Format 1 predates the units attributes and the renamed target column; format
// 2 has them but is contiguous and without checksums, its texts scalars; format
// 3 is checksummed and compressed, every dataset written in full at creation, and
// holds each task's trajectory in a slot of max_samples (format 4: one table of
// samples with offsets, result columns allocated as commits write them).
//
// Made with: STANCESWEEP_DRY_FAIL_DISPLACEMENTS=0.1 stancesweep run format_vN.toml
// -o format_vN.h5 --threads 1 --dry-physics, in a folder holding a copy of
// models/gait2354.osim, by the last build writing format N; the CSV files are
// that build's `query --format csv` output (task ids unquoted).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "results/layout.h"
#include "results/store.h"
#include "results/verify.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

std::string fixture(int version, const std::string& suffix) {
  return test::source_path("tests/data/format_v" + std::to_string(version) + suffix);
}

// A copy, so no test can change the file in the source tree.
std::string copy_of_store(int version, const std::string& name) {
  std::string path = test::temp_dir(name + "-v" + std::to_string(version)) + "/format_v" + std::to_string(version) + ".h5";
  std::filesystem::copy_file(fixture(version, ".h5"), path);
  return path;
}

std::string copy_of_v1_store(const std::string& name) { return copy_of_store(1, name); }

class StoreOldFormat : public ::testing::TestWithParam<int> {};

TEST_P(StoreOldFormat, OpensWithItsCountsAndProvenance) {
  Store store = Store::open(copy_of_store(GetParam(), "open"), Store::Access::ReadOnly);
  EXPECT_EQ(store.metadata().format_version, GetParam());
  const StudyDefinition& study = store.definition();
  EXPECT_EQ(study.levels.size(), 2u);
  EXPECT_EQ(study.configs.size(), 4u);
  EXPECT_EQ(study.tasks.size(), 12u);
  EXPECT_EQ(study.provenance.spec_file, "format_v" + std::to_string(GetParam()) + ".toml");
  EXPECT_NE(study.provenance.spec_text.find("[perturbation]"), std::string::npos);  // a scalar text before format 3, a one-element dataset since
  EXPECT_FALSE(store.metadata().updated_utc.empty());
  EXPECT_EQ(store.level_counts().done, 2u);
  EXPECT_EQ(store.task_counts().done, 8u);
  EXPECT_EQ(store.task_counts().failed, 4u);  // displacement 0.1 m failed by design
  EXPECT_TRUE(study.keep_trajectories);
}

TEST_P(StoreOldFormat, QueriesGiveTheTablesItWasWrittenWith) {
  std::string path = copy_of_store(GetParam(), "query");
  test::CommandResult tasks = test::run_stancesweep(
      "query '" + path + "' --table tasks --format csv --columns task_id,config_id,displacement,status,time_to_fall,stability_index,fell,"
                         "integrator_steps,commit_count");
  ASSERT_EQ(tasks.exit_code, 0) << tasks.err;
  // CSV output now quotes task ids (text, so spreadsheets keep all 19 digits);
  // the fixtures hold them bare. Every value is compared.
  std::string unquoted = tasks.out;
  std::erase(unquoted, '"');
  EXPECT_EQ(unquoted, test::read_text(fixture(GetParam(), "_tasks.csv")));
  // Format 1's target_knee_stiffness reads as target_stiffness_Nm_per_rad, with the same values.
  test::CommandResult levels = test::run_stancesweep(
      "query '" + path + "' --table levels --format csv --columns level_id,is_base,target_stiffness_Nm_per_rad,status,achieved_hip_stiffness");
  ASSERT_EQ(levels.exit_code, 0) << levels.err;
  std::string expected = test::read_text(fixture(GetParam(), "_levels.csv"));
  std::string_view old_name = "target_knee_stiffness";
  if (GetParam() == 1) {
    ASSERT_NE(expected.find(old_name), std::string::npos);
    expected.replace(expected.find(old_name), old_name.size(), "target_stiffness_Nm_per_rad");
  }
  EXPECT_EQ(levels.out, expected);
}

TEST_P(StoreOldFormat, TrajectoriesReadBack) {
  Store store = Store::open(copy_of_store(GetParam(), "trajectory"), Store::Access::ReadOnly);
  const std::vector<TaskRecord> tasks = store.tasks();
  const TaskRecord& first = tasks.front();
  simulate::Trajectory t = store.trajectory(first.definition.task_id);
  ASSERT_GT(t.samples, 1u);
  EXPECT_EQ(t.time_s.front(), -0.25);  // the perturbation starts at -duration
}

// verify reads every byte of an old store and says whether it has checksums
// (formats 1 and 2 have none, format 3 has them on every dataset).
TEST_P(StoreOldFormat, VerifyReadsItAndSaysWhetherItHasChecksums) {
  VerifyReport r = verify_store(copy_of_store(GetParam(), "verify"));
  EXPECT_TRUE(r.intact) << r.damaged_object << ": " << r.problem;
  EXPECT_GT(r.datasets, 60u);
  if (GetParam() < 3)
    EXPECT_EQ(r.unchecksummed_datasets + 1, r.datasets);  // all but the empty overrides list hold elements
  else
    EXPECT_EQ(r.unchecksummed_datasets, 0u);
  EXPECT_GT(r.bytes, 100'000u);
}

// Its trajectories read from their slots exactly as a format-4 store's from
// its samples table: an extension rewrites it as format 4 and every committed
// trajectory reads back bit for bit.
TEST_P(StoreOldFormat, AnExtensionRewritesItWithASamplesTable) {
  std::string path = copy_of_store(GetParam(), "extend");
  std::vector<simulate::Trajectory> before;
  StudyDefinition study;
  {
    Store store = Store::open(path, Store::Access::ReadOnly);
    study = store.definition();
    for (const TaskRecord& t : store.tasks()) before.push_back(store.trajectory(t.definition.task_id));
  }
  Store::extend(path, study).close();
  Store store = Store::open(path, Store::Access::ReadOnly);
  EXPECT_EQ(store.metadata().format_version, layout::kFormatVersion);
  std::vector<TaskRecord> tasks = store.tasks();
  ASSERT_EQ(tasks.size(), before.size());
  std::size_t samples = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    simulate::Trajectory t = store.trajectory(tasks[i].definition.task_id);
    EXPECT_EQ(t.samples, before[i].samples) << i;
    EXPECT_TRUE(t.time_s == before[i].time_s && t.bos_vertices == before[i].bos_vertices) << i;
    EXPECT_EQ(t.q.size(), before[i].q.size()) << i;
    EXPECT_TRUE(std::equal(t.q.begin(), t.q.end(), before[i].q.begin(), before[i].q.end(),
                           [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }))
        << i;
    samples += t.samples;
  }
  EXPECT_GT(samples, 0u);
  EXPECT_TRUE(verify_store(path).intact);
}

// A writer commits to an old store in its own layout: the retried failed tasks
// are written into its contiguous datasets, the file stays that version and healthy.
TEST_P(StoreOldFormat, TakesCommitsInItsOwnLayout) {
  std::string path = copy_of_store(GetParam(), "commit");
  std::vector<TaskResult> retried;
  {
    Store store = Store::open(path, Store::Access::ReadWrite);
    for (const TaskRecord& t : store.tasks()) {
      if (t.state.status != RowStatus::Failed) continue;
      TaskResult r;
      r.task_id = t.definition.task_id;
      r.ok = true;
      r.time_to_fall_s = 0.125;
      r.stability_index = 0.25;
      r.fell = true;
      retried.push_back(r);
    }
    ASSERT_EQ(retried.size(), 4u);
    store.commit_tasks(retried);
  }
  Store store = Store::open(path, Store::Access::ReadOnly);
  EXPECT_EQ(store.metadata().format_version, GetParam());
  EXPECT_TRUE(store.health_problems().empty());
  EXPECT_EQ(store.task_counts().done, 12u);
  EXPECT_TRUE(verify_store(path).intact);
}

INSTANTIATE_TEST_SUITE_P(Versions, StoreOldFormat, ::testing::Values(1, 2, 3), [](const auto& info) {
  return "Format" + std::to_string(info.param);
});

// It predates the refinement columns: they read as their fills, the store stays healthy, and
// a writer (which recomputes the overall rows) neither adds nor complains about them.
TEST(StoreFormatV1, OpensWithoutTheRefinementColumns) {
  std::string path = copy_of_v1_store("v1-refinement");
  {
    Store writer = Store::open(path, Store::Access::ReadWrite);
    EXPECT_TRUE(writer.health_problems().empty());
    // A commit to it leaves out what it has no place for (fall modes, per-coordinate values).
    TaskRecord first = writer.tasks().front();
    TaskResult again = first.result;
    again.ok = first.state.status == RowStatus::Done;
    again.fall_mode = "ankle";
    again.coordinate_excursion = {0.1};
    writer.commit_tasks(std::span(&again, 1));
    EXPECT_EQ(writer.task(first.definition.task_id).state.commit_count, first.state.commit_count + 1);
  }
  Store store = Store::open(path, Store::Access::ReadOnly);
  EXPECT_TRUE(store.health_problems().empty());
  for (const TaskRecord& t : store.tasks()) EXPECT_FALSE(t.definition.refined);
  for (const OverallRecord& o : store.overall()) {
    EXPECT_TRUE(std::isnan(o.margins.standing_forward_m));
    EXPECT_TRUE(std::isnan(o.refined_m));
    EXPECT_EQ(o.refinement_simulations, 0);
  }
}

TEST(StoreFormatV1, ColumnsOfLaterFormatsReadAsUnknown) {
  Store store = Store::open(copy_of_v1_store("v1-new-columns"), Store::Access::ReadOnly);
  Table tasks = store.table("tasks");
  for (double excursion : tasks.doubles("com_excursion_max_m")) EXPECT_TRUE(std::isnan(excursion));
  // No fall modes and no per-coordinate values: empty, NaN, and no coordinates.
  for (const std::string& mode : tasks.strings("fall_mode")) EXPECT_EQ(mode, "");
  for (double platform : tasks.doubles("fall_platform_m")) EXPECT_TRUE(std::isnan(platform));
  for (const char* feedback : {"feedback_onset_s", "peak_excitation"})
    for (double value : tasks.doubles(feedback)) EXPECT_TRUE(std::isnan(value)) << feedback;
  for (const TaskRecord& t : store.tasks()) EXPECT_TRUE(t.result.coordinate_excursion.empty());
  EXPECT_EQ(store.table("coordinate_excursions").column_names(), std::vector<std::string>{"task_id"});
  for (const char* name : {"configs", "levels", "tasks", "overall"}) {
    Table table = store.table(name);
    for (const std::string& joint : table.strings("target_joint")) EXPECT_EQ(joint, "") << name;
  }
  EXPECT_EQ(store.table("levels").doubles("target_stiffness_Nm_per_rad").size(), 2u);
}

}  // namespace
}  // namespace stancesweep::results
