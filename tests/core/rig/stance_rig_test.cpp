#include "core/rig/stance_rig.h"

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/common/smooth_step.h"
#include "core/model/osim_reader.h"
#include "core/rig/posture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::rig {
namespace {

struct Fixture {
  multibody::ModelSystem ms{model::read_osim_file(test::reference_model("gait2354_simbody.osim"))};
  std::vector<double> posture = initial_posture(ms.model(), "stance", {});
  StanceRig rig;
  Fixture() {
    rig = add_stance_rig(ms, RigSection{}, Anatomy{}, 0.25, posture);
    ms.realize_topology();
  }
  SimTK::State posed(double time, double displacement) {
    SimTK::State s = ms.default_state();
    for (std::size_t c = 0; c < posture.size(); ++c) ms.set_q(s, int(c), posture[c]);
    rig.set_displacement(s, displacement);
    s.setTime(time);
    ms.system().realize(s, SimTK::Stage::Time);
    ms.system().prescribe(s);  // writes the platform's prescribed q and u, as an integrator does
    ms.system().realize(s, SimTK::Stage::Acceleration);
    return s;
  }
};

TEST(StanceRig, PlatformFollowsTheSmoothStepExactly) {
  Fixture f;
  const SimTK::MobilizedBody& platform = f.ms.matter().getMobilizedBody(f.rig.platform);
  const double D = 0.35;
  for (double t = -0.3; t <= 0.1; t += 0.01) {
    SimTK::State s = f.posed(t, D);
    double u = (t + 0.25) / 0.25;
    SmoothStep step = smooth_step(u);
    // Prescribed motion is exact: the issue asks for 1e-12 m.
    EXPECT_NEAR(platform.getOneQ(s, 0), D * step.s, 1e-12) << t;
    EXPECT_NEAR(platform.getOneU(s, 0), D * step.ds / 0.25, 1e-12) << t;
    EXPECT_NEAR(s.getUDot()[platform.getFirstUIndex(s)], D * step.dds / (0.25 * 0.25), 1e-9) << t;
  }
  // Zero velocity and acceleration at both ends of the move.
  for (double t : {-0.25, 0.0}) {
    SimTK::State s = f.posed(t, D);
    EXPECT_EQ(platform.getOneU(s, 0), 0.0);
    EXPECT_EQ(s.getUDot()[platform.getFirstUIndex(s)], 0.0);
  }
  EXPECT_NEAR(platform.getOneQ(f.posed(0.0, D), 0), D, 1e-15);
}

TEST(StanceRig, FootSpheresRestOnOnePlaneAtThePosture) {
  Fixture f;
  SimTK::State s = f.posed(-0.25, 0.0);
  const auto& spheres = f.rig.contact->spheres();
  ASSERT_EQ(spheres.size(), 8u);  // heel, two forefoot, toe on each foot
  double first = NAN;
  for (const forces::ContactSphere& sp : spheres) {
    double bottom = (f.ms.matter().getMobilizedBody(sp.mobod).getBodyTransform(s) * sp.center_B)[1] - sp.radius_m;
    if (std::isnan(first)) first = bottom;
    EXPECT_NEAR(bottom, first, 1e-12) << sp.name;
  }
}

TEST(StanceRig, BushingsAndLimitsAreNeutralAtThePosture) {
  Fixture f;
  SimTK::State s = f.posed(-0.25, 0.0);
  // Lift the model clear of the platform: contact off, only gravity, bushings, limits.
  f.ms.set_q(s, *f.ms.model().find_coordinate("pelvis_ty"), 2.0);
  f.ms.system().realize(s, SimTK::Stage::Dynamics);
  SimTK::Vector generalized;
  f.ms.matter().multiplyBySystemJacobianTranspose(s, f.ms.system().getRigidBodyForces(s, SimTK::Stage::Dynamics), generalized);
  generalized += f.ms.system().getMobilityForces(s, SimTK::Stage::Dynamics);
  SimTK::Vector gravity_only;
  f.ms.matter().multiplyBySystemJacobianTranspose(s, f.ms.gravity_body_forces(s), gravity_only);
  for (const char* c : {"knee_angle_r", "knee_angle_l", "lumbar_extension", "lumbar_bending", "lumbar_rotation"}) {
    int u = f.ms.u_index(s, *f.ms.model().find_coordinate(c));
    EXPECT_NEAR(generalized[u], gravity_only[u], 1e-9) << c;  // no bushing or limit torque at the posture
  }
  // Flex the knee a little more: the knee bushing restores it.
  SimTK::State bent = s;
  int knee = *f.ms.model().find_coordinate("knee_angle_r");
  f.ms.set_q(bent, knee, f.ms.q(s, knee) - 0.05);
  f.ms.system().realize(bent, SimTK::Stage::Dynamics);
  SimTK::Vector g_bent, gravity_bent;
  f.ms.matter().multiplyBySystemJacobianTranspose(bent, f.ms.system().getRigidBodyForces(bent, SimTK::Stage::Dynamics), g_bent);
  f.ms.matter().multiplyBySystemJacobianTranspose(bent, f.ms.gravity_body_forces(bent), gravity_bent);
  int u = f.ms.u_index(bent, knee);
  EXPECT_GT(g_bent[u] - gravity_bent[u], 0.0);  // pushes knee_angle back up toward the posture
}

TEST(StanceRig, StancePostureIsMethodSection22) {
  model::Model m = model::read_osim_file(test::reference_model("gait2354_simbody.osim"));
  std::vector<double> q = initial_posture(m, "stance", {{"lumbar_extension", -15.0}});
  const double deg = M_PI / 180;
  EXPECT_NEAR(q[*m.find_coordinate("knee_angle_r")], -16 * deg, 1e-15);
  EXPECT_NEAR(q[*m.find_coordinate("ankle_angle_l")], 9.31 * deg, 1e-15);
  EXPECT_NEAR(q[*m.find_coordinate("lumbar_extension")], -15 * deg, 1e-15);
  EXPECT_EQ(q[*m.find_coordinate("mtp_angle_r")], 0.0);
  EXPECT_THROW(initial_posture(m, "stance", {{"no_such_joint", 1.0}}), InputError);
  EXPECT_THROW(initial_posture(m, "squat", {}), InputError);
}

}  // namespace
}  // namespace stancesweep::rig
