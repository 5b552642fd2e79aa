// Short-range stiffness on the Hill muscle (muscle model hill-srs) on the quick
// example's gait2354 base level, real physics: the initial state is the Hill
// model's equilibrium, it stands at D = 0, the spring carries the tension
// first and hands over to the Hill force later, it falls at other times than
// plain Hill, and it runs with the stretch reflex (activation dynamics on).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>

#include "core/simulate/perturbation.h"
#include "tests/runner/execute/quick_physics.h"

namespace stancesweep::test {
namespace {

using spec::MuscleModel;
using study::StancePhysics;

// The base level of hill and hill-srs, simulated for 1 s.
struct Base : QuickPhysics {
  explicit Base(std::vector<std::string> overrides)
      : QuickPhysics(followed_by(std::move(overrides), {"muscles.models=[\"hill\", \"hill-srs\"]", "coactivation.levels_Nm_per_rad=[300]",
                                                          "simulation.t_end_s=1.0"})),
        level(optimise("base")) {}
  study::LevelOutcome level;
};

const Base& base() {
  static const Base* b = new Base({});
  return *b;
}

TEST(HillSrs, IsARegistryModelWithItsOwnName) {
  EXPECT_STREQ(spec::to_string(MuscleModel::HillSrs), "hill-srs");
  EXPECT_EQ(base().config("hill-srs-base").muscle_model, MuscleModel::HillSrs);
}

// At D = 0 the initial state is an equilibrium (every generalized acceleration
// below 1e-6, as the hill and srs models' test) and every muscle carries its
// Hill force there: the spring starts at the Hill state (series solve, 1e-9 N).
TEST(HillSrs, StartsAtTheHillModelsEquilibriumWithItsForces) {
  const Base& b = base();
  ASSERT_TRUE(b.level.ok) << b.level.error;
  const simulate::StanceModel& srs = *b.physics.stance_model(MuscleModel::HillSrs);
  const simulate::StanceModel& hill = *b.physics.stance_model(MuscleModel::Hill);
  SimTK::State s = b.physics.initial_state(MuscleModel::HillSrs, b.level.activations, 0.0);
  SimTK::State h = b.physics.initial_state(MuscleModel::Hill, b.level.activations, 0.0);
  srs.system().system().realize(s, SimTK::Stage::Acceleration);
  hill.system().system().realize(h, SimTK::Stage::Velocity);
  const model::Model& m = srs.system().model();
  for (std::size_t c = 0; c < m.coordinates.size(); ++c) {
    if (m.coordinates[c].locked) continue;
    EXPECT_LT(std::abs(s.getUDot()[srs.system().u_index(s, int(c))]), 1e-6) << m.coordinates[c].name;
  }
  for (int i = 0; i < srs.muscles().muscle_count(); ++i) {
    const musculature::MuscleOutput o = srs.muscles().output(s, i);
    const double expected = hill.muscles().output(h, i).tension_N;
    EXPECT_NEAR(o.tension_N, expected, 1e-9 + 1e-12 * expected) << m.muscles[i].name;
    if (o.hill.active_fiber_force_N > 0.0) {
      EXPECT_EQ(o.short_range_weight, 1.0) << m.muscles[i].name;
    }
  }
}

TEST(HillSrs, StandsAtZeroDisplacement) {
  const Base& b = base();
  const study::TaskOutcome out = b.physics.simulate(b.config("hill-srs-base"), b.level, 0.0, kNotCancelled);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_FALSE(out.fell);
}

// A platform translation of 0.1 m followed step by step: at first every
// muscle's tension is its spring's (weight 1) and some differ from the Hill
// force underneath by more than the solve's tolerance; later some muscles have
// left the short range and carry exactly the Hill force.
TEST(HillSrs, TheSpringCarriesTheFirstStretchThenHandsOverToTheHillForce) {
  const Base& b = base();
  ASSERT_TRUE(b.level.ok) << b.level.error;
  const simulate::StanceModel& model = *b.physics.stance_model(MuscleModel::HillSrs);
  const SimTK::State initial = b.physics.initial_state(MuscleModel::HillSrs, b.level.activations, 0.1);
  const double t0 = initial.getTime();
  SimTK::RungeKuttaMersonIntegrator integ(model.system().system());
  integ.setAccuracy(b.spec.simulation.accuracy);
  integ.setMaximumStepSize(b.physics.integration_settings().max_step_s);
  integ.setReturnEveryInternalStep(true);
  integ.initialize(initial);
  double first_departure_s = -1, first_hand_over_s = -1, largest_spring_vs_hill_N = 0;
  int handed_over_at_end = 0;
  const int n = model.muscles().muscle_count();
  while (integ.getTime() < t0 + 0.3) {
    integ.stepTo(t0 + 0.3);
    const SimTK::State& s = integ.getState();
    const double t = s.getTime() - t0;
    int handed_over = 0;
    for (int i = 0; i < n; ++i) {
      const musculature::MuscleOutput o = model.muscles().output(s, i);
      if (o.short_range_weight == 0.0) {
        ++handed_over;
        EXPECT_EQ(o.tension_N, o.hill.tendon_force_N);  // beyond the hand-over: exactly the Hill force
      }
      if (first_hand_over_s < 0 && o.short_range_weight < 1.0) first_hand_over_s = t;
      if (o.short_range_weight == 1.0 && t < 0.02)
        largest_spring_vs_hill_N = std::max(largest_spring_vs_hill_N, std::abs(o.tension_N - o.hill.tendon_force_N));
      if (first_departure_s < 0 && o.short_range_weight == 1.0 && std::abs(o.tension_N - o.hill.tendon_force_N) > 1e-6)
        first_departure_s = t;
    }
    handed_over_at_end = handed_over;
  }
  std::cout << "hill-srs-base D = 0.1: spring and Hill force first differ at " << first_departure_s
            << " s (by up to " << largest_spring_vs_hill_N << " N in the first 20 ms); first hand-over at " << first_hand_over_s
            << " s; " << handed_over_at_end << " of " << n << " muscles beyond the hand-over at 0.3 s\n";
  EXPECT_GE(first_departure_s, 0.0) << "the spring never differed from the Hill force";
  EXPECT_GT(largest_spring_vs_hill_N, 1e-3);
  EXPECT_GT(first_hand_over_s, 0.0) << "no muscle left the short range";
  EXPECT_GT(handed_over_at_end, 0);
}

// Both models fall at +-0.1 m; the spring changes the first response, so the
// time to fall differs by more than its location's precision (1e-4 s) and the
// integrator's (accuracy 1e-6) by far: we ask for 1 ms.
TEST(HillSrs, FallsAtOtherTimesThanPlainHill) {
  const Base& b = base();
  for (const double d : {0.1, -0.1}) {
    const study::TaskOutcome hill = b.physics.simulate(b.config("hill-base"), b.level, d, kNotCancelled);
    const study::TaskOutcome srs = b.physics.simulate(b.config("hill-srs-base"), b.level, d, kNotCancelled);
    ASSERT_TRUE(hill.ok) << hill.error;
    ASSERT_TRUE(srs.ok) << srs.error;
    std::cout << "D = " << d << " m: hill-base falls at " << hill.time_to_fall_s << " s, hill-srs-base at "
              << srs.time_to_fall_s << " s\n";
    EXPECT_TRUE(hill.fell);
    EXPECT_TRUE(srs.fell);
    EXPECT_GT(std::abs(srs.time_to_fall_s - hill.time_to_fall_s), 1e-3) << d;
  }
}

// With the stretch reflex (activation dynamics on) the model simulates, no
// response comes before the delay, and some muscle is excited by its stretch.
TEST(HillSrs, RunsWithTheStretchReflex) {
  const Base reflex({"control.kind=\"stretch-reflex\"", "control.delay_s=0.05", "control.length_gain=20",
                     "control.velocity_gain=2"});
  ASSERT_TRUE(reflex.level.ok) << reflex.level.error;
  const study::TaskOutcome out = reflex.physics.simulate(reflex.config("hill-srs-base"), reflex.level, -0.1, kNotCancelled);
  ASSERT_TRUE(out.ok) << out.error;
  std::cout << "hill-srs-base with the stretch reflex, D = -0.1: onset " << out.feedback_onset_s << " s, peak excitation "
            << out.peak_excitation << ", " << (out.fell ? "falls at " + std::to_string(out.time_to_fall_s) + " s" : "stands")
            << "\n";
  EXPECT_GE(out.feedback_onset_s, 0.05);
  EXPECT_GT(out.peak_excitation, *std::max_element(reflex.level.activations.begin(), reflex.level.activations.end()));
}

}  // namespace
}  // namespace stancesweep::test
