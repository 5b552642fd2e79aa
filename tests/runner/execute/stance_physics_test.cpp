// The real physics behind core/study/study.h (core/study/stance_study.cpp) on the
// quick example's gait2354 model: what it builds once, a level's optimisation,
// simulations that repeat bit for bit on one or two threads, and bad inputs that
// fail with a reason instead of an exception.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>

#include "core/common/input_error.h"
#include "core/model/osim_reader.h"
#include "core/simulate/perturbation.h"
#include "core/simulate/stability.h"
#include "runner/spec/spec_reader.h"
#include "core/study/stance_study.h"
#include "tests/support/test_paths.h"
#include "runner/study_settings.h"

namespace stancesweep::test {
namespace {

using study::LevelOutcome;
using study::StancePhysics;
using study::TaskOutcome;

const std::atomic<bool> kNotCancelled{false};

struct Study {
  spec::SweepSpec spec;
  plan::Plan plan;
  std::unique_ptr<StancePhysics> physics;
};

Study make_setup(const std::vector<std::string>& overrides = {}) {
  Study s;
  s.spec = spec::read_spec_file(source_path("examples/quick.toml"), overrides);
  s.plan = plan::make_plan(s.spec);
  s.physics = std::make_unique<StancePhysics>(runner::variant_settings(s.spec), runner::study_model(s.spec), runner::muscle_models_used(s.plan));
  return s;
}

// The quick example as it is, with its base level solved once.
struct Quick {
  Study setup = make_setup();
  LevelOutcome base = setup.physics->optimise(*plan::find_level(setup.plan, "base"));
  const plan::Config& config(const char* id) const { return *plan::find_config(setup.plan, id); }
};

const Quick& quick() {
  static const Quick* q = new Quick;
  return *q;
}

// Bit-for-bit equality, NaN padding included.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_identical(const TaskOutcome& a, const TaskOutcome& b) {
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.error, b.error);
  EXPECT_EQ(std::memcmp(&a.time_to_fall_s, &b.time_to_fall_s, sizeof(double)), 0) << a.time_to_fall_s << " vs " << b.time_to_fall_s;
  EXPECT_EQ(a.fell, b.fell);
  EXPECT_EQ(std::memcmp(&a.stability_index, &b.stability_index, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.com_excursion_max_m, &b.com_excursion_max_m, sizeof(double)), 0);
  EXPECT_EQ(a.integrator_steps, b.integrator_steps);
  const simulate::Trajectory &p = a.trajectory, &q = b.trajectory;
  EXPECT_EQ(p.samples, q.samples);
  EXPECT_TRUE(same_bits(p.time_s, q.time_s));
  EXPECT_TRUE(same_bits(p.q, q.q));
  EXPECT_TRUE(same_bits(p.u, q.u));
  EXPECT_TRUE(same_bits(p.com_m, q.com_m));
  EXPECT_TRUE(same_bits(p.com_velocity_m_per_s, q.com_velocity_m_per_s));
  EXPECT_TRUE(same_bits(p.platform_m, q.platform_m));
  EXPECT_TRUE(same_bits(p.bos_m, q.bos_m));
  EXPECT_EQ(p.bos_vertices, q.bos_vertices);
  EXPECT_TRUE(same_bits(p.contact_force_N, q.contact_force_N));
  EXPECT_TRUE(same_bits(p.cop_m, q.cop_m));
}

TEST(StancePhysics, AcceptsExactlyTheIntegratorsTheSimulationKnows) {
  std::vector<std::string> spec_names(spec::kIntegrators.begin(), spec::kIntegrators.end());
  EXPECT_EQ(spec_names, simulate::integrator_names());
}

