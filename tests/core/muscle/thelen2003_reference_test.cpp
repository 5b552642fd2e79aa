// Thelen2003 muscle state against OpenSim 4.6 (gait2354_thelen.csv): every gait2354
// muscle at poses 0-2, activations 0.05 / 0.3 / 1.0, zero speeds, after OpenSim's
// equilibrateMuscles; our equilibrium solve followed by the compliant-tendon state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/model/osim_reader.h"
#include "core/muscle/thelen2003.h"
#include "tests/support/reference_csv.h"
#include "tests/support/test_paths.h"

namespace stancesweep::muscle {
namespace {

using PathKey = std::pair<int, std::string>;  // pose id, muscle

std::map<PathKey, double> path_lengths_m() {
  const test::CsvTable paths = test::read_csv(test::reference_values("gait2354_paths.csv"));
  std::map<PathKey, double> lengths;
  for (std::size_t r = 0; r < paths.rows.size(); ++r)
    lengths[{int(paths.number(r, "pose_id")), paths.text(r, "muscle")}] = paths.number(r, "length_m");
  return lengths;
}

struct Quantity {
  const char* column;
  std::function<double(const ThelenState&)> ours;
  // Values of magnitude below `floor` are compared to floor * 1e-6 absolute: exact zeros
  // (passive force below optimal length, pennation of unpennated muscles) have no
  // relative error, and OpenSim's own equilibrium tolerance (1e-8 F_max, >= 1e-6 N here)
  // makes smaller differences meaningless.
  double floor;
};

const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> q = {
      {"fiber_length_m", [](const ThelenState& s) { return s.fiber_length_m; }, 1e-3},
      {"pennation_rad", [](const ThelenState& s) { return s.pennation_rad; }, 1e-3},
      {"tendon_length_m", [](const ThelenState& s) { return s.tendon_length_m; }, 1e-3},
      {"tendon_force_N", [](const ThelenState& s) { return s.tendon_force_N; }, 1.0},
      {"active_fiber_force_N", [](const ThelenState& s) { return s.active_fiber_force_N; }, 1.0},
      {"passive_fiber_force_N", [](const ThelenState& s) { return s.passive_fiber_force_N; }, 1.0},
      {"fiber_stiffness_N_per_m", [](const ThelenState& s) { return s.fiber_stiffness_N_per_m; }, 1.0},
      {"fiber_stiffness_along_tendon_N_per_m",
       [](const ThelenState& s) { return s.fiber_stiffness_along_tendon_N_per_m; }, 1.0},
      {"tendon_stiffness_N_per_m", [](const ThelenState& s) { return s.tendon_stiffness_N_per_m; }, 1.0},
      {"muscle_stiffness_N_per_m", [](const ThelenState& s) { return s.muscle_stiffness_N_per_m; }, 1.0},
  };
  return q;
}

TEST(Thelen2003Reference, MatchesOpenSimAfterEquilibrateMusclesForEveryGait2354Muscle) {
  const model::Model m = model::read_osim_file(test::reference_model("gait2354_simbody.osim"));
  const std::map<PathKey, double> lengths = path_lengths_m();
  const test::CsvTable ref = test::read_csv(test::reference_values("gait2354_thelen.csv"));
  ASSERT_EQ(ref.rows.size(), 3u * 3u * m.muscles.size());

  // The README's tolerance: 1e-6 relative (OpenSim's equilibrium solve has its own tolerance).
  constexpr double kRelativeTolerance = 1e-6;
  std::map<std::string, double> worst;
  for (std::size_t r = 0; r < ref.rows.size(); ++r) {
    const int pose = int(ref.number(r, "pose_id"));
    const std::string& name = ref.text(r, "muscle");
    const double activation = ref.number(r, "activation");
    const ThelenParameters& p = m.muscles.at(m.find_muscle(name).value()).thelen;
    const double path_length_m = lengths.at({pose, name});
    const FiberEquilibrium eq = solve_fiber_equilibrium(p, activation, path_length_m, 0.0);
    ASSERT_EQ(eq.status, EquilibriumStatus::Converged) << name << " pose " << pose << ": " << eq.message;
    const ThelenState s = compliant_tendon_state(p, activation, path_length_m, 0.0, eq.fiber_length_m);
    for (const Quantity& q : quantities()) {
      const double expected = ref.number(r, q.column), actual = q.ours(s);
      const double scale = std::max(std::abs(expected), q.floor);
      const double error = std::abs(actual - expected) / scale;
      worst[q.column] = std::max(worst[q.column], error);
      EXPECT_LE(error, kRelativeTolerance) << q.column << " of " << name << " at pose " << pose << ", activation "
                                           << activation << ": ours " << actual << ", OpenSim " << expected;
    }
  }
  for (const auto& [column, error] : worst) std::cout << "worst relative error " << column << ": " << error << "\n";
}

}  // namespace
}  // namespace stancesweep::muscle
