#include "results/store_contents.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/common/input_error.h"
#include "core/common/number_text.h"
#include "core/refine/displacement_refinement.h"

namespace stancesweep::results {

const char* to_string(RowStatus status) {
  switch (status) {
    case RowStatus::Pending: return layout::kPending;
    case RowStatus::Done: return layout::kDone;
    case RowStatus::Failed: return layout::kFailed;
  }
  return "?";
}

RowStatus parse_status(const std::string& text) {
  if (text == layout::kPending) return RowStatus::Pending;
  if (text == layout::kDone) return RowStatus::Done;
  if (text == layout::kFailed) return RowStatus::Failed;
  throw std::invalid_argument(fmt::format("'{}' is not a status (pending, done or failed)", text));
}

namespace {

template <typename Key>
std::unordered_map<Key, std::size_t> unique_index(const std::vector<Key>& keys, const std::string& path, std::string_view what) {
  std::unordered_map<Key, std::size_t> index;
  index.reserve(keys.size());
  for (std::size_t row = 0; row < keys.size(); ++row)
    if (!index.emplace(keys[row], row).second) throw InputError({path, 0, {}}, fmt::format("{} {} appears twice", what, keys[row]));
  return index;
}

std::size_t row_of(const std::unordered_map<std::string, std::size_t>& index, const std::string& id, const std::string& path,
                   std::string_view what) {
  auto it = index.find(id);
  if (it == index.end()) throw InputError({path, 0, {}}, fmt::format("refers to {} '{}', which the store does not define", what, id));
  return it->second;
}

// The overall stability integrates over a grid, so a configuration may hold
// each displacement once.
void require_distinct_displacements(const StoreContents& c, std::size_t config, const std::string& path) {
  const std::vector<double>& displacements = c.tasks.doubles("displacement");
  std::vector<double> grid;
  grid.reserve(c.task_rows_of_config[config].size());
  for (std::size_t row : c.task_rows_of_config[config]) grid.push_back(displacements[row]);
  std::sort(grid.begin(), grid.end());
  if (std::adjacent_find(grid.begin(), grid.end()) != grid.end())
    throw InputError({path, 0, {}}, fmt::format("configuration {} has two tasks with the same displacement",
                                         c.configs.strings("config_id")[config]));
}

}  // namespace

namespace {

// Rows between two calls of a long loop's `tick`.
constexpr std::size_t kTickRows = 1 << 16;

void tick_every(std::size_t row, const std::function<void()>& tick) {
  if (tick && row % kTickRows == 0) tick();
}

}  // namespace

void StoreContents::index_rows(const std::string& path, const std::function<void()>& tick) {
  level_rows = unique_index(levels.strings("level_id"), path, "level");
  config_rows = unique_index(configs.strings("config_id"), path, "configuration");
  const std::vector<std::int64_t>& ids = tasks.ints("task_id");
  task_rows.clear();
  task_rows.reserve(ids.size());
  for (std::size_t row = 0; row < ids.size(); ++row) {
    tick_every(row, tick);
    if (!task_rows.emplace(ids[row], row).second) throw InputError({path, 0, {}}, fmt::format("task {} appears twice", ids[row]));
  }
  for (const std::string& level : configs.strings("level_id")) row_of(level_rows, level, path, "level");
  task_rows_of_config.assign(configs.rows(), {});
  const auto& task_configs = tasks.strings("config_id");
  // A configuration's tasks are usually consecutive rows: the last lookup is reused.
  const std::string* last_config = nullptr;
  std::size_t config_row = 0;
  for (std::size_t row = 0; row < task_configs.size(); ++row) {
    tick_every(row, tick);
    if (!last_config || task_configs[row] != *last_config) config_row = row_of(config_rows, task_configs[row], path, "configuration");
    last_config = &task_configs[row];
    task_rows_of_config[config_row].push_back(row);
  }
  for (std::size_t config = 0; config < task_rows_of_config.size(); ++config) {
    if (tick) tick();
    require_distinct_displacements(*this, config, path);
  }
}

RowStatus StoreContents::task_status(std::size_t row) const { return parse_status(tasks.strings("status")[row]); }
RowStatus StoreContents::level_status(std::size_t row) const { return parse_status(levels.strings("status")[row]); }

StudyDefinition StoreContents::definition() const {
  StudyDefinition study;
  study.provenance = provenance;
  for (std::size_t r = 0; r < levels.rows(); ++r)
    study.levels.push_back({levels.strings("level_id")[r], levels.ints("is_base")[r] != 0, levels.doubles(layout::kTargetStiffness)[r],
                            levels.strings(layout::kTargetJoint)[r]});
  for (std::size_t r = 0; r < configs.rows(); ++r) {
    ConfigDefinition config{configs.strings("config_id")[r], configs.strings("muscle_model")[r], configs.strings("level_id")[r]};
    for (const std::string& key : swept_keys) {
      const Column& column = configs.column(key);
      config.swept_values.push_back(column.kind == ColumnKind::Float64 ? number_text(std::get<std::vector<double>>(column.values)[r])
                                                                       : std::get<std::vector<std::string>>(column.values)[r]);
    }
    study.configs.push_back(std::move(config));
  }
  study.swept_keys = swept_keys;
  for (std::size_t r = 0; r < tasks.rows(); ++r)
    study.tasks.push_back({tasks.ints("task_id")[r], tasks.strings("config_id")[r], tasks.doubles("displacement")[r], tasks.ints("refined")[r] != 0});
  study.muscle_names = muscle_names;
  study.coordinate_names = coordinate_names;
  study.keep_trajectories = keep_trajectories;
  study.trajectory_layout = trajectory_layout;
  study.muscle_groups = muscle_groups;
  study.postures = postures;
  return study;
}

namespace {

void require_fits(const std::string& value, const layout::TableSpec& table, std::string_view column, const std::string& path) {
  const layout::ColumnSpec& spec = layout::column_spec(table, column);
  if (value.empty() || value.size() > spec.string_bytes)
    throw InputError({path, 0, fmt::format("{}.{}", table.name, column)},
                     fmt::format("'{}' must be 1 to {} bytes long", value, spec.string_bytes));
}

void require_valid_layout(const StudyDefinition& study, const std::string& path) {
  if (!study.keep_trajectories) return;
  const auto& t = study.trajectory_layout;
  if (t.max_samples < 1 || t.max_bos_vertices < 0)
    throw InputError({path, 0, "trajectories"}, "keeping trajectories needs max_samples >= 1 and max_bos_vertices >= 0");
}

void fill_levels(Table& levels, const StudyDefinition& study, const std::string& path) {
  for (std::size_t r = 0; r < study.levels.size(); ++r) {
    const LevelDefinition& level = study.levels[r];
    require_fits(level.level_id, layout::levels(), "level_id", path);
    levels.strings("level_id")[r] = level.level_id;
    levels.ints("is_base")[r] = level.is_base;
    levels.doubles(layout::kTargetStiffness)[r] = level.target_stiffness_Nm_per_rad;
    levels.strings(layout::kTargetJoint)[r] = level.target_joint;
    for (std::size_t j = 0; j < layout::kJointTargetStiffness.size(); ++j)
      levels.doubles(layout::kJointTargetStiffness[j])[r] = level.joint_targets_Nm_per_rad[j];
  }
}

void fill_configs(StoreContents& c, const StudyDefinition& study, const std::string& path) {
  for (std::size_t r = 0; r < study.configs.size(); ++r) {
    const ConfigDefinition& config = study.configs[r];
    require_fits(config.config_id, layout::configs(), "config_id", path);
    require_fits(config.muscle_model, layout::configs(), "muscle_model", path);
    std::size_t level = row_of(c.level_rows, config.level_id, path, "level");
    for (Table* t : {&c.configs, &c.overall}) {
      t->strings("config_id")[r] = config.config_id;
      t->strings("muscle_model")[r] = config.muscle_model;
      t->strings("level_id")[r] = config.level_id;
      t->doubles(layout::kTargetStiffness)[r] = c.levels.doubles(layout::kTargetStiffness)[level];
      t->strings(layout::kTargetJoint)[r] = c.levels.strings(layout::kTargetJoint)[level];
      for (const char* name : layout::kJointTargetStiffness) t->doubles(name)[r] = c.levels.doubles(name)[level];
    }
    c.configs.ints("is_base")[r] = c.levels.ints("is_base")[level];
  }
}

// A number as the specification writes one (number_text's digits round-trip exactly).
bool is_number(const std::string& text, double& value) {
  const char* end = nullptr;
  value = std::strtod(text.c_str(), const_cast<char**>(&end));
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
}

// One configs column per swept key: float64 when every value is a number, text otherwise.
void fill_swept_columns(StoreContents& c, const StudyDefinition& study, const std::string& path) {
  c.swept_keys = study.swept_keys;
  unique_index(c.swept_keys, path, "swept key");
  for (std::size_t k = 0; k < study.swept_keys.size(); ++k) {
    const std::string& key = study.swept_keys[k];
    if (key.empty() || key.find('/') != std::string::npos || key.find('\n') != std::string::npos || c.configs.find(key))
      throw InputError({path, 0, "configs"}, fmt::format("'{}' cannot name a swept key's column", key));
    bool numeric = true;
    std::vector<double> numbers(study.configs.size(), kNotANumber);
    for (std::size_t r = 0; r < study.configs.size(); ++r) {
      const ConfigDefinition& config = study.configs[r];
      if (config.swept_values.size() != study.swept_keys.size())
        throw InputError({path, 0, "configs"}, fmt::format("configuration {} has {} swept values for {} swept keys", config.config_id,
                                                           config.swept_values.size(), study.swept_keys.size()));
      numeric = numeric && is_number(config.swept_values[k], numbers[r]);
    }
    Column& column = c.configs.add_column(key, numeric ? ColumnKind::Float64 : ColumnKind::String, study.configs.size());
    if (numeric) {
      column.values = std::move(numbers);
    } else {
      auto& texts = std::get<std::vector<std::string>>(column.values);
      for (std::size_t r = 0; r < study.configs.size(); ++r) {
        texts[r] = study.configs[r].swept_values[k];
        if (texts[r].empty() || texts[r].size() > layout::kSweptValueBytes)
          throw InputError({path, 0, "configs." + key}, fmt::format("'{}' must be 1 to {} bytes long", texts[r], layout::kSweptValueBytes));
      }
    }
  }
}

// The groups' rows are the levels in the store's order: a study hands them over
// by level id (a merge gathers them from its shards), so they are put in order
// here; a level without its row leaves the store without groups.
MuscleGroupsDefinition ordered_groups(const StudyDefinition& study, const std::string& path) {
  const MuscleGroupsDefinition& in = study.muscle_groups;
  if (in.empty()) return {};
  const std::size_t groups = in.group_names.size(), muscles = study.muscle_names.size(), coordinates = study.coordinate_names.size();
  if (in.membership.size() != in.level_ids.size() * groups * muscles || in.posture_q.size() != in.level_ids.size() * coordinates)
    throw InputError({path, 0, layout::kMuscleGroupsGroup},
                     fmt::format("the muscle groups need {} levels x {} groups x {} muscles and {} coordinates per level", in.level_ids.size(),
                                 groups, muscles, coordinates));
  for (const std::string& name : in.group_names)
    if (name.empty()) throw InputError({path, 0, layout::kMuscleGroupsGroup}, "a muscle group's name is empty");
  std::unordered_map<std::string, std::size_t> rows = unique_index(in.level_ids, path, "muscle-group level");
  MuscleGroupsDefinition out{in.group_names, {}, {}, {}, in.min_moment_arm_m};
  for (const LevelDefinition& level : study.levels) {
    auto it = rows.find(level.level_id);
    if (it == rows.end()) return {};
    out.level_ids.push_back(level.level_id);
    auto m = in.membership.begin() + static_cast<std::ptrdiff_t>(it->second * groups * muscles);
    out.membership.insert(out.membership.end(), m, m + static_cast<std::ptrdiff_t>(groups * muscles));
    auto q = in.posture_q.begin() + static_cast<std::ptrdiff_t>(it->second * coordinates);
    out.posture_q.insert(out.posture_q.end(), q, q + static_cast<std::ptrdiff_t>(coordinates));
  }
  return out;
}

// Columns looked up once, and a configuration's tasks usually consecutive: a
// plan of millions of tasks is filled in a fraction of a second.
// Every task row pending, one column at a time (`tick` after each).
Table pending_tasks(std::size_t rows, const std::function<void()>& tick) {
  Table t{std::string(layout::tasks().name)};
  for (const layout::ColumnSpec& c : layout::tasks().columns) {
    Column& column = t.add_column(std::string(c.name), c.kind, rows);
    if (!c.string_fill.empty()) std::get<std::vector<std::string>>(column.values).assign(rows, std::string(c.string_fill));
    if (tick) tick();
  }
  return t;
}

void fill_tasks(StoreContents& c, const StudyDefinition& study, const std::string& path, const std::function<void()>& tick) {
  auto& task_ids = c.tasks.ints("task_id");
  auto& displacements = c.tasks.doubles("displacement");
  auto& refined = c.tasks.ints("refined");
  auto& stiffness = c.tasks.doubles(layout::kTargetStiffness);
  constexpr std::array<std::string_view, 4> kCopied{"config_id", "muscle_model", "level_id", layout::kTargetJoint};
  std::array<std::vector<std::string>*, kCopied.size()> to{};
  std::array<const std::vector<std::string>*, kCopied.size()> from{};
  for (std::size_t k = 0; k < kCopied.size(); ++k) {
    to[k] = &c.tasks.strings(kCopied[k]);
    from[k] = &c.configs.strings(kCopied[k]);
  }
  const auto& config_stiffness = c.configs.doubles(layout::kTargetStiffness);
  const std::string* last_config = nullptr;
  std::size_t config = 0;
  for (std::size_t r = 0; r < study.tasks.size(); ++r) {
    tick_every(r, tick);
    const TaskDefinition& task = study.tasks[r];
    if (!std::isfinite(task.displacement_m))
      throw InputError({path, 0, "tasks.displacement"}, fmt::format("task {}: the displacement must be finite", task.task_id));
    if (!last_config || task.config_id != *last_config) config = row_of(c.config_rows, task.config_id, path, "configuration");
    last_config = &task.config_id;
    task_ids[r] = task.task_id;
    displacements[r] = task.displacement_m;
    refined[r] = task.refined;
    for (std::size_t k = 0; k < kCopied.size(); ++k) (*to[k])[r] = (*from[k])[config];
    stiffness[r] = config_stiffness[config];
  }
}

}  // namespace

StoreContents contents_for(const StudyDefinition& study, const std::string& path, const std::function<void()>& tick) {
  require_valid_layout(study, path);
  StoreContents c;
  c.provenance = study.provenance;
  c.metadata.format_version = layout::kFormatVersion;
  c.metadata.tool_version = study.provenance.tool_version;
  c.configs = layout::make_table(layout::configs(), study.configs.size());
  c.levels = layout::make_table(layout::levels(), study.levels.size());
  c.tasks = pending_tasks(study.tasks.size(), tick);
  c.overall = layout::make_table(layout::overall(), study.configs.size());
  fill_levels(c.levels, study, path);
  c.level_rows = unique_index(c.levels.strings("level_id"), path, "level");
  fill_configs(c, study, path);
  fill_swept_columns(c, study, path);
  c.config_rows = unique_index(c.configs.strings("config_id"), path, "configuration");
  fill_tasks(c, study, path, tick);
  c.index_rows(path, tick);
  c.muscle_names = study.muscle_names;
  unique_index(c.muscle_names, path, "muscle");
  c.activations.assign(study.levels.size() * study.muscle_names.size(), kNotANumber);
  c.tendon_forces = c.activations;
  c.has_excursions = true;
  c.coordinate_names = study.coordinate_names;  // excursions stay empty: every value NaN
  c.has_level_diagnostics = true;
  for (const layout::LevelDiagnosticMatrix& m : layout::level_diagnostic_matrices())
    c.level_diagnostics.emplace_back(study.levels.size() * c.diagnostic_columns(m), kNotANumber);
  c.muscle_groups = ordered_groups(study, path);
  c.keep_trajectories = study.keep_trajectories;
  if (c.keep_trajectories) c.trajectory_layout = study.trajectory_layout;
  c.next_sample_row = 0;
  if (!study.postures.empty()) {
    if (study.postures.size() != study.configs.size())
      throw std::invalid_argument(fmt::format("{} postures for {} configurations", study.postures.size(), study.configs.size()));
    for (const ConfigPosture& p : study.postures)
      if (p.q.size() != study.coordinate_names.size() || p.specified_q.size() != study.coordinate_names.size() ||
          p.units != study.postures.front().units || p.units.size() != study.coordinate_names.size())
        throw std::invalid_argument(fmt::format("a posture has {} and {} values and {} units for {} coordinates (units alike in all)",
                                                p.specified_q.size(), p.q.size(), p.units.size(), study.coordinate_names.size()));
    c.postures = study.postures;
  }
  return c;
}

namespace {

// Metric columns, one per descriptor: numbers in Float64 columns, integers and flags in Int64 (0/1) ones, texts in String ones.
template <typename Metrics>
void put_metrics(Table& t, std::size_t row, std::span<const metrics::Descriptor<Metrics>> table, const Metrics& m) {
  for (const metrics::Descriptor<Metrics>& d : table) {
    if (d.is_real()) t.doubles(d.name)[row] = d.number(m);
    else if (d.is_text()) t.strings(d.name)[row] = d.text(m);
    else t.ints(d.name)[row] = d.integer(m);
  }
}

template <typename Metrics>
void get_metrics(const Table& t, std::size_t row, std::span<const metrics::Descriptor<Metrics>> table, Metrics& m) {
  for (const metrics::Descriptor<Metrics>& d : table) {
    if (d.is_real()) d.set_number(m, t.doubles(d.name)[row]);
    else if (d.is_text()) d.set_text(m, t.strings(d.name)[row]);
    else d.set_integer(m, t.ints(d.name)[row]);
  }
}

}  // namespace

void put_level_result(Table& t, std::size_t row, const LevelResult& r) {
  t.strings("opt_status")[row] = r.opt_status;
  t.strings("solver_path")[row] = r.solver_path;
  put_metrics<optimize::LevelMetrics>(t, row, optimize::level_metric_descriptors(), r);
  t.doubles("opt_wall_time")[row] = r.wall_time_s;
  t.strings("error")[row] = r.error;
}

void put_task_result(Table& t, std::size_t row, const TaskResult& r) {
  put_metrics<simulate::TaskMetrics>(t, row, simulate::task_metric_descriptors(), r);
  t.doubles("sim_wall_time")[row] = r.wall_time_s;
  t.ints("integrator_steps")[row] = r.integrator_steps;
  t.strings("error")[row] = r.error;
}

namespace {

CommitState commit_state(const Table& t, std::size_t row) {
  return {parse_status(t.strings("status")[row]), t.ints("commit_count")[row]};
}

std::vector<double> matrix_row(const std::vector<double>& matrix, std::size_t row, std::size_t columns) {
  if (matrix.empty()) return std::vector<double>(columns, kNotANumber);  // no row holds values yet
  auto start = matrix.begin() + static_cast<std::ptrdiff_t>(row * columns);
  return {start, start + static_cast<std::ptrdiff_t>(columns)};
}

}  // namespace

LevelRecord level_record(const StoreContents& c, std::size_t row) {
  const Table& t = c.levels;
  LevelRecord record;
  record.definition = {t.strings("level_id")[row], t.ints("is_base")[row] != 0, t.doubles(layout::kTargetStiffness)[row],
                       t.strings(layout::kTargetJoint)[row]};
  for (std::size_t j = 0; j < layout::kJointTargetStiffness.size(); ++j)
    record.definition.joint_targets_Nm_per_rad[j] = t.doubles(layout::kJointTargetStiffness[j])[row];
  record.state = commit_state(t, row);
  LevelResult& r = record.result;
  r.level_id = record.definition.level_id;
  r.ok = record.state.status == RowStatus::Done;
  r.opt_status = t.strings("opt_status")[row];
  r.solver_path = t.strings("solver_path")[row];
  r.error = t.strings("error")[row];
  get_metrics<optimize::LevelMetrics>(t, row, optimize::level_metric_descriptors(), r);
  r.activations = matrix_row(c.activations, row, c.muscle_names.size());
  r.tendon_forces_N = matrix_row(c.tendon_forces, row, c.muscle_names.size());
  if (c.has_level_diagnostics) {
    std::span<const layout::LevelDiagnosticMatrix> matrices = layout::level_diagnostic_matrices();
    for (std::size_t k = 0; k < matrices.size(); ++k)
      r.detail.*matrices[k].values = matrix_row(c.level_diagnostics[k], row, c.diagnostic_columns(matrices[k]));
  }
  r.wall_time_s = t.doubles("opt_wall_time")[row];
  return record;
}

TaskRecord task_record(const StoreContents& c, std::size_t row) {
  const Table& t = c.tasks;
  TaskRecord record;
  record.definition = {t.ints("task_id")[row], t.strings("config_id")[row], t.doubles("displacement")[row], t.ints("refined")[row] != 0};
  record.state = commit_state(t, row);
  TaskResult& r = record.result;
  r.task_id = record.definition.task_id;
  r.ok = record.state.status == RowStatus::Done;
  r.error = t.strings("error")[row];
  get_metrics<simulate::TaskMetrics>(t, row, simulate::task_metric_descriptors(), r);
  r.wall_time_s = t.doubles("sim_wall_time")[row];
  r.integrator_steps = t.ints("integrator_steps")[row];
  if (c.has_excursions) {
    r.coordinate_excursion = matrix_row(c.excursions, row, c.coordinate_names.size());
    r.coordinate_excursion_time_s = matrix_row(c.excursion_times, row, c.coordinate_names.size());
  }
  return record;
}

namespace {

// Every task of the configuration, or none while one is not done.
std::vector<std::size_t> done_rows(const StoreContents& c, std::size_t config_row) {
  std::vector<std::size_t> rows = c.task_rows_of_config[config_row];
  for (std::size_t row : rows)
    if (c.task_status(row) != RowStatus::Done) return {};
  const auto& displacement = c.tasks.doubles("displacement");
  std::sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) { return displacement[a] < displacement[b]; });
  return rows;
}

