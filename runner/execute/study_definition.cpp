#include "runner/execute/study_definition.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "runner/spec/sha256.h"
#include "runner/spec/spec_reader.h"

namespace stancesweep::execute {

namespace {

results::Provenance provenance_of(const spec::SweepSpec& spec, const std::string& tool_version) {
  results::Provenance p;
  // Absolute, so that resume from any folder finds the file to check it for edits.
  p.spec_file = spec.source_file.empty() ? spec.source_file : std::filesystem::absolute(spec.source_file).lexically_normal().string();
  p.spec_text = spec.source_text;
  p.effective_toml = spec.effective_toml;
  p.spec_sha256 = spec.sha256;
  p.overrides = spec.overrides;
  p.model_file = spec.model.resolved_file;
  p.model_sha256 = spec::sha256_hex_of_file(spec.model.resolved_file);
  p.tool_version = tool_version;
  return p;
}

// The store keeps muscle names in a trajectory only when it records muscle
// forces; a layout naming them otherwise would not match the store read back.
simulate::TrajectoryLayout stored_layout(simulate::TrajectoryLayout layout) {
  if (!layout.muscle_forces) layout.muscle_names.clear();
  return layout;
}

// Per-muscle values the outcome does not give are NaN, as the store reads them back.
std::vector<double> or_unknown(const std::vector<double>& per_muscle, std::size_t muscle_count) {
  return per_muscle.empty() ? std::vector<double>(muscle_count, results::kNotANumber) : per_muscle;
}

// The joints a level targets ("knee", "knee+lumbar") and the target at each.
results::LevelDefinition level_definition(const spec::SweepSpec& spec, const plan::Level& level) {
  results::LevelDefinition d;  // every joint's target NaN until set
  d.level_id = level.level_id;
  d.is_base = level.is_base;
  d.target_stiffness_Nm_per_rad = level.target_Nm_per_rad;
  if (level.is_base) return d;
  std::map<std::string, double> targets = level.joint_targets;
  if (targets.empty()) targets[spec::spec_at(spec, level.axis_values).coactivation.target_joint] = level.target_Nm_per_rad;
  for (std::size_t j = 0; j < spec::kTargetJoints.size(); ++j)
    if (auto it = targets.find(spec::kTargetJoints[j]); it != targets.end()) {
      d.target_joint += (d.target_joint.empty() ? "" : "+") + it->first;
      d.joint_targets_Nm_per_rad[j] = it->second;
    }
  return d;
}

// The study's groups at each level's posture, as the store keeps them; none
// when the study cannot group a level's muscles.
results::MuscleGroupsDefinition muscle_groups_of(const plan::Plan& plan, const study::Study& physics,
                                                 const std::vector<std::string>& muscle_names,
                                                 const std::vector<std::string>& coordinate_names) {
  std::map<std::string, std::size_t> muscle_index;
  for (std::size_t m = 0; m < muscle_names.size(); ++m) muscle_index.emplace(muscle_names[m], m);
  results::MuscleGroupsDefinition out;
  out.min_moment_arm_m = study::kMinGroupMomentArm_m;
  for (const plan::Level& level : plan.levels) {
    study::MuscleGrouping grouping = physics.muscle_grouping(level.level_id);
    std::vector<std::string> names;
    for (const study::MuscleGroup& g : grouping.groups) names.push_back(g.key());
    if (names.empty() || (!out.group_names.empty() && names != out.group_names)) return {};
    out.group_names = names;
    out.level_ids.push_back(level.level_id);
    for (const study::MuscleGroup& g : grouping.groups) {
      std::vector<std::uint8_t> row(muscle_names.size(), 0);
      for (const std::string& muscle : g.muscles) row.at(muscle_index.at(muscle)) = 1;
      out.membership.insert(out.membership.end(), row.begin(), row.end());
    }
    if (grouping.posture_q.size() == coordinate_names.size())
      out.posture_q.insert(out.posture_q.end(), grouping.posture_q.begin(), grouping.posture_q.end());
    else
      out.posture_q.insert(out.posture_q.end(), coordinate_names.size(), results::kNotANumber);
  }
  return out;
}

}  // namespace

results::StudyDefinition make_study_definition(const spec::SweepSpec& spec, const plan::Plan& plan,
                                               const simulate::TrajectoryLayout& layout, const std::string& tool_version) {
  results::StudyDefinition study;
  study.provenance = provenance_of(spec, tool_version);
  for (const plan::Level& level : plan.levels) study.levels.push_back(level_definition(spec, level));
  for (const spec::SweptKey& axis : spec.axes) study.swept_keys.push_back(axis.key);
  for (const plan::Config& config : plan.configs) {
    results::ConfigDefinition c{config.config_id, spec::to_string(config.muscle_model), plan.levels[config.level].level_id};
    for (std::size_t a = 0; a < spec.axes.size(); ++a) c.swept_values.push_back(spec.axes[a].values.at(config.axis_values.at(a)).text);
    study.configs.push_back(std::move(c));
  }
  for (const plan::Task& task : plan.tasks)
    study.tasks.push_back({task.task_id, plan.configs[task.config].config_id, task.displacement_m, task.refined});
  study.muscle_names = layout.muscle_names;
  study.coordinate_names = layout.coordinate_names;
  study.keep_trajectories = spec.output.trajectories;
  study.trajectory_layout = stored_layout(layout);
  return study;
}

results::StudyDefinition make_study_definition(const spec::SweepSpec& spec, const plan::Plan& plan, const study::Study& physics,
                                               const std::string& tool_version) {
  results::StudyDefinition study = make_study_definition(spec, plan, physics.layout(), tool_version);
  study.muscle_groups = muscle_groups_of(plan, physics, study.muscle_names, study.coordinate_names);
  for (const plan::Config& config : plan.configs) {
    std::optional<study::StandingPosture> p = physics.posture(config.config_id);
    if (!p || p->q.size() != study.coordinate_names.size() || p->specified_q.size() != study.coordinate_names.size()) {
      study.postures.clear();
      break;
    }
    study.postures.push_back({p->specified_q, p->q, p->units, p->optimised, p->objective_specified_Nm2, p->objective_Nm2, p->note});
  }
  return study;
}

results::LevelResult to_level_result(const plan::Level& level, const study::LevelOutcome& outcome, std::size_t muscle_count) {
  results::LevelResult r;
  r.level_id = level.level_id;
  r.ok = outcome.ok;
  r.opt_status = outcome.status;
  r.solver_path = outcome.solver_path;
  r.error = outcome.error;
  static_cast<optimize::LevelMetrics&>(r) = outcome;
  r.activations = or_unknown(outcome.activations, muscle_count);
  r.tendon_forces_N = or_unknown(outcome.muscle_forces_N, muscle_count);
  r.detail = outcome.detail;
  r.wall_time_s = outcome.wall_time_s;
  return r;
}

study::LevelOutcome to_level_outcome(const results::LevelResult& r) {
  study::LevelOutcome o;
  o.ok = r.ok;
  o.status = r.opt_status;
  o.solver_path = r.solver_path;
  o.error = r.error;
  static_cast<optimize::LevelMetrics&>(o) = r;
  o.activations = r.activations;
  o.muscle_forces_N = r.tendon_forces_N;
  o.detail = r.detail;
  o.wall_time_s = r.wall_time_s;
  return o;
}

results::TaskResult to_task_result(const plan::Task& task, study::TaskOutcome&& outcome) {
  results::TaskResult r;
  r.task_id = task.task_id;
  r.ok = outcome.ok;
  r.error = std::move(outcome.error);
  // A failed simulation has no time to fall; its steps and partial trajectory still tell how far it got.
  if (outcome.ok) static_cast<simulate::TaskMetrics&>(r) = outcome;
  r.wall_time_s = outcome.wall_time_s;
  r.integrator_steps = outcome.integrator_steps;
  r.trajectory = std::move(outcome.trajectory);
  return r;
}

results::TaskResult failed_level_task_result(const plan::Task& task, const plan::Level& level, const study::LevelOutcome& outcome) {
  results::TaskResult r;
  r.task_id = task.task_id;
  r.error = fmt::format("not simulated: the optimisation of level {} failed ({}): {}", level.level_id, outcome.status, outcome.error);
  return r;
}

}  // namespace stancesweep::execute
