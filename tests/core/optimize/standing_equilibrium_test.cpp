#include "core/optimize/standing_equilibrium.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/input_error.h"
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

// ------------------------------------------------------------ COM over the BOS centroid
constexpr double kDeg = 180 / M_PI;

struct Gait2354 {
  model::Model m = model::read_osim_file(test::source_path("models/gait2354.osim"));
  simulate::StanceModelSettings settings = [this] {
    simulate::StanceModelSettings s;
    s.posture = rig::initial_posture(m, "stance", {});
    return s;
  }();
  simulate::StanceModel model{m, settings};
  int coordinate(const char* name) const { return *m.find_coordinate(name); }
  EquilibriumOptions lean_options() const {
    EquilibriumOptions o;
    o.com_over_bos_centroid = true;
    o.lean_coordinates = {coordinate("ankle_angle_r"), coordinate("ankle_angle_l")};
    o.foot_roll_coordinates = foot_roll_coordinates(m, o.lean_coordinates);
    return o;
  }
  // Ground orientation of a body at a posture, from Simbody (not the solver's kinematics).
  SimTK::Rotation orientation(const std::vector<double>& q, const char* body) const {
    const multibody::ModelSystem& ms = model.system();
    SimTK::State s = ms.default_state();
    for (std::size_t c = 0; c < q.size(); ++c) ms.set_q(s, int(c), q[c]);
    ms.system().realize(s, SimTK::Stage::Position);
    return ms.mobilized_body(*m.find_body(body)).getBodyTransform(s).R();
  }
};

const Gait2354& gait2354() {
  static const Gait2354* g = new Gait2354;
  return *g;
}

const StandingEquilibrium& solved(bool lean) {
  static const StandingEquilibrium off = solve_standing_equilibrium(gait2354().model, gait2354().settings.posture);
  static const StandingEquilibrium on =
      solve_standing_equilibrium(gait2354().model, gait2354().settings.posture, gait2354().lean_options());
  return lean ? on : off;
}

const char* const kFeet[] = {"calcn_r", "calcn_l", "toes_r", "toes_l"};

// Angle between where `foot` points the direction that was vertical in it at
// `reference_q` and where it should point: `expected_up` (ground).
double tipping(const std::vector<double>& q, const std::vector<double>& reference_q, const char* foot,
               const SimTK::Vec3& expected_up = SimTK::Vec3(0, 1, 0)) {
  const Gait2354& g = gait2354();
  const SimTK::Vec3 up = g.orientation(q, foot) * (~g.orientation(reference_q, foot) * SimTK::Vec3(0, 1, 0));
  return std::atan2(SimTK::cross(up, expected_up).norm(), SimTK::dot(up, expected_up));
}

TEST(StandingEquilibrium, TheRollCoordinatesBelowTheAnklesAreTheSubtalarJoints) {
  const Gait2354& g = gait2354();
  EXPECT_EQ(g.lean_options().foot_roll_coordinates,
            (std::vector<int>{g.coordinate("subtalar_angle_r"), g.coordinate("subtalar_angle_l")}));
}

