#include "core/path/wrapping.h"

#include "core/multibody/joint_transform.h"

#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "core/common/input_error.h"
#include "core/path/wrap_cylinder.h"
#include "core/path/wrap_ellipsoid.h"
#include "core/path/wrap_sphere.h"

namespace stancesweep::path {

using SimTK::Transform;
using SimTK::Vec3;

namespace {

// OpenSim stops iterating over several wraps once the path length changes less than this.
constexpr double kLengthConvergence_m = 0.0005;
constexpr int kMaxPassesWithSeveralWraps = 8;

Vec3 to_vec3(const model::Vec3& v) { return {v[0], v[1], v[2]}; }

// One PathWrap, ready to wrap segments given in ground.
struct CompiledWrap {
  const model::PathWrap* wrap = nullptr;
  const model::WrapObject* object = nullptr;
  Transform X_GW, X_WG, X_BW;
  WrapQuadrant quadrant;
  EllipsoidMethod method = EllipsoidMethod::Hybrid;

  LineWrap wrap_segment(bool single_wrap, const Vec3& p1_G, const Vec3& p2_G) const {
    Vec3 p1_W = X_WG * p1_G, p2_W = X_WG * p2_G;
    switch (object->kind) {
      case model::WrapObject::Kind::Cylinder:
        // OpenSim adjusts cylinder tangency only when the path has several wraps (WrapResult::singleWrap).
        return wrap_line_cylinder({object->radius, object->length, quadrant}, !single_wrap, p1_W, p2_W);
      case model::WrapObject::Kind::Sphere:
        return wrap_line_sphere({object->radius, quadrant}, p1_W, p2_W);
      case model::WrapObject::Kind::Ellipsoid:
        return wrap_line_ellipsoid({to_vec3(object->dimensions), quadrant}, method, p1_W, p2_W);
    }
    return {};
  }
};

// A vertex of the path being wrapped, vertex.p_G where it is now; OpenSim keeps
// a wrap's arc length on its second tangent point.
struct Entry {
  PathVertex vertex;
  bool second_tangent = false;
};

class PathWrapper {
 public:
  PathWrapper(const std::vector<PathVertex>& points, const model::Model& model, const model::GeometryPath& path,
              const std::vector<WrapPose>& poses);
  WrappedPath run();

 private:
  struct Segment {
    int first = -1;  // index in entries_ of the segment's first vertex
    LineWrap wrap;
  };
  struct SegmentChoice {
    std::optional<Segment> best;
    WrapStatus last_status = WrapStatus::NoWrap;  // of the last segment tried, as OpenSim records it
  };

  // Returns false when OpenSim would stop wrapping altogether (an empty range).
  bool apply(int wrap, WrapStatus& status);
  std::optional<std::pair<int, int>> range_in_path(const model::PathWrap& wrap) const;
  SegmentChoice choose_segment(int wrap, int begin, int end);
  double length_change(const CompiledWrap& w, const Entry& a, const Entry& b, const LineWrap& lw);
  void remove_tangent_points(int wrap);
  void insert_tangent_points(int wrap, const Segment& segment);
  bool same_object(int wrap_a, int wrap_b) const;
  const Vec3& measured_G(const Entry& e);
  double length();
  WrappedPath result();