TEST(StancePhysics, BuildsOneStanceModelPerMuscleModelOnASolvedStandingEquilibrium) {
  const StancePhysics& p = *quick().setup.physics;
  ASSERT_NE(p.stance_model(spec::MuscleModel::Hill), nullptr);
  ASSERT_NE(p.stance_model(spec::MuscleModel::Srs), nullptr);
  EXPECT_EQ(&p.reference_model(), p.stance_model(spec::MuscleModel::Hill));
  const optimize::StandingEquilibrium& eq = p.equilibrium();
  ASSERT_TRUE(eq.converged) << eq.message;
  EXPECT_LE(eq.residual, 1e-10);  // N or N m: the solver's own tolerance
  // The mtp joints, which no muscle spans, are locked; 23 - 6 root - 2 locked are balanced.
  const model::Model& m = p.reference_model().system().model();
  std::vector<std::string> locked;
  for (const model::Coordinate& c : m.coordinates)
    if (c.locked) locked.push_back(c.name);
  EXPECT_EQ(locked, (std::vector<std::string>{"mtp_angle_r", "mtp_angle_l"}));
  EXPECT_EQ(p.static_posture().equilibrium_coordinates.size(), 15u);
  EXPECT_EQ(p.static_posture().q, p.posture_q());
  std::cout << "equilibrium: residual " << eq.residual << ", tilt change " << eq.tilt_change_rad * 180 / M_PI
            << " deg, COM " << eq.com_m << ", COP " << eq.cop_m << ", BOS centroid (" << eq.bos_centroid_m[0] << ", "
            << eq.bos_centroid_m[1] << ")\n";
}

// [model] com_over_bos = "ankle" (the default) leans the body at the ankles so
// that the COM is over the BOS centroid (docs/optimisation.md); "none" keeps the
// posture's joint angles, with the COM 5.7 cm behind the centroid.
TEST(StancePhysics, TheComStandsOverTheBosCentroidUnlessTurnedOff) {
  const optimize::StandingEquilibrium& eq = quick().setup.physics->equilibrium();
  ASSERT_TRUE(eq.converged) << eq.message;
  EXPECT_LT(std::abs(eq.com_offset_m[0]), 1e-6);
  EXPECT_GT(eq.lean_rad, 0.0);  // forward
  ASSERT_EQ(eq.lean_coordinate_changes_rad.size(), 4u);  // ankles, then the subtalar joints below them
  Study none = make_setup({"model.com_over_bos=none"});
  const optimize::StandingEquilibrium& as_posed = none.physics->equilibrium();
  ASSERT_TRUE(as_posed.converged) << as_posed.message;
  EXPECT_EQ(as_posed.lean_rad, 0.0);
  EXPECT_LT(as_posed.com_offset_m[0], -0.03);
  const model::Model& m = none.physics->reference_model().system().model();
  const int ankle = *m.find_coordinate("ankle_angle_r");
  EXPECT_NEAR(as_posed.q[ankle] * 180 / M_PI, 9.31, 1e-12);  // method.md 2.2's ankle angle, as given
  std::cout << "lean " << eq.lean_rad * 180 / M_PI << " deg: ankle " << eq.q[ankle] * 180 / M_PI << " deg; COM - BOS centroid "
            << eq.com_offset_m[0] << " m (com_over_bos = \"none\": " << as_posed.com_offset_m[0] << " m)\n";
}

// Unperturbed, the leaned posture stands the whole simulation with either muscle model.
TEST(StancePhysics, WithoutADisplacementTheModelStandsToTheEnd) {
  const Quick& q = quick();
  ASSERT_TRUE(q.base.ok) << q.base.error;
  for (const char* config : {"hill-base", "srs-base"}) {
    const TaskOutcome out = q.setup.physics->simulate(q.config(config), q.base, 0.0, kNotCancelled);
    ASSERT_TRUE(out.ok) << config << ": " << out.error;
    EXPECT_FALSE(out.fell) << config;
    EXPECT_EQ(out.time_to_fall_s, 2.0) << config;  // t_end
    const simulate::Trajectory& t = out.trajectory;
    double drift = 0.0;
    for (std::size_t i = 0; i < t.samples; ++i) drift = std::max(drift, std::abs(t.com_m[3 * i] - t.com_m[0]));
    EXPECT_LT(drift, 1e-3) << config;
    std::cout << config << " at 0 m: T = " << out.time_to_fall_s << " s, COM x moved at most " << drift << " m, "
              << out.integrator_steps << " steps\n";
  }
}

