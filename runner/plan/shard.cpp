#include "runner/plan/shard.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <unordered_set>

#include "core/common/input_error.h"

namespace stancesweep::plan {

namespace {

// A whole non-negative decimal number, nothing else.
bool parse_count(std::string_view text, std::size_t& value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

std::string slurm_variable(const char* name, const std::string& key) {
  const char* value = std::getenv(name);
  if (!value || !*value)
    throw InputError({"", 0, key}, fmt::format("`auto` reads {} and SLURM_ARRAY_TASK_COUNT, but {} is not set: run it as a task of a "
                                               "Slurm job array (sbatch --array=0-N), or give the shard as K/N",
                                               name, name));
  return value;
}

ShardIndex checked(std::size_t index, std::size_t count, const std::string& text, const std::string& key) {
  if (count == 0 || index >= count)
    throw InputError({"", 0, key}, fmt::format("'{}': the shard K/N needs 0 <= K < N (K counts from 0)", text));
  return {index, count};
}

// Plan::tasks indices, level-major: the order shards cut.
std::vector<std::size_t> level_major_order(const Plan& plan) {
  std::vector<std::size_t> order;
  order.reserve(plan.tasks.size());
  for (std::size_t level = 0; level < plan.levels.size(); ++level)
    for (std::size_t config = 0; config < plan.configs.size(); ++config)
      if (plan.configs[config].level == level)
        for (const Task& task : tasks_of(plan, config)) order.push_back(static_cast<std::size_t>(&task - plan.tasks.data()));
  return order;
}

}  // namespace

ShardIndex parse_shard(const std::string& text, const std::string& key) {
  std::size_t index = 0, count = 0;
  if (text == "auto") {
    std::string id = slurm_variable("SLURM_ARRAY_TASK_ID", key);
    std::string total = slurm_variable("SLURM_ARRAY_TASK_COUNT", key);
    if (!parse_count(id, index) || !parse_count(total, count))
      throw InputError({"", 0, key}, fmt::format("SLURM_ARRAY_TASK_ID={} and SLURM_ARRAY_TASK_COUNT={} are not whole numbers", id, total));
    return checked(index, count, fmt::format("{}/{} from Slurm (the array must number its tasks 0..N-1)", id, total), key);
  }
  std::size_t slash = text.find('/');
  if (slash == std::string::npos || !parse_count(std::string_view(text).substr(0, slash), index) ||
      !parse_count(std::string_view(text).substr(slash + 1), count))
    throw InputError({"", 0, key}, fmt::format("'{}' is not a shard: expected K/N (e.g. 0/8, K from 0) or auto", text));
  return checked(index, count, text, key);
}

Plan shard_of(const Plan& plan, ShardIndex shard, const std::string& key) {
  std::size_t total = plan.tasks.size();
  if (shard.count > total)
    throw InputError({"", 0, key}, fmt::format("{} shards for a study of {} tasks would leave shards without work: use at most {} shards",
                                               shard.count, total, total));
  std::vector<std::size_t> order = level_major_order(plan);
  std::size_t begin = shard.index * total / shard.count, end = (shard.index + 1) * total / shard.count;
  std::vector<std::int64_t> ids;
  for (std::size_t i = begin; i < end; ++i) ids.push_back(plan.tasks[order[i]].task_id);
  return restrict_to_tasks(plan, ids);
}

Plan restrict_to_tasks(const Plan& plan, const std::vector<std::int64_t>& task_ids) {
  std::unordered_set<std::int64_t> wanted(task_ids.begin(), task_ids.end());
  std::vector<bool> config_used(plan.configs.size()), level_used(plan.levels.size());
  std::size_t found = 0;
  for (const Task& task : plan.tasks)
    if (wanted.count(task.task_id)) {
      ++found;
      config_used[task.config] = true;
      level_used[plan.configs[task.config].level] = true;
    }
  if (found != wanted.size()) throw std::out_of_range("restrict_to_tasks: a task id is not in the plan");
  Plan part;
  // Every variant is kept, so Level::variant indexes stay valid.
  part.axes = plan.axes;
  part.variants = plan.variants;
  std::vector<std::size_t> level_index(plan.levels.size()), config_index(plan.configs.size());
  for (std::size_t l = 0; l < plan.levels.size(); ++l)
    if (level_used[l]) {
      level_index[l] = part.levels.size();
      part.levels.push_back(plan.levels[l]);
    }
  for (std::size_t c = 0; c < plan.configs.size(); ++c)
    if (config_used[c]) {
      config_index[c] = part.configs.size();
      part.configs.push_back(plan.configs[c]);
      part.configs.back().level = level_index[plan.configs[c].level];
    }
  for (const Task& task : plan.tasks)
    if (wanted.count(task.task_id)) {
      part.tasks.push_back(task);
      part.tasks.back().config = config_index[task.config];
    }
  return part;
}

}  // namespace stancesweep::plan
