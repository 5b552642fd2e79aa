// The posture optimisation of method.md 2.2 (core/optimize/posture_optimisation.h)
// on gait2354 as the product stands it: the knee as given, hip flexion and
// adduction chosen, every trial a standing equilibrium with the COM over the
// BOS centroid and the feet as in the specified posture.
#include "core/optimize/posture_optimisation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/multibody/joint_transform.h"
#include "tests/core/optimize/stance_fixture.h"

namespace stancesweep::optimize {
namespace {

PostureOptions options_for(const model::Model& m) {
  PostureOptions o;
  o.equilibrium.com_over_bos_centroid = true;
  o.equilibrium.lean_coordinates = {*m.find_coordinate("ankle_angle_r"), *m.find_coordinate("ankle_angle_l")};
  o.equilibrium.foot_roll_coordinates = foot_roll_coordinates(m, o.equilibrium.lean_coordinates);
  o.groups = {{*m.find_coordinate("hip_flexion_r"), *m.find_coordinate("hip_flexion_l")},
              {*m.find_coordinate("hip_adduction_r"), *m.find_coordinate("hip_adduction_l")}};
  o.foot_yaw_coordinates = {*m.find_coordinate("hip_rotation_r"), *m.find_coordinate("hip_rotation_l")};
  return o;
}

TEST(PostureOptimisation, ConvergesOnGait2354WithThePelvisResidualZeroAndTheComOverTheBos) {
  const fixture::Stance& s = fixture::stance();
  const model::Model& m = s.model->system().model();
  const std::vector<double>& specified = s.settings.posture;
  const PostureOptimisation po = optimise_posture(*s.model, specified, options_for(m));
  ASSERT_TRUE(po.converged) << po.message;
  EXPECT_EQ(po.free_groups, 2);
  EXPECT_TRUE(po.note.empty()) << po.note;
  const StandingEquilibrium& eq = po.equilibrium;
  // Pelvis residual: the root's net force and tipping moments, N or N m, within
  // PostureOptions::equilibrium_tolerance (1e-9 N: 1.3e-12 of the weight).
  EXPECT_LE(eq.residual, 1e-9);
  EXPECT_LT(std::abs(eq.com_offset_m[0]), 1e-9);          // COM over the BOS centroid (x), m: com_tolerance_m
  EXPECT_LT(std::abs(eq.cop_m[0] - eq.com_m[0]), 1e-6);   // COP under the COM, m: the tipping moment's 1e-9 N m over the weight, plus contact stiffness
  EXPECT_LT(std::abs(eq.cop_m[0] - eq.bos_centroid_m[0]), 1e-6);  // so the COP is over the BOS centroid too
  // Not worse than the specified posture (leaned until the COM is over the BOS), and a stationary point:
  // the gradient is at the noise of the differenced equilibria (1e-4 N m/rad per torque, torques ~30 N m).
  EXPECT_LE(po.objective_Nm2, po.nominal_objective_Nm2);
  EXPECT_LT(po.objective_Nm2, 0.9 * po.nominal_objective_Nm2);  // gait2354: 1943.6 -> 1528.1 N^2 m^2
  EXPECT_LT(po.gradient_norm, 1e-2);
  // The knee exactly as given; hip flexion and adduction both moved (by up to ~4 deg).
  for (const char* knee : {"knee_angle_r", "knee_angle_l"}) EXPECT_EQ(eq.q[*m.find_coordinate(knee)], specified[*m.find_coordinate(knee)]);
  ASSERT_EQ(po.changes_rad.size(), 2u);
  for (double change : po.changes_rad) {
    EXPECT_GT(std::abs(change), 1e-3);
    EXPECT_LT(std::abs(change), 0.1);
  }
  // Both legs alike.
  EXPECT_EQ(eq.q[*m.find_coordinate("hip_adduction_r")], eq.q[*m.find_coordinate("hip_adduction_l")]);
  // The feet keep their specified pitch, roll and yaw up to the equilibrium's
  // small whole-body tilt and the lean's yaw (each well below 1e-2 rad).
  const std::vector<SimTK::Transform> before = multibody::body_poses(m, specified), after = multibody::body_poses(m, eq.q);
  for (const char* subtalar : {"subtalar_angle_r", "subtalar_angle_l"}) {
    const int foot = m.joints[m.coordinates[*m.find_coordinate(subtalar)].joint].child_body;
    const SimTK::Vec3 up = after[foot].R() * (~before[foot].R() * SimTK::Vec3(0, 1, 0));
    EXPECT_LT(std::abs(up[0]), 1e-2) << subtalar;  // pitch
    EXPECT_LT(std::abs(up[2]), 1e-2) << subtalar;  // roll
  }
}

// An optimum the muscles cannot hold keeps its last angle (hip adduction) as
// given, and the search is repeated with the others; the note says why.
TEST(PostureOptimisation, AnOptimumTheMusclesCannotHoldKeepsItsLastAngleAsGiven) {
  const fixture::Stance& s = fixture::stance();
  const model::Model& m = s.model->system().model();
  PostureOptions o = options_for(m);
  const int adduction = *m.find_coordinate("hip_adduction_r");
  const double given = s.settings.posture[adduction];
  int asked = 0;
  o.holdable = [&](const std::vector<double>& q, std::string& why) {
    ++asked;
    why = "no activation set";
    return q[adduction] == given;  // holdable only with the adduction as given
  };
  const PostureOptimisation po = optimise_posture(*s.model, s.settings.posture, o);
  ASSERT_TRUE(po.converged) << po.message;
  EXPECT_EQ(asked, 2);
  EXPECT_EQ(po.free_groups, 1);
  EXPECT_EQ(po.equilibrium.q[adduction], given);
  EXPECT_NE(po.note.find("hip_adduction_r kept as given"), std::string::npos) << po.note;
  EXPECT_NE(po.note.find("no activation set"), std::string::npos) << po.note;
  EXPECT_LE(po.objective_Nm2, po.nominal_objective_Nm2);
}

}  // namespace
}  // namespace stancesweep::optimize