// The peak horizontal COM excursion from the BOS centroid: near zero standing
// still, larger for a larger displacement, and at least what the recorded
// samples show (the tracker sees every integrator step, the samples a subset).
// Past a fall the peak is the distance to the BOS edge the COM crossed, so
// displacements that both fall need not order their peaks: 0 and 0.1 m are compared.
TEST(StancePhysics, ComExcursionGrowsWithTheDisplacementAndBoundsTheSamples) {
  const Quick& q = quick();
  ASSERT_TRUE(q.base.ok) << q.base.error;
  for (const char* config : {"hill-base", "srs-base"}) {
    std::vector<double> peaks;
    for (double d : {0.0, 0.1}) {
      const TaskOutcome out = q.setup.physics->simulate(q.config(config), q.base, d, kNotCancelled);
      ASSERT_TRUE(out.ok) << config << ": " << out.error;
      const simulate::Trajectory& t = out.trajectory;
      const std::size_t vertices = q.setup.physics->layout().max_bos_vertices;
      double sampled = 0.0;
      for (std::size_t i = 0; i < t.samples; ++i) {
        std::vector<simulate::Point2> hull;
        for (int v = 0; v < t.bos_vertices[i]; ++v) hull.push_back({t.bos_m[(i * vertices + v) * 2], t.bos_m[(i * vertices + v) * 2 + 1]});
        const simulate::Point2 c = simulate::hull_centroid(hull);
        sampled = std::max(sampled, std::hypot(t.com_m[3 * i] - c[0], t.com_m[3 * i + 2] - c[1]));
      }
      // The same formula on the same states: equal up to rounding (1e-12 m), never below the samples.
      EXPECT_GE(out.com_excursion_max_m, sampled - 1e-12) << config << " D = " << d;
      EXPECT_GT(out.com_excursion_max_m, 0.0) << config << " D = " << d;
      peaks.push_back(out.com_excursion_max_m);
      std::cout << config << " D = " << d << " m: com_excursion_max_m = " << out.com_excursion_max_m << " (samples " << sampled << ")\n";
    }
    // Standing still the COM stays within a millimetre of the centroid (as its drift above).
    EXPECT_LT(peaks[0], 1e-3) << config;
    // At 0.1 m the quick example falls: the COM has reached the BOS edge, centimetres from its centroid.
    EXPECT_GT(peaks[1], 0.01) << config;
    EXPECT_LT(peaks[0], peaks[1]) << config;
  }
}

TEST(StancePhysics, LayoutListsTheModelsCoordinatesAndMusclesInModelOrder) {
  const Quick& q = quick();
  const simulate::TrajectoryLayout& layout = q.setup.physics->layout();
  const model::Model m = model::read_osim_file(q.setup.spec.model.resolved_file);
  ASSERT_EQ(layout.coordinate_names.size(), 23u);
  ASSERT_EQ(layout.muscle_names.size(), 54u);
  for (std::size_t c = 0; c < m.coordinates.size(); ++c) EXPECT_EQ(layout.coordinate_names[c], m.coordinates[c].name);
  for (std::size_t i = 0; i < m.muscles.size(); ++i) EXPECT_EQ(layout.muscle_names[i], m.muscles[i].name);
  EXPECT_EQ(layout.max_bos_vertices, 8);  // four default spheres per foot
  // quick.toml: 50 Hz over [-0.25, 2] s: 113 grid instants, plus the fall instant.
  EXPECT_EQ(layout.max_samples, 114);
  EXPECT_FALSE(layout.muscle_forces);
}

TEST(StancePhysics, BaseLevelOptimisesOnTheExampleModel) {
  const LevelOutcome& base = quick().base;
  ASSERT_TRUE(base.ok) << base.status << ": " << base.error;
  EXPECT_TRUE(base.error.empty());
  EXPECT_LE(base.max_constraint_violation, 1e-8);  // N m; Ipopt's constr_viol_tol is 1e-10
  ASSERT_EQ(base.activations.size(), 54u);
  ASSERT_EQ(base.muscle_forces_N.size(), 54u);
  for (std::size_t i = 0; i < 54; ++i) {
    EXPECT_GE(base.activations[i], 0.0);
    EXPECT_LE(base.activations[i], 1.0);
    EXPECT_TRUE(std::isfinite(base.muscle_forces_N[i]) && base.muscle_forces_N[i] >= 0.0) << i;
  }
  for (double k : {base.hip_stiffness_srs, base.knee_stiffness_srs, base.ankle_stiffness_srs, base.hip_stiffness_hill,
                   base.knee_stiffness_hill, base.ankle_stiffness_hill})
    EXPECT_TRUE(std::isfinite(k) && k > 0.0) << k;
  // method.md 8: Hill-model joint stiffness is far below the SRS estimate.
  EXPECT_LT(base.knee_stiffness_hill, base.knee_stiffness_srs);
  std::cout << "base: " << base.status << ", " << base.iterations << " iterations, " << base.wall_time_s
            << " s, max activation " << base.max_activation << ", knee " << base.knee_stiffness_srs << " (SRS) "
            << base.knee_stiffness_hill << " (Hill) Nm/rad\n";
}

