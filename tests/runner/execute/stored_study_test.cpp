// What resume checks: the stored specification, the model, extensions, the store's tables.
#include "runner/execute/stored_study.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/input_error.h"
#include "runner/execute/study_definition.h"
#include "runner/plan/plan.h"
#include "runner/spec/spec_reader.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

const simulate::TrajectoryLayout kLayout{{"q"}, {"m1", "m2"}, 4, 5, false};

results::StudyDefinition definition_of(const spec::SweepSpec& spec) {
  return execute::make_study_definition(spec, plan::make_plan(spec), kLayout, "test");
}

// The InputError's key, or "" if `call` did not throw one.
template <typename Call>
std::string refused_key(Call call, std::string* message = nullptr) {
  try {
    call();
  } catch (const InputError& e) {
    if (message) *message = e.what();
    return e.where().key.empty() ? "(no key)" : e.where().key;
  }
  return "";
}

TEST(StoredSpec, ReadsBackTheStudyTheStoreRecords) {
  std::string dir = temp_dir("stored-spec");
  spec::SweepSpec spec = spec::read_spec_file(write_dry_spec(dir, "study.toml"), {"simulation.t_end_s=1.5"});
  results::Provenance stored = definition_of(spec).provenance;
  spec::SweepSpec back = execute::stored_spec(stored, "store.h5");
  EXPECT_EQ(back.sha256, spec.sha256);
  EXPECT_EQ(back.simulation.t_end_s, 1.5);
  EXPECT_EQ(back.perturbation.displacements_m, spec.perturbation.displacements_m);
  EXPECT_EQ(back.model.resolved_file, spec.model.resolved_file);
}

TEST(StoredSpec, ASpecificationThatReadsBackDifferentlyIsRefused) {
  std::string dir = temp_dir("stored-spec-hash");
  results::Provenance stored = definition_of(spec::read_spec_file(write_dry_spec(dir, "study.toml"))).provenance;
  stored.spec_sha256 = std::string(64, '0');
  std::string message;
  EXPECT_EQ(refused_key([&] { execute::stored_spec(stored, "store.h5"); }, &message), "study/effective_toml");
  EXPECT_NE(message.find("store.h5"), std::string::npos);
}

TEST(StoredSpec, ARelativeModelPathResolvesFromTheRecordedSpecificationsFolder) {
  std::string dir = temp_dir("stored-spec-relative");
  std::filesystem::create_directories(dir + "/models");
  std::filesystem::copy_file(source_path("models/gait2354.osim"), dir + "/models/leg.osim");
  write_text(dir + "/study.toml", "[model]\nfile = \"models/leg.osim\"\n[perturbation]\ndisplacements_m = [0.1]\n");
  results::Provenance stored = definition_of(spec::read_spec_file(dir + "/study.toml")).provenance;
  EXPECT_EQ(execute::stored_spec(stored, "store.h5").model.resolved_file, dir + "/models/leg.osim");
  std::filesystem::remove(dir + "/models/leg.osim");
  std::string message;
  EXPECT_EQ(refused_key([&] { execute::stored_spec(stored, "store.h5"); }, &message), "model.file");
  EXPECT_NE(message.find("resume from the folder the sweep was started in"), std::string::npos);
}

TEST(RequireSameModel, AChangedModelFileIsRefused) {
  std::string dir = temp_dir("stored-model");
  std::filesystem::copy_file(source_path("models/gait2354.osim"), dir + "/leg.osim");
  write_text(dir + "/study.toml", "[model]\nfile = \"leg.osim\"\n[perturbation]\ndisplacements_m = [0.1]\n");
  spec::SweepSpec spec = spec::read_spec_file(dir + "/study.toml");
  results::Provenance stored = definition_of(spec).provenance;
  execute::require_same_model(spec, stored, "store.h5");
  write_text(dir + "/leg.osim", read_text(dir + "/leg.osim") + "<!-- edited -->\n");
  std::string message;
  EXPECT_EQ(refused_key([&] { execute::require_same_model(spec, stored, "store.h5"); }, &message), "model.file");
  EXPECT_NE(message.find(stored.model_sha256), std::string::npos);
}

