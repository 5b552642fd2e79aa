// The compliant- and rigid-tendon Thelen2003 muscle state: geometry, the velocity from
// the inverted force-velocity curve, forces, stiffnesses (against finite differences of
// the curves) and OpenSim's clamping at the minimum fibre length.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/muscle/thelen2003.h"

namespace stancesweep::muscle {
namespace {

// A pennated muscle with gait2354's Thelen properties.
ThelenParameters pennated() {
  ThelenParameters p;
  p.max_isometric_force = 1200.0;
  p.optimal_fiber_length = 0.09;
  p.tendon_slack_length = 0.25;
  p.pennation_angle_at_optimal = 0.25;
  p.FmaxTendonStrain = 0.033;
  p.KshapeActive = 0.5;
  p.KshapePassive = 4.0;
  p.Af = 0.3;
  p.Flen = 1.8;
  return p;
}

// Fibre force at fixed f_V, straight from the curves (N).
double fiber_force_at(const ThelenParameters& p, double a, double fv, double fiber_length_m) {
  const double l = fiber_length_m / p.optimal_fiber_length;
  return (a * active_force_length(p, l).value * fv + passive_force_length(p, l).value) * p.max_isometric_force;
}

// Step for central differences of the lengths: 1e-7 m keeps truncation (h^2 f''' ~ 1e-9
// relative here) and rounding (eps F / h ~ 1e-6 N/m on ~1e3..1e5 N/m) well under 1e-6 relative.
constexpr double kLengthStep_m = 1e-7;
constexpr double kStiffnessTolerance = 1e-6;

TEST(Thelen2003State, CompliantFiberForceAlongTendonEqualsTendonForce) {
  const ThelenParameters p = pennated();
  const double a = 0.4;
  for (double path : {0.31, 0.33, 0.35})
    for (double fiber : {0.07, 0.09, 0.11}) {
      const ThelenState s = compliant_tendon_state(p, a, path, 0.0, fiber);
      ASSERT_FALSE(s.fiber_clamped);
      const double cos_pen = std::cos(s.pennation_rad);
      // Geometry: the fibre's projection and the tendon fill the path.
      EXPECT_NEAR(s.fiber_length_along_tendon_m, fiber * cos_pen, 1e-16);
      EXPECT_NEAR(s.tendon_length_m, path - fiber * cos_pen, 1e-16);
      EXPECT_NEAR(s.tendon_strain, s.tendon_length_m / p.tendon_slack_length - 1.0, 1e-15);
      EXPECT_NEAR(fiber * std::sin(s.pennation_rad), p.optimal_fiber_length * std::sin(0.25), 1e-16);
      // The velocity is chosen so that the fibre balances the tendon (to rounding) ...
      EXPECT_NEAR(s.fiber_force_along_tendon_N, s.tendon_force_N, 1e-12 * s.tendon_force_N);
      EXPECT_NEAR(s.tendon_force_N, tendon_force_strain(p, s.tendon_strain).value * p.max_isometric_force,
                  1e-12 * s.tendon_force_N);
      EXPECT_NEAR(s.fiber_force_N, s.active_fiber_force_N + s.passive_fiber_force_N, 1e-12 * s.fiber_force_N);
      // ... and it is the velocity the force-velocity curve gives for that multiplier
      // (negative multipliers, with a fibre too long for a slack tendon, use the
      // extrapolated line: OpenSim does not floor f_V here).
      EXPECT_NEAR(fiber_velocity_at_multiplier(p, a, s.force_velocity).value, s.norm_fiber_velocity, 1e-15);
      if (s.force_velocity > 0.0) {
        EXPECT_NEAR(force_velocity_multiplier(p, a, s.norm_fiber_velocity).value, s.force_velocity, 1e-12);
      }
      EXPECT_NEAR(s.fiber_velocity_m_per_s, s.norm_fiber_velocity * p.max_contraction_velocity * p.optimal_fiber_length,
                  1e-15);
    }
}

TEST(Thelen2003State, VelocitiesFollowTheConstantHeightParallelogram) {
  const ThelenParameters p = pennated();
  const double path_speed = 0.2;
  const ThelenState s = compliant_tendon_state(p, 0.3, 0.33, path_speed, 0.1);
  // Fibre projection and tendon share the path speed.
  EXPECT_NEAR(s.fiber_velocity_along_tendon_m_per_s + s.tendon_velocity_m_per_s, path_speed, 1e-15);
  // d/dt asin(h / l) = -(h / l^2) / cos(phi) dl/dt.
  const double h = p.optimal_fiber_length * std::sin(p.pennation_angle_at_optimal);
  EXPECT_NEAR(s.pennation_angular_velocity_rad_per_s,
              -h / (0.1 * 0.1) / std::cos(s.pennation_rad) * s.fiber_velocity_m_per_s, 1e-14);
  // d/dt (l cos phi) = dl/dt / cos(phi) at constant height.
  EXPECT_NEAR(s.fiber_velocity_along_tendon_m_per_s, s.fiber_velocity_m_per_s / std::cos(s.pennation_rad), 1e-14);
}

TEST(Thelen2003State, CompliantStiffnessesAreTheSlopesOfTheForces) {
  const ThelenParameters p = pennated();
  const double a = 0.6, path = 0.335, fiber = 0.1;
  const ThelenState s = compliant_tendon_state(p, a, path, 0.0, fiber);
  const double fv = s.force_velocity, dl = kLengthStep_m;
  // Along the fibre, at constant f_V.
  const double k_fiber = (fiber_force_at(p, a, fv, fiber + dl) - fiber_force_at(p, a, fv, fiber - dl)) / (2 * dl);
  EXPECT_NEAR(s.fiber_stiffness_N_per_m, k_fiber, kStiffnessTolerance * std::abs(k_fiber));
  // Along the tendon: force projected, against length projected (constant height h).
  const double h = p.optimal_fiber_length * std::sin(p.pennation_angle_at_optimal);
  auto along = [&](double along_m) {
    const double l = std::hypot(h, along_m);
    return fiber_force_at(p, a, fv, l) * along_m / l;
  };
  const double x = s.fiber_length_along_tendon_m;
  const double k_along = (along(x + dl) - along(x - dl)) / (2 * dl);
  EXPECT_NEAR(s.fiber_stiffness_along_tendon_N_per_m, k_along, kStiffnessTolerance * std::abs(k_along));
  auto tendon = [&](double t) {
    return tendon_force_strain(p, t / p.tendon_slack_length - 1).value * p.max_isometric_force;
  };
  const double t = s.tendon_length_m;
  const double k_tendon = (tendon(t + dl) - tendon(t - dl)) / (2 * dl);
  EXPECT_NEAR(s.tendon_stiffness_N_per_m, k_tendon, kStiffnessTolerance * k_tendon);
  EXPECT_NEAR(s.muscle_stiffness_N_per_m, 1.0 / (1.0 / k_along + 1.0 / k_tendon),
              kStiffnessTolerance * s.muscle_stiffness_N_per_m);
}

TEST(Thelen2003State, ActivationBelowTheMinimumActsAsTheMinimum) {
  const ThelenParameters p = pennated();
  const ThelenState low = compliant_tendon_state(p, 0.0, 0.33, 0.0, 0.1);
  const ThelenState min = compliant_tendon_state(p, p.minimum_activation, 0.33, 0.0, 0.1);
  EXPECT_EQ(low.activation, p.minimum_activation);
  EXPECT_EQ(low.norm_fiber_velocity, min.norm_fiber_velocity);
  EXPECT_EQ(low.active_fiber_force_N, min.active_fiber_force_N);
}

TEST(Thelen2003State, FiberAtItsMinimumLengthIsClampedWhileItWouldShorten) {
  const ThelenParameters p = pennated();
  const Pennation pen = pennation_model(p);
  const double path_speed = -0.05;
  // Tendon stretched a little: too little force to hold even the minimum-length fibre,
  // which would shorten further. OpenSim holds it there, with zero velocity and force.
  const double path = pen.min_fiber_length_m * std::cos(pen.max_angle_rad) + 1.002 * p.tendon_slack_length;
  const ThelenState s = compliant_tendon_state(p, 0.5, path, path_speed, 0.5 * pen.min_fiber_length_m);
  EXPECT_TRUE(s.fiber_clamped);
  EXPECT_EQ(s.fiber_length_m, pen.min_fiber_length_m);
  EXPECT_EQ(s.pennation_rad, p.maximum_pennation_angle);
  EXPECT_EQ(s.fiber_velocity_m_per_s, 0.0);
  EXPECT_EQ(s.force_velocity, 1.0);
  EXPECT_EQ(s.tendon_velocity_m_per_s, path_speed);
  EXPECT_EQ(s.fiber_force_N, 0.0);
  EXPECT_EQ(s.active_fiber_force_N, 0.0);
  EXPECT_EQ(s.fiber_stiffness_N_per_m, 0.0);
  EXPECT_EQ(s.muscle_stiffness_N_per_m, 0.0);
  // The tendon still reports its own force, as OpenSim does.
  EXPECT_GT(s.tendon_force_N, 0.0);
  EXPECT_EQ(s.tendon_force_N, tendon_force_strain(p, s.tendon_strain).value * p.max_isometric_force);

  // A tendon pulling hard lengthens the fibre: then it is not clamped.
  const double taut = pen.min_fiber_length_m * std::cos(pen.max_angle_rad) + 1.03 * p.tendon_slack_length;
  const ThelenState pulled = compliant_tendon_state(p, 0.5, taut, path_speed, pen.min_fiber_length_m);
  EXPECT_FALSE(pulled.fiber_clamped);
  EXPECT_GT(pulled.fiber_velocity_m_per_s, 0.0);
}

TEST(Thelen2003State, UnpennatedFiberAtZeroLengthHasFiniteStiffness) {
  // The unpennated minimum length is 0 (OpenSim); a hard-pulled tendon lengthens the
  // fibre from there, so it is not clamped. OpenSim's d cos(phi)/dl would be 0/0 here.
  ThelenParameters p;
  const ThelenState s = compliant_tendon_state(p, 0.5, 1.05 * p.tendon_slack_length, 0.0, 0.0);
  EXPECT_FALSE(s.fiber_clamped);
  EXPECT_GT(s.fiber_velocity_m_per_s, 0.0);
  EXPECT_TRUE(std::isfinite(s.fiber_stiffness_along_tendon_N_per_m));
  EXPECT_EQ(s.fiber_stiffness_along_tendon_N_per_m, s.fiber_stiffness_N_per_m);
}

TEST(Thelen2003State, RigidTendonAtZeroSpeedIsIsometric) {
  const ThelenParameters p = pennated();
  const double a = 0.7, path = 0.34;
  const ThelenState s = rigid_tendon_state(p, a, path, 0.0);
  EXPECT_EQ(s.tendon_length_m, p.tendon_slack_length);
  EXPECT_EQ(s.tendon_strain, 0.0);
  EXPECT_NEAR(s.fiber_length_along_tendon_m, path - p.tendon_slack_length, 1e-16);
  EXPECT_EQ(s.force_velocity, 1.0);
  EXPECT_EQ(s.fiber_velocity_m_per_s, 0.0);
  const double l = s.norm_fiber_length;
  const double cos_pen = std::cos(s.pennation_rad);
  EXPECT_NEAR(s.active_fiber_force_N, a * active_force_length(p, l).value * p.max_isometric_force,
              1e-12 * s.active_fiber_force_N);
  EXPECT_NEAR(s.tendon_force_N, (s.active_fiber_force_N + s.passive_fiber_force_N) * cos_pen, 1e-12 * s.tendon_force_N);
  EXPECT_TRUE(std::isinf(s.tendon_stiffness_N_per_m));
  EXPECT_EQ(s.muscle_stiffness_N_per_m, s.fiber_stiffness_along_tendon_N_per_m);
  // The rigid musculotendon stiffness is the slope of the tendon force in the path length.
  const double dl = kLengthStep_m;
  const double slope = (rigid_tendon_state(p, a, path + dl, 0.0).tendon_force_N -
                        rigid_tendon_state(p, a, path - dl, 0.0).tendon_force_N) /
                       (2 * dl);
  EXPECT_NEAR(s.muscle_stiffness_N_per_m, slope, kStiffnessTolerance * std::abs(slope));
}

TEST(Thelen2003State, RigidTendonPassesThePathSpeedToTheFiber) {
  const ThelenParameters p = pennated();
  const double a = 0.7, path = 0.34;
  for (double speed : {-0.3, 0.3}) {
    const ThelenState s = rigid_tendon_state(p, a, path, speed);
    const double v = speed * std::cos(s.pennation_rad);
    EXPECT_NEAR(s.fiber_velocity_m_per_s, v, 1e-15);
    EXPECT_NEAR(s.fiber_velocity_along_tendon_m_per_s, speed, 1e-15);
    EXPECT_EQ(s.tendon_velocity_m_per_s, 0.0);
    const double fv = force_velocity_multiplier(p, a, v / (p.max_contraction_velocity * p.optimal_fiber_length)).value;
    EXPECT_EQ(s.force_velocity, fv);
    EXPECT_EQ(speed < 0, fv < 1.0);  // shortening weakens, lengthening strengthens
    EXPECT_NEAR(s.active_fiber_force_N,
                a * active_force_length(p, s.norm_fiber_length).value * fv * p.max_isometric_force,
                1e-12 * s.active_fiber_force_N);
  }
}

TEST(Thelen2003State, RigidTendonLongerThanThePathCarriesNoForce) {
  const ThelenParameters p = pennated();
  const ThelenState s = rigid_tendon_state(p, 1.0, 0.9 * p.tendon_slack_length, 0.1);
  EXPECT_TRUE(s.fiber_clamped);
  EXPECT_EQ(s.fiber_length_m, pennation_model(p).min_fiber_length_m);
  EXPECT_EQ(s.tendon_force_N, 0.0);
  EXPECT_EQ(s.active_fiber_force_N, 0.0);
  EXPECT_EQ(s.muscle_stiffness_N_per_m, 0.0);
}

TEST(Thelen2003State, SeriesStiffnessCombinesSpringsInSeries) {
  EXPECT_DOUBLE_EQ(series_stiffness_N_per_m(300.0, 600.0), 200.0);
  EXPECT_EQ(series_stiffness_N_per_m(300.0, std::numeric_limits<double>::infinity()), 300.0);
  EXPECT_EQ(series_stiffness_N_per_m(std::numeric_limits<double>::infinity(), 40.0), 40.0);
  EXPECT_EQ(series_stiffness_N_per_m(0.0, 600.0), 0.0);
  EXPECT_EQ(series_stiffness_N_per_m(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(series_stiffness_N_per_m(-100.0, 600.0), -120.0);  // descending limb: negative fibre stiffness
}

}  // namespace
}  // namespace stancesweep::muscle
