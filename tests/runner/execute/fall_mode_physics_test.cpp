// Fall modes on the quick example's gait2354 with its real physics, in cases
// whose mode is known: the Hill base configuration thrown off by half a metre
// leaves by the heel (platform forward) or the toe (backward); with the knees
// locked it cannot fail at the knee; with every joint above the ankles locked
// it can only fail at the ankle; a model that stands has no fall.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/simulate/fall_mode.h"
#include "tests/runner/execute/quick_physics.h"

namespace stancesweep::test {
namespace {

using study::LevelOutcome;
using study::TaskOutcome;

struct Study : QuickPhysics {
  explicit Study(const std::vector<std::string>& overrides) : QuickPhysics(overrides), base(optimise("base")) {}
  TaskOutcome simulate(const char* id, double d) const { return physics.simulate(config(id), base, d, kNotCancelled); }
  LevelOutcome base;
};

std::string locked(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
  return "model.locked_coordinates=[" + list + "]";
}

void print(const char* what, double d, const TaskOutcome& out) {
  std::cout << what << " D = " << d << " m: T = " << out.time_to_fall_s << " s, mode " << out.fall_mode << ", coordinate "
            << out.fall_coordinate << " (" << out.fall_coordinate_excursion << " of its range), side " << out.fall_side
            << ", platform " << out.fall_platform_m << " m\n";
}

// What every fall's metrics must satisfy, whatever its mode.
void expect_consistent(const Study& s, const TaskOutcome& out, double d) {
  const model::Model& m = s.physics.stance_model(spec::MuscleModel::Hill)->system().model();
  const std::size_t n = m.coordinates.size();
  ASSERT_EQ(out.coordinate_excursion.size(), n);
  ASSERT_EQ(out.coordinate_excursion_time_s.size(), n);
  // The platform moves monotonically from 0 to D over the move: at the fall it is between them.
  EXPECT_GE(out.fall_platform_m * (d > 0 ? 1 : -1), 0.0);
  EXPECT_LE(std::abs(out.fall_platform_m), std::abs(d) + 1e-12);
  if (out.time_to_fall_s > 0) {
    EXPECT_NEAR(out.fall_platform_m, d, 1e-9);  // the move is over (settled to 1e-9 m)
  }
  // The leading coordinate's group leads the mode.
  EXPECT_EQ(out.fall_mode.rfind(simulate::joint_group(out.fall_coordinate), 0), 0u) << out.fall_mode << " " << out.fall_coordinate;
  const auto c = std::size_t(*m.find_coordinate(out.fall_coordinate));
  const double range = m.coordinates[c].range_max - m.coordinates[c].range_min;
  EXPECT_NEAR(out.fall_coordinate_excursion, out.coordinate_excursion[c] / range, 1e-15);
  // The peaks are over every integrator step, the trajectory over the output
  // grid: no recorded sample moved further than its peak, and each peak's time
  // is within the run.
  const simulate::Trajectory& tr = out.trajectory;
  ASSERT_GT(tr.samples, 1u);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_GE(out.coordinate_excursion_time_s[k], tr.time_s.front());
    EXPECT_LE(out.coordinate_excursion_time_s[k], tr.time_s.back());
    for (std::size_t i = 0; i < tr.samples; ++i)
      EXPECT_LE(std::abs(tr.q[i * n + k] - tr.q[k]), std::abs(out.coordinate_excursion[k]) + 1e-15) << m.coordinates[k].name;
  }
}

TEST(FallMode, TheHillBaseLeavesByTheHeelWhenThePlatformMovesForwardAndByTheToeWhenBackward) {
  const Study s({});
  ASSERT_TRUE(s.base.ok) << s.base.error;
  for (const double d : {0.5, -0.5}) {
    const TaskOutcome out = s.simulate("hill-base", d);
    ASSERT_TRUE(out.ok) << out.error;
    ASSERT_TRUE(out.fell);
    print("hill-base", d, out);
    EXPECT_EQ(out.fall_side, d > 0 ? "heel" : "toe");
    EXPECT_FALSE(out.fall_mode.empty());
    expect_consistent(s, out, d);
  }
}

TEST(FallMode, AModelThatStandsHasNoFall) {
  const Study s({});
  ASSERT_TRUE(s.base.ok) << s.base.error;
  const TaskOutcome out = s.simulate("srs-base", 0.0);
  ASSERT_TRUE(out.ok) << out.error;
  ASSERT_FALSE(out.fell);
  EXPECT_EQ(out.fall_mode, "standing");
  EXPECT_EQ(out.fall_side, "");
  EXPECT_TRUE(std::isnan(out.fall_platform_m));
  EXPECT_FALSE(out.fall_coordinate.empty());  // what moved most while standing is still reported
}

TEST(FallMode, WithTheKneesLockedTheModelCannotFailAtTheKnee) {
  const Study s({locked({"knee_angle_r", "knee_angle_l"})});
  ASSERT_TRUE(s.base.ok) << s.base.error;
  const model::Model& m = s.physics.stance_model(spec::MuscleModel::Hill)->system().model();
  for (const double d : {0.5, -0.5}) {
    const TaskOutcome out = s.simulate("hill-base", d);
    ASSERT_TRUE(out.ok) << out.error;
    ASSERT_TRUE(out.fell);
    print("hill-base, knees locked,", d, out);
    EXPECT_EQ(out.fall_mode.find("knee"), std::string::npos) << out.fall_mode;
    EXPECT_NE(simulate::joint_group(out.fall_coordinate), "knee");
    for (const char* knee : {"knee_angle_r", "knee_angle_l"})  // held by a constraint: they moved by its error only
      EXPECT_LT(std::abs(out.coordinate_excursion[std::size_t(*m.find_coordinate(knee))]), 1e-6) << knee;
    expect_consistent(s, out, d);
  }
}

TEST(FallMode, WithEveryJointAboveTheAnklesLockedItFailsAtTheAnkle) {
  const Study s({locked({"hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r", "subtalar_angle_r", "hip_flexion_l",
                         "hip_adduction_l", "hip_rotation_l", "knee_angle_l", "subtalar_angle_l", "lumbar_extension", "lumbar_bending",
                         "lumbar_rotation"})});
  ASSERT_TRUE(s.base.ok) << s.base.error;
  const TaskOutcome out = s.simulate("hill-base", 0.5);
  ASSERT_TRUE(out.ok) << out.error;
  ASSERT_TRUE(out.fell);
  print("hill-base, all but the ankles locked,", 0.5, out);
  EXPECT_EQ(out.fall_mode, "ankle");
  EXPECT_EQ(out.fall_side, "heel");
  expect_consistent(s, out, 0.5);
}

}  // namespace
}  // namespace stancesweep::test
