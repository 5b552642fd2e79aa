// Extending a study rebuilds the store beside itself and keeps every committed result.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "core/common/input_error.h"
#include "results/store.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

namespace fs = std::filesystem;
using test::same_bits;

ino_t inode_of(const std::string& path) {
  struct stat info {};
  EXPECT_EQ(::stat(path.c_str(), &info), 0) << path;
  return info.st_ino;
}

std::size_t files_in(const std::string& dir) { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {})); }

struct Original {
  std::string dir, path;
  StudyDefinition study;
  std::vector<TaskResult> committed;
};

// The first two levels optimised; the first 9 tasks simulated.
Original committed_store(const std::string& name) {
  Original o{test::temp_dir(name), "", test::make_study(), {}};
  o.path = o.dir + "/study.h5";
  Store store = Store::create(o.path, o.study);
  std::vector<LevelResult> levels = test::results_for_levels(o.study);
  store.commit_levels(std::span(levels).first(2));
  std::vector<TaskResult> tasks = test::results_for_tasks(o.study);
  o.committed.assign(tasks.begin(), tasks.begin() + 9);
  store.commit_tasks(o.committed);
  return o;
}

test::StudyShape wider_shape() {
  test::StudyShape shape;
  shape.knee_targets_Nm_per_rad = {150.0, 300.0, 450.0};
  shape.displacements_m = {-0.2, -0.1, 0.0, 0.1, 0.2};
  return shape;
}

TEST(StoreExtend, KeepsEveryCommittedResultAndAddsPendingRows) {
  Original o = committed_store("extend");
  StudyDefinition wider = test::make_study(wider_shape());
  simulate::Trajectory before = Store::open(o.path, Store::Access::ReadOnly).trajectory(o.committed[3].task_id);
  ino_t old_inode = inode_of(o.path);

  Store store = Store::extend(o.path, wider);
  EXPECT_NE(inode_of(o.path), old_inode) << "the store should be a new file renamed into place";
  EXPECT_EQ(files_in(o.dir), 1u) << "a temporary file was left behind";
  EXPECT_EQ(store.definition().tasks.size(), wider.tasks.size());
  EXPECT_EQ(store.definition().provenance.spec_sha256, wider.provenance.spec_sha256);
  for (const TaskResult& r : o.committed) {
    TaskRecord record = store.task(r.task_id);
    EXPECT_EQ(record.state.status, r.ok ? RowStatus::Done : RowStatus::Failed);
    EXPECT_EQ(record.state.commit_count, 1) << "carrying a result over is not a new commit";
    EXPECT_TRUE(same_bits(record.result.stability_index, r.stability_index));
    EXPECT_EQ(record.result.error, r.error);
    EXPECT_EQ(record.result.fall_mode, r.fall_mode);
    if (r.ok) {
      EXPECT_TRUE(same_bits(record.result.coordinate_excursion, r.coordinate_excursion));
    }
  }
  simulate::Trajectory after = store.trajectory(o.committed[3].task_id);
  EXPECT_EQ(after.samples, before.samples);
  EXPECT_TRUE(same_bits(after.q, before.q));
  EXPECT_TRUE(same_bits(after.muscle_force_N, before.muscle_force_N));
  EXPECT_EQ(store.level_counts().done + store.level_counts().failed, 2u);
  EXPECT_EQ(store.level_counts().pending, 2u);  // k300 was never optimised; k450 is new
  EXPECT_TRUE(same_bits(store.level("k150").result.activations, test::result_for(o.study, o.study.levels[1]).activations));
  EXPECT_EQ(store.task_counts().total - store.task_counts().pending, o.committed.size());
  EXPECT_EQ(store.task(test::task_id_for("srs-k450", -0.2)).state.status, RowStatus::Pending);
  EXPECT_TRUE(store.writable());
  // The muscle groups are the extended study's, one row per level, the new one included.
  EXPECT_EQ(store.definition().muscle_groups.level_ids, wider.muscle_groups.level_ids);
  EXPECT_EQ(store.definition().muscle_groups.membership, wider.muscle_groups.membership);
  TaskResult more = test::result_for(wider, wider.tasks.back());
  store.commit_tasks(std::span(&more, 1));
  EXPECT_EQ(store.task(more.task_id).state.commit_count, 1);
}

TEST(StoreExtend, RefusesToDropCommittedWorkAndLeavesTheStoreUntouched) {
  Original o = committed_store("extend-refused");
  std::string bytes_before = test::read_text(o.path);
  test::StudyShape narrower;
  narrower.displacements_m = {0.0, 0.1, 0.2};  // drops -0.1, which has committed tasks
  try {
    Store::extend(o.path, test::make_study(narrower));
    FAIL() << "extension dropped committed tasks";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing from the extended study"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::read_text(o.path), bytes_before);
  EXPECT_EQ(files_in(o.dir), 1u);
}

TEST(StoreExtend, RefusesADifferentTrajectoryLayout) {
  Original o = committed_store("extend-layout");
  test::StudyShape longer = wider_shape();
  longer.max_samples = 12;
  EXPECT_THROW(Store::extend(o.path, test::make_study(longer)), InputError);
  EXPECT_EQ(Store::open(o.path, Store::Access::ReadOnly).task_counts().pending, o.study.tasks.size() - o.committed.size());
}

}  // namespace
}  // namespace stancesweep::results
