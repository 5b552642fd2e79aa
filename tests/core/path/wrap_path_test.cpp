// apply_wraps: OpenSim's GeometryPath rules for where tangent points go on a
// path (ranges, first cutting segment, several wraps, inactive objects, wrap
// frames) on small constructed models, and purity across calls and threads.
#include "core/path/wrapping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "core/common/input_error.h"
#include "core/path/wrap_cylinder.h"

namespace stancesweep::path {
namespace {

using SimTK::Transform;
using SimTK::Vec3;

// Ground plus one body carrying wrap cylinders; the body sits at X_GB.
struct Scene {
  model::Model model;
  model::GeometryPath path;
  Transform X_GB;

  int add_cylinder(double radius, double length, model::Vec3 translation, model::Vec3 rotation = {}) {
    model::WrapObject c;
    c.kind = model::WrapObject::Kind::Cylinder;
    c.name = "cylinder" + std::to_string(model.bodies[1].wrap_objects.size());
    c.radius = radius;
    c.length = length;
    c.translation = translation;
    c.xyz_body_rotation = rotation;
    model.bodies[1].wrap_objects.push_back(c);
    return int(model.bodies[1].wrap_objects.size()) - 1;
  }
  void wrap_with(int object, int range_begin = -1, int range_end = -1) {
    model::PathWrap w;
    w.name = "wrap" + std::to_string(path.wraps.size());
    w.body = 1;
    w.wrap_object = object;
    w.range_begin = range_begin;
    w.range_end = range_end;
    path.wraps.push_back(w);
  }
  // Path points fixed to ground at these positions; all active unless listed.
  std::vector<PathVertex> points(const std::vector<Vec3>& p_G, const std::vector<int>& inactive = {}) {
    path.points.assign(p_G.size(), model::PathPoint{});
    std::vector<PathVertex> out;
    for (int i = 0; i < int(p_G.size()); ++i)
      if (std::find(inactive.begin(), inactive.end(), i) == inactive.end()) out.push_back({p_G[i], 0, p_G[i], -1, i});
    return out;
  }
  std::vector<WrapPose> poses() const {
    std::vector<WrapPose> out;
    for (const model::PathWrap& w : path.wraps)
      out.push_back({X_GB * wrap_frame_in_body(model.bodies[1].wrap_objects[w.wrap_object])});
    return out;
  }
  WrappedPath wrap(const std::vector<PathVertex>& pts) const { return apply_wraps(pts, model, path, poses()); }
};

Scene scene() {
  Scene s;
  s.model.bodies.resize(2);
  s.model.bodies[0].name = "ground";
  s.model.bodies[1].name = "bone";
  return s;
}

// Sources of the vertices, with tangent points as -1 - wrap.
std::vector<int> layout(const WrappedPath& g) {
  std::vector<int> out;
  for (const PathVertex& v : g.vertices) out.push_back(v.wrap >= 0 ? -1 - v.wrap : v.source_point);
  return out;
}

double straight_plus_arcs(const WrappedPath& g) {
  double total = 0;
  for (std::size_t i = 0; i + 1 < g.vertices.size(); ++i) {
    const PathVertex &a = g.vertices[i], &b = g.vertices[i + 1];
    total += (a.wrap >= 0 && a.wrap == b.wrap) ? g.arc_length_m[a.wrap] : (b.p_G - a.p_G).norm();
  }
  return total;
}

TEST(ApplyWraps, NoWrapLeavesTheStraightPath) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0, 0, 0}));
  auto pts = s.points({{-0.1, 0.05, 0}, {0.0, 0.08, 0}, {0.1, 0.05, 0}});  // passes above the cylinder
  WrappedPath g = s.wrap(pts);
  EXPECT_EQ(layout(g), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(g.arc_length_m, std::vector<double>{0.0});
  EXPECT_NEAR(g.length_m, (pts[1].p_G - pts[0].p_G).norm() + (pts[2].p_G - pts[1].p_G).norm(), 1e-15);
}

TEST(ApplyWraps, TangentPointsGoOnTheSegmentThatWrapsAndSitOnTheWrapBody) {
  Scene s = scene();
  s.X_GB = Transform(SimTK::Rotation(0.3, SimTK::YAxis), Vec3(0.01, -0.02, 0.03));
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0.01, -0.02, 0.03}, {0.2, -0.1, 0.4}));
  // Points placed in the wrap frame: only the middle segment passes the cylinder.
  const Transform X_GW = s.poses()[0].X_GW;
  auto pts = s.points({X_GW * Vec3(-0.1, 0.1, 0.02), X_GW * Vec3(-0.08, 0.003, 0.01),
                       X_GW * Vec3(0.08, 0.002, -0.005), X_GW * Vec3(0.1, 0.1, 0.0)});
  WrappedPath g = s.wrap(pts);
  ASSERT_EQ(layout(g), (std::vector<int>{0, 1, -1, -1, 2, 3}));
  // The same wrap computed directly in the wrap frame (single wrap: no tangency adjustment).
  LineWrap direct = wrap_line_cylinder({0.01, 0.1, {}}, false, ~X_GW * pts[1].p_G, ~X_GW * pts[2].p_G);
  ASSERT_TRUE(direct.wraps());
  const Transform X_BW = wrap_frame_in_body(s.model.bodies[1].wrap_objects[0]);
  for (int k : {0, 1}) {
    const PathVertex& v = g.vertices[2 + k];
    const Vec3& r_W = k == 0 ? direct.r1_W : direct.r2_W;
    EXPECT_EQ(v.body, 1);
    EXPECT_EQ(v.wrap, 0);
    EXPECT_EQ(v.source_point, -1);
    // Rounding in a few frame changes of 0.1 m coordinates: some tens of 2e-17 m, 1e-14 m.
    EXPECT_LT((v.p_B - X_BW * r_W).norm(), 1e-14);
    EXPECT_LT((v.p_G - s.X_GB * v.p_B).norm(), 1e-14);
  }
  EXPECT_NEAR(g.arc_length_m[0], direct.arc_length_m, 1e-14);
  EXPECT_NEAR(g.length_m, straight_plus_arcs(g), 1e-15);
}

