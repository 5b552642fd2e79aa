#pragma once
// Muscle path kinematics on an assembled model: the active path (fixed,
// conditional and moving points, with wrapping), its length and lengthening
// speed, moment arms, and a path tension applied as forces.
//
// Sign conventions: a moment arm is r = -dl/dq, so a positive tension T yields
// the generalized force T r. Moment arms are computed exactly as the generalized
// forces of a unit tension (OpenSim's MomentArmSolver approach), including the
// generalized force a moving path point exerts on the coordinate that moves it.
#include <vector>

#include "core/common/simbody.h"
#include "core/model/functions.h"
#include "core/multibody/body_snapshot.h"
#include "core/multibody/model_system.h"
#include "core/path/wrapping.h"

namespace stancesweep::path {

// One muscle's path compiled against a ModelSystem; immutable, thread-safe.
class MusclePath {
 public:
  MusclePath(const multibody::ModelSystem& system, int muscle);

  int muscle() const { return muscle_; }

  // Active vertices and length at a state realized to Stage::Position.
  WrappedPath geometry(const SimTK::State& state) const;
  double length(const SimTK::State& state) const { return geometry(state).length_m; }

  // dl/dt at a state realized to Stage::Velocity, for the geometry of that state.
  double lengthening_speed(const SimTK::State& state, const WrappedPath& geometry) const;

  // Adds the forces of `tension_N` along the path: body forces (spatial, ground
  // frame, indexed by mobilized body) and, for moving points, mobility forces
  // (indexed by u) on the coordinates that move them.
  void apply_tension(const SimTK::State& state, const WrappedPath& geometry, double tension_N,
                     SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector& mobility_forces) const;

  // The same three on a snapshot of the bodies taken from `state` (the force
  // element's hot path). geometry_into reuses `out`'s storage.
  void geometry_into(const SimTK::State& state, const multibody::BodySnapshot& bodies, WrappedPath& out) const;
  double lengthening_speed(const SimTK::State& state, const multibody::BodySnapshot& bodies,
                           const WrappedPath& geometry) const;
  void apply_tension(const SimTK::State& state, const multibody::BodySnapshot& bodies, const WrappedPath& geometry,
                     double tension_N, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                     SimTK::Vector& mobility_forces) const;

  // Generalized forces of a unit tension, indexed by u: the moment arms (m or
  // dimensionless for translational coordinates) about every coordinate.
  SimTK::Vector moment_arms(const SimTK::State& state, const WrappedPath& geometry) const;

  // True when a conditional point's coordinate lies within `margin` of an end of
  // its range, where path length has a kink and derivatives are meaningless.
  bool near_conditional_switch(const SimTK::State& state, double margin) const;

 private:
  struct MovingAxis {
    model::ScalarFunction function;
    int coordinate = -1;  // model coordinate index, -1 for a constant function
  };
  struct CompiledPoint {
    model::PathPoint::Kind kind;
    int body = -1;                         // model body index
    SimTK::MobilizedBodyIndex mobod;
    SimTK::Vec3 station;                   // fixed/conditional: in the body frame
    SimTK::Transform X_BF;                 // moving: the point's frame in its body
    int coordinate = -1;                   // conditional
    double range_min = 0.0, range_max = 0.0;
    std::vector<MovingAxis> moving;        // x, y, z
    std::vector<int> driving;              // distinct coordinates of a moving point
  };
  struct CompiledWrap {
    int body = -1;
    SimTK::MobilizedBodyIndex mobod;
    SimTK::Transform X_BW;  // wrap frame in its body
  };

  bool is_active(const SimTK::State& state, const CompiledPoint& p) const;
  SimTK::Vec3 station_of(const SimTK::State& state, const CompiledPoint& p) const;
  // d(station in its body frame)/d(q_c) for a moving point's coordinate c.
  SimTK::Vec3 station_derivative(const SimTK::State& state, const CompiledPoint& p, int coordinate) const;
  SimTK::Vec3 vertex_velocity(const SimTK::State& state, const multibody::BodySnapshot& bodies,
                              const PathVertex& v) const;
  bool fixed_to_its_body(const PathVertex& v) const;  // not a moving path point
  // Unit vector along the straight segment from vertex i to i + 1; zero for an
  // arc between tangent points and for two points fixed to one body.
  SimTK::Vec3 segment_direction(const WrappedPath& g, std::size_t i) const;

  const multibody::ModelSystem& system_;
  int muscle_;
  std::vector<CompiledPoint> points_;
  std::vector<CompiledWrap> wraps_;
};

// Every muscle's path of a model, in model order.
std::vector<MusclePath> compile_paths(const multibody::ModelSystem& system);

}  // namespace stancesweep::path
