// run --shard, merge and resume of shard stores, on the dry physics and once on
// the real one: merged stores equal the store of the study run on one machine.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "results/store.h"
#include "tests/cluster/cluster_fixture.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

// base, k300, k600 x hill, srs x 5 displacements: 30 tasks, 10 per level.
const DryStudy kStudy{{300, 600}, {-0.2, -0.1, 0.0, 0.1, 0.2}, "[output]\ntrajectories = true\n"};

struct Study {
  std::string dir, spec;
};

Study make_study(const std::string& name, const DryStudy& study = kStudy) {
  Study s{temp_dir(name), ""};
  s.spec = write_dry_spec(s.dir, "study.toml", study);
  return s;
}

std::string shard_path(const Study& s, std::size_t k) { return fmt::format("{}/shard{}.h5", s.dir, k); }

CommandResult run_shard(const Study& s, std::size_t k, std::size_t n, const std::string& extra = "--dry-physics") {
  return run_stancesweep(fmt::format("run '{}' -o '{}' --shard {}/{} {}", s.spec, shard_path(s, k), k, n, extra));
}

std::string shard_list(const Study& s, std::initializer_list<std::size_t> shards) {
  std::string list;
  for (std::size_t k : shards) list += fmt::format(" '{}'", shard_path(s, k));
  return list;
}

CommandResult merge(const Study& s, const std::string& out, const std::string& shards, const std::string& extra = "") {
  return run_stancesweep(fmt::format("merge '{}/{}' {} {}", s.dir, out, shards, extra));
}

