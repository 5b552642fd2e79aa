#pragma once
// Rigid-body dynamics helpers over a ModelSystem.
#include "core/common/simbody.h"
#include "core/multibody/model_system.h"

namespace stancesweep::multibody {

// Generalized forces that produce the accelerations `udot` (Simbody u order)
// with gravity as the only applied force, constraints ignored:
// tau = M udot + C(q, u) - G(q). `state` must be realized to Stage::Velocity.
SimTK::Vector inverse_dynamics_with_gravity(const ModelSystem& ms, const SimTK::State& state, const SimTK::Vector& udot);

// Whole-body mass center and its velocity in ground (state realized to Position / Velocity).
SimTK::Vec3 center_of_mass(const ModelSystem& ms, const SimTK::State& state);
SimTK::Vec3 center_of_mass_velocity(const ModelSystem& ms, const SimTK::State& state);

}  // namespace stancesweep::multibody
