#pragma once
// Splitting one study's plan into shards for many machines (docs/cluster.md).
//
// The tasks are ordered level-major (each level's configurations, then their
// displacements, in plan order) and cut into N contiguous blocks of nearly
// equal size, so a shard needs as few levels as possible: about levels/N + 1.
// A shard is a Plan itself: the levels its tasks need, their configurations
// and its tasks, in the study's order. The partition depends only on the plan,
// so every machine computes the same one.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runner/plan/plan.h"

namespace stancesweep::plan {

struct ShardIndex {
  std::size_t index = 0;  // K, from 0
  std::size_t count = 1;  // N
};

// "K/N" (0 <= K < N), or "auto": SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT
// (a job array whose task ids run from 0). InputError (key `key`) otherwise.
ShardIndex parse_shard(const std::string& text, const std::string& key);

// Shard K of N of `plan`. InputError (key `key`) when N exceeds the task count,
// which would leave shards without work.
Plan shard_of(const Plan& plan, ShardIndex shard, const std::string& key);

// The part of `plan` holding exactly these tasks and the levels and configurations
// they need, in plan order. std::out_of_range for an id the plan does not hold.
Plan restrict_to_tasks(const Plan& plan, const std::vector<std::int64_t>& task_ids);

}  // namespace stancesweep::plan