TEST(StandingEquilibrium, LeaningAtTheAnklesKeepsTheFeetFlat) {
  const Gait2354& g = gait2354();
  const std::vector<double>& q = solved(false).q;
  const double lean = 4.0 / kDeg;
  const std::vector<double> leaned = lean_at_ankles(g.model, q, lean, g.lean_options());
  for (const char* foot : kFeet) EXPECT_LT(tipping(leaned, q, foot), 1e-12) << foot;
  EXPECT_NEAR(leaned[g.coordinate("pelvis_tilt")], q[g.coordinate("pelvis_tilt")] - lean, 1e-15);
  EXPECT_GT(leaned[g.coordinate("ankle_angle_r")], q[g.coordinate("ankle_angle_r")]);  // dorsiflexion
  for (const char* c : {"hip_flexion_r", "hip_adduction_l", "knee_angle_r", "lumbar_extension", "mtp_angle_l"})
    EXPECT_EQ(leaned[g.coordinate(c)], q[g.coordinate(c)]) << c;
  // Why the subtalar joints take part: gait2354's ankle axis is 12 deg off the
  // mediolateral axis, so the ankles alone (pitch kept) roll the feet noticeably.
  EquilibriumOptions ankles_only = g.lean_options();
  ankles_only.foot_roll_coordinates.clear();
  const std::vector<double> rolled = lean_at_ankles(g.model, q, lean, ankles_only);
  const double roll = tipping(rolled, q, "calcn_r");
  EXPECT_GT(roll, 0.1 * lean);
  std::cout << "lean " << lean * kDeg << " deg: ankle " << (leaned[g.coordinate("ankle_angle_r")] - q[g.coordinate("ankle_angle_r")]) * kDeg
            << " deg, subtalar " << (leaned[g.coordinate("subtalar_angle_r")] - q[g.coordinate("subtalar_angle_r")]) * kDeg
            << " deg; the ankles alone would roll each foot by " << roll * kDeg << " deg\n";
}

