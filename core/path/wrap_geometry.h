#pragma once
// Vector helpers shared by the wrap surfaces. They keep the conventions of
// OpenSim's WrapMath and SimmMacros where those decide a branch (the sign of
// zero, what a zero vector normalizes to, the tolerances), so that our wrap
// results take the same branches as OpenSim's.
#include <optional>

#include "core/common/simbody.h"

namespace stancesweep::path::wrap_geometry {

// OpenSim's DSIGN: +1 for x >= 0, else -1 (so -1 for NaN).
inline int sign_of(double x) { return x >= 0.0 ? 1 : -1; }

// OpenSim's NormalizeOrZero: v / |v|, or the zero vector when |v| < machine epsilon.
inline SimTK::Vec3 unit_or_zero(const SimTK::Vec3& v) {
  double norm = v.norm();
  return norm >= SimTK::Eps ? v * (1.0 / norm) : SimTK::Vec3(0);
}

// Point of the line through `line_point` along `direction` nearest `point`.
// `direction` need not be unit; a zero direction yields `line_point`.
SimTK::Vec3 closest_point_on_line(const SimTK::Vec3& point, const SimTK::Vec3& line_point,
                                  const SimTK::Vec3& direction);

// Nearest points of the lines p1-p2 and p3-p4 (OpenSim's IntersectLines):
// on_first = p1 + s (p2 - p1), on_second = p3 + t (p4 - p3).
struct LinePair {
  bool parallel = true;  // then s, t and both points are NaN
  SimTK::Vec3 on_first{SimTK::NaN}, on_second{SimTK::NaN};
  double s = SimTK::NaN, t = SimTK::NaN;
};
LinePair closest_points_of_lines(const SimTK::Vec3& p1, const SimTK::Vec3& p2, const SimTK::Vec3& p3,
                                 const SimTK::Vec3& p4);

// Where the segment a-b crosses the plane normal . x + offset = 0 (OpenSim's
// IntersectLineSegPlane, with its 1e-5 tolerances); nothing when it does not.
std::optional<SimTK::Vec3> intersect_segment_with_plane(const SimTK::Vec3& a, const SimTK::Vec3& b,
                                                        const SimTK::Vec3& normal, double offset);

}  // namespace stancesweep::path::wrap_geometry
