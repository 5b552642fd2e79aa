// One Store shared by many threads: commits from several threads at once and
// readers in between (the runner's workers may commit as they finish).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "results/store.h"
#include "tests/results/store_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::results {
namespace {

TEST(StoreConcurrency, ThreadsCommittingAtOnceLoseNothing) {
  test::StudyShape shape;
  shape.knee_targets_Nm_per_rad = {150, 200, 250, 300, 350, 400};
  StudyDefinition study = test::make_study(shape);
  std::string path = test::temp_dir("concurrency") + "/study.h5";
  Store store = Store::create(path, study);
  std::vector<TaskResult> tasks = test::results_for_tasks(study);
  std::vector<LevelResult> levels = test::results_for_levels(study);
  constexpr std::size_t kWriters = 4, kBatch = 3;
  std::atomic<bool> writing{true};
  std::atomic<std::size_t> reads{0};
  std::thread reader([&] {
    while (writing) {
      StageCounts counts = store.task_counts();
      EXPECT_EQ(counts.done + counts.failed + counts.pending, study.tasks.size());
      EXPECT_EQ(store.table("tasks").rows(), study.tasks.size());
      ++reads;
    }
  });
  std::vector<std::thread> writers;
  for (std::size_t w = 0; w < kWriters; ++w)
    writers.emplace_back([&, w] {
      if (w < levels.size()) store.commit_levels(std::span(levels).subspan(w, 1));
      // Writer w takes batches w, w + kWriters, ...: interleaved rows in every batch order.
      for (std::size_t start = w * kBatch; start < tasks.size(); start += kWriters * kBatch)
        store.commit_tasks(std::span(tasks).subspan(start, std::min(kBatch, tasks.size() - start)));
    });
  for (std::thread& t : writers) t.join();
  writing = false;
  reader.join();
  store.commit_levels(std::span(levels).subspan(std::min(kWriters, levels.size())));
  store.close();

  EXPECT_GT(reads.load(), 0u);
  Store back = Store::open(path, Store::Access::ReadOnly);
  EXPECT_EQ(back.task_counts().pending, 0u);
  EXPECT_EQ(back.level_counts().pending, 0u);
  for (const TaskResult& r : tasks) {
    TaskRecord record = back.task(r.task_id);
    EXPECT_EQ(record.state.commit_count, 1) << r.task_id;
    EXPECT_TRUE(test::same_bits(record.result.stability_index, r.stability_index)) << r.task_id;
    EXPECT_TRUE(test::same_bits(back.trajectory(r.task_id).q, r.trajectory.q)) << r.task_id;
  }
}

}  // namespace
}  // namespace stancesweep::results
