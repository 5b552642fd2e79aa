#include "results/store.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "results/store_impl.h"

namespace stancesweep::results {

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

Store Store::open(const std::string& path, Access access) {
  return with_store_errors(path, [&] {
    require_regular_file(path);
    if (access == Access::ReadOnly) {
      StoreFile file = StoreFile::open_read_only(path);
      StoreContents contents = load_contents(file);
      return Store(std::make_unique<Impl>(std::move(file), std::move(contents)));
    }
    return open_writable(path, WriteLock::acquire(path));
  });
}

Store Store::open_writable(const std::string& path, WriteLock lock) {
  StoreFile file = StoreFile::open_writable(path, std::move(lock));
  StoreContents contents = load_contents(file);
  repair(file, contents);
  set_summary_current(file, contents);
  return Store(std::make_unique<Impl>(std::move(file), std::move(contents)));
}

Store Store::create(const std::string& path, const StudyDefinition& study, const CreationProgress& progress) {
  if (progress) progress(0, study.tasks.size());  // before the tables are built in memory, which takes seconds for millions of rows
  return with_store_errors(path, [&] {
    std::error_code unreadable;
    if (std::filesystem::exists(path, unreadable) || unreadable)
      throw InputError({path, 0, {}}, "already exists; give a new file name (or use `stancesweep resume` to continue it)");
    // The contents built for writing are freed before the store is read back,
    // so a large plan's tables are not held twice.
    WriteLock lock = [&] {
      // Building the tables in memory takes seconds for millions of rows: progress (and an interruption) is heard meanwhile.
      StoreContents contents = contents_for(study, path, [&] {
        if (progress) progress(0, study.tasks.size());
      });
      return build_beside(path, Replace::No, estimated_file_bytes(contents),
                          [&](StoreFile& file) { write_structure(file, contents, utc_now(), progress); });
    }();
    return open_writable(path, std::move(lock));
  });
}

const std::string& Store::path() const { return impl_->file.path(); }

bool Store::writable() const { return impl_->file.writable(); }

StudyDefinition Store::definition() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->contents.definition();
}

StoreMetadata Store::metadata() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->contents.metadata;
}

namespace {

template <typename Key>
std::size_t row_for(const std::unordered_map<Key, std::size_t>& rows, const Key& id, std::string_view what) {
  auto it = rows.find(id);
  if (it == rows.end()) throw std::out_of_range(fmt::format("the store has no {} {}", what, id));
  return it->second;
}

}  // namespace

StageCounts Store::level_counts() const {
  std::lock_guard lock(impl_->mutex);
  return count_statuses(impl_->contents.levels);
}

StageCounts Store::task_counts() const {
  std::lock_guard lock(impl_->mutex);
  return count_statuses(impl_->contents.tasks);
}

LevelRecord Store::level(const std::string& level_id) const {
  std::lock_guard lock(impl_->mutex);
  return level_record(impl_->contents, row_for(impl_->contents.level_rows, level_id, "level"));
}

TaskRecord Store::task(std::int64_t task_id) const {
  std::lock_guard lock(impl_->mutex);
  return task_record(impl_->contents, row_for(impl_->contents.task_rows, task_id, "task"));
}

std::vector<LevelRecord> Store::levels() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<LevelRecord> records;
  for (std::size_t row = 0; row < impl_->contents.levels.rows(); ++row) records.push_back(level_record(impl_->contents, row));
  return records;
}

std::vector<TaskRecord> Store::tasks() const {
  std::lock_guard lock(impl_->mutex);
  std::vector<TaskRecord> records;
  for (std::size_t row = 0; row < impl_->contents.tasks.rows(); ++row) records.push_back(task_record(impl_->contents, row));
  return records;
}

std::vector<std::pair<std::int64_t, RowStatus>> Store::task_statuses() const {
  std::lock_guard lock(impl_->mutex);
  const StoreContents& c = impl_->contents;
  const std::vector<std::int64_t>& ids = c.tasks.ints("task_id");
  std::vector<std::pair<std::int64_t, RowStatus>> statuses;
  statuses.reserve(ids.size());
  for (std::size_t row = 0; row < ids.size(); ++row) statuses.emplace_back(ids[row], c.task_status(row));
  return statuses;
}

