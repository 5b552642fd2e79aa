// The muscle groups a store keeps (/muscle_groups) are the compiled study's at
// the posture the sweep used (core/study/muscle_groups.h, Study::muscle_grouping),
// so the report reads them instead of posing the model (docs/report.md).
#include <gtest/gtest.h>

#include <cstring>

#include "core/rig/posture.h"
#include "core/study/muscle_groups.h"
#include "results/store.h"
#include "runner/execute/study_definition.h"
#include "runner/spec/spec_reader.h"
#include "runner/study_settings.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

struct Stored {
  spec::SweepSpec spec;
  plan::Plan plan;
  std::unique_ptr<const study::Study> physics;
  results::StudyDefinition definition;  // as read back from the store
};

Stored stored(const std::string& name, bool dry, const std::vector<std::string>& overrides = {}) {
  Stored s;
  s.spec = spec::read_spec_file(source_path("examples/quick.toml"), overrides);
  s.plan = plan::make_plan(s.spec);
  s.physics = dry ? runner::compile_dry_study(s.spec, s.plan) : runner::compile_study(s.spec, s.plan);
  std::string path = temp_dir(name) + "/study.h5";
  results::Store::create(path, execute::make_study_definition(s.spec, s.plan, *s.physics, "test")).close();
  s.definition = results::Store::open(path, results::Store::Access::ReadOnly).definition();
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Every level's stored members equal `expected(level)`, group by group.
template <typename Expected>
void expect_stored_groups(const Stored& s, Expected expected) {
  const results::MuscleGroupsDefinition& g = s.definition.muscle_groups;
  ASSERT_EQ(g.level_ids.size(), s.plan.levels.size());
  ASSERT_EQ(g.group_names,
            (std::vector<std::string>{"hip_flexors", "hip_extensors", "knee_flexors", "knee_extensors", "ankle_flexors", "ankle_extensors"}));
  EXPECT_EQ(g.min_moment_arm_m, study::kMinGroupMomentArm_m);
  for (std::size_t l = 0; l < g.level_ids.size(); ++l) {
    EXPECT_EQ(g.level_ids[l], s.plan.levels[l].level_id);
    std::vector<study::MuscleGroup> want = expected(l);
    ASSERT_EQ(want.size(), g.group_names.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(want[k].key(), g.group_names[k]);
      EXPECT_EQ(g.members(l, k, s.definition.muscle_names), want[k].muscles) << g.level_ids[l] << " " << g.group_names[k];
      EXPECT_FALSE(want[k].muscles.empty()) << g.group_names[k];
    }
  }
}

TEST(StoredMuscleGroups, AreTheRealStudysAtThePostureTheSweepUsed) {
  Stored s = stored("groups-quick", false);
  const model::Model model = runner::study_model(s.spec);
  const results::MuscleGroupsDefinition& g = s.definition.muscle_groups;
  expect_stored_groups(s, [&](std::size_t l) {
    // The posture stored is the study's own, bit for bit, and core finds the stored groups there.
    study::MuscleGrouping grouping = s.physics->muscle_grouping(g.level_ids[l]);
    std::vector<double> posture(g.posture_q.begin() + static_cast<std::ptrdiff_t>(l * s.definition.coordinate_names.size()),
                                g.posture_q.begin() + static_cast<std::ptrdiff_t>((l + 1) * s.definition.coordinate_names.size()));
    EXPECT_TRUE(same_bits(posture, grouping.posture_q)) << g.level_ids[l];
    EXPECT_EQ(study::muscle_groups(model, posture), grouping.groups);
    return grouping.groups;
  });
  // The solved standing posture leans at the ankles, so it is not the specification's nominal one ...
  const std::vector<double> nominal = rig::initial_posture(model, s.spec.model.posture, s.spec.model.posture_overrides);
  std::vector<double> first(g.posture_q.begin(), g.posture_q.begin() + static_cast<std::ptrdiff_t>(nominal.size()));
  EXPECT_FALSE(same_bits(first, nominal)) << "the groups are found at the standing equilibrium, not the nominal posture";
  // ... yet for the quick example no moment arm changes sign or crosses 1 mm between them: its report's groups are as before.
  EXPECT_EQ(s.physics->muscle_grouping(g.level_ids.front()).groups, study::muscle_groups(model, nominal));
}

TEST(StoredMuscleGroups, OfTheDryStudyAreTheRuleAtEachVariantsNominalPosture) {
  // Two variants (a variant axis), so two compiled postures: each level keeps its own variant's.
  Stored s = stored("groups-dry", true, {"rig.contact.stiffness=[1e7, 1e8]"});
  ASSERT_EQ(s.plan.levels.size(), 6u);
  const model::Model model = runner::study_model(s.spec);
  const std::vector<study::MuscleGroup> nominal =
      study::muscle_groups(model, rig::initial_posture(model, s.spec.model.posture, s.spec.model.posture_overrides));
  expect_stored_groups(s, [&](std::size_t) { return nominal; });
}

TEST(StoredMuscleGroups, AreLeftOutWhenALevelHasNone) {
  spec::SweepSpec spec = spec::read_spec_file(source_path("examples/quick.toml"), {});
  plan::Plan plan = plan::make_plan(spec);
  std::unique_ptr<const study::Study> physics = runner::compile_dry_study(spec, plan);
  results::StudyDefinition definition = execute::make_study_definition(spec, plan, *physics, "test");
  ASSERT_FALSE(definition.muscle_groups.empty());
  // A merge of shards that lacks one level's groups: the store keeps none rather than a partial set.
  results::MuscleGroupsDefinition& g = definition.muscle_groups;
  g.level_ids.pop_back();
  g.membership.resize(g.level_ids.size() * g.group_names.size() * definition.muscle_names.size());
  g.posture_q.resize(g.level_ids.size() * definition.coordinate_names.size());
  std::string path = temp_dir("groups-missing-level") + "/study.h5";
  results::Store::create(path, definition).close();
  EXPECT_TRUE(results::Store::open(path, results::Store::Access::ReadOnly).definition().muscle_groups.empty());
}

}  // namespace
}  // namespace stancesweep::test
