// Short-range stiffness on the Hill muscle (core/muscle/hill_srs.h): over the
// short range the fibre carries the Hill force at the start plus k_M times its
// stretch, in series with the tendon; beyond the hand-over the tension is the
// Hill force, continuous between; for every Thelen muscle of gait2354.
#include "core/muscle/hill_srs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/model/osim_reader.h"
#include "tests/support/test_paths.h"

namespace stancesweep::muscle {
namespace {

// The series solve stops at a 1e-9 N residual; everything else is rounding.
constexpr double kSolveTolerance_N = 1e-9;

const model::Model& gait2354() {
  static const model::Model* m = new model::Model(model::read_osim_file(test::reference_model("gait2354_simbody.osim")));
  return *m;
}

ThelenState hill_at_rest(const ThelenParameters& p, double activation, double path_length_m) {
  const FiberEquilibrium eq = solve_fiber_equilibrium(p, activation, path_length_m, 0.0);
  EXPECT_EQ(eq.status, EquilibriumStatus::Converged) << eq.message;
  return compliant_tendon_state(p, activation, path_length_m, 0.0, eq.fiber_length_m);
}

// A path length with the tendon 2 % stretched: active force in every muscle.
double working_length(const ThelenParameters& p) {
  return p.tendon_slack_length * 1.02 + p.optimal_fiber_length * std::cos(p.pennation_angle_at_optimal);
}

// A stand-in for the Hill force underneath at another path length (the law
// takes it as given): the compliant Hill muscle with its fibre held.
double hill_force_at(const ThelenParameters& p, const ThelenState& start, double path_length_m) {
  return compliant_tendon_state(p, start.activation, path_length_m, 0.0, start.fiber_length_m).tendon_force_N;
}

// Tendon force (N) at a tendon length.
double tendon_force_N(const ThelenParameters& p, double tendon_length_m) {
  return tendon_force_strain(p, tendon_length_m / p.tendon_slack_length - 1.0).value * p.max_isometric_force;
}

TEST(HillSrs, SpringIsTheSrsSpringOfTheHillStateAtTheStart) {
  for (const model::Muscle& mu : gait2354().muscles) {
    const ThelenParameters& p = mu.thelen;
    const double l = working_length(p);
    const ThelenState hill = hill_at_rest(p, 0.3, l);
    const ShortRangeStiffness s = short_range_from_hill(p, hill, l, true, 23.4, 0.1);
    // The same k_M as the srs model's spring (method.md 3.2), the same gamma.
    EXPECT_EQ(s.stiffness_N_per_m, srs_spring_from_hill(p, hill, l).stiffness_N_per_m) << mu.name;
    EXPECT_EQ(s.initial_force_N, hill.tendon_force_N);
    EXPECT_EQ(s.range_m, 0.01 * p.optimal_fiber_length);
    EXPECT_EQ(s.hand_over_m, 0.005 * p.optimal_fiber_length);
    // The tendon at the start has the Hill muscle's tendon length (1e-12 m: the curve's inverse).
    EXPECT_NEAR(l - s.initial_fiber_length_m, hill.tendon_length_m, 1e-12) << mu.name;
    // At the start the muscle carries its Hill force.
    const HillSrsForce f = hill_srs_force(p, s, hill.activation, l, 0.0, hill.tendon_force_N);
    EXPECT_EQ(f.weight, 1.0);
    EXPECT_NEAR(f.fiber_stretch_m, 0.0, 1e-12);
    EXPECT_NEAR(f.tension_N, hill.tendon_force_N, kSolveTolerance_N + 1e-12 * hill.tendon_force_N) << mu.name;
  }
}

TEST(HillSrs, WithinTheRangeTheFibreCarriesTheStartForcePlusStiffnessTimesStretch) {
  for (const model::Muscle& mu : gait2354().muscles) {
    const ThelenParameters& p = mu.thelen;
    const double l = working_length(p);
    for (double a : {0.05, 0.3, 1.0}) {
      const ThelenState hill = hill_at_rest(p, a, l);
      for (bool compliant : {true, false}) {
        const ShortRangeStiffness s = short_range_from_hill(p, hill, l, compliant);
        for (int i = -10; i <= 10; ++i) {
          // Path steps of a tenth of the range: with the tendon in series the
          // fibre takes part of each, so these stay within the range.
          const double dl = 0.1 * i * s.range_m;
          const HillSrsForce f = hill_srs_force(p, s, hill.activation, l + dl, 0.0, hill_force_at(p, hill, l + dl));
          ASSERT_LE(std::abs(f.fiber_stretch_m), s.range_m * (1 + 1e-12)) << mu.name;
          EXPECT_EQ(f.weight, 1.0);
          const double fibre = hill.tendon_force_N + s.stiffness_N_per_m * f.fiber_stretch_m;
          EXPECT_NEAR(f.tension_N, fibre, kSolveTolerance_N + 1e-12 * fibre) << mu.name << " a " << a << " " << i;
          if (compliant) {
            // ... and so does the tendon, at the rest of the path.
            EXPECT_NEAR(f.tension_N, tendon_force_N(p, l + dl - s.initial_fiber_length_m - f.fiber_stretch_m),
                        2 * kSolveTolerance_N + 1e-12 * fibre) << mu.name;
          } else {
            EXPECT_NEAR(f.fiber_stretch_m, dl, 1e-15);  // a rigid tendon: the fibre takes the whole stretch (1 ulp of l)
          }
        }
        // Its stiffness at the start is method.md 4's SRS estimate, k_M k_T / (k_M + k_T)
        // (k_M alone with a rigid tendon). Central difference over 1e-6 m: solve noise
        // 2e-9 N / 2e-6 m = 1e-3 N/m on 1e3..1e6 N/m, curvature less; 1e-5 relative.
        const double h = 1e-6;
        const double slope = (hill_srs_force(p, s, hill.activation, l + h, 0.0, 0.0).tension_N -
                              hill_srs_force(p, s, hill.activation, l - h, 0.0, 0.0).tension_N) / (2 * h);
        const double expected = compliant ? srs_musculotendon_stiffness_N_per_m(p, hill) : s.stiffness_N_per_m;
        EXPECT_NEAR(slope, expected, 1e-5 * expected + 1e-3) << mu.name << " compliant " << compliant;
      }
    }
  }
}

TEST(HillSrs, BeyondTheHandOverTheForceIsTheHillForceAndContinuousBetween) {
  for (const model::Muscle& mu : gait2354().muscles) {
    const ThelenParameters& p = mu.thelen;
    const double l = working_length(p);
    const ThelenState hill = hill_at_rest(p, 0.3, l);
    for (bool compliant : {true, false}) {
      const ShortRangeStiffness s = short_range_from_hill(p, hill, l, compliant);
      const double edge = s.range_m + s.hand_over_m;
      for (double sign : {1.0, -1.0}) {
        // Walk the path out until the fibre is beyond the hand-over, in steps
        // that move the force by at most the steeper branch's slope (k_M, or the
        // tendon's for the Hill stand-in) plus the blend's 1.5 |spring - Hill| /
        // hand-over, times the fibre step; we allow twice that.
        const int n = 4000;
        const double step = 0.2 * p.optimal_fiber_length / n;
        double previous = hill.tendon_force_N;
        bool beyond = false;
        for (int i = 1; i <= n && !beyond; ++i) {
          const double x = l + sign * step * i;
          const double hill_there = hill_force_at(p, hill, x);
          const HillSrsForce f = hill_srs_force(p, s, hill.activation, x, 0.0, hill_there);
          const ShortRangeForce spring = short_range_force(p, s, hill.activation, x, 0.0);
          const double k_hill = std::abs(hill_force_at(p, hill, x + 1e-7) - hill_force_at(p, hill, x - 1e-7)) / 2e-7;
          const double bound =
              2.0 * (std::max(k_hill, s.stiffness_N_per_m) + 1.5 * std::abs(spring.tension_N - hill_there) / s.hand_over_m) * step +
              4 * kSolveTolerance_N;
          EXPECT_LE(std::abs(f.tension_N - previous), bound) << mu.name << " at path stretch " << sign * step * i;
          previous = f.tension_N;
          if (std::abs(f.fiber_stretch_m) > edge) {
            beyond = true;
            EXPECT_EQ(f.weight, 0.0);
            EXPECT_EQ(f.tension_N, hill_there) << mu.name;  // beyond: exactly the Hill force
          }
        }
        EXPECT_TRUE(beyond) << mu.name << " never left the short range within 0.2 l_M_opt";
      }
    }
  }
}

TEST(HillSrs, HandOverWeightIsASmoothStepWithItsSlope) {
  ShortRangeStiffness s;
  s.range_m = 0.001;
  s.hand_over_m = 0.0005;
  EXPECT_EQ(short_range_weight(s, 0.001).value, 1.0);
  EXPECT_EQ(short_range_weight(s, -0.001).value, 1.0);
  EXPECT_NEAR(short_range_weight(s, 0.00125).value, 0.5, 1e-12);  // the middle of the hand-over
  EXPECT_NEAR(short_range_weight(s, -0.00125).value, 0.5, 1e-12);
  EXPECT_EQ(short_range_weight(s, 0.0015).value, 0.0);
  // Its slope against a central difference (1e-9 m on a 5e-4 m band: the
  // cubic's truncation error is far below 1e-6 relative).
  for (double x : {0.0011, 0.00125, 0.0014, -0.0012}) {
    const double h = 1e-9;
    const double numeric = (short_range_weight(s, x + h).value - short_range_weight(s, x - h).value) / (2 * h);
    EXPECT_NEAR(short_range_weight(s, x).slope, numeric, 1e-6 * std::abs(numeric)) << x;
  }
  // C1 at both ends: the slope vanishes there (it is 6 x (1 - x) / 5e-4 m: 1.2e-5 /m at x = 1e-9).
  EXPECT_NEAR(short_range_weight(s, 0.001 + 5e-13).slope, 0.0, 1e-4);
  EXPECT_NEAR(short_range_weight(s, 0.0015 - 5e-13).slope, 0.0, 1e-4);
}

TEST(HillSrs, ActivationScalesTheActiveForceAndTheStiffnessNotThePassive) {
  const ThelenParameters p;  // only the tendon matters, and here it is rigid
  ShortRangeStiffness s;
  s.reference_length_m = 0.3;
  s.initial_force_N = 300.0;
  s.initial_active_force_N = 200.0;  // 100 N passive
  s.initial_activation = 0.2;
  s.stiffness_N_per_m = 1e5;
  s.compliant_tendon = false;
  s.range_m = 0.001;
  s.hand_over_m = 0.0005;
  // Doubled activation: 100 + 2 x 200 + 2 x 1e5 x 5e-4.
  EXPECT_NEAR(short_range_force(p, s, 0.4, 0.3005, 0.0).tension_N, 100.0 + 400.0 + 100.0, 1e-9);
  EXPECT_NEAR(short_range_force(p, s, 0.2, 0.3005, 0.0).tension_N, 300.0 + 50.0, 1e-9);
  // Dissipation multiplies as in the srs spring; nothing ever pushes.
  s.dissipation_s_per_m = 0.5;
  EXPECT_NEAR(short_range_force(p, s, 0.2, 0.3005, 0.2).tension_N, 350.0 * 1.1, 1e-9);
  EXPECT_EQ(short_range_force(p, s, 0.2, 0.3005, -3.0).tension_N, 0.0);
  s.dissipation_s_per_m = 0.0;
  s.range_m = 0.1;
  EXPECT_EQ(short_range_force(p, s, 0.2, 0.3 - 0.01, 0.0).tension_N, 0.0);  // 300 - 1000 N: slack, not pushing
  // No spring (a fibre clamped at the start): the Hill force.
  s.stiffness_N_per_m = 0.0;
  EXPECT_EQ(hill_srs_force(p, s, 0.2, 0.3, 0.0, 123.0).tension_N, 123.0);
}

}  // namespace
}  // namespace stancesweep::muscle
