#pragma once
// A straight segment wrapped over a sphere the way OpenSim 4.6's
// WrapSphere::wrapLine does it (docs/wrapping.md, "Sphere"): a great-circle arc
// in the plane of the segment and the centre. The sphere is centred on the wrap
// frame's origin.
#include "core/path/wrap_line.h"

namespace stancesweep::path {

struct WrapSphere {
  double radius_m = 0.0;
  WrapQuadrant quadrant;
};

// Wraps only when the segment passes through the sphere. Two OpenSim quirks are
// kept on purpose: a constrained "far side" wrap reports a negative arc length,
// -radius * (2 pi - angle); and a segment within 1e-5 (relative) of the centre
// yields NaN tangent points, which the path never selects.
LineWrap wrap_line_sphere(const WrapSphere& sphere, const SimTK::Vec3& p1_W, const SimTK::Vec3& p2_W);

}  // namespace stancesweep::path
