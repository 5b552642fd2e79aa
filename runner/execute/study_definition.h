#pragma once
// The runner's plan and outcomes as the store's plain rows (results/store_types.h).
// results/ knows nothing of the runner, so every conversion lives here.
#include <string>

#include "results/store_types.h"
#include "core/study/study.h"
#include "runner/plan/plan.h"
#include "runner/spec/sweep_spec.h"

namespace stancesweep::execute {

// Levels, configurations and tasks of `plan`, the muscles and trajectory shape of
// `layout`, and the provenance of `spec`: its file, text, effective TOML, SHA-256
// and overrides, the resolved model file and the SHA-256 of its bytes (an
// unreadable model file is an InputError), and `tool_version`.
results::StudyDefinition make_study_definition(const spec::SweepSpec& spec, const plan::Plan& plan,
                                               const simulate::TrajectoryLayout& layout, const std::string& tool_version);
// The same with the muscles and trajectory shape of `physics`, its muscle groups
// at each level's posture (study::Study::muscle_grouping), and the standing
// posture of every configuration beside the specified one (none when the
// physics has no postures, as the dry study), so the store keeps them.
results::StudyDefinition make_study_definition(const spec::SweepSpec& spec, const plan::Plan& plan, const study::Study& physics,
                                               const std::string& tool_version);

// Per-muscle values the outcome leaves empty (a failed level's activations)
// become `muscle_count` NaNs, as the store holds them.
results::LevelResult to_level_result(const plan::Level& level, const study::LevelOutcome& outcome, std::size_t muscle_count);
// What the store holds of a committed level, as the outcome its simulations start from.
study::LevelOutcome to_level_outcome(const results::LevelResult& result);
// The trajectory is moved, not copied: it is the bulk of a result.
results::TaskResult to_task_result(const plan::Task& task, study::TaskOutcome&& outcome);
// A task that cannot run because its level's optimisation failed.
results::TaskResult failed_level_task_result(const plan::Task& task, const plan::Level& level, const study::LevelOutcome& outcome);

}  // namespace stancesweep::execute
