#pragma once
// Everything the report shows, read once from a store (read-only), with the
// lookups the figures need. Values are the store's own: nothing is recomputed
// here except the grouping of rows.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "results/store.h"

namespace stancesweep::results::report {

struct StudyView {
  std::string store_path;
  std::vector<std::string> part_paths;  // the stores read: one, or several parts of one study
  StudyDefinition definition;
  StoreMetadata metadata;
  std::vector<LevelRecord> levels;     // store order
  std::vector<TaskRecord> tasks;       // store order
  std::vector<OverallRecord> overall;  // same rows as definition.configs
  StageCounts level_counts, task_counts;
  std::vector<std::string> health_problems;
  bool writer_active = false;  // a sweep holds the write lock now
  Table overall_table, levels_table;

  // Muscle models in configuration order ("hill", "srs").
  std::vector<std::string> muscle_models() const;
  // Levels with a target, ascending target; the base level apart.
  std::vector<const LevelRecord*> target_levels() const;
  const LevelRecord* base_level() const;  // nullptr without one
  const LevelRecord* level(const std::string& level_id) const;
  // The configuration of `muscle_model` using `level_id`; nullptr if none.
  const ConfigDefinition* config(const std::string& muscle_model, const std::string& level_id) const;
  const OverallRecord* overall_of(const std::string& config_id) const;
  // Tasks of a configuration, displacement ascending.
  std::vector<const TaskRecord*> tasks_of(const std::string& config_id) const;

  bool partial() const { return level_counts.pending > 0 || task_counts.pending > 0; }
};

StudyView read_study_view(const Store& store);

// Folds `part`, another store of the same study (same specification SHA-256,
// e.g. one machine's share of it), into `study`: a level or task pending in
// `study` and committed in `part` takes `part`'s row, and overall stability
// is computed again from the tasks so combined. The path becomes "a.h5 + b.h5".
// std::invalid_argument when the studies differ.
void absorb_split_part(StudyView& study, const StudyView& part);

bool is_done(const CommitState& state);

}  // namespace stancesweep::results::report
