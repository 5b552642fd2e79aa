// Our linear bushing against Simbody's Force::LinearBushing (what OpenSim's
// BushingForce uses) on two free bodies in general motion, and its forces
// against the energy they must conserve.
#include "core/forces/bushing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stancesweep::forces {
namespace {

using namespace SimTK;

const Vec6 kStiffness(40, 55, 70, 2e4, 3e4, 5e4);
const Vec6 kDamping(1.5, 2.0, 2.5, 300, 400, 500);
const Transform kX_B1F(Rotation(0.3, XAxis) * Rotation(-0.2, ZAxis), Vec3(0.05, -0.4, 0.02));
const Transform kX_B2M(Rotation(-0.1, YAxis), Vec3(-0.03, 0.2, 0.01));

struct TwoBodies {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  MobilizedBody::Free b1{matter.Ground(), Body::Rigid(MassProperties(5, Vec3(0.01, 0.02, 0), UnitInertia(1)))};
  MobilizedBody::Free b2{matter.Ground(), Body::Rigid(MassProperties(2, Vec3(0, -0.1, 0.03), UnitInertia(0.2)))};
};

// The frames nearly coincide, off by small rotations and shifts, and move.
State pose(TwoBodies& r, int variant) {
  r.system.realizeTopology();
  State s = r.system.getDefaultState();
  const double v = 0.1 * variant;
  const Transform X_GB1(Rotation(0.4 + v, XAxis) * Rotation(-0.3, YAxis), Vec3(0.2, 1.0, -0.1 * v));
  const Transform X_FM(Rotation(BodyRotationSequence, 0.08 - v, XAxis, -0.05 + 0.5 * v, YAxis, 0.11, ZAxis),
                       Vec3(0.004, -0.003 + 0.01 * v, 0.002));
  r.b1.setQToFitTransform(s, X_GB1);
  r.b2.setQToFitTransform(s, X_GB1 * kX_B1F * X_FM * ~kX_B2M);
  r.b1.setUToFitVelocity(s, SpatialVec(Vec3(0.3, -0.7, 0.5 * v), Vec3(0.4, 0.1, -0.2)));
  r.b2.setUToFitVelocity(s, SpatialVec(Vec3(-0.5, 0.2 + v, 0.9), Vec3(0.3, -0.6, 0.9)));
  r.system.realize(s, Stage::Velocity);
  return s;
}

TEST(Bushing, EqualsSimbodysLinearBushing) {
  for (int variant = 0; variant < 5; ++variant) {
    TwoBodies ours_rig, simbody_rig;
    Bushing ours(ours_rig.matter, ours_rig.b1.getMobilizedBodyIndex(), kX_B1F, ours_rig.b2.getMobilizedBodyIndex(),
                 kX_B2M, {kStiffness, kDamping});
    Force::LinearBushing theirs(simbody_rig.forces, simbody_rig.b1, kX_B1F, simbody_rig.b2, kX_B2M, kStiffness,
                                kDamping);
    const State s1 = pose(ours_rig, variant);
    const State s2 = pose(simbody_rig, variant);
    Vector_<SpatialVec> f1(ours_rig.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0))), f2;
    Vector_<Vec3> particles;
    Vector mobility(s1.getNU(), 0.0), mobility2;
    ours.calcForce(s1, f1, particles, mobility);
    theirs.calcForceContribution(s2, f2, particles, mobility2);
    // Same formulas evaluated in a different order: agreement to rounding of
    // forces up to ~5e4 N/m x 5 mm = 250 N.
    for (int b = 1; b < 3; ++b)
      for (int i = 0; i < 2; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(f1[b][i][k], f2[b][i][k], 1e-10) << variant << " body " << b;
    const Bushing::Deflection d = ours.deflection(s1);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(d.q[k], theirs.getQ(s2)[k], 1e-15);
      EXPECT_NEAR(d.qdot[k], theirs.getQDot(s2)[k], 1e-14);
    }
    EXPECT_NEAR(ours.calcPotentialEnergy(s1), theirs.getPotentialEnergy(s2), 1e-12);
  }
}

// Without damping the forces' power equals minus the rate of the potential
// energy, d/dt E = sum over bodies of F_b . V_b (checked by a central difference
// of E along the motion).
TEST(Bushing, ForcesArePowerConsistentWithTheEnergy) {
  TwoBodies rig;
  Bushing spring(rig.matter, rig.b1.getMobilizedBodyIndex(), kX_B1F, rig.b2.getMobilizedBodyIndex(), kX_B2M,
                 {kStiffness, Vec6(0)});
  State s = pose(rig, 2);
  Vector_<SpatialVec> f(rig.matter.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  Vector_<Vec3> particles;
  Vector mobility(s.getNU(), 0.0);
  spring.calcForce(s, f, particles, mobility);
  double power = 0;
  for (int b = 1; b < 3; ++b) power += ~f[b] * rig.matter.getMobilizedBody(MobilizedBodyIndex(b)).getBodyVelocity(s);
  const double h = 1e-6;
  auto energy_at = [&](double dt) {
    State moved = s;
    moved.updQ() += dt * s.getQDot();
    rig.system.realize(moved, Stage::Position);
    return spring.calcPotentialEnergy(moved);
  };
  const double rate = (energy_at(h) - energy_at(-h)) / (2 * h);
  // Central difference error ~h^2 * third derivative; power of order 10 W.
  EXPECT_NEAR(power, -rate, 1e-6 * std::max(1.0, std::abs(power)));
  EXPECT_GT(std::abs(power), 1e-3);  // the check is not vacuous
}

}  // namespace
}  // namespace stancesweep::forces
