// `status` answers from study/summary while it is current, and counts the
// tables when it is not (an older store, a writer stopped mid-commit).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>

#include "results/layout.h"
#include "results/store.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

void expect_counts(const StoreStatus& status, const Store& store) {
  const StageCounts levels = store.level_counts(), tasks = store.task_counts();
  EXPECT_EQ(status.levels.total, levels.total);
  EXPECT_EQ(status.levels.done, levels.done);
  EXPECT_EQ(status.levels.failed, levels.failed);
  EXPECT_EQ(status.levels.pending, levels.pending);
  EXPECT_EQ(status.tasks.total, tasks.total);
  EXPECT_EQ(status.tasks.done, tasks.done);
  EXPECT_EQ(status.tasks.failed, tasks.failed);
  EXPECT_EQ(status.tasks.pending, tasks.pending);
}

// Writes element `index` of study/summary behind the store's back, as a
// writer killed mid-commit (or a faulty one) would leave it.
void poke_summary(const std::string& path, hsize_t index, std::int64_t value) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  hid_t dataset = H5Dopen2(file, "study/summary", H5P_DEFAULT);
  ASSERT_GE(dataset, 0);
  hid_t space = H5Dget_space(dataset);
  hsize_t count = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, &index, nullptr, &count, nullptr);
  hid_t memory = H5Screate_simple(1, &count, nullptr);
  EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_INT64, memory, space, H5P_DEFAULT, &value), 0);
  H5Sclose(memory);
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(file);
}

// Two levels and seven tasks committed, some of them failed.
std::string partly_committed(const std::string& name) {
  StudyDefinition study = test::make_study();
  std::string path = test::temp_dir(name) + "/study.h5";
  Store store = Store::create(path, study);
  std::vector<LevelResult> levels = test::results_for_levels(study);
  store.commit_levels(std::span(levels).first(2));
  std::vector<TaskResult> tasks = test::results_for_tasks(study);
  for (std::size_t i = 0; i < 7; ++i) tasks[i].ok = i != 1 && i != 4;
  store.commit_tasks(std::span(tasks).first(7));
  return path;
}

TEST(StoreSummary, ANewStoreAnswersFromItsSummary) {
  StudyDefinition study = test::make_study();
  std::string path = test::temp_dir("summary-new") + "/study.h5";
  Store::create(path, study).close();
  StoreStatus status = Store::status(path);
  EXPECT_TRUE(status.from_summary);
  EXPECT_EQ(status.tasks.total, study.tasks.size());
  EXPECT_EQ(status.tasks.pending, study.tasks.size());
  EXPECT_EQ(status.levels.pending, study.levels.size());
  EXPECT_TRUE(status.problems.empty());
  EXPECT_EQ(status.provenance.spec_sha256, study.provenance.spec_sha256);
  EXPECT_EQ(status.metadata.format_version, layout::kFormatVersion);
}

TEST(StoreSummary, CommitsKeepItEqualToTheTables) {
  std::string path = partly_committed("summary-commits");
  StoreStatus status = Store::status(path);
  Store store = Store::open(path, Store::Access::ReadOnly);
  EXPECT_TRUE(status.from_summary);
  expect_counts(status, store);
  EXPECT_EQ(status.tasks.failed, 2u);
  EXPECT_EQ(status.tasks.done, 5u);
  EXPECT_EQ(status.levels.done, 2u);
  EXPECT_EQ(status.metadata.updated_utc, store.metadata().updated_utc);
  EXPECT_TRUE(store.health_problems().empty());
}

TEST(StoreSummary, AWriterStoppedMidCommitIsCountedFromTheTablesAndPutRightByTheNextWriter) {
  std::string path = partly_committed("summary-changing");
  poke_summary(path, 0, 0);  // marked as being changed
  StoreStatus status = Store::status(path);
  EXPECT_FALSE(status.from_summary);
  expect_counts(status, Store::open(path, Store::Access::ReadOnly));
  ASSERT_EQ(status.problems.size(), 1u);
  EXPECT_NE(status.problems[0].find("study/summary is marked as being changed"), std::string::npos) << status.problems[0];
  Store::open(path, Store::Access::ReadWrite).close();
  status = Store::status(path);
  EXPECT_TRUE(status.from_summary);
  EXPECT_TRUE(Store::open(path, Store::Access::ReadOnly).health_problems().empty());
}

TEST(StoreSummary, ASummaryThatDisagreesWithTheTablesIsAProblemAWriterPutsRight) {
  std::string path = partly_committed("summary-wrong");
  poke_summary(path, 4, 6);  // tasks done: 5 in the tables
  EXPECT_EQ(Store::status(path).tasks.done, 6u) << "a current summary is trusted by status";
  std::vector<std::string> problems = Store::open(path, Store::Access::ReadOnly).health_problems();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("disagrees"), std::string::npos) << problems[0];
  Store::open(path, Store::Access::ReadWrite).close();
  EXPECT_EQ(Store::status(path).tasks.done, 5u);
}

TEST(StoreSummary, AnExtendedStoreCarriesItsCounts) {
  std::string path = partly_committed("summary-extend");
  test::StudyShape wider;
  wider.displacements_m = {-0.2, -0.1, 0.0, 0.1, 0.2};
  Store extended = Store::extend(path, test::make_study(wider));
  StoreStatus status = Store::status(path);
  EXPECT_TRUE(status.from_summary);
  expect_counts(status, extended);
  EXPECT_EQ(status.tasks.done + status.tasks.failed, 7u);
}

class StoreSummaryOldFormat : public ::testing::TestWithParam<int> {};

TEST_P(StoreSummaryOldFormat, IsCountedFromTheTables) {
  std::string name = "format_v" + std::to_string(GetParam()) + ".h5";
  std::string path = test::temp_dir("summary-old-" + std::to_string(GetParam())) + "/" + name;
  std::filesystem::copy_file(test::source_path("tests/data/" + name), path);
  StoreStatus status = Store::status(path);
  EXPECT_FALSE(status.from_summary);
  {
    Store store = Store::open(path, Store::Access::ReadOnly);
    expect_counts(status, store);
    EXPECT_EQ(status.problems, store.health_problems());
  }
  EXPECT_GT(status.tasks.done, 0u);
  // A writer does not add one: the store keeps its format.
  Store::open(path, Store::Access::ReadWrite).close();
  EXPECT_FALSE(Store::status(path).from_summary);
}

INSTANTIATE_TEST_SUITE_P(Versions, StoreSummaryOldFormat, ::testing::Values(1, 2));

}  // namespace
}  // namespace stancesweep::results
