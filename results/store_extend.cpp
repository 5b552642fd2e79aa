// Extending a study: rebuild next to the store, carry committed rows over, rename.
#include <algorithm>
#include <bit>

#include "results/store_impl.h"

namespace stancesweep::results {

namespace {

struct RowPair {
  std::size_t before, after;
};

[[noreturn]] void refuse(const std::string& path, const std::string& problem) {
  throw InputError({path, 0, {}}, "cannot extend the store: " + problem);
}

bool same_layout(const simulate::TrajectoryLayout& a, const simulate::TrajectoryLayout& b) {
  return a.coordinate_names == b.coordinate_names && a.muscle_names == b.muscle_names && a.max_bos_vertices == b.max_bos_vertices &&
         a.max_samples == b.max_samples && a.muscle_forces == b.muscle_forces;
}

void require_same_shapes(const StoreContents& before, const StoreContents& after, const std::string& path) {
  if (before.muscle_names != after.muscle_names) refuse(path, "the muscle names differ from the store's");
  if (before.has_excursions && before.coordinate_names != after.coordinate_names) refuse(path, "the coordinate names differ from the store's");
  if (before.keep_trajectories != after.keep_trajectories) refuse(path, "one study keeps trajectories and the other does not");
  if (before.keep_trajectories && !same_layout(before.trajectory_layout, after.trajectory_layout))
    refuse(path, "the trajectory layout (coordinates, muscles, samples or BOS vertices) differs from the store's");
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Committed rows keep their meaning: the same id must name the same thing.
std::vector<RowPair> committed_levels(const StoreContents& before, const StoreContents& after, const std::string& path) {
  std::vector<RowPair> pairs;
  for (std::size_t row = 0; row < before.levels.rows(); ++row) {
    if (before.level_status(row) == RowStatus::Pending) continue;
    const std::string& id = before.levels.strings("level_id")[row];
    auto it = after.level_rows.find(id);
    if (it == after.level_rows.end()) refuse(path, fmt::format("committed level {} is missing from the extended study", id));
    if (before.levels.ints("is_base")[row] != after.levels.ints("is_base")[it->second] ||
        !same_bits(before.levels.doubles(layout::kTargetStiffness)[row], after.levels.doubles(layout::kTargetStiffness)[it->second]))
      refuse(path, fmt::format("level {} has a different target in the extended study", id));
    pairs.push_back({row, it->second});
  }
  return pairs;
}

std::vector<RowPair> committed_tasks(const StoreContents& before, const StoreContents& after, const std::string& path) {
  std::vector<RowPair> pairs;
  for (std::size_t row = 0; row < before.tasks.rows(); ++row) {
    if (before.task_status(row) == RowStatus::Pending) continue;
    std::int64_t id = before.tasks.ints("task_id")[row];
    auto it = after.task_rows.find(id);
    if (it == after.task_rows.end()) refuse(path, fmt::format("committed task {} is missing from the extended study", id));
    for (std::string_view column : {"config_id", "muscle_model", "level_id"})
      if (before.tasks.strings(column)[row] != after.tasks.strings(column)[it->second])
        refuse(path, fmt::format("task {} has a different {} in the extended study", id, column));
    if (!same_bits(before.tasks.doubles("displacement")[row], after.tasks.doubles("displacement")[it->second]))
      refuse(path, fmt::format("task {} has a different displacement in the extended study", id));
    pairs.push_back({row, it->second});
  }
  return pairs;
}

std::vector<std::string> carried_columns(const layout::TableSpec& spec) {
  std::vector<std::string> names = layout::column_names(spec, layout::ColumnRole::Result);
  for (std::string& name : layout::column_names(spec, layout::ColumnRole::Commit)) names.push_back(std::move(name));
  return names;
}

void carry_rows(const layout::TableSpec& spec, const Table& from, Table& to, const std::vector<RowPair>& pairs) {
  std::vector<std::size_t> before, after;
  for (const RowPair& p : pairs) {
    before.push_back(p.before);
    after.push_back(p.after);
  }
  to.assign_rows(after, from.select(before, carried_columns(spec)));
}

// An empty matrix holds NaN everywhere (the excursions before any task has values).
void carry_matrix(const std::vector<double>& from, std::vector<double>& to, std::size_t columns, std::size_t to_rows,
                  const std::vector<RowPair>& pairs) {
  if (from.empty()) return;
  if (to.empty()) to.assign(to_rows * columns, kNotANumber);
  for (const RowPair& p : pairs)
    std::copy_n(from.begin() + static_cast<std::ptrdiff_t>(p.before * columns), columns,
                to.begin() + static_cast<std::ptrdiff_t>(p.after * columns));
}

void write_carried_results(StoreFile& file, const StoreContents& c) {
  for (const layout::TableSpec* spec : {&layout::levels(), &layout::tasks()}) {
    const Table& table = spec == &layout::levels() ? c.levels : c.tasks;
    std::vector<std::size_t> rows = all_rows(table.rows());
    file.write_rows(std::string(spec->name), rows, table.select(rows, carried_columns(*spec)));
  }
  write_overall_rows(file, c, all_rows(c.configs.rows()));
  auto matrix = [&](const char* name) { return file.dataset(fmt::format("{}/{}", layout::kActivationsGroup, name)); };
  h5::write_whole(matrix(layout::kActivation), H5T_NATIVE_DOUBLE, c.activations.data());
  h5::write_whole(matrix(layout::kTendonForce), H5T_NATIVE_DOUBLE, c.tendon_forces.data());
  auto excursions = [&](const char* name) { return file.dataset(fmt::format("{}/{}", layout::kExcursionsGroup, name)); };
  if (!c.excursions.empty()) {
    h5::write_whole(excursions(layout::kExcursion), H5T_NATIVE_DOUBLE, c.excursions.data());
    h5::write_whole(excursions(layout::kExcursionTime), H5T_NATIVE_DOUBLE, c.excursion_times.data());
  }
  std::span<const layout::LevelDiagnosticMatrix> matrices = layout::level_diagnostic_matrices();
  for (std::size_t k = 0; k < c.level_diagnostics.size(); ++k)
    if (!c.level_diagnostics[k].empty())
      h5::write_whole(file.dataset(fmt::format("{}/{}", layout::kLevelDiagnosticsGroup, matrices[k].name)), H5T_NATIVE_DOUBLE,
                      c.level_diagnostics[k].data());
}

// In the extended study's row order, a block of tasks at a time (memory stays
// bounded); the new file holds them as a samples table whatever the old one did.
void carry_trajectories(StoreFile& from_file, const StoreContents& from, StoreFile& to_file, StoreContents& to,
                        std::vector<RowPair> pairs) {
  if (!to.keep_trajectories || pairs.empty()) return;
  std::sort(pairs.begin(), pairs.end(), [](const RowPair& a, const RowPair& b) { return a.after < b.after; });
  constexpr std::size_t kBlockTasks = 1024;
  for (std::size_t first = 0; first < pairs.size(); first += kBlockTasks) {
    const std::size_t count = std::min(kBlockTasks, pairs.size() - first);
    std::vector<simulate::Trajectory> read;
    std::vector<const simulate::Trajectory*> trajectories;
    std::vector<std::size_t> rows;
    for (std::size_t i = first; i < first + count; ++i) {
      read.push_back(read_trajectory(from_file, from, pairs[i].before));
      rows.push_back(pairs[i].after);
    }
    for (const simulate::Trajectory& t : read) trajectories.push_back(&t);
    write_trajectories(to_file, to, rows, trajectories);
  }
}

// Samples the carried tasks hold, for the free-space check.
std::uint64_t carried_samples(StoreFile& file, const StoreContents& c, const std::vector<RowPair>& pairs) {
  if (!c.keep_trajectories || pairs.empty()) return 0;
  std::vector<std::int64_t> counts(c.tasks.rows());
  h5::read_whole(file.dataset(fmt::format("{}/{}", layout::kTrajectoriesGroup, layout::kSampleCount)), H5T_NATIVE_INT64, counts.data());
  std::uint64_t samples = 0;
  for (const RowPair& p : pairs) samples += static_cast<std::uint64_t>(std::max<std::int64_t>(counts[p.before], 0));
  return samples;
}

}  // namespace

Store Store::extend(const std::string& path, const StudyDefinition& extended) {
  return with_store_errors(path, [&] {
    require_regular_file(path);
    // The lock keeps other writers out during the rebuild; the old file is
    // only read, so it is untouched until the new one replaces it.
    WriteLock old_lock = WriteLock::acquire(path);
    StoreFile old_file = StoreFile::open_read_only(path);
    StoreContents before = load_contents(old_file);
    StoreContents after = contents_for(extended, path);
    require_same_shapes(before, after, path);
    std::vector<RowPair> levels = committed_levels(before, after, path);
    std::vector<RowPair> tasks = committed_tasks(before, after, path);
    carry_rows(layout::levels(), before.levels, after.levels, levels);
    carry_rows(layout::tasks(), before.tasks, after.tasks, tasks);
    carry_matrix(before.activations, after.activations, after.muscle_names.size(), after.levels.rows(), levels);
    carry_matrix(before.tendon_forces, after.tendon_forces, after.muscle_names.size(), after.levels.rows(), levels);
    if (before.has_level_diagnostics) {
      std::span<const layout::LevelDiagnosticMatrix> matrices = layout::level_diagnostic_matrices();
      for (std::size_t k = 0; k < matrices.size(); ++k)
        carry_matrix(before.level_diagnostics[k], after.level_diagnostics[k], after.diagnostic_columns(matrices[k]), after.levels.rows(), levels);
    }
    if (before.has_excursions) {
      carry_matrix(before.excursions, after.excursions, after.coordinate_names.size(), after.tasks.rows(), tasks);
      carry_matrix(before.excursion_times, after.excursion_times, after.coordinate_names.size(), after.tasks.rows(), tasks);
    }
    refresh_overall(after, all_rows(after.configs.rows()));
    const std::uint64_t needed = estimated_file_bytes(after) + trajectory_reserve_bytes(after, tasks.size(), carried_samples(old_file, before, tasks));
    WriteLock lock = build_beside(path, Replace::Yes, needed, [&](StoreFile& file) {
      write_structure(file, after, before.metadata.created_utc);
      write_carried_results(file, after);
      carry_trajectories(old_file, before, file, after, tasks);
      write_updated(file, utc_now());
    });
    old_file.close();
    return open_writable(path, std::move(lock));
  });
}

}  // namespace stancesweep::results
