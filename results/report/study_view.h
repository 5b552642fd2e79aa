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

bool is_done(const CommitState& state);

}  // namespace stancesweep::results::report
