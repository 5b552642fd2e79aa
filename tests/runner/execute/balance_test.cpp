// Which coordinates are balanced, and how ([model] locked_coordinates,
// [coactivation] actuated_coordinates and reserves), on the quick example's
// gait2354 with its real physics: for every choice the initial state at D = 0 is
// an exact equilibrium and the model stands; bad choices are specification
// errors naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/common/input_error.h"
#include "core/common/simbody.h"
#include "core/rig/posture.h"
#include "runner/spec/spec_reader.h"
#include "core/study/stance_study.h"
#include "runner/study_settings.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

using study::LevelOutcome;
using study::StancePhysics;
using study::TaskOutcome;

const std::atomic<bool> kNotCancelled{false};

struct Case {
  const char* name;
  std::vector<std::string> overrides;
};

const Case kCases[] = {
    {"default", {}},
    {"locked_subtalar", {"model.locked_coordinates=[\"subtalar_angle_r\", \"subtalar_angle_l\"]"}},
    {"actuated_subtalar", {"coactivation.actuated_coordinates=[\"subtalar_angle_r\", \"subtalar_angle_l\"]"}},
    {"subtalar_reserves", {"coactivation.reserves={subtalar_angle_r = 0.5, subtalar_angle_l = 0.5}"}},
};

struct Study {
  explicit Study(const Case& c)
      : spec(spec::read_spec_file(source_path("examples/quick.toml"), c.overrides)),
        plan(plan::make_plan(spec)),
        physics(runner::variant_settings(spec), runner::study_model(spec), runner::muscle_models_used(plan)),
        base(physics.optimise(*plan::find_level(plan, "base"))) {}
  spec::SweepSpec spec;
  plan::Plan plan;
  StancePhysics physics;
  LevelOutcome base;
};

class Balance : public ::testing::TestWithParam<Case> {};

// Largest |udot| over every coordinate (locked ones included: their constraint
// holds them) at the initial state, t = -0.25 s.
double largest_acceleration(const StancePhysics& physics, spec::MuscleModel mm, const std::vector<double>& activations,
                            std::string& where) {
  const simulate::StanceModel& model = *physics.stance_model(mm);
  SimTK::State state = physics.initial_state(mm, activations, 0.0);
  EXPECT_EQ(state.getTime(), -0.25);
  model.system().system().realize(state, SimTK::Stage::Acceleration);
  const model::Model& m = model.system().model();
  double worst = 0.0;
  for (std::size_t c = 0; c < m.coordinates.size(); ++c) {
    const double a = std::abs(state.getUDot()[model.system().u_index(state, int(c))]);
    if (a > worst) {
      worst = a;
      where = m.coordinates[c].name;
    }
  }
  return worst;
}

TEST_P(Balance, TheInitialStateIsAnExactEquilibriumAndTheModelStandsTwoSeconds) {
  const Study s(GetParam());
  ASSERT_TRUE(s.base.ok) << s.base.error;
  const optimize::StandingEquilibrium& eq = s.physics.equilibrium();
  ASSERT_TRUE(eq.converged) << eq.message;
  EXPECT_LT(std::abs(eq.com_offset_m[0]), 1e-9);  // the lean at the ankles works for every choice
  for (spec::MuscleModel mm : {spec::MuscleModel::Hill, spec::MuscleModel::Srs}) {
    std::string where;
    const double worst = largest_acceleration(s.physics, mm, s.base.activations, where);
    std::cout << GetParam().name << " " << spec::to_string(mm) << ": largest |udot| at t = -0.25 s " << worst << " (" << where << ")\n";
    // The bound: rows are met to 1e-11 N m and the root to 1e-10 N; the
    // smallest inertias (feet, ~1e-3 kg m^2) turn that into ~1e-8 at most.
    EXPECT_LT(worst, 1e-9) << GetParam().name << " " << spec::to_string(mm) << ": " << where;
  }
  for (const char* config : {"hill-base", "srs-base"}) {
    const TaskOutcome out = s.physics.simulate(*plan::find_config(s.plan, config), s.base, 0.0, kNotCancelled);
    ASSERT_TRUE(out.ok) << config << ": " << out.error;
    std::cout << GetParam().name << " " << config << " at D = 0: T = " << out.time_to_fall_s << " s\n";
    EXPECT_FALSE(out.fell) << GetParam().name << " " << config << " fell at " << out.time_to_fall_s << " s";
    EXPECT_EQ(out.time_to_fall_s, 2.0) << GetParam().name << " " << config;
  }
}

