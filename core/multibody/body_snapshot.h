#pragma once
// Every body's pose (and velocity) read from a State once. Simbody's per-body
// accessors each look the cache entry up again; force elements that touch many
// points per body read a snapshot instead.
#include <vector>

#include "core/common/simbody.h"

namespace stancesweep::multibody {

struct BodySnapshot {
  std::vector<SimTK::Transform> X_GB;   // by MobilizedBodyIndex
  std::vector<SimTK::SpatialVec> V_GB;  // by MobilizedBodyIndex; empty unless velocities were taken

  BodySnapshot(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& state, bool velocities);

  SimTK::Vec3 station_location(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& p_B) const { return X_GB[b] * p_B; }
  SimTK::Vec3 station_velocity(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& p_B) const {
    const SimTK::SpatialVec& V = V_GB[b];
    return V[1] + V[0] % (X_GB[b].R() * p_B);
  }
  // As MobilizedBody::applyForceToBodyPoint: the force at the station and its
  // moment about the body origin, both in ground.
  void apply_force(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& p_B, const SimTK::Vec3& force_G,
                   SimTK::Vector_<SimTK::SpatialVec>& body_forces) const {
    body_forces[b] += SimTK::SpatialVec((X_GB[b].R() * p_B) % force_G, force_G);
  }
};

}  // namespace stancesweep::multibody
