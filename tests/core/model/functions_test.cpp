#include "core/model/functions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stancesweep::model {
namespace {

FunctionSpec spline(std::vector<double> x, std::vector<double> y) {
  FunctionSpec f;
  f.kind = FunctionKind::SimmSpline;
  f.x = std::move(x);
  f.y = std::move(y);
  return f;
}

double cubic(double x) { return 0.3 - 1.2 * x + 0.7 * x * x - 0.45 * x * x * x; }
double cubic_d1(double x) { return -1.2 + 1.4 * x - 1.35 * x * x; }
double cubic_d2(double x) { return 1.4 - 2.7 * x; }

TEST(SimmSpline, ReproducesACubicExactly) {
  // The end conditions take the third derivative of the cubic through the first
  // and last four knots, so a cubic is reproduced exactly (FMM's spline property).
  std::vector<double> x{-2.0944, -1.2, -0.5236, -0.349, 0.1, 0.4, 1.3, 2.0944};
  std::vector<double> y;
  for (double xi : x) y.push_back(cubic(xi));
  ScalarFunction f(spline(x, y));
  for (int i = 0; i <= 400; ++i) {
    double xi = -2.09 + 4.18 * i / 400.0;
    FunctionValue v = f.evaluate(xi);
    // Round-off of the tridiagonal solve on O(1) data: 1e-12.
    EXPECT_NEAR(v.f, cubic(xi), 1e-12) << xi;
    EXPECT_NEAR(v.df, cubic_d1(xi), 1e-11) << xi;
    EXPECT_NEAR(v.ddf, cubic_d2(xi), 1e-10) << xi;
  }
}

TEST(SimmSpline, InterpolatesKnotsAndIsTwiceContinuouslyDifferentiable) {
  std::vector<double> x{-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395,
                        0.490178, 1.52146, 2.0944};
  std::vector<double> y{-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574,
                        -0.005435, -0.00525};  // gait2354's knee_r translation1
  ScalarFunction f(spline(x, y));
  for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(f.value(x[k]), y[k], 1e-16);
  const double e = 1e-9;
  for (std::size_t k = 1; k + 1 < x.size(); ++k) {
    FunctionValue left = f.evaluate(x[k] - e), right = f.evaluate(x[k] + e);
    // Across a knot the value, slope and curvature change by O(e) only.
    EXPECT_NEAR(left.df, right.df, 1e-8) << k;
    EXPECT_NEAR(left.ddf, right.ddf, 1e-6) << k;
  }
}

TEST(SimmSpline, EndConditionMatchesTheCubicThroughTheFirstFourKnots) {
  std::vector<double> x{0.0, 0.3, 1.0, 1.6, 2.5, 3.1};
  std::vector<double> y{1.0, 0.2, -0.4, 0.9, 0.1, 0.5};
  ScalarFunction f(spline(x, y));
  auto divided = [&](std::size_t i) {  // third divided difference over x[i..i+3]
    auto d1 = [&](std::size_t a) { return (y[a + 1] - y[a]) / (x[a + 1] - x[a]); };
    auto d2 = [&](std::size_t a) { return (d1(a + 1) - d1(a)) / (x[a + 2] - x[a]); };
    return (d2(i + 1) - d2(i)) / (x[i + 3] - x[i]);
  };
  // Third derivative of a cubic piece is constant: (f''(b) - f''(a)) / (b - a).
  double first = (f.evaluate(0.25).ddf - f.evaluate(0.05).ddf) / 0.2;
  double last = (f.evaluate(3.05).ddf - f.evaluate(2.6).ddf) / 0.45;
  EXPECT_NEAR(first, 6.0 * divided(0), 1e-9);
  EXPECT_NEAR(last, 6.0 * divided(x.size() - 4), 1e-9);
}

TEST(SimmSpline, ExtrapolatesLinearlyWithZeroCurvature) {
  ScalarFunction f(spline({0.0, 1.0, 2.0, 3.0}, {0.0, 1.0, 0.0, 2.0}));
  FunctionValue end = f.evaluate(3.0), beyond = f.evaluate(4.0), before = f.evaluate(-1.0), start = f.evaluate(0.0);
  EXPECT_NEAR(beyond.f, end.f + end.df, 1e-14);
  EXPECT_EQ(beyond.df, end.df);
  EXPECT_EQ(beyond.ddf, 0.0);
  EXPECT_NEAR(before.f, start.f - start.df, 1e-14);
  EXPECT_EQ(before.ddf, 0.0);
}

TEST(SimmSpline, DerivativesAgreeWithFiniteDifferences) {
  ScalarFunction f(spline({-1.0, -0.2, 0.5, 0.9, 1.7}, {0.4, -0.1, 0.3, 0.35, -0.2}));
  const double h = 1e-5;  // central differences: error ~h^2 f''' ~ 1e-10
  for (double x = -0.95; x < 1.65; x += 0.013) {
    EXPECT_NEAR(f.evaluate(x).df, (f.value(x + h) - f.value(x - h)) / (2 * h), 1e-8) << x;
    EXPECT_NEAR(f.evaluate(x).ddf, (f.evaluate(x + h).df - f.evaluate(x - h).df) / (2 * h), 1e-7) << x;
  }
}

TEST(SimmSpline, TwoKnotsGiveAStraightLine) {
  ScalarFunction f(spline({-2.0944, 0.1745}, {0.0014, 0.0034}));
  double slope = 0.002 / (0.1745 + 2.0944);
  EXPECT_NEAR(f.evaluate(-1.0).df, slope, 1e-15);
  EXPECT_NEAR(f.value(-1.0), 0.0014 + slope * (-1.0 + 2.0944), 1e-15);
  EXPECT_EQ(f.evaluate(-1.0).ddf, 0.0);
}

TEST(Functions, LinearPolynomialPiecewiseAndMultiplier) {
  FunctionSpec linear;
  linear.kind = FunctionKind::Linear;
  linear.coefficients = {2.5, -1.0};  // OpenSim: slope then intercept
  EXPECT_EQ(ScalarFunction(linear).value(2.0), 4.0);

  FunctionSpec poly;
  poly.kind = FunctionKind::Polynomial;
  poly.coefficients = {2.0, -3.0, 0.5, 1.0};  // highest power first: 2x^3 - 3x^2 + 0.5x + 1
  FunctionValue p = ScalarFunction(poly).evaluate(1.5);
  EXPECT_NEAR(p.f, 2 * 3.375 - 3 * 2.25 + 0.75 + 1, 1e-14);
  EXPECT_NEAR(p.df, 6 * 2.25 - 6 * 1.5 + 0.5, 1e-14);
  EXPECT_NEAR(p.ddf, 12 * 1.5 - 6, 1e-14);

  FunctionSpec pwl;
  pwl.kind = FunctionKind::PiecewiseLinear;
  pwl.x = {0.0, 1.0, 3.0};
  pwl.y = {0.0, 2.0, 1.0};
  ScalarFunction g(pwl);
  EXPECT_EQ(g.value(0.5), 1.0);
  EXPECT_EQ(g.evaluate(2.0).df, -0.5);
  EXPECT_EQ(g.value(4.0), 0.5);   // extrapolates with the last slope
  EXPECT_EQ(g.value(-1.0), -2.0);

  FunctionSpec times;
  times.kind = FunctionKind::Multiplier;
  times.scale = -2.0;
  times.inner = std::make_shared<FunctionSpec>(poly);
  FunctionValue m = ScalarFunction(times).evaluate(1.5);
  EXPECT_NEAR(m.f, -2.0 * p.f, 1e-14);
  EXPECT_NEAR(m.ddf, -2.0 * p.ddf, 1e-14);
}

}  // namespace
}  // namespace stancesweep::model
