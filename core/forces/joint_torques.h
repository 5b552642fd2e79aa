#pragma once
// Ideal joint actuators: a constant generalized force on each of some
// coordinates, held in the State (a discrete variable), so one built system
// serves every level. The stance model uses them for coordinates the static
// optimisation leaves to an actuator or a reserve (docs/optimisation.md).
#include <vector>

#include "core/common/simbody.h"

namespace stancesweep::forces {

struct JointTorqueSlot {
  SimTK::MobilizedBodyIndex mobod;
  int mobility = 0;
};

class JointTorques : public SimTK::Force::Custom::Implementation {
 public:
  JointTorques(const SimTK::SimbodyMatterSubsystem& matter, SimTK::SubsystemIndex forces, std::vector<JointTorqueSlot> slots)
      : matter_(matter), subsystem_(forces), slots_(std::move(slots)) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
  void realizeTopology(SimTK::State& state) const override;

  int size() const { return int(slots_.size()); }
  // One torque (N m, or N on a translational coordinate) per slot, in slot order; zero by default.
  void set_torques(SimTK::State& state, const std::vector<double>& torques) const;
  std::vector<double> torques(const SimTK::State& state) const;

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::SubsystemIndex subsystem_;
  std::vector<JointTorqueSlot> slots_;
  mutable SimTK::DiscreteVariableIndex torques_;
};

}  // namespace stancesweep::forces
