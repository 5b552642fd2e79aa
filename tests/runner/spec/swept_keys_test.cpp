// Generic axes: any key holding one number or one choice may hold a list or a
// {start, stop, step} range, in the file or with --set.
#include "runner/spec/swept_keys.h"

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "runner/spec/spec_reader.h"
#include "tests/runner/spec/spec_texts.h"

namespace stancesweep::spec {
namespace {

const std::string& kName = test::kSpecName;
using test::read;
using test::read_error;

std::vector<std::string> texts(const SweptKey& axis) {
  std::vector<std::string> out;
  for (const AxisValue& v : axis.values) out.push_back(v.text);
  return out;
}

TEST(SweptKeys, StagesOfTheKeys) {
  EXPECT_EQ(sweepable_stage("perturbation.duration_s"), AxisStage::Task);
  EXPECT_EQ(sweepable_stage("coactivation.activation_exponent"), AxisStage::Level);
  EXPECT_EQ(sweepable_stage("coactivation.min_activation"), AxisStage::Level);
  EXPECT_EQ(sweepable_stage("coactivation.target_joint"), AxisStage::Level);
  EXPECT_EQ(sweepable_stage("rig.contact.stiffness"), AxisStage::Variant);
  EXPECT_EQ(sweepable_stage("rig.limits.knee.upper_limit_deg"), AxisStage::Variant);
  EXPECT_EQ(sweepable_stage("muscles.tendon"), AxisStage::Variant);
  EXPECT_EQ(sweepable_stage("muscles.srs_gamma"), AxisStage::Variant);
  EXPECT_EQ(sweepable_stage("simulation.integrator"), AxisStage::Variant);
  EXPECT_EQ(sweepable_stage("simulation.accuracy"), AxisStage::Variant);
  EXPECT_EQ(sweepable_stage("model.posture_overrides.knee_angle_r"), AxisStage::Variant);
  // Lists already, true/false keys, the model file and unknown keys are not sweepable.
  for (const char* key : {"muscles.models", "perturbation.displacements_m", "coactivation.levels_Nm_per_rad", "coactivation.include_base",
                          "output.trajectories", "model.file", "rig.contact.stifness", "rig.bushings.knee.rotational_stiffness_Nm_per_rad"})
    EXPECT_FALSE(sweepable_stage(key)) << key;
}

TEST(SweptKeys, IdNamesDropTheSection) {
  EXPECT_EQ(axis_id_name("rig.contact.stiffness"), "contact.stiffness");
  EXPECT_EQ(axis_id_name("perturbation.duration_s"), "duration_s");
  EXPECT_EQ(axis_id_name("model.posture_overrides.knee_angle_r"), "posture_overrides.knee_angle_r");
}

TEST(SweptKeys, NumbersPrintShortestWithTheShorterNotation) {
  EXPECT_EQ(number_text(2e8), "2e8");
  EXPECT_EQ(number_text(1e7), "1e7");
  EXPECT_EQ(number_text(0.25), "0.25");
  EXPECT_EQ(number_text(23.4), "23.4");
  EXPECT_EQ(number_text(1e-5), "1e-5");
  EXPECT_EQ(number_text(150000), "1.5e5");
  EXPECT_EQ(number_text(600), "600");
  EXPECT_EQ(number_text(-0.1), "-0.1");
  EXPECT_EQ(number_text(-0.0), "0");
  EXPECT_EQ(number_text(2.5e-12), "2.5e-12");
}

TEST(SweptKeys, ListsInTheFileAreAxes) {
  SweepSpec spec = read(test::minimal_spec_text() + "duration_s = [0.5, 0.25]\n\n[rig.contact]\nstiffness = [2e8, 1e7]\n\n[muscles]\ntendon = [\"rigid\", \"compliant\"]\n");
  ASSERT_EQ(spec.axes.size(), 3u);
  // Sorted by key; values ascending (choices alphabetical); the sections hold the first.
  EXPECT_EQ(spec.axes[0].key, "muscles.tendon");
  EXPECT_EQ(spec.axes[0].stage, AxisStage::Variant);
  EXPECT_EQ(texts(spec.axes[0]), (std::vector<std::string>{"compliant", "rigid"}));
  EXPECT_EQ(spec.axes[1].key, "perturbation.duration_s");
  EXPECT_EQ(spec.axes[1].stage, AxisStage::Task);
  EXPECT_EQ(texts(spec.axes[1]), (std::vector<std::string>{"0.25", "0.5"}));
  EXPECT_EQ(spec.axes[2].key, "rig.contact.stiffness");
  EXPECT_EQ(texts(spec.axes[2]), (std::vector<std::string>{"1e7", "2e8"}));
  EXPECT_EQ(spec.muscles.tendon, TendonMode::Compliant);
  EXPECT_EQ(spec.perturbation.duration_s, 0.25);
  EXPECT_EQ(spec.rig.contact.stiffness, 1e7);
}

TEST(SweptKeys, SetMakesTheSameAxisAsTheFile) {
  SweepSpec in_file = read(test::minimal_spec_text() + "\n[rig.contact]\nstiffness = [1e7, 1e8]\n");
  SweepSpec with_set = read(test::minimal_spec_text(), {"rig.contact.stiffness=[1e8, 1e7]"});
  ASSERT_EQ(with_set.axes.size(), 1u);
  EXPECT_EQ(with_set.axes, in_file.axes);
  EXPECT_EQ(with_set.sha256, in_file.sha256);  // the same study, however typed
  SweepSpec srs = read(test::minimal_spec_text(), {"muscles.srs_gamma=[20, 23.4]", "muscles.tendon=[\"compliant\",\"rigid\"]"});
  ASSERT_EQ(srs.axes.size(), 2u);
  EXPECT_EQ(texts(srs.axes[0]), (std::vector<std::string>{"20", "23.4"}));
}

TEST(SweptKeys, RangesExpandOnTheDecimalGrid) {
  SweepSpec spec = read(test::minimal_spec_text(), {"perturbation.duration_s={start = 0.25, stop = 0.5, step = 0.05}"});
  ASSERT_EQ(spec.axes.size(), 1u);
  EXPECT_EQ(texts(spec.axes[0]), (std::vector<std::string>{"0.25", "0.3", "0.35", "0.4", "0.45", "0.5"}));
  SweepSpec integers = read(test::minimal_spec_text(), {"coactivation.max_iterations={start = 100, stop = 300, step = 100}"});
  ASSERT_EQ(integers.axes.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<std::int64_t>(integers.axes[0].values[0].value));
  EXPECT_EQ(texts(integers.axes[0]), (std::vector<std::string>{"100", "200", "300"}));
}

TEST(SweptKeys, CanonicalTextReadsBackToTheSameStudy) {
  SweepSpec spec = read(test::minimal_spec_text(), {"rig.contact.stiffness=[1e7, 1e8]", "coactivation.max_iterations=[200, 100.0]",
                                                     "model.posture_overrides.knee_angle_r=[-10, -20]"});
  EXPECT_NE(spec.effective_toml.find("stiffness = [10000000.0, 100000000.0]"), std::string::npos) << spec.effective_toml;
  EXPECT_NE(spec.effective_toml.find("max_iterations = [100, 200]"), std::string::npos) << spec.effective_toml;
  SweepSpec again = read_spec_text(spec.effective_toml, kName);
  EXPECT_EQ(again.sha256, spec.sha256);
  EXPECT_EQ(again.axes, spec.axes);
}

TEST(SweptKeys, SpecAtGivesEachCombination) {
  SweepSpec spec = read(test::minimal_spec_text(), {"rig.contact.stiffness=[1e7, 1e8]", "muscles.tendon=[\"compliant\",\"rigid\"]"});
  SweepSpec point = spec_at(spec, {1, 1});  // muscles.tendon, rig.contact.stiffness
  EXPECT_EQ(point.muscles.tendon, TendonMode::Rigid);
  EXPECT_EQ(point.rig.contact.stiffness, 1e8);
  EXPECT_TRUE(point.axes.empty());
  EXPECT_EQ(point.sha256, spec.sha256);  // the study's identity
  EXPECT_EQ(spec_at(spec, {0, 0}).rig.contact.stiffness, 1e7);
  EXPECT_THROW(spec_at(spec, {0}), std::invalid_argument);
}

TEST(SweptKeys, BadValuesAreReportedAtTheirAxis) {
  InputError negative = read_error(test::minimal_spec_text(), {"rig.contact.stiffness=[1e7, -1]"});
  EXPECT_EQ(negative.where().file, "--set rig.contact.stiffness=[1e7, -1]");
  EXPECT_EQ(negative.where().key, "rig.contact.stiffness");
  EXPECT_NE(negative.problem().find("-1"), std::string::npos) << negative.problem();
  EXPECT_NE(negative.problem().find("at least"), std::string::npos) << negative.problem();  // the key's lower bound

  InputError choice = read_error(test::minimal_spec_text() + "\n[muscles]\ntendon = [\"compliant\", \"stiff\"]\n");
  EXPECT_EQ(choice.where().line, 8);
  EXPECT_NE(choice.problem().find("stiff"), std::string::npos) << choice.problem();

  InputError twice = read_error(test::minimal_spec_text(), {"rig.contact.stiffness=[1e7, 10000000]"});
  EXPECT_NE(twice.problem().find("listed twice"), std::string::npos) << twice.problem();

  InputError empty = read_error(test::minimal_spec_text(), {"perturbation.duration_s=[]"});
  EXPECT_NE(empty.problem().find("empty"), std::string::npos) << empty.problem();

  InputError not_scalar = read_error(test::minimal_spec_text(), {"perturbation.duration_s=[[0.1]]"});
  EXPECT_EQ(not_scalar.where().key, "perturbation.duration_s[0]");

  InputError bad_range = read_error(test::minimal_spec_text(), {"perturbation.duration_s={start = 0.5, stop = 0.25, step = 0.05}"});
  EXPECT_NE(bad_range.problem().find("below start"), std::string::npos) << bad_range.problem();

  // A key that cannot be swept still says what it expected.
  InputError models = read_error(test::minimal_spec_text(), {"model.solve_equilibrium=[true, false]"});
  EXPECT_NE(models.problem().find("true or false"), std::string::npos) << models.problem();
}

}  // namespace
}  // namespace stancesweep::spec
