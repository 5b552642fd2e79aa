// A new store's structure: every group, dataset and attribute at its final size.
#include <fmt/chrono.h>
#include <fmt/format.h>

#include <chrono>
#include <cstring>

#include "results/h5/io.h"
#include "results/store_io.h"

namespace stancesweep::results {

std::string utc_now() {
  auto now = std::chrono::system_clock::now();
  auto milliseconds = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:03d}Z", std::chrono::floor<std::chrono::seconds>(now), milliseconds);
}

namespace {

using CreationProgress = std::function<void(std::uint64_t, std::uint64_t)>;

constexpr std::uint64_t kMetadataAllowanceBytes = 1 << 20;

h5::Handle file_type(ColumnKind kind, std::size_t string_bytes) {
  switch (kind) {
    case ColumnKind::Float64: return h5::own_datatype(H5Tcopy(H5T_IEEE_F64LE), "copying a type");
    case ColumnKind::Int64: return h5::own_datatype(H5Tcopy(H5T_STD_I64LE), "copying a type");
    case ColumnKind::Bool: return h5::own_datatype(H5Tcopy(H5T_STD_U8LE), "copying a type");
    case ColumnKind::String: return h5::string_type(string_bytes);
  }
  return {};
}

std::uint64_t bytes_per_value(const layout::ColumnSpec& c) {
  switch (c.kind) {
    case ColumnKind::Float64:
    case ColumnKind::Int64: return 8;
    case ColumnKind::Bool: return 1;
    case ColumnKind::String: return c.string_bytes;
  }
  return 0;
}

std::size_t longest(const std::vector<std::string>& names) {
  std::size_t width = 1;
  for (const auto& n : names) width = std::max(width, n.size());
  return width;
}

// A column's dataset, each chunk allocated when first written; its fill value
// is what a reader sees in a chunk never written. `string_bytes` is the width
// on disk of a String column.
h5::Handle create_column(hid_t group, const layout::ColumnSpec& spec, std::size_t rows, std::size_t string_bytes) {
  h5::Handle type = file_type(spec.kind, string_bytes);
  std::vector<char> fill(std::max<std::size_t>(bytes_per_value(spec), 8), '\0');
  if (spec.kind == ColumnKind::Float64) {
    double nan = kNotANumber;
    std::memcpy(fill.data(), &nan, sizeof nan);
  }
  if (!spec.string_fill.empty()) std::memcpy(fill.data(), spec.string_fill.data(), spec.string_fill.size());
  return h5::create_unfilled_dataset(group, std::string(spec.name), type.get(), {rows}, fill.data());
}

h5::Handle create_column(hid_t group, const layout::ColumnSpec& spec, std::size_t rows) {
  return create_column(group, spec, rows, spec.string_bytes);
}

// The tasks table's plan texts (configuration, level, muscle model, joint)
// repeat one value per configuration over millions of rows, so on disk each is
// as wide as its longest value, within the layout's width (the limit, checked
// when the plan is stored); readers take a text column's width from the file.
std::size_t task_text_bytes(const layout::ColumnSpec& spec, const Column& column) {
  if (spec.kind != ColumnKind::String || spec.role != layout::ColumnRole::Plan) return spec.string_bytes;
  std::size_t width = 1;
  for (const std::string& value : std::get<std::vector<std::string>>(column.values)) width = std::max(width, value.size());
  return std::min(width, spec.string_bytes);
}

// In a new store every row is pending, so the tasks table's result columns
// hold only their fill: they are not written at all, and each chunk is
// allocated by the first commit that writes one of its rows (a reader sees
// the fill value in a chunk never written). Writing them took most of a large
// store's creation. An extension writes its carried rows after the structure.
bool written_at_creation(const layout::TableSpec& spec, const layout::ColumnSpec& column) {
  return &spec != &layout::tasks() || column.role != layout::ColumnRole::Result;
}

void write_column_range(hid_t dataset, const Column& column, std::size_t first, std::size_t count) {
  if (const auto* v = std::get_if<std::vector<double>>(&column.values)) {
    h5::write_range(dataset, H5T_NATIVE_DOUBLE, first, count, v->data() + first);
  } else if (const auto* v = std::get_if<std::vector<std::int64_t>>(&column.values)) {
    h5::write_range(dataset, H5T_NATIVE_INT64, first, count, v->data() + first);
  } else {
    std::size_t width = h5::dataset_type_size(dataset);
    h5::Handle memory_type = h5::string_type(width);
    const auto& strings = std::get<std::vector<std::string>>(column.values);
    std::vector<char> packed = h5::pack_strings(std::span(strings).subspan(first, count), width);
    h5::write_range(dataset, memory_type.get(), first, count, packed.data());
  }
}

// Rows per write while a table is created: small enough that progress is
// reported and an interruption noticed well within a second.
constexpr std::size_t kCreationBlockRows = 1 << 16;

void create_name_list(hid_t group, const std::string& name, const std::vector<std::string>& names) {
  h5::Handle type = h5::string_type(longest(names));
  h5::Handle dataset = h5::create_dataset(group, name, type.get(), {names.size()}, nullptr);
  h5::write_strings(dataset.get(), names);
}

// Every row written once, plan values and pending fill alike (`table` holds
// both), block by block: no separate fill pass, and `progress` hears of each block.
void write_table(StoreFile& file, const layout::TableSpec& spec, const Table& table, const CreationProgress& progress) {
  h5::Handle group = h5::create_group(file.root(), std::string(spec.name));
  std::vector<h5::Handle> datasets;
  std::vector<const Column*> columns;
  const bool is_tasks = &spec == &layout::tasks();
  for (const layout::ColumnSpec& c : spec.columns) {
    const Column& column = table.column(c.name);
    std::size_t width = is_tasks ? task_text_bytes(c, column) : c.string_bytes;
    h5::Handle dataset = create_column(group.get(), c, table.rows(), width);
    if (!written_at_creation(spec, c)) continue;
    datasets.push_back(std::move(dataset));
    columns.push_back(&column);
  }
  const std::size_t rows = table.rows();
  if (progress) progress(0, rows);
  for (std::size_t first = 0; first < rows; first += kCreationBlockRows) {
    std::size_t count = std::min(kCreationBlockRows, rows - first);
    for (std::size_t c = 0; c < datasets.size(); ++c) write_column_range(datasets[c].get(), *columns[c], first, count);
    if (progress) progress(first + count, rows);
  }
}

// The swept keys' columns of /configs (layout.h, kSweptKeysAttribute), after the layout's.
void write_swept_columns(StoreFile& file, const StoreContents& c) {
  if (c.swept_keys.empty()) return;
  h5::Handle group = h5::open_group(file.root(), std::string(layout::configs().name));
  std::string listed;
  for (const std::string& key : c.swept_keys) {
    const Column& column = c.configs.column(key);
    layout::ColumnSpec spec{key, column.kind, layout::ColumnRole::Plan, layout::kSweptValueBytes};
    h5::Handle dataset = create_column(group.get(), spec, c.configs.rows());
    write_column_range(dataset.get(), column, 0, c.configs.rows());
    h5::write_text_attribute(dataset.get(), layout::kUnitsAttribute, "");
    h5::write_text_attribute(dataset.get(), layout::kDescriptionAttribute,
                             fmt::format("the configuration's value of the swept key {} (docs/specification.md, Axes)", key));
    listed += (listed.empty() ? "" : "\n") + key;
  }
  h5::write_text_attribute(group.get(), layout::kSweptKeysAttribute, listed);
}

void write_study(StoreFile& file, const StoreContents& c, const std::string& created_utc) {
  h5::write_text_attribute(file.root(), layout::kFormatAttribute, layout::kFormatName);
  h5::write_int_attribute(file.root(), layout::kFormatVersionAttribute, layout::kFormatVersion);
  h5::write_text_attribute(file.root(), layout::kToolVersionAttribute, c.provenance.tool_version);
  h5::write_text_attribute(file.root(), layout::kCreatedAttribute, created_utc);
  h5::Handle study = h5::create_group(file.root(), layout::kStudyGroup);
  const Provenance& p = c.provenance;
  h5::write_text_attribute(study.get(), layout::kSpecFileAttribute, p.spec_file);
  h5::write_text_attribute(study.get(), layout::kSpecSha256Attribute, p.spec_sha256);
  h5::write_text_attribute(study.get(), layout::kModelFileAttribute, p.model_file);
  h5::write_text_attribute(study.get(), layout::kModelSha256Attribute, p.model_sha256);
  h5::create_text_dataset(study.get(), layout::kSpecText, p.spec_text);
  h5::create_text_dataset(study.get(), layout::kEffectiveToml, p.effective_toml);
  create_name_list(study.get(), layout::kOverrides, p.overrides);
  h5::Handle timestamp = h5::string_type(layout::kTimestampBytes);
  std::vector<char> empty(layout::kTimestampBytes, '\0');
  h5::create_dataset(study.get(), layout::kUpdated, timestamp.get(), {1}, empty.data());
}

void write_activations(StoreFile& file, const StoreContents& c) {
  h5::Handle group = h5::create_group(file.root(), layout::kActivationsGroup);
  create_name_list(group.get(), layout::kLevelId, c.levels.strings("level_id"));
  create_name_list(group.get(), layout::kMuscleNames, c.muscle_names);
  double nan = kNotANumber;
  h5::Dims shape{c.levels.rows(), c.muscle_names.size()};
  for (const char* name : {layout::kActivation, layout::kTendonForce}) h5::create_dataset(group.get(), name, H5T_IEEE_F64LE, shape, &nan);
}

void write_excursions(StoreFile& file, const StoreContents& c) {
  h5::Handle group = h5::create_group(file.root(), layout::kExcursionsGroup);
  create_name_list(group.get(), layout::kCoordinateNames, c.coordinate_names);
  double nan = kNotANumber;
  h5::Dims shape{c.tasks.rows(), c.coordinate_names.size()};
  // Result data, like the tasks' result columns: not written here, each chunk
  // allocated by the first commit (or extension) that writes one of its rows.
  for (const char* name : {layout::kExcursion, layout::kExcursionTime})
    h5::create_unfilled_dataset(group.get(), name, H5T_IEEE_F64LE, shape, &nan);
}

void write_level_diagnostics(StoreFile& file, const StoreContents& c) {
  if (!c.has_level_diagnostics) return;
  h5::Handle group = h5::create_group(file.root(), layout::kLevelDiagnosticsGroup);
  double nan = kNotANumber;
  for (const layout::LevelDiagnosticMatrix& m : layout::level_diagnostic_matrices())
    h5::create_dataset(group.get(), std::string(m.name), H5T_IEEE_F64LE, {c.levels.rows(), c.diagnostic_columns(m)}, &nan);
}

// Units and a description on each annotated group and dataset. Every group is at
// the root; everything deeper is a dataset.
void write_annotations(StoreFile& file, const std::vector<layout::Annotation>& annotations) {
  for (const layout::Annotation& a : annotations) {
    h5::Handle object = a.path.find('/') == std::string::npos ? h5::open_group(file.root(), a.path) : h5::open_dataset(file.root(), a.path);
    h5::write_text_attribute(object.get(), layout::kUnitsAttribute, std::string(a.unit));
    h5::write_text_attribute(object.get(), layout::kDescriptionAttribute, std::string(a.description));
  }
}

// Written once, complete: the groups are part of what the study is.
void write_muscle_groups(StoreFile& file, const StoreContents& c) {
  const MuscleGroupsDefinition& g = c.muscle_groups;
  if (g.empty()) return;
  h5::Handle group = h5::create_group(file.root(), layout::kMuscleGroupsGroup);
  create_name_list(group.get(), layout::kGroupNames, g.group_names);
  create_name_list(group.get(), layout::kLevelId, g.level_ids);
  std::uint8_t outside = 0;
  h5::Handle membership = h5::create_dataset(group.get(), layout::kMembership, H5T_STD_U8LE,
                                             {g.level_ids.size(), g.group_names.size(), c.muscle_names.size()}, &outside);
  if (!g.membership.empty()) h5::write_whole(membership.get(), H5T_NATIVE_UINT8, g.membership.data());
  double nan = kNotANumber;
  h5::Handle posture = h5::create_dataset(group.get(), layout::kGroupPosture, H5T_IEEE_F64LE, {g.level_ids.size(), c.coordinate_names.size()}, &nan);
  if (!g.posture_q.empty()) h5::write_whole(posture.get(), H5T_NATIVE_DOUBLE, g.posture_q.data());
  h5::Handle arm = h5::create_dataset(group.get(), layout::kMinMomentArm, H5T_IEEE_F64LE, {1}, &nan);
  h5::write_whole(arm.get(), H5T_NATIVE_DOUBLE, &g.min_moment_arm_m);
  write_annotations(file, layout::muscle_group_annotations());
}

// Small and written once: the values go in at creation, with their annotations.
void write_posture(StoreFile& file, const StoreContents& c) {
  if (c.postures.empty()) return;
  h5::Handle group = h5::create_group(file.root(), layout::kPostureGroup);
  create_name_list(group.get(), layout::kPostureConfigId, c.configs.strings("config_id"));
  create_name_list(group.get(), layout::kCoordinateNames, c.coordinate_names);
  create_name_list(group.get(), layout::kPostureUnits, c.postures.front().units);
  const std::size_t rows = c.postures.size(), columns = c.coordinate_names.size();
  std::vector<double> specified, standing, difference, objective_specified, objective;
  std::vector<std::uint8_t> optimised;
  std::vector<std::string> notes;
  for (const ConfigPosture& p : c.postures) {
    for (std::size_t k = 0; k < columns; ++k) {
      specified.push_back(p.specified_q[k]);
      standing.push_back(p.q[k]);
      difference.push_back(p.q[k] - p.specified_q[k]);
    }
    optimised.push_back(p.optimised ? 1 : 0);
    objective_specified.push_back(p.objective_specified_Nm2);
    objective.push_back(p.objective_Nm2);
    notes.push_back(p.note);
  }
  double nan = kNotANumber;
  auto matrix = [&](const char* name, const std::vector<double>& values) {
    h5::Handle d = h5::create_dataset(group.get(), name, H5T_IEEE_F64LE, {rows, columns}, &nan);
    h5::write_whole(d.get(), H5T_NATIVE_DOUBLE, values.data());
  };
  matrix(layout::kPostureSpecified, specified);
  matrix(layout::kPostureStanding, standing);
  matrix(layout::kPostureDifference, difference);
  auto vector = [&](const char* name, const std::vector<double>& values) {
    h5::Handle d = h5::create_dataset(group.get(), name, H5T_IEEE_F64LE, {rows}, &nan);
    h5::write_whole(d.get(), H5T_NATIVE_DOUBLE, values.data());
  };
  vector(layout::kPostureObjectiveSpecified, objective_specified);
  vector(layout::kPostureObjective, objective);
  std::uint8_t no = 0;
  h5::Handle flags = h5::create_dataset(group.get(), layout::kPostureOptimised, H5T_STD_U8LE, {rows}, &no);
  h5::write_whole(flags.get(), H5T_NATIVE_UINT8, optimised.data());
  create_name_list(group.get(), layout::kPostureNote, notes);
  write_annotations(file, layout::posture_annotations());
}

// Per task its sample_count and sample_offset; the samples table starts with
// no rows, and each commit appends whole compressed chunks to it (layout.h).
void write_trajectory_structure(StoreFile& file, const StoreContents& c) {
  h5::Handle group = h5::create_group(file.root(), layout::kTrajectoriesGroup);
  const simulate::TrajectoryLayout& t = c.trajectory_layout;
  std::size_t tasks = c.tasks.rows();
  h5::write_int_attribute(group.get(), layout::kMaxSamplesAttribute, t.max_samples);
  create_name_list(group.get(), layout::kCoordinateNames, t.coordinate_names);
  if (t.muscle_forces) create_name_list(group.get(), layout::kMuscleNames, t.muscle_names);
  std::int64_t none = 0;
  std::int32_t no_vertices = 0;
  h5::create_dataset(group.get(), layout::kSampleCount, H5T_STD_I64LE, {tasks}, &none);
  h5::create_dataset(group.get(), layout::kSampleOffset, H5T_STD_I64LE, {tasks}, &none);
  h5::create_row_table(group.get(), layout::kBosVertices, H5T_STD_I32LE, {}, layout::kSampleChunkRows, &no_vertices);
  double nan = kNotANumber;
  for (const layout::TrajectoryField& f : layout::trajectory_fields(t))
    h5::create_row_table(group.get(), std::string(f.name), H5T_IEEE_F64LE, h5::Dims(f.per_sample.begin(), f.per_sample.end()),
                         layout::kSampleChunkRows, &nan);
}

// Units and a description on every group and dataset, so the file explains itself (h5dump -A, h5py .attrs, MATLAB h5readatt).
void annotate(StoreFile& file, const StoreContents& c) {
  write_annotations(file, layout::annotations(c.keep_trajectories, c.trajectory_layout));
}

}  // namespace