INSTANTIATE_TEST_SUITE_P(Coordinates, Balance, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// Bad choices are specification errors naming the key (read, or checked against the model).
std::string error_of(const std::vector<std::string>& overrides) {
  try {
    const spec::SweepSpec spec = spec::read_spec_file(source_path("examples/quick.toml"), overrides);
    StancePhysics physics(runner::variant_settings(spec), runner::study_model(spec), runner::muscle_models_used(plan::make_plan(spec)));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(BalanceSpecification, BadCoordinateChoicesAreErrorsNamingTheKey) {
  const std::string unknown = error_of({"model.locked_coordinates=[\"subtalar_angl_r\"]"});
  EXPECT_NE(unknown.find("model.locked_coordinates"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("did you mean \"subtalar_angle_r\""), std::string::npos) << unknown;
  const std::string both = error_of({"model.locked_coordinates=[\"subtalar_angle_r\"]",
                                     "coactivation.actuated_coordinates=[\"subtalar_angle_r\"]"});
  EXPECT_NE(both.find("coactivation.actuated_coordinates"), std::string::npos) << both;
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  const std::string negative = error_of({"coactivation.reserves={subtalar_angle_r = -1}"});
  EXPECT_NE(negative.find("coactivation.reserves.subtalar_angle_r"), std::string::npos) << negative;
  const std::string root = error_of({"coactivation.actuated_coordinates=[\"pelvis_tilt\"]"});
  EXPECT_NE(root.find("root joint"), std::string::npos) << root;
  const std::string unspanned = error_of({"coactivation.reserves={mtp_angle_r = 1}"});
  EXPECT_NE(unspanned.find("no muscle spans"), std::string::npos) << unspanned;
  const std::string twice = error_of({"coactivation.actuated_coordinates=[\"subtalar_angle_r\"]",
                                      "coactivation.reserves={subtalar_angle_r = 1}"});
  EXPECT_NE(twice.find("coactivation.reserves"), std::string::npos) << twice;
  const std::string not_a_list = error_of({"model.locked_coordinates=\"subtalar_angle_r\""});
  EXPECT_NE(not_a_list.find("expected a list of strings"), std::string::npos) << not_a_list;
}

// The keys are absent from the canonical specification when empty: existing
// studies keep their identity.
TEST(BalanceSpecification, EmptyChoicesLeaveTheStudysIdentity) {
  const spec::SweepSpec plain = spec::read_spec_file(source_path("examples/quick.toml"), {});
  const spec::SweepSpec empty = spec::read_spec_file(source_path("examples/quick.toml"),
                                                     {"model.locked_coordinates=[]", "coactivation.actuated_coordinates=[]",
                                                      "coactivation.reserves={}"});
  EXPECT_EQ(plain.sha256, empty.sha256);
  const spec::SweepSpec locked = spec::read_spec_file(source_path("examples/quick.toml"), {kCases[1].overrides});
  EXPECT_NE(plain.sha256, locked.sha256);
  EXPECT_NE(locked.effective_toml.find("locked_coordinates = ["), std::string::npos) << locked.effective_toml;
  EXPECT_EQ(plain.effective_toml.find("locked_coordinates"), std::string::npos) << plain.effective_toml;
}

// An actuated subtalar's torque is what the muscles leave: with the subtalar
// rows out of the program the ankle muscles are no longer pinned by them.
TEST(BalanceLevels, AnActuatedCoordinatesTorqueIsReportedAndClosesItsRow) {
  const Study s(kCases[2]);
  const plan::Level& k600 = *plan::find_level(s.plan, "k600");
  const LevelOutcome level = s.physics.optimise(k600);
  ASSERT_TRUE(level.ok) << level.error;
  const optimize::LevelSolution sol = optimize::optimise_level(s.physics.reference_model().system().model(),
                                                               s.physics.static_posture(),
                                                               optimize::StiffnessTarget{s.physics.level_settings(runner::coactivation_settings(s.spec)).target_coordinates, 600.0},
                                                               s.physics.optimisation_settings());
  ASSERT_EQ(sol.joint_torques.size(), 2u);
  EXPECT_EQ(sol.joint_torques[0].name, "subtalar_angle_r");
  for (const optimize::ConstraintDiagnostics& c : sol.constraints) EXPECT_EQ(c.name.find("subtalar"), std::string::npos) << c.name;
  // The actuator's torque balances the subtalar exactly: the initial state's acceleration there vanishes.
  std::string where;
  EXPECT_LT(largest_acceleration(s.physics, spec::MuscleModel::Hill, sol.activations, where), 1e-9) << where;
  std::cout << "actuated subtalar, k600: torques " << sol.joint_torques[0].torque_Nm << ", " << sol.joint_torques[1].torque_Nm
            << " N m; ankle stiffness (SRS) " << level.ankle_stiffness_srs << " Nm/rad\n";
}

// method.md 2.2's posture optimisation: the knee as given, hip angles chosen to
// minimise the joint torques, every trial a standing equilibrium with the COM over
// the BOS centroid and the feet flat.
TEST(PostureOptimisation, LowersTheJointTorquesWithTheKneeAsGivenAndIsTheStudysPosture) {
  const Study nominal(kCases[0]);
  const Study s(Case{"optimised", {"model.optimise_posture=true"}});
  const auto& po = s.physics.posture_optimisation();
  ASSERT_TRUE(po.has_value());
  ASSERT_TRUE(po->converged) << po->message;
  const optimize::StandingEquilibrium& eq = s.physics.equilibrium();
  ASSERT_TRUE(eq.converged) << eq.message;
  EXPECT_LE(eq.residual, 1e-9);                    // the pelvis residual, N or N m: PostureOptions::equilibrium_tolerance
  EXPECT_LT(std::abs(eq.com_offset_m[0]), 1e-9);   // COM over the BOS centroid (x), m
  EXPECT_LT(std::abs(eq.cop_m[0] - eq.com_m[0]), 1e-6);  // the COP under the COM (zero tipping moment), m
  EXPECT_LT(po->objective_Nm2, po->nominal_objective_Nm2);
  const model::Model& m = s.physics.reference_model().system().model();
  for (const char* knee : {"knee_angle_r", "knee_angle_l"}) {
    const int c = *m.find_coordinate(knee);
    EXPECT_EQ(eq.q[c], nominal.physics.posture_q()[c]) << knee;  // fixed, exactly
  }
  // The table of docs/optimisation.md: method.md 2.2's angles, the product's
  // default posture (lean at the ankles), the optimised one.
  std::cout << "posture optimisation: " << po->iterations << " iterations, sum of squared joint torques "
            << po->nominal_objective_Nm2 << " -> " << po->objective_Nm2 << " N^2 m^2, gradient " << po->gradient_norm
            << " N^2 m^2/rad, " << po->free_groups << " angles chosen; " << po->note << "\n";
  // Hip flexion is always chosen; adduction too unless the muscles cannot hold
  // that optimum (gait2354 has no evertor: docs/optimisation.md), which the note says.
  ASSERT_GE(po->free_groups, 1);
  EXPECT_EQ(po->free_groups == 2, po->note.empty()) << po->note;
  // A stationary point: the objective's gradient is at the noise of the
  // differenced equilibria (1e-4 N m/rad in each torque, times torques of ~30 N m).
  EXPECT_LT(po->gradient_norm, 1e-2);
  const double deg = 180.0 / M_PI;
  const std::vector<double> method = rig::initial_posture(m, "stance", {});
  for (const char* name : {"pelvis_tilt", "pelvis_list", "pelvis_rotation", "hip_flexion_r", "hip_adduction_r", "hip_rotation_r",
                           "knee_angle_r", "ankle_angle_r", "subtalar_angle_r", "lumbar_extension"}) {
    const int c = *m.find_coordinate(name);
    std::cout << "  " << name << ": method " << method[c] * deg << ", default " << nominal.physics.posture_q()[c] * deg
              << ", optimised " << eq.q[c] * deg << " (" << (eq.q[c] - method[c]) * deg << ") deg\n";
  }
  for (std::size_t k = 0; k < po->torque_coordinates.size(); ++k)
    std::cout << "  torque " << m.coordinates[po->torque_coordinates[k]].name << " " << po->torques_Nm[k] << " N m\n";
  // Usable as the study's posture: its base level solves and the model stands at D = 0.
  ASSERT_TRUE(s.base.ok) << s.base.error;
  std::string where;
  EXPECT_LT(largest_acceleration(s.physics, spec::MuscleModel::Hill, s.base.activations, where), 1e-9) << where;
  const TaskOutcome out = s.physics.simulate(*plan::find_config(s.plan, "srs-base"), s.base, 0.0, kNotCancelled);
  ASSERT_TRUE(out.ok) << out.error;
  std::cout << "optimised posture, srs-base at D = 0: T = " << out.time_to_fall_s << " s\n";
  EXPECT_EQ(out.time_to_fall_s, 2.0);
}

}  // namespace
}  // namespace stancesweep::test
