#pragma once
// Merging the stores of one study's shards into one store (docs/cluster.md).
//
// Each shard store holds a part of the study (the levels its tasks need and its
// tasks) under the whole study's provenance. The merged store holds the whole
// study's definition and every committed row of the shards, copied unchanged
// (wall times included), each committed once: its tables equal those of the
// study run on one machine, except wall times.
#include <string>
#include <vector>

#include "results/store_types.h"

namespace stancesweep::results {

struct MergeOptions {
  // Write the store even when some levels or tasks are committed in no shard;
  // they stay pending, and `resume` finishes them.
  bool partial = false;
  std::size_t task_batch = 1000;  // tasks per commit
};

struct MergeSummary {
  std::size_t levels_committed = 0, tasks_committed = 0;
  std::size_t levels_missing = 0, tasks_missing = 0;  // left pending (only with `partial`)
};

// Merges `shard_paths` into a new store at `out_path` holding `whole` (the
// study's full definition; its provenance must be the shards'). InputError,
// naming the file, and no output written, when: a shard is given twice; the
// shards differ in specification SHA-256, model SHA-256, tool version, muscles
// or trajectory layout from `whole`; a shard holds a level, configuration or
// task that `whole` does not (or defines it differently); two shards committed
// different results for one row (wall times aside; pending rows never
// disagree); or, unless `partial`, some row is committed in no shard.
MergeSummary merge_stores(const std::string& out_path, const StudyDefinition& whole, const std::vector<std::string>& shard_paths,
                          const MergeOptions& options);

}  // namespace stancesweep::results
