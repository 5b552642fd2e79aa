#include "results/layout.h"

#include <fmt/format.h>

#include <array>
#include <stdexcept>

namespace stancesweep::results::layout {

namespace {

// Ids name every swept key and value (runner/plan/plan.h). Stores written with
// 64-byte ids read as before: a string column's width is read from the file.
constexpr std::size_t kIdBytes = 256;
constexpr std::size_t kModelBytes = 16;
constexpr std::size_t kStatusBytes = 8;
constexpr std::size_t kOptStatusBytes = 64;
constexpr std::size_t kErrorBytes = 512;

using K = ColumnKind;
using R = ColumnRole;

constexpr ColumnSpec text(std::string_view name, R role, std::size_t bytes) { return {name, K::String, role, bytes, {}}; }
constexpr ColumnSpec real(std::string_view name, R role) { return {name, K::Float64, role}; }
constexpr ColumnSpec integer(std::string_view name, R role) { return {name, K::Int64, role}; }
constexpr ColumnSpec flag(std::string_view name, R role) { return {name, K::Bool, role}; }
constexpr ColumnSpec added(ColumnSpec c) {
  c.optional = true;
  return c;
}
constexpr ColumnSpec status() { return {"status", K::String, R::Commit, kStatusBytes, kPending}; }

constexpr std::array kConfigColumns{
    text("config_id", R::Plan, kIdBytes), text("muscle_model", R::Plan, kModelBytes), text("level_id", R::Plan, kIdBytes),
    real("target_knee_stiffness", R::Plan), flag("is_base", R::Plan),
};

constexpr std::array kLevelColumns{
    text("level_id", R::Plan, kIdBytes),
    flag("is_base", R::Plan),
    real("target_knee_stiffness", R::Plan),
    status(),
    text("opt_status", R::Result, kOptStatusBytes),
    real("achieved_hip_stiffness", R::Result),
    real("achieved_knee_stiffness", R::Result),
    real("achieved_ankle_stiffness", R::Result),
    real("achieved_hip_stiffness_hill", R::Result),
    real("achieved_knee_stiffness_hill", R::Result),
    real("achieved_ankle_stiffness_hill", R::Result),
    real("max_activation", R::Result),
    integer("iterations", R::Result),
    real("objective", R::Result),
    real("max_constraint_violation", R::Result),
    added(real("kkt_residual", R::Result)),
    added(flag("converged", R::Result)),
    added(integer("muscles_at_bounds", R::Result)),
    real("opt_wall_time", R::Result),
    text("error", R::Result, kErrorBytes),
    integer("commit_count", R::Commit),
};

constexpr std::array kTaskColumns{
    integer("task_id", R::Plan),
    text("config_id", R::Plan, kIdBytes),
    text("muscle_model", R::Plan, kModelBytes),
    text("level_id", R::Plan, kIdBytes),
    real("target_knee_stiffness", R::Plan),
    real("displacement", R::Plan),
    status(),
    real("time_to_fall", R::Result),
    real("stability_index", R::Result),
    flag("fell", R::Result),
    real("sim_wall_time", R::Result),
    integer("integrator_steps", R::Result),
    text("error", R::Result, kErrorBytes),
    integer("commit_count", R::Commit),
    added(flag("refined", R::Plan)),
};

constexpr std::array kOverallColumns{
    text("config_id", R::Plan, kIdBytes),
    text("muscle_model", R::Plan, kModelBytes),
    text("level_id", R::Plan, kIdBytes),
    real("target_knee_stiffness", R::Plan),
    real("overall_stability", R::Derived),
    real("overall_stability_forward", R::Derived),
    real("overall_stability_backward", R::Derived),
    real("overall_stability_normalized", R::Derived),
    added(real("standing_margin_forward_m", R::Derived)),
    added(real("standing_margin_backward_m", R::Derived)),
    added(real("fall_margin_forward_m", R::Derived)),
    added(real("fall_margin_backward_m", R::Derived)),
    added(real("overall_stability_refined", R::Derived)),
    added(integer("refinement_simulations", R::Derived)),
    added(integer("nonzero_grid_points", R::Derived)),
};

const TableSpec kConfigs{"configs", kConfigColumns, "config_id"};
const TableSpec kLevels{"levels", kLevelColumns, "level_id"};
const TableSpec kTasks{"tasks", kTaskColumns, "task_id"};
const TableSpec kOverall{"overall", kOverallColumns, "config_id"};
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
      {"time", &T::time_s, {}},
      {"q", &T::q, {coordinates}},
      {"u", &T::u, {coordinates}},
      {"com", &T::com_m, {3}},
      {"com_velocity", &T::com_velocity_m_per_s, {3}},
      {"platform", &T::platform_m, {}},
      {"bos", &T::bos_m, {static_cast<std::size_t>(layout.max_bos_vertices), 2}},
      {"contact_force", &T::contact_force_N, {3}},
      {"cop", &T::cop_m, {3}},
  };
  if (layout.muscle_forces) fields.push_back({"muscle_force", &T::muscle_force_N, {layout.muscle_names.size()}});
  return fields;
}

}  // namespace stancesweep::results::layout
