// Wrapping one segment over an ellipsoid (OpenSim's WrapEllipsoid): equal
// semi-axes must reproduce the sphere, tangent points must solve OpenSim's
// tangency conditions to its tolerance, and the methods and quadrant rules hold.
#include "core/path/wrap_ellipsoid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/input_error.h"
#include "core/path/wrap_sphere.h"

namespace stancesweep::path {
namespace {

using SimTK::Vec3;

// OpenSim stops the tangent-point search once the sum of its four squared
// residuals, in coordinates scaled by 3 / (sum of semi-axes), is below 1e-8, so
// each residual is below 1e-4 there. For a sphere of radius R (scale 1/R) that
// bounds a tangent point's error by 1e-4 R.
constexpr double kTangentResidual = 1e-4;

// OpenSim measures the arc as a polyline of N = floor(chord / 1 mm) chords
// (at most 499); on a circle that is 2 R N sin(theta / 2N).
double opensim_polyline_arc(double radius, double angle, double chord_m) {
  int n = std::min(499, int(chord_m / 0.001));
  return n < 1 ? chord_m : 2.0 * radius * n * std::sin(angle / (2.0 * n));
}

struct Segment {
  Vec3 p1, p2;
};
const Segment kSegments[] = {
    {{-0.1, 0.005, 0.0}, {0.1, 0.005, 0.0}},
    {{-0.1, 0.005, 0.01}, {0.09, 0.01, -0.005}},
    {{0.03, -0.08, 0.02}, {-0.01, 0.09, -0.015}},
    {{0.05, 0.05, 0.05}, {-0.06, -0.02, -0.04}},
};

TEST(WrapEllipsoid, EqualSemiAxesReduceToTheSphereForEveryMethod) {
  const double R = 0.02;
  for (EllipsoidMethod method : {EllipsoidMethod::Hybrid, EllipsoidMethod::Midpoint, EllipsoidMethod::Axial}) {
    for (const Segment& s : kSegments) {
      LineWrap sphere = wrap_line_sphere({R, {}}, s.p1, s.p2);
      LineWrap ellipsoid = wrap_line_ellipsoid({Vec3(R), {}}, method, s.p1, s.p2);
      ASSERT_EQ(sphere.status, WrapStatus::Wrapped);
      ASSERT_EQ(ellipsoid.status, WrapStatus::MandatoryWrap);
      // Tangent points: within OpenSim's solver tolerance, 1e-4 R = 2e-6 m.
      EXPECT_LT((ellipsoid.r1_W - sphere.r1_W).norm(), kTangentResidual * R) << int(method);
      EXPECT_LT((ellipsoid.r2_W - sphere.r2_W).norm(), kTangentResidual * R) << int(method);
      // Arc: OpenSim's polyline over the great circle, up to the tangent-point
      // tolerance at both ends (2 x 2e-6 m).
      double angle = sphere.arc_length_m / R;
      double chord = (sphere.r2_W - sphere.r1_W).norm();
      EXPECT_NEAR(ellipsoid.arc_length_m, opensim_polyline_arc(R, angle, chord), 2 * kTangentResidual * R);
      // The polyline is shorter than the true arc by about R theta (theta/N)^2 / 24.
      EXPECT_LT(ellipsoid.arc_length_m, sphere.arc_length_m);
    }
  }
}

// Residuals of OpenSim's tangency conditions in its scaled coordinates: r on the
// surface, and p in the tangent plane at r.
struct Tangency {
  double on_surface, in_tangent_plane;
};
Tangency tangency(const Vec3& axes, const Vec3& p_m, const Vec3& r_m) {
  double factor = 3.0 / axes.sum();
  Vec3 a = axes * factor, p = p_m * factor, r = r_m * factor;
  Vec3 gradient(2 * r[0] / (a[0] * a[0]), 2 * r[1] / (a[1] * a[1]), 2 * r[2] / (a[2] * a[2]));
  double implicit = SimTK::square(r[0] / a[0]) + SimTK::square(r[1] / a[1]) + SimTK::square(r[2] / a[2]) - 1.0;
  return {implicit, SimTK::dot(gradient, p - r)};
}

TEST(WrapEllipsoid, TangentPointsSatisfyOpenSimsTangencyConditions) {
  const Vec3 axes(0.035, 0.02, 0.02);  // arm26's TRIlonghh
  for (const Segment& s : kSegments) {
    LineWrap w = wrap_line_ellipsoid({axes, {}}, EllipsoidMethod::Hybrid, s.p1, s.p2);
    ASSERT_EQ(w.status, WrapStatus::MandatoryWrap);
    // Each residual below 1e-4 (on the surface), and the tangent-plane residual is
    // the difference of two of them, so below 2e-4.
    for (auto [p, r] : {std::pair{s.p1, w.r1_W}, std::pair{s.p2, w.r2_W}}) {
      Tangency t = tangency(axes, p, r);
      EXPECT_LT(std::abs(t.on_surface), kTangentResidual);
      EXPECT_LT(std::abs(t.in_tangent_plane), 2 * kTangentResidual);
    }
    // Going round the surface is longer than cutting through it.
    double wrapped = (w.r1_W - s.p1).norm() + w.arc_length_m + (s.p2 - w.r2_W).norm();
    EXPECT_GT(wrapped, (s.p2 - s.p1).norm());
  }
}

TEST(WrapEllipsoid, NoWrapWhenTheSegmentMissesOrPointsAtTheCentre) {
  const WrapEllipsoid e{Vec3(0.035, 0.02, 0.02), {}};
  EXPECT_EQ(wrap_line_ellipsoid(e, EllipsoidMethod::Hybrid, {-0.1, 0.025, 0}, {0.1, 0.025, 0}).status,
            WrapStatus::NoWrap);
  EXPECT_EQ(wrap_line_ellipsoid(e, EllipsoidMethod::Hybrid, {-0.1, 0.005, 0}, {-0.05, 0.005, 0}).status,
            WrapStatus::NoWrap);
  // Both end points on one ray from the centre (within 1e-4 in cosine): no wrap.
  EXPECT_EQ(wrap_line_ellipsoid(e, EllipsoidMethod::Hybrid, {0.05, 0.01, 0}, {0.1, 0.02, 0}).status,
            WrapStatus::NoWrap);
  EXPECT_EQ(wrap_line_ellipsoid(e, EllipsoidMethod::Hybrid, {0.03, 0.0, 0}, {0.1, 0.01, 0}).status,
            WrapStatus::InsideRadius);
}

TEST(WrapEllipsoid, HybridIsAxialForASegmentAlongAnAxis) {
  // Along x and crossing x = 0 mid-chord, the "Frans" weight is 1 (|direction_x| = 1
  // is above 0.9 and the crossing is not within 30 % of the chord's ends), so the
  // hybrid method must give exactly the axial result, and the midpoint method the same plane.
  const WrapEllipsoid e{Vec3(0.035, 0.02, 0.02), {}};
  const Vec3 p1(-0.1, 0.004, 0.006), p2(0.1, 0.004, 0.006);
  LineWrap hybrid = wrap_line_ellipsoid(e, EllipsoidMethod::Hybrid, p1, p2);
  LineWrap axial = wrap_line_ellipsoid(e, EllipsoidMethod::Axial, p1, p2);
  EXPECT_EQ(hybrid.r1_W, axial.r1_W);
  EXPECT_EQ(hybrid.r2_W, axial.r2_W);
  EXPECT_EQ(hybrid.arc_length_m, axial.arc_length_m);
  // By symmetry about x = 0 the two tangent points mirror each other (solver tolerance, 2e-6 m).
  EXPECT_LT((Vec3(-hybrid.r1_W[0], hybrid.r1_W[1], hybrid.r1_W[2]) - hybrid.r2_W).norm(), 2e-6);
}

TEST(WrapEllipsoid, QuadrantMovesTheWrapToTheActiveHalf) {
  const Vec3 p1(-0.1, 0.005, 0.002), p2(0.1, 0.005, 0.002);  // cuts above the centre
  LineWrap free = wrap_line_ellipsoid({Vec3(0.035, 0.02, 0.02), {}}, EllipsoidMethod::Hybrid, p1, p2);
  LineWrap below = wrap_line_ellipsoid({Vec3(0.035, 0.02, 0.02), {1, -1}}, EllipsoidMethod::Hybrid, p1, p2);
  EXPECT_GT(free.r1_W[1], 0.0);
  EXPECT_GT(free.r2_W[1], 0.0);
  EXPECT_LT(below.r1_W[1], 0.0);
  EXPECT_LT(below.r2_W[1], 0.0);
  EXPECT_GT(below.arc_length_m, free.arc_length_m);  // the long way round, below
}

TEST(WrapEllipsoid, UnknownMethodIsAnInputError) {
  model::PathWrap w;
  w.method = "spiral";
  w.where = {"arm.osim", 12};
  EXPECT_THROW(parse_ellipsoid_method(w), InputError);
  w.method = "midpoint";
  EXPECT_EQ(parse_ellipsoid_method(w), EllipsoidMethod::Midpoint);
}

}  // namespace
}  // namespace stancesweep::path
