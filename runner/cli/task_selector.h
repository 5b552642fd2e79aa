#pragma once
// How a command names one task: by its natural key (`--task CONFIG@D`, or
// `--config ID --displacement D`) or by its task id (`--task ID`).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "results/store_types.h"

namespace stancesweep::cli {

struct TaskSelector {
  std::string task;  // "srs-k300@0.1" or a task id
  std::string config_id;
  std::optional<double> displacement_m;

  bool given() const { return !task.empty() || !config_id.empty() || displacement_m.has_value(); }
};

// Adds --task, --config and --displacement (the two ways exclude each other).
void add_task_options(CLI::App* cmd, TaskSelector& selector, const std::string& purpose);

// The task's id in `study`. InputError (key --task, --config or --displacement)
// for a task the study does not have, listing what it has.
std::int64_t resolve_task(const TaskSelector& selector, const results::StudyDefinition& study, const std::string& store_path);

// "srs-k300@0.1": the natural key, with D in its shortest exact form.
std::string task_key(const results::TaskDefinition& task);

}  // namespace stancesweep::cli