// A knee level close to the base level's 114 Nm/rad (174 before the standing
// posture leaned at the ankles, com_over_bos = "ankle"; the physics takes any
// level, not only the plan's): while the optimiser's internals were being tuned
// the quick example's own k300 and k600 ran out of Ipopt iterations, k200 did
// not (about 9 s).
TEST(StancePhysics, KneeLevelReachesItsTarget) {
  const Quick& q = quick();
  const plan::Level k200{plan::level_id_for(200.0), false, 200.0, plan::level_id_for(200.0), 0, {}};
  const LevelOutcome level = q.setup.physics->optimise(k200);
  ASSERT_TRUE(level.ok) << level.status << ": " << level.error;
  // Mean of both knees, SRS estimate (the spec's default): the constraint's
  // tolerance is 1e-10 Nm/rad; 1e-6 leaves room for the optimiser's tuning.
  EXPECT_NEAR(level.knee_stiffness_srs, 200.0, 1e-6);
  EXPECT_GT(level.objective, q.base.objective);  // co-activation costs activation
  EXPECT_LE(level.max_constraint_violation, 1e-8);  // N m and Nm/rad
  std::cout << "k200: " << level.status << ", " << level.iterations << " iterations, " << level.wall_time_s << " s\n";
}

TEST(StancePhysics, AnInfeasibleTargetSolvedToTheNearestValueIsOk) {
  const StancePhysics& p = *quick().setup.physics;
  optimize::LevelSolution nearest = {};
  nearest.status = "infeasible target";
  nearest.message = "target 1e+06 not reachable (Infeasible_Problem_Detected); nearest achievable 2400";
  nearest.activations.assign(54, 0.5);
  nearest.forces_N.assign(54, 100.0);
  nearest.target_Nm_per_rad = 1e6;
  nearest.nearest_achievable_Nm_per_rad = 2400.0;
  LevelOutcome out = p.level_outcome(nearest);
  EXPECT_TRUE(out.ok);
  EXPECT_EQ(out.status, "infeasible target");
  EXPECT_TRUE(out.error.empty());
  EXPECT_EQ(out.activations, nearest.activations);
  // Without a nearest value the level failed, with the optimiser's reason.
  nearest.nearest_achievable_Nm_per_rad.reset();
  nearest.status = "Maximum_Iterations_Exceeded";
  nearest.message = "optimisation failed (Maximum_Iterations_Exceeded), largest violation 3";
  out = p.level_outcome(nearest);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.error, nearest.message);
}

// Both muscle models start from the same q, at rest, with the level's tendon
// forces (method.md 5: the same activation set and the same forces).
void expect_level_forces_at_start(const StancePhysics& p, const LevelOutcome& level, const char* label) {
  const double tolerance_N = 1e-6;  // fibre equilibrium to 1e-9 N; forces up to ~2 kN
  std::vector<std::vector<double>> q_of;
  int k = 0;
  for (spec::MuscleModel mm : spec::kMuscleModels) {
    if (!p.stance_model(mm)) continue;  // not in the plan
    q_of.emplace_back();
    const simulate::StanceModel& m = *p.stance_model(mm);
    const SimTK::State s = p.initial_state(mm, level.activations, 0.2);
    double largest = 0.0;
    for (int i = 0; i < m.muscles().muscle_count(); ++i) {
      const double f = m.muscles().output(s, i).tension_N;
      EXPECT_NEAR(f, level.muscle_forces_N[i], tolerance_N) << label << " " << spec::to_string(mm) << " " << m.system().model().muscles[i].name;
      largest = std::max(largest, std::abs(f - level.muscle_forces_N[i]));
    }
    for (std::size_t c = 0; c < m.system().model().coordinates.size(); ++c) {
      q_of[k].push_back(m.system().q(s, int(c)));
      EXPECT_EQ(m.system().u(s, int(c)), 0.0);
    }
    std::cout << label << " " << spec::to_string(mm) << ": largest start force minus level force " << largest << " N\n";
    ++k;
  }
  ASSERT_GE(q_of.size(), 2u);
  for (std::size_t i = 1; i < q_of.size(); ++i) EXPECT_TRUE(same_bits(q_of[0], q_of[i]));
  EXPECT_TRUE(same_bits(q_of[0], p.posture_q()));
}

