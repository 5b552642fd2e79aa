// Every knee level of the thesis study ends in a verified local optimum of the
// static optimisation, including the levels where tendons sit at the end of
// the Thelen toe region (a kink in the stiffness rows); the answer does not
// depend on Ipopt's iteration limits and varies continuously with the target.
// Real gait2354 stance model, real Ipopt.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/stiffness/quasi_static_muscle.h"
#include "tests/core/optimize/stance_fixture.h"

namespace stancesweep::optimize {
namespace {

using namespace fixture;

std::vector<double> thesis_targets() {  // examples/thesis.toml: 150 to 900 Nm/rad in steps of 50
  std::vector<double> t;
  for (double k = 150; k <= 900; k += 50) t.push_back(k);
  return t;
}

const std::vector<LevelSolution>& thesis_levels() {
  static const std::vector<LevelSolution> levels =
      knee_coactivation_levels(*stance().model, stance().equilibrium.q, thesis_targets(), OptimisationSettings{});
  return levels;
}

std::string label(std::size_t l) { return l == 0 ? std::string("base") : fmt::format("k{:.0f}", thesis_targets()[l - 1]); }

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(StaticOptimizationConvergence, EveryThesisLevelIsAVerifiedLocalOptimum) {
  const std::vector<LevelSolution>& levels = thesis_levels();
  ASSERT_EQ(levels.size(), 17u);
  int at_kinks = 0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const LevelSolution& level = levels[l];
    std::cout << label(l) << ": " << level.status << ", " << level.iterations << " it, objective "
              << fmt::format("{:.12g}", level.objective) << ", KKT residual " << level.kkt_residual << ", violation "
              << level.max_violation << ", " << level.solver_path << "\n";
    EXPECT_TRUE(level.ok) << label(l) << ": " << level.message;
    EXPECT_TRUE(level.converged) << label(l);
    EXPECT_EQ(level.status, "solved") << label(l);
    // SolverOptions::kkt_tolerance (1e-8, objective units per unit activation)
    // and constraint_tolerance (1e-10 N m, N m/rad): what `converged` means.
    EXPECT_LE(level.kkt_residual, 1e-8) << label(l);
    EXPECT_LE(level.max_violation, 1e-10) << label(l);
    if (level.solver_path.find("held at a kink") != std::string::npos) ++at_kinks;
  }
  // The levels that motivated the active-set phase (k700..k850) hold muscles at
  // a tendon kink: the one-sided conditions were exercised.
  EXPECT_GE(at_kinks, 1);
}

// Equally spaced targets: no level's objective above the mean of its
// neighbours' by more than the solver tolerance (1e-8), and the objective
// rises with the target.
TEST(StaticOptimizationConvergence, TheObjectiveVariesContinuouslyWithTheTarget) {
  const std::vector<LevelSolution>& levels = thesis_levels();
  for (std::size_t l = 2; l + 1 < levels.size(); ++l) {
    const double interpolated = 0.5 * (levels[l - 1].objective + levels[l + 1].objective);
    EXPECT_LE(levels[l].objective, interpolated + 1e-8) << label(l);
    EXPECT_GT(levels[l].objective, levels[l - 1].objective) << label(l);
  }
}

// The active-set phase finishes from wherever Ipopt's first run stopped: ten
// times the iteration limit, or a first run cut at 50 or let run to 600
// iterations, give the same activations to 1e-8 (the Newton phase ends with
// stationarity below 1e-10 and the rows below 1e-10, which fixes the
// activations far more tightly than that). The levels whose optimum holds
// muscles at a kink, where Ipopt alone depended on its limit.
TEST(StaticOptimizationConvergence, TheAnswerDoesNotDependOnTheIterationLimits) {
  for (double k : {700.0, 750.0, 800.0, 850.0}) {
    const StiffnessTarget target{knees(), k};
    const LevelSolution reference = optimise_level(stance_muscles(), stance().posture, target, OptimisationSettings{});
    ASSERT_TRUE(reference.converged) << k;
    OptimisationSettings more, short_first, long_first;
    more.solver.max_iterations = 10 * OptimisationSettings{}.solver.max_iterations;
    short_first.solver.interior_point_budget = 50;
    long_first.solver.interior_point_budget = 600;
    for (const OptimisationSettings* s : {&more, &short_first, &long_first}) {
      const LevelSolution again = optimise_level(stance_muscles(), stance().posture, target, *s);
      EXPECT_TRUE(again.converged) << k << ": " << again.solver_path;
      const double d = largest_difference(again.activations, reference.activations);
      std::cout << "k" << k << " (max_iterations " << s->solver.max_iterations << ", first run "
                << s->solver.interior_point_budget << "): largest activation difference " << d << ", "
                << again.solver_path << "\n";
      EXPECT_LE(d, 1e-8) << k;
    }
  }
}

// The check can fail: Ipopt's own answer at k800 (no active-set phase, the
// former behaviour: stopped at its limit and projected onto the rows) is not a
// local optimum by the one-sided KKT conditions, and its objective is higher.
TEST(StaticOptimizationConvergence, IpoptAloneStopsShortOfTheOptimumAtAKink) {
  OptimisationSettings ipopt_only;
  ipopt_only.solver.active_set = false;
  const LevelSolution old = optimise_level(stance_muscles(), stance().posture, StiffnessTarget{knees(), 800}, ipopt_only);
  const LevelSolution& verified = thesis_levels()[std::size_t((800 - 150) / 50) + 1];
  std::cout << "k800 Ipopt alone: " << old.status << ", objective " << fmt::format("{:.12g}", old.objective)
            << ", KKT residual " << old.kkt_residual << "; verified: objective "
            << fmt::format("{:.12g}", verified.objective) << "\n";
  EXPECT_FALSE(old.converged);
  EXPECT_GT(old.kkt_residual, 1e3 * verified.kkt_residual);
  EXPECT_GT(old.objective, verified.objective);
}

const ConstraintDiagnostics& row_named(const LevelSolution& level, const std::string& name) {
  for (const ConstraintDiagnostics& c : level.constraints)
    if (c.name == name) return c;
  throw std::out_of_range(name);
}

// Every level says which muscles sit at bounds or kinks, every muscle's
// normalised tendon force, and each row's price; the knee rows' prices are the
// objective's slope in the target (central difference over +-0.5 Nm/rad: its
// error, ~0.25 d3f/dk3 ~ 1e-9, and the solutions' ~1e-12 are far below the 1e-4
// relative allowed), also at k800, where muscles are held at a kink.
TEST(StaticOptimizationConvergence, DiagnosticsGiveBoundsKinksTendonForcesAndPrices) {
  const std::vector<LevelSolution>& levels = thesis_levels();
  const model::Model& m = stance_muscles();
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const LevelSolution& level = levels[l];
    ASSERT_EQ(level.muscles.size(), m.muscles.size());
    EXPECT_EQ(level.constraints.size(), 15u + (l > 0 ? 2u : 0u)) << label(l);
    int at_bounds = 0, near_toe = 0;
    for (std::size_t i = 0; i < m.muscles.size(); ++i) {
      const MuscleDiagnostics& d = level.muscles[i];
      EXPECT_NEAR(d.normalised_tendon_force, level.forces_N[i] / m.muscles[i].thelen.max_isometric_force, 1e-15);
      EXPECT_EQ(d.near_toe_end, std::abs(d.normalised_tendon_force - 0.33) <= 0.0033);
      const bool at_bound = d.position == MusclePosition::LowerBound || d.position == MusclePosition::UpperBound;
      at_bounds += at_bound;
      near_toe += d.near_toe_end;
      if (d.position == MusclePosition::LowerBound) {  // held there, or degenerate and within 1e-9 of it
        EXPECT_NEAR(level.activations[i], m.muscles[i].thelen.minimum_activation, 1e-9) << m.muscles[i].name;
      }
    }
    EXPECT_EQ(level.muscles_at_bounds, at_bounds) << label(l);
    EXPECT_GT(at_bounds, 0) << label(l);
    std::cout << label(l) << ": " << at_bounds << " muscles at bounds, " << near_toe << " near the toe end";
    for (std::size_t i = 0; i < m.muscles.size(); ++i)
      if (level.muscles[i].position == MusclePosition::Kink)
        std::cout << ", " << m.muscles[i].name << " at a kink (F/Fmax " << level.muscles[i].normalised_tendon_force << ")";
    if (l > 0)
      std::cout << ", knee prices " << row_named(level, "stiffness knee_angle_r").price << " / "
                << row_named(level, "stiffness knee_angle_l").price << " per Nm/rad";
    std::cout << "\n";
  }
  for (double k : {300.0, 800.0}) {
    const LevelSolution& level = levels[std::size_t((k - 150) / 50) + 1];
    const double price = row_named(level, "stiffness knee_angle_r").price + row_named(level, "stiffness knee_angle_l").price;
    const OptimisationSettings s;
    const LevelSolution up = optimise_level(stance_muscles(), stance().posture, StiffnessTarget{knees(), k + 0.5}, s);
    const LevelSolution down = optimise_level(stance_muscles(), stance().posture, StiffnessTarget{knees(), k - 0.5}, s);
    ASSERT_TRUE(up.converged && down.converged);
    const double slope = up.objective - down.objective;
    std::cout << "k" << k << ": price of both knee rows " << price << ", objective slope " << slope << "\n";
    EXPECT_GT(price, 0.0);
    EXPECT_NEAR(price, slope, 1e-4 * std::abs(slope));
  }
}