h5::Dims trajectory_shape(std::size_t tasks, int max_samples, const std::vector<std::size_t>& per_sample) {
  h5::Dims shape{tasks, static_cast<hsize_t>(max_samples)};
  shape.insert(shape.end(), per_sample.begin(), per_sample.end());
  return shape;
}

std::uint64_t estimated_file_bytes(const StoreContents& c) {
  std::uint64_t bytes = kMetadataAllowanceBytes + c.provenance.spec_text.size() + c.provenance.effective_toml.size();
  for (const layout::TableSpec* spec : layout::row_tables()) {
    std::uint64_t rows = spec == &layout::tasks() ? c.tasks.rows() : spec == &layout::levels() ? c.levels.rows() : c.configs.rows();
    for (const layout::ColumnSpec& column : spec->columns) bytes += rows * bytes_per_value(column);
  }
  bytes += c.swept_keys.size() * c.configs.rows() * layout::kSweptValueBytes;
  bytes += 2 * 8 * c.activations.size() + 2 * 8 * c.tasks.rows() * c.coordinate_names.size();  // excursions as they will be
  for (const std::vector<double>& m : c.level_diagnostics) bytes += 8 * m.size();
  bytes += c.muscle_groups.membership.size() + 8 * c.muscle_groups.posture_q.size();
  return bytes;  // the samples table starts empty; each commit reserves room for what it appends
}

void write_structure(StoreFile& file, const StoreContents& c, const std::string& created_utc, const CreationProgress& progress) {
  write_study(file, c, created_utc);
  write_table(file, layout::configs(), c.configs, {});
  write_swept_columns(file, c);
  write_table(file, layout::levels(), c.levels, {});
  write_table(file, layout::tasks(), c.tasks, progress);
  write_table(file, layout::overall(), c.overall, {});
  write_activations(file, c);
  write_excursions(file, c);
  write_level_diagnostics(file, c);
  write_muscle_groups(file, c);
  write_posture(file, c);
  create_summary(file, c);
  if (c.keep_trajectories) write_trajectory_structure(file, c);
  annotate(file, c);
}

}  // namespace stancesweep::results
