#pragma once
// Wrapping a muscle path over its wrap objects exactly as OpenSim 4.6's
// GeometryPath::applyWrapObjects does it (docs/wrapping.md): every PathWrap in
// turn tries each straight segment of its range, keeps the segment that wraps
// with the least extra length (or the first one the surface cuts), and inserts
// that wrap's two tangent points; with two or more wraps this repeats, up to 8
// passes, until the length changes by less than 0.5 mm.
//
// Pure function of the pose: no state is kept between calls, and any number of
// threads may call it at once. OpenSim keeps a "previous wrap" per PathWrap
// between calls, but in OpenSim 4.6 it never changes a result (docs/wrapping.md).
#include <vector>

#include "core/common/simbody.h"
#include "core/model/model.h"

namespace stancesweep::path {

// A vertex of a wrapped path. For path points p_G and p_B are the same point.
// For a tangent point, p_B is where it is and p_G is where OpenSim measures
// it for lengths and segment directions: on a path with several wraps, where
// it was first measured during the passes (OpenSim caches a point's ground
// position per state; docs/wrapping.md, "Stale tangent points"). Apply forces at
// p_B along directions between p_G's, as OpenSim's GeometryPath does.
struct PathVertex {
  SimTK::Vec3 p_G;        // position in ground (as measured, see above)
  int body = -1;          // model body index the point is fixed to (for a tangent point: the wrap's body)
  SimTK::Vec3 p_B;        // position in that body's frame
  int wrap = -1;          // index into GeometryPath::wraps for a tangent point, -1 for a path point
  int source_point = -1;  // index into GeometryPath::points for a path point, -1 for a tangent point
};

// Pose of each PathWrap's wrap-object frame (ground from wrap frame), same order as GeometryPath::wraps.
struct WrapPose {
  SimTK::Transform X_GW;
};

struct WrappedPath {
  std::vector<PathVertex> vertices;  // active path points with tangent points inserted (pairs r1, r2 per wrap)
  std::vector<double> arc_length_m;  // per PathWrap, 0 when it does not wrap
  double length_m = 0;               // straight segments + arcs
};

// `points`: the path's currently active points in order (conditional points
// already filtered), each with source_point set; `poses`: one per path.wraps.
// A PathWrap range naming a point beyond the path raises InputError.
WrappedPath apply_wraps(const std::vector<PathVertex>& points, const model::Model& model,
                        const model::GeometryPath& path, const std::vector<WrapPose>& poses);

// The wrap object's frame in its body's frame (OpenSim's body-fixed X-Y-Z
// rotation, then the translation): X_GW = X_GB * wrap_frame_in_body(object).
SimTK::Transform wrap_frame_in_body(const model::WrapObject& object);

}  // namespace stancesweep::path
