// The Thelen 2003 curves, pennation and activation dynamics against their published
// equations (Thelen 2003, J Biomech Eng 125:70-77, eqs. 1-7, and OpenSim 4's
// Thelen2003Muscle documentation), written out here independently of the code.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "core/muscle/thelen2003.h"

namespace stancesweep::muscle {
namespace {

// The values must agree to rounding: the same closed forms, evaluated in another order.
constexpr double kEquationTolerance = 1e-12;

// Central differences with step h = 1e-6 (in the argument's units) have truncation error
// ~h^2 |f'''| / 6 < 1e-10 and rounding error ~eps |f| / h < 1e-9 for these O(1..100)
// curves, so 1e-7 relative (to max(|slope|, 1)) separates a right slope from a wrong one.
constexpr double kStep = 1e-6;
constexpr double kSlopeTolerance = 1e-7;

std::vector<double> points(double from, double to, int n = 50) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(from + (to - from) * i / (n - 1));
  return x;
}

// An expected zero must be met exactly.
void expect_relative(double actual, double expected, double tolerance, const char* what, double at) {
  EXPECT_LE(std::abs(actual - expected), tolerance * std::abs(expected))
      << what << " at " << at << ": " << actual << " vs " << expected;
}

void expect_slope_matches_differences(const std::function<CurvePoint(double)>& curve, const std::vector<double>& xs,
                                      const char* what) {
  for (double x : xs) {
    const double numeric = (curve(x + kStep).value - curve(x - kStep).value) / (2.0 * kStep);
    const double analytic = curve(x).slope;
    EXPECT_LE(std::abs(analytic - numeric), kSlopeTolerance * std::max(std::abs(analytic), 1.0))
        << what << " slope at " << x << ": " << analytic << " vs central difference " << numeric;
  }
}

// A curve of x seen as a curve of x / unit (its slope per unit of the new argument).
CurvePoint scaled(CurvePoint c, double unit) { return {c.value, c.slope * unit}; }

// gait2354's Thelen properties (they differ from OpenSim's class defaults), and the defaults.
ThelenParameters gait2354_like() {
  ThelenParameters p;
  p.FmaxTendonStrain = 0.033;
  p.KshapeActive = 0.5;
  p.KshapePassive = 4.0;
  p.Af = 0.3;
  p.Flen = 1.8;
  return p;
}

std::vector<ThelenParameters> parameter_sets() { return {ThelenParameters{}, gait2354_like()}; }

TEST(Thelen2003Curves, ActiveForceLengthIsThelensGaussian) {
  for (const ThelenParameters& p : parameter_sets())
    for (double l : points(0.3, 1.9)) {
      // Thelen 2003 eq. 2: f_L = exp(-(l - 1)^2 / gamma), gamma = KshapeActive.
      expect_relative(active_force_length(p, l).value, std::exp(-std::pow(l - 1.0, 2) / p.KshapeActive),
                      kEquationTolerance, "f_AL", l);
    }
  expect_slope_matches_differences([](double l) { return active_force_length(gait2354_like(), l); }, points(0.3, 1.9),
                                   "f_AL");
}

TEST(Thelen2003Curves, PassiveForceLengthIsThelensExponentialAboveOptimalAndZeroBelow) {
  for (const ThelenParameters& p : parameter_sets()) {
    for (double l : points(0.5, 1.9)) {
      // Thelen 2003 eq. 3; OpenSim returns 0 for l <= 1 where the paper's form is negative.
      const double paper =
          (std::exp(p.KshapePassive * (l - 1.0) / p.FmaxMuscleStrain) - 1.0) / (std::exp(p.KshapePassive) - 1.0);
      if (l <= 1.0) {
        EXPECT_EQ(passive_force_length(p, l).value, 0.0) << l;
      } else {
        expect_relative(passive_force_length(p, l).value, paper, kEquationTolerance, "f_PE", l);
      }
    }
    // FmaxMuscleStrain is by definition the strain at which the passive force is F_max.
    EXPECT_NEAR(passive_force_length(p, 1.0 + p.FmaxMuscleStrain).value, 1.0, kEquationTolerance);
  }
  // Away from the kink at l = 1 (one step is enough: the curve is smooth on each side).
  expect_slope_matches_differences([](double l) { return passive_force_length(gait2354_like(), l); },
                                   points(1.0 + 2 * kStep, 1.9), "f_PE");
  EXPECT_EQ(passive_force_length(gait2354_like(), 0.8).slope, 0.0);
}

TEST(Thelen2003Curves, TendonToeConstantsAreThelensUnrounded) {
  for (double e0 : {0.033, 0.04, 0.1}) {
    const TendonToe toe = tendon_toe(e0);
    // Thelen 2003 prints them rounded to 3 digits: 0.609 e0 and 1.712 / e0.
    EXPECT_NEAR(toe.strain / e0, 0.609, 5e-4);
    EXPECT_NEAR(toe.linear_stiffness * e0, 1.712, 5e-4);
  }
}

TEST(Thelen2003Curves, TendonForceStrainIsThelensToeThenLinearCurve) {
  for (const ThelenParameters& p : parameter_sets()) {
    const TendonToe toe = tendon_toe(p.FmaxTendonStrain);
    for (double e : points(-0.2 * p.FmaxTendonStrain, 1.6 * p.FmaxTendonStrain)) {
      // Thelen 2003 eq. 4 with k_toe = 3, F_toe = 0.33; zero when slack.
      double paper = 0.0;
      if (e > toe.strain)
        paper = toe.linear_stiffness * (e - toe.strain) + 0.33;
      else if (e > 0.0)
        paper = 0.33 / (std::exp(3.0) - 1.0) * (std::exp(3.0 * e / toe.strain) - 1.0);
      if (paper == 0.0) {
        EXPECT_EQ(tendon_force_strain(p, e).value, 0.0) << e;
      } else {
        expect_relative(tendon_force_strain(p, e).value, paper, kEquationTolerance, "f_SE", e);
      }
    }
    // The constants come from three conditions, checked here directly: F_max at
    // FmaxTendonStrain, and value and slope continuous where the toe ends.
    EXPECT_NEAR(tendon_force_strain(p, p.FmaxTendonStrain).value, 1.0, kEquationTolerance);
    const double below = toe.strain * (1.0 - 1e-15), above = toe.strain * (1.0 + 1e-15);
    EXPECT_NEAR(tendon_force_strain(p, below).value, tendon_force_strain(p, above).value, 1e-12);
    EXPECT_NEAR(tendon_force_strain(p, below).slope, tendon_force_strain(p, above).slope, 1e-12 * toe.linear_stiffness);
  }
  const ThelenParameters p = gait2354_like();
  // Strains scaled so that one step is far from the kink at 0 (the toe's end is C1).
  expect_slope_matches_differences([&](double e) { return scaled(tendon_force_strain(p, e * 1e-2), 1e-2); },
                                   points(2 * kStep, 5.0), "f_SE (strain in %)");
}

TEST(Thelen2003Curves, TendonStrainAtForceInvertsTheTendonCurve) {
  for (const ThelenParameters& p : parameter_sets()) {
    for (double f : points(1e-4, 1.6)) {
      // Round trip: f_SE(strain(f)) = f. The toe's exp/log1p pair loses at most a few ulps.
      expect_relative(tendon_force_strain(p, tendon_strain_at_force(p, f)).value, f, kEquationTolerance,
                      "f_SE(strain(f))", f);
    }
    EXPECT_EQ(tendon_strain_at_force(p, 0.0), 0.0);
    EXPECT_EQ(tendon_strain_at_force(p, -1.0), 0.0);
  }
}

// Thelen 2003 eqs. 6-7 as printed: normalised velocity for force F = a f_L f_V.
double thelen_velocity(const ThelenParameters& p, double a, double fl, double fv) {
  const double F = a * fl * fv, afl = a * fl;
  const double b = F <= afl ? afl + F / p.Af : (2.0 + 2.0 / p.Af) * (afl * p.Flen - F) / (p.Flen - 1.0);
  return (0.25 + 0.75 * a) * (F - afl) / b;
}

TEST(Thelen2003Curves, FiberVelocityIsThelensEquationSixInsideTheExtrapolationLimits) {
  for (const ThelenParameters& p : parameter_sets())
    for (double a : {0.01, 0.3, 1.0})
      for (double fv : points(0.01, p.fv_linear_extrap_threshold * p.Flen - 0.01)) {
        // The a f_L factor cancels; check with a force-length value far from 1 too.
        expect_relative(fiber_velocity_at_multiplier(p, a, fv).value, thelen_velocity(p, a, 0.37, fv),
                        kEquationTolerance, "velocity", fv);
      }
}

TEST(Thelen2003Curves, FiberVelocityContinuesLinearlyBeyondTheLimits) {
  const ThelenParameters p = gait2354_like();
  const double a = 0.4, top = p.fv_linear_extrap_threshold * p.Flen;
  for (double edge : {0.0, top}) {
    const CurvePoint at = fiber_velocity_at_multiplier(p, a, edge);
    // Continuous in value and slope at the edge (to rounding) ...
    const double inside = edge == 0.0 ? 1e-9 : top - 1e-9;
    EXPECT_NEAR(fiber_velocity_at_multiplier(p, a, inside).value, at.value, 1e-8);
    EXPECT_NEAR(fiber_velocity_at_multiplier(p, a, inside).slope, at.slope, 1e-6 * std::abs(at.slope));
    // ... and a straight line outside: the tangent at the edge, to rounding.
    for (double beyond : {0.5, 3.0}) {
      const double fv = edge == 0.0 ? -beyond : top + beyond;
      EXPECT_NEAR(fiber_velocity_at_multiplier(p, a, fv).value, at.value + at.slope * (fv - edge), 1e-12);
    }
  }
  EXPECT_EQ(fiber_velocity_at_multiplier(p, a, 1.0).value, 0.0);  // isometric
}

TEST(Thelen2003Curves, ForceVelocityMultiplierInvertsTheVelocityCurve) {
  for (const ThelenParameters& p : parameter_sets())
    for (double a : {0.01, 0.3, 1.0}) {
      const double rate = 0.25 + 0.75 * a;  // velocity at f_V = 0
      for (double v : points(-rate + 1e-3, 2.0)) {
        const double fv = force_velocity_multiplier(p, a, v).value;
        // Closed-form inverse: the round trip is exact to rounding.
        EXPECT_NEAR(fiber_velocity_at_multiplier(p, a, fv).value, v, kEquationTolerance * std::max(1.0, std::abs(v)))
            << "a " << a << ", v " << v;
      }
      // Faster shortening than f_V = 0 allows: OpenSim floors the multiplier at 0.
      EXPECT_EQ(force_velocity_multiplier(p, a, -rate - 0.1).value, 0.0);
      EXPECT_EQ(force_velocity_multiplier(p, a, -5.0).slope, 0.0);
      EXPECT_EQ(force_velocity_multiplier(p, a, 0.0).value, 1.0);
    }
}

TEST(Thelen2003Curves, ForceVelocitySlopesMatchCentralDifferences) {
  const ThelenParameters p = gait2354_like();
  const double a = 0.3;
  // Both curves have a kink at isometric (Thelen's eq. 7 halves the slope there) and the
  // multiplier one where it reaches 0; sample each smooth piece.
  const double top = p.fv_linear_extrap_threshold * p.Flen;
  auto velocity = [&](double fv) { return fiber_velocity_at_multiplier(p, a, fv); };
  expect_slope_matches_differences(velocity, points(-1.0, 1.0 - 2 * kStep, 25), "velocity (shortening)");
  expect_slope_matches_differences(velocity, points(1.0 + 2 * kStep, top + 1.0, 25), "velocity (lengthening)");
  auto multiplier = [&](double v) { return force_velocity_multiplier(p, a, v); };
  const double rate = 0.25 + 0.75 * a;
  expect_slope_matches_differences(multiplier, points(-rate + 2 * kStep, -2 * kStep, 25), "f_V (shortening)");
  expect_slope_matches_differences(multiplier, points(2 * kStep, 3.0, 25), "f_V (lengthening)");
}

TEST(Thelen2003Curves, PennationKeepsTheParallelogramHeightAndStopsAtTheMaximumAngle) {
  ThelenParameters p;
  p.optimal_fiber_length = 0.08;
  p.pennation_angle_at_optimal = 0.3;
  const Pennation pen = pennation_model(p);
  const double height = 0.08 * std::sin(0.3);
  EXPECT_NEAR(pen.height_m, height, 1e-17);
  EXPECT_NEAR(pen.min_fiber_length_m, height / std::sin(p.maximum_pennation_angle), 1e-17);
  EXPECT_NEAR(pennation_angle(pen, 0.08).value, 0.3, 1e-15);
  for (double l : points(pen.min_fiber_length_m * 1.001, 0.2)) {
    const double phi = pennation_angle(pen, l).value;
    EXPECT_NEAR(l * std::sin(phi), height, 1e-16) << l;  // constant height
  }
  EXPECT_EQ(pennation_angle(pen, pen.min_fiber_length_m).value, p.maximum_pennation_angle);
  EXPECT_EQ(pennation_angle(pen, 0.5 * pen.min_fiber_length_m).value, p.maximum_pennation_angle);
  expect_slope_matches_differences([&](double l_cm) { return scaled(pennation_angle(pen, l_cm * 1e-2), 1e-2); },
                                   points(100 * pen.min_fiber_length_m * 1.01, 20.0), "pennation (length in cm)");

  // The fibre length from the path: its projection fills path - tendon.
  for (double along : points(0.01, 0.2)) {
    const double l = fiber_length_from_geometry_m(pen, 0.3 + along, 0.3);
    EXPECT_NEAR(l * std::cos(pennation_angle(pen, l).value), along, 1e-15) << along;
  }
  EXPECT_EQ(fiber_length_from_geometry_m(pen, 0.3, 0.3), pen.min_fiber_length_m);
}

TEST(Thelen2003Curves, UnpennatedMusclesHaveZeroAngleAndZeroMinimumLength) {
  const Pennation pen = pennation_model(ThelenParameters{});
  EXPECT_FALSE(pen.pennated);
  EXPECT_EQ(pen.min_fiber_length_m, 0.0);  // OpenSim: height / sin(max angle) = 0
  EXPECT_EQ(pennation_angle(pen, 0.05).value, 0.0);
  EXPECT_EQ(fiber_length_from_geometry_m(pen, 0.35, 0.2), 0.35 - 0.2);
  ThelenParameters straight;
  straight.maximum_pennation_angle = 0.0;  // then OpenSim uses 1 % of the optimal length
  EXPECT_EQ(pennation_model(straight).min_fiber_length_m, 0.01 * straight.optimal_fiber_length);
}

TEST(Thelen2003Curves, ActivationIsClampedAndFollowsThelensFirstOrderDynamics) {
  ThelenParameters p;
  p.minimum_activation = 0.02;
  EXPECT_EQ(clamp_activation(p, 0.0), 0.02);
  EXPECT_EQ(clamp_activation(p, 0.5), 0.5);
  EXPECT_EQ(clamp_activation(p, 1.5), 1.0);
  for (double a : points(0.02, 1.0, 10))
    for (double u : points(0.0, 1.0, 10)) {
      // Thelen 2003 eq. 1: tau = tau_act (0.5 + 1.5 a) when u > a, tau_deact / (0.5 + 1.5 a) otherwise.
      const double tau =
          u > a ? p.activation_time_constant * (0.5 + 1.5 * a) : p.deactivation_time_constant / (0.5 + 1.5 * a);
      expect_relative(activation_rate_per_s(p, a, u), (u - a) / tau, kEquationTolerance, "da/dt", a);
    }
  // Below the minimum the dynamics act on the clamped activation.
  EXPECT_EQ(activation_rate_per_s(p, 0.0, 0.5), activation_rate_per_s(p, 0.02, 0.5));
}

}  // namespace
}  // namespace stancesweep::muscle
