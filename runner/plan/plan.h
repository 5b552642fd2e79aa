#pragma once
// A specification expands into variants (compiled stance models: one per
// combination of the variant-stage axes), levels (static optimisations: variant
// x level-stage axes x co-activation target), configurations (muscle model x
// level x task-stage axes) and tasks (configuration x displacement). Ids depend
// only on a thing's own inputs, so adding axis values never renumbers old work.
//
// Ids name the swept values: with no generic axes they are "base", "k150",
// "srs-k150"; each axis appends "-" + its id name + "=" + the value's canonical
// text (runner/spec/swept_keys.h), axes in key order: a level
// "k150-contact.stiffness=2e8", a configuration "srs-k150-contact.stiffness=2e8-duration_s=0.5".
// A level of coactivation.targets_Nm_per_rad names each targeted joint and its
// stiffness, joints in spec::kTargetJoints order: "knee600-lumbar200"; the axes
// of those targets add no suffix (their values are in that name), and the base
// level is not repeated over them.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/study/plan_types.h"
#include "runner/spec/sweep_spec.h"

namespace stancesweep::plan {

using study::AxisChoice;  // per generic axis (spec::SweepSpec::axes order), the index of the value used

struct Variant {
  std::string suffix;  // the variant axes' "-key=value" parts; empty with none
  AxisChoice axis_values;
};

// Levels and configurations are the study's types (core/study/plan_types.h).
using study::Config;
using study::Level;

struct Task {
  std::int64_t task_id = 0;  // stable 63-bit hash of (config_id, displacement)
  std::size_t config = 0;    // index into Plan::configs
  double displacement_m = 0.0;
  bool refined = false;      // added by the refinement of the displacement axis, not on the specification's grid
};

struct Plan {
  std::vector<spec::SweptKey> axes;  // the specification's generic axes
  std::vector<Variant> variants;     // at least one
  std::vector<Level> levels;
  std::vector<Config> configs;
  std::vector<Task> tasks;  // grouped by configuration, displacements ascending
};

// The most tasks one plan may hold: a store of that many rows is about 11 GB
// and is created, resumed and summarised in bounded time (docs/performance.md).
inline constexpr std::uint64_t kMaxPlanTasks = 10'000'000;

// Variants: the variant axes' combinations, the last axis (in key order) fastest.
// Levels: variant-major, then the level axes' combinations, then the base first
// (if included) and the targets ascending. Configurations: the muscle models in
// specification order, each over every level, each over the task axes'
// combinations. Tasks: configuration-major, displacements ascending.
// Every combination is read (spec::spec_at): one the specification rejects is an InputError,
// and so is a plan of more than kMaxPlanTasks tasks (naming perturbation.displacements_m).
Plan make_plan(const spec::SweepSpec& spec);
// The number of tasks make_plan(spec) builds, counted without building them
// (kMaxPlanTasks + 1 for any larger plan).
std::uint64_t planned_task_count(const spec::SweepSpec& spec);

// A displacement the refinement of a configuration's displacement axis adds.
struct RefinementPoint {
  std::size_t config = 0;  // index into Plan::configs
  double displacement_m = 0.0;
};
// `plan` with the points as tasks (refined = true), still grouped by
// configuration with displacements ascending; a point whose configuration
// already has that displacement (at 1e-9) is left out.
Plan with_refinement_points(const Plan& plan, std::span<const RefinementPoint> points);

// The "-key=value" parts of the axes of the given stages, in key order.
std::string axis_suffix(const std::vector<spec::SweptKey>& axes, const AxisChoice& choice, std::span<const spec::AxisStage> stages);

inline constexpr const char* kBaseLevelId = "base";
// "k" + the target in its shortest exact decimal, never an exponent: "k150", "k152.5".
std::string level_id_for(double target_Nm_per_rad);
std::string config_id_for(spec::MuscleModel muscle_model, const std::string& level_id);
// The value of each swept key at a level or configuration, as (key, canonical text).
std::vector<std::pair<std::string, std::string>> swept_values(const Plan& plan, const AxisChoice& choice);

// The string a task id hashes: config_id + "|" + displacement with 9 decimals,
// e.g. "srs-k150|-0.050000000". Ids are stored, so this must never change.
std::string task_key(const std::string& config_id, double displacement_m);
// 64-bit FNV-1a (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv1a_64(std::string_view bytes);
// fnv1a_64(task_key(...)) with the top bit cleared: non-negative as an int64.
std::int64_t task_id_for(const std::string& config_id, double displacement_m);

// Lookups; nullptr when the plan holds no such thing. Displacements match at 1e-9.
const Level* find_level(const Plan& plan, std::string_view level_id);
const Config* find_config(const Plan& plan, std::string_view config_id);
const Task* find_task(const Plan& plan, std::int64_t task_id);
const Task* find_task(const Plan& plan, std::string_view config_id, double displacement_m);
// The tasks of one configuration (index into Plan::configs), displacements ascending.
std::span<const Task> tasks_of(const Plan& plan, std::size_t config);

}  // namespace stancesweep::plan
