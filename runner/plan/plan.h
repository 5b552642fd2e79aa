#pragma once
// A specification expands into levels (static optimisations), configurations
// (muscle model x level) and tasks (configuration x displacement). Ids depend
// only on a thing's own inputs, so adding axis values never renumbers old work.
#include <cstdint>
#include <string>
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

}  // namespace stancesweep::plan
