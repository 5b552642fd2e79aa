// Inverse dynamics against OpenSim's InverseDynamicsSolver (gravity and inertia
// only). Agreement proves joints, frames, spline functions and inertias.
#include <gtest/gtest.h>

#include <map>

#include "core/model/osim_reader.h"
#include "core/multibody/dynamics.h"
#include "tests/support/reference_csv.h"
#include "tests/support/test_paths.h"

namespace stancesweep::multibody {
namespace {

using PoseTable = std::map<int, std::map<std::string, double>>;

PoseTable by_pose(const test::CsvTable& t, const std::string& column) {
  PoseTable out;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    out[int(t.number(r, "pose_id"))][t.text(r, "coordinate")] = t.number(r, column);
  return out;
}

TEST(InverseDynamics, Gait2354MatchesOpenSimAtEveryReferencePose) {
  ModelSystem ms(model::read_osim_file(test::reference_model("gait2354_simbody.osim")));
  ms.realize_topology();
  PoseTable q = by_pose(test::read_csv(test::reference_values("gait2354_poses.csv")), "value");
  PoseTable u = by_pose(test::read_csv(test::reference_values("gait2354_inverse_dynamics_speeds.csv")), "speed");
  test::CsvTable id = test::read_csv(test::reference_values("gait2354_inverse_dynamics.csv"));
  PoseTable udot = by_pose(id, "udot");
  PoseTable expected = by_pose(id, "generalized_force");
  ASSERT_EQ(expected.size(), 30u);
  double worst = 0.0;
  for (const auto& [pose, forces] : expected) {
    SimTK::State s = ms.default_state();
    SimTK::Vector udot_vec(s.getNU(), 0.0);
    for (const auto& [name, value] : q.at(pose)) {
      int c = *ms.model().find_coordinate(name);
      ms.set_q(s, c, value);
      ms.set_u(s, c, u.at(pose).at(name));
    }
    ms.system().realize(s, SimTK::Stage::Velocity);
    for (const auto& [name, value] : udot.at(pose)) udot_vec[ms.u_index(s, *ms.model().find_coordinate(name))] = value;
    SimTK::Vector tau = inverse_dynamics_with_gravity(ms, s, udot_vec);
    for (const auto& [name, value] : forces) {
      double ours = tau[ms.u_index(s, *ms.model().find_coordinate(name))];
      // The reference README's tolerance: 1e-7 N or N m absolute.
      EXPECT_NEAR(ours, value, 1e-7) << "pose " << pose << " " << name;
      worst = std::max(worst, std::abs(ours - value));
    }
  }
  std::cout << "worst inverse-dynamics difference from OpenSim: " << worst << " (N or N m)\n";
}

}  // namespace
}  // namespace stancesweep::multibody
