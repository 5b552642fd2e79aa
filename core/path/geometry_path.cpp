#include "core/path/geometry_path.h"

#include <algorithm>
#include <cmath>

namespace stancesweep::path {

using namespace SimTK;

namespace {
Vec3 to_vec3(const model::Vec3& v) { return {v[0], v[1], v[2]}; }

// Consecutive tangent points of one wrap are joined by an arc on its surface.
bool is_arc(const PathVertex& a, const PathVertex& b) { return a.wrap >= 0 && a.wrap == b.wrap; }
}  // namespace

MusclePath::MusclePath(const multibody::ModelSystem& system, int muscle) : system_(system), muscle_(muscle) {
  const model::Model& m = system.model();
  const model::GeometryPath& path = m.muscles.at(muscle).path;
  for (const model::PathPoint& p : path.points) {
    CompiledPoint c;
    c.kind = p.kind;
    c.body = m.frame_body(p.frame);
    c.mobod = system.mobod(c.body);
    c.X_BF = system.frame_in_body(p.frame);
    c.station = c.X_BF * to_vec3(p.location);
    c.coordinate = p.coordinate;
    c.range_min = p.range_min;
    c.range_max = p.range_max;
    if (p.kind == model::PathPoint::Kind::Moving)
      for (int k = 0; k < 3; ++k) {
        int coord = p.moving_coordinate[k];
        c.moving.push_back({model::ScalarFunction(p.moving[k]), coord});
        if (coord >= 0 && std::find(c.driving.begin(), c.driving.end(), coord) == c.driving.end()) c.driving.push_back(coord);
      }
    points_.push_back(std::move(c));
  }
  for (const model::PathWrap& w : path.wraps) {
    const model::WrapObject& obj = m.bodies.at(w.body).wrap_objects.at(w.wrap_object);
    wraps_.push_back({w.body, system.mobod(w.body), wrap_frame_in_body(obj)});
  }
}

// OpenSim's ConditionalPathPoint::isActive widens the range by this much.
constexpr double kConditionalRangeSlack = 1e-5;

bool MusclePath::is_active(const State& state, const CompiledPoint& p) const {
  if (p.kind != model::PathPoint::Kind::Conditional) return true;
  double q = system_.q(state, p.coordinate);
  return q >= p.range_min - kConditionalRangeSlack && q <= p.range_max + kConditionalRangeSlack;
}

Vec3 MusclePath::station_of(const State& state, const CompiledPoint& p) const {
  if (p.kind != model::PathPoint::Kind::Moving) return p.station;
  Vec3 location;
  for (int k = 0; k < 3; ++k) {
    const MovingAxis& axis = p.moving[k];
    location[k] = axis.function.value(axis.coordinate >= 0 ? system_.q(state, axis.coordinate) : 0.0);
  }
  return p.X_BF * location;
}

Vec3 MusclePath::station_derivative(const State& state, const CompiledPoint& p, int coordinate) const {
  Vec3 d_location(0);
  for (int k = 0; k < 3; ++k)
    if (p.moving[k].coordinate == coordinate) d_location[k] = p.moving[k].function.evaluate(system_.q(state, coordinate)).df;
  return p.X_BF.R() * d_location;
}

void MusclePath::geometry_into(const State& state, const multibody::BodySnapshot& bodies, WrappedPath& out) const {
  out.vertices.clear();
  out.arc_length_m.clear();
  out.length_m = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const CompiledPoint& p = points_[i];
    if (!is_active(state, p)) continue;
    const Vec3 station = station_of(state, p);
    out.vertices.push_back({bodies.station_location(p.mobod, station), p.body, station, -1, int(i)});
  }
  if (!wraps_.empty()) {
    std::vector<WrapPose> poses;
    poses.reserve(wraps_.size());
    for (const CompiledWrap& w : wraps_) poses.push_back({bodies.X_GB[w.mobod] * w.X_BW});
    const model::Model& m = system_.model();
    out = apply_wraps(out.vertices, m, m.muscles[muscle_].path, poses);
    return;
  }
  for (std::size_t i = 0; i + 1 < out.vertices.size(); ++i)
    out.length_m += (out.vertices[i + 1].p_G - out.vertices[i].p_G).norm();
}

WrappedPath MusclePath::geometry(const State& state) const {
  WrappedPath g;
  geometry_into(state, multibody::BodySnapshot(system_.matter(), state, false), g);
  return g;
}

bool MusclePath::fixed_to_its_body(const PathVertex& v) const {
  return v.source_point < 0 || points_[v.source_point].kind != model::PathPoint::Kind::Moving;
}

