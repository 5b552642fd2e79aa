#include "runner/execute/result_writer.h"

#include <spdlog/spdlog.h>

namespace stancesweep::execute {

ResultWriter::ResultWriter(results::Store& store, CommitPolicy policy, std::atomic<bool>& stop, Observer observer)
    : store_(store), policy_(policy), stop_(stop), observer_(std::move(observer)), thread_([this] { run(); }) {}

ResultWriter::~ResultWriter() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    finishing_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void ResultWriter::add(results::LevelResult result) {
  std::size_t queued;
  {
    std::lock_guard lock(mutex_);
    queued_.levels.push_back(std::move(result));
    queued = queued_.size();
  }
  wake_when_full(queued);
}

void ResultWriter::add(results::TaskResult result) {
  std::size_t queued;
  {
    std::lock_guard lock(mutex_);
    queued_.tasks.push_back(std::move(result));
    queued = queued_.size();
  }
  wake_when_full(queued);
}

// Only the add that fills a batch wakes the writer: a notify per result would
// cost more than the commit at tens of thousands of results per second.
void ResultWriter::wake_when_full(std::size_t queued) {
  if (queued == policy_.max_batch) wake_.notify_one();
}

CommittedCounts ResultWriter::finish() {
  {
    std::lock_guard lock(mutex_);
    finishing_ = true;
  }
  wake_.notify_one();
  thread_.join();
  if (failure_) std::rethrow_exception(failure_);
  return committed_;
}

// Waits until a batch is full, max_delay has passed or finish() was called,
// then takes everything queued (possibly more than max_batch). `last` once
// finish() was called: nothing is added after that.
ResultWriter::Batch ResultWriter::next_batch(bool& last) {
  std::unique_lock lock(mutex_);
  wake_.wait_for(lock, policy_.max_delay, [this] { return finishing_ || queued_.size() >= policy_.max_batch; });
  last = finishing_;
  Batch batch;
  std::swap(batch, queued_);
  return batch;
}

void ResultWriter::commit(const Batch& batch) {
  store_.commit_levels(batch.levels);
  store_.commit_tasks(batch.tasks);
  committed_.levels += batch.levels.size();
  committed_.tasks += batch.tasks.size();
}

void ResultWriter::run() {
  try {
    bool last = false;
    while (!last) {
      Batch batch = next_batch(last);
      commit(batch);
      if (observer_) observer_(committed_);
    }
  } catch (...) {
    failure_ = std::current_exception();
    stop_.store(true);
    spdlog::error("committing results to {} failed; stopping the sweep", store_.path());
  }
}

}  // namespace stancesweep::execute