TEST(ShardMerge, FourShardsMergeIntoTheOneMachineStore) {
  // Failures are results too: they must merge like the rest.
  ScopedEnvironment env({{"STANCESWEEP_DRY_FAIL_LEVELS", "k600"}, {"STANCESWEEP_DRY_FAIL_DISPLACEMENTS", "0.1"}});
  Study s = make_study("merge-four");
  CommandResult one = run_stancesweep(fmt::format("run '{}' -o '{}/one.h5' --dry-physics", s.spec, s.dir));
  ASSERT_EQ(one.exit_code, 1) << one.err;  // the failures above
  for (std::size_t k = 0; k < 4; ++k) {
    CommandResult r = run_shard(s, k, 4);
    ASSERT_EQ(r.exit_code, 1) << r.err;  // every shard holds a 0.1 m task or a k600 one
  }
  results::Store shard = results::Store::open(shard_path(s, 0), results::Store::Access::ReadOnly);
  EXPECT_EQ(shard.task_counts().total, 7u);  // 30 tasks in 4 shards: 7, 8, 7, 8
  EXPECT_EQ(shard.level_counts().total, 1u);  // the first 7 tasks, level-major, are the base level's
  // Given in another order: the merge does not depend on it.
  CommandResult r = merge(s, "merged.h5", shard_list(s, {2, 0, 3, 1}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(all_tables(s.dir + "/merged.h5"), all_tables(s.dir + "/one.h5"));
  EXPECT_EQ(all_trajectories(s.dir + "/merged.h5"), all_trajectories(s.dir + "/one.h5"));
  results::Store merged = results::Store::open(s.dir + "/merged.h5", results::Store::Access::ReadOnly);
  EXPECT_TRUE(merged.health_problems().empty());
  for (const results::TaskRecord& t : merged.tasks()) EXPECT_EQ(t.state.commit_count, 1);
  // Each shard keeps its own levels' muscle groups; the merge gathers the one-machine store's.
  results::MuscleGroupsDefinition alone =
      results::Store::open(s.dir + "/one.h5", results::Store::Access::ReadOnly).definition().muscle_groups;
  results::MuscleGroupsDefinition gathered = merged.definition().muscle_groups;
  ASSERT_EQ(alone.level_ids.size(), 3u);
  EXPECT_EQ(gathered.level_ids, alone.level_ids);
  EXPECT_EQ(gathered.group_names, alone.group_names);
  EXPECT_EQ(gathered.membership, alone.membership);
  EXPECT_EQ(gathered.posture_q, alone.posture_q);  // the nominal posture: no NaN
}

TEST(ShardMerge, MissingShardIsRefusedUnlessPartialThenResumeFinishes) {
  Study s = make_study("merge-missing");
  ASSERT_EQ(run_stancesweep(fmt::format("run '{}' -o '{}/one.h5' --dry-physics", s.spec, s.dir)).exit_code, 0);
  for (std::size_t k = 0; k < 3; ++k) ASSERT_EQ(run_shard(s, k, 3).exit_code, 0);
  CommandResult refused = merge(s, "merged.h5", shard_list(s, {0, 2}));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("10 of 30 tasks"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(s.dir + "/merged.h5"));

  CommandResult partial = merge(s, "merged.h5", shard_list(s, {0, 2}), "--partial");
  ASSERT_EQ(partial.exit_code, 0) << partial.err;
  {
    results::Store merged = results::Store::open(s.dir + "/merged.h5", results::Store::Access::ReadOnly);
    EXPECT_EQ(merged.task_counts().pending, 10u);
  }
  CommandResult resumed = run_stancesweep(fmt::format("resume '{}/merged.h5' --dry-physics", s.dir));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(all_tables(s.dir + "/merged.h5"), all_tables(s.dir + "/one.h5"));
}

TEST(ShardMerge, ShardResumesOnlyItsOwnPart) {
  Study s = make_study("merge-resume");
  ASSERT_EQ(run_stancesweep(fmt::format("run '{}' -o '{}/one.h5' --dry-physics", s.spec, s.dir)).exit_code, 0);
  // Shard 1's levels only; its simulations are left to resume.
  CommandResult optimised =
      run_stancesweep(fmt::format("optimize '{}' -o '{}' --shard 1/3 --dry-physics", s.spec, shard_path(s, 1)));
  ASSERT_EQ(optimised.exit_code, 0) << optimised.err;
  {
    // A failing task on the first session: --retry-failed runs it again below.
    ScopedEnvironment env({{"STANCESWEEP_DRY_FAIL_DISPLACEMENTS", "0"}});
    EXPECT_EQ(run_stancesweep(fmt::format("resume '{}' --dry-physics", shard_path(s, 1))).exit_code, 1);
  }
  CommandResult resumed = run_stancesweep(fmt::format("resume '{}' --retry-failed --dry-physics", shard_path(s, 1)));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  results::Store shard = results::Store::open(shard_path(s, 1), results::Store::Access::ReadOnly);
  EXPECT_EQ(shard.task_counts().total, 10u);
  EXPECT_EQ(shard.task_counts().done, 10u);
  ASSERT_EQ(run_shard(s, 0, 3).exit_code, 0);
  ASSERT_EQ(run_shard(s, 2, 3).exit_code, 0);
  ASSERT_EQ(merge(s, "merged.h5", shard_list(s, {0, 1, 2})).exit_code, 0);
  EXPECT_EQ(all_tables(s.dir + "/merged.h5"), all_tables(s.dir + "/one.h5"));
}

// The tree of merges of docs/cluster.md: partial merges of subsets, then a merge of those.
TEST(ShardMerge, MergedStoresMergeAgainIntoTheOneMachineStore) {
  Study s = make_study("merge-tree");
  ASSERT_EQ(run_stancesweep(fmt::format("run '{}' -o '{}/one.h5' --dry-physics", s.spec, s.dir)).exit_code, 0);
  for (std::size_t k = 0; k < 4; ++k) ASSERT_EQ(run_shard(s, k, 4).exit_code, 0);
  ASSERT_EQ(merge(s, "left.h5", shard_list(s, {0, 1}), "--partial").exit_code, 0);
  ASSERT_EQ(merge(s, "right.h5", shard_list(s, {2, 3}), "--partial").exit_code, 0);
  CommandResult root = merge(s, "merged.h5", fmt::format("'{}/left.h5' '{}/right.h5'", s.dir, s.dir));
  ASSERT_EQ(root.exit_code, 0) << root.err;
  EXPECT_EQ(all_tables(s.dir + "/merged.h5"), all_tables(s.dir + "/one.h5"));
  EXPECT_EQ(all_trajectories(s.dir + "/merged.h5"), all_trajectories(s.dir + "/one.h5"));
}

TEST(ShardMerge, MoreShardsThanTasksIsRefused) {
  Study s = make_study("merge-too-many");
  CommandResult r = run_shard(s, 0, 31);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("use at most 30 shards"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(shard_path(s, 0)));
  EXPECT_EQ(run_shard(s, 29, 30).exit_code, 0);  // one task each is fine
}

TEST(ShardMerge, AutoOutsideSlurmIsRefused) {
  Study s = make_study("merge-auto");
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  CommandResult r = run_stancesweep(fmt::format("run '{}' -o '{}' --shard auto --dry-physics", s.spec, shard_path(s, 0)));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("SLURM_ARRAY_TASK_ID is not set"), std::string::npos) << r.err;
  ScopedEnvironment env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}});
  ASSERT_EQ(run_stancesweep(fmt::format("run '{}' -o '{}' --shard auto --dry-physics", s.spec, shard_path(s, 1))).exit_code, 0);
  ASSERT_EQ(run_shard(s, 0, 2).exit_code, 0);
  EXPECT_EQ(merge(s, "merged.h5", shard_list(s, {0, 1})).exit_code, 0);
}

