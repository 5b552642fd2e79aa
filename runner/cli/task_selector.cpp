#include "runner/cli/task_selector.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "core/common/input_error.h"
#include "runner/spec/joined.h"

namespace stancesweep::cli {

namespace {

// Axis values are canonical to 1e-9 m (distinct at 9 decimals), so this tolerance matches exactly one.
bool same_displacement(double a, double b) { return std::abs(a - b) < 5e-10; }

std::optional<std::int64_t> as_task_id(const std::string& text) {
  std::int64_t id = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return id;
}

double displacement_in(const std::string& text, const std::string& task) {
  double d = 0.0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), d);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(d))
    throw InputError({"", 0, "--task"}, fmt::format("'{}': expected CONFIG@D with D a number of metres, e.g. srs-k300@0.1", task));
  return d;
}

std::int64_t by_natural_key(const std::string& config_id, double displacement_m, const std::string& argument,
                            const results::StudyDefinition& study, const std::string& store_path) {
  std::vector<std::string> displacements;
  for (const results::TaskDefinition& t : study.tasks) {
    if (t.config_id != config_id) continue;
    if (same_displacement(t.displacement_m, displacement_m)) return t.task_id;
    displacements.push_back(fmt::format("{}", t.displacement_m));
  }
  if (displacements.empty()) {
    std::vector<std::string> configs;
    for (const results::ConfigDefinition& c : study.configs) configs.push_back(c.config_id);
    throw InputError({store_path, 0, argument},
                     fmt::format("the study has no configuration '{}'; it has {}", config_id, spec::joined(configs, ", ")));
  }
  throw InputError({store_path, 0, argument}, fmt::format("configuration {} has no task at D = {} m; its displacements are {} (m)", config_id,
                                                          displacement_m, spec::joined(displacements, ", ")));
}

}  // namespace

void add_task_options(CLI::App* cmd, TaskSelector& selector, const std::string& purpose) {
  auto* task = cmd->add_option("--task", selector.task, purpose + ": CONFIG@D (e.g. srs-k300@0.1) or a task id");
  auto* config = cmd->add_option("--config", selector.config_id, "With --displacement: the task's configuration id, e.g. srs-k300");
  auto* displacement = cmd->add_option("--displacement", selector.displacement_m, "With --config: the task's platform displacement D (m)");
  task->excludes(config)->excludes(displacement);
  config->needs(displacement);
  displacement->needs(config);
}

std::int64_t resolve_task(const TaskSelector& selector, const results::StudyDefinition& study, const std::string& store_path) {
  if (!selector.config_id.empty())
    return by_natural_key(selector.config_id, *selector.displacement_m, "--config", study, store_path);
  if (std::size_t at = selector.task.rfind('@'); at != std::string::npos)
    return by_natural_key(selector.task.substr(0, at), displacement_in(selector.task.substr(at + 1), selector.task), "--task", study,
                          store_path);
  std::optional<std::int64_t> id = as_task_id(selector.task);
  if (!id) throw InputError({"", 0, "--task"}, fmt::format("'{}': expected CONFIG@D (e.g. srs-k300@0.1) or a task id", selector.task));
  for (const results::TaskDefinition& t : study.tasks)
    if (t.task_id == *id) return *id;
  throw InputError({store_path, 0, "--task"}, fmt::format("the study has no task {} (a task id; CONFIG@D names a task by its configuration and displacement)", *id));
}

std::string task_key(const results::TaskDefinition& task) { return fmt::format("{}@{}", task.config_id, task.displacement_m); }

}  // namespace stancesweep::cli
