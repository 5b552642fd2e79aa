#pragma once
// A linear bushing between a frame F on one body and a frame M on another
// (OpenSim's BushingForce, Simbody's Force::LinearBushing): six generalized
// coordinates q = (body-fixed x-y-z angles of R_FM, p_FM expressed in F), and
// the generalized forces f = -(k .* q + c .* qdot) applied so that their power is
// f . qdot. The frames coincide (q = 0) where the caller wants no force.
//
// Our own element rather than Simbody's so that it lives in the thread-safe
// multibody::ForceElements subsystem; it holds nothing between calls.
#include "core/common/simbody.h"

namespace stancesweep::forces {

struct BushingParameters {
  SimTK::Vec6 stiffness;  // rotational (N m/rad) x, y, z then translational (N/m)
  SimTK::Vec6 damping;    // N m s/rad, then N s/m
};

class Bushing : public SimTK::Force::Custom::Implementation {
 public:
  Bushing(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex body_f, const SimTK::Transform& X_BF,
          SimTK::MobilizedBodyIndex body_m, const SimTK::Transform& X_BM, BushingParameters parameters)
      : matter_(matter), body_f_(body_f), body_m_(body_m), X_BF_(X_BF), X_BM_(X_BM), p_(parameters) {}

  // The six coordinates and their rates at a state realized to Velocity.
  struct Deflection {
    SimTK::Vec6 q, qdot;
  };
  Deflection deflection(const SimTK::State& state) const;

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::MobilizedBodyIndex body_f_, body_m_;
  SimTK::Transform X_BF_, X_BM_;
  BushingParameters p_;
};

}  // namespace stancesweep::forces
