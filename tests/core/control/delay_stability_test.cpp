// The closed-form stability region of delayed PD feedback on an inverted
// pendulum (core/control/delay_stability.h), against facts known without it.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "core/control/delay_stability.h"

namespace stancesweep::control {
namespace {

const DelayedPdPlant kPlant{70.0, 70.0 * 9.80665, 0.1};  // a 70 kg body, COM 1 m above the ankle

TEST(DelayStability, CriticalDelayIsSqrtTwoIOverG) {
  EXPECT_DOUBLE_EQ(critical_delay_s(kPlant), std::sqrt(2.0 / 9.80665));
  DelayedPdPlant late = kPlant;
  late.delay_s = 1.001 * critical_delay_s(kPlant);
  EXPECT_TRUE(stabilising_derivative_gains(late).empty());
  late.delay_s = 0.99 * critical_delay_s(kPlant);
  EXPECT_FALSE(stabilising_derivative_gains(late).empty());
}

// The boundary gains make s = i w a root of I s^2 - G + (Kp + Kd s) e^{-s d}
// (to rounding: 1e-9 of the terms' size).
TEST(DelayStability, BoundaryCurveIsWhereImaginaryRootsLie) {
  for (double w : {0.5, 2.0, 5.0}) {
    const BoundaryGains g = imaginary_root_gains(kPlant, w);
    const std::complex<double> s(0, w);
    const std::complex<double> f = kPlant.inertia_kg_m2 * s * s - kPlant.gravity_stiffness_Nm +
                                   (g.kp_Nm_per_rad + g.kd_Nms_per_rad * s) * std::exp(-s * kPlant.delay_s);
    EXPECT_LT(std::abs(f), 1e-9 * (kPlant.inertia_kg_m2 * w * w + kPlant.gravity_stiffness_Nm));
  }
}

// Without delay a PD stabilises iff Kp > G and Kd > 0: a tiny delay must give
// nearly that region (lower Kd bound G d -> 0, upper Kp bound very large).
TEST(DelayStability, VanishingDelayGivesTheUndelayedRegion) {
  DelayedPdPlant p = kPlant;
  p.delay_s = 1e-4;
  const GainInterval kds = stabilising_derivative_gains(p);
  EXPECT_NEAR(kds.lower, p.gravity_stiffness_Nm * 1e-4, 1e-12);
  const GainInterval kps = stabilising_proportional_gains(p, 100.0);
  EXPECT_DOUBLE_EQ(kps.lower, p.gravity_stiffness_Nm);
  EXPECT_GT(kps.upper, 1e5);
  EXPECT_EQ(unstable_root_count(p, 2000.0, 100.0), 0);
  EXPECT_EQ(unstable_root_count(p, 600.0, 100.0), 1);  // Kp < G: one real root s > 0
}

// The argument principle and the D-subdivision agree across a grid of gains.
TEST(DelayStability, RootCountAgreesWithTheRegion) {
  const GainInterval kds = stabilising_derivative_gains(kPlant);
  for (double kd : {0.5 * kds.lower, 1.1 * kds.lower, 0.5 * (kds.lower + kds.upper), 0.9 * kds.upper, 1.5 * kds.upper}) {
    const GainInterval kps = stabilising_proportional_gains(kPlant, kd);
    for (double kp : {0.9, 1.05, 1.5, 2.0, 3.0}) {
      const double gain = kp * kPlant.gravity_stiffness_Nm;
      const bool inside = !kps.empty() && gain > kps.lower && gain < kps.upper;
      // Points within 1 % of a boundary are skipped: a root is then too near the axis for a clean count.
      if (!kps.empty() && (std::abs(gain / kps.upper - 1) < 0.01)) continue;
      EXPECT_EQ(unstable_root_count(kPlant, gain, kd) == 0, inside) << "Kp " << gain << ", Kd " << kd;
    }
  }
}

}  // namespace
}  // namespace stancesweep::control