bool refined(const StoreContents& c, std::size_t row) { return c.tasks.ints("refined")[row] != 0; }

// The grid OS is over the user's displacements only, as without refinement.
OverallStability overall_of(const StoreContents& c, const std::vector<std::size_t>& rows) {
  std::vector<double> d, s;
  for (std::size_t row : rows) {
    if (refined(c, row)) continue;
    d.push_back(c.tasks.doubles("displacement")[row]);
    s.push_back(c.tasks.doubles("stability_index")[row]);
  }
  if (d.empty()) return {};
  return overall_stability(d, s);
}

refine::Assessment refined_of(const StoreContents& c, const std::vector<std::size_t>& rows) {
  std::vector<refine::Sample> samples;
  for (std::size_t row : rows)
    samples.push_back({c.tasks.doubles("displacement")[row], c.tasks.doubles("stability_index")[row], c.tasks.doubles("time_to_fall")[row],
                       c.tasks.ints("fell")[row] != 0});
  return refine::assess(samples);
}

// Assigns and reports whether the stored bits changed (NaN equals NaN).
bool assign_bits(double& stored, double value) {
  bool changed = std::bit_cast<std::uint64_t>(stored) != std::bit_cast<std::uint64_t>(value);
  stored = value;
  return changed;
}

}  // namespace

