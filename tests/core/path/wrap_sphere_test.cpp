// Wrapping one segment over a sphere (OpenSim's WrapSphere), checked against
// the closed form: the great circle in the plane of the segment and the centre,
// with the tangent points at acos(R / distance) from each end point's direction.
#include "core/path/wrap_sphere.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stancesweep::path {
namespace {

using SimTK::Vec3;

constexpr double kRadius = 0.02;

// Closed form in the plane of p1, p2 and the centre: polar angles measured from
// p1's direction toward p2's; each tangent point lies acos(R/|p|) from its end
// point's direction, toward the other end point ("near" side) or away ("far").
struct GreatCircle {
  Vec3 e1, e2;  // in-plane orthonormal basis, e1 along p1
  double phi1 = 0, phi2 = 0;  // polar angles of the tangent points
  Vec3 point(double phi) const { return kRadius * (std::cos(phi) * e1 + std::sin(phi) * e2); }
};

GreatCircle great_circle(const Vec3& p1, const Vec3& p2, bool near_side) {
  GreatCircle c;
  c.e1 = p1 / p1.norm();
  Vec3 across = p2 - SimTK::dot(p2, c.e1) * c.e1;
  c.e2 = across / across.norm();
  double angle12 = std::atan2(SimTK::dot(p2, c.e2), SimTK::dot(p2, c.e1));
  double b1 = std::acos(kRadius / p1.norm()), b2 = std::acos(kRadius / p2.norm());
  c.phi1 = near_side ? b1 : -b1;
  c.phi2 = near_side ? angle12 - b2 : angle12 + b2;
  return c;
}

TEST(WrapSphere, GreatCircleArcBetweenTheTangentPoints) {
  const Vec3 p1(-0.1, 0.005, 0.01), p2(0.09, 0.01, -0.005);  // passes 7 mm from the centre
  LineWrap w = wrap_line_sphere({kRadius, {}}, p1, p2);
  // Unconstrained, OpenSim reports Wrapped (never MandatoryWrap) for a sphere.
  ASSERT_EQ(w.status, WrapStatus::Wrapped);
  GreatCircle c = great_circle(p1, p2, true);
  // Rounding in a few dozen operations on 0.1 m values: 1e-12 m.
  EXPECT_LT((w.r1_W - c.point(c.phi1)).norm(), 1e-12);
  EXPECT_LT((w.r2_W - c.point(c.phi2)).norm(), 1e-12);
  EXPECT_NEAR(w.arc_length_m, kRadius * (c.phi2 - c.phi1), 1e-12);
  // On the sphere, and each straight segment tangent (perpendicular to the radius).
  EXPECT_NEAR(w.r1_W.norm(), kRadius, 1e-14);
  EXPECT_NEAR(w.r2_W.norm(), kRadius, 1e-14);
  EXPECT_NEAR(SimTK::dot(p1 - w.r1_W, w.r1_W), 0.0, 1e-15);
  EXPECT_NEAR(SimTK::dot(p2 - w.r2_W, w.r2_W), 0.0, 1e-15);
}

TEST(WrapSphere, NoWrapUnlessTheSegmentPassesThrough) {
  EXPECT_EQ(wrap_line_sphere({kRadius, {}}, {-0.1, 0.03, 0}, {0.1, 0.03, 0}).status, WrapStatus::NoWrap);
  // The line would cut the sphere, but the segment stops short of it.
  EXPECT_EQ(wrap_line_sphere({kRadius, {}}, {-0.1, 0.005, 0}, {-0.05, 0.005, 0}).status, WrapStatus::NoWrap);
  EXPECT_EQ(wrap_line_sphere({kRadius, {}}, {0.01, 0.0, 0}, {0.1, 0.005, 0}).status, WrapStatus::InsideRadius);
}

TEST(WrapSphere, SegmentThroughTheCentreNeverWraps) {
  // OpenSim falls back on the previous wrap's points, which it has scaled by NaN:
  // the result is NaN, and a path never selects a NaN length change.
  LineWrap w = wrap_line_sphere({kRadius, {}}, {-0.1, 0, 0}, {0.1, 0, 0});
  EXPECT_EQ(w.status, WrapStatus::Wrapped);
  EXPECT_TRUE(std::isnan(w.arc_length_m));
}

TEST(WrapSphere, ReversingTheSegmentSwapsTheTangentPoints) {
  const Vec3 p1(-0.1, 0.005, 0.01), p2(0.09, 0.01, -0.005);
  LineWrap forward = wrap_line_sphere({kRadius, {}}, p1, p2);
  LineWrap backward = wrap_line_sphere({kRadius, {}}, p2, p1);
  EXPECT_LT((forward.r1_W - backward.r2_W).norm(), 1e-12);  // rounding
  EXPECT_LT((forward.r2_W - backward.r1_W).norm(), 1e-12);
  EXPECT_NEAR(forward.arc_length_m, backward.arc_length_m, 1e-12);
}

TEST(WrapSphere, QuadrantSendsThePathRoundTheActiveHalf) {
  // The segment cuts the sphere above the centre; with the -y half active the
  // path must go round below it, over the far tangent points.
  const Vec3 p1(-0.1, 0.005, 0), p2(0.1, 0.005, 0);
  LineWrap w = wrap_line_sphere({kRadius, {1, -1}}, p1, p2);
  ASSERT_EQ(w.status, WrapStatus::Wrapped);
  GreatCircle c = great_circle(p1, p2, false);
  EXPECT_LT((w.r1_W - c.point(c.phi1)).norm(), 1e-12);
  EXPECT_LT((w.r2_W - c.point(c.phi2)).norm(), 1e-12);
  EXPECT_LT(w.r1_W[1], 0.0);
  EXPECT_LT(w.r2_W[1], 0.0);
  EXPECT_NEAR(w.arc_length_m, kRadius * std::abs(c.phi2 - c.phi1 - 2.0 * SimTK::Pi), 1e-12);
  // With the +y half active the same segment is a mandatory wrap over the top.
  LineWrap top = wrap_line_sphere({kRadius, {1, +1}}, p1, p2);
  EXPECT_EQ(top.status, WrapStatus::MandatoryWrap);
  GreatCircle n = great_circle(p1, p2, true);
  EXPECT_LT((top.r1_W - n.point(n.phi1)).norm(), 1e-12);
}

}  // namespace
}  // namespace stancesweep::path
