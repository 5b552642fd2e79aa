#pragma once
// A specification expands into levels (static optimisations), configurations
// (muscle model x level) and tasks (configuration x displacement). Ids depend
// only on a thing's own inputs, so adding axis values never renumbers old work.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "runner/spec/sweep_spec.h"

namespace stancesweep::plan {

struct Level {
  std::string level_id;           // "base", or "k" + target, e.g. "k150", "k152.5"
  bool is_base = false;
  double target_Nm_per_rad = 0.0; // NaN for the base level
};

struct Config {
  std::string config_id;  // muscle model + "-" + level_id, e.g. "srs-k150", "hill-base"
  spec::MuscleModel muscle_model = spec::MuscleModel::Hill;
  std::size_t level = 0;  // index into Plan::levels
};

struct Task {
  std::int64_t task_id = 0;  // stable 63-bit hash of (config_id, displacement)
  std::size_t config = 0;    // index into Plan::configs
  double displacement_m = 0.0;
};

struct Plan {
  std::vector<Level> levels;
  std::vector<Config> configs;
  std::vector<Task> tasks;  // grouped by configuration, displacements ascending
};

// Levels: the base first (if included), then the targets ascending. Configurations:
// the muscle models in specification order, each over every level. Tasks:
// configuration-major, displacements ascending.
Plan make_plan(const spec::SweepSpec& spec);

inline constexpr const char* kBaseLevelId = "base";
// "k" + the target in its shortest exact decimal, never an exponent: "k150", "k152.5".
std::string level_id_for(double target_Nm_per_rad);
std::string config_id_for(spec::MuscleModel muscle_model, const std::string& level_id);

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