std::vector<std::size_t> refresh_overall(StoreContents& c, const std::vector<std::size_t>& config_rows) {
  auto present = [&](std::string_view column) {
    return std::find(c.absent_overall_columns.begin(), c.absent_overall_columns.end(), column) == c.absent_overall_columns.end();
  };
  std::vector<std::size_t> changed;
  for (std::size_t row : config_rows) {
    std::vector<std::size_t> tasks = done_rows(c, row);
    OverallStability o = overall_of(c, tasks);
    refine::Assessment r = refined_of(c, tasks);
    std::int64_t added = 0, nonzero = 0;
    for (std::size_t task : c.task_rows_of_config[row]) {
      added += refined(c, task) ? 1 : 0;
      nonzero += !refined(c, task) && c.task_status(task) == RowStatus::Done && c.tasks.doubles("stability_index")[task] > 0 ? 1 : 0;
    }
    bool differs = false;
    auto put = [&](std::string_view column, double value) {
      if (present(column)) differs |= assign_bits(c.overall.doubles(column)[row], value);
    };
    auto count = [&](std::string_view column, std::int64_t value) {
      if (!present(column) || c.overall.ints(column)[row] == value) return;
      c.overall.ints(column)[row] = value;
      differs = true;
    };
    put("overall_stability", o.area_m);
    put("overall_stability_forward", o.forward_m);
    put("overall_stability_backward", o.backward_m);
    put("overall_stability_normalized", o.normalized);
    put("standing_margin_forward_m", r.forward.standing.value_m);
    put("standing_margin_backward_m", r.backward.standing.value_m);
    put("fall_margin_forward_m", r.forward.fall.value_m);
    put("fall_margin_backward_m", r.backward.fall.value_m);
    put("overall_stability_refined", r.overall_m);
    put("standing_margin_forward_upper_m", r.forward.standing.upper_m);
    put("standing_margin_backward_upper_m", r.backward.standing.upper_m);
    put("fall_margin_forward_lower_m", r.forward.fall.lower_m);
    put("fall_margin_backward_lower_m", r.backward.fall.lower_m);
    put("overall_stability_refined_error_m", r.error_estimate_m);
    count("refinement_simulations", added);
    count("nonzero_grid_points", nonzero);
    if (differs) changed.push_back(row);
  }
  return changed;
}

std::vector<std::size_t> all_rows(std::size_t count) {
  std::vector<std::size_t> rows(count);
  for (std::size_t i = 0; i < count; ++i) rows[i] = i;
  return rows;
}

}  // namespace stancesweep::results
