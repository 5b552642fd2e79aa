#include "results/layout.h"

#include <fmt/format.h>

#include <array>
#include <span>
#include <stdexcept>

#include "core/optimize/level_metrics.h"
#include "core/simulate/task_metrics.h"

namespace stancesweep::results::layout {

namespace {

// Ids name every swept key and value (runner/plan/plan.h). Stores written with
// 64-byte ids read as before: a string column's width is read from the file.
constexpr std::size_t kIdBytes = 256;
constexpr std::size_t kModelBytes = 16;
constexpr std::size_t kStatusBytes = 8;
// Long enough for any optimiser status with its explanation (stores of format 1 have 64 bytes).
constexpr std::size_t kOptStatusBytes = 512;
constexpr std::size_t kJointBytes = 64;
constexpr std::size_t kSolverPathBytes = 256;
constexpr std::size_t kErrorBytes = 512;

using K = ColumnKind;
using R = ColumnRole;

constexpr ColumnSpec text(std::string_view name, R role, std::size_t bytes, std::string_view description) {
  return {name, K::String, role, bytes, {}, false, "", description};
}
constexpr ColumnSpec real(std::string_view name, R role, std::string_view unit, std::string_view description) {
  return {name, K::Float64, role, 0, {}, false, unit, description};
}
constexpr ColumnSpec integer(std::string_view name, R role, std::string_view description) {
  return {name, K::Int64, role, 0, {}, false, "", description};
}
constexpr ColumnSpec flag(std::string_view name, R role, std::string_view description) {
  return {name, K::Bool, role, 0, {}, false, "", description};
}
constexpr ColumnSpec status(std::string_view description) {
  return {"status", K::String, R::Commit, kStatusBytes, kPending, false, "", description};
}

// A metric's column, from its descriptor (core/simulate/task_metrics.h, core/optimize/level_metrics.h).
template <typename Metrics>
void add_metric_columns(std::vector<ColumnSpec>& columns, std::span<const metrics::Descriptor<Metrics>> table) {
  for (const metrics::Descriptor<Metrics>& d : table) {
    ColumnKind kind = d.is_real() ? K::Float64 : d.is_flag() ? K::Bool : d.is_text() ? K::String : K::Int64;
    columns.push_back({d.name, kind, R::Result, d.text_bytes, {}, d.optional, d.unit, d.description});
  }
}

constexpr std::string_view kConfigIdText = "the configuration: muscle model, level and each swept key's -NAME=VALUE (docs/specification.md, Axes)";
constexpr std::string_view kLevelIdText = "the co-activation level (a row of levels)";
constexpr std::string_view kModelText = "muscle model: hill, srs or hill-srs (docs/muscle-models.md)";
constexpr std::string_view kJointText =
    "the joint whose flexion stiffness the level targets, e.g. knee; several joined by +, e.g. knee+lumbar; empty for the base level";
constexpr std::string_view kTargetText =
    "the level's target flexion stiffness of target_joint (mean of both legs; of several, the first's); NaN for the base level";
constexpr std::string_view kErrorText = "why the row failed; empty when done";
constexpr std::string_view kCommitCountText = "times this row's result was committed (timing data); 1 after a normal run";

// A column that came after stores without it were written: they open with its fill.
ColumnSpec added(ColumnSpec c) {
  c.optional = true;
  return c;
}

// Format 1 had no target_joint: such a store reads it as empty.
ColumnSpec joint() {
  ColumnSpec c = text(kTargetJoint, R::Plan, kJointBytes, kJointText);
  c.optional = true;
  return c;
}

constexpr std::string_view kJointTargetText =
    "the level's target stiffness at this joint (mean of both legs; lumbar: lumbar extension); NaN where not targeted";

// Added after stores without them were written: those read NaN.
void add_joint_target_columns(std::vector<ColumnSpec>& columns) {
  for (const char* name : kJointTargetStiffness) columns.push_back(added(real(name, R::Plan, "Nm/rad", kJointTargetText)));
}

std::vector<ColumnSpec> config_columns() {
  std::vector<ColumnSpec> c{text("config_id", R::Plan, kIdBytes, kConfigIdText),
                            text("muscle_model", R::Plan, kModelBytes, kModelText),
                            text("level_id", R::Plan, kIdBytes, kLevelIdText),
                            joint(),
                            real(kTargetStiffness, R::Plan, "Nm/rad", kTargetText),
                            flag("is_base", R::Plan, "1 for the minimum-activation (base) level")};
  add_joint_target_columns(c);
  return c;
}

std::vector<ColumnSpec> level_columns() {
  std::vector<ColumnSpec> c{text("level_id", R::Plan, kIdBytes, "base, or k + target, with variant or level axes' -NAME=VALUE"),
                            flag("is_base", R::Plan, "1 for the base level (no stiffness target)"),
                            joint(),
                            real(kTargetStiffness, R::Plan, "Nm/rad", kTargetText),
                            status("pending, done (converged) or failed"),
                            text("opt_status", R::Result, kOptStatusBytes, "the optimiser's own status, e.g. Solve_Succeeded")};
  add_metric_columns<optimize::LevelMetrics>(c, optimize::level_metric_descriptors());
  c.push_back(real("opt_wall_time", R::Result, "s", "wall time of the optimisation (timing data)"));
  c.push_back(text("error", R::Result, kErrorBytes, kErrorText));
  c.push_back(integer("commit_count", R::Commit, kCommitCountText));
  add_joint_target_columns(c);
  c.push_back(added(text("solver_path", R::Result, kSolverPathBytes, "how the static optimisation found its answer (docs/optimisation.md, Solving)")));
  return c;
}

std::vector<ColumnSpec> task_columns() {
  std::vector<ColumnSpec> c{integer("task_id", R::Plan, "stable 63-bit id of (config_id, displacement); finds the row's trajectory"),
                            text("config_id", R::Plan, kIdBytes, "a row of configs"),
                            text("muscle_model", R::Plan, kModelBytes, kModelText),
                            text("level_id", R::Plan, kIdBytes, kLevelIdText),
                            joint(),
                            real(kTargetStiffness, R::Plan, "Nm/rad", kTargetText),
                            real("displacement", R::Plan, "m", "platform displacement D, forward positive"),
                            status("pending, done or failed")};
  add_metric_columns<simulate::TaskMetrics>(c, simulate::task_metric_descriptors());
  c.push_back(real("sim_wall_time", R::Result, "s", "wall time of the simulation (timing data)"));
  c.push_back(integer("integrator_steps", R::Result, "integrator steps taken"));
  c.push_back(text("error", R::Result, kErrorBytes, kErrorText));
  c.push_back(integer("commit_count", R::Commit, kCommitCountText));
  c.push_back(added(flag("refined", R::Plan, "1 for a displacement the refinement added (docs/running.md, Refinement), 0 for the grid's")));
  return c;
}

std::vector<ColumnSpec> overall_columns() {
  std::vector<ColumnSpec> c{text("config_id", R::Plan, kIdBytes, kConfigIdText),
          text("muscle_model", R::Plan, kModelBytes, kModelText),
          text("level_id", R::Plan, kIdBytes, kLevelIdText),
          joint(),
          real(kTargetStiffness, R::Plan, "Nm/rad", kTargetText),
          real("overall_stability", R::Derived, "m", "area under S(D) over the displacement grid (method.md 6)"),
          real("overall_stability_forward", R::Derived, "m", "the part over D >= 0"),
          real("overall_stability_backward", R::Derived, "m", "the part over D <= 0"),
          real("overall_stability_normalized", R::Derived, "", "area over the grid's width (mean S)"),
          added(real("standing_margin_forward_m", R::Derived, "m", "largest forward |D| that stands to t_end (refinement; NaN without)")),
          added(real("standing_margin_backward_m", R::Derived, "m", "largest backward |D| that stands to t_end (refinement; NaN without)")),
          added(real("fall_margin_forward_m", R::Derived, "m", "smallest forward |D| that falls during the move (refinement; NaN without)")),
          added(real("fall_margin_backward_m", R::Derived, "m", "smallest backward |D| that falls during the move (refinement; NaN without)")),
          added(real("overall_stability_refined", R::Derived, "m", "area under S(D) over grid and refinement points (NaN without refinement)")),
          added(real("standing_margin_forward_upper_m", R::Derived, "m", "the bracket's other end: the next forward |D| beyond the standing margin, seen falling (+inf: none)")),
          added(real("standing_margin_backward_upper_m", R::Derived, "m", "the bracket's other end: the next backward |D| beyond the standing margin, seen falling (+inf: none)")),
          added(real("fall_margin_forward_lower_m", R::Derived, "m", "the bracket's other end: the forward |D| sampled before the fall margin, seen not falling during the move")),
          added(real("fall_margin_backward_lower_m", R::Derived, "m", "the bracket's other end: the backward |D| sampled before the fall margin, seen not falling during the move")),
          added(real("overall_stability_refined_error_m", R::Derived, "m", "estimated error of overall_stability_refined (docs/method.md, Where refinement samples)")),
          added(integer("refinement_simulations", R::Derived, "simulations the refinement added to this configuration")),
          added(integer("nonzero_grid_points", R::Derived, "displacements of the user's grid with S > 0"))};
  add_joint_target_columns(c);
  return c;
}

const std::vector<ColumnSpec> kConfigColumns = config_columns();
const std::vector<ColumnSpec> kLevelColumns = level_columns();
const std::vector<ColumnSpec> kTaskColumns = task_columns();
const std::vector<ColumnSpec> kOverallColumns = overall_columns();

const TableSpec kConfigs{"configs", "one row per configuration (muscle model x level x variant)", kConfigColumns, "config_id"};
const TableSpec kLevels{"levels", "one row per co-activation level (one static optimisation)", kLevelColumns, "level_id"};
const TableSpec kTasks{"tasks", "one row per simulation (configuration x displacement)", kTaskColumns, "task_id"};
const TableSpec kOverall{"overall", "overall stability per configuration, derived from tasks", kOverallColumns, "config_id"};
const std::array<const TableSpec*, 4> kRowTables{&kConfigs, &kLevels, &kTasks, &kOverall};

}  // namespace

const TableSpec& configs() { return kConfigs; }
const TableSpec& levels() { return kLevels; }
const TableSpec& tasks() { return kTasks; }
const TableSpec& overall() { return kOverall; }
std::span<const TableSpec* const> row_tables() { return kRowTables; }

const ColumnSpec& column_spec(const TableSpec& table, std::string_view column) {
  for (const ColumnSpec& c : table.columns)
    if (c.name == column) return c;
  throw std::out_of_range(fmt::format("the {} table has no column {}", table.name, column));
}

std::vector<std::string> column_names(const TableSpec& table, ColumnRole role) {
  std::vector<std::string> names;
  for (const ColumnSpec& c : table.columns)
    if (c.role == role) names.emplace_back(c.name);
  return names;
}

void fit_strings(const TableSpec& spec, Table& table) {
  for (const ColumnSpec& c : spec.columns) {
    if (c.kind != ColumnKind::String || !table.find(c.name)) continue;
    for (std::string& value : table.strings(c.name)) value = truncate_utf8(value, c.string_bytes);
  }
}

namespace {

template <typename Keep>
Table pending_rows(const TableSpec& table, std::size_t rows, Keep keep) {
  Table t{std::string(table.name)};
  for (const ColumnSpec& c : table.columns) {
    if (!keep(c)) continue;
    Column& column = t.add_column(std::string(c.name), c.kind, rows);
    if (!c.string_fill.empty()) std::get<std::vector<std::string>>(column.values).assign(rows, std::string(c.string_fill));
  }
  return t;
}

}  // namespace

Table make_table(const TableSpec& table, std::size_t rows) {
  return pending_rows(table, rows, [](const ColumnSpec&) { return true; });
}

Table make_table(const TableSpec& table, std::size_t rows, ColumnRole role) {
  return pending_rows(table, rows, [role](const ColumnSpec& c) { return c.role == role; });
}

std::vector<TrajectoryField> trajectory_fields(const simulate::TrajectoryLayout& layout) {
  using T = simulate::Trajectory;
  std::size_t coordinates = layout.coordinate_names.size();
  std::vector<TrajectoryField> fields{
      {"time", &T::time_s, {}, "s", "simulation time (the perturbation ends at t = 0)"},
      {"q", &T::q, {coordinates}, "rad or m", "generalized coordinates (rad for rotations, m for translations), columns as coordinate_names"},
      {"u", &T::u, {coordinates}, "rad/s or m/s", "generalized speeds, columns as coordinate_names"},
      {"com", &T::com_m, {3}, "m", "whole-body centre of mass, ground frame (x forward, y up, z right)"},
      {"com_velocity", &T::com_velocity_m_per_s, {3}, "m/s", "velocity of the centre of mass, ground frame"},
      {"platform", &T::platform_m, {}, "m", "platform displacement along x"},
      {"bos", &T::bos_m, {static_cast<std::size_t>(layout.max_bos_vertices), 2}, "m",
       "base-of-support polygon, (x, z) per vertex on the platform plane, NaN beyond bos_vertices"},
      {"contact_force", &T::contact_force_N, {3}, "N", "total force of the platform on the feet, ground frame"},
      {"cop", &T::cop_m, {3}, "m", "centre of pressure, ground frame"},
  };
  if (layout.muscle_forces)
    fields.push_back({"muscle_force", &T::muscle_force_N, {layout.muscle_names.size()}, "N", "tendon force of each muscle, columns as muscle_names"});
  return fields;
}

Table describe(const TableSpec& table) {
  Table out{std::string(table.name) + " columns"};
  std::size_t n = table.columns.size();
  for (const char* name : {"column", "type", "units", "description"}) out.add_column(name, ColumnKind::String, n);
  for (std::size_t i = 0; i < n; ++i) {
    const ColumnSpec& c = table.columns[i];
    out.strings("column")[i] = std::string(c.name);
    out.strings("type")[i] = c.kind == ColumnKind::String ? fmt::format("string[{}]", c.string_bytes) : c.kind == ColumnKind::Float64 ? "float64"
                             : c.kind == ColumnKind::Int64                                         ? "int64"
                                                                                                   : "bool";
    out.strings("units")[i] = std::string(c.unit);
    out.strings("description")[i] = std::string(c.description);
  }
  return out;
}

const TableSpec* find_row_table(std::string_view name) {
  for (const TableSpec* t : row_tables())
    if (t->name == name) return t;
  return nullptr;
}

std::span<const LevelDiagnosticMatrix> level_diagnostic_matrices() {
  using D = optimize::LevelDetail;
  static const std::array<LevelDiagnosticMatrix, 4> matrices{{
      {"normalised_tendon_force", "normalised_tendon_forces", true, &D::normalised_tendon_force, "",
       "tendon force / max isometric force of each muscle at the posture; within 1 % of 0.33 it is at the end of the Thelen toe region "
       "(the tendon curve's kink)"},
      {"muscle_position", "muscle_positions", true, &D::muscle_position, "",
       "where each muscle's activation sits: 0 inside a smooth piece, 1 at its lower bound, 2 at its upper bound, 3 held at a kink"},
      {"equilibrium_price", "equilibrium_prices", false, &D::equilibrium_price, "1/(N m)",
       "d objective / d target of each coordinate's equilibrium row (minus its Lagrange multiplier): the price of one more N m; "
       "NaN where the coordinate has no row (root, locked, actuated)"},
      {"stiffness_price", "stiffness_prices", false, &D::stiffness_price, "1/(Nm/rad)",
       "d objective / d target of each coordinate's stiffness row: the price of one more Nm/rad; NaN where not targeted"},
  }};
  return matrices;
}

std::vector<Annotation> muscle_group_annotations() {
  const std::string g = kMuscleGroupsGroup;
  return {
      {g, "", "the flexor and extensor muscle groups of the hip, knee and ankle at each level's posture, as the study found them: one "
              "row per level (as levels)"},
      {g + "/" + kGroupNames, "", "the groups: joint_action, e.g. knee_extensors"},
      {g + "/" + kLevelId, "", "the level of each row, as levels/level_id"},
      {g + "/" + kMembership, "",
       "1 where the muscle (columns as activations/muscle_names) belongs to the group (as group_names) at the level's posture, else 0"},
      {g + "/" + kGroupPosture, "rad or m",
       "the standing posture the groups were found at, the one the level's optimisation and simulations start from (columns as "
       "coordinate_excursions/coordinate_names)"},
      {g + "/" + kMinMomentArm, "m", "moment arms smaller than this count as not acting on the joint"},
  };
}

std::vector<Annotation> annotations(bool keep_trajectories, const simulate::TrajectoryLayout& trajectories) {
  std::vector<Annotation> a{
      {"study", "", "what the study is: its specification and model (attributes and texts)"},
      {fmt::format("{}/{}", kStudyGroup, kSpecText), "", "the specification file's text, unchanged"},
      {fmt::format("{}/{}", kStudyGroup, kEffectiveToml), "", "the specification after --set overrides, canonical, every default filled in"},
      {fmt::format("{}/{}", kStudyGroup, kOverrides), "", "the --set overrides, in order"},
      {fmt::format("{}/{}", kStudyGroup, kUpdated), "", "time of the last commit, ISO 8601 UTC; empty until the first"},
      {fmt::format("{}/{}", kStudyGroup, kSummary), "",
       "1 (current) or 0 (a writer is changing the store), then levels done, failed, pending, tasks done, failed, pending"},
  };
  for (const TableSpec* table : row_tables()) {
    a.push_back({std::string(table->name), "", table->description});
    for (const ColumnSpec& c : table->columns) a.push_back({fmt::format("{}/{}", table->name, c.name), c.unit, c.description});
  }
  const std::string act = kActivationsGroup;
  a.push_back({act, "", "one row per level (as levels), one column per muscle (as muscle_names)"});
  a.push_back({act + "/" + kLevelId, "", "the level of each row, as levels/level_id"});
  a.push_back({act + "/" + kMuscleNames, "", "the model's muscles, in model order: the columns"});
  a.push_back({act + "/" + kActivation, "", "optimised activation of each muscle (0 to 1)"});
  a.push_back({act + "/" + kTendonForce, "N", "tendon force of each muscle at the posture"});
  const std::string exc = kExcursionsGroup;
  a.push_back({exc, "", "one row per task (as tasks), one column per model coordinate (as coordinate_names): how each moved before the fall"});
  a.push_back({exc + "/" + kCoordinateNames, "", "the model's coordinates, in model order: the columns"});
  a.push_back({exc + "/" + kExcursion, "rad or m", "q - q0 where |q - q0| peaked, from the start to the fall or t_end (every integrator step)"});
  a.push_back({exc + "/" + kExcursionTime, "s", "when it peaked (the perturbation ends at t = 0)"});
  const std::string diag = kLevelDiagnosticsGroup;
  a.push_back({diag, "", "the static optimisation's diagnostics: one row per level (as levels), one column per muscle or per coordinate"});
  for (const LevelDiagnosticMatrix& m : level_diagnostic_matrices()) a.push_back({diag + "/" + std::string(m.name), m.unit, m.description});
  if (!keep_trajectories) return a;
  const std::string traj = kTrajectoriesGroup;
  a.push_back({traj, "", "every task's samples in one table, one row per sample: a task's rows are sample_offset to "
                         "sample_offset + sample_count - 1 (in commit order; rows no task names are unused)"});
  a.push_back({traj + "/" + kCoordinateNames, "", "the model's coordinates: the columns of q and u"});
  if (trajectories.muscle_forces) a.push_back({traj + "/" + kMuscleNames, "", "the columns of muscle_force"});
  a.push_back({traj + "/" + kSampleCount, "", "number of samples of each task (same rows as tasks); 0 while pending"});
  a.push_back({traj + "/" + kSampleOffset, "", "row of each task's first sample in the sample datasets (same rows as tasks; 0-based)"});
  a.push_back({traj + "/" + kBosVertices, "", "vertices of the BOS polygon in use at each sample"});
  for (const TrajectoryField& f : trajectory_fields(trajectories)) a.push_back({traj + "/" + std::string(f.name), f.unit, f.description});
  return a;
}

std::vector<Annotation> posture_annotations() {
  const std::string p = kPostureGroup;
  return {
      {p, "", "each configuration's standing posture beside the one the specification gives (method.md 2.2's table with its "
              "overrides): one row per configuration (as configs), one column per model coordinate (as coordinate_names)"},
      {p + "/" + kPostureConfigId, "", "the configuration of each row, as configs/config_id"},
      {p + "/" + kCoordinateNames, "", "the model's coordinates, in model order: the columns"},
      {p + "/" + kPostureUnits, "", "each coordinate's unit: rad (rotational) or m (translational)"},
      {p + "/" + kPostureSpecified, "rad or m", "the posture the specification gives, before the standing equilibrium"},
      {p + "/" + kPostureStanding, "rad or m",
       "the posture the simulations start from: the standing equilibrium, or the optimised posture with [model] optimise_posture"},
      {p + "/" + kPostureDifference, "rad or m", "standing minus specified"},
      {p + "/" + kPostureOptimised, "", "1 where the posture optimisation chose the standing posture, else 0"},
      {p + "/" + kPostureObjectiveSpecified, "N^2 m^2",
       "sum of squared joint torques of standing at the specified posture (leaned until the COM is over the BOS centroid); NaN unless optimised"},
      {p + "/" + kPostureObjective, "N^2 m^2", "the same at the standing posture; NaN unless optimised"},
      {p + "/" + kPostureNote, "", "which angles the posture optimisation chose and which it kept as given; empty unless optimised"},
  };
}

}  // namespace stancesweep::results::layout
