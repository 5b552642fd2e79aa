#include "core/optimize/standing_equilibrium.h"

#include <gtest/gtest.h>

#include "core/model/osim_reader.h"
#include "core/rig/posture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::optimize {
namespace {

TEST(StandingEquilibrium, FeetCarryTheWeightWithThePressureCentreUnderTheCom) {
  model::Model m = model::read_osim_file(test::source_path("models/gait2354.osim"));
  simulate::StanceModelSettings settings;
  settings.posture = rig::initial_posture(m, "stance", {});
  simulate::StanceModel model(m, settings);
  StandingEquilibrium eq = solve_standing_equilibrium(model, settings.posture);
  ASSERT_TRUE(eq.converged) << eq.message;
  EXPECT_LE(eq.residual, 1e-10);
  const double weight = m.total_mass() * 9.80665;
  EXPECT_NEAR(eq.total_normal_force_N, weight, 1e-9 * weight);
  // Zero moment about the COM: the centre of pressure lies under it (1e-10 N m / 737 N).
  EXPECT_NEAR(eq.cop_m[0], eq.com_m[0], 1e-12);
  EXPECT_NEAR(eq.cop_m[2], eq.com_m[2], 1e-12);
  // Joint angles untouched; the root tilts by a fraction of a degree only.
  const int knee = *m.find_coordinate("knee_angle_r");
  EXPECT_EQ(eq.q[knee], settings.posture[knee]);
  EXPECT_LT(std::abs(eq.tilt_change_rad), 1.0 * M_PI / 180);
  EXPECT_LT(std::abs(eq.list_change_rad), 1e-9);  // the model is left-right symmetric
  EXPECT_NEAR(eq.bos_centroid_m[0], 0.0, 1e-3);   // centred on the platform
  std::cout << "COM " << eq.com_m << ", BOS centroid (" << eq.bos_centroid_m[0] << ", " << eq.bos_centroid_m[1]
            << "), tilt change " << eq.tilt_change_rad * 180 / M_PI << " deg, " << eq.iterations << " iterations\n";
}

}  // namespace
}  // namespace stancesweep::optimize
