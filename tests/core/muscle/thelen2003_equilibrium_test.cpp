// Fibre-tendon equilibrium: the residual it reaches on every gait2354 muscle, the
// musculotendon stiffness it implies, how it shares a path speed, its lower bound and
// its failure report, and that it ends on any input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/model/osim_reader.h"
#include "core/muscle/thelen2003.h"
#include "tests/support/reference_csv.h"
#include "tests/support/test_paths.h"

namespace stancesweep::muscle {
namespace {

// The residual the solver promises (fibre force along the tendon minus tendon force).
constexpr double kResidualTolerance_N = 1e-9;

struct PathSample {
  int pose = 0;
  std::string muscle;
  double length_m = 0.0;
  double speed_m_per_s = 0.0;
};

std::vector<PathSample> gait2354_paths() {
  const test::CsvTable t = test::read_csv(test::reference_values("gait2354_paths.csv"));
  std::vector<PathSample> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    out.push_back({int(t.number(r, "pose_id")), t.text(r, "muscle"), t.number(r, "length_m"),
                   t.number(r, "lengthening_speed_m_per_s")});
  return out;
}

class Gait2354Equilibrium : public ::testing::Test {
 protected:
  static const ThelenParameters& params(const std::string& muscle) {
    static const model::Model m = model::read_osim_file(test::reference_model("gait2354_simbody.osim"));
    return m.muscles.at(m.find_muscle(muscle).value()).thelen;
  }
};

TEST_F(Gait2354Equilibrium, ResidualIsBelowTheToleranceForEveryMuscleAtTheReferencePoses) {
  double worst = 0.0;
  int solved = 0;
  for (const PathSample& s : gait2354_paths()) {
    if (s.pose > 2) continue;
    for (double a : {0.05, 0.3, 1.0}) {
      const FiberEquilibrium eq = solve_fiber_equilibrium(params(s.muscle), a, s.length_m, 0.0);
      ASSERT_EQ(eq.status, EquilibriumStatus::Converged) << s.muscle << ": " << eq.message;
      // Recompute the residual from the state rather than trusting the solver's report.
      const ThelenState st = compliant_tendon_state(params(s.muscle), a, s.length_m, 0.0, eq.fiber_length_m);
      const ThelenParameters& p = params(s.muscle);
      const double along =
          (a * st.active_force_length + st.passive_force_length) * p.max_isometric_force * std::cos(st.pennation_rad);
      const double residual = along - st.tendon_force_N;
      EXPECT_LE(std::abs(residual), kResidualTolerance_N) << s.muscle << " pose " << s.pose << " a " << a;
      EXPECT_LE(std::abs(eq.residual_N), kResidualTolerance_N);
      // Isometric: the equilibrium state's fibre velocity is zero up to that residual.
      EXPECT_LE(std::abs(st.norm_fiber_velocity), 1e-9) << s.muscle;
      worst = std::max(worst, std::abs(residual));
      ++solved;
    }
  }
  EXPECT_EQ(solved, 3 * 3 * 54);
  std::cout << "worst equilibrium residual over " << solved << " solves: " << worst << " N\n";
}

TEST_F(Gait2354Equilibrium, ConvergesAtEveryReferencePoseWithItsPathSpeeds) {
  for (const PathSample& s : gait2354_paths()) {
    const FiberEquilibrium eq = solve_fiber_equilibrium(params(s.muscle), 0.2, s.length_m, s.speed_m_per_s);
    EXPECT_EQ(eq.status, EquilibriumStatus::Converged) << s.muscle << " pose " << s.pose << ": " << eq.message;
    EXPECT_LE(std::abs(eq.residual_N), kResidualTolerance_N);
  }
}

TEST_F(Gait2354Equilibrium, MuscleStiffnessIsTheSlopeOfTheEquilibriumForce) {
  // Central difference of the isometric equilibrium tendon force in the path length:
  // step 1e-6 m against residuals <= 1e-9 N gives ~1e-3 N/m noise on >= ~1e2 N/m.
  constexpr double kStep_m = 1e-6, kTolerance = 1e-4;
  for (const PathSample& s : gait2354_paths()) {
    if (s.pose != 0) continue;
    const ThelenParameters& p = params(s.muscle);
    auto force = [&](double length_m) {
      const FiberEquilibrium eq = solve_fiber_equilibrium(p, 0.3, length_m, 0.0);
      return compliant_tendon_state(p, 0.3, length_m, 0.0, eq.fiber_length_m).tendon_force_N;
    };
    const FiberEquilibrium eq = solve_fiber_equilibrium(p, 0.3, s.length_m, 0.0);
    const double k = compliant_tendon_state(p, 0.3, s.length_m, 0.0, eq.fiber_length_m).muscle_stiffness_N_per_m;
    const double slope = (force(s.length_m + kStep_m) - force(s.length_m - kStep_m)) / (2 * kStep_m);
    EXPECT_NEAR(k, slope, kTolerance * std::abs(slope)) << s.muscle;
  }
}

TEST_F(Gait2354Equilibrium, APathSpeedIsSharedInProportionToTheStiffnesses) {
  const ThelenParameters& p = params("vas_int_r");
  double length_m = 0.0;
  for (const PathSample& s : gait2354_paths())
    if (s.pose == 0 && s.muscle == "vas_int_r") length_m = s.length_m;
  const double a = 0.3, speed = 1e-4;
  const FiberEquilibrium still = solve_fiber_equilibrium(p, a, length_m, 0.0);
  const ThelenState at_rest = compliant_tendon_state(p, a, length_m, 0.0, still.fiber_length_m);
  const FiberEquilibrium moving = solve_fiber_equilibrium(p, a, length_m, speed);
  ASSERT_EQ(moving.status, EquilibriumStatus::Converged) << moving.message;
  const ThelenState s = compliant_tendon_state(p, a, length_m, speed, moving.fiber_length_m);
  // The tendon takes k_M / (k_M + k_T) of the speed (OpenSim's initMuscleState); with
  // f_V within 1e-2 of 1 at this speed, the stiffnesses at rest give that share to 1e-2.
  const double k_fiber = at_rest.fiber_stiffness_along_tendon_N_per_m, k_tendon = at_rest.tendon_stiffness_N_per_m;
  EXPECT_NEAR(s.tendon_velocity_m_per_s / speed, k_fiber / (k_fiber + k_tendon), 1e-2 * k_fiber / (k_fiber + k_tendon));
  EXPECT_GT(s.force_velocity, 1.0);  // a lengthening fibre is stronger ...
  EXPECT_LT(s.force_velocity, 1.01);
  EXPECT_LT(moving.fiber_length_m, still.fiber_length_m);  // ... so it balances the tendon shorter
}

ThelenParameters pennated() {
  ThelenParameters p;
  p.max_isometric_force = 1500.0;
  p.optimal_fiber_length = 0.06;
  p.tendon_slack_length = 0.3;
  p.pennation_angle_at_optimal = 0.3;
  return p;
}

TEST(ThelenEquilibrium, PathTooShortLeavesTheFiberAtItsLowerBound) {
  const ThelenParameters p = pennated();
  const FiberEquilibrium eq = solve_fiber_equilibrium(p, 0.5, 0.95 * p.tendon_slack_length, 0.0);
  EXPECT_EQ(eq.status, EquilibriumStatus::FiberAtLowerBound);
  EXPECT_EQ(eq.fiber_length_m, pennation_model(p).min_fiber_length_m);
  EXPECT_GT(eq.residual_N, 0.0);  // the fibre pulls, the slack tendon does not
  EXPECT_NE(eq.message.find("minimum fibre length"), std::string::npos) << eq.message;
}

TEST(ThelenEquilibrium, AWeakTendonCannotHoldTheFiberAboveItsMinimumLength) {
  // Path just longer than tendon slack + minimum fibre: the barely stretched tendon
  // carries a few N while the fibre at its minimum length pulls ~25 N along the tendon.
  const ThelenParameters p = pennated();
  const Pennation pen = pennation_model(p);
  const double path = pen.min_fiber_length_m * std::cos(pen.max_angle_rad) + 1.001 * p.tendon_slack_length;
  const FiberEquilibrium eq = solve_fiber_equilibrium(p, 0.5, path, 0.0);
  EXPECT_EQ(eq.status, EquilibriumStatus::FiberAtLowerBound) << eq.message;
  EXPECT_EQ(eq.fiber_length_m, pen.min_fiber_length_m);
  EXPECT_GT(eq.residual_N, 0.0);
}

// Fibre force along the tendon minus tendon force at rest, from the state (N).
double imbalance_N(const ThelenParameters& p, double a, double path_m, double fiber_m) {
  const ThelenState s = compliant_tendon_state(p, a, path_m, 0.0, fiber_m);
  return (a * s.active_force_length + s.passive_force_length) * p.max_isometric_force * std::cos(s.pennation_rad) -
         s.tendon_force_N;
}

TEST(ThelenEquilibrium, WithSeveralEquilibriaItFindsTheOneNearOpenSimsStart) {
  // A short fibre on its descending limb (weak passive element) in series with a long
  // compliant tendon: the fibre's negative stiffness beats the tendon's, so the imbalance
  // changes sign three times. OpenSim starts with the tendon 1 % stretched (long fibre).
  ThelenParameters p;
  p.optimal_fiber_length = 0.02;
  p.tendon_slack_length = 0.5;
  p.FmaxTendonStrain = 0.1;
  p.FmaxMuscleStrain = 3.0;
  const double a = 1.0, path = 0.5625;
  std::vector<double> roots;
  for (double l = 0.005; l < path - p.tendon_slack_length; l += 1e-5)
    if ((imbalance_N(p, a, path, l) < 0) != (imbalance_N(p, a, path, l + 1e-5) < 0)) roots.push_back(l);
  ASSERT_EQ(roots.size(), 3u);
  const double start = path - 1.01 * p.tendon_slack_length;
  const FiberEquilibrium eq = solve_fiber_equilibrium(p, a, path, 0.0);
  ASSERT_EQ(eq.status, EquilibriumStatus::Converged) << eq.message;
  const double nearest = *std::min_element(
      roots.begin(), roots.end(), [&](double x, double y) { return std::abs(x - start) < std::abs(y - start); });
  EXPECT_NEAR(eq.fiber_length_m, nearest, 1e-5) << "roots near " << roots[0] << ", " << roots[1] << ", " << roots[2];
}

TEST(ThelenEquilibrium, ReportsFailureWhenItRunsOutOfIterations) {
  const ThelenParameters p = pennated();
  const FiberEquilibrium eq = solve_fiber_equilibrium(p, 0.5, 0.35, 0.0, {.tolerance_N = 1e-9, .max_iterations = 1});
  EXPECT_EQ(eq.status, EquilibriumStatus::NotConverged);
  EXPECT_EQ(eq.iterations, 1);
  EXPECT_GT(std::abs(eq.residual_N), 1e-9);
  EXPECT_NE(eq.message.find("no fibre length"), std::string::npos) << eq.message;
  EXPECT_NE(eq.message.find("path length 0.35 m"), std::string::npos) << eq.message;
}

TEST(ThelenEquilibrium, EndsWithinItsIterationLimitOnRandomMuscles) {
  // Random but plausible muscles, postures and speeds (fixed seed): every solve ends, and
  // every result it calls converged meets the tolerance.
  std::mt19937 rng(20240611);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::map<EquilibriumStatus, int> count;
  for (int i = 0; i < 5000; ++i) {
    ThelenParameters p;
    p.max_isometric_force = uniform(50.0, 5000.0);
    p.optimal_fiber_length = uniform(0.02, 0.3);
    p.tendon_slack_length = uniform(0.005, 0.5);
    p.pennation_angle_at_optimal = i % 3 == 0 ? 0.0 : uniform(0.0, 0.5);
    p.FmaxTendonStrain = uniform(0.02, 0.1);
    const double length_m = p.tendon_slack_length + p.optimal_fiber_length * uniform(0.2, 1.8);
    const double speed = i % 2 == 0 ? 0.0 : uniform(-1.0, 1.0);
    const double a = uniform(0.0, 1.0);
    const FiberEquilibrium eq = solve_fiber_equilibrium(p, a, length_m, speed);
    ++count[eq.status];
    EXPECT_LE(eq.iterations, EquilibriumOptions{}.max_iterations);
    if (eq.status == EquilibriumStatus::Converged) {
      EXPECT_LE(std::abs(eq.residual_N), kResidualTolerance_N);
    } else {
      EXPECT_FALSE(eq.message.empty());
    }
    // With a path speed, OpenSim's sharing rule gives the tendon k_M / (k_M + k_T) of it
    // (k_M the isometric fibre stiffness along the tendon), which has a pole where a
    // negative k_M (long fibre) cancels k_T; fast shortening can put the sign change there.
    // The rigid-tendon state at the same fibre length and zero speed has exactly that k_M.
    if (eq.status == EquilibriumStatus::NotConverged) {
      const ThelenState st = compliant_tendon_state(p, a, length_m, speed, eq.fiber_length_m);
      const double k_fiber = rigid_tendon_state(p, a, st.fiber_length_along_tendon_m + p.tendon_slack_length, 0.0)
                                 .fiber_stiffness_along_tendon_N_per_m;
      EXPECT_NEAR(k_fiber, -st.tendon_stiffness_N_per_m, 1e-6 * st.tendon_stiffness_N_per_m) << eq.message;
    }
  }
  std::cout << "converged " << count[EquilibriumStatus::Converged] << ", at lower bound "
            << count[EquilibriumStatus::FiberAtLowerBound] << ", not converged "
            << count[EquilibriumStatus::NotConverged] << " of 5000\n";
}

}  // namespace
}  // namespace stancesweep::muscle