std::vector<OverallRecord> Store::overall() const {
  std::lock_guard lock(impl_->mutex);
  const Table& t = impl_->contents.overall;
  std::vector<OverallRecord> records;
  for (std::size_t row = 0; row < t.rows(); ++row)
    records.push_back({t.strings("config_id")[row],
                       {t.doubles("overall_stability")[row], t.doubles("overall_stability_forward")[row],
                        t.doubles("overall_stability_backward")[row], t.doubles("overall_stability_normalized")[row]},
                       {t.doubles("standing_margin_forward_m")[row], t.doubles("standing_margin_backward_m")[row],
                        t.doubles("fall_margin_forward_m")[row], t.doubles("fall_margin_backward_m")[row],
                        t.doubles("standing_margin_forward_upper_m")[row], t.doubles("standing_margin_backward_upper_m")[row],
                        t.doubles("fall_margin_forward_lower_m")[row], t.doubles("fall_margin_backward_lower_m")[row]},
                       t.doubles("overall_stability_refined")[row],
                       t.doubles("overall_stability_refined_error_m")[row],
                       t.ints("refinement_simulations")[row],
                       t.ints("nonzero_grid_points")[row]});
  return records;
}

simulate::Trajectory Store::trajectory(std::int64_t task_id) const {
  std::lock_guard lock(impl_->mutex);
  std::size_t row = row_for(impl_->contents.task_rows, task_id, "task");
  if (!impl_->contents.keep_trajectories) return {};
  return with_store_errors(path(), [&] { return read_trajectory(impl_->file, impl_->contents, row); });
}

std::vector<std::string> Store::table_names() {
  std::vector<std::string> names{"configs", "levels", "tasks", "overall", "activations", "tendon_forces", "coordinate_excursions", "excursion_times"};
  for (const layout::LevelDiagnosticMatrix& m : layout::level_diagnostic_matrices()) names.emplace_back(m.table);
  names.emplace_back("near_toe_end");
  names.emplace_back("posture");
  return names;
}

namespace {

// The row key (level_id or task_id), then one column per name (muscle or coordinate); NaN where `matrix` has no rows.
Table matrix_table(const std::string& name, const Column& key, const std::vector<std::string>& names, const std::vector<double>& matrix) {
  Table t(name);
  const std::size_t rows = key.size(), columns = names.size();
  t.add_column(key.name, key.kind, 0).values = key.values;
  for (std::size_t m = 0; m < columns; ++m) {
    std::vector<double>& column = std::get<std::vector<double>>(t.add_column(names[m], ColumnKind::Float64, rows).values);
    if (matrix.size() == rows * columns)
      for (std::size_t row = 0; row < rows; ++row) column[row] = matrix[row * columns + m];
  }
  return t;
}

// A level diagnostics matrix's query table; muscle positions as their names
// (layout::LevelDiagnosticMatrix), the near-toe-end flags (1/0) derived from the
// normalised tendon forces by the optimiser's own rule. NaN or "" where not known.
Table diagnostics_table(const StoreContents& c, std::string_view name) {
  std::span<const layout::LevelDiagnosticMatrix> matrices = layout::level_diagnostic_matrices();
  const bool flags = name == "near_toe_end";
  const std::size_t k = flags ? 0 : std::size_t(std::find_if(matrices.begin(), matrices.end(), [&](const auto& m) { return m.table == name; }) -
                                                matrices.begin());
  const layout::LevelDiagnosticMatrix& m = matrices[k];
  const std::vector<std::string>& names = m.per_muscle ? c.muscle_names : c.coordinate_names;
  const std::vector<double> none;
  const std::vector<double>& values = c.has_level_diagnostics ? c.level_diagnostics[k] : none;
  if (!flags && m.values != &optimize::LevelDetail::muscle_position) return matrix_table(std::string(m.table), c.levels.column("level_id"), names, values);
  const Column& key = c.levels.column("level_id");
  Table t(std::string{name});
  const std::size_t rows = key.size(), columns = names.size();
  t.add_column(key.name, key.kind, 0).values = key.values;
  for (std::size_t col = 0; col < columns; ++col) {
    Column& column = t.add_column(names[col], flags ? ColumnKind::Float64 : ColumnKind::String, rows);
    for (std::size_t row = 0; row < rows && values.size() == rows * columns; ++row) {
      const double v = values[row * columns + col];
      if (std::isnan(v)) continue;
      if (flags) std::get<std::vector<double>>(column.values)[row] = optimize::near_toe_end(v) ? 1.0 : 0.0;
      else if (v >= 0 && v < double(optimize::kMusclePositionNames.size()))
        std::get<std::vector<std::string>>(column.values)[row] = optimize::kMusclePositionNames[std::size_t(v)];
    }
  }
  return t;
}

// One row per configuration and coordinate: the specified and the standing
// posture and their difference (rad or m); no rows when the store has no postures.
Table posture_table(const StoreContents& c) {
  Table t("posture");
  const std::size_t columns = c.coordinate_names.size(), rows = c.postures.size() * columns;
  for (const char* name : {"config_id", "coordinate", "unit"}) t.add_column(name, ColumnKind::String, rows);
  for (const char* name : {"specified", "standing", "difference"}) t.add_column(name, ColumnKind::Float64, rows);
  t.add_column("optimised", ColumnKind::Bool, rows);
  for (std::size_t r = 0; r < c.postures.size(); ++r)
    for (std::size_t k = 0; k < columns; ++k) {
      const std::size_t row = r * columns + k;
      t.strings("config_id")[row] = c.configs.strings("config_id")[r];
      t.strings("coordinate")[row] = c.coordinate_names[k];
      t.strings("unit")[row] = c.postures[r].units[k];
      t.doubles("specified")[row] = c.postures[r].specified_q[k];
      t.doubles("standing")[row] = c.postures[r].q[k];
      t.doubles("difference")[row] = c.postures[r].q[k] - c.postures[r].specified_q[k];
      t.ints("optimised")[row] = c.postures[r].optimised ? 1 : 0;
    }
  return t;
}

bool is_diagnostics_table(std::string_view name) {
  if (name == "near_toe_end") return true;
  for (const layout::LevelDiagnosticMatrix& m : layout::level_diagnostic_matrices())
    if (m.table == name) return true;
  return false;
}

}  // namespace