TEST(StandingEquilibrium, LeansAtTheAnklesToPutTheComOverTheBosCentroid) {
  const Gait2354& g = gait2354();
  const StandingEquilibrium& off = solved(false);
  const StandingEquilibrium& on = solved(true);
  ASSERT_TRUE(off.converged) << off.message;
  ASSERT_TRUE(on.converged) << on.message;
  EXPECT_LE(on.residual, 1e-10);
  EXPECT_LT(std::abs(on.com_offset_m[0]), 1e-6);
  EXPECT_LT(std::abs(on.com_m[0] - on.bos_centroid_m[0]), 1e-6);
  EXPECT_NEAR(on.bos_centroid_m[0], 0.0, 1e-12);  // centred on the platform
  const double weight = g.m.total_mass() * 9.80665;
  EXPECT_NEAR(on.total_normal_force_N, weight, 1e-9 * weight);
  EXPECT_NEAR(on.cop_m[0], on.com_m[0], 1e-12);
  EXPECT_NEAR(on.cop_m[2], on.com_m[2], 1e-12);
  EXPECT_LT(std::abs(on.list_change_rad), 1e-9);
  // Without the lean the COM is well behind the centroid; the lean is forward.
  EXPECT_LT(off.com_offset_m[0], -0.03);
  EXPECT_EQ(off.lean_rad, 0.0);
  EXPECT_TRUE(off.lean_coordinate_changes_rad.empty());
  EXPECT_GT(on.lean_rad, 0.0);
  EXPECT_LT(on.lean_rad, 10.0 / kDeg);
  // The lean changes the ankles (and subtalar joints) by the same amount on both
  // legs of the symmetric posture, and no other joint.
  ASSERT_EQ(on.lean_coordinate_changes_rad.size(), 4u);
  EXPECT_NEAR(on.lean_coordinate_changes_rad[0], on.lean_coordinate_changes_rad[1], 1e-12);
  EXPECT_NEAR(on.lean_coordinate_changes_rad[2], on.lean_coordinate_changes_rad[3], 1e-12);
  const std::vector<int> changed = {g.coordinate("ankle_angle_r"), g.coordinate("ankle_angle_l"),
                                    g.coordinate("subtalar_angle_r"), g.coordinate("subtalar_angle_l")};
  for (std::size_t c = 0; c < g.m.coordinates.size(); ++c)
    if (g.m.coordinates[c].joint > 0 && std::find(changed.begin(), changed.end(), int(c)) == changed.end()) {
      EXPECT_EQ(on.q[c], g.settings.posture[c]) << g.m.coordinates[c].name;
    }
  EXPECT_NEAR(on.q[g.coordinate("pelvis_tilt")], g.settings.posture[g.coordinate("pelvis_tilt")] + on.tilt_change_rad - on.lean_rad, 1e-15);
  // Feet flat. Without the lean each foot is its nominal self (where the rig rests
  // every sphere on one horizontal plane) turned with the whole body by the
  // contact's tilt. With it, the same, after a small turn about the vertical (the
  // subtalar axis is oblique), which leaves the feet flat: what was vertical in
  // each foot turns by the contact tilt alone. The contact tilt itself is smaller
  // with the lean (the heels carry less, so sink less): the feet's orientations
  // differ from the solution without the lean by that and the yaw, printed below.
  double yaw = 0.0;
  for (const char* foot : kFeet) {
    auto untilted = [&](const StandingEquilibrium& eq) {
      return SimTK::Rotation(-eq.tilt_change_rad, SimTK::ZAxis) * g.orientation(eq.q, foot) * ~g.orientation(g.settings.posture, foot);
    };
    const SimTK::Rotation without = untilted(off), with = untilted(on);
    EXPECT_LT(without.convertRotationToAngleAxis()[0], 1e-9) << foot;  // identity
    const SimTK::Vec3 up = with * SimTK::Vec3(0, 1, 0);
    EXPECT_LT(std::atan2(std::hypot(up[0], up[2]), up[1]), 1e-9) << foot;  // a turn about the vertical only
    yaw = std::max(yaw, with.convertRotationToAngleAxis()[0]);
  }
  EXPECT_LT(yaw, 0.25 / kDeg);
  EXPECT_LT(std::abs(on.tilt_change_rad), std::abs(off.tilt_change_rad));
  // Every sphere still touches the platform.
  const multibody::ModelSystem& ms = g.model.system();
  SimTK::State s = ms.default_state();
  for (std::size_t c = 0; c < on.q.size(); ++c) ms.set_q(s, int(c), on.q[c]);
  ms.system().realize(s, SimTK::Stage::Velocity);
  for (const forces::SphereContact& c : g.model.rig().contact->contacts(s)) EXPECT_GT(c.force_G[1], 10.0) << c.point_G;
  std::cout << "lean " << on.lean_rad * kDeg << " deg (ankle angle " << on.lean_coordinate_changes_rad[0] * kDeg
            << " deg, now " << on.q[g.coordinate("ankle_angle_r")] * kDeg << " deg; subtalar " << on.lean_coordinate_changes_rad[2] * kDeg
            << " deg, now " << on.q[g.coordinate("subtalar_angle_r")] * kDeg << " deg); COM " << on.com_m << " over BOS centroid ("
            << on.bos_centroid_m[0] << ", " << on.bos_centroid_m[1] << "): offset " << on.com_offset_m[0] << " m (without the lean "
            << off.com_offset_m[0] << " m); contact tilt " << on.tilt_change_rad * kDeg << " deg (without " << off.tilt_change_rad * kDeg
            << " deg); pelvis tilt " << on.q[g.coordinate("pelvis_tilt")] * kDeg << " deg (without "
            << off.q[g.coordinate("pelvis_tilt")] * kDeg << " deg); each foot turned " << yaw * kDeg << " deg about the vertical; "
            << on.iterations << " iterations\n";
}

TEST(StandingEquilibrium, ALeanNeedsItsCoordinates) {
  const Gait2354& g = gait2354();
  EquilibriumOptions o;
  o.com_over_bos_centroid = true;
  EXPECT_THROW(solve_standing_equilibrium(g.model, g.settings.posture, o), std::invalid_argument);
  o.lean_coordinates = {g.coordinate("ankle_angle_r"), g.coordinate("ankle_angle_l")};
  o.foot_roll_coordinates = {g.coordinate("subtalar_angle_r")};
  EXPECT_THROW(solve_standing_equilibrium(g.model, g.settings.posture, o), std::invalid_argument);
  o.foot_roll_coordinates = {g.coordinate("subtalar_angle_r"), g.coordinate("pelvis_tx")};
  EXPECT_THROW(solve_standing_equilibrium(g.model, g.settings.posture, o), InputError);
}

}  // namespace
}  // namespace stancesweep::optimize
