#include "core/path/wrap_sphere.h"

#include <cmath>

#include "core/path/wrap_geometry.h"

namespace stancesweep::path {

using SimTK::Vec3;
using namespace wrap_geometry;

namespace {

// OpenSim gives up on a segment this close (sine of the angle) to the centre.
constexpr double kThroughCentre = 1e-5;

struct TangentCandidates {
  Vec3 a, b;
};

// The two points where lines from p, in the plane with normal `normal`, touch the sphere.
TangentCandidates tangent_candidates(const Vec3& p, const Vec3& normal, double radius) {
  double distance = p.norm();
  Vec3 to_centre = unit_or_zero(-p);
  Vec3 side = SimTK::cross(normal, to_centre);
  double half_angle = std::asin(radius / distance);
  double tangent_length = distance * std::cos(half_angle);
  double c = std::cos(half_angle), s = std::sin(half_angle);
  return {p + tangent_length * (c * to_centre - s * side), p + tangent_length * (c * to_centre + s * side)};
}

// Candidate pair closest in angle about the centre, and the other two.
struct TangentChoice {
  Vec3 r1, r2, other1, other2;
};

TangentChoice nearest_pair(const TangentCandidates& c1, const TangentCandidates& c2) {
  Vec3 a1 = unit_or_zero(c1.a), b1 = unit_or_zero(c1.b), a2 = unit_or_zero(c2.a), b2 = unit_or_zero(c2.b);
  double aa = SimTK::dot(a1, a2), ab = SimTK::dot(a1, b2), ba = SimTK::dot(b1, a2), bb = SimTK::dot(b1, b2);
  if (aa > ab && aa > ba && aa > bb) return {c1.a, c2.a, c1.b, c2.b};
  if (ab > ba && ab > bb) return {c1.a, c2.b, c1.b, c2.a};
  if (ba > bb) return {c1.b, c2.a, c1.a, c2.b};
  return {c1.b, c2.b, c1.a, c2.a};
}

// OpenSim's test when an end point lies on the active half. Returns NoWrap to stop.
WrapStatus constrained_status(const WrapQuadrant& q, const Vec3& p1, const Vec3& p2, const Vec3& down, double radius) {
  // Foot of the centre on the segment's line; tt is its distance from p1 toward p2 in metres
  // (OpenSim compares it with 1 as if it were a fraction of the segment).
  Vec3 foot = closest_point_on_line(Vec3(0), p1, down);
  double tt = -SimTK::dot(-p1, down);
  if (foot.normSqr() < radius * radius && tt > 0.0 && tt < 1.0) return WrapStatus::MandatoryWrap;
  if (sign_of(p1[q.axis]) != sign_of(p2[q.axis]) && sign_of(foot[q.axis]) != q.sign) return WrapStatus::Wrapped;
  return WrapStatus::NoWrap;
}

// OpenSim's choice of tangent points when an end point lies off the active half.
// Returns whether the wrap goes round the far side.
bool choose_constrained(TangentChoice& choice, const TangentCandidates& c1, const TangentCandidates& c2,
                        const WrapQuadrant& q, const Vec3& p1, const Vec3& p2) {
  Vec3 active_direction(0);
  active_direction[q.axis] = q.sign;
  Vec3 toward_centre = unit_or_zero(-p1 - p2);
  auto pick = [&](const TangentCandidates& c, Vec3& chosen, Vec3& other) {
    bool a = SimTK::dot(unit_or_zero(c.a), toward_centre) > SimTK::dot(unit_or_zero(c.b), toward_centre);
    chosen = a ? c.a : c.b;
    other = a ? c.b : c.a;
  };
  pick(c1, choice.r1, choice.other1);
  pick(c2, choice.r2, choice.other2);
  if (SimTK::dot(unit_or_zero((choice.r1 - p1) + (choice.r2 - p2)), active_direction) < 0.0) {
    choice.r1 = choice.other1;
    choice.r2 = choice.other2;
  }
  Vec3 toward_surface = (choice.r1 - p1) + (choice.r2 - p2);
  return SimTK::dot(choice.r1 + choice.r2, toward_surface) < 0.0;
}

// True when the segment's line meets the sphere at two points strictly between p1 and p2.
bool passes_through(const Vec3& p1, const Vec3& p2, double radius) {
  Vec3 p2_to_p1 = p1 - p2, p2_to_centre = -p2;
  double a = p2_to_p1.normSqr();
  double b = -2.0 * SimTK::dot(p2_to_centre, p2_to_p1);
  double c = p2_to_centre.normSqr() - radius * radius;
  double discriminant = b * b - 4.0 * a * c;
  if (discriminant < 0.0) return false;
  double l1 = (-b + std::sqrt(discriminant)) / (2.0 * a);
  double l2 = (-b - std::sqrt(discriminant)) / (2.0 * a);
  return 0.0 < l1 && l1 < 1.0 && 0.0 < l2 && l2 < 1.0 && !(l1 < l2);
}

}  // namespace

LineWrap wrap_line_sphere(const WrapSphere& sphere, const Vec3& p1_W, const Vec3& p2_W) {
  const double radius = sphere.radius_m;
  const WrapQuadrant& q = sphere.quadrant;
  LineWrap out;
  if (p1_W.norm() < radius || p2_W.norm() < radius) {
    out.status = WrapStatus::InsideRadius;
    return out;
  }
  if (!passes_through(p1_W, p2_W, radius)) return out;

  Vec3 down = unit_or_zero(p1_W - p2_W);
  Vec3 normal = SimTK::cross(down, unit_or_zero(p2_W));
  if (normal.norm() < kThroughCentre) {
    // OpenSim reuses the previous wrap's tangent points here, which it has
    // already multiplied by a NaN scale factor.
    out.status = WrapStatus::Wrapped;
    out.arc_length_m = SimTK::NaN;
    return out;
  }
  normal = unit_or_zero(normal);
  TangentCandidates c1 = tangent_candidates(p1_W, normal, radius), c2 = tangent_candidates(p2_W, normal, radius);
  TangentChoice choice = nearest_pair(c1, c2);

  WrapStatus status = WrapStatus::Wrapped;
  bool far_side = false;
  if (q.constrained()) {
    bool p1_active = sign_of(p1_W[q.axis]) == q.sign, p2_active = sign_of(p2_W[q.axis]) == q.sign;
    if (p1_active || p2_active) {
      status = constrained_status(q, p1_W, p2_W, down, radius);
      if (status == WrapStatus::NoWrap) return out;
    }
    if (!p1_active || !p2_active) far_side = choose_constrained(choice, c1, c2, q, p1_W, p2_W);
  }
  double angle = std::acos(SimTK::dot(unit_or_zero(choice.r1), unit_or_zero(choice.r2)));
  if (far_side) angle = -(2.0 * SimTK::Pi - angle);  // OpenSim's sign: a negative length
  out.status = status;
  out.r1_W = choice.r1;
  out.r2_W = choice.r2;
  out.arc_length_m = radius * angle;
  return out;
}

}  // namespace stancesweep::path
