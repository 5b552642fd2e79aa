// Wrapping one segment over a finite cylinder (OpenSim's WrapCylinder), checked
// against closed forms: tangent circles in the cross-section, the helix of the
// unrolled surface, and the finite length and quadrant rules.
#include "core/path/wrap_cylinder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stancesweep::path {
namespace {

using SimTK::Vec3;

const WrapCylinder kCylinder{0.02, 0.2, {}};  // radius 2 cm, 20 cm long, whole surface

double azimuth(const Vec3& p) { return std::atan2(p[1], p[0]); }

double wrapped_angle(double from, double to) {  // (-pi, pi]
  double d = std::remainder(to - from, 2.0 * SimTK::Pi);
  return d;
}

// Azimuth of the tangent point seen from p on the +side (counter-clockwise about +z) or -side.
double tangent_azimuth(const Vec3& p, double radius, int side) {
  return azimuth(p) + side * std::acos(radius / std::hypot(p[0], p[1]));
}

double distance_to_axis(const Vec3& p) { return std::hypot(p[0], p[1]); }

TEST(WrapCylinder, PlanarWrapTouchesTheTangentPointsOfTheCrossSection) {
  const Vec3 p1(-0.1, 0.01, 0.0), p2(0.1, 0.01, 0.0);  // the segment cuts the cylinder above its axis
  LineWrap w = wrap_line_cylinder(kCylinder, false, p1, p2);
  ASSERT_EQ(w.status, WrapStatus::MandatoryWrap);
  // Closed form: the tangent point from p on the side toward the segment's midpoint (+y here).
  double a1 = tangent_azimuth(p1, kCylinder.radius_m, -1), a2 = tangent_azimuth(p2, kCylinder.radius_m, +1);
  // Rounding in a few dozen operations on 0.1 m values: 1e-12 m (1e-10 rad at 2 cm).
  EXPECT_NEAR(distance_to_axis(w.r1_W), kCylinder.radius_m, 1e-12);
  EXPECT_NEAR(distance_to_axis(w.r2_W), kCylinder.radius_m, 1e-12);
  EXPECT_NEAR(wrapped_angle(a1, azimuth(w.r1_W)), 0.0, 1e-10);
  EXPECT_NEAR(wrapped_angle(a2, azimuth(w.r2_W)), 0.0, 1e-10);
  EXPECT_NEAR(w.r1_W[2], 0.0, 1e-12);
  EXPECT_NEAR(w.r2_W[2], 0.0, 1e-12);
  // The arc is the circle's, R times the angle between the tangent points.
  EXPECT_NEAR(w.arc_length_m, kCylinder.radius_m * std::abs(wrapped_angle(a1, a2)), 1e-12);
  // Straight segments are tangent: each is perpendicular to the radius at its tangent point.
  EXPECT_NEAR(SimTK::dot(w.r1_W - p1, Vec3(w.r1_W[0], w.r1_W[1], 0)), 0.0, 1e-14);
  EXPECT_NEAR(SimTK::dot(w.r2_W - p2, Vec3(w.r2_W[0], w.r2_W[1], 0)), 0.0, 1e-14);
}

TEST(WrapCylinder, HelixWithTangencyAdjustmentMatchesTheUnrolledGeodesic) {
  // A 6 mm helix: long enough (over two 2 mm samples) for OpenSim to adjust tangency.
  const Vec3 p1(-0.1, 0.015, -0.03), p2(0.1, -0.005, 0.05);
  LineWrap w = wrap_line_cylinder(kCylinder, true, p1, p2);
  ASSERT_EQ(w.status, WrapStatus::MandatoryWrap);
  const double R = kCylinder.radius_m;
  // Unrolled, straight-helix-straight is one straight line: the shortest path has
  // horizontal extent t1 + R theta + t2 and rises z2 - z1, with the tangent points at
  // the cross-section's tangent azimuths.
  double t1 = std::sqrt(SimTK::square(distance_to_axis(p1)) - R * R);
  double t2 = std::sqrt(SimTK::square(distance_to_axis(p2)) - R * R);
  double a1 = tangent_azimuth(p1, R, -1), a2 = tangent_azimuth(p2, R, +1);
  double theta = std::abs(wrapped_angle(a1, a2));
  double geodesic = std::hypot(t1 + R * theta + t2, p2[2] - p1[2]);
  // OpenSim only slides the tangent points along the axis, so their azimuths are exact (rounding).
  EXPECT_NEAR(wrapped_angle(a1, azimuth(w.r1_W)), 0.0, 1e-10);
  EXPECT_NEAR(wrapped_angle(a2, azimuth(w.r2_W)), 0.0, 1e-10);
  EXPECT_NEAR(distance_to_axis(w.r1_W), R, 1e-12);
  EXPECT_NEAR(distance_to_axis(w.r2_W), R, 1e-12);
  // The arc is the helix between them: sqrt((R theta)^2 + dz^2).
  EXPECT_NEAR(w.arc_length_m, std::hypot(R * theta, w.r2_W[2] - w.r1_W[2]), 1e-12);
  // OpenSim stops when each segment's slope is within 0.1 deg of the helix's first
  // 2 mm chord. A slope error d changes the length by about L d^2 / 2 = 0.23 m *
  // (1.7e-3)^2 / 2 = 3.4e-7 m; allow 1e-6 m.
  double total = (w.r1_W - p1).norm() + w.arc_length_m + (p2 - w.r2_W).norm();
  EXPECT_NEAR(total, geodesic, 1e-6);
  EXPECT_GE(total, geodesic - 1e-12);  // nothing is shorter than the geodesic
  // Without the adjustment (a path with one wrap) OpenSim's first estimate is coarser.
  LineWrap rough = wrap_line_cylinder(kCylinder, false, p1, p2);
  double rough_total = (rough.r1_W - p1).norm() + rough.arc_length_m + (p2 - rough.r2_W).norm();
  EXPECT_GT(std::abs(rough_total - geodesic), std::abs(total - geodesic));
}

TEST(WrapCylinder, SegmentThatMissesDoesNotWrap) {
  EXPECT_EQ(wrap_line_cylinder(kCylinder, false, {-0.1, 0.03, 0}, {0.1, 0.03, 0}).status, WrapStatus::NoWrap);
  // A segment whose line would cut the cylinder, but which ends before reaching it.
  EXPECT_EQ(wrap_line_cylinder(kCylinder, false, {-0.1, 0.01, 0}, {-0.05, 0.01, 0}).status, WrapStatus::NoWrap);
}

TEST(WrapCylinder, NoWrapBeyondTheFiniteLength) {
  // Cuts the infinite cylinder at z = 0.15, outside +-0.1.
  EXPECT_EQ(wrap_line_cylinder(kCylinder, false, {-0.1, 0.01, 0.15}, {0.1, 0.01, 0.15}).status, WrapStatus::NoWrap);
  // A steep segment: its tangent points lie near z = -0.035 and z = +0.035.
  const WrapCylinder short_cylinder{0.02, 0.06, {}};  // ends at z = +-0.03
  const Vec3 p1(-0.03, 0.005, -0.1), p2(0.03, 0.005, 0.1);
  EXPECT_EQ(wrap_line_cylinder(short_cylinder, false, p1, p2).status, WrapStatus::NoWrap);
  // Raised 4 cm, one tangent point (z near 0.005) lies on the cylinder: that is enough.
  const Vec3 up(0, 0, 0.04);
  LineWrap w = wrap_line_cylinder(short_cylinder, false, p1 + up, p2 + up);
  ASSERT_TRUE(w.wraps());
  EXPECT_TRUE(std::abs(w.r1_W[2]) < 0.03 || std::abs(w.r2_W[2]) < 0.03);
  EXPECT_TRUE(std::abs(w.r1_W[2]) > 0.03 || std::abs(w.r2_W[2]) > 0.03);
}

TEST(WrapCylinder, EndPointInsideOrOnTheAxisIsReported) {
  EXPECT_EQ(wrap_line_cylinder(kCylinder, false, {0.01, 0.0, 0.0}, {0.1, 0.01, 0}).status, WrapStatus::InsideRadius);
  // On the axis beyond the ends still counts: OpenSim measures the distance to the infinite axis.
  EXPECT_EQ(wrap_line_cylinder(kCylinder, false, {0.0, 0.0, 0.5}, {0.1, 0.01, 0}).status, WrapStatus::InsideRadius);
}

TEST(WrapCylinder, ReversingTheSegmentSwapsTheTangentPoints) {
  const Vec3 p1(-0.1, 0.015, -0.03), p2(0.1, -0.005, 0.05);
  for (bool adjust : {false, true}) {
    LineWrap forward = wrap_line_cylinder(kCylinder, adjust, p1, p2);
    LineWrap backward = wrap_line_cylinder(kCylinder, adjust, p2, p1);
    // The algorithm is symmetric up to rounding and the 0.1 deg tangency tolerance.
    double tolerance = adjust ? 1e-5 : 1e-12;
    EXPECT_LT((forward.r1_W - backward.r2_W).norm(), tolerance);
    EXPECT_LT((forward.r2_W - backward.r1_W).norm(), tolerance);
    EXPECT_NEAR(forward.arc_length_m, backward.arc_length_m, tolerance);
  }
}

TEST(WrapCylinder, MirrorImageGivesMirrorImageWrap) {
  auto mirror = [](Vec3 p) { return Vec3(p[0], -p[1], p[2]); };
  const Vec3 p1(-0.1, 0.01, -0.03), p2(0.08, 0.015, 0.05);
  LineWrap w = wrap_line_cylinder(kCylinder, false, p1, p2);
  LineWrap m = wrap_line_cylinder(kCylinder, false, mirror(p1), mirror(p2));
  EXPECT_LT((mirror(w.r1_W) - m.r1_W).norm(), 1e-12);  // rounding
  EXPECT_LT((mirror(w.r2_W) - m.r2_W).norm(), 1e-12);
  EXPECT_NEAR(w.arc_length_m, m.arc_length_m, 1e-12);
}

TEST(WrapCylinder, QuadrantForbidsWrappingOnTheInactiveSide) {
  // Both end points on the active (+y) side and the segment misses: no wrap.
  WrapCylinder plus_y{0.02, 0.2, {1, +1}};
  EXPECT_EQ(wrap_line_cylinder(plus_y, false, {-0.1, 0.03, 0}, {0.1, 0.03, 0}).status, WrapStatus::NoWrap);
  // The same segment with the -y half active: both end points lie on the inactive
  // side, and OpenSim sends the path round the active half, below the axis.
  WrapCylinder minus_y{0.02, 0.2, {1, -1}};
  const Vec3 p1(-0.1, 0.03, 0), p2(0.1, 0.03, 0);
  LineWrap w = wrap_line_cylinder(minus_y, false, p1, p2);
  ASSERT_EQ(w.status, WrapStatus::Wrapped);
  double a1 = tangent_azimuth(p1, 0.02, +1), a2 = tangent_azimuth(p2, 0.02, -1);  // the lower tangent points
  EXPECT_NEAR(wrapped_angle(a1, azimuth(w.r1_W)), 0.0, 1e-10);
  EXPECT_NEAR(wrapped_angle(a2, azimuth(w.r2_W)), 0.0, 1e-10);
  EXPECT_NEAR(w.arc_length_m, 0.02 * std::abs(wrapped_angle(a1, a2)), 1e-12);
}

TEST(WrapCylinder, QuadrantKeepsAMandatoryWrapOnTheActiveSide) {
  // The segment cuts the cylinder above the axis; with the -y half active the path
  // must pass below it instead.
  WrapCylinder minus_y{0.02, 0.2, {1, -1}};
  LineWrap w = wrap_line_cylinder(minus_y, false, {-0.1, 0.01, 0}, {0.1, 0.01, 0});
  ASSERT_EQ(w.status, WrapStatus::Wrapped);  // not mandatory: neither end point is on the active half
  double a1 = tangent_azimuth({-0.1, 0.01, 0}, 0.02, +1), a2 = tangent_azimuth({0.1, 0.01, 0}, 0.02, -1);
  EXPECT_LT(w.r1_W[1], 0.0);
  EXPECT_LT(w.r2_W[1], 0.0);
  EXPECT_NEAR(wrapped_angle(a1, azimuth(w.r1_W)), 0.0, 1e-10);
  EXPECT_NEAR(wrapped_angle(a2, azimuth(w.r2_W)), 0.0, 1e-10);
  EXPECT_NEAR(w.arc_length_m, 0.02 * std::abs(wrapped_angle(a1, a2)), 1e-12);
}

}  // namespace
}  // namespace stancesweep::path
