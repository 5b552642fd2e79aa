#include "core/multibody/model_system.h"

#include <gtest/gtest.h>

#include "core/model/osim_reader.h"
#include "core/multibody/dynamics.h"
#include "tests/support/test_paths.h"

namespace stancesweep::multibody {
namespace {

TEST(ModelSystem, Gait2354CoordinatesFollowOpenSimTreeOrder) {
  ModelSystem ms(model::read_osim_file(test::reference_model("gait2354_simbody.osim")));
  ms.realize_topology();
  const SimTK::State& s = ms.default_state();
  EXPECT_EQ(s.getNQ(), 23);
  EXPECT_EQ(s.getNU(), 23);
  // OpenSim's multibody-tree order, as its inverse-dynamics reference lists it.
  const char* expected[] = {"pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz",
                            "hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "hip_flexion_l", "hip_adduction_l",
                            "hip_rotation_l", "lumbar_extension", "lumbar_bending", "lumbar_rotation", "knee_angle_r",
                            "knee_angle_l", "ankle_angle_r", "ankle_angle_l", "subtalar_angle_r", "subtalar_angle_l",
                            "mtp_angle_r", "mtp_angle_l"};
  const auto& order = ms.coordinates_in_tree_order();
  ASSERT_EQ(order.size(), 23u);
  for (std::size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(ms.model().coordinates[order[i]].name, expected[i]);
    EXPECT_EQ(int(ms.q_index(s, order[i])), int(i));
  }
}

TEST(ModelSystem, TotalMassEqualsTheSumOfBodyMasses) {
  ModelSystem ms(model::read_osim_file(test::reference_model("gait2354_simbody.osim")));
  ms.realize_topology();
  SimTK::State s = ms.default_state();
  ms.system().realize(s, SimTK::Stage::Position);
  // 75.1646 kg as the issue states, to the file's precision.
  EXPECT_NEAR(ms.matter().calcSystemMass(s), 75.1646, 1e-9);
}

TEST(ModelSystem, LockedCoordinatesOfTheLandingModelStayPut) {
  ModelSystem ms(model::read_osim_file(test::reference_model("ToyLandingModel.osim")));
  ms.realize_topology();
  SimTK::State s = ms.default_state();
  ms.system().realize(s, SimTK::Stage::Acceleration);
  for (std::size_t c = 0; c < ms.model().coordinates.size(); ++c) {
    if (!ms.model().coordinates[c].locked) continue;
    // A prescribed-motion constraint holds the coordinate: its acceleration is exactly zero.
    EXPECT_NEAR(s.getUDot()[ms.u_index(s, int(c))], 0.0, 1e-9) << ms.model().coordinates[c].name;
  }
}

}  // namespace
}  // namespace stancesweep::multibody
