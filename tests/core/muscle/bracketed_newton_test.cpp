// The safeguarded Newton iteration behind both equilibrium solves.
#include "core/muscle/bracketed_newton.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stancesweep::muscle {
namespace {

TEST(BracketedNewton, FindsASmoothRootToTheTolerance) {
  auto cubic = [](double x) { return CurvePoint{x * x * x - 2.0, 3.0 * x * x}; };
  const BracketedRoot r = bracketed_newton(cubic, 0.0, 3.0, 1.0, 1e-12, 100);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x, std::cbrt(2.0), 1e-12);  // |f| <= 1e-12 with f' ~ 4.8 puts x within 1e-12
  EXPECT_LE(std::abs(r.f), 1e-12);
  EXPECT_LT(r.iterations, 10);  // Newton, not bisection (which needs ~40)
}

TEST(BracketedNewton, WorksWithAFallingFunction) {
  auto falling = [](double x) { return CurvePoint{1.0 - x, -1.0}; };
  const BracketedRoot r = bracketed_newton(falling, -5.0, 5.0, 4.0, 1e-12, 100);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 1.0, 1e-12);
}

TEST(BracketedNewton, BisectsWhenNewtonWouldLeaveTheBracket) {
  // atan's Newton iteration diverges from x0 = 3; the bracket keeps it in check.
  auto arctan = [](double x) { return CurvePoint{std::atan(x), 1.0 / (1.0 + x * x)}; };
  const BracketedRoot r = bracketed_newton(arctan, -10.0, 4.0, 3.0, 1e-14, 100);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 0.0, 1e-14);
}

TEST(BracketedNewton, CopesWithAWrongSlope) {
  // A slope of the wrong sign sends Newton away; bisection still converges.
  auto wrong = [](double x) { return CurvePoint{x - 0.3, -1.0}; };
  const BracketedRoot r = bracketed_newton(wrong, 0.0, 1.0, 0.5, 1e-12, 200);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x, 0.3, 1e-12);
}

TEST(BracketedNewton, StopsAtAJumpAndSaysItDidNotConverge) {
  auto step = [](double x) { return CurvePoint{x < 0.25 ? -1.0 : 1.0, 0.0}; };
  const BracketedRoot r = bracketed_newton(step, 0.0, 1.0, 0.5, 1e-9, 200);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.bracketed);
  EXPECT_LT(r.iterations, 200);  // ends when the bracket is two adjacent doubles
  EXPECT_EQ(std::nextafter(r.lo, 1.0), r.hi);
  EXPECT_NEAR(r.lo, 0.25, 1e-15);
}

TEST(BracketedNewton, ReportsAMissingSignChange) {
  auto positive = [](double x) { return CurvePoint{1.0 + x * x, 2.0 * x}; };
  const BracketedRoot r = bracketed_newton(positive, -1.0, 1.0, 0.0, 1e-9, 100);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.bracketed);
  EXPECT_EQ(r.iterations, 0);
}

TEST(BracketedNewton, AcceptsARootAtAnEnd) {
  auto line = [](double x) { return CurvePoint{x - 1.0, 1.0}; };
  const BracketedRoot r = bracketed_newton(line, 1.0, 2.0, 1.5, 1e-12, 100);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.x, 1.0);
}

TEST(BracketedNewton, NeverExceedsItsIterationLimit) {
  auto slow = [](double x) { return CurvePoint{std::sin(50.0 * x) + 0.5 * x - 0.1, 0.0}; };
  const BracketedRoot r = bracketed_newton(slow, -3.0, 3.0, 0.0, 0.0, 7);
  EXPECT_LE(r.iterations, 7);
}

}  // namespace
}  // namespace stancesweep::muscle
