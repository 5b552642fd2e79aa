// Short-range stiffness on the Hill muscle (core/muscle/hill_srs.h): over the
// short range the tension is the Hill force at the start plus k times the
// stretch, beyond the hand-over it is the Hill force, continuous between, for
// Thelen muscles of gait2354 in fibre-tendon equilibrium.
#include "core/muscle/hill_srs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/model/osim_reader.h"
#include "tests/support/test_paths.h"

namespace stancesweep::muscle {
namespace {

// F_0 + k stretch: a product and a sum of numbers of 1e2..1e5 N: rounding only.
constexpr double kFormulaTolerance = 1e-12;

ThelenState hill_at_rest(const ThelenParameters& p, double activation, double path_length_m) {
  const FiberEquilibrium eq = solve_fiber_equilibrium(p, activation, path_length_m, 0.0);
  EXPECT_EQ(eq.status, EquilibriumStatus::Converged) << eq.message;
  return compliant_tendon_state(p, activation, path_length_m, 0.0, eq.fiber_length_m);
}

// A path length of the muscle with its tendon 2 % stretched: active force for every muscle.
double working_length(const ThelenParameters& p) {
  return p.tendon_slack_length * 1.02 + p.optimal_fiber_length * std::cos(p.pennation_angle_at_optimal);
}

// The Hill muscle's force at another path length, its fibre held (a stand-in
// for whatever the Hill muscle underneath carries there: the law takes it as given).
double hill_force_at(const ThelenParameters& p, const ThelenState& start, double path_length_m) {
  return compliant_tendon_state(p, start.activation, path_length_m, 0.0, start.fiber_length_m).tendon_force_N;
}

TEST(HillSrs, SpringIsTheSrsSpringOfTheHillStateAtTheStart) {
  const model::Model m = model::read_osim_file(test::reference_model("gait2354_simbody.osim"));
  for (const model::Muscle& mu : m.muscles) {
    const ThelenParameters& p = mu.thelen;
    const double l = working_length(p);
    const ThelenState hill = hill_at_rest(p, 0.3, l);
    const ShortRangeStiffness s = short_range_from_hill(p, hill, l, 23.4, 0.1);
    // The same k_M as the srs model's spring (method.md 3.2), same gamma.
    EXPECT_EQ(s.stiffness_N_per_m, srs_spring_from_hill(p, hill, l).stiffness_N_per_m) << mu.name;
    EXPECT_EQ(s.initial_force_N, hill.tendon_force_N);
    EXPECT_EQ(s.reference_length_m, l);
    EXPECT_EQ(s.range_m, 0.01 * p.optimal_fiber_length);
    EXPECT_EQ(s.hand_over_m, 0.005 * p.optimal_fiber_length);
    EXPECT_EQ(s.dissipation_s_per_m, 0.1);
    EXPECT_NEAR(s.initial_active_force_N, hill.active_fiber_force_N * std::cos(hill.pennation_rad),
                kFormulaTolerance * hill.tendon_force_N);
    // At the start the muscle carries exactly its Hill force.
    EXPECT_EQ(hill_srs_tension_N(s, hill.activation, l, 0.0, hill.tendon_force_N),
              short_range_tension_N(s, hill.activation, l, 0.0));
    EXPECT_NEAR(short_range_tension_N(s, hill.activation, l, 0.0), hill.tendon_force_N,
                kFormulaTolerance * hill.tendon_force_N) << mu.name;
  }
}

TEST(HillSrs, WithinTheRangeTheForceIsTheStartForcePlusStiffnessTimesStretch) {
  const model::Model m = model::read_osim_file(test::reference_model("gait2354_simbody.osim"));
  for (const model::Muscle& mu : m.muscles) {
    const ThelenParameters& p = mu.thelen;
    const double l = working_length(p);
    for (double a : {0.05, 0.3, 1.0}) {
      const ThelenState hill = hill_at_rest(p, a, l);
      const ShortRangeStiffness s = short_range_from_hill(p, hill, l);
      // Stretch and shortening up to the limit itself, in 21 steps.
      for (int i = -10; i <= 10; ++i) {
        const double stretch = 0.1 * i * s.range_m;
        const double expected = hill.tendon_force_N + s.stiffness_N_per_m * stretch;
        const double hill_there = hill_force_at(p, hill, l + stretch);
        const double got = hill_srs_tension_N(s, hill.activation, l + stretch, 0.0, hill_there);
        EXPECT_EQ(short_range_weight(s, l + stretch).value, 1.0) << mu.name << " " << stretch;
        EXPECT_NEAR(got, expected, kFormulaTolerance * hill.tendon_force_N + 1e-9) << mu.name << " a " << a << " " << i;
      }
    }
  }
}

TEST(HillSrs, BeyondTheHandOverTheForceIsTheHillForceAndContinuousBetween) {
  const model::Model m = model::read_osim_file(test::reference_model("gait2354_simbody.osim"));
  for (const model::Muscle& mu : m.muscles) {
    const ThelenParameters& p = mu.thelen;
    const double l = working_length(p);
    const ThelenState hill = hill_at_rest(p, 0.3, l);
    const ShortRangeStiffness s = short_range_from_hill(p, hill, l);
    const double edge = s.range_m + s.hand_over_m;
    for (double sign : {1.0, -1.0}) {
      // Beyond: exactly the Hill force.
      for (double beyond : {1e-9, 1e-4, 0.05 * p.optimal_fiber_length}) {
        const double there = l + sign * (edge + beyond);
        const double hill_there = hill_force_at(p, hill, there);
        EXPECT_EQ(hill_srs_tension_N(s, hill.activation, there, 0.0, hill_there), hill_there) << mu.name;
        EXPECT_EQ(short_range_weight(s, there).value, 0.0);
      }
      // Between: a blend, continuous. With 2000 steps across the range and the
      // hand-over the force moves by at most the steeper of the two branches'
      // slopes (k, or the tendon's for the Hill force here) plus the blend's
      // (1.5 |spring - Hill| / hand-over) times the step; we allow twice that.
      const int n = 2000;
      const double step = edge * 1.2 / n;
      double k_hill = 0.0, gap = 0.0;
      for (int i = 0; i <= n; ++i) {
        const double x = l + sign * step * i;
        k_hill = std::max(k_hill, std::abs(hill_force_at(p, hill, x + 1e-7) - hill_force_at(p, hill, x - 1e-7)) / 2e-7);
        gap = std::max(gap, std::abs(short_range_tension_N(s, hill.activation, x, 0.0) - hill_force_at(p, hill, x)));
      }
      const double bound = 2.0 * (std::max(k_hill, s.stiffness_N_per_m) + 1.5 * gap / s.hand_over_m) * step;
      double previous = hill_srs_tension_N(s, hill.activation, l, 0.0, hill.tendon_force_N);
      for (int i = 1; i <= n; ++i) {
        const double x = l + sign * step * i;
        const double f = hill_srs_tension_N(s, hill.activation, x, 0.0, hill_force_at(p, hill, x));
        EXPECT_LE(std::abs(f - previous), bound) << mu.name << " at stretch " << sign * step * i;
        previous = f;
      }
    }
  }
}

TEST(HillSrs, HandOverWeightIsASmoothStepWithItsSlope) {
  ShortRangeStiffness s;
  s.reference_length_m = 0.3;
  s.range_m = 0.001;
  s.hand_over_m = 0.0005;
  EXPECT_EQ(short_range_weight(s, 0.3 + 0.001).value, 1.0);
  EXPECT_EQ(short_range_weight(s, 0.3 - 0.001).value, 1.0);
  EXPECT_NEAR(short_range_weight(s, 0.3 + 0.00125).value, 0.5, 1e-12);  // the middle of the hand-over
  EXPECT_NEAR(short_range_weight(s, 0.3 - 0.00125).value, 0.5, 1e-12);
  // Its slope against a central difference (1e-9 m on a 5e-4 m band: the
  // cubic's truncation error is far below 1e-6 relative).
  for (double x : {0.0011, 0.00125, 0.0014, -0.0012}) {
    const double h = 1e-9;
    const double numeric = (short_range_weight(s, 0.3 + x + h).value - short_range_weight(s, 0.3 + x - h).value) / (2 * h);
    EXPECT_NEAR(short_range_weight(s, 0.3 + x).slope, numeric, 1e-6 * std::abs(numeric)) << x;
  }
  // C1 at both ends: the slope vanishes there.
  EXPECT_NEAR(short_range_weight(s, 0.3 + 0.001 + 1e-12).slope, 0.0, 1e-3);
  EXPECT_NEAR(short_range_weight(s, 0.3 + 0.0015 - 1e-12).slope, 0.0, 1e-3);
}

TEST(HillSrs, ActivationScalesTheActiveForceAndTheStiffnessNotThePassive) {
  ShortRangeStiffness s;
  s.reference_length_m = 0.3;
  s.initial_force_N = 300.0;
  s.initial_active_force_N = 200.0;  // 100 N passive
  s.initial_activation = 0.2;
  s.stiffness_N_per_m = 1e5;
  s.range_m = 0.001;
  s.hand_over_m = 0.0005;
  // Doubled activation: 100 + 2 x 200 + 2 x 1e5 x 5e-4.
  EXPECT_NEAR(short_range_tension_N(s, 0.4, 0.3005, 0.0), 100.0 + 400.0 + 100.0, 1e-9);
  EXPECT_NEAR(short_range_tension_N(s, 0.2, 0.3005, 0.0), 300.0 + 50.0, 1e-9);
  // Dissipation multiplies as in the srs spring; nothing ever pushes.
  s.dissipation_s_per_m = 0.5;
  EXPECT_NEAR(short_range_tension_N(s, 0.2, 0.3005, 0.2), 350.0 * 1.1, 1e-9);
  EXPECT_EQ(short_range_tension_N(s, 0.2, 0.3005, -3.0), 0.0);
  s.dissipation_s_per_m = 0.0;
  EXPECT_EQ(short_range_tension_N(s, 0.2, 0.3 - 0.01, 0.0), 0.0);  // 300 - 1000 N: slack, not pushing
}

}  // namespace
}  // namespace stancesweep::muscle
