#pragma once
// The HDF5 results store of one study (schemas/results-layout.md, docs/store.md).
//
// `create` makes every dataset at its final size, so afterwards a commit only
// overwrites raw data at fixed offsets. A commit is two durable steps: first
// the batch's results and trajectories (flush + fsync), then its statuses
// (flush + fsync). A row is done or failed only once its status says so, so a
// process killed at any instant leaves every earlier batch intact and nothing
// half-committed counted as done.
//
// One writer at a time (an fcntl lock; a second writer gets an InputError).
// Read-only opens never modify the file and work while a writer runs. Every
// method may be called from any thread; calls on one Store are serialised.
// Problems with the file (missing, foreign, damaged, wrong version, full disk,
// read-only folder, locked) raise InputError naming the file.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "results/store_types.h"
#include "results/table.h"

namespace stancesweep::results {

class WriteLock;

class Store {
 public:
  enum class Access { ReadOnly, ReadWrite };

  // What `stancesweep status` shows, read without loading the tables when the
  // store's summary is current (a store of a million tasks answers in
  // milliseconds); otherwise the tables are counted and checked.
  static StoreStatus status(const std::string& path);

  // Called while a store is created: `rows_written` of the tasks table's
  // `rows_total`, first with 0, then after each block of rows. It may throw to
  // abandon the creation: the temporary file is removed and the exception
  // passes through unchanged.
  using CreationProgress = std::function<void(std::uint64_t rows_written, std::uint64_t rows_total)>;

  // A new store at `path` (which must not exist), every result pending. Built
  // under a temporary name in the same folder and renamed into place.
  static Store create(const std::string& path, const StudyDefinition& study, const CreationProgress& progress = {});
  static Store open(const std::string& path, Access access);
  // Rebuilds the store for a study with more levels, configurations or tasks:
  // a new file next to it receives the new definition and every committed
  // result (matched by level_id and task_id), is fsynced and renamed over the
  // old one. The old file is untouched until the rename. Every committed row
  // must still exist in `extended`, and the muscle names and trajectory layout
  // must be unchanged.
  static Store extend(const std::string& path, const StudyDefinition& extended);

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  const std::string& path() const;
  bool writable() const;
  StudyDefinition definition() const;
  StoreMetadata metadata() const;

  StageCounts level_counts() const;
  StageCounts task_counts() const;
  // std::out_of_range for an id the store does not hold.
  LevelRecord level(const std::string& level_id) const;
  TaskRecord task(std::int64_t task_id) const;
  std::vector<LevelRecord> levels() const;
  std::vector<TaskRecord> tasks() const;
  // Every task's id and status, in table order: what resumption needs, without
  // building each task's record (a large plan's records take gigabytes).
  std::vector<std::pair<std::int64_t, RowStatus>> task_statuses() const;
  std::vector<OverallRecord> overall() const;
  // Empty (samples == 0) for a pending task or a store without trajectories.
  simulate::Trajectory trajectory(std::int64_t task_id) const;

  // configs, levels, tasks, overall, activations, tendon_forces, ..., posture
  static std::vector<std::string> table_names();
  // InputError (key "table") for a name not in table_names().
  Table table(std::string_view name) const;
  // Empty when every derived value agrees with the committed rows.
  std::vector<std::string> health_problems() const;

  // Each commit is durable when it returns. std::invalid_argument (and nothing
  // written) for an unknown or repeated id or a result that does not fit the
  // store; std::logic_error on a read-only store. Committing a row again
  // overwrites it and increments its commit_count.
  void commit_levels(std::span<const LevelResult> batch);
  void commit_tasks(std::span<const TaskResult> batch);

  // Closes now and reports failures (the destructor closes silently).
  void close();

 private:
  struct Impl;
  explicit Store(std::unique_ptr<Impl> impl);
  // Opens (validates, repairs) the store at `path`, whose write lock is held.
  static Store open_writable(const std::string& path, WriteLock lock);
  std::unique_ptr<Impl> impl_;
};

}  // namespace stancesweep::results