Vec3 MusclePath::segment_direction(const WrappedPath& g, std::size_t i) const {
  const PathVertex& a = g.vertices[i];
  const PathVertex& b = g.vertices[i + 1];
  if (is_arc(a, b)) return Vec3(0);
  // Two points fixed to one body neither lengthen nor load the path (OpenSim
  // skips them too: with its measured tangent points they would add a couple).
  if (a.body == b.body && fixed_to_its_body(a) && fixed_to_its_body(b)) return Vec3(0);
  const Vec3 d = b.p_G - a.p_G;
  const double n = d.norm();
  return n > 0.0 ? d / n : Vec3(0);
}

Vec3 MusclePath::vertex_velocity(const State& state, const multibody::BodySnapshot& bodies, const PathVertex& v) const {
  const MobilizedBodyIndex b = system_.mobod(v.body);
  Vec3 velocity = bodies.station_velocity(b, v.p_B);
  if (v.source_point < 0) return velocity;
  // A moving point also slides on its body as its coordinates change.
  const CompiledPoint& p = points_[v.source_point];
  const Rotation& R_GB = bodies.X_GB[b].R();
  for (int c : p.driving) velocity += R_GB * station_derivative(state, p, c) * system_.u(state, c);
  return velocity;
}

double MusclePath::lengthening_speed(const State& state, const multibody::BodySnapshot& bodies,
                                     const WrappedPath& g) const {
  double speed = 0.0;
  for (std::size_t i = 0; i + 1 < g.vertices.size(); ++i) {
    const Vec3 e = segment_direction(g, i);
    if (e == Vec3(0)) continue;
    speed += ~e * (vertex_velocity(state, bodies, g.vertices[i + 1]) - vertex_velocity(state, bodies, g.vertices[i]));
  }
  return speed;
}

double MusclePath::lengthening_speed(const State& state, const WrappedPath& g) const {
  return lengthening_speed(state, multibody::BodySnapshot(system_.matter(), state, true), g);
}

void MusclePath::apply_tension(const State& state, const multibody::BodySnapshot& bodies, const WrappedPath& g,
                               double tension_N, Vector_<SpatialVec>& body_forces, Vector& mobility_forces) const {
  // Each vertex is pulled toward both of its neighbours.
  Vec3 incoming(0);  // tension times the direction of the segment ending here
  for (std::size_t i = 0; i < g.vertices.size(); ++i) {
    const Vec3 outgoing = i + 1 < g.vertices.size() ? tension_N * segment_direction(g, i) : Vec3(0);
    const Vec3 force = outgoing - incoming;
    incoming = outgoing;
    if (force == Vec3(0)) continue;
    const PathVertex& v = g.vertices[i];
    const MobilizedBodyIndex b = system_.mobod(v.body);
    bodies.apply_force(b, v.p_B, force, body_forces);
    if (v.source_point < 0) continue;
    // Generalized force on a moving point's own coordinates: F . R_GB d(station)/dq.
    const CompiledPoint& p = points_[v.source_point];
    for (int c : p.driving)
      mobility_forces[system_.u_index(state, c)] += ~force * (bodies.X_GB[b].R() * station_derivative(state, p, c));
  }
}

void MusclePath::apply_tension(const State& state, const WrappedPath& g, double tension_N,
                               Vector_<SpatialVec>& body_forces, Vector& mobility_forces) const {
  apply_tension(state, multibody::BodySnapshot(system_.matter(), state, false), g, tension_N, body_forces,
                mobility_forces);
}

Vector MusclePath::moment_arms(const State& state, const WrappedPath& g) const {
  Vector_<SpatialVec> body_forces(system_.matter().getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  Vector mobility_forces(state.getNU(), 0.0);
  apply_tension(state, g, 1.0, body_forces, mobility_forces);
  Vector generalized;
  system_.matter().multiplyBySystemJacobianTranspose(state, body_forces, generalized);
  return generalized + mobility_forces;
}

bool MusclePath::near_conditional_switch(const State& state, double margin) const {
  for (const CompiledPoint& p : points_) {
    if (p.kind != model::PathPoint::Kind::Conditional) continue;
    double q = system_.q(state, p.coordinate);
    if (std::abs(q - (p.range_min - kConditionalRangeSlack)) <= margin ||
        std::abs(q - (p.range_max + kConditionalRangeSlack)) <= margin)
      return true;
  }
  return false;
}

std::vector<MusclePath> compile_paths(const multibody::ModelSystem& system) {
  std::vector<MusclePath> paths;
  paths.reserve(system.model().muscles.size());
  for (std::size_t m = 0; m < system.model().muscles.size(); ++m) paths.emplace_back(system, int(m));
  return paths;
}

}  // namespace stancesweep::path
