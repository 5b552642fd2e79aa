#pragma once
// A straight segment wrapped over a finite cylinder the way OpenSim 4.6's
// WrapCylinder::wrapLine does it (docs/wrapping.md, "Cylinder"). The cylinder's
// axis is the wrap frame's z axis; it is centred on the frame's origin.
#include "core/path/wrap_line.h"

namespace stancesweep::path {

struct WrapCylinder {
  double radius_m = 0.0;
  double length_m = 0.0;  // wrapping is off when both tangent points fall beyond z = +-length/2
  WrapQuadrant quadrant;
};

// `adjust_tangency`: after the first estimate, slide the tangent points along
// the axis until each straight segment meets the helix within 0.1 degree
// (at most 100 passes). OpenSim does this only on paths with two or more wraps.
LineWrap wrap_line_cylinder(const WrapCylinder& cylinder, bool adjust_tangency, const SimTK::Vec3& p1_W,
                            const SimTK::Vec3& p2_W);

}  // namespace stancesweep::path
