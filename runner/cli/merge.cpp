// merge: the shard stores of one study into one store (docs/cluster.md).
#include <spdlog/spdlog.h>

#include <map>
#include <memory>
#include <set>

#include "core/common/input_error.h"
#include "results/merge.h"
#include "results/store.h"
#include "runner/cli/commands.h"
#include "runner/cli/exit_codes.h"
#include "runner/execute/stored_study.h"
#include "runner/execute/study_definition.h"
#include "runner/plan/plan.h"

namespace stancesweep::cli {

namespace {

struct MergeCommandOptions {
  std::string out_file;
  std::vector<std::string> shard_files;
  bool partial = false;
};

// The shards' muscle groups, gathered by level (each shard holds those of its
// own levels); the merged store keeps them when every level's are there.
results::MuscleGroupsDefinition gathered_groups(const std::vector<std::string>& shard_files) {
  results::MuscleGroupsDefinition all;
  std::set<std::string> seen;
  for (const std::string& path : shard_files) {
    results::MuscleGroupsDefinition g;
    try {
      g = results::Store::open(path, results::Store::Access::ReadOnly).definition().muscle_groups;
    } catch (const InputError&) {
      continue;  // merge_stores says what is wrong with it (or, with --partial, leaves its work pending)
    }
    if (g.empty()) continue;
    if (!all.empty() && g.group_names != all.group_names) return {};
    const std::size_t per_level_membership = g.membership.size() / g.level_ids.size(), per_level_q = g.posture_q.size() / g.level_ids.size();
    all.group_names = g.group_names;
    all.min_moment_arm_m = g.min_moment_arm_m;
    for (std::size_t l = 0; l < g.level_ids.size(); ++l) {
      if (!seen.insert(g.level_ids[l]).second) continue;
      all.level_ids.push_back(g.level_ids[l]);
      auto m = g.membership.begin() + static_cast<std::ptrdiff_t>(l * per_level_membership);
      all.membership.insert(all.membership.end(), m, m + static_cast<std::ptrdiff_t>(per_level_membership));
      auto q = g.posture_q.begin() + static_cast<std::ptrdiff_t>(l * per_level_q);
      all.posture_q.insert(all.posture_q.end(), q, q + static_cast<std::ptrdiff_t>(per_level_q));
    }
  }
  return all;
}

// The whole study the first shard belongs to, as a one-machine run's store
// defines it: its specification planned again, under the shards' provenance.
results::StudyDefinition whole_study_of(const std::string& shard_path, const std::vector<std::string>& shard_files) {
  results::StudyDefinition shard = results::Store::open(shard_path, results::Store::Access::ReadOnly).definition();
  spec::SweepSpec spec = execute::stored_spec(shard.provenance, shard_path);
  execute::require_same_model(spec, shard.provenance, shard_path);
  simulate::TrajectoryLayout layout = shard.trajectory_layout;
  layout.muscle_names = shard.muscle_names;
  results::StudyDefinition whole = execute::make_study_definition(spec, plan::make_plan(spec), layout, shard.provenance.tool_version);
  whole.provenance = shard.provenance;
  // Each shard holds the postures of its own configurations (every shard's
  // physics was compiled for the whole plan): the whole study's, by configuration.
  std::map<std::string, results::ConfigPosture> postures;
  for (const std::string& file : shard_files) {
    const results::StudyDefinition d = results::Store::open(file, results::Store::Access::ReadOnly).definition();
    for (std::size_t k = 0; k < d.postures.size() && k < d.configs.size(); ++k) postures.emplace(d.configs[k].config_id, d.postures[k]);
  }
  for (const results::ConfigDefinition& c : whole.configs) {
    auto it = postures.find(c.config_id);
    if (it == postures.end()) {
      whole.postures.clear();
      break;
    }
    whole.postures.push_back(it->second);
  }
  return whole;
}

int merge_shards(const MergeCommandOptions& o) {
  results::MergeOptions options;
  options.partial = o.partial;
  results::StudyDefinition whole = whole_study_of(o.shard_files.front(), o.shard_files);
  whole.muscle_groups = gathered_groups(o.shard_files);
  results::MergeSummary summary = results::merge_stores(o.out_file, whole, o.shard_files, options);
  spdlog::info("merged {} shard stores into {}: {} levels and {} tasks", o.shard_files.size(), o.out_file, summary.levels_committed,
               summary.tasks_committed);
  if (summary.levels_missing + summary.tasks_missing > 0)
    spdlog::warn("{} levels and {} tasks are pending in {}: `stancesweep resume {}` runs them", summary.levels_missing, summary.tasks_missing,
                 o.out_file, o.out_file);
  return kExitSuccess;
}

}  // namespace

void add_merge_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("merge", "Join the shard stores of one study (run --shard) into one store, as if run on one machine");
  auto o = std::make_shared<MergeCommandOptions>();
  cmd->add_option("OUT", o->out_file, "New results store (.h5); an existing file is refused")->required();
  cmd->add_option("SHARD", o->shard_files, "Shard stores of the study, in any order")->required();
  cmd->add_flag("--partial", o->partial, "Write the store even if shards are missing or unfinished: their work stays pending for `resume`");
  cmd->callback([&action, o] {
    action = [o] { return merge_shards(*o); };
  });
}

}  // namespace stancesweep::cli
