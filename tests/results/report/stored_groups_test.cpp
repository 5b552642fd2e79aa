// The muscle groups as the report takes them from a store's definition
// (results/report/muscle_groups.h): none without, the first level's, and a
// warning when a level's differ (a variant standing in another posture).
#include "results/report/muscle_groups.h"

#include <gtest/gtest.h>

namespace stancesweep::results::report {
namespace {

StudyDefinition two_levels() {
  StudyDefinition d;
  d.provenance.model_file = "models/gait2354.osim";
  d.muscle_names = {"soleus_r", "gasmed_r", "vasti_r"};
  d.levels.resize(2);
  d.levels[0].level_id = "base";
  d.levels[0].is_base = true;
  d.levels[1].level_id = "k300-model.posture_overrides.knee_angle_r=-60";
  MuscleGroupsDefinition& g = d.muscle_groups;
  g.group_names = {"knee_flexors", "knee_extensors", "ankle_extensors"};
  g.level_ids = {d.levels[0].level_id, d.levels[1].level_id};
  // Per level: groups x muscles.
  g.membership = {0, 1, 0, 0, 0, 1, 1, 1, 0,   // base
                  0, 1, 0, 0, 0, 1, 1, 1, 0};  // the same at the other posture
  g.min_moment_arm_m = 1e-3;
  return d;
}

TEST(StoredMuscleGroups, AStoreWithoutThemHasNone) {
  StudyDefinition d = two_levels();
  d.muscle_groups = {};
  EXPECT_FALSE(stored_muscle_groups(d).has_value());
}

TEST(StoredMuscleGroups, AreTheFirstLevelsSplitIntoJointAndAction) {
  std::optional<MuscleGroupsInfo> info = stored_muscle_groups(two_levels());
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->source, "store");
  EXPECT_EQ(info->model_file, "models/gait2354.osim");
  EXPECT_EQ(info->warning, "");
  ASSERT_EQ(info->groups.size(), 3u);
  EXPECT_EQ(info->groups[2].joint, "ankle");
  EXPECT_EQ(info->groups[2].action, "extensors");
  EXPECT_EQ(info->groups[2].key(), "ankle_extensors");
  EXPECT_EQ(info->groups[2].muscles, (std::vector<std::string>{"soleus_r", "gasmed_r"}));
  EXPECT_EQ(info->groups[1].muscles, std::vector<std::string>{"vasti_r"});
}

TEST(StoredMuscleGroups, LevelsThatDifferAreNamedInAWarning) {
  StudyDefinition d = two_levels();
  d.muscle_groups.membership[9] = 1;  // soleus a knee flexor at the other posture
  std::optional<MuscleGroupsInfo> info = stored_muscle_groups(d);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->groups[0].muscles, std::vector<std::string>{"gasmed_r"}) << "the first level's are shown";
  EXPECT_NE(info->warning.find("differ between levels"), std::string::npos) << info->warning;
  EXPECT_NE(info->warning.find("level base"), std::string::npos) << info->warning;
}

}  // namespace
}  // namespace stancesweep::results::report
