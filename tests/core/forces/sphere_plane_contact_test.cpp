// Our sphere-plane Hunt-Crossley contact against Simbody's own HuntCrossleyForce
// (what OpenSim's HuntCrossleyForce uses), and against Hertz's law.
#include "core/forces/sphere_plane_contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stancesweep::forces {
namespace {

using namespace SimTK;

const HuntCrossleyParameters kParams{1e8, 0.5, 0.9, 0.7, 0.6, 0.1};
const double kRadius = 0.03;
const Vec3 kCenter(0.01, 0.02, -0.005);
// A half-space tilted a little, fixed to a moving platform: inside is local x > 0.
const Transform kPlaneFrame(Rotation(-Pi / 2 + 0.05, ZAxis), Vec3(0.1, 0.0, 0.02));

// One free "foot" body over a free "platform" body.
struct Rig {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  MobilizedBody::Free platform{matter.Ground(), Body::Rigid(MassProperties(5, Vec3(0), UnitInertia(1)))};
  MobilizedBody::Free foot{matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), UnitInertia(0.1)))};
};

// Places the foot so the sphere penetrates by `depth` and gives both bodies velocities.
State pose(Rig& rig, double depth) {
  rig.system.realizeTopology();
  State s = rig.system.getDefaultState();
  rig.platform.setQToFitTransform(s, Transform(Rotation(0.1, XAxis), Vec3(0.3, -0.1, 0.05)));
  rig.platform.setUToFitVelocity(s, SpatialVec(Vec3(0.3, -0.2, 0.5), Vec3(0.4, 0.1, -0.2)));
  rig.system.realize(s, Stage::Position);
  Transform X_GH = rig.platform.getBodyTransform(s) * kPlaneFrame;
  // Sphere centre at local x = depth - r inside the half-space frame.
  Vec3 center_G = X_GH * Vec3(depth - kRadius, 0.04, -0.03);
  rig.foot.setQToFitTransform(s, Transform(Rotation(0.2, YAxis), center_G - Rotation(0.2, YAxis) * kCenter));
  rig.foot.setUToFitVelocity(s, SpatialVec(Vec3(-0.5, 0.7, 0.2), Vec3(0.3, -0.6, 0.9)));
  rig.system.realize(s, Stage::Velocity);
  return s;
}

Vector_<SpatialVec> ours(double depth) {
  Rig rig;
  SpherePlaneContact contact(rig.matter, rig.platform.getMobilizedBodyIndex(), kPlaneFrame,
                             {{"heel", rig.foot.getMobilizedBodyIndex(), kCenter, kRadius}}, kParams);
  State s = pose(rig, depth);
  Vector_<SpatialVec> f(rig.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  Vector_<Vec3> particles;
  Vector mobility(s.getNU(), 0.0);
  contact.calcForce(s, f, particles, mobility);
  return f;
}

Vector_<SpatialVec> simbodys(double depth) {
  Rig rig;
  GeneralContactSubsystem contacts(rig.system);
  ContactSetIndex set = contacts.createContactSet();
  contacts.addBody(set, rig.platform, ContactGeometry::HalfSpace(), kPlaneFrame);
  contacts.addBody(set, rig.foot, ContactGeometry::Sphere(kRadius), Transform(kCenter));
  HuntCrossleyForce hc(rig.forces, contacts, set);
  for (int i = 0; i < 2; ++i)
    hc.setBodyParameters(ContactSurfaceIndex(i), kParams.stiffness, kParams.dissipation, kParams.static_friction,
                         kParams.dynamic_friction, kParams.viscous_friction);
  hc.setTransitionVelocity(kParams.transition_velocity);
  State s = pose(rig, depth);
  rig.system.realize(s, Stage::Dynamics);
  return rig.system.getRigidBodyForces(s, Stage::Dynamics);
}

TEST(SpherePlaneContact, EqualsSimbodysHuntCrossleyForce) {
  for (double depth : {1e-6, 1e-4, 2e-3}) {
    Vector_<SpatialVec> a = ours(depth), b = simbodys(depth);
    ASSERT_EQ(a.size(), b.size());
    for (int body = 1; body < a.size(); ++body)
      for (int k = 0; k < 2; ++k)
        for (int i = 0; i < 3; ++i) {
          // Same formula, same operations up to reassociation: 1e-12 relative.
          double scale = std::max(1.0, b[body][k].norm());
          EXPECT_NEAR(a[body][k][i], b[body][k][i], 1e-12 * scale) << "depth " << depth << " body " << body;
        }
  }
}

TEST(SpherePlaneContact, NoForceWithoutPenetration) {
  Vector_<SpatialVec> f = ours(-1e-4);
  for (int body = 0; body < f.size(); ++body) EXPECT_EQ(f[body], SpatialVec(Vec3(0), Vec3(0)));
}

TEST(SpherePlaneContact, StaticForceFollowsHertz) {
  // A sphere at rest on a ground half-space: F = 4/3 sqrt(r) (E^(2/3)/2)^(3/2) d^(3/2)
  // (Simbody's HuntCrossleyForce documentation for two equal materials).
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  MobilizedBody::Translation foot(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), UnitInertia(1))));
  SpherePlaneContact contact(matter, GroundIndex, Transform(Rotation(-Pi / 2, ZAxis)),
                             {{"s", foot.getMobilizedBodyIndex(), Vec3(0), kRadius}}, kParams);
  system.realizeTopology();
  State s = system.getDefaultState();
  const double depth = 3e-4;
  foot.setQ(s, Vec3(0, kRadius - depth, 0));
  system.realize(s, Stage::Velocity);
  SphereContact c = contact.contacts(s)[0];
  double expected = 4.0 / 3.0 * std::sqrt(kRadius) * std::pow(std::pow(kParams.stiffness, 2.0 / 3.0) / 2, 1.5) *
                    std::pow(depth, 1.5);
  EXPECT_NEAR(c.force_G[1], expected, 1e-12 * expected);
  EXPECT_NEAR(c.force_G[0], 0.0, 1e-12 * expected);  // cos(-pi/2) is not exactly 0
  EXPECT_NEAR(c.point_G[1], -depth / 2, 1e-15);  // halfway through the overlap
  // The potential energy is the integral of that force over the depth.
  State deeper = s;
  foot.setQ(deeper, Vec3(0, kRadius - depth - 1e-9, 0));
  system.realize(deeper, Stage::Position);
  EXPECT_NEAR((contact.calcPotentialEnergy(deeper) - contact.calcPotentialEnergy(s)) / 1e-9, expected, 1e-4 * expected);
}

}  // namespace
}  // namespace stancesweep::forces
