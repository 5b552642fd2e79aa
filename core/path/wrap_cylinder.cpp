#include "core/path/wrap_cylinder.h"

#include <cmath>

#include "core/path/wrap_geometry.h"

namespace stancesweep::path {

using SimTK::Vec3;
using namespace wrap_geometry;

namespace {

const Vec3 kAxis(0, 0, 1);
// OpenSim samples the helix every 2 mm and checks tangency at the second sample.
constexpr double kHelixSample_m = 0.002;
constexpr int kMaxTangencyPasses = 100;
const double kTangencyTolerance_rad = 0.1 * SimTK_DEGREE_TO_RADIAN;
// OpenSim cuts a segment this far either side of a tangent point, along the axis, with a plane.
constexpr double kSlideReach_m = 10.0;

Vec3 foot_on_axis(const Vec3& p) { return Vec3(0, 0, p[2]); }

double angle_between(const Vec3& u, const Vec3& v) { return std::acos(SimTK::dot(u, v) / (u.norm() * v.norm())); }

// The two points of the cross-section circle through p where lines from p touch it.
struct TangentCandidates {
  Vec3 a, b;
  double distance_to_axis_m = 0.0;
};

TangentCandidates tangent_candidates(const Vec3& p, double radius) {
  Vec3 foot = foot_on_axis(p);
  double distance = (p - foot).norm();
  Vec3 outward = unit_or_zero(p - foot);
  // The chord of contact lies radius^2 / distance from the axis (similar triangles).
  double along = radius * (radius / distance);
  double half_chord = std::sqrt(radius * radius - along * along);
  Vec3 centre = foot + along * outward;
  Vec3 side = SimTK::cross(kAxis, outward);
  return {centre + half_chord * side, centre - half_chord * side, distance};
}

struct TangentChoice {
  Vec3 r1, r2;
  bool far_side = false;  // take the apex on the far side of the axis from the segment
  bool long_way = false;  // the helix turns the long way round the axis
};

// Unconstrained: the pair of candidates closest in angle about the axis.
TangentChoice nearest_pair(const TangentCandidates& c1, const TangentCandidates& c2, const Vec3& foot1,
                           const Vec3& foot2) {
  Vec3 a1 = unit_or_zero(c1.a - foot1), b1 = unit_or_zero(c1.b - foot1);
  Vec3 a2 = unit_or_zero(c2.a - foot2), b2 = unit_or_zero(c2.b - foot2);
  double aa = SimTK::dot(a1, a2), ab = SimTK::dot(a1, b2), ba = SimTK::dot(b1, a2), bb = SimTK::dot(b1, b2);
  if (aa > ab && aa > ba && aa > bb) return {c1.a, c2.a};
  if (ab > ba && ab > bb) return {c1.a, c2.b};
  if (ba > bb) return {c1.b, c2.a};
  return {c1.b, c2.b};
}

// Constrained: OpenSim's rules for keeping the wrap on the active half.
TangentChoice constrained_pair(const TangentCandidates& c1, const TangentCandidates& c2, const Vec3& foot1,
                               const Vec3& foot2, const WrapQuadrant& quadrant, const Vec3& p1, const Vec3& p2) {
  double alpha = angle_between(c1.a - foot1, c2.b - foot2);
  double beta = angle_between(c1.b - foot1, c2.a - foot2);
  auto active = [&](const Vec3& r) { return sign_of(r[quadrant.axis]) == quadrant.sign; };
  const TangentChoice ab{c1.a, c2.b, alpha > beta};
  const TangentChoice ba{c1.b, c2.a, !(alpha > beta)};
  TangentChoice choice;
  if (active(c1.a) && active(c1.b)) {
    choice = active(c2.a) ? ba : ab;
  } else if (active(c1.a)) {
    choice = ab;
  } else if (active(c1.b)) {
    choice = ba;
  } else if (active(c2.a)) {
    choice = ba;
  } else if (active(c2.b)) {
    choice = ab;
  } else {  // no candidate on the active half
    choice = alpha > beta ? ab : ba;
    choice.far_side = true;
  }
  Vec3 toward_surface = (choice.r1 - p1) + (choice.r2 - p2);
  Vec3 outward = (choice.r1 - foot1) + (choice.r2 - foot2);
  choice.long_way = SimTK::dot(outward, toward_surface) < 0.0;
  return choice;
}

// OpenSim's pre-checks on the whole segment. Returns NoWrap to stop.
WrapStatus segment_status(const WrapQuadrant& quadrant, const Vec3& p1, const Vec3& p2, const LinePair& axis_lines,
                          double radius) {
  bool through_core = (axis_lines.on_first - axis_lines.on_second).normSqr() < radius * radius &&
                      axis_lines.s > 0.0 && axis_lines.s < 1.0;
  if (!quadrant.constrained()) return through_core ? WrapStatus::MandatoryWrap : WrapStatus::NoWrap;
  int axis = quadrant.axis, sign = quadrant.sign;
  if (sign_of(p1[axis]) != sign && sign_of(p2[axis]) != sign) return WrapStatus::Wrapped;
  if (through_core) return WrapStatus::MandatoryWrap;
  // A parallel segment leaves the nearest point undefined in OpenSim; NaN makes its sign -1.
  if (sign_of(p1[axis]) != sign_of(p2[axis]) && sign_of(axis_lines.on_first[axis]) != sign)
    return WrapStatus::Wrapped;
  return WrapStatus::NoWrap;
}

// The apex: a point on the surface between the tangent points, in the plane of
// the segment and the axis, at the segment point dividing it in the ratio of
// the end points' distances to the axis.
Vec3 apex_point(const Vec3& p1, const Vec3& p2, double distance1, double distance2, double radius, bool far_side) {
  double t = distance1 / (distance1 + distance2);
  Vec3 on_segment = p1 + t * (p2 - p1);
  Vec3 on_axis = foot_on_axis(on_segment);
  Vec3 normal = unit_or_zero(SimTK::cross(unit_or_zero(p1 - on_axis), unit_or_zero(p2 - on_axis)));
  Vec3 apex1 = on_axis + radius * unit_or_zero(SimTK::cross(kAxis, normal));
  Vec3 apex2 = on_axis + radius * unit_or_zero(SimTK::cross(normal, kAxis));
  bool first_nearer = (on_segment - apex1).normSqr() < (on_segment - apex2).normSqr();
  return first_nearer != far_side ? apex1 : apex2;
}

// Slides each tangent point along the axis to where the plane through p1, p2
// and the apex crosses it, when that keeps it between the end points' feet.
void slide_to_apex_plane(TangentChoice& choice, const Vec3& p1, const Vec3& p2, const Vec3& apex) {
  Vec3 normal = unit_or_zero(SimTK::cross(unit_or_zero(p1 - apex), unit_or_zero(p2 - apex)));
  double offset = -SimTK::dot(p1, normal);
  auto cut = [&](const Vec3& r) {
    return intersect_segment_with_plane(r - kSlideReach_m * kAxis, r + kSlideReach_m * kAxis, normal, offset);
  };
  Vec3 foot1 = foot_on_axis(p1), foot2 = foot_on_axis(p2);
  // OpenSim passes foot2, a point, where the line's direction belongs. foot2 lies
  // on the axis, so that direction is +-z (or zero when foot2 is the origin).
  if (auto r1 = cut(choice.r1)) {
    Vec3 on_axis = closest_point_on_line(*r1, foot1, foot2);
    if ((on_axis - foot2).normSqr() < (foot1 - foot2).normSqr()) choice.r1 = *r1;
  }
  if (auto r2 = cut(choice.r2)) {
    Vec3 on_axis = closest_point_on_line(*r2, foot1, foot2);
    if ((on_axis - foot1).normSqr() < (foot2 - foot1).normSqr()) choice.r2 = *r2;
  }
}

// The helix from r1 to r2 on the surface: OpenSim's spiral path.
struct Helix {
  Vec3 start_on_axis, axial, radial_start, turn_axis;
  double turn_rad = 0.0, sense = 1.0, length_m = 0.0;

