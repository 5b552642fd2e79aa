// The commit protocol (docs/store.md, "Commit protocol").
#include <algorithm>
#include <set>
#include <stdexcept>

#include "results/h5/io.h"
#include "results/store_impl.h"

namespace stancesweep::results {

namespace {

struct Staged {
  std::size_t row;    // in the store's table
  std::size_t index;  // in the batch
};

// The batch's rows in table order; nothing is written unless every id is known
// and appears once.
template <typename Key, typename Result>
std::vector<Staged> stage(const std::unordered_map<Key, std::size_t>& rows, std::span<const Result> batch, Key Result::*id,
                          std::string_view what) {
  std::vector<Staged> staged;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    auto it = rows.find(batch[i].*id);
    if (it == rows.end())
      throw std::invalid_argument(fmt::format("cannot commit {} {}: the store has no such {}", what, batch[i].*id, what));
    staged.push_back({it->second, i});
  }
  std::sort(staged.begin(), staged.end(), [](const Staged& a, const Staged& b) { return a.row < b.row; });
  auto repeated = std::adjacent_find(staged.begin(), staged.end(), [](const Staged& a, const Staged& b) { return a.row == b.row; });
  if (repeated != staged.end())
    throw std::invalid_argument(fmt::format("cannot commit {} {} twice in one batch", what, batch[repeated->index].*id));
  return staged;
}

std::vector<std::size_t> rows_of(const std::vector<Staged>& staged) {
  std::vector<std::size_t> rows;
  for (const Staged& s : staged) rows.push_back(s.row);
  return rows;
}

void require_committable(const StoreFile& file, bool earlier_commit_unfinished) {
  if (!file.writable()) throw std::logic_error(file.path() + ": the store was opened read-only");
  if (earlier_commit_unfinished)
    throw InputError({file.path(), 0, {}}, "an earlier commit failed part-way; close and reopen the store before committing again");
}

// Status and commit_count after this commit, in schema order: status first,
// so a writer killed between the two leaves a committed row with its old count
// (0 on a first commit, put right by the next writer), never a pending row
// whose count claims a commit.
Table next_commit_state(const layout::TableSpec& spec, const Table& table, const std::vector<std::size_t>& rows,
                        const std::vector<bool>& ok) {
  Table next = layout::make_table(spec, rows.size(), layout::ColumnRole::Commit);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    next.strings("status")[i] = ok[i] ? layout::kDone : layout::kFailed;
    next.ints("commit_count")[i] = table.ints("commit_count")[rows[i]] + 1;
  }
  return next;
}

// A row committed before goes back to pending (durably) before its results are
// overwritten, so a kill during the rewrite cannot leave a done status over a
// mix of old and new results.
void return_to_pending(StoreFile& file, Table& table, const std::vector<std::size_t>& rows) {
  std::vector<std::size_t> committed;
  for (std::size_t row : rows)
    if (table.strings("status")[row] != layout::kPending) committed.push_back(row);
  if (committed.empty()) return;
  Table pending(table.name());
  pending.add_column("status", ColumnKind::String, committed.size()).values = std::vector<std::string>(committed.size(), layout::kPending);
  file.write_rows(table.name(), committed, pending);
  file.sync();
  table.assign_rows(committed, pending);
}

// Phase 1: results and `write_payload` (trajectories or activations), durable;
// phase 2: statuses, then the update time. The caller finishes phase 2 and syncs.
template <typename WritePayload>
void commit_rows(StoreFile& file, StoreContents& contents, const layout::TableSpec& spec, Table& table,
                 const std::vector<std::size_t>& rows, const Table& results, const std::vector<bool>& ok, WritePayload write_payload) {
  Table commits = next_commit_state(spec, table, rows, ok);
  return_to_pending(file, table, rows);
  file.write_rows(table.name(), rows, results);
  write_payload();
  file.sync();
  file.write_rows(table.name(), rows, commits);
  std::string now = utc_now();
  write_updated(file, now);
  contents.metadata.updated_utc = now;
  table.assign_rows(rows, results);
  table.assign_rows(rows, commits);
}

std::vector<std::size_t> configs_of(const StoreContents& c, const std::vector<std::size_t>& task_rows) {
  std::set<std::size_t> configs;
  for (std::size_t row : task_rows) configs.insert(c.config_rows.at(c.tasks.strings("config_id")[row]));
  return {configs.begin(), configs.end()};
}

void write_task_payload(StoreFile& file, StoreContents& c, const std::vector<Staged>& staged, std::span<const TaskResult> batch) {
  std::vector<const simulate::Trajectory*> trajectories;
  for (const Staged& s : staged) trajectories.push_back(&batch[s.index].trajectory);
  write_trajectories(file, c, rows_of(staged), trajectories);
}

std::uint64_t batch_samples(std::span<const TaskResult> batch) {
  std::uint64_t samples = 0;
  for (const TaskResult& r : batch) samples += r.trajectory.samples;
  return samples;
}

