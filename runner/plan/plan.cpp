#include "runner/plan/plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <limits>
#include <map>
#include <set>

#include "core/common/input_error.h"
#include "runner/spec/axis.h"
#include "runner/spec/spec_reader.h"

namespace stancesweep::plan {

namespace {

constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;
constexpr std::uint64_t kNonNegativeInt64 = 0x7fffffffffffffffULL;

constexpr std::array kVariantStages{spec::AxisStage::Variant};
constexpr std::array kLevelStages{spec::AxisStage::Variant, spec::AxisStage::Level};
constexpr std::array kAllStages{spec::AxisStage::Variant, spec::AxisStage::Level, spec::AxisStage::Task};
// Axes of targets_Nm_per_rad: their values are in the level's own id (joint_targets_id), not its suffix.
constexpr std::string_view kJointTargetAxes = "coactivation.targets_Nm_per_rad.";

bool has_stage(std::span<const spec::AxisStage> stages, spec::AxisStage stage) {
  return std::find(stages.begin(), stages.end(), stage) != stages.end();
}

// Every combination of the values of the axes of `stage`, on top of `base`; the last axis fastest.
std::vector<AxisChoice> combinations(const std::vector<spec::SweptKey>& axes, spec::AxisStage stage, const AxisChoice& base) {
  std::vector<AxisChoice> out{base};
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].stage != stage) continue;
    std::vector<AxisChoice> next;
    for (const AxisChoice& c : out)
      for (std::size_t v = 0; v < axes[a].values.size(); ++v) {
        next.push_back(c);
        next.back()[a] = v;
      }
    out = std::move(next);
  }
  return out;
}

std::vector<Variant> make_variants(const std::vector<spec::SweptKey>& axes) {
  std::vector<Variant> variants;
  for (AxisChoice& c : combinations(axes, spec::AxisStage::Variant, AxisChoice(axes.size(), 0)))
    variants.push_back({axis_suffix(axes, c, kVariantStages), std::move(c)});
  return variants;
}

// A level of targets_Nm_per_rad: "knee600-lumbar200", the joints in spec::kTargetJoints order.
std::string joint_targets_id(const std::map<std::string, double>& targets) {
  std::string id;
  for (const char* joint : spec::kTargetJoints)
    if (auto it = targets.find(joint); it != targets.end())
      id += fmt::format("{}{}{}", id.empty() ? "" : "-", joint, level_id_for(it->second).substr(1));
  return id;
}

bool is_joint_target_axis(const spec::SweptKey& axis) { return axis.key.starts_with(kJointTargetAxes); }

std::vector<Level> make_levels(const spec::SweepSpec& spec, const std::vector<Variant>& variants) {
  const std::vector<spec::SweptKey>& axes = spec.axes;
  const spec::CoactivationSection& coactivation = spec.coactivation;
  std::vector<Level> levels;
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (const AxisChoice& c : combinations(axes, spec::AxisStage::Level, variants[v].axis_values)) {
      std::string suffix = axis_suffix(axes, c, kLevelStages);
      // The base level has no target: one per combination of the other axes.
      bool first_targets = true;
      for (std::size_t a = 0; a < axes.size(); ++a) first_targets = first_targets && (!is_joint_target_axis(axes[a]) || c[a] == 0);
      if (coactivation.include_base && first_targets)
        levels.push_back({kBaseLevelId + suffix, true, std::numeric_limits<double>::quiet_NaN(), kBaseLevelId, v, c, {}});
      if (!coactivation.targets_Nm_per_rad.empty()) {
        std::map<std::string, double> targets =
            axes.empty() ? coactivation.targets_Nm_per_rad : spec::spec_at(spec, c).coactivation.targets_Nm_per_rad;
        const std::string id = joint_targets_id(targets);
        const double primary = targets.at(*std::find_if(spec::kTargetJoints.begin(), spec::kTargetJoints.end(),
                                                        [&](const char* joint) { return targets.contains(joint); }));
        levels.push_back({id + suffix, false, primary, id, v, c, std::move(targets)});
      }
      for (double target : coactivation.levels_Nm_per_rad)
        levels.push_back({level_id_for(target) + suffix, false, target, level_id_for(target), v, c, {}});
    }
  return levels;
}

std::vector<Config> make_configs(const std::vector<spec::SweptKey>& axes, const std::vector<spec::MuscleModel>& models,
                                 const std::vector<Level>& levels) {
  std::vector<Config> configs;
  for (spec::MuscleModel model : models)
    for (std::size_t level = 0; level < levels.size(); ++level)
      for (AxisChoice& c : combinations(axes, spec::AxisStage::Task, levels[level].axis_values))
        configs.push_back({config_id_for(model, levels[level].target_id) + axis_suffix(axes, c, kAllStages), model, level, std::move(c)});
  return configs;
}

