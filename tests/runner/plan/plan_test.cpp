#include "runner/plan/plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/common/input_error.h"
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

// ---------------------------------------------------------------- generic axes
Plan quick_with(const std::vector<std::string>& overrides) {
  std::vector<std::string> all{"model.file=" + test::reference_model("gait2354_simbody.osim")};
  all.insert(all.end(), overrides.begin(), overrides.end());
  return make_plan(spec::read_spec_file(test::source_path("examples/quick.toml"), all));
}

std::vector<std::string> config_ids(const Plan& p) {
  std::vector<std::string> ids;
  for (const Config& c : p.configs) ids.push_back(c.config_id);
  return ids;
}

TEST(PlanAxes, WithoutAxesTheIdsAreTheQuickExamplesOwn) {
  Plan p = quick_with({});
  EXPECT_TRUE(p.axes.empty());
  ASSERT_EQ(p.variants.size(), 1u);
  EXPECT_EQ(p.variants[0].suffix, "");
  EXPECT_EQ(config_ids(p), (std::vector<std::string>{"hill-base", "hill-k300", "hill-k600", "srs-base", "srs-k300", "srs-k600"}));
  // The task ids hash the configuration id and the displacement, as before axes existed.
  EXPECT_EQ(find_task(p, "srs-k600", 0.1)->task_id, task_id_for("srs-k600", 0.1));
}

TEST(PlanAxes, AVariantAxisMakesOneVariantPerValueAndNamesIt) {
  Plan p = quick_with({"rig.contact.stiffness=[1e7, 2e8]"});
  ASSERT_EQ(p.variants.size(), 2u);
  EXPECT_EQ(p.variants[1].suffix, "-contact.stiffness=2e8");
  ASSERT_EQ(p.levels.size(), 6u);  // 3 levels per variant
  EXPECT_EQ(p.levels[5].level_id, "k600-contact.stiffness=2e8");
  EXPECT_EQ(p.levels[5].target_id, "k600");
  EXPECT_EQ(p.levels[5].variant, 1u);
  EXPECT_NE(find_config(p, "srs-k600-contact.stiffness=2e8"), nullptr);
  EXPECT_NE(find_config(p, "hill-base-contact.stiffness=1e7"), nullptr);
  EXPECT_EQ(p.configs.size(), 12u);
  EXPECT_EQ(p.tasks.size(), 60u);
  EXPECT_EQ(swept_values(p, find_config(p, "srs-k600-contact.stiffness=2e8")->axis_values),
            (std::vector<std::pair<std::string, std::string>>{{"rig.contact.stiffness", "2e8"}}));
}

TEST(PlanAxes, ALevelAxisAddsLevelsOnTheSameVariant) {
  Plan p = quick_with({"coactivation.activation_exponent=[2, 3]"});
  EXPECT_EQ(p.variants.size(), 1u);
  EXPECT_EQ(p.levels.size(), 6u);
  EXPECT_EQ(p.levels[3].level_id, "base-activation_exponent=3");
  EXPECT_EQ(p.configs.size(), 12u);
}

TEST(PlanAxes, ATaskAxisAddsConfigurationsButNoLevels) {
  Plan p = quick_with({"perturbation.duration_s=[0.25, 0.5]"});
  EXPECT_EQ(p.variants.size(), 1u);
  EXPECT_EQ(p.levels.size(), 3u);
  ASSERT_EQ(p.configs.size(), 12u);
  EXPECT_EQ(p.configs[0].config_id, "hill-base-duration_s=0.25");
  EXPECT_EQ(p.configs[1].config_id, "hill-base-duration_s=0.5");
  EXPECT_EQ(p.configs[0].level, p.configs[1].level);
}

TEST(PlanAxes, ThePlanIsTheProductOfAllAxesWithUniqueIds) {
  Plan p = quick_with({"rig.contact.stiffness=[1e7, 1e8]", "muscles.tendon=[\"compliant\",\"rigid\"]",
                       "perturbation.duration_s=[0.25,0.5]", "coactivation.min_activation=[0.01, 0.02]"});
  EXPECT_EQ(p.variants.size(), 4u);
  EXPECT_EQ(p.levels.size(), 4u * 2u * 3u);
  EXPECT_EQ(p.configs.size(), 2u * p.levels.size() * 2u);
  EXPECT_EQ(p.tasks.size(), p.configs.size() * 5u);
  std::vector<std::string> all_ids = config_ids(p);
  std::set<std::string> ids(all_ids.begin(), all_ids.end());
  EXPECT_EQ(ids.size(), p.configs.size());
  // The axes in key order: coactivation, muscles, perturbation, rig.
  EXPECT_TRUE(ids.contains("srs-k600-min_activation=0.02-tendon=rigid-duration_s=0.5-contact.stiffness=1e8")) << *ids.begin();
}

TEST(PlanAxes, AddingAValueKeepsTheOldIds) {
  Plan small = quick_with({"rig.contact.stiffness=[1e7, 1e8]"});
  Plan large = quick_with({"rig.contact.stiffness=[1e7, 1e8, 1e9]"});
  for (const Task& t : small.tasks) {
    const Task* same = find_task(large, small.configs[t.config].config_id, t.displacement_m);
    ASSERT_NE(same, nullptr) << small.configs[t.config].config_id;
    EXPECT_EQ(same->task_id, t.task_id);
  }
  EXPECT_EQ(large.tasks.size(), small.tasks.size() * 3 / 2);
}

TEST(PlanAxes, AValueThatContradictsAnotherAxisIsAnInputError) {
  // Each value reads with the other axes at their first value: dynamic 0.9 > static 0.85.
  try {
    quick_with({"rig.contact.static_friction=[0.85, 1.0]", "rig.contact.dynamic_friction=[0.5, 0.9]"});
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "rig.contact.dynamic_friction");
    EXPECT_NE(e.problem().find("axis value 0.9"), std::string::npos) << e.problem();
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

// The limit is counted before anything is built: a plan just over it is refused
// at once, naming the key that multiplies it, and one exactly at it is built.
TEST(Plan, RefusesMoreTasksThanTheLimitNamingTheDisplacements) {
  // 2 muscle models x 50 levels x 100,001 displacements = 10,000,100 tasks.
  std::vector<double> levels, displacements;
  for (int k = 0; k < 50; ++k) levels.push_back(100 + k);
  for (int i = 0; i <= 100'000; ++i) displacements.push_back(-0.5 + i * 1e-5);
  try {
    make_plan(sweep(levels, displacements, false));
    FAIL() << "a plan over the limit was built";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "perturbation.displacements_m");
    EXPECT_NE(e.problem().find("100 configurations x 100001 displacements = 10000100 tasks"), std::string::npos) << e.problem();
    EXPECT_NE(e.problem().find("at most 10000000 tasks"), std::string::npos) << e.problem();
  }
  displacements.pop_back();
  EXPECT_EQ(make_plan(sweep(levels, displacements, false)).tasks.size(), kMaxPlanTasks);
}

}  // namespace
}  // namespace stancesweep::plan