  Vec3 point(double t, double radius) const {
    SimTK::Rotation turn;
    turn.setRotationFromAngleAboutNonUnitVector(sense * t * turn_rad, turn_axis);
    return start_on_axis + radius * (turn * radial_start) + t * axial;
  }
};

Helix make_helix(const Vec3& r1, const Vec3& r2, bool long_way, double radius) {
  Helix h;
  h.start_on_axis = foot_on_axis(r1);
  h.axial = foot_on_axis(r2) - h.start_on_axis;
  h.radial_start = (r1 - h.start_on_axis) / radius;
  Vec3 radial_end = (r2 - foot_on_axis(r2)) / radius;
  h.turn_rad = angle_between(h.radial_start, radial_end);
  if (long_way) h.turn_rad = 2.0 * SimTK::Pi - h.turn_rad;
  h.sense = long_way ? -1.0 : 1.0;
  h.turn_axis = unit_or_zero(SimTK::cross(h.radial_start, radial_end));
  // Unrolled, the helix is the hypotenuse of arc length and axial travel.
  h.length_m = std::sqrt(SimTK::square(radius * h.turn_rad) + h.axial.normSqr());
  return h;
}

// OpenSim's _adjust_tangent_point: when the segment p-r and the helix's first
// chord r-w make angles with the axis that differ by more than the tolerance,
// move r 1.5 times toward where line p-w meets the axis-parallel line through r.
bool adjust_tangent_point(const Vec3& p, Vec3& r, const Vec3& w) {
  double segment_angle = std::acos(SimTK::dot(unit_or_zero(r - p), kAxis));
  double helix_angle = std::acos(SimTK::dot(unit_or_zero(w - r), kAxis));
  if (!(std::abs(segment_angle - helix_angle) > kTangencyTolerance_rad)) return false;
  Vec3 p_on_line = closest_point_on_line(p, r, kAxis);
  Vec3 w_on_line = closest_point_on_line(w, r, kAxis);
  LinePair lines = closest_points_of_lines(p, w, p_on_line, w_on_line);
  if (lines.parallel) return false;  // OpenSim would read an uninitialised point
  r += 1.5 * (lines.on_second - r);
  return true;
}

double helix_length(TangentChoice& choice, const Vec3& p1, const Vec3& p2, double radius, bool adjust_tangency) {
  for (int pass = 0;; ++pass) {
    Helix h = make_helix(choice.r1, choice.r2, choice.long_way, radius);
    double samples = std::floor(h.length_m / kHelixSample_m);
    if (!adjust_tangency || !(samples >= 2.0) || pass >= kMaxTangencyPasses) return h.length_m;
    double t = 1.0 / samples;
    bool moved1 = adjust_tangent_point(p1, choice.r1, h.point(t, radius));
    bool moved2 = adjust_tangent_point(p2, choice.r2, h.point(1.0 - t, radius));
    if (!moved1 && !moved2) return h.length_m;
  }
}

bool beyond_ends(const Vec3& r, double half_length) { return r[2] < -half_length || r[2] > half_length; }

}  // namespace

LineWrap wrap_line_cylinder(const WrapCylinder& cylinder, bool adjust_tangency, const Vec3& p1_W, const Vec3& p2_W) {
  const double radius = cylinder.radius_m, half_length = 0.5 * cylinder.length_m;
  LineWrap out;
  auto inside = [&](const Vec3& p) { return p[0] * p[0] + p[1] * p[1] < radius * radius; };
  if (inside(p1_W) || inside(p2_W)) {
    out.status = WrapStatus::InsideRadius;
    return out;
  }
  LinePair axis_lines = closest_points_of_lines(p1_W, p2_W, Vec3(0, 0, -half_length), Vec3(0, 0, half_length));
  WrapStatus status = segment_status(cylinder.quadrant, p1_W, p2_W, axis_lines, radius);
  if (status == WrapStatus::NoWrap) return out;

  TangentCandidates c1 = tangent_candidates(p1_W, radius), c2 = tangent_candidates(p2_W, radius);
  Vec3 foot1 = foot_on_axis(p1_W), foot2 = foot_on_axis(p2_W);
  TangentChoice choice = cylinder.quadrant.constrained()
                             ? constrained_pair(c1, c2, foot1, foot2, cylinder.quadrant, p1_W, p2_W)
                             : nearest_pair(c1, c2, foot1, foot2);
  Vec3 apex = apex_point(p1_W, p2_W, c1.distance_to_axis_m, c2.distance_to_axis_m, radius, choice.far_side);
  slide_to_apex_plane(choice, p1_W, p2_W, apex);
  if (beyond_ends(choice.r1, half_length) && beyond_ends(choice.r2, half_length)) return out;

  out.arc_length_m = helix_length(choice, p1_W, p2_W, radius, adjust_tangency);
  out.status = status;
  out.r1_W = choice.r1;
  out.r2_W = choice.r2;
  return out;
}

}  // namespace stancesweep::path
