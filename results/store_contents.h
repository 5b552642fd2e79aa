#pragma once
// The in-memory mirror of a store (everything but the trajectories), and how
// typed rows map onto table columns. Internal to results/.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "results/layout.h"
#include "results/store_types.h"
#include "results/table.h"

namespace stancesweep::results {

struct StoreContents {
  Provenance provenance;
  StoreMetadata metadata;
  Table configs, levels, tasks, overall;
  // The swept keys, in axis order: each also a column of `configs` (after the
  // layout's), Float64 or String (layout.h, kSweptKeysAttribute).
  std::vector<std::string> swept_keys;
  std::vector<std::string> muscle_names;
  std::vector<double> activations;    // levels x muscles, row-major
  std::vector<double> tendon_forces;  // levels x muscles, row-major
  // /coordinate_excursions, tasks x coordinates, row-major; a store written
  // before it existed has none (has_excursions false, both empty). Empty also
  // while no task has values (a new store, or one whose datasets hold no
  // chunk yet): every value NaN, and a large plan holds no memory for them.
  bool has_excursions = false;
  std::vector<std::string> coordinate_names;
  std::vector<double> excursions, excursion_times;
  // /level_diagnostics, one matrix per layout::level_diagnostic_matrices(),
  // levels x (muscles or coordinates), row-major; a store written before it
  // existed has none (has_level_diagnostics false, the matrices empty).
  bool has_level_diagnostics = false;
  std::vector<std::vector<double>> level_diagnostics;
  std::size_t diagnostic_columns(const layout::LevelDiagnosticMatrix& m) const {
    return m.per_muscle ? muscle_names.size() : coordinate_names.size();
  }
  // /muscle_groups as stored; empty when the store has none (written before it).
  MuscleGroupsDefinition muscle_groups;
  // /posture, one per configuration (configs order), or none (stores written
  // before it, and studies whose physics has no postures).
  std::vector<ConfigPosture> postures;
  bool keep_trajectories = false;
  // study/summary as stored (layout::kSummary); empty in stores written before it.
  std::vector<std::int64_t> summary;
  simulate::TrajectoryLayout trajectory_layout;
  // How the trajectories are held: one slot of max_samples per task (format 3
  // and before), or one table of samples with per-task offsets (layout.h).
  bool trajectory_slots = false;
  // The samples table's next free row, a chunk boundary past every committed
  // task's samples; unknown (read on the first commit) until then.
  std::optional<std::uint64_t> next_sample_row;

  std::unordered_map<std::int64_t, std::size_t> task_rows;
  std::unordered_map<std::string, std::size_t> level_rows, config_rows;
  std::vector<std::vector<std::size_t>> task_rows_of_config;  // by config row
  // Optional derived columns the file lacks (written before they existed): they keep their fill.
  std::vector<std::string> absent_overall_columns;

  // Builds the row indexes; InputError (naming `path`) on a duplicate id or a
  // configuration or task naming something that does not exist.
  // `tick` is called every so many rows (a large plan takes seconds): it may throw to abandon the work.
  void index_rows(const std::string& path, const std::function<void()>& tick = {});
  StudyDefinition definition() const;
  RowStatus task_status(std::size_t row) const;
  RowStatus level_status(std::size_t row) const;
};

// A fresh store's contents: the plan filled in, every result pending.
// `tick` as for index_rows: creation reports progress and notices an interruption through it.
StoreContents contents_for(const StudyDefinition& study, const std::string& path, const std::function<void()>& tick = {});

RowStatus parse_status(const std::string& text);  // std::invalid_argument if unknown

// Typed rows <-> table rows.
void put_level_result(Table& results, std::size_t row, const LevelResult& result);
void put_task_result(Table& results, std::size_t row, const TaskResult& result);
LevelRecord level_record(const StoreContents& contents, std::size_t row);
TaskRecord task_record(const StoreContents& contents, std::size_t row);

// Recomputes the overall rows of the listed configurations from the tasks
// table; returns the rows whose stored values changed (bitwise).
std::vector<std::size_t> refresh_overall(StoreContents& contents, const std::vector<std::size_t>& config_rows);
std::vector<std::size_t> all_rows(std::size_t count);

}  // namespace stancesweep::results
