#pragma once
// The one thread that writes a session's results to the store. Workers hand
// finished results over (add); the writer commits them in batches, so HDF5 is
// only ever called from one thread and each durable commit (two fsyncs)
// carries many results. A result counts as done only once its batch is committed.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "results/store.h"

namespace stancesweep::execute {

struct CommitPolicy {
  std::size_t max_batch = 500;                     // commit once this many results wait...
  std::chrono::milliseconds max_delay{500};        // ...or this long after the previous commit, whichever first
};

// Results committed by this writer so far.
struct CommittedCounts {
  std::size_t levels = 0;
  std::size_t tasks = 0;
};

class ResultWriter {
 public:
  // Called on the writer thread after every wake-up (with or without a commit),
  // at least every max_delay: the place to report progress.
  using Observer = std::function<void(const CommittedCounts&)>;

  // A failed commit raises `stop` (so the workers stop) and ends the writer;
  // finish() rethrows the failure.
  ResultWriter(results::Store& store, CommitPolicy policy, std::atomic<bool>& stop, Observer observer);
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;
  // Commits what is queued and joins, discarding a failure (finish() reports it).
  ~ResultWriter();

  // Any thread. Levels are committed before the tasks of the same batch, so a
  // committed task's level is always committed too.
  void add(results::LevelResult result);
  void add(results::TaskResult result);

  // Commits everything added so far, stops the thread; rethrows a commit failure.
  CommittedCounts finish();

 private:
  struct Batch {
    std::vector<results::LevelResult> levels;
    std::vector<results::TaskResult> tasks;
    std::size_t size() const { return levels.size() + tasks.size(); }
  };

  void run();
  Batch next_batch(bool& last);
  void commit(const Batch& batch);
  void wake_when_full(std::size_t queued);

  results::Store& store_;
  const CommitPolicy policy_;
  std::atomic<bool>& stop_;
  const Observer observer_;

  std::mutex mutex_;
  std::condition_variable wake_;
  Batch queued_;                // guarded by mutex_
  bool finishing_ = false;      // guarded by mutex_
  std::exception_ptr failure_;  // written by the writer thread before it ends
  CommittedCounts committed_;   // writer thread only until joined
  std::thread thread_;
};

}  // namespace stancesweep::execute