TEST(StancePhysics, HillAndSrsStartWithTheLevelsForcesInTheSamePosture) {
  const Quick& q = quick();
  ASSERT_TRUE(q.base.ok) << q.base.error;
  expect_level_forces_at_start(*q.setup.physics, q.base, "compliant tendon");
}

TEST(StancePhysics, WithARigidTendonSrsStartsWithTheRigidHillForces) {
  Study rigid = make_setup({"muscles.tendon=rigid", "muscles.models=[\"hill\", \"srs\", \"hill-srs\"]"});
  const LevelOutcome base = rigid.physics->optimise(*plan::find_level(rigid.plan, "base"));
  ASSERT_TRUE(base.ok) << base.status << ": " << base.error;
  expect_level_forces_at_start(*rigid.physics, base, "rigid tendon");
}

class Simulation : public testing::TestWithParam<const char*> {};

TEST_P(Simulation, At20cmGivesAFiniteTimeToFallAndRepeatsBitForBitOnTwoThreads) {
  const Quick& q = quick();
  ASSERT_TRUE(q.base.ok) << q.base.error;
  const study::Study& physics = *q.setup.physics;
  const plan::Config& config = q.config(GetParam());
  const TaskOutcome first = physics.simulate(config, q.base, 0.2, kNotCancelled);
  ASSERT_TRUE(first.ok) << first.error;
  EXPECT_TRUE(std::isfinite(first.time_to_fall_s));
  // T from t = 0: at least -duration (0.25 s), at most t_end (2 s).
  EXPECT_GE(first.time_to_fall_s, -0.25);
  EXPECT_LE(first.time_to_fall_s, 2.0);
  EXPECT_EQ(first.fell, first.time_to_fall_s < 2.0);
  EXPECT_DOUBLE_EQ(first.stability_index, simulate::stability_index(first.time_to_fall_s));  // 4 ulp
  EXPECT_GT(first.integrator_steps, 0);
  // The trajectory fits the layout and ends at the stop.
  const simulate::TrajectoryLayout& layout = physics.layout();
  const simulate::Trajectory& t = first.trajectory;
  ASSERT_GE(t.samples, 2u);
  EXPECT_LE(int(t.samples), layout.max_samples);
  EXPECT_EQ(t.q.size(), t.samples * layout.coordinate_names.size());
  EXPECT_EQ(t.bos_m.size(), t.samples * std::size_t(layout.max_bos_vertices) * 2);
  EXPECT_TRUE(t.muscle_force_N.empty());
  EXPECT_EQ(t.time_s.front(), -0.25);
  EXPECT_NEAR(t.time_s.back(), first.time_to_fall_s, 1e-4);  // the fall is located within 1e-4 s (method.md 6)

  const TaskOutcome again = physics.simulate(config, q.base, 0.2, kNotCancelled);
  expect_identical(first, again);
  TaskOutcome parallel[2];
  std::thread a([&] { parallel[0] = physics.simulate(config, q.base, 0.2, kNotCancelled); });
  std::thread b([&] { parallel[1] = physics.simulate(config, q.base, 0.2, kNotCancelled); });
  a.join();
  b.join();
  expect_identical(first, parallel[0]);
  expect_identical(first, parallel[1]);
  std::cout << GetParam() << " at 0.2 m: T = " << first.time_to_fall_s << " s (fell " << first.fell << "), "
            << first.integrator_steps << " steps, " << first.wall_time_s << " s\n";
}

INSTANTIATE_TEST_SUITE_P(StancePhysics, Simulation, testing::Values("hill-base", "srs-base"));

// The perturbation duration is a State input: a model built for 0.25 s simulates
// a 0.5 s perturbation exactly as a model built for 0.5 s does (bit for bit).
TEST(StancePhysics, ADurationSetInTheStateMatchesAModelBuiltForIt) {
  const std::vector<std::string> short_run{"simulation.t_end_s=0.1"};  // the perturbation and 0.1 s after it
  Study built_for_quarter = make_setup(short_run);
  std::vector<std::string> half = short_run;
  half.push_back("perturbation.duration_s=0.5");
  Study built_for_half = make_setup(half);
  const plan::Config& config = *plan::find_config(built_for_quarter.plan, "srs-base");
  const LevelOutcome& base = quick().base;
  ASSERT_TRUE(base.ok) << base.error;
  const TaskOutcome set_in_state = built_for_quarter.physics->simulate(config, base, 0.2, 0.5, kNotCancelled);
  const TaskOutcome built = built_for_half.physics->simulate(config, base, 0.2, kNotCancelled);
  ASSERT_TRUE(built.ok) << built.error;
  EXPECT_EQ(set_in_state.trajectory.time_s.front(), -0.5);
  expect_identical(set_in_state, built);
}