// A task's per-coordinate values: one per coordinate, or none (NaN). A store
// written before them has no place for them: they are left out.
void require_coordinate_values(const StoreContents& c, const TaskResult& r) {
  if (!c.has_excursions) return;
  const std::size_t n = c.coordinate_names.size();
  for (const std::vector<double>* v : {&r.coordinate_excursion, &r.coordinate_excursion_time_s})
    if (!v->empty() && v->size() != n)
      throw std::invalid_argument(fmt::format("task {}: {} per-coordinate values given, the store has {} coordinates", r.task_id, v->size(), n));
}

std::vector<double> per_coordinate_or_unknown(const StoreContents& c, const std::vector<double>& values) {
  return values.empty() ? std::vector<double>(c.coordinate_names.size(), kNotANumber) : values;
}

void write_excursion_rows(StoreFile& file, const StoreContents& c, const std::vector<Staged>& staged, std::span<const TaskResult> batch) {
  if (!c.has_excursions) return;  // a store written before them
  for (const Staged& s : staged) {
    const TaskResult& r = batch[s.index];
    write_matrix_row(file, fmt::format("{}/{}", layout::kExcursionsGroup, layout::kExcursion), s.row,
                     per_coordinate_or_unknown(c, r.coordinate_excursion));
    write_matrix_row(file, fmt::format("{}/{}", layout::kExcursionsGroup, layout::kExcursionTime), s.row,
                     per_coordinate_or_unknown(c, r.coordinate_excursion_time_s));
  }
}

void require_muscle_values(const StoreContents& c, const LevelResult& r) {
  std::size_t muscles = c.muscle_names.size();
  if (r.activations.size() != muscles || (!r.tendon_forces_N.empty() && r.tendon_forces_N.size() != muscles))
    throw std::invalid_argument(fmt::format("level {}: {} activations and {} tendon forces given, the store has {} muscles", r.level_id,
                                            r.activations.size(), r.tendon_forces_N.size(), muscles));
}

// A level's diagnostics: each vector one value per column of its matrix, or empty (NaN).
void require_level_detail(const StoreContents& c, const LevelResult& r) {
  if (!c.has_level_diagnostics) return;
  for (const layout::LevelDiagnosticMatrix& m : layout::level_diagnostic_matrices()) {
    const std::vector<double>& v = r.detail.*m.values;
    if (!v.empty() && v.size() != c.diagnostic_columns(m))
      throw std::invalid_argument(fmt::format("level {}: {} values of {} given, the store has {} {}", r.level_id, v.size(), m.name,
                                              c.diagnostic_columns(m), m.per_muscle ? "muscles" : "coordinates"));
  }
}

std::vector<double> detail_or_unknown(const StoreContents& c, const layout::LevelDiagnosticMatrix& m, const LevelResult& r) {
  const std::vector<double>& v = r.detail.*m.values;
  return v.empty() ? std::vector<double>(c.diagnostic_columns(m), kNotANumber) : v;
}

std::vector<double> tendon_forces_or_unknown(const StoreContents& c, const LevelResult& r) {
  return r.tendon_forces_N.empty() ? std::vector<double>(c.muscle_names.size(), kNotANumber) : r.tendon_forces_N;
}

// `rows`: the matrix's rows, for one kept empty while every value is NaN (the excursions).
void set_matrix_row(std::vector<double>& matrix, std::size_t row, const std::vector<double>& values, std::size_t rows = 0) {
  if (matrix.empty()) matrix.assign(rows * values.size(), kNotANumber);
  std::copy(values.begin(), values.end(), matrix.begin() + static_cast<std::ptrdiff_t>(row * values.size()));
}

// From format 4 the tasks' result columns and the excursions are allocated a
// chunk at a time by the commits that first write them (store_create.cpp), so
// a commit reserves, besides its trajectories, room for every chunk its rows
// touch: a full disk then fails the commit before anything is written. Each
// chunk fits a page and is placed on a page boundary; a second page covers the
// chunk index's growth. Chunks already allocated make this an overestimate,
// which the file trims at its next flush.
std::uint64_t result_chunk_reserve_bytes(StoreFile& file, const StoreContents& c, const std::vector<std::size_t>& rows) {
  if (c.metadata.format_version < 4 || rows.empty()) return 0;
  std::vector<std::string> datasets;
  for (const std::string& name : layout::column_names(layout::tasks(), layout::ColumnRole::Result)) {
    std::string path = fmt::format("{}/{}", layout::tasks().name, name);
    if (h5::has_object(file.root(), path)) datasets.push_back(std::move(path));
  }
  if (c.has_excursions)
    for (const char* name : {layout::kExcursion, layout::kExcursionTime}) datasets.push_back(fmt::format("{}/{}", layout::kExcursionsGroup, name));
  constexpr std::uint64_t kAllocatorSlack = 1 << 20;
  std::uint64_t chunks = 0;
  for (const std::string& path : datasets) {
    h5::StorageInfo storage = h5::storage_info(file.dataset(path));
    hsize_t rows_per_chunk = storage.chunk.empty() ? 1 : std::max<hsize_t>(storage.chunk[0], 1);
    std::size_t last = static_cast<std::size_t>(-1);
    for (std::size_t row : rows) {  // sorted
      std::size_t chunk = row / rows_per_chunk;
      if (chunk != last) ++chunks;
      last = chunk;
    }
  }
  return chunks * 2 * h5::kPageBytes + kAllocatorSlack;
}

}  // namespace

