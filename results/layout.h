#pragma once
// The store's schema in one place: every table, column, dataset and attribute
// the store writes. schemas/results-layout.md documents each of them and a
// test checks that the document names every column listed here.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/optimize/level_metrics.h"
#include "core/simulate/trajectory.h"
#include "results/table.h"

namespace stancesweep::results::layout {

// Root attributes that identify a store.
inline constexpr const char* kFormatAttribute = "stancesweep_format";
inline constexpr const char* kFormatName = "stancesweep-results";
inline constexpr const char* kFormatVersionAttribute = "format_version";
// The version this build writes, and the oldest it still opens. Format 2 added
// units and description attributes, the target_joint and
// target_stiffness_Nm_per_rad columns (for target_knee_stiffness) and wider
// opt_status; a format-1 store reads as described at kTargetStiffnessV1 and
// at ColumnSpec::optional. Format 3: every dataset chunked with a Fletcher32
// checksum, trajectories compressed (shuffle + deflate), the study's texts
// one-element datasets (scalars before). Format 4: trajectories as one table
// of samples (no padding), each task's rows found by sample_offset and
// sample_count (before: one slot of max_samples per task); the tasks' result
// columns and the coordinate excursions are allocated chunk by chunk as
// commits write them (unwritten chunks read as the fill value), and the tasks'
// plan texts are as wide as their longest value. Readers tell the layouts
// apart by each dataset's shape and storage, and by the number only where
// storage alone cannot tell (whether a dataset may be partly unallocated).
inline constexpr long long kFormatVersion = 4;
inline constexpr long long kOldestFormatVersion = 1;
inline constexpr const char* kToolVersionAttribute = "tool_version";
inline constexpr const char* kCreatedAttribute = "created_utc";

// /study: what the study is. Attributes on the group, long texts as datasets.
inline constexpr const char* kStudyGroup = "study";
inline constexpr const char* kSpecFileAttribute = "spec_file";
inline constexpr const char* kSpecSha256Attribute = "spec_sha256";
inline constexpr const char* kModelFileAttribute = "model_file";
inline constexpr const char* kModelSha256Attribute = "model_sha256";
inline constexpr const char* kSpecText = "spec_text";
inline constexpr const char* kEffectiveToml = "effective_toml";
inline constexpr const char* kOverrides = "overrides";
inline constexpr const char* kUpdated = "updated_utc";  // rewritten by every commit (raw data)
inline constexpr std::size_t kTimestampBytes = 32;
// int64[7]: kSummaryCurrent or kSummaryChanging, then levels done, failed,
// pending, tasks done, failed, pending. `status` answers from it without
// reading the tables while it is current; a commit marks it changing (durably)
// before its first write and current again after its last. Stores written
// before it have none; readers then count the tables.
inline constexpr const char* kSummary = "summary";
inline constexpr std::int64_t kSummaryCurrent = 1;
inline constexpr std::int64_t kSummaryChanging = 0;

// Row statuses, as stored.
inline constexpr const char* kPending = "pending";
inline constexpr const char* kDone = "done";
inline constexpr const char* kFailed = "failed";

// The levels' target: which joint, and its stiffness (Nm/rad). Stores of
// format 1 name the stiffness column target_knee_stiffness whatever the joint
// and have no target_joint column; they read as if they had both.
inline constexpr const char* kTargetJoint = "target_joint";
inline constexpr const char* kTargetStiffness = "target_stiffness_Nm_per_rad";
inline constexpr const char* kTargetStiffnessV1 = "target_knee_stiffness";
// The target at each joint of optimize::kTargetJoints (same order); NaN where
// the level does not target it. Stores written before read NaN.
inline constexpr std::array<const char*, 4> kJointTargetStiffness{
    "target_knee_stiffness_Nm_per_rad", "target_hip_stiffness_Nm_per_rad", "target_ankle_stiffness_Nm_per_rad",
    "target_lumbar_stiffness_Nm_per_rad"};

// /configs: one column per swept key of the specification, named by the key
// ("rig.contact.stiffness"), holding each configuration's value: float64 when
// every value is a number, text otherwise. The group's `swept_keys` attribute
// lists them, one per line, in axis order; stores written before have neither.
inline constexpr const char* kSweptKeysAttribute = "swept_keys";
inline constexpr std::size_t kSweptValueBytes = 64;

// When a column is written: Plan at creation; Result in phase 1 of a commit;
// Commit (status, commit_count) in phase 2; Derived (overall) after phase 2's
// statuses, recomputed from the tasks table.
enum class ColumnRole { Plan, Result, Commit, Derived };

struct ColumnSpec {
  std::string_view name;
  ColumnKind kind;
  ColumnRole role;
  std::size_t string_bytes = 0;       // String columns: fixed width on disk
  std::string_view string_fill = {};  // String columns: the value of a pending row
  // Added to the format after stores of it were written: a store without the
  // column opens with its pending fill (NaN, 0, false) and commits skip it.
  bool optional = false;
  std::string_view unit = {};         // the `units` attribute: SI, "" when dimensionless
  std::string_view description = {};  // the `description` attribute
};

struct TableSpec {
  std::string_view name;  // also the HDF5 group's name
  std::string_view description;
  std::span<const ColumnSpec> columns;
  std::string_view row_key;  // the column whose value names a row
};

const TableSpec& configs();
const TableSpec& levels();
const TableSpec& tasks();
const TableSpec& overall();
// The four row tables, in creation order.
std::span<const TableSpec* const> row_tables();

const ColumnSpec& column_spec(const TableSpec& table, std::string_view column);
std::vector<std::string> column_names(const TableSpec& table, ColumnRole role);
// Cuts the table's string columns to their widths on disk, so memory holds
// exactly what the file holds.
void fit_strings(const TableSpec& spec, Table& table);
// All columns (or one role's) filled as a pending row is filled on disk.
Table make_table(const TableSpec& table, std::size_t rows);
Table make_table(const TableSpec& table, std::size_t rows, ColumnRole role);

// /activations: one row per level (same order as /levels), one column per muscle.
inline constexpr const char* kActivationsGroup = "activations";
inline constexpr const char* kLevelId = "level_id";
inline constexpr const char* kMuscleNames = "muscle_names";
inline constexpr const char* kActivation = "activation";
inline constexpr const char* kTendonForce = "tendon_force";  // N, at the optimised posture

// /coordinate_excursions: one row per task (same order as /tasks), one column
// per model coordinate (docs/fall-modes.md). Stores written before it have none:
// their tasks read as having no per-coordinate values.
inline constexpr const char* kExcursionsGroup = "coordinate_excursions";
inline constexpr const char* kExcursion = "excursion";          // rad or m
inline constexpr const char* kExcursionTime = "excursion_time";  // s

// /level_diagnostics: the static optimisation's per-muscle and per-coordinate
// diagnostics, one row per level (same order as /levels), one matrix each,
// columns as /activations/muscle_names or /coordinate_excursions/coordinate_names
// (docs/optimisation.md). Stores written before it have none: their levels
// read as having no such values.
inline constexpr const char* kLevelDiagnosticsGroup = "level_diagnostics";
struct LevelDiagnosticMatrix {
  std::string_view name;   // the dataset in the group
  std::string_view table;  // the query table (Store::table)
  bool per_muscle = true;  // columns: muscles; else coordinates
  std::vector<double> optimize::LevelDetail::*values = nullptr;
  std::string_view unit = {};
  std::string_view description = {};
};
std::span<const LevelDiagnosticMatrix> level_diagnostic_matrices();

// /muscle_groups: the flexor/extensor groups of the hip, knee and ankle at
// each level's posture (results/store_types.h, MuscleGroupsDefinition), rows
// as /levels, muscles as /activations/muscle_names, coordinates as
// /coordinate_excursions/coordinate_names. Written at creation; stores written
// before it, or by a study that could not group the muscles, have none.
inline constexpr const char* kMuscleGroupsGroup = "muscle_groups";
inline constexpr const char* kGroupNames = "group_names";
inline constexpr const char* kMembership = "membership";          // uint8 (levels, groups, muscles)
inline constexpr const char* kGroupPosture = "posture";           // float64 (levels, coordinates)
inline constexpr const char* kMinMomentArm = "min_moment_arm";    // float64 (1), m

// /posture: each configuration's standing posture beside the one the
// specification gives (method.md 2.2's table with its overrides), one row per
// configuration (same order as /configs), one column per model coordinate
// (names as /coordinate_excursions/coordinate_names), rad or m. Written when
// the physics knows the postures; stores written before it have none.
inline constexpr const char* kPostureGroup = "posture";
inline constexpr const char* kPostureConfigId = "config_id";
inline constexpr const char* kPostureSpecified = "specified";
inline constexpr const char* kPostureStanding = "standing";
inline constexpr const char* kPostureDifference = "difference";
inline constexpr const char* kPostureOptimised = "optimised";                      // uint8 per configuration
inline constexpr const char* kPostureObjectiveSpecified = "objective_specified_Nm2";  // N^2 m^2 per configuration
inline constexpr const char* kPostureObjective = "objective_standing_Nm2";
inline constexpr const char* kPostureNote = "note";
inline constexpr const char* kPostureUnits = "coordinate_units";  // "rad" or "m" per coordinate

// /trajectories: per task (same order as /tasks) sample_count and
// sample_offset; the samples of every task in one table (time, q, ... one row
// per sample), task after task in commit order: a task's samples are rows
// [sample_offset, sample_offset + sample_count). Each commit appends whole
// chunks (its last one filled up with NaN), so no chunk holding committed
// samples is ever written again. Stores of format 3 and before hold one slot
// per task instead: tasks x max_samples x ..., NaN beyond sample_count, and no
// sample_offset (StoreContents::trajectory_slots).
inline constexpr const char* kTrajectoriesGroup = "trajectories";
inline constexpr const char* kCoordinateNames = "coordinate_names";
inline constexpr const char* kSampleCount = "sample_count";
inline constexpr const char* kSampleOffset = "sample_offset";
inline constexpr const char* kBosVertices = "bos_vertices";
// int attribute of the group: the longest trajectory the study allows (the
// slots' length before format 4, where it is read from the shapes).
inline constexpr const char* kMaxSamplesAttribute = "max_samples";
// Rows per chunk of the samples table: whole chunks are appended per commit.
inline constexpr std::size_t kSampleChunkRows = 256;

struct TrajectoryField {
  std::string_view name;
  std::vector<double> simulate::Trajectory::*values;
  std::vector<std::size_t> per_sample;  // shape of one sample, e.g. {coordinates} or {vertices, 2}
  std::string_view unit = {};
  std::string_view description = {};
};

// The floating-point trajectory datasets of a study (muscle_force only when recorded).
std::vector<TrajectoryField> trajectory_fields(const simulate::TrajectoryLayout& layout);

// One row per column of `table`: column, type (as schemas/results-layout.md
// writes it: float64, int64, bool, string[N]), units, description.
Table describe(const TableSpec& table);
// The row table named `name`; nullptr if there is none.
const TableSpec* find_row_table(std::string_view name);

// The `units` and `description` attributes of one group or dataset.
struct Annotation {
  std::string path;        // relative to the root, e.g. "tasks/time_to_fall"
  std::string_view unit;   // "" when dimensionless (and for groups and text)
  std::string_view description;
};
inline constexpr const char* kUnitsAttribute = "units";
inline constexpr const char* kDescriptionAttribute = "description";

// Those of /muscle_groups, when the store holds it.
std::vector<Annotation> muscle_group_annotations();

// Every group and dataset a store with these trajectories (or none) holds, but /muscle_groups.
std::vector<Annotation> annotations(bool keep_trajectories, const simulate::TrajectoryLayout& trajectories);
// /posture's (written only when the study has postures).
std::vector<Annotation> posture_annotations();

}  // namespace stancesweep::results::layout