Table Store::table(std::string_view name) const {
  std::lock_guard lock(impl_->mutex);
  const StoreContents& c = impl_->contents;
  if (name == "configs") return c.configs;
  if (name == "levels") return c.levels;
  if (name == "tasks") return c.tasks;
  if (name == "overall") return c.overall;
  if (name == "activations") return matrix_table("activations", c.levels.column("level_id"), c.muscle_names, c.activations);
  if (name == "tendon_forces") return matrix_table("tendon_forces", c.levels.column("level_id"), c.muscle_names, c.tendon_forces);
  if (name == "coordinate_excursions") return matrix_table("coordinate_excursions", c.tasks.column("task_id"), c.coordinate_names, c.excursions);
  if (name == "excursion_times") return matrix_table("excursion_times", c.tasks.column("task_id"), c.coordinate_names, c.excursion_times);
  if (is_diagnostics_table(name)) return diagnostics_table(c, name);
  if (name == "posture") return posture_table(c);
  throw InputError({path(), 0, "table"}, fmt::format("no table '{}'; the tables are {}", name, join(table_names())));
}

namespace {

std::vector<std::string> problems_of(StoreContents copy) {
  Repairs r = find_repairs(copy);
  std::vector<std::string> problems;
  if (!r.level_counts.empty() || !r.task_counts.empty())
    problems.push_back(fmt::format("{} committed levels and {} committed tasks have commit_count 0 (a writer stopped "
                                   "mid-commit); the next writer sets them to 1",
                                   r.level_counts.size(), r.task_counts.size()));
  if (!r.overall_rows.empty())
    problems.push_back(fmt::format("{} rows of the overall table are out of date; the next writer recomputes them",
                                   r.overall_rows.size()));
  if (!copy.summary.empty()) {
    std::optional<SummaryCounts> summary = current_summary(copy);
    if (!summary)
      problems.push_back("study/summary is marked as being changed (a commit is in progress, or a writer stopped mid-commit); the next writer rewrites it");
    else if (const StageCounts l = count_statuses(copy.levels), t = count_statuses(copy.tasks);
             summary->levels.done != l.done || summary->levels.failed != l.failed || summary->levels.pending != l.pending ||
             summary->tasks.done != t.done || summary->tasks.failed != t.failed || summary->tasks.pending != t.pending)
      problems.push_back("study/summary disagrees with the levels and tasks tables; the next writer rewrites it");
  }
  return problems;
}

}  // namespace

std::vector<std::string> Store::health_problems() const {
  std::lock_guard lock(impl_->mutex);
  return problems_of(impl_->contents);
}

StoreStatus Store::status(const std::string& path) {
  return with_store_errors(path, [&] {
    require_regular_file(path);
    StoreFile file = StoreFile::open_read_only(path);
    StoreContents header = load_header(file);
    if (std::optional<SummaryCounts> counts = current_summary(header))
      return StoreStatus{header.metadata, header.provenance, counts->levels, counts->tasks, {}, true};
    // No current summary (an older store, or a writer mid-commit): count the tables.
    StoreContents all = load_contents(file);
    return StoreStatus{all.metadata, all.provenance, count_statuses(all.levels), count_statuses(all.tasks), problems_of(all), false};
  });
}

void Store::close() {
  if (!impl_) return;
  std::lock_guard lock(impl_->mutex);
  with_store_errors(path(), [&] { impl_->file.close(); });
}

}  // namespace stancesweep::results
