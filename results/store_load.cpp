// Reading a store back, checking every dataset against the layout on the way.
#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "core/common/input_error.h"
#include "results/h5/error.h"
#include "results/h5/io.h"
#include "results/store_io.h"

namespace stancesweep::results {

namespace {

[[noreturn]] void reject(const std::string& path, const std::string& object, const std::string& problem) {
  throw InputError({path, 0, object}, problem);
}

long long require_store_format(StoreFile& file) {
  std::optional<std::string> format = h5::read_text_attribute(file.root(), layout::kFormatAttribute);
  if (!format)
    throw InputError({file.path(), 0, {}}, fmt::format("is an HDF5 file but not a StanceSweep results store (the root group has no "
                                                "'{}' attribute)", layout::kFormatAttribute));
  if (*format != layout::kFormatName)
    reject(file.path(), fmt::format("/@{}", layout::kFormatAttribute),
           fmt::format("is '{}', expected '{}': not a StanceSweep results store", *format, layout::kFormatName));
  std::optional<long long> version = h5::read_int_attribute(file.root(), layout::kFormatVersionAttribute);
  if (!version) reject(file.path(), fmt::format("/@{}", layout::kFormatVersionAttribute), "missing");
  if (*version < layout::kOldestFormatVersion || *version > layout::kFormatVersion)
    reject(file.path(), fmt::format("/@{}", layout::kFormatVersionAttribute),
           fmt::format("format version {} is not supported: this stancesweep reads versions {} to {}{}", *version,
                       layout::kOldestFormatVersion, layout::kFormatVersion,
                       *version > layout::kFormatVersion ? " (the store was written by a newer stancesweep)" : ""));
  return *version;
}

std::string required_text_attribute(StoreFile& file, hid_t object, const std::string& object_path, const char* name) {
  std::optional<std::string> value = h5::read_text_attribute(object, name);
  if (!value) reject(file.path(), fmt::format("{}@{}", object_path, name), "missing attribute");
  return *value;
}

std::string describe(const h5::Dims& dims) {
  if (dims.empty()) return "a scalar";
  std::vector<std::string> sizes;
  for (hsize_t d : dims) sizes.push_back(std::to_string(d));
  return "shape " + join(sizes, " x ");
}

H5T_class_t type_class_of(ColumnKind kind) {
  switch (kind) {
    case ColumnKind::Float64: return H5T_FLOAT;
    case ColumnKind::Int64:
    case ColumnKind::Bool: return H5T_INTEGER;
    case ColumnKind::String: return H5T_STRING;
  }
  return H5T_NO_CLASS;
}

// Whether a dataset's chunks may be partly unallocated: from format 4 the
// tasks' result columns and the coordinate excursions are allocated chunk by
// chunk as commits write them (store_create.cpp), so they hold at most the
// bytes of their shape. Everything else, and every dataset of older formats,
// is written in full.
enum class Allocation { Full, ByCommits };

// Opens `name` and checks its shape, its type class and that its stored bytes
// match its shape (so a damaged header cannot make us allocate wildly; a
// compressed dataset's bytes, or those of a dataset allocated by commits, are
// only known to lie within its shape and the file). The row count is checked
// on the row key, which is written in full.
hid_t checked_dataset(StoreFile& file, const std::string& name, const h5::Dims& shape, H5T_class_t type_class,
                      Allocation allocation = Allocation::Full) {
  std::string object = "/" + name;
  if (!h5::has_object(file.root(), name)) reject(file.path(), object, "missing dataset");
  hid_t dataset = file.dataset(name);
  h5::Dims dims = h5::dataset_dims(dataset);
  if (dims != shape) reject(file.path(), object, fmt::format("expected {}, found {}", describe(shape), describe(dims)));
  if (h5::dataset_type_class(dataset) != type_class || (type_class == H5T_STRING && h5::dataset_is_variable_string(dataset)))
    reject(file.path(), object, "has the wrong element type");
  hsize_t file_bytes = 0;
  H5Fget_filesize(file.root(), &file_bytes);
  h5::StorageInfo storage = h5::storage_info(dataset);
  hsize_t expected = h5::expected_storage_bytes(dataset, storage);
  hsize_t stored = h5::dataset_storage_bytes(dataset);
  bool exact = !storage.compressed && allocation == Allocation::Full;
  if ((exact && stored != expected) || (allocation == Allocation::ByCommits && stored > expected) || stored > file_bytes)
    reject(file.path(), object, fmt::format("holds {} bytes where its shape needs {}: the file is damaged", stored, expected));
  return dataset;
}

void read_column(StoreFile& file, const std::string& name, Column& column, Allocation allocation = Allocation::Full) {
  hid_t dataset = checked_dataset(file, name, {column.size()}, type_class_of(column.kind), allocation);
  if (auto* v = std::get_if<std::vector<double>>(&column.values)) {
    h5::read_whole(dataset, H5T_NATIVE_DOUBLE, v->data());
  } else if (auto* v = std::get_if<std::vector<std::int64_t>>(&column.values)) {
    h5::read_whole(dataset, H5T_NATIVE_INT64, v->data());
    if (column.kind == ColumnKind::Bool)
      for (std::int64_t b : *v)
        if (b != 0 && b != 1) reject(file.path(), "/" + name, fmt::format("holds {}, expected 0 or 1", b));
  } else {
    std::get<std::vector<std::string>>(column.values) = h5::read_strings(dataset);
  }
}

h5::Dims existing_dims(StoreFile& file, const std::string& name) {
  if (!h5::has_object(file.root(), name)) reject(file.path(), "/" + name, "missing dataset");
  return h5::dataset_dims(file.dataset(name));
}

std::size_t length_of_list(StoreFile& file, const std::string& name) {
  h5::Dims dims = existing_dims(file, name);
  if (dims.size() != 1) reject(file.path(), "/" + name, fmt::format("expected a 1-D dataset, found {}", describe(dims)));
  return dims[0];
}

// Checked before any column is allocated, so the row count is backed by bytes in the file.
std::size_t row_count(StoreFile& file, const layout::TableSpec& spec) {
  std::string name = fmt::format("{}/{}", spec.name, spec.row_key);
  std::size_t rows = length_of_list(file, name);
  checked_dataset(file, name, {rows}, type_class_of(layout::column_spec(spec, spec.row_key).kind));
  return rows;
}

Allocation allocation_by_commits(long long format_version) {
  return format_version >= 4 ? Allocation::ByCommits : Allocation::Full;
}

Table read_table(StoreFile& file, const layout::TableSpec& spec, std::size_t rows, long long format_version) {
  Table table = layout::make_table(spec, rows);
  for (const std::string& name : table.column_names()) {
    const layout::ColumnSpec& column = layout::column_spec(spec, name);
    bool by_commits = &spec == &layout::tasks() && column.role == layout::ColumnRole::Result;
    Allocation allocation = by_commits ? allocation_by_commits(format_version) : Allocation::Full;
    std::string path = fmt::format("{}/{}", spec.name, name);
    if (name == layout::kTargetStiffness && !h5::has_object(file.root(), path))
      path = fmt::format("{}/{}", spec.name, layout::kTargetStiffnessV1);  // a format-1 store
    if (column.optional && !h5::has_object(file.root(), path)) continue;  // keeps its fill
    read_column(file, path, table.column(name), allocation);
  }
  return table;
}

void require_statuses(const std::string& path, const Table& table) {
  const auto& statuses = table.strings("status");
  for (std::size_t row = 0; row < statuses.size(); ++row) {
    try {
      parse_status(statuses[row]);
    } catch (const std::invalid_argument& e) {
      reject(path, fmt::format("/{}/status", table.name()), fmt::format("row {}: {}", row, e.what()));
    }
  }
}

// The swept keys' columns (layout.h, kSweptKeysAttribute); a store written before them has none.
void read_swept_columns(StoreFile& file, StoreContents& c) {
  h5::Handle group = h5::open_group(file.root(), std::string(layout::configs().name));
  std::optional<std::string> listed = h5::read_text_attribute(group.get(), layout::kSweptKeysAttribute);
  if (!listed || listed->empty()) return;
  for (std::size_t begin = 0; begin <= listed->size();) {
    std::size_t end = std::min(listed->find('\n', begin), listed->size());
    std::string key = listed->substr(begin, end - begin);
    begin = end + 1;
    std::string path = fmt::format("{}/{}", layout::configs().name, key);
    if (key.empty() || c.configs.find(key) || std::find(c.swept_keys.begin(), c.swept_keys.end(), key) != c.swept_keys.end())
      reject(file.path(), fmt::format("/{}", layout::configs().name), fmt::format("swept_keys lists '{}' where a new column name belongs", key));
    if (!h5::has_object(file.root(), path)) reject(file.path(), "/" + path, "missing dataset (listed in swept_keys)");
    ColumnKind kind = h5::dataset_type_class(file.dataset(path)) == H5T_FLOAT ? ColumnKind::Float64 : ColumnKind::String;
    read_column(file, path, c.configs.add_column(key, kind, c.configs.rows()));
    c.swept_keys.push_back(std::move(key));
  }
}

void read_tables(StoreFile& file, StoreContents& c) {
  const long long version = c.metadata.format_version;
  std::size_t configs = row_count(file, layout::configs());
  c.configs = read_table(file, layout::configs(), configs, version);
  read_swept_columns(file, c);
  c.levels = read_table(file, layout::levels(), row_count(file, layout::levels()), version);
  c.tasks = read_table(file, layout::tasks(), row_count(file, layout::tasks()), version);
  c.overall = read_table(file, layout::overall(), configs, version);
  for (const layout::ColumnSpec& column : layout::overall().columns)
    if (column.optional && !h5::has_object(file.root(), fmt::format("{}/{}", layout::overall().name, column.name)))
      c.absent_overall_columns.emplace_back(column.name);
  require_statuses(file.path(), c.levels);
  require_statuses(file.path(), c.tasks);
  c.index_rows(file.path());
}

std::vector<std::string> read_names(StoreFile& file, const std::string& name, std::size_t count) {
  return h5::read_strings(checked_dataset(file, name, {count}, H5T_STRING));
}

std::vector<std::string> read_name_list(StoreFile& file, const std::string& name) {
  return read_names(file, name, length_of_list(file, name));
}

// A one-element dataset; format version 1 stores hold a scalar.
std::string read_text(StoreFile& file, const std::string& name) {
  h5::Dims shape = existing_dims(file, name).empty() ? h5::Dims{} : h5::Dims{1};
  hid_t dataset = checked_dataset(file, name, shape, H5T_STRING);
  return h5::read_strings(dataset).at(0);
}

void read_study(StoreFile& file, StoreContents& c) {
  c.metadata.tool_version = required_text_attribute(file, file.root(), "/", layout::kToolVersionAttribute);
  c.metadata.created_utc = required_text_attribute(file, file.root(), "/", layout::kCreatedAttribute);
  std::string study_path = layout::kStudyGroup;
  if (!h5::has_object(file.root(), study_path)) reject(file.path(), "/" + study_path, "missing group");
  h5::Handle study = h5::open_group(file.root(), study_path);
  Provenance& p = c.provenance;
  p.tool_version = c.metadata.tool_version;
  p.spec_file = required_text_attribute(file, study.get(), "/study", layout::kSpecFileAttribute);
  p.spec_sha256 = required_text_attribute(file, study.get(), "/study", layout::kSpecSha256Attribute);
  p.model_file = required_text_attribute(file, study.get(), "/study", layout::kModelFileAttribute);
  p.model_sha256 = required_text_attribute(file, study.get(), "/study", layout::kModelSha256Attribute);
  p.spec_text = read_text(file, study_path + "/" + layout::kSpecText);
  p.effective_toml = read_text(file, study_path + "/" + layout::kEffectiveToml);
  p.overrides = read_name_list(file, study_path + "/" + layout::kOverrides);
  c.metadata.updated_utc = read_text(file, study_path + "/" + layout::kUpdated);
  std::string summary = study_path + "/" + layout::kSummary;
  if (h5::has_object(file.root(), summary)) {
    c.summary.assign(7, 0);
    h5::read_whole(checked_dataset(file, summary, {7}, H5T_INTEGER), H5T_NATIVE_INT64, c.summary.data());
  }
}

void read_matrix(StoreFile& file, const std::string& name, std::size_t rows, std::size_t columns, std::vector<double>& out,
                 Allocation allocation = Allocation::Full) {
  hid_t dataset = checked_dataset(file, name, {rows, columns}, H5T_FLOAT, allocation);
  // Not a chunk written yet: every value is the fill (NaN), which an empty matrix means (StoreContents).
  if (allocation == Allocation::ByCommits && h5::dataset_storage_bytes(dataset) == 0) {
    out.clear();
    return;
  }
  out.assign(rows * columns, kNotANumber);
  h5::read_whole(dataset, H5T_NATIVE_DOUBLE, out.data());
}

void read_activations(StoreFile& file, StoreContents& c) {
  std::string group = layout::kActivationsGroup;
  std::vector<std::string> level_ids = read_names(file, group + "/" + layout::kLevelId, c.levels.rows());
  if (level_ids != c.levels.strings("level_id"))
    reject(file.path(), "/" + group + "/" + layout::kLevelId, "does not list the levels of /levels in the same order");
  c.muscle_names = read_name_list(file, group + "/" + layout::kMuscleNames);
  read_matrix(file, group + "/" + layout::kActivation, c.levels.rows(), c.muscle_names.size(), c.activations);
  read_matrix(file, group + "/" + layout::kTendonForce, c.levels.rows(), c.muscle_names.size(), c.tendon_forces);
}

// Absent from stores written before it: their tasks read as having no per-coordinate values.
void read_excursions(StoreFile& file, StoreContents& c) {
  std::string group = layout::kExcursionsGroup;
  c.has_excursions = h5::has_object(file.root(), group);
  if (!c.has_excursions) return;
  c.coordinate_names = read_name_list(file, group + "/" + layout::kCoordinateNames);
  Allocation allocation = allocation_by_commits(c.metadata.format_version);
  read_matrix(file, group + "/" + layout::kExcursion, c.tasks.rows(), c.coordinate_names.size(), c.excursions, allocation);
  read_matrix(file, group + "/" + layout::kExcursionTime, c.tasks.rows(), c.coordinate_names.size(), c.excursion_times, allocation);
}

// Absent from stores written before it: their levels read as having no diagnostics.
void read_level_diagnostics(StoreFile& file, StoreContents& c) {
  const std::string group = layout::kLevelDiagnosticsGroup;
  c.has_level_diagnostics = h5::has_object(file.root(), group);
  if (!c.has_level_diagnostics) return;
  if (!c.has_excursions) reject(file.path(), "/" + group, "needs /coordinate_excursions/coordinate_names for its columns");
  for (const layout::LevelDiagnosticMatrix& m : layout::level_diagnostic_matrices())
    read_matrix(file, group + "/" + std::string(m.name), c.levels.rows(), c.diagnostic_columns(m), c.level_diagnostics.emplace_back());
}

// Absent from stores written before it: the report then says how it finds the groups (docs/report.md).
void read_muscle_groups(StoreFile& file, StoreContents& c) {
  const std::string group = layout::kMuscleGroupsGroup;
  if (!h5::has_object(file.root(), group)) return;
  MuscleGroupsDefinition& g = c.muscle_groups;
  g.group_names = read_name_list(file, group + "/" + layout::kGroupNames);
  g.level_ids = read_names(file, group + "/" + layout::kLevelId, c.levels.rows());
  if (g.level_ids != c.levels.strings("level_id"))
    reject(file.path(), "/" + group + "/" + layout::kLevelId, "does not list the levels of /levels in the same order");
  g.membership.assign(c.levels.rows() * g.group_names.size() * c.muscle_names.size(), 0);
  h5::read_whole(checked_dataset(file, group + "/" + layout::kMembership, {c.levels.rows(), g.group_names.size(), c.muscle_names.size()},
                                 H5T_INTEGER),
                 H5T_NATIVE_UINT8, g.membership.data());
  read_matrix(file, group + "/" + layout::kGroupPosture, c.levels.rows(), c.coordinate_names.size(), g.posture_q);
  h5::read_whole(checked_dataset(file, group + "/" + layout::kMinMomentArm, {1}, H5T_FLOAT), H5T_NATIVE_DOUBLE, &g.min_moment_arm_m);
  if (g.group_names.empty()) reject(file.path(), "/" + group + "/" + layout::kGroupNames, "lists no group");
}

// Absent from stores written before it (and from studies without postures).
void read_posture(StoreFile& file, StoreContents& c) {
  const std::string group = layout::kPostureGroup;
  if (!h5::has_object(file.root(), group)) return;
  const std::vector<std::string> coordinates = read_name_list(file, group + "/" + layout::kCoordinateNames);
  if (c.has_excursions && coordinates != c.coordinate_names)
    reject(file.path(), "/" + group, "its coordinate names differ from /coordinate_excursions/coordinate_names");
  const std::size_t rows = c.configs.rows(), columns = coordinates.size();
  if (read_names(file, group + "/" + layout::kPostureConfigId, rows) != c.configs.strings("config_id"))
    reject(file.path(), "/" + group + "/" + layout::kPostureConfigId, "must list the configurations of /configs, in order");
  std::vector<double> specified, standing, objective_specified(rows), objective(rows);
  read_matrix(file, group + "/" + layout::kPostureSpecified, rows, columns, specified);
  read_matrix(file, group + "/" + layout::kPostureStanding, rows, columns, standing);
  h5::read_whole(checked_dataset(file, group + "/" + layout::kPostureObjectiveSpecified, {rows}, H5T_FLOAT), H5T_NATIVE_DOUBLE,
                 objective_specified.data());
  h5::read_whole(checked_dataset(file, group + "/" + layout::kPostureObjective, {rows}, H5T_FLOAT), H5T_NATIVE_DOUBLE, objective.data());
  std::vector<std::uint8_t> optimised(rows);
  h5::read_whole(checked_dataset(file, group + "/" + layout::kPostureOptimised, {rows}, H5T_INTEGER), H5T_NATIVE_UINT8, optimised.data());
  const std::vector<std::string> notes = read_names(file, group + "/" + layout::kPostureNote, rows);
  const std::vector<std::string> units = read_names(file, group + "/" + layout::kPostureUnits, columns);
  for (std::size_t r = 0; r < rows; ++r) {
    ConfigPosture p;
    p.specified_q.assign(specified.begin() + std::ptrdiff_t(r * columns), specified.begin() + std::ptrdiff_t((r + 1) * columns));
    p.q.assign(standing.begin() + std::ptrdiff_t(r * columns), standing.begin() + std::ptrdiff_t((r + 1) * columns));
    p.units = units;
    p.optimised = optimised[r] != 0;
    p.objective_specified_Nm2 = objective_specified[r];
    p.objective_Nm2 = objective[r];
    p.note = notes[r];
    c.postures.push_back(std::move(p));
  }
}

// The layout is read from the datasets' shapes (and, for the samples table, the
// group's max_samples), then every dataset is checked against it. A 2-D time
// (tasks x samples) is the slots of format 3 and before; a 1-D one the samples table.
void read_trajectory_layout(StoreFile& file, StoreContents& c) {
  std::string group = layout::kTrajectoriesGroup;
  c.keep_trajectories = h5::has_object(file.root(), group);
  if (!c.keep_trajectories) return;
  simulate::TrajectoryLayout& t = c.trajectory_layout;
  t.coordinate_names = read_name_list(file, group + "/" + layout::kCoordinateNames);
  t.muscle_forces = h5::has_object(file.root(), group + "/muscle_force");
  if (t.muscle_forces) t.muscle_names = read_name_list(file, group + "/" + layout::kMuscleNames);
  h5::Dims time_dims = existing_dims(file, group + "/time");
  h5::Dims bos_dims = existing_dims(file, group + "/bos");
  std::size_t tasks = c.tasks.rows();
  c.trajectory_slots = time_dims.size() == 2;
  if (c.trajectory_slots) {
    if (bos_dims.size() != 4) reject(file.path(), "/" + group, "time must be tasks x samples and bos tasks x samples x vertices x 2");
    t.max_samples = static_cast<int>(time_dims[1]);
    t.max_bos_vertices = static_cast<int>(bos_dims[2]);
    checked_dataset(file, group + "/" + layout::kSampleCount, {tasks}, H5T_INTEGER);
    checked_dataset(file, group + "/" + layout::kBosVertices, trajectory_shape(tasks, t.max_samples, {}), H5T_INTEGER);
    for (const layout::TrajectoryField& f : layout::trajectory_fields(t))
      checked_dataset(file, group + "/" + std::string(f.name), trajectory_shape(tasks, t.max_samples, f.per_sample), H5T_FLOAT);
    return;
  }
  if (time_dims.size() != 1 || bos_dims.size() != 3)
    reject(file.path(), "/" + group, "time must be samples, or tasks x samples; bos samples x vertices x 2, or tasks x samples x vertices x 2");
  h5::Handle trajectories = h5::open_group(file.root(), group);
  std::optional<long long> max_samples = h5::read_int_attribute(trajectories.get(), layout::kMaxSamplesAttribute);
  if (!max_samples || *max_samples < 1 || *max_samples > (1LL << 30))
    reject(file.path(), fmt::format("/{}@{}", group, layout::kMaxSamplesAttribute), "missing, or not a positive number of samples");
  t.max_samples = static_cast<int>(*max_samples);
  t.max_bos_vertices = static_cast<int>(bos_dims[1]);
  checked_dataset(file, group + "/" + layout::kSampleCount, {tasks}, H5T_INTEGER);
  checked_dataset(file, group + "/" + layout::kSampleOffset, {tasks}, H5T_INTEGER);
  // The sample datasets' lengths may differ: a writer killed while appending
  // leaves some longer than others, beyond every committed task's samples.
  auto check_samples = [&](const std::string& name, const std::vector<std::size_t>& per_sample, H5T_class_t type_class) {
    h5::Dims shape = existing_dims(file, group + "/" + name);
    h5::Dims expected{shape.empty() ? 0 : shape[0]};
    expected.insert(expected.end(), per_sample.begin(), per_sample.end());
    checked_dataset(file, group + "/" + name, expected, type_class);
  };
  check_samples(layout::kBosVertices, {}, H5T_INTEGER);
  for (const layout::TrajectoryField& f : layout::trajectory_fields(t)) check_samples(std::string(f.name), f.per_sample, H5T_FLOAT);
}

}  // namespace

StoreContents load_header(StoreFile& file) {
  try {
    StoreContents c;
    c.metadata.format_version = require_store_format(file);
    read_study(file, c);
    return c;
  } catch (const h5::Error& e) {
    throw InputError({file.path(), 0, {}}, fmt::format("the store is damaged: {}", e.what()));
  }
}

StoreContents load_contents(StoreFile& file) {
  try {
    StoreContents c;
    c.metadata.format_version = require_store_format(file);
    read_study(file, c);
    read_tables(file, c);
    read_activations(file, c);
    read_excursions(file, c);
    read_level_diagnostics(file, c);
    read_muscle_groups(file, c);
    read_posture(file, c);
    read_trajectory_layout(file, c);
    return c;
  } catch (const h5::Error& e) {
    throw InputError({file.path(), 0, {}}, fmt::format("the store is damaged: {}", e.what()));
  }
}

}  // namespace stancesweep::results
