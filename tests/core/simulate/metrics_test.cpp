#include <gtest/gtest.h>

#include <cmath>

#include "core/simulate/base_of_support.h"
#include "core/simulate/stability.h"

namespace stancesweep::simulate {
namespace {

TEST(StabilityIndex, FollowsMethodSection6) {
  EXPECT_EQ(stability_index(-1.0), 0.0);
  EXPECT_EQ(stability_index(0.0), 0.0);
  EXPECT_NEAR(stability_index(1e-9), 1e-18, 1e-30);  // 1 - exp(-T^2) ~ T^2 for small T
  EXPECT_DOUBLE_EQ(stability_index(1.0), 1.0 - std::exp(-1.0));  // 4 ulp
  EXPECT_DOUBLE_EQ(stability_index(1.999), 1.0 - std::exp(-1.999 * 1.999));
  EXPECT_EQ(stability_index(2.0), 1.0);
  EXPECT_EQ(stability_index(5.0), 1.0);
  EXPECT_EQ(stability_index(std::nan("")), 0.0);  // a failed measurement is never counted as stable
}

TEST(BaseOfSupport, HullOfTwoFeet) {
  // Two rectangles of four points plus interior points.
  std::vector<Point2> pts{{0, 0}, {0.2, 0}, {0.2, 0.08}, {0, 0.08}, {0.1, 0.04},
                          {0, 0.2}, {0.2, 0.2}, {0.2, 0.28}, {0, 0.28}, {0.1, 0.24}};
  std::vector<Point2> hull = convex_hull(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_EQ(hull[0], (Point2{0, 0}));
  Point2 c = hull_centroid(hull);
  EXPECT_NEAR(c[0], 0.1, 1e-15);
  EXPECT_NEAR(c[1], 0.14, 1e-15);
  EXPECT_NEAR(signed_distance_to_hull(hull, {0.1, 0.14}), 0.1, 1e-15);   // nearest edges x = 0 and x = 0.2
  EXPECT_NEAR(signed_distance_to_hull(hull, {0.25, 0.14}), -0.05, 1e-15);
  EXPECT_NEAR(signed_distance_to_hull(hull, {0.23, 0.32}), -0.05, 1e-15);  // nearest to the corner (0.2, 0.28)
  EXPECT_EQ(signed_distance_to_hull(hull, {0.2, 0.1}), 0.0);
}

TEST(BaseOfSupport, WitnessIsContinuousAcrossTheEdge) {
  std::vector<Point2> hull = convex_hull({{-0.1, -0.1}, {0.15, -0.12}, {0.2, 0.1}, {-0.05, 0.2}});
  const double h = 1e-9;
  for (double z = -0.05; z < 0.1; z += 0.01) {
    // Find the crossing along +x by bisection and check the value changes by O(h).
    double lo = 0.0, hi = 0.5;
    for (int i = 0; i < 60; ++i) (signed_distance_to_hull(hull, {(lo + hi) / 2, z}) > 0 ? lo : hi) = (lo + hi) / 2;
    EXPECT_NEAR(signed_distance_to_hull(hull, {lo - h, z}), signed_distance_to_hull(hull, {lo + h, z}), 3 * h);
  }
}

TEST(BaseOfSupport, DegenerateHulls) {
  EXPECT_EQ(convex_hull({{0, 0}, {1, 1}, {2, 2}}).size(), 2u);  // collinear
  std::vector<Point2> line = convex_hull({{0, 0}, {1, 0}});
  EXPECT_NEAR(signed_distance_to_hull(line, {0.5, 0.0}), 0.0, 1e-15);
  EXPECT_LT(signed_distance_to_hull(line, {0.5, 0.3}), 0.0);
}

}  // namespace
}  // namespace stancesweep::simulate
