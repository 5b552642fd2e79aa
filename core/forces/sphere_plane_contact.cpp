#include "core/forces/sphere_plane_contact.h"

#include <algorithm>
#include <cmath>

namespace stancesweep::forces {

using namespace SimTK;

double SpherePlaneContact::hertz_force(double radius_m, double depth_m) const {
  const double k = 0.5 * std::cbrt(p_.stiffness * p_.stiffness);  // E1^(2/3) / 2
  return (4.0 / 3.0) * k * depth_m * std::sqrt(radius_m * k * depth_m);
}

SpherePlaneContact::SpherePlaneContact(const SimbodyMatterSubsystem& matter, MobilizedBodyIndex plane_body,
                                       const Transform& X_BH, std::vector<ContactSphere> spheres,
                                       HuntCrossleyParameters parameters)
    : matter_(matter), plane_body_(plane_body), X_BH_(X_BH), spheres_(std::move(spheres)), p_(parameters) {}

Transform SpherePlaneContact::half_space_in_ground(const State& state) const {
  return matter_.getMobilizedBody(plane_body_).getBodyTransform(state) * X_BH_;
}

SphereContact SpherePlaneContact::contact(const State& state, const ContactSphere& sphere, const Transform& X_GH) const {
  const MobilizedBody& sphere_body = matter_.getMobilizedBody(sphere.mobod);
  const Vec3 center_G = sphere_body.getBodyTransform(state) * sphere.center_B;
  const Vec3 center_H = ~X_GH * center_G;
  SphereContact c;
  c.depth_m = sphere.radius_m + center_H[0];
  if (c.depth_m <= 0.0) return c;
  c.touching = true;
  // Both materials alike: the contact point is halfway through the overlap and
  // Hertz's force is (4/3) sqrt(R) E x^(3/2) with E = (E1^(2/3) / 2)^(3/2)
  // (Simbody's HuntCrossleyForce, which OpenSim's uses).
  const Vec3 normal_G = X_GH.R() * Vec3(-1, 0, 0);
  c.point_G = X_GH * Vec3(0.5 * c.depth_m, center_H[1], center_H[2]);
  const double hertz = hertz_force(sphere.radius_m, c.depth_m);

  const MobilizedBody& plane = matter_.getMobilizedBody(plane_body_);
  c.point_in_plane_body = plane.findStationAtGroundPoint(state, c.point_G);
  c.point_in_sphere_body = sphere_body.findStationAtGroundPoint(state, c.point_G);
  const Vec3 v = plane.findStationVelocityInGround(state, c.point_in_plane_body) -
                 sphere_body.findStationVelocityInGround(state, c.point_in_sphere_body);
  const double v_normal = ~v * normal_G;  // > 0 while the surfaces approach
  const Vec3 v_tangent = v - v_normal * normal_G;
  const double normal_force = std::max(0.0, hertz * (1.0 + 1.5 * p_.dissipation * v_normal));
  c.force_G = normal_force * normal_G;
  const double slip = v_tangent.norm();
  if (slip > 0.0) {
    // Simbody's friction law. Unlike Simbody we use the clamped normal force, so a
    // separating sphere (negative Hunt-Crossley force) feels no friction rather
    // than a driving one.
    const double ratio = slip / p_.transition_velocity;
    const double mu = std::min(ratio, 1.0) *
                          (p_.dynamic_friction + 2.0 * (p_.static_friction - p_.dynamic_friction) / (1.0 + ratio * ratio)) +
                      p_.viscous_friction * slip;
    c.force_G += normal_force * mu * v_tangent / slip;
  }
  return c;
}

std::vector<SphereContact> SpherePlaneContact::contacts(const State& state) const {
  const Transform X_GH = half_space_in_ground(state);
  std::vector<SphereContact> out;
  out.reserve(spheres_.size());
  for (const ContactSphere& s : spheres_) out.push_back(contact(state, s, X_GH));
  return out;
}

void SpherePlaneContact::calcForce(const State& state, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&,
                                   Vector&) const {
  const Transform X_GH = half_space_in_ground(state);
  const MobilizedBody& plane = matter_.getMobilizedBody(plane_body_);
  for (const ContactSphere& s : spheres_) {
    SphereContact c = contact(state, s, X_GH);
    if (!c.touching) continue;
    matter_.getMobilizedBody(s.mobod).applyForceToBodyPoint(state, c.point_in_sphere_body, c.force_G, body_forces);
    plane.applyForceToBodyPoint(state, c.point_in_plane_body, -c.force_G, body_forces);
  }
}

Real SpherePlaneContact::calcPotentialEnergy(const State& state) const {
  const Transform X_GH = half_space_in_ground(state);
  double energy = 0.0;
  for (const ContactSphere& s : spheres_) {
    const Vec3 center_H = ~X_GH * (matter_.getMobilizedBody(s.mobod).getBodyTransform(state) * s.center_B);
    const double depth = s.radius_m + center_H[0];
    if (depth > 0.0) energy += 0.4 * hertz_force(s.radius_m, depth) * depth;  // integral of F dx
  }
  return energy;
}

}  // namespace stancesweep::forces
