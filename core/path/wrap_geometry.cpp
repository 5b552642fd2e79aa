#include "core/path/wrap_geometry.h"

#include <cmath>

namespace stancesweep::path::wrap_geometry {

using SimTK::Vec3;

namespace {
// SimmMacros' ROUNDOFF_ERROR, below which OpenSim calls two lines parallel.
constexpr double kParallelCrossSquared = 2e-13;
// WrapMath's LINE_EPSILON.
constexpr double kLineEpsilon = 1e-5;
}  // namespace

Vec3 closest_point_on_line(const Vec3& point, const Vec3& line_point, const Vec3& direction) {
  Vec3 u = unit_or_zero(direction);
  return line_point + SimTK::dot(point - line_point, u) * u;
}

LinePair closest_points_of_lines(const Vec3& p1, const Vec3& p2, const Vec3& p3, const Vec3& p4) {
  double length1 = (p2 - p1).norm(), length2 = (p4 - p3).norm();
  Vec3 u1 = unit_or_zero(p2 - p1), u2 = unit_or_zero(p4 - p3);
  Vec3 normal = SimTK::cross(u1, u2);
  double denominator = normal.normSqr();
  LinePair pair;
  if (std::abs(denominator) <= kParallelCrossSquared) return pair;
  // Cramer's rule on p1 + s' u1 + k normal = p3 + t' u2 (s', t' in metres).
  Vec3 d = p3 - p1;
  double t_m = SimTK::dot(d, SimTK::cross(u1, normal)) / denominator;
  double s_m = SimTK::dot(d, SimTK::cross(u2, normal)) / denominator;
  pair.parallel = false;
  pair.on_first = p1 + s_m * u1;
  pair.on_second = p3 + t_m * u2;
  pair.s = s_m / length1;
  pair.t = t_m / length2;
  return pair;
}

std::optional<Vec3> intersect_segment_with_plane(const Vec3& a, const Vec3& b, const Vec3& normal,
                                                 double offset) {
  Vec3 ab = b - a;
  double along = SimTK::dot(ab, normal);
  if (std::abs(along) < kLineEpsilon) return std::nullopt;
  double t = (-offset - SimTK::dot(normal, a)) / along;
  if (t < -kLineEpsilon || t > 1.0 + kLineEpsilon) return std::nullopt;
  return a + t * ab;
}

}  // namespace stancesweep::path::wrap_geometry
