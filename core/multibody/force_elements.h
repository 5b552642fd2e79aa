#pragma once
// The force subsystem of every ModelSystem. It calls its elements one after the
// other on the calling thread and keeps nothing between calls, so any number of
// threads may realize different States of one system at once. (Simbody's
// GeneralForceSubsystem cannot: it stores the State it is working on in a task
// object shared by all realizations, and concurrent ones mix their forces.)
//
// Elements are Force::Custom::Implementation objects; the subsystem owns them.
#include <memory>
#include <vector>

#include "core/common/simbody.h"

namespace stancesweep::multibody {

class ForceElements : public SimTK::ForceSubsystem {
 public:
  explicit ForceElements(SimTK::MultibodySystem& system);
  ForceElements() = default;  // an empty handle, to be assigned

  // Takes ownership of `element` (before the topology is realized); returns it.
  template <class Element>
  Element* add(Element* element) {
    add_element(std::shared_ptr<SimTK::Force::Custom::Implementation>(element));
    return element;
  }
  int size() const;
  const SimTK::Force::Custom::Implementation& element(int i) const;

  // The forces of the chosen elements alone (indices from add order) at a state
  // ready for them (Velocity stage for most), added into the given arrays.
  void add_forces(const SimTK::State& state, const std::vector<int>& which,
                  SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector& mobility_forces) const;

 private:
  void add_element(std::shared_ptr<SimTK::Force::Custom::Implementation> element);
};

// Gravity on every body's mass center (OpenSim's model gravity).
class GravityForce : public SimTK::Force::Custom::Implementation {
 public:
  GravityForce(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::Vec3& gravity)
      : matter_(matter), gravity_(gravity) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
  bool dependsOnlyOnPositions() const override { return true; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::Vec3 gravity_;
};

}  // namespace stancesweep::multibody
