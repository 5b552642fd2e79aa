// The SRS spring muscle (method.md 3.2) and its series stiffness with the tendon
// (method.md 4), initialised from Thelen muscles of gait2354.
#include "core/muscle/srs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/model/osim_reader.h"
#include "tests/support/test_paths.h"

namespace stancesweep::muscle {
namespace {

// The SRS formulas are one multiplication or division each: equal to rounding.
constexpr double kFormulaTolerance = 1e-14;

ThelenParameters soleus_like() {
  ThelenParameters p;
  p.max_isometric_force = 2839.0;
  p.optimal_fiber_length = 0.05;
  p.tendon_slack_length = 0.25;
  p.pennation_angle_at_optimal = 0.4363;
  p.FmaxTendonStrain = 0.033;
  return p;
}

// A Hill muscle in fibre-tendon equilibrium at rest.
ThelenState hill_at_rest(const ThelenParameters& p, double activation, double path_length_m) {
  const FiberEquilibrium eq = solve_fiber_equilibrium(p, activation, path_length_m, 0.0);
  EXPECT_EQ(eq.status, EquilibriumStatus::Converged) << eq.message;
  return compliant_tendon_state(p, activation, path_length_m, 0.0, eq.fiber_length_m);
}

TEST(Srs, FiberStiffnessIsGammaTimesActiveForceOverOptimalLength) {
  EXPECT_NEAR(srs_fiber_stiffness_N_per_m(500.0, 0.08), 23.4 * 500.0 / 0.08, kFormulaTolerance * 23.4 * 500.0 / 0.08);
  EXPECT_NEAR(srs_fiber_stiffness_N_per_m(500.0, 0.08, 10.0), 10.0 * 500.0 / 0.08, kFormulaTolerance * 62500.0);
  EXPECT_EQ(kDefaultSrsGamma, 23.4);
}

TEST(Srs, RestingLengthLetsTheSpringCarryTheGivenForce) {
  const SrsSpring s = srs_spring(15000.0, 0.42, 120.0, 0.1);
  EXPECT_NEAR(s.resting_length_m, 0.42 - 120.0 / 15000.0, 1e-16);
  EXPECT_EQ(s.stiffness_N_per_m, 15000.0);
  EXPECT_EQ(s.dissipation_s_per_m, 0.1);
  EXPECT_NEAR(srs_tension_N(s, 0.42, 0.0), 120.0, 1e-12 * 120.0);
  EXPECT_THROW(srs_spring(0.0, 0.42, 120.0), std::invalid_argument);
  EXPECT_THROW(srs_spring(std::numeric_limits<double>::infinity(), 0.42, 120.0), std::invalid_argument);
}

TEST(Srs, TensionIsLinearWithPathSpringDissipationAndNeverPushes) {
  const SrsSpring s{2000.0, 0.3, 0.5};
  EXPECT_NEAR(srs_tension_N(s, 0.31, 0.0), 20.0, 1e-12);
  EXPECT_NEAR(srs_tension_N(s, 0.31, 0.2), 20.0 * (1.0 + 0.5 * 0.2), 1e-12);  // lengthening adds
  EXPECT_NEAR(srs_tension_N(s, 0.31, -0.2), 20.0 * (1.0 - 0.5 * 0.2), 1e-12);
  EXPECT_EQ(srs_tension_N(s, 0.29, 0.0), 0.0);  // slack
  EXPECT_EQ(srs_tension_N(s, 0.29, 5.0), 0.0);
  EXPECT_EQ(srs_tension_N(s, 0.29, -5.0), 0.0);  // slack and 1 + d v < 0: the product must not pull
  EXPECT_EQ(srs_tension_N(s, 0.31, -3.0), 0.0);  // damping factor 1 + d v < 0: still no push
  for (double l = 0.2; l < 0.4; l += 0.001)
    for (double v : {-5.0, -1.0, 0.0, 1.0}) EXPECT_GE(srs_tension_N(s, l, v), 0.0) << l << " " << v;
}

TEST(Srs, InitialisedFromHillItCarriesTheHillForceForEveryGait2354Muscle) {
  const model::Model m = model::read_osim_file(test::reference_model("gait2354_simbody.osim"));
  for (const model::Muscle& mu : m.muscles) {
    const ThelenParameters& p = mu.thelen;
    const double path = p.tendon_slack_length * 1.02 + p.optimal_fiber_length * std::cos(p.pennation_angle_at_optimal);
    for (double a : {0.05, 0.3, 1.0}) {
      const ThelenState hill = hill_at_rest(p, a, path);
      const SrsSpring s = srs_spring_from_hill(p, hill, path);
      // k_M from the *active* fibre force along the fibre, method.md 3.2.
      EXPECT_NEAR(s.stiffness_N_per_m, 23.4 * hill.active_fiber_force_N / p.optimal_fiber_length,
                  kFormulaTolerance * s.stiffness_N_per_m);
      EXPECT_NEAR(s.resting_length_m, path - hill.tendon_force_N / s.stiffness_N_per_m, 1e-16) << mu.name;
      // l - l_0 = f / k_M loses ~1 ulp of l against f / k_M ~ l_opt / 23.4: far below 1e-9.
      EXPECT_NEAR(srs_tension_N(s, path, 0.0), hill.tendon_force_N, 1e-9 * hill.tendon_force_N) << mu.name;
      // method.md 4: k_MT = k_M k_T / (k_M + k_T).
      const double k_t = hill.tendon_stiffness_N_per_m, k_m = s.stiffness_N_per_m;
      EXPECT_NEAR(srs_musculotendon_stiffness_N_per_m(p, hill), k_m * k_t / (k_m + k_t), kFormulaTolerance * k_m)
          << mu.name;
    }
  }
}

TEST(Srs, FromAClampedHillFibreThereIsNoSpring) {
  const ThelenParameters p = soleus_like();
  ThelenState clamped;
  clamped.fiber_clamped = true;  // active force zero: k_M = 0
  clamped.tendon_force_N = 10.0;
  EXPECT_THROW(srs_spring_from_hill(p, clamped, 0.3), std::invalid_argument);
}

TEST(SrsTendonSeries, CarriesTheHillForceAtTheInitialLength) {
  const ThelenParameters p = soleus_like();
  const double path = 0.30;
  const ThelenState hill = hill_at_rest(p, 0.3, path);
  const double k_m = srs_fiber_stiffness_N_per_m(hill.active_fiber_force_N, p.optimal_fiber_length);
  const SrsTendonSeries series = srs_tendon_series(p, k_m, path, hill.tendon_force_N);
  const SeriesEquilibrium eq = srs_tendon_series_equilibrium(series, path);
  ASSERT_TRUE(eq.converged);
  EXPECT_LE(std::abs(eq.residual_N), 1e-9);
  // Same force as the Hill muscle, and the tendon at the Hill muscle's tendon length.
  EXPECT_NEAR(eq.force_N, hill.tendon_force_N, 1e-9 * hill.tendon_force_N);
  EXPECT_NEAR(eq.tendon_length_m, hill.tendon_length_m, 1e-12);
  EXPECT_NEAR(eq.tendon_length_m + eq.fiber_length_m, path, 1e-16);
}

TEST(SrsTendonSeries, ItsNumericalStiffnessIsTheSeriesStiffness) {
  const ThelenParameters p = soleus_like();
  const double path = 0.30;
  const ThelenState hill = hill_at_rest(p, 0.3, path);
  const double k_m = srs_fiber_stiffness_N_per_m(hill.active_fiber_force_N, p.optimal_fiber_length);
  const SrsTendonSeries series = srs_tendon_series(p, k_m, path, hill.tendon_force_N);
  // Central difference with 1e-7 m: solve residuals <= 1e-9 N add <= 1e-2 N/m of noise
  // to ~1e4 N/m; the curves' curvature adds less. Hence 1e-5 relative.
  const double dl = 1e-7;
  const double slope = (srs_tendon_series_equilibrium(series, path + dl).force_N -
                        srs_tendon_series_equilibrium(series, path - dl).force_N) /
                       (2 * dl);
  const double k_mt = k_m * hill.tendon_stiffness_N_per_m / (k_m + hill.tendon_stiffness_N_per_m);
  EXPECT_NEAR(slope, k_mt, 1e-5 * k_mt);
  EXPECT_NEAR(srs_tendon_series_equilibrium(series, path).stiffness_N_per_m, k_mt, 1e-9 * k_mt);
  EXPECT_NEAR(srs_musculotendon_stiffness_N_per_m(p, hill), k_mt, 1e-12 * k_mt);
}

TEST(SrsTendonSeries, LongerPathsPullHarderAndShortOnesGoSlack) {
  const ThelenParameters p = soleus_like();
  const SrsTendonSeries series = srs_tendon_series(p, 20000.0, 0.30, 150.0);
  double previous = -1.0;
  for (double path = 0.27; path < 0.34; path += 0.002) {
    const SeriesEquilibrium eq = srs_tendon_series_equilibrium(series, path);
    EXPECT_TRUE(eq.converged) << path;
    EXPECT_GE(eq.force_N, previous) << path;
    EXPECT_GE(eq.force_N, 0.0);
    previous = eq.force_N;
  }
  const SeriesEquilibrium slack = srs_tendon_series_equilibrium(series, 0.2);
  EXPECT_EQ(slack.force_N, 0.0);
  EXPECT_EQ(slack.stiffness_N_per_m, 0.0);
  EXPECT_EQ(slack.tendon_length_m, p.tendon_slack_length);
  EXPECT_THROW(srs_tendon_series(p, -1.0, 0.3, 150.0), std::invalid_argument);
}

}  // namespace
}  // namespace stancesweep::muscle
