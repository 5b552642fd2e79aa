// The partition of a plan into shards (runner/plan/shard.h).
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "core/common/input_error.h"
#include "runner/plan/shard.h"
#include "runner/spec/spec_reader.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

plan::Plan study_plan(const DryStudy& study = {}) {
  std::string dir = temp_dir("shard-plan");
  return plan::make_plan(spec::read_spec_file(write_dry_spec(dir, "study.toml", study)));
}

TEST(ParseShard, ReadsKOverN) {
  plan::ShardIndex s = plan::parse_shard("3/8", "--shard");
  EXPECT_EQ(s.index, 3u);
  EXPECT_EQ(s.count, 8u);
}

TEST(ParseShard, RefusesWhatIsNotAShard) {
  for (const char* text : {"8/8", "1/0", "-1/4", "1", "a/b", "1/4x", "", "/4", "1/"})
    EXPECT_THROW(plan::parse_shard(text, "--shard"), InputError) << text;
}

TEST(ParseShard, AutoReadsSlurmArrayVariables) {
  {
    ScopedEnvironment env({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}});
    plan::ShardIndex s = plan::parse_shard("auto", "--shard");
    EXPECT_EQ(s.index, 2u);
    EXPECT_EQ(s.count, 4u);
  }
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  try {
    plan::parse_shard("auto", "--shard");
    ADD_FAILURE() << "auto outside Slurm must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("SLURM_ARRAY_TASK_ID is not set"), std::string::npos) << e.what();
  }
  ScopedEnvironment one_based({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}});  // --array=1-4
  EXPECT_THROW(plan::parse_shard("auto", "--shard"), InputError);
}

TEST(ShardOf, EveryTaskIsInExactlyOneShard) {
  plan::Plan whole = study_plan({{150, 300, 450, 600}, {-0.2, -0.1, 0.0, 0.1, 0.2, 0.3, 0.4}});
  for (std::size_t n : {1u, 2u, 3u, 7u, 13u, 70u}) {
    std::multiset<std::int64_t> seen;
    for (std::size_t k = 0; k < n; ++k) {
      plan::Plan part = plan::shard_of(whole, {k, n}, "--shard");
      // Sizes differ by at most one: the shards are balanced by count.
      EXPECT_GE(part.tasks.size(), whole.tasks.size() / n);
      EXPECT_LE(part.tasks.size(), whole.tasks.size() / n + 1);
      for (const plan::Task& t : part.tasks) {
        seen.insert(t.task_id);
        // The part's indices point at the same configuration and level as in the whole plan.
        const plan::Task* original = plan::find_task(whole, t.task_id);
        ASSERT_NE(original, nullptr);
        EXPECT_EQ(part.configs[t.config].config_id, whole.configs[original->config].config_id);
        EXPECT_EQ(part.levels[part.configs[t.config].level].level_id, whole.levels[whole.configs[original->config].level].level_id);
      }
    }
    EXPECT_EQ(seen.size(), whole.tasks.size()) << n;
    for (const plan::Task& t : whole.tasks) EXPECT_EQ(seen.count(t.task_id), 1u) << n;
  }
}

TEST(ShardOf, ShardsNeedFewLevels) {
  // 5 levels x 2 muscle models x 7 displacements: cut level-major, 5 shards need one level each.
  plan::Plan whole = study_plan({{150, 300, 450, 600}, {-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3}});
  for (std::size_t k = 0; k < 5; ++k) {
    plan::Plan part = plan::shard_of(whole, {k, 5}, "--shard");
    ASSERT_EQ(part.levels.size(), 1u) << k;
    EXPECT_EQ(part.levels[0].level_id, whole.levels[k].level_id);
    EXPECT_EQ(part.configs.size(), 2u);
  }
  // 2 shards: 35 tasks each, the middle level in both.
  EXPECT_EQ(plan::shard_of(whole, {0, 2}, "--shard").levels.size(), 3u);
  EXPECT_EQ(plan::shard_of(whole, {1, 2}, "--shard").levels.size(), 3u);
}

TEST(ShardOf, RefusesMoreShardsThanTasks) {
  plan::Plan whole = study_plan();  // 3 levels x 2 models x 5 displacements
  EXPECT_EQ(plan::shard_of(whole, {29, 30}, "--shard").tasks.size(), 1u);
  EXPECT_THROW(plan::shard_of(whole, {0, 31}, "--shard"), InputError);
}

TEST(RestrictToTasks, RefusesForeignIds) {
  plan::Plan whole = study_plan();
  EXPECT_THROW(plan::restrict_to_tasks(whole, {whole.tasks[0].task_id, 12345}), std::out_of_range);
  EXPECT_EQ(plan::restrict_to_tasks(whole, {}).levels.size(), 0u);
}

TEST(ShardOf, APlanWithAxesKeepsItsVariantsAndAxes) {
  DryStudy study;
  study.extra_toml += "[rig.contact]\nstiffness = [1e7, 1e8]\n";
  plan::Plan whole = study_plan(study);
  ASSERT_EQ(whole.variants.size(), 2u);
  for (std::size_t k = 0; k < 3; ++k) {
    plan::Plan part = plan::shard_of(whole, {k, 3}, "--shard");
    EXPECT_EQ(part.variants.size(), whole.variants.size());
    EXPECT_EQ(part.axes.size(), whole.axes.size());
    for (const plan::Level& l : part.levels) {
      ASSERT_LT(l.variant, part.variants.size());
      EXPECT_NE(plan::find_level(whole, l.level_id), nullptr);
    }
  }
}

}  // namespace
}  // namespace stancesweep::test
