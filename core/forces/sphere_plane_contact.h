#pragma once
// Hunt-Crossley contact with Stribeck-type friction between spheres fixed to
// bodies and one half-space (OpenSim's HuntCrossleyForce between ContactSpheres
// and a ContactHalfSpace, which Simbody's HuntCrossleyForce computes). Written
// for the sphere-plane case only: no contact tracking, nothing cached, nothing
// mutable, so one instance serves any number of simultaneous simulations.
#include <string>
#include <vector>

#include "core/common/simbody.h"

namespace stancesweep::forces {

struct ContactSphere {
  std::string name;
  SimTK::MobilizedBodyIndex mobod;
  SimTK::Vec3 center_B;  // sphere centre in its body's frame, m
  double radius_m = 0.0;
};

// Both surfaces share one parameter set, as in OpenSim's ContactParameters.
struct HuntCrossleyParameters {
  double stiffness = 1e8;          // N/m^2 (Hertz plane stiffness, OpenSim's "stiffness")
  double dissipation = 0.5;        // s/m
  double static_friction = 0.9;
  double dynamic_friction = 0.9;
  double viscous_friction = 0.6;   // s/m
  double transition_velocity = 0.1;  // m/s
};

struct SphereContact {
  bool touching = false;
  double depth_m = 0.0;
  SimTK::Vec3 point_G{0.0};  // contact point, ground frame
  SimTK::Vec3 force_G{0.0};  // force of the half-space on the sphere, ground frame
  SimTK::Vec3 point_in_sphere_body{0.0};  // the contact point as a station of each body
  SimTK::Vec3 point_in_plane_body{0.0};
};

class SpherePlaneContact : public SimTK::Force::Custom::Implementation {
 public:
  // `X_BH` places the half-space frame in its body: points with local x > 0 are
  // inside, so the outward normal is the frame's -x axis (OpenSim's convention).
  SpherePlaneContact(const SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBodyIndex plane_body,
                     const SimTK::Transform& X_BH, std::vector<ContactSphere> spheres, HuntCrossleyParameters parameters);

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

  // Every sphere's contact at a state realized to Stage::Velocity.
  std::vector<SphereContact> contacts(const SimTK::State& state) const;
  const std::vector<ContactSphere>& spheres() const { return spheres_; }
  SimTK::Transform half_space_in_ground(const SimTK::State& state) const;

 private:
  SphereContact contact(const SimTK::State& state, const ContactSphere& sphere, const SimTK::Transform& X_GH) const;
  double hertz_force(double radius_m, double depth_m) const;

  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::MobilizedBodyIndex plane_body_;
  SimTK::Transform X_BH_;
  std::vector<ContactSphere> spheres_;
  HuntCrossleyParameters p_;
};

}  // namespace stancesweep::forces