spec::SweepSpec spec_with(const std::string& dir, const std::string& name, const DryStudy& study, const std::vector<std::string>& overrides = {}) {
  return spec::read_spec_file(write_dry_spec(dir, name, study), overrides);
}

TEST(RequireOnlyAddedAxisValues, AddedLevelsDisplacementsAndModelsAreAccepted) {
  std::string dir = temp_dir("extension-accepted");
  spec::SweepSpec stored = spec_with(dir, "old.toml", {{300}, {0.0, 0.1}}, {"muscles.models=[\"srs\"]", "coactivation.include_base=false"});
  spec::SweepSpec extended = spec_with(dir, "new.toml", {{300, 600}, {-0.1, 0.0, 0.1}});
  EXPECT_EQ(refused_key([&] { execute::require_only_added_axis_values(stored, extended); }), "");
}

TEST(RequireOnlyAddedAxisValues, OtherChangesAreRefusedNamingTheKey) {
  std::string dir = temp_dir("extension-changed");
  spec::SweepSpec stored = spec_with(dir, "old.toml", {});
  std::string message;
  EXPECT_EQ(refused_key([&] { execute::require_only_added_axis_values(stored, spec_with(dir, "a.toml", {}, {"simulation.t_end_s=3"})); },
                        &message),
            "simulation.t_end_s");
  EXPECT_NE(message.find("may only add"), std::string::npos);
  EXPECT_EQ(refused_key([&] { execute::require_only_added_axis_values(stored, spec_with(dir, "b.toml", {}, {"rig.platform.size_m=2"})); }),
            "rig.platform.size_m");
}

TEST(RequireOnlyAddedAxisValues, RemovedValuesAreRefused) {
  std::string dir = temp_dir("extension-removed");
  spec::SweepSpec stored = spec_with(dir, "old.toml", {{300, 600}, {0.0, 0.1}});
  std::string message;
  EXPECT_EQ(refused_key([&] { execute::require_only_added_axis_values(stored, spec_with(dir, "a.toml", {{300, 600}, {0.0, 0.2}})); }, &message),
            "perturbation.displacements_m");
  EXPECT_NE(message.find("0.1 m"), std::string::npos);
  EXPECT_EQ(refused_key([&] { execute::require_only_added_axis_values(stored, spec_with(dir, "b.toml", {{300}, {0.0, 0.1}})); }),
            "coactivation.levels_Nm_per_rad");
  EXPECT_EQ(refused_key([&] {
              execute::require_only_added_axis_values(stored, spec_with(dir, "c.toml", {{300, 600}, {0.0, 0.1}}, {"muscles.models=[\"hill\"]"}));
            }),
            "muscles.models");
  EXPECT_EQ(refused_key([&] {
              execute::require_only_added_axis_values(stored,
                                                     spec_with(dir, "d.toml", {{300, 600}, {0.0, 0.1}}, {"coactivation.include_base=false"}));
            }),
            "coactivation.include_base");
}

TEST(RequireSameStudy, AStoreOfAnotherStudyIsRefused) {
  std::string dir = temp_dir("same-study");
  results::StudyDefinition planned = definition_of(spec_with(dir, "a.toml", {}));
  execute::require_same_study(planned, planned, "store.h5");
  results::StudyDefinition fewer_tasks = planned;
  fewer_tasks.tasks.pop_back();
  EXPECT_EQ(refused_key([&] { execute::require_same_study(fewer_tasks, planned, "store.h5"); }), "(no key)");
  results::StudyDefinition longer = planned;
  longer.keep_trajectories = true;
  planned.keep_trajectories = true;
  longer.trajectory_layout.max_samples += 1;
  EXPECT_EQ(refused_key([&] { execute::require_same_study(longer, planned, "store.h5"); }), "(no key)");
}

}  // namespace
}  // namespace stancesweep::test