TEST(ShardMerge, ShardsOfDifferentStudiesAreRefused) {
  Study a = make_study("merge-specs-a");
  DryStudy other = kStudy;
  other.displacements_m.back() = 0.25;
  Study b = make_study("merge-specs-b", other);
  ASSERT_EQ(run_shard(a, 0, 2).exit_code, 0);
  ASSERT_EQ(run_shard(b, 1, 2).exit_code, 0);
  CommandResult r = merge(a, "merged.h5", shard_list(a, {0}) + shard_list(b, {1}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("spec_sha256"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(a.dir + "/merged.h5"));
}

TEST(ShardMerge, ShardGivenTwiceIsRefusedACopyAgreesAndMerges) {
  Study s = make_study("merge-twice");
  ASSERT_EQ(run_stancesweep(fmt::format("run '{}' -o '{}/one.h5' --dry-physics", s.spec, s.dir)).exit_code, 0);
  ASSERT_EQ(run_shard(s, 0, 2).exit_code, 0);
  ASSERT_EQ(run_shard(s, 1, 2).exit_code, 0);
  CommandResult twice = merge(s, "merged.h5", shard_list(s, {0, 1, 0}));
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("is given twice"), std::string::npos) << twice.err;
  // A copy is another file holding the same results: overlaps that agree merge (documented).
  std::filesystem::copy_file(shard_path(s, 1), shard_path(s, 7));
  CommandResult copy = merge(s, "merged.h5", shard_list(s, {0, 1, 7}));
  ASSERT_EQ(copy.exit_code, 0) << copy.err;
  EXPECT_EQ(all_tables(s.dir + "/merged.h5"), all_tables(s.dir + "/one.h5"));
}

TEST(ShardMerge, OverlapsThatDisagreeAreRefused) {
  Study s = make_study("merge-disagree");
  // Level-major, 2 shards of 15 tasks: k300 (tasks 10..19) is in both.
  ASSERT_EQ(run_shard(s, 0, 2).exit_code, 0);
  {
    ScopedEnvironment env({{"STANCESWEEP_DRY_FAIL_LEVELS", "k300"}});
    ASSERT_EQ(run_shard(s, 1, 2).exit_code, 1);
  }
  CommandResult r = merge(s, "merged.h5", shard_list(s, {0, 1}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("different result"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("level k300"), std::string::npos) << r.err;
}

TEST(ShardMerge, ExistingOutputIsRefused) {
  Study s = make_study("merge-exists");
  ASSERT_EQ(run_shard(s, 0, 1).exit_code, 0);
  write_text(s.dir + "/merged.h5", "keep me");
  EXPECT_EQ(merge(s, "merged.h5", shard_list(s, {0})).exit_code, 2);
  EXPECT_EQ(read_text(s.dir + "/merged.h5"), "keep me");
}

// The real physics: level optimisations and simulations in two shards give the
// one-machine numbers bit for bit (the shards share the k300 level).
TEST(ShardMerge, RealPhysicsShardsMergeIntoTheOneMachineStore) {
  Study s = make_study("merge-real", {{300}, {-0.1, 0.1}, "[output]\ntrajectories = true\n[simulation]\nt_end_s = 1.0\n"});
  ASSERT_EQ(run_stancesweep(fmt::format("run '{}' -o '{}/one.h5'", s.spec, s.dir)).exit_code, 0);
  ASSERT_EQ(run_shard(s, 0, 3, "").exit_code, 0);
  ASSERT_EQ(run_shard(s, 1, 3, "").exit_code, 0);
  ASSERT_EQ(run_shard(s, 2, 3, "").exit_code, 0);
  ASSERT_EQ(merge(s, "merged.h5", shard_list(s, {0, 1, 2})).exit_code, 0);
  EXPECT_EQ(all_tables(s.dir + "/merged.h5"), all_tables(s.dir + "/one.h5"));
  EXPECT_EQ(all_trajectories(s.dir + "/merged.h5"), all_trajectories(s.dir + "/one.h5"));
}

}  // namespace
}  // namespace stancesweep::test
