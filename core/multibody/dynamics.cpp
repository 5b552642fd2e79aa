#include "core/multibody/dynamics.h"

namespace stancesweep::multibody {

SimTK::Vector inverse_dynamics_with_gravity(const ModelSystem& ms, const SimTK::State& state, const SimTK::Vector& udot) {
  SimTK::Vector residual;
  const SimTK::Vector no_mobility_forces(state.getNU(), 0.0);
  ms.matter().calcResidualForceIgnoringConstraints(state, no_mobility_forces, ms.gravity_body_forces(state), udot,
                                                   residual);
  return residual;
}

SimTK::Vec3 center_of_mass(const ModelSystem& ms, const SimTK::State& state) {
  return ms.matter().calcSystemMassCenterLocationInGround(state);
}

SimTK::Vec3 center_of_mass_velocity(const ModelSystem& ms, const SimTK::State& state) {
  return ms.matter().calcSystemMassCenterVelocityInGround(state);
}

}  // namespace stancesweep::multibody
