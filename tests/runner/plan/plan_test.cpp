#include "runner/plan/plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "runner/spec/spec_reader.h"
#include "tests/support/test_paths.h"

namespace stancesweep::plan {
namespace {

using spec::MuscleModel;

spec::SweepSpec sweep(std::vector<double> levels, std::vector<double> displacements, bool include_base = true,
                      std::vector<MuscleModel> models = {MuscleModel::Hill, MuscleModel::Srs}) {
  spec::SweepSpec s;
  s.coactivation.levels_Nm_per_rad = std::move(levels);
  s.coactivation.include_base = include_base;
  s.perturbation.displacements_m = std::move(displacements);
  s.muscles.models = std::move(models);
  return s;
}

Plan thesis_plan() {
  return make_plan(spec::read_spec_file(test::source_path("examples/thesis.toml"),
                                        {"model.file=" + test::reference_model("gait2354_simbody.osim")}));
}

// ---------------------------------------------------------------- ids
TEST(PlanIds, LevelIdsAreTheShortestExactDecimal) {
  EXPECT_EQ(level_id_for(150), "k150");
  EXPECT_EQ(level_id_for(152.5), "k152.5");
  EXPECT_EQ(level_id_for(0.5), "k0.5");
  EXPECT_EQ(level_id_for(1e-5), "k0.00001");  // never an exponent
  EXPECT_EQ(level_id_for(1e21), "k1000000000000000000000");
}

TEST(PlanIds, ConfigIdsJoinMuscleModelAndLevel) {
  EXPECT_EQ(config_id_for(MuscleModel::Srs, "k150"), "srs-k150");
  EXPECT_EQ(config_id_for(MuscleModel::Hill, "base"), "hill-base");
}

TEST(PlanIds, TaskKeysPrintTheDisplacementWithNineDecimals) {
  EXPECT_EQ(task_key("srs-k150", -0.05), "srs-k150|-0.050000000");
  EXPECT_EQ(task_key("hill-base", 0.5), "hill-base|0.500000000");
  EXPECT_EQ(task_key("hill-base", -0.0), "hill-base|0.000000000");
}

// Expected values are the published FNV-1a 64-bit test vectors (Fowler, Noll, Vo).
TEST(PlanIds, Fnv1aMatchesThePublishedVectors) {
  EXPECT_EQ(fnv1a_64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a_64("foobar"), 0x85944171f73967e8ULL);
}

TEST(PlanIds, TaskIdsAreTheMaskedHashOfTheTaskKey) {
  for (double d : {-0.5, -0.05, 0.0, 0.35}) {
    std::int64_t id = task_id_for("srs-k150", d);
    EXPECT_GE(id, 0);
    EXPECT_EQ(static_cast<std::uint64_t>(id), fnv1a_64(task_key("srs-k150", d)) & 0x7fffffffffffffffULL);
  }
}

// ---------------------------------------------------------------- layout
TEST(Plan, LevelsAreBaseThenTargetsAscending) {
  Plan p = make_plan(sweep({150, 152.5, 900}, {0.0}));
  ASSERT_EQ(p.levels.size(), 4u);
  EXPECT_EQ(p.levels[0].level_id, "base");
  EXPECT_TRUE(p.levels[0].is_base);
  EXPECT_TRUE(std::isnan(p.levels[0].target_Nm_per_rad));
  EXPECT_EQ(p.levels[2].level_id, "k152.5");
  EXPECT_EQ(p.levels[2].target_Nm_per_rad, 152.5);
  EXPECT_FALSE(p.levels[3].is_base);
  EXPECT_EQ(make_plan(sweep({150}, {0.0}, false)).levels.front().level_id, "k150");
}

TEST(Plan, ConfigsAreMuscleModelsInSpecOrderOverEveryLevel) {
  Plan p = make_plan(sweep({300}, {0.0}, true, {MuscleModel::Srs, MuscleModel::Hill}));
  std::vector<std::string> ids;
  for (const Config& c : p.configs) ids.push_back(c.config_id);
  EXPECT_EQ(ids, (std::vector<std::string>{"srs-base", "srs-k300", "hill-base", "hill-k300"}));
  EXPECT_EQ(p.configs[3].muscle_model, MuscleModel::Hill);
  EXPECT_EQ(p.levels[p.configs[3].level].level_id, "k300");
}

TEST(Plan, TasksAreConfigMajorWithDisplacementsAscending) {
  Plan p = make_plan(sweep({300}, {-0.1, 0.0, 0.1}));
  ASSERT_EQ(p.tasks.size(), 12u);
  for (std::size_t i = 0; i < p.tasks.size(); ++i) {
    EXPECT_EQ(p.tasks[i].config, i / 3);
    EXPECT_EQ(p.tasks[i].displacement_m, (std::vector<double>{-0.1, 0.0, 0.1})[i % 3]);
    EXPECT_EQ(p.tasks[i].task_id, task_id_for(p.configs[i / 3].config_id, p.tasks[i].displacement_m));
  }
  std::span<const Task> second = tasks_of(p, 1);
  ASSERT_EQ(second.size(), 3u);
  EXPECT_EQ(&second.front(), &p.tasks[3]);
}

TEST(Plan, TheThesisPlanHasTheExpectedCountsAndUniqueIds) {
  Plan p = thesis_plan();
  EXPECT_EQ(p.levels.size(), 17u);
  EXPECT_EQ(p.configs.size(), 34u);
  EXPECT_EQ(p.tasks.size(), 17u * 2u * 21u);
  std::set<std::int64_t> task_ids;
  std::set<std::string> config_ids, level_ids;
  for (const Task& t : p.tasks) {
    EXPECT_GE(t.task_id, 0);
    task_ids.insert(t.task_id);
  }
  for (const Config& c : p.configs) config_ids.insert(c.config_id);
  for (const Level& l : p.levels) level_ids.insert(l.level_id);
  EXPECT_EQ(task_ids.size(), p.tasks.size());
  EXPECT_EQ(config_ids.size(), p.configs.size());
  EXPECT_EQ(level_ids.size(), p.levels.size());
  EXPECT_NE(find_config(p, "srs-k900"), nullptr);
  EXPECT_EQ(tasks_of(p, 33).size(), 21u);
}

TEST(Plan, IdsStayTheSameWhenAxisValuesAreAdded) {
  Plan small = make_plan(sweep({150, 200}, {0.0, 0.1}, false, {MuscleModel::Hill}));
  Plan large = make_plan(sweep({100, 150, 175, 200, 250}, {-0.1, 0.0, 0.05, 0.1}, true, {MuscleModel::Srs, MuscleModel::Hill}));
  for (const Task& t : small.tasks) {
    const std::string& config_id = small.configs[t.config].config_id;
    const Task* same = find_task(large, config_id, t.displacement_m);
    ASSERT_NE(same, nullptr) << config_id << " " << t.displacement_m;
    EXPECT_EQ(same->task_id, t.task_id) << config_id << " " << t.displacement_m;
  }
}

// ---------------------------------------------------------------- lookups
TEST(PlanLookups, FindWhatThePlanHoldsAndNothingElse) {
  Plan p = make_plan(sweep({150, 152.5}, {-0.5, 0.05, 0.5}));
  ASSERT_NE(find_level(p, "k152.5"), nullptr);
  EXPECT_EQ(find_level(p, "k152.5")->target_Nm_per_rad, 152.5);
  EXPECT_EQ(find_level(p, "k152"), nullptr);
  ASSERT_NE(find_config(p, "hill-base"), nullptr);
  EXPECT_EQ(find_config(p, "hill-base")->muscle_model, MuscleModel::Hill);
  EXPECT_EQ(find_config(p, "srs-k153"), nullptr);
  // -0.5 + 11 * 0.05 is not the double 0.05, but is the same displacement at 1e-9.
  const Task* t = find_task(p, "srs-k150", -0.5 + 11 * 0.05);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->displacement_m, 0.05);
  EXPECT_EQ(find_task(p, t->task_id), t);
  EXPECT_EQ(find_task(p, "srs-k150", 0.06), nullptr);
  EXPECT_EQ(find_task(p, "srs-k999", 0.05), nullptr);
  EXPECT_EQ(find_task(p, std::int64_t{12345}), nullptr);
}

}  // namespace
}  // namespace stancesweep::plan