void Store::commit_tasks(std::span<const TaskResult> batch) {
  if (batch.empty()) return;
  Impl& impl = *impl_;
  std::lock_guard lock(impl.mutex);
  require_committable(impl.file, impl.commit_in_progress);
  StoreContents& c = impl.contents;
  std::vector<Staged> staged = stage(c.task_rows, batch, &TaskResult::task_id, "task");
  Table results = layout::make_table(layout::tasks(), staged.size(), layout::ColumnRole::Result);
  std::vector<bool> ok;
  for (std::size_t i = 0; i < staged.size(); ++i) {
    const TaskResult& r = batch[staged[i].index];
    require_fitting_trajectory(c, r.task_id, r.trajectory);
    require_coordinate_values(c, r);
    put_task_result(results, i, r);
    ok.push_back(r.ok);
  }
  layout::fit_strings(layout::tasks(), results);
  std::vector<std::size_t> rows = rows_of(staged);
  with_store_errors(path(), [&] {
    impl.file.reserve(trajectory_reserve_bytes(c, staged.size(), batch_samples(batch)) + result_chunk_reserve_bytes(impl.file, c, rows));
    impl.commit_in_progress = true;
    set_summary_changing(impl.file, c);
    commit_rows(impl.file, c, layout::tasks(), c.tasks, rows, results, ok, [&] {
      write_task_payload(impl.file, c, staged, batch);
      write_excursion_rows(impl.file, c, staged, batch);
    });
    if (c.has_excursions)
      for (const Staged& s : staged) {
        set_matrix_row(c.excursions, s.row, per_coordinate_or_unknown(c, batch[s.index].coordinate_excursion), c.tasks.rows());
        set_matrix_row(c.excursion_times, s.row, per_coordinate_or_unknown(c, batch[s.index].coordinate_excursion_time_s), c.tasks.rows());
      }
    write_overall_rows(impl.file, c, refresh_overall(c, configs_of(c, rows)));
    impl.file.sync();
    set_summary_current(impl.file, c);
    impl.commit_in_progress = false;
  });
}

void Store::commit_levels(std::span<const LevelResult> batch) {
  if (batch.empty()) return;
  Impl& impl = *impl_;
  std::lock_guard lock(impl.mutex);
  require_committable(impl.file, impl.commit_in_progress);
  StoreContents& c = impl.contents;
  std::vector<Staged> staged = stage(c.level_rows, batch, &LevelResult::level_id, "level");
  Table results = layout::make_table(layout::levels(), staged.size(), layout::ColumnRole::Result);
  std::vector<bool> ok;
  for (std::size_t i = 0; i < staged.size(); ++i) {
    const LevelResult& r = batch[staged[i].index];
    require_muscle_values(c, r);
    require_level_detail(c, r);
    put_level_result(results, i, r);
    ok.push_back(r.ok);
  }
  layout::fit_strings(layout::levels(), results);
  std::vector<std::size_t> rows = rows_of(staged);
  auto write_muscle_values = [&] {
    for (const Staged& s : staged) {
      const LevelResult& r = batch[s.index];
      write_matrix_row(impl.file, fmt::format("{}/{}", layout::kActivationsGroup, layout::kActivation), s.row, r.activations);
      write_matrix_row(impl.file, fmt::format("{}/{}", layout::kActivationsGroup, layout::kTendonForce), s.row,
                       tendon_forces_or_unknown(c, r));
      if (c.has_level_diagnostics)  // a store written before them has no place for them
        for (const layout::LevelDiagnosticMatrix& m : layout::level_diagnostic_matrices())
          write_matrix_row(impl.file, fmt::format("{}/{}", layout::kLevelDiagnosticsGroup, m.name), s.row, detail_or_unknown(c, m, r));
    }
  };
  with_store_errors(path(), [&] {
    impl.commit_in_progress = true;
    set_summary_changing(impl.file, c);
    commit_rows(impl.file, c, layout::levels(), c.levels, rows, results, ok, write_muscle_values);
    for (const Staged& s : staged) {
      set_matrix_row(c.activations, s.row, batch[s.index].activations);
      set_matrix_row(c.tendon_forces, s.row, tendon_forces_or_unknown(c, batch[s.index]));
      std::span<const layout::LevelDiagnosticMatrix> matrices = layout::level_diagnostic_matrices();
      for (std::size_t k = 0; k < c.level_diagnostics.size(); ++k)
        set_matrix_row(c.level_diagnostics[k], s.row, detail_or_unknown(c, matrices[k], batch[s.index]));
    }
    impl.file.sync();
    set_summary_current(impl.file, c);
    impl.commit_in_progress = false;
  });
}

}  // namespace stancesweep::results
