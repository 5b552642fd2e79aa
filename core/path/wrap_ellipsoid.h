#pragma once
// A straight segment wrapped over an ellipsoid the way OpenSim 4.6's
// WrapEllipsoid::wrapLine does it (docs/wrapping.md, "Ellipsoid"). The ellipsoid
// is centred on the wrap frame's origin with its semi-axes along the frame's axes.
#include "core/path/wrap_line.h"

namespace stancesweep::path {

// PathWrap::method: how OpenSim picks the point c1 that fixes the wrapping plane.
//   Midpoint: c1 is the surface point nearest the middle of the chord the segment cuts.
//   Axial:    c1 is the nearest surface point to where the chord crosses the
//             coordinate plane most nearly perpendicular to it ("Frans" technique).
//   Hybrid:   Axial when the segment is nearly parallel to an axis, an average of
//             nearest-point directions along the chord ("fan") when it is oblique,
//             blended in between.
enum class EllipsoidMethod { Hybrid, Midpoint, Axial };

// Reads PathWrap::method ("hybrid", "midpoint" or "axial"); InputError otherwise.
EllipsoidMethod parse_ellipsoid_method(const model::PathWrap& wrap);

struct WrapEllipsoid {
  SimTK::Vec3 semi_axes_m{0.0};
  WrapQuadrant quadrant;
};

// Wraps only when the segment passes through the ellipsoid (then always a
// MandatoryWrap). The tangent points solve OpenSim's damped Gauss-Newton problem
// to its tolerance (squared residual 1e-8 in coordinates scaled by 3 / sum of
// the semi-axes) and the arc length is that of OpenSim's polyline of about 1 mm
// chords across the surface, not the exact geodesic.
LineWrap wrap_line_ellipsoid(const WrapEllipsoid& ellipsoid, EllipsoidMethod method, const SimTK::Vec3& p1_W,
                             const SimTK::Vec3& p2_W);

}  // namespace stancesweep::path