TEST(ApplyWraps, RangeLimitsTheSegmentsTried) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0, 0, 0}), 1, 2);  // path points 1..2: the first segment only
  auto pts = s.points({{-0.1, 0.1, 0}, {-0.1, 0.003, 0}, {0.1, 0.003, 0}, {0.1, 0.1, 0}});
  EXPECT_EQ(layout(s.wrap(pts)), (std::vector<int>{0, 1, 2, 3}));  // the cutting segment 2-3 is outside
  s.path.wraps[0].range_begin = 2;
  s.path.wraps[0].range_end = 3;
  EXPECT_EQ(layout(s.wrap(pts)), (std::vector<int>{0, 1, -1, -1, 2, 3}));
  s.path.wraps[0].range_begin = -1;  // from the first point to point 3
  EXPECT_EQ(layout(s.wrap(pts)), (std::vector<int>{0, 1, -1, -1, 2, 3}));
}

TEST(ApplyWraps, RangeNamesPathPointsNotActiveSegments) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0, 0, 0}), 1, 2);
  // Point 2 (index 1) is a detour; without it the path 1 -> 3 cuts the cylinder.
  std::vector<Vec3> where{{-0.1, 0.002, 0}, {-0.05, 0.1, 0}, {0.1, 0.002, 0}, {0.1, 0.1, 0}};
  EXPECT_EQ(layout(s.wrap(s.points(where))), (std::vector<int>{0, 1, 2, 3}));
  // Range 1..2 with point 2 inactive holds one active point: no segment to try.
  EXPECT_EQ(layout(s.wrap(s.points(where, {1}))), (std::vector<int>{0, 2, 3}));
  // Range 1..3 with point 2 inactive tries the segment 1 -> 3, which wraps.
  s.path.wraps[0].range_end = 3;
  EXPECT_EQ(layout(s.wrap(s.points(where, {1}))), (std::vector<int>{0, -1, -1, 2, 3}));
}

TEST(ApplyWraps, RangeBeyondThePathIsAnInputError) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0, 0, 0}), 1, 5);
  auto pts = s.points({{-0.1, 0.003, 0}, {0.1, 0.003, 0}});
  EXPECT_THROW(s.wrap(pts), InputError);
}

TEST(ApplyWraps, FirstSegmentThatCutsTheSurfaceIsTaken) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0, 0, 0}));
  // Both segments pass through the cylinder (an ill-conditioned path): OpenSim
  // wraps the first one and stops looking.
  auto pts = s.points({{-0.1, 0.003, 0.01}, {0.1, 0.002, 0.0}, {-0.1, -0.004, -0.01}});
  EXPECT_EQ(layout(s.wrap(pts)), (std::vector<int>{0, -1, -1, 1, 2}));
}

TEST(ApplyWraps, InactiveWrapObjectIsIgnored) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0, 0, 0}));
  s.model.bodies[1].wrap_objects[0].active = false;
  auto pts = s.points({{-0.1, 0.003, 0}, {0.1, 0.003, 0}});
  WrappedPath g = s.wrap(pts);
  EXPECT_EQ(layout(g), (std::vector<int>{0, 1}));
  EXPECT_EQ(g.arc_length_m[0], 0.0);
}

TEST(ApplyWraps, TwoWrapsOnOnePathKeepPathOrderAndAddTheirArcs) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0.2, 0, 0}));  // listed first, wraps the later segment
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0, 0, 0}));
  auto pts = s.points({{-0.1, 0.003, 0}, {0.1, 0.004, 0}, {0.3, 0.004, 0}});
  WrappedPath g = s.wrap(pts);
  EXPECT_EQ(layout(g), (std::vector<int>{0, -2, -2, 1, -1, -1, 2}));
  EXPECT_GT(g.arc_length_m[0], 0.0);
  EXPECT_GT(g.arc_length_m[1], 0.0);
  // The wraps do not share a segment, so their tangent points do not move
  // between passes and the length is just straight segments plus arcs.
  EXPECT_NEAR(g.length_m, straight_plus_arcs(g), 1e-15);
}

TEST(ApplyWraps, SameAnswerEveryCallAndFromManyThreads) {
  Scene s = scene();
  s.wrap_with(s.add_cylinder(0.01, 0.1, {0.2, 0, 0}));
  s.wrap_with(s.add_cylinder(0.012, 0.1, {0, 0.002, 0.01}, {0.3, 0.2, 0}));
  auto pts = s.points({{-0.1, 0.003, 0.02}, {0.1, 0.004, -0.01}, {0.3, 0.004, 0.03}});
  auto flatten = [](const WrappedPath& g) {
    std::vector<double> out{g.length_m};
    for (const PathVertex& v : g.vertices) out.insert(out.end(), {v.p_G[0], v.p_G[1], v.p_G[2], v.p_B[2]});
    return out;
  };
  const std::vector<double> once = flatten(s.wrap(pts));
  EXPECT_EQ(flatten(s.wrap(pts)), once);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 200; ++k) mismatches[t] += flatten(s.wrap(pts)) != once;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

}  // namespace
}  // namespace stancesweep::path