// Where a kink is, the tendon carries exactly the toe region's end force
// (0.33 F_max; to 1e-9 relative, the fibre equilibrium's accuracy).
TEST(StaticOptimizationConvergence, KinksSitAtTheToeEndOrTheOptimalFibreLength) {
  const model::Model& m = stance_muscles();
  StaticProblem p;
  for (std::size_t i = 0; i < m.muscles.size(); ++i)
    p.muscles.push_back({m.muscles[i].name, &m.muscles[i].thelen, stance().posture.path_length_m[i], true,
                         m.muscles[i].thelen.minimum_activation, 1.0, 0.0});
  int toe_ends = 0, optimal_lengths = 0;
  for (std::size_t i = 0; i < p.muscles.size(); ++i)
    for (double a : kink_activations(p, i)) {
      const stiffness::QuasiStaticState q = stiffness::quasi_static_state(m.muscles[i].thelen, a, p.muscles[i].path_length_m,
                                                                          stiffness::TendonMode::Compliant);
      const double force = q.state.tendon_force_N / m.muscles[i].thelen.max_isometric_force;
      const bool toe = std::abs(force - 0.33) <= 1e-9;
      const bool optimal = std::abs(q.state.norm_fiber_length - 1.0) <= 1e-9;
      EXPECT_TRUE(toe || optimal) << m.muscles[i].name << " at " << a << ": force " << force << ", fibre "
                                  << q.state.norm_fiber_length;
      toe_ends += toe;
      optimal_lengths += optimal;
    }
  std::cout << toe_ends << " toe ends, " << optimal_lengths << " optimal fibre lengths in [a_min, 1]\n";
  EXPECT_GT(toe_ends, 10);
  StaticProblem rigid = p;
  rigid.tendon = stiffness::TendonMode::Rigid;
  for (std::size_t i = 0; i < p.muscles.size(); ++i) EXPECT_TRUE(kink_activations(rigid, i).empty());
}

}  // namespace
}  // namespace stancesweep::optimize