TEST(StancePhysics, CompilesOneVariantPerVariantAxisValueAndNoneForATaskAxis) {
  spec::SweepSpec task_axis = spec::read_spec_file(source_path("examples/quick.toml"), {"perturbation.duration_s=[0.25, 0.5]"});
  auto with_durations = runner::compile_study(task_axis, plan::make_plan(task_axis));
  EXPECT_EQ(with_durations->variants_compiled(), 1u);
  // The store's trajectories hold the longest perturbation's samples: (0.5 s + t_end 2 s) x 50 Hz + the start and the fall.
  EXPECT_EQ(with_durations->layout().max_samples, 127);
  spec::SweepSpec variant_axis = spec::read_spec_file(source_path("examples/quick.toml"), {"rig.contact.stiffness=[1e7, 1e8]"});
  plan::Plan plan = plan::make_plan(variant_axis);
  auto with_stiffnesses = runner::compile_study(variant_axis, plan);
  EXPECT_EQ(with_stiffnesses->variants_compiled(), 2u);
  // Each level is optimised on its own variant, once.
  const LevelOutcome soft = with_stiffnesses->optimise(*plan::find_level(plan, "base-contact.stiffness=1e7"));
  EXPECT_TRUE(soft.ok) << soft.error;
  EXPECT_EQ(with_stiffnesses->optimisations_run(), 1u);
}

TEST(StancePhysics, ANonFiniteDisplacementFailsWithAReason) {
  const Quick& q = quick();
  const TaskOutcome out = q.setup.physics->simulate(q.config("srs-base"), q.base, std::nan(""), kNotCancelled);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("displacement"), std::string::npos) << out.error;
}

TEST(StancePhysics, BadActivationsOrAFailedLevelFailWithAReason) {
  const Quick& q = quick();
  LevelOutcome short_level = q.base;
  short_level.activations.pop_back();
  TaskOutcome out = q.setup.physics->simulate(q.config("hill-base"), short_level, 0.1, kNotCancelled);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("53 activations for 54 muscles"), std::string::npos) << out.error;
  LevelOutcome nan_level = q.base;
  nan_level.activations[3] = std::nan("");
  out = q.setup.physics->simulate(q.config("srs-base"), nan_level, 0.1, kNotCancelled);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("not in [0, 1]"), std::string::npos) << out.error;
  LevelOutcome failed;
  failed.status = "Infeasible_Problem_Detected";
  failed.error = "no solution";
  out = q.setup.physics->simulate(q.config("srs-base"), failed, 0.1, kNotCancelled);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("no solution"), std::string::npos) << out.error;
}

TEST(StancePhysics, AnAccuracyNoIntegratorCanMeetIsRefusedByTheSpecification) {
  // 1e-300 leaves Simbody's integrator no step it can take, and 5e-324 reaches one
  // of its assertions (the process aborts): the specification refuses both.
  for (const char* accuracy : {"simulation.accuracy=1e-300", "simulation.accuracy=5e-324"}) {
    try {
      make_setup({accuracy});
      ADD_FAILURE() << accuracy << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("simulation.accuracy: must be at least 1e-12"), std::string::npos) << e.what();
    }
  }
}

TEST(StancePhysics, TheWallClockLimitAndTheCancelFlagStopASimulation) {
  Study limited = make_setup({"simulation.wall_clock_limit_s=1e-6"});
  const plan::Config& config = *plan::find_config(limited.plan, "srs-base");
  TaskOutcome out = limited.physics->simulate(config, quick().base, 0.0, kNotCancelled);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("wall-clock limit"), std::string::npos) << out.error;
  const std::atomic<bool> cancelled{true};
  out = quick().setup.physics->simulate(quick().config("srs-base"), quick().base, 0.0, cancelled);
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.error, "cancelled");
}

}  // namespace
}  // namespace stancesweep::test
