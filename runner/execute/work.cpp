#include "runner/execute/work.h"

#include <unordered_map>

#include "runner/execute/study_definition.h"

namespace stancesweep::execute {

namespace {

bool to_run(results::RowStatus status, bool retry_failed) {
  return status == results::RowStatus::Pending || (retry_failed && status == results::RowStatus::Failed);
}

LevelWork level_work(const results::LevelRecord& record, bool retry_failed) {
  LevelWork work;
  work.optimise = to_run(record.state.status, retry_failed);
  if (!work.optimise) work.stored = to_level_outcome(record.result);
  return work;
}

}  // namespace

std::size_t Work::levels_to_optimise() const {
  std::size_t count = 0;
  for (const LevelWork& level : levels) count += level.optimise ? 1 : 0;
  return count;
}

std::size_t Work::tasks_to_run() const {
  std::size_t count = 0;
  for (const LevelWork& level : levels) count += level.tasks.size();
  return count;
}

Work pending_work(const plan::Plan& plan, const results::Store& store, bool retry_failed, Stages stages) {
  Work work;
  for (const plan::Level& level : plan.levels) work.levels.push_back(level_work(store.level(level.level_id), retry_failed));
  if (stages == Stages::OptimisationOnly) return work;
  std::unordered_map<std::int64_t, results::RowStatus> task_status;
  std::vector<std::pair<std::int64_t, results::RowStatus>> statuses = store.task_statuses();
  task_status.reserve(statuses.size());
  for (const auto& [id, status] : statuses) task_status.emplace(id, status);
  for (std::size_t t = 0; t < plan.tasks.size(); ++t)
    if (to_run(task_status.at(plan.tasks[t].task_id), retry_failed)) work.levels[plan.configs[plan.tasks[t].config].level].tasks.push_back(t);
  return work;
}

}  // namespace stancesweep::execute
