#pragma once
// What wrapping one straight path segment over one wrap surface yields, in the
// surface's own frame W, with the outcome codes of OpenSim 4's WrapObject. The
// surface algorithms (wrap_cylinder.h, wrap_sphere.h, wrap_ellipsoid.h) are pure
// functions of the two segment end points; docs/wrapping.md describes them.
#include "core/common/simbody.h"
#include "core/model/model.h"

namespace stancesweep::path {

// OpenSim's WrapObject::WrapAction, in its order. MandatoryWrap means the
// segment passes through the surface, so GeometryPath must take this segment.
enum class WrapStatus { NoWrap, InsideRadius, Wrapped, MandatoryWrap };

// The part of the surface a path may wrap over (OpenSim's "quadrant"): where
// coordinate `axis` of the wrap frame has sign `sign`; sign 0 is the whole surface.
struct WrapQuadrant {
  int axis = 0;
  int sign = 0;
  bool constrained() const { return sign != 0; }
};

// Reads WrapObject::quadrant ("all", "x", "+x", "-x", ... "-z"); InputError otherwise.
WrapQuadrant parse_quadrant(const model::WrapObject& object);

struct LineWrap {
  WrapStatus status = WrapStatus::NoWrap;
  SimTK::Vec3 r1_W{SimTK::NaN};  // tangent point nearer the segment's first point
  SimTK::Vec3 r2_W{SimTK::NaN};  // tangent point nearer the segment's second point
  double arc_length_m = 0.0;     // along the surface from r1 to r2, as OpenSim measures it
  bool wraps() const { return status == WrapStatus::Wrapped || status == WrapStatus::MandatoryWrap; }
};

}  // namespace stancesweep::path
