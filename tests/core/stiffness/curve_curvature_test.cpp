// The curves' second derivatives against central differences of core/muscle's own
// slopes, in every region of each curve, for the default and for gait2354's parameters.
#include "core/stiffness/curve_curvature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace stancesweep::stiffness {
namespace {

using muscle::ThelenParameters;

// Central difference of a slope with step 1e-6: truncation h^2 f''''/6 and rounding
// eps |f'| / h stay below 1e-7 of the curvature's scale for these smooth exponentials,
// so 1e-6 relative (to max(|f''|, |f'|, 1)) catches any wrong factor or region.
constexpr double kStep = 1e-6;
constexpr double kRelativeTolerance = 1e-6;

void expect_curvature_matches(const std::function<muscle::CurvePoint(double)>& curve,
                              const std::function<double(double)>& curvature, double x, const char* what) {
  const double difference = (curve(x + kStep).slope - curve(x - kStep).slope) / (2.0 * kStep);
  const double scale = std::max({std::abs(curvature(x)), std::abs(curve(x).slope), 1.0});
  EXPECT_NEAR(curvature(x), difference, kRelativeTolerance * scale) << what << " at " << x;
}

std::vector<ThelenParameters> parameter_sets() {
  ThelenParameters gait2354_like;  // the curve shapes every gait2354 muscle sets
  gait2354_like.FmaxTendonStrain = 0.033;
  gait2354_like.KshapeActive = 0.5;
  gait2354_like.KshapePassive = 4.0;
  gait2354_like.FmaxMuscleStrain = 0.6;
  return {ThelenParameters{}, gait2354_like};
}

TEST(CurveCurvature, ActiveForceLengthMatchesDifferencesOfItsSlope) {
  for (const ThelenParameters& p : parameter_sets())
    for (double l = 0.3; l <= 1.8; l += 0.03)
      expect_curvature_matches([&](double x) { return muscle::active_force_length(p, x); },
                               [&](double x) { return active_force_length_curvature(p, x); }, l, "f_AL");
}

TEST(CurveCurvature, PassiveForceLengthMatchesAboveOptimalAndIsZeroBelow) {
  for (const ThelenParameters& p : parameter_sets()) {
    for (double l = 1.001; l <= 1.8; l += 0.02)
      expect_curvature_matches([&](double x) { return muscle::passive_force_length(p, x); },
                               [&](double x) { return passive_force_length_curvature(p, x); }, l, "f_PE");
    for (double l : {0.4, 0.9, 1.0}) EXPECT_EQ(passive_force_length_curvature(p, l), 0.0) << l;
  }
}

TEST(CurveCurvature, TendonForceStrainMatchesInTheToeAndIsZeroSlackAndLinear) {
  for (const ThelenParameters& p : parameter_sets()) {
    const double toe = muscle::tendon_toe(p.FmaxTendonStrain).strain;
    for (double e = 0.02 * toe; e < 0.99 * toe; e += 0.02 * toe)
      expect_curvature_matches([&](double x) { return muscle::tendon_force_strain(p, x); },
                               [&](double x) { return tendon_force_strain_curvature(p, x); }, e, "f_SE");
    for (double e : {-0.01, 0.0, 1.01 * toe, 2.0 * p.FmaxTendonStrain})
      EXPECT_EQ(tendon_force_strain_curvature(p, e), 0.0) << e;
    // Just inside the toe the curvature is the toe's exponential rate times the slope.
    EXPECT_GT(tendon_force_strain_curvature(p, toe), 0.0);
  }
}

}  // namespace
}  // namespace stancesweep::stiffness
