#include "runner/spec/axis.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stancesweep::spec {
namespace {

// Exact comparisons throughout: the reader promises that a decimal grid lands on
// the very doubles the same decimals typed as literals parse to.
TEST(Axis, DisplacementGridHoldsTheTypedDecimals) {
  const std::vector<double> typed{-0.5, -0.45, -0.4, -0.35, -0.3, -0.25, -0.2, -0.15, -0.1, -0.05, 0.0,
                                  0.05, 0.1,   0.15, 0.2,   0.25, 0.3,   0.35, 0.4,   0.45, 0.5};
  ASSERT_FALSE(range_problem(-0.5, 0.5, 0.05));
  EXPECT_EQ(expand_range(-0.5, 0.5, 0.05), typed);
}

TEST(Axis, ZeroOnTheGridIsPositiveZero) {
  std::vector<double> values = expand_range(-0.5, 0.5, 0.05);
  EXPECT_FALSE(std::signbit(values[10]));
}

TEST(Axis, StopIsInclusive) {
  std::vector<double> levels = expand_range(150, 900, 50);
  ASSERT_EQ(levels.size(), 16u);
  EXPECT_EQ(levels.front(), 150.0);
  EXPECT_EQ(levels.back(), 900.0);
  EXPECT_EQ(expand_range(0.3, 0.3, 0.1), std::vector<double>{0.3});
}

TEST(Axis, RejectsUnusableRanges) {
  EXPECT_TRUE(range_problem(0, 1, 0));
  EXPECT_TRUE(range_problem(0, 1, -0.1));
  EXPECT_TRUE(range_problem(1, 0, 0.1));
  EXPECT_TRUE(range_problem(0, 1, 0.3));   // 3.33 steps: stop is off the grid
  EXPECT_TRUE(range_problem(0, 1, 1e-9));  // a billion values
  EXPECT_FALSE(range_problem(-0.5, 0.5, 0.05));
}

TEST(Axis, ValueKeysHaveNineDecimalsAndOneZero) {
  EXPECT_EQ(axis_value_key(0.05), "0.050000000");
  EXPECT_EQ(axis_value_key(-0.35), "-0.350000000");
  EXPECT_EQ(axis_value_key(-0.0), "0.000000000");
  EXPECT_EQ(axis_value_key(-1e-12), "0.000000000");
  EXPECT_EQ(axis_value_key(150), "150.000000000");
}

TEST(Axis, DuplicatesAreFoundAtTheKeyResolution) {
  EXPECT_FALSE(find_duplicate({-0.1, 0.0, 0.1}));
  auto twice = find_duplicate({0.1, 0.2, 0.1 + 1e-12});
  ASSERT_TRUE(twice);
  EXPECT_EQ(twice->first, 0u);
  EXPECT_EQ(twice->second, 2u);
  EXPECT_FALSE(find_duplicate({0.1, 0.1 + 2e-9}));
}

}  // namespace
}  // namespace stancesweep::spec
