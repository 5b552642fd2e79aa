#pragma once
// OpenSim's CoordinateLimitForce: a generalized force that holds a coordinate
// inside [lower, upper] with stiffnesses that ramp in smoothly over a transition
// zone beyond each limit, plus damping active only inside those zones.
#include "core/common/simbody.h"

namespace stancesweep::forces {

// SI units (rad or m); core/model's degrees are converted by the caller.
struct CoordinateLimitParameters {
  double upper_limit = 0.0, lower_limit = 0.0;
  double upper_stiffness = 0.0, lower_stiffness = 0.0;  // N m/rad or N/m
  double damping = 0.0;                                 // N m s/rad or N s/m
  double transition = 0.0;                              // rad or m
};

// Generalized force at coordinate value q and speed qdot.
double coordinate_limit_force(const CoordinateLimitParameters& p, double q, double qdot);

class CoordinateLimit : public SimTK::Force::Custom::Implementation {
 public:
  CoordinateLimit(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex mobod, int mobility,
                  CoordinateLimitParameters parameters)
      : matter_(matter), mobod_(mobod), mobility_(mobility), p_(parameters) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::MobilizedBodyIndex mobod_;
  int mobility_;
  CoordinateLimitParameters p_;
};

}  // namespace stancesweep::forces