std::uint64_t fnv1a_continue(std::uint64_t hash, std::string_view bytes) {
  for (unsigned char byte : bytes) hash = (hash ^ byte) * kFnvPrime;
  return hash;
}

// The ids of task_id_for, with each configuration's prefix hashed once and each
// displacement printed once: FNV-1a runs byte by byte, so hashing
// "config_id" then "|displacement" gives the hash of their concatenation.
// (A 10-million-task plan would otherwise format and hash 10 million strings.)
std::vector<Task> make_tasks(const std::vector<Config>& configs, const std::vector<double>& displacements_m) {
  std::vector<std::string> suffixes;
  suffixes.reserve(displacements_m.size());
  for (double d : displacements_m) suffixes.push_back(task_key("", d));
  std::vector<Task> tasks;
  tasks.reserve(configs.size() * displacements_m.size());
  for (std::size_t config = 0; config < configs.size(); ++config) {
    const std::uint64_t prefix = fnv1a_continue(kFnvOffsetBasis, configs[config].config_id);
    for (std::size_t i = 0; i < displacements_m.size(); ++i)
      tasks.push_back({static_cast<std::int64_t>(fnv1a_continue(prefix, suffixes[i]) & kNonNegativeInt64), config, displacements_m[i]});
  }
  return tasks;
}

// a * b, or `limit + 1` once the product exceeds `limit` (so no count overflows).
std::uint64_t capped_product(std::uint64_t a, std::uint64_t b, std::uint64_t limit) {
  if (a != 0 && b > limit / a) return limit + 1;
  return std::min(a * b, limit + 1);
}

std::uint64_t axis_combinations(const std::vector<spec::SweptKey>& axes, spec::AxisStage stage) {
  std::uint64_t n = 1;
  for (const spec::SweptKey& a : axes)
    if (a.stage == stage) n = capped_product(n, a.values.size(), kMaxPlanTasks);
  return n;
}

struct PlanCount {
  std::uint64_t configs = 0, tasks = 0;  // each kMaxPlanTasks + 1 once over
};

PlanCount count_plan(const spec::SweepSpec& spec) {
  const std::uint64_t limit = kMaxPlanTasks;
  std::uint64_t targets = (spec.coactivation.targets_Nm_per_rad.empty() ? spec.coactivation.levels_Nm_per_rad.size() : 1) +
                          (spec.coactivation.include_base ? 1 : 0);
  std::uint64_t levels = capped_product(capped_product(axis_combinations(spec.axes, spec::AxisStage::Variant),
                                                       axis_combinations(spec.axes, spec::AxisStage::Level), limit),
                                        targets, limit);
  std::uint64_t configs = capped_product(capped_product(levels, spec.muscles.models.size(), limit),
                                         axis_combinations(spec.axes, spec::AxisStage::Task), limit);
  return {configs, capped_product(configs, spec.perturbation.displacements_m.size(), limit)};
}

// Counted before anything is built, so an oversized plan is refused at once
// rather than by running out of memory.
void check_plan_size(const spec::SweepSpec& spec) {
  const std::uint64_t limit = kMaxPlanTasks;
  const auto [configs, tasks] = count_plan(spec);
  if (tasks <= limit) return;
  std::string count = configs > limit ? fmt::format("more than {} configurations", limit)
                                      : fmt::format("{} configurations x {} displacements = {} tasks", configs,
                                                    spec.perturbation.displacements_m.size(),
                                                    configs * spec.perturbation.displacements_m.size());
  throw InputError({spec.source_file, 0, "perturbation.displacements_m"},
                   fmt::format("the plan is too large: {}; one study holds at most {} tasks (docs/specification.md, \"Plan size\"): "
                               "use a coarser grid or fewer levels, or split the study into several specifications",
                               count, limit));
}

// Each distinct combination the plan uses reads as a specification.
void check_combinations(const spec::SweepSpec& spec, const std::vector<Config>& configs) {
  if (spec.axes.empty()) return;
  std::set<AxisChoice> seen;
  for (const Config& c : configs)
    if (seen.insert(c.axis_values).second) spec::spec_at(spec, c.axis_values);
}

}  // namespace

std::uint64_t planned_task_count(const spec::SweepSpec& spec) { return count_plan(spec).tasks; }

