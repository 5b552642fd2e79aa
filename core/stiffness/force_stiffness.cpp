#include "core/stiffness/force_stiffness.h"

namespace stancesweep::stiffness {

using SimTK::Stage;
using SimTK::State;

namespace {

// Generalized force (along u) of the chosen elements at q = value.
double generalized_force(const SimTK::MultibodySystem& system, const SimTK::GeneralForceSubsystem& forces,
                         const std::vector<SimTK::ForceIndex>& chosen, State state, SimTK::QIndex q, SimTK::UIndex u,
                         double value) {
  state.updQ()[q] = value;
  system.realize(state, Stage::Velocity);
  SimTK::Vector_<SimTK::SpatialVec> body_forces, element_body_forces;
  SimTK::Vector_<SimTK::Vec3> particle_forces;
  SimTK::Vector mobility_forces(state.getNU(), 0.0), element_mobility_forces;
  body_forces.resize(system.getMatterSubsystem().getNumBodies());
  body_forces.setToZero();
  for (SimTK::ForceIndex f : chosen) {
    forces.getForce(f).calcForceContribution(state, element_body_forces, particle_forces, element_mobility_forces);
    body_forces += element_body_forces;
    mobility_forces += element_mobility_forces;
  }
  SimTK::Vector from_bodies;
  system.getMatterSubsystem().multiplyBySystemJacobianTranspose(state, body_forces, from_bodies);
  return from_bodies[u] + mobility_forces[u];
}

}  // namespace

double numerical_force_stiffness(const SimTK::MultibodySystem& system, const SimTK::GeneralForceSubsystem& forces,
                                 const std::vector<SimTK::ForceIndex>& chosen, const State& state, SimTK::QIndex q,
                                 SimTK::UIndex u, double perturbation) {
  State held = state;
  held.updU() = 0.0;  // quasi-static: no damping or other velocity-dependent force
  const double q0 = held.getQ()[q];
  const double above = generalized_force(system, forces, chosen, held, q, u, q0 + perturbation);
  const double below = generalized_force(system, forces, chosen, held, q, u, q0 - perturbation);
  return -(above - below) / (2.0 * perturbation);
}

}  // namespace stancesweep::stiffness
