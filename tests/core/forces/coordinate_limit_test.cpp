// Our CoordinateLimitForce against OpenSim's definition built from Simbody's
// Function::Step, the smooth step OpenSim uses.
#include "core/forces/coordinate_limit.h"

#include <gtest/gtest.h>

namespace stancesweep::forces {
namespace {

double opensim_limit_force(const CoordinateLimitParameters& p, double q, double qdot) {
  SimTK::Function::Step up(0.0, p.upper_stiffness, p.upper_limit, p.upper_limit + p.transition);
  SimTK::Function::Step low(p.lower_stiffness, 0.0, p.lower_limit - p.transition, p.lower_limit);
  SimTK::Vector x(1, q);
  double k_up = up.calcValue(x), k_low = low.calcValue(x);
  return -k_up * (q - p.upper_limit) + k_low * (p.lower_limit - q) -
         p.damping * (k_up / p.upper_stiffness + k_low / p.lower_stiffness) * qdot;
}

TEST(CoordinateLimit, MatchesOpenSimsDefinitionEverywhere) {
  // The knee limit of method.md's rig in SI: -5 and -120 deg, 20 and 10 N m/deg.
  const double deg = SimTK::Pi / 180;
  CoordinateLimitParameters p{-5 * deg, -120 * deg, 20 / deg, 10 / deg, 0.25 / deg, 10 * deg};
  for (double q = -2.5; q <= 0.6; q += 0.0137)
    for (double qdot : {-3.0, 0.0, 1.5}) {
      double expected = opensim_limit_force(p, q, qdot);
      EXPECT_NEAR(coordinate_limit_force(p, q, qdot), expected, 1e-12 * std::max(1.0, std::abs(expected))) << q;
    }
}

TEST(CoordinateLimit, ZeroInsideTheRange) {
  CoordinateLimitParameters p{0.5, -0.5, 100, 100, 5, 0.1};
  EXPECT_EQ(coordinate_limit_force(p, 0.0, 2.0), 0.0);
  EXPECT_EQ(coordinate_limit_force(p, 0.5, 2.0), 0.0);
  EXPECT_LT(coordinate_limit_force(p, 0.7, 0.0), 0.0);  // pushes back below the upper limit
  EXPECT_GT(coordinate_limit_force(p, -0.7, 0.0), 0.0);
  EXPECT_NEAR(coordinate_limit_force(p, 0.7, 0.0), -100 * 0.2, 1e-12);  // full stiffness past the transition
}

}  // namespace
}  // namespace stancesweep::forces