Plan make_plan(const spec::SweepSpec& spec) {
  check_plan_size(spec);
  Plan plan;
  plan.axes = spec.axes;
  plan.variants = make_variants(plan.axes);
  plan.levels = make_levels(spec, plan.variants);
  plan.configs = make_configs(plan.axes, spec.muscles.models, plan.levels);
  check_combinations(spec, plan.configs);
  plan.tasks = make_tasks(plan.configs, spec.perturbation.displacements_m);
  return plan;
}

Plan with_refinement_points(const Plan& plan, std::span<const RefinementPoint> points) {
  Plan out = plan;
  std::set<std::pair<std::size_t, std::string>> present;
  for (const Task& t : plan.tasks) present.emplace(t.config, spec::axis_value_key(t.displacement_m));
  for (const RefinementPoint& p : points)
    if (present.emplace(p.config, spec::axis_value_key(p.displacement_m)).second)
      out.tasks.push_back({task_id_for(plan.configs.at(p.config).config_id, p.displacement_m), p.config, p.displacement_m, true});
  std::stable_sort(out.tasks.begin(), out.tasks.end(), [](const Task& a, const Task& b) {
    return a.config != b.config ? a.config < b.config : a.displacement_m < b.displacement_m;
  });
  return out;
}

std::string axis_suffix(const std::vector<spec::SweptKey>& axes, const AxisChoice& choice, std::span<const spec::AxisStage> stages) {
  std::string suffix;
  for (std::size_t a = 0; a < axes.size(); ++a)
    if (has_stage(stages, axes[a].stage) && !is_joint_target_axis(axes[a])) suffix += fmt::format("-{}={}", axes[a].id_name, axes[a].values.at(choice.at(a)).text);
  return suffix;
}

std::vector<std::pair<std::string, std::string>> swept_values(const Plan& plan, const AxisChoice& choice) {
  std::vector<std::pair<std::string, std::string>> values;
  for (std::size_t a = 0; a < plan.axes.size(); ++a) values.emplace_back(plan.axes[a].key, plan.axes[a].values.at(choice.at(a)).text);
  return values;
}

std::string level_id_for(double target_Nm_per_rad) {
  char digits[400];  // fixed notation of the largest double needs 309 digits
  auto end = std::to_chars(digits, digits + sizeof digits, target_Nm_per_rad, std::chars_format::fixed).ptr;
  return fmt::format("k{}", std::string_view(digits, end));
}

std::string config_id_for(spec::MuscleModel muscle_model, const std::string& level_id) {
  return fmt::format("{}-{}", spec::to_string(muscle_model), level_id);
}

std::string task_key(const std::string& config_id, double displacement_m) {
  return config_id + "|" + spec::axis_value_key(displacement_m);
}

std::uint64_t fnv1a_64(std::string_view bytes) { return fnv1a_continue(kFnvOffsetBasis, bytes); }

std::int64_t task_id_for(const std::string& config_id, double displacement_m) {
  return static_cast<std::int64_t>(fnv1a_64(task_key(config_id, displacement_m)) & kNonNegativeInt64);
}

const Level* find_level(const Plan& plan, std::string_view level_id) {
  auto it = std::find_if(plan.levels.begin(), plan.levels.end(), [&](const Level& l) { return l.level_id == level_id; });
  return it == plan.levels.end() ? nullptr : &*it;
}

const Config* find_config(const Plan& plan, std::string_view config_id) {
  auto it = std::find_if(plan.configs.begin(), plan.configs.end(), [&](const Config& c) { return c.config_id == config_id; });
  return it == plan.configs.end() ? nullptr : &*it;
}

const Task* find_task(const Plan& plan, std::int64_t task_id) {
  auto it = std::find_if(plan.tasks.begin(), plan.tasks.end(), [&](const Task& t) { return t.task_id == task_id; });
  return it == plan.tasks.end() ? nullptr : &*it;
}

const Task* find_task(const Plan& plan, std::string_view config_id, double displacement_m) {
  const Config* config = find_config(plan, config_id);
  if (!config) return nullptr;
  std::string wanted = spec::axis_value_key(displacement_m);
  for (const Task& t : tasks_of(plan, std::size_t(config - plan.configs.data())))
    if (spec::axis_value_key(t.displacement_m) == wanted) return &t;
  return nullptr;
}

std::span<const Task> tasks_of(const Plan& plan, std::size_t config) {
  auto first = std::find_if(plan.tasks.begin(), plan.tasks.end(), [&](const Task& t) { return t.config == config; });
  auto last = std::find_if(first, plan.tasks.end(), [&](const Task& t) { return t.config != config; });
  return {first, last};
}

}  // namespace stancesweep::plan
