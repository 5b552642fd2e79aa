#pragma once
// Reading and writing a store's datasets. Internal to results/.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "results/h5/io.h"
#include "results/store_contents.h"
#include "results/store_file.h"

namespace stancesweep::results {

// "2024-05-01T12:34:56.789Z"
std::string utc_now();

// Raw bytes the datasets of `contents` occupy, plus room for metadata.
std::uint64_t estimated_file_bytes(const StoreContents& contents);
// Every group, dataset and attribute of a new store, each dataset at its final
// size and filled; then the plan columns. `progress` (may be empty) is told of
// the tasks table's rows as they are written (Store::CreationProgress).
void write_structure(StoreFile& file, const StoreContents& contents, const std::string& created_utc,
                     const std::function<void(std::uint64_t, std::uint64_t)>& progress = {});

// Reads and validates everything but the trajectories; InputError naming the
// file and the dataset on anything unexpected.
StoreContents load_contents(StoreFile& file);

// Only the root attributes and /study: format, provenance, times, summary.
StoreContents load_header(StoreFile& file);

void write_updated(StoreFile& file, const std::string& utc);

// study/summary (layout::kSummary). Counts of a table's statuses.
StageCounts count_statuses(const Table& table);
struct SummaryCounts {
  StageCounts levels, tasks;
};
// The counts it holds if it exists and is current.
std::optional<SummaryCounts> current_summary(const StoreContents& contents);
// A new store's, current, from its tables.
void create_summary(StoreFile& file, const StoreContents& contents);
// Before a writer's first write (then synced) and after its last (then synced):
// a process killed in between leaves it marked changing. Nothing happens on a
// store without one. set_summary_current writes only when it differs.
void set_summary_changing(StoreFile& file, StoreContents& contents);
void set_summary_current(StoreFile& file, StoreContents& contents);
// One row of a levels x muscles matrix (activation, tendon_force).
void write_matrix_row(StoreFile& file, const std::string& dataset, std::size_t row, const std::vector<double>& values);

// tasks x max_samples x per_sample... (the slots of format 3 and before)
h5::Dims trajectory_shape(std::size_t tasks, int max_samples, const std::vector<std::size_t>& per_sample);
// A batch's trajectories (task_rows[i] holds trajectories[i]) and their
// sample_count: into their slots in a store of format 3 or before, else
// appended to the samples table with their sample_offset (layout.h).
void write_trajectories(StoreFile& file, StoreContents& contents, std::span<const std::size_t> task_rows,
                        std::span<const simulate::Trajectory* const> trajectories);
// A pending task's is empty in a samples table (format 4).
simulate::Trajectory read_trajectory(StoreFile& file, const StoreContents& contents, std::size_t task_row);
// The most file space a batch of `tasks` trajectories holding `samples`
// samples in all can take when written (incompressible data grows slightly
// under deflate).
std::uint64_t trajectory_reserve_bytes(const StoreContents& contents, std::size_t tasks, std::uint64_t samples);
// std::invalid_argument unless `t` fits the store's trajectory layout.
void require_fitting_trajectory(const StoreContents& contents, std::int64_t task_id, const simulate::Trajectory& t);

}  // namespace stancesweep::results
