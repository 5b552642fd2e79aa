#pragma once
// Numerical stiffness of arbitrary Simbody force elements: k = -d tau_u / d q by a central
// difference over q -+ perturbation, tau the generalized force the chosen elements apply
// along mobility u, speeds zero, nothing else changed. For a coordinate with qdot = u
// (pin, slider and function-based mobilizers, hence every CustomJoint coordinate) that is
// the coordinate's stiffness. Elements disabled in `state` contribute nothing.
//
// Works on copies of the State and realizes them only to Velocity, summing the chosen
// elements' Force::calcForceContribution: Simbody 3.7's GeneralForceSubsystem realizes
// Dynamics through one task object shared by every State of the System, so Dynamics must
// not be realized from several threads on one System. This function is safe from many
// threads, each with its own State.
#include <vector>

#include "core/common/simbody.h"

namespace stancesweep::stiffness {

double numerical_force_stiffness(const SimTK::MultibodySystem& system, const SimTK::GeneralForceSubsystem& forces,
                                 const std::vector<SimTK::ForceIndex>& chosen, const SimTK::State& state,
                                 SimTK::QIndex q, SimTK::UIndex u, double perturbation = 1e-6);

}  // namespace stancesweep::stiffness