  const std::vector<PathVertex>& points_;
  const model::GeometryPath& path_;
  std::vector<CompiledWrap> wraps_;
  std::vector<Entry> entries_;
  std::vector<double> arc_length_m_;
  // Ground position of each wrap's r1 and r2 when first measured in this call (see measured_G).
  std::vector<std::array<std::optional<Vec3>, 2>> first_measured_G_;
};

PathWrapper::PathWrapper(const std::vector<PathVertex>& points, const model::Model& model,
                         const model::GeometryPath& path, const std::vector<WrapPose>& poses)
    : points_(points), path_(path), arc_length_m_(path.wraps.size(), 0.0), first_measured_G_(path.wraps.size()) {
  if (poses.size() != path.wraps.size()) throw std::invalid_argument("apply_wraps: one WrapPose per PathWrap needed");
  for (std::size_t i = 0; i < path.wraps.size(); ++i) {
    CompiledWrap w;
    w.wrap = &path.wraps[i];
    w.object = &model.bodies.at(w.wrap->body).wrap_objects.at(w.wrap->wrap_object);
    w.X_GW = poses[i].X_GW;
    w.X_WG = ~w.X_GW;
    w.X_BW = wrap_frame_in_body(*w.object);
    w.quadrant = parse_quadrant(*w.object);
    if (w.object->kind == model::WrapObject::Kind::Ellipsoid) w.method = parse_ellipsoid_method(*w.wrap);
    wraps_.push_back(w);
  }
  for (const PathVertex& p : points) entries_.push_back({p, false});
}

// GeometryPath::applyWrapObjects: each wrap in turn on the path as the previous
// wraps left it; with several wraps, repeated until the length settles, and
// after the first pass the first two swapped when the first did not wrap and
// the second had an end point inside its surface.
WrappedPath PathWrapper::run() {
  const int n = int(wraps_.size());
  if (n == 0) return result();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const int passes = n < 2 ? 1 : kMaxPassesWithSeveralWraps;
  double last_length = SimTK::Infinity;
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<WrapStatus> status(n, WrapStatus::NoWrap);
    for (int i = 0; i < n; ++i)
      if (!apply(order[i], status[i])) return result();
    double now = length();
    if (std::abs(now - last_length) < kLengthConvergence_m) break;
    last_length = now;
    if (pass == 0 && n > 1 && status[0] == WrapStatus::NoWrap && status[1] == WrapStatus::InsideRadius) {
      order[0] = 1;
      order[1] = 0;
      remove_tangent_points(0);
    }
  }
  return result();
}

bool PathWrapper::apply(int wrap, WrapStatus& status) {
  remove_tangent_points(wrap);
  if (!wraps_[wrap].object->active) return true;
  auto range = range_in_path(*wraps_[wrap].wrap);
  if (!range) return false;
  SegmentChoice choice = choose_segment(wrap, range->first, range->second);
  status = choice.last_status;
  if (choice.best) insert_tangent_points(wrap, *choice.best);
  return true;
}

// The PathWrap's range (1-based path point numbers, -1 for either end) as
// indices into entries_ of its first and last active points.
std::optional<std::pair<int, int>> PathWrapper::range_in_path(const model::PathWrap& wrap) const {
  const int count = int(path_.points.size());
  const int first = wrap.range_begin < 1 ? 0 : wrap.range_begin - 1;
  const int last = wrap.range_end < 1 ? count - 1 : wrap.range_end - 1;
  if (first <= last && last >= count)
    throw InputError({wrap.where.file, wrap.where.line, "range"},
                     "PathWrap " + wrap.name + " names path point " + std::to_string(last + 1) + " but the path has " +
                         std::to_string(count));
  int first_active = -1, last_active = -1;
  for (const PathVertex& p : points_) {
    if (p.source_point < first || p.source_point > last) continue;
    if (first_active < 0) first_active = p.source_point;
    last_active = p.source_point;
  }
  if (first_active < 0) return std::nullopt;
  int begin = -1, end = -1;
  for (int j = 0; j < int(entries_.size()); ++j) {
    if (entries_[j].vertex.source_point == first_active) begin = j;
    if (entries_[j].vertex.source_point == last_active) end = j;
  }
  return std::pair{begin, end};
}

// OpenSim's choice among the range's segments: the first one the surface cuts
// (MandatoryWrap), else the one whose wrap adds the least length. A segment
// between two tangent points of the same wrap object is not tried.
PathWrapper::SegmentChoice PathWrapper::choose_segment(int wrap, int begin, int end) {
  const CompiledWrap& w = wraps_[wrap];
  const bool single_wrap = wraps_.size() == 1;
  SegmentChoice choice;
  double least_change = SimTK::Infinity;
  for (int k = begin; k < end; ++k) {
    const Entry& a = entries_[k];
    const Entry& b = entries_[k + 1];
    if (a.vertex.wrap >= 0 && b.vertex.wrap >= 0 && same_object(a.vertex.wrap, b.vertex.wrap)) continue;
    // The surface sees the segment's end points where they are now.
    LineWrap lw = w.wrap_segment(single_wrap, a.vertex.p_G, b.vertex.p_G);
    choice.last_status = lw.status;
    if (lw.status == WrapStatus::MandatoryWrap) {
      choice.best = Segment{k, lw};
      break;
    }
    if (lw.status != WrapStatus::Wrapped) continue;
    // NaN (a degenerate sphere wrap) never compares less, so it is never chosen.
    double change = length_change(w, a, b, lw);
    if (change < least_change) {
      choice.best = Segment{k, lw};
      least_change = change;
    }
  }
  return choice;
}

// GeometryPath::calcPathLengthChange, with the end points as measured.
double PathWrapper::length_change(const CompiledWrap& w, const Entry& a, const Entry& b, const LineWrap& lw) {
  const Vec3& a_G = measured_G(a);
  const Vec3& b_G = measured_G(b);
  double wrapped = (w.X_GW * lw.r1_W - a_G).norm() + lw.arc_length_m + (b_G - w.X_GW * lw.r2_W).norm();
  return wrapped - (b_G - a_G).norm();
}

void PathWrapper::remove_tangent_points(int wrap) {
  for (std::size_t j = 0; j < entries_.size(); ++j)
    if (entries_[j].vertex.wrap == wrap) {
      entries_.erase(entries_.begin() + j, entries_.begin() + j + 2);
      break;
    }
  arc_length_m_[wrap] = 0.0;
}

void PathWrapper::insert_tangent_points(int wrap, const Segment& segment) {
  const CompiledWrap& w = wraps_[wrap];
  auto tangent = [&](const Vec3& r_W, bool second) {
    return Entry{{w.X_GW * r_W, w.wrap->body, w.X_BW * r_W, wrap, -1}, second};
  };
  entries_.insert(entries_.begin() + segment.first + 1,
                  {tangent(segment.wrap.r1_W, false), tangent(segment.wrap.r2_W, true)});
  arc_length_m_[wrap] = segment.wrap.arc_length_m;
}

bool PathWrapper::same_object(int wrap_a, int wrap_b) const { return wraps_[wrap_a].object == wraps_[wrap_b].object; }

// Where OpenSim's lengths and directions see a vertex. OpenSim's Point caches
// its ground position the first time it is asked for it in a state, and a
// PathWrapPoint's setLocation does not invalidate that cache. So when a later
// pass over several wraps moves a tangent point, lengths, length changes and
// force directions keep using its first measured position, while wrapping and
// force application use where it is now (its body-frame location).
const Vec3& PathWrapper::measured_G(const Entry& e) {
  if (e.vertex.wrap < 0) return e.vertex.p_G;
  std::optional<Vec3>& first = first_measured_G_[e.vertex.wrap][e.second_tangent ? 1 : 0];
  if (!first) first = e.vertex.p_G;
  return *first;
}

// GeometryPath::calcPathLength: straight segments, except between two tangent
// points of one wrap object, where the second point carries the arc length.
double PathWrapper::length() {
  double total = 0.0;
  for (std::size_t j = 0; j + 1 < entries_.size(); ++j) {
    const Entry& a = entries_[j];
    const Entry& b = entries_[j + 1];
    const Vec3& a_G = measured_G(a);
    const Vec3& b_G = measured_G(b);
    if (a.vertex.wrap >= 0 && b.vertex.wrap >= 0 && same_object(a.vertex.wrap, b.vertex.wrap))
      total += b.second_tangent ? arc_length_m_[b.vertex.wrap] : 0.0;
    else
      total += (b_G - a_G).norm();
  }
  return total;
}

WrappedPath PathWrapper::result() {
  WrappedPath out;
  out.vertices.reserve(entries_.size());
  for (const Entry& e : entries_) {
    out.vertices.push_back(e.vertex);
    out.vertices.back().p_G = measured_G(e);
  }
  out.arc_length_m = arc_length_m_;
  out.length_m = length();
  return out;
}

}  // namespace

WrappedPath apply_wraps(const std::vector<PathVertex>& points, const model::Model& model,
                        const model::GeometryPath& path, const std::vector<WrapPose>& poses) {
  return PathWrapper(points, model, path, poses).run();
}

Transform wrap_frame_in_body(const model::WrapObject& object) {
  return multibody::offset_transform(object.translation, object.xyz_body_rotation);
}

}  // namespace stancesweep::path
