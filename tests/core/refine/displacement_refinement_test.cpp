// The refinement of the displacement axis against the dry physics' closed-form
// S(D) (core/study/dry_profile.h), whose margins and integral are known exactly.
#include "core/refine/displacement_refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/study/dry_profile.h"

namespace stancesweep::refine {
namespace {

namespace profile = study::dry_profile;
constexpr double kEnd_s = 2.0;

Sample sample_at(double d) {
  profile::Fall f = profile::outcome(d, kEnd_s);
  double s = !f.fell ? 1.0 : f.time_to_fall_s <= 0 ? 0.0 : 1.0 - std::exp(-f.time_to_fall_s * f.time_to_fall_s);
  return {d, s, f.time_to_fall_s, f.fell};
}

std::vector<double> grid(double from, double to, double step) {
  std::vector<double> g;
  for (int i = 0; from + i * step <= to + 1e-12; ++i) g.push_back(std::round((from + i * step) * 1e9) / 1e9);
  return g;
}

struct Refined {
  std::vector<Sample> samples;
  int rounds = 0;
  std::size_t added = 0;
};

// Rounds of next_displacements until it proposes nothing, as a sweep runs them, on the profile
// `law` (the dry physics' closed form unless given).
Refined refine_from(const std::vector<double>& displacements, const Tolerances& t, Sample (*law)(double) = sample_at) {
  Refined r;
  std::vector<double> tried = displacements;
  for (double d : displacements) r.samples.push_back(law(d));
  for (std::vector<double> next; !(next = next_displacements(r.samples, tried, t)).empty(); ++r.rounds) {
    for (double d : next) {
      r.samples.push_back(law(d));
      tried.push_back(d);
    }
    r.added += next.size();
    if (r.rounds > 40) break;  // far more rounds than 16 halvings of a 0.05 m grid step need: a runaway
  }
  return r;
}

void expect_margin(const Margin& m, double exact, double tolerance, bool value_is_lower) {
  EXPECT_LE(m.lower_m, exact);
  EXPECT_GE(m.upper_m, exact);
  EXPECT_LE(m.width_m(), tolerance);
  EXPECT_EQ(m.value_m, value_is_lower ? m.lower_m : m.upper_m);
  EXPECT_NEAR(m.value_m, exact, tolerance);
}

class RefinementOnGrid : public ::testing::TestWithParam<std::vector<double>> {};

TEST_P(RefinementOnGrid, MarginsAndOverallStabilityMatchTheClosedForm) {
  Tolerances t;  // 1 mm margins, 1e-4 m overall stability
  const std::vector<double>& g = GetParam();
  Refined r = refine_from(g, t);
  Assessment a = assess(r.samples);
  EXPECT_TRUE(converged(a, t));
  EXPECT_LE(r.rounds, 20);
  expect_margin(a.forward.standing, profile::kForward.standing_margin_m, t.margin_m, true);
  expect_margin(a.backward.standing, profile::kBackward.standing_margin_m, t.margin_m, true);
  expect_margin(a.forward.fall, profile::kForward.fall_margin_m, t.margin_m, false);
  expect_margin(a.backward.fall, profile::kBackward.fall_margin_m, t.margin_m, false);
  // The tolerance the refinement promises; the estimate is below it and the true error too.
  double exact = profile::exact_overall(g.front(), g.back(), kEnd_s);
  EXPECT_LE(a.error_estimate_m, t.os_m);
  EXPECT_NEAR(a.overall_m, exact, t.os_m);
  // Per direction: 6 halvings bracket the standing margin to 1 mm from a 0.05 m step (a couple
  // more where the escape law misreads the jump of T there); the fall margin's bracket holds a
  // jump of S of 0.76 (forward), whose trapezoid error w |dS| / 2 needs 8 halvings to fit 1e-4 m;
  // the curved part between the margins a few points more.
  EXPECT_LE(r.added, 2u * 27u);
  RecordProperty("added_simulations", static_cast<int>(r.added));
  RecordProperty("rounds", r.rounds);
  // Every new displacement sits on the lattice.
  for (const Sample& s : r.samples) EXPECT_NEAR(s.displacement_m / kLattice_m, std::round(s.displacement_m / kLattice_m), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Grids, RefinementOnGrid,
                         ::testing::Values(grid(-0.5, 0.5, 0.05), grid(-0.2, 0.2, 0.05), grid(-0.2, 0.2, 0.01), grid(-0.3, 0.45, 0.15)));

// Where T(D) is continuous through zero at the fall-during-move margin (the model falls just after
// the move below it, just before the move's end above it), the secant on T places two points
// 0.9 mm apart around the crossing: the margin is bracketed with 2 simulations, not the 6 halvings
// of a 0.05 m step. T here is linear, so the secant is exact (tolerance: the bracket, 1 mm).
TEST(Refinement, AContinuousTimeToFallIsBracketedBySecant) {
  constexpr double kStands_m = 0.0301, kCrossing_m = 0.155;
  auto smooth = [&](double d) {
    double x = std::abs(d);
    if (x <= kStands_m) return Sample{d, 1.0, kEnd_s, false};
    double time_s = 1.5 * (kCrossing_m - x) / (kCrossing_m - kStands_m);
    return Sample{d, time_s <= 0 ? 0.0 : 1.0 - std::exp(-time_s * time_s), time_s, true};
  };
  Tolerances t{1e-3, 1.0};  // the overall-stability tolerance out of the way: margins alone
  std::vector<double> tried = grid(-0.5, 0.5, 0.05);
  std::vector<Sample> samples;
  for (double d : tried) samples.push_back(smooth(d));
  std::size_t added = 0;
  for (std::vector<double> next; !(next = next_displacements(samples, tried, t)).empty();)
    for (double d : next) {
      samples.push_back(smooth(d));
      tried.push_back(d);
      ++added;
      ASSERT_LT(added, 100u) << "a runaway";
    }
  Assessment a = assess(samples);
  for (const DirectionMargins* m : {&a.forward, &a.backward}) {
    expect_margin(m->standing, kStands_m, t.margin_m, true);
    expect_margin(m->fall, kCrossing_m, t.margin_m, false);
  }
  // Per direction: 2 for the fall margin. The standing margin costs 8 here against 6 halvings of
  // [0, 0.05]: T jumps from t_end to 1.5 s there, which the escape law (made for the slow falls of
  // a real model, below) misreads once before halving takes over.
  EXPECT_LE(added, 2u * (8u + 2u));
}

// A profile shaped like gait2354's (hill base level, thesis protocol, docs/performance.md): above
// a standing margin of a fraction of a millimetre the model falls ever later as D approaches it,
// T = 1.278 s - 0.26 s ln(|D| / 2.5 mm) - 2 s/m (|D| - 2.5 mm), and T crosses zero continuously near
// 0.126 m. The escape law places the standing margin's points, the secant the fall margin's: both
// brackets close with at most 3 simulations each per direction, against 6 halvings each.
Sample escape_law(double d) {
  double x = std::abs(d);
  double time_s = x > 0 ? 1.278 - 0.26 * std::log(x / 0.0025) - 2.0 * (x - 0.0025) : INFINITY;
  if (time_s >= kEnd_s) return {d, 1.0, kEnd_s, false};
  return {d, time_s <= 0 ? 0.0 : 1.0 - std::exp(-time_s * time_s), time_s, true};
}

TEST(Refinement, AnEscapeLawStandingMarginAndAContinuousFallAreBracketedInFewSimulations) {
  Tolerances t{1e-3, 1.0};  // margins alone
  Refined r = refine_from(grid(-0.5, 0.5, 0.05), t, escape_law);
  std::size_t added = r.added;
  Assessment a = assess(r.samples);
  const double standing_m = 0.0025 * std::exp(-(kEnd_s - 1.278) / 0.26);  // where T = t_end, neglecting the linear term (< 1e-6 m)
  for (const DirectionMargins* m : {&a.forward, &a.backward}) {
    EXPECT_LE(m->standing.width_m(), t.margin_m);
    EXPECT_NEAR(m->standing.value_m, standing_m, t.margin_m);
    EXPECT_LE(m->fall.width_m(), t.margin_m);
    EXPECT_EQ(escape_law(m->fall.upper_m).time_to_fall_s <= 0, true);
    EXPECT_GT(escape_law(m->fall.lower_m).time_to_fall_s, 0);
  }
  EXPECT_LE(added, 2u * (3u + 3u));
  RecordProperty("added_simulations", static_cast<int>(added));
}

// The same gait2354-shaped profile with the default tolerances: between the standing margin and
// about 0.1 m, S follows T's logarithm of |D|, a corner at D = 0 that the trapezoid rule in D
// resolves only with points every few millimetres. With T interpolated by a cubic in ln |D|, the
// refined overall stability reaches 1e-4 m (the tolerance it promises) of the exact integral (a
// midpoint sum of 2,000,000 cells: its own error is below 1e-8 m) with few simulations.
TEST(Refinement, AnEscapeLawOverallStabilityConvergesInFewSimulations) {
  Tolerances t;  // 1 mm margins, 1e-4 m overall stability
  Refined r = refine_from(grid(-0.5, 0.5, 0.05), t, escape_law);
  std::size_t added = r.added;
  Assessment a = assess(r.samples);
  EXPECT_TRUE(converged(a, t));
  constexpr int kCells = 2'000'000;
  double exact = 0.0;
  for (int i = 0; i < kCells; ++i) exact += escape_law(-0.5 + (i + 0.5) / kCells).stability_index / kCells;
  EXPECT_NEAR(a.overall_m, exact, t.os_m);
  EXPECT_LE(a.error_estimate_m, t.os_m);
  // 21 here (margins about 3 per direction, the rest for the area); T linear in ln |D| needed 31,
  // the trapezoid in D 67.
  EXPECT_LE(added, 2u * 12u);
  RecordProperty("added_simulations", static_cast<int>(added));
}

TEST(Refinement, TighterTolerancesGiveTighterResults) {
  Tolerances t{1e-4, 1e-5};
  std::vector<double> g = grid(-0.5, 0.5, 0.05);
  Assessment a = assess(refine_from(g, t).samples);
  expect_margin(a.forward.standing, profile::kForward.standing_margin_m, t.margin_m, true);
  expect_margin(a.backward.fall, profile::kBackward.fall_margin_m, t.margin_m, false);
  EXPECT_NEAR(a.overall_m, profile::exact_overall(-0.5, 0.5, kEnd_s), t.os_m);
}

TEST(Refinement, ProposalsDependOnTheSamplesNotTheirOrder) {
  Tolerances t;
  std::vector<double> g = grid(-0.5, 0.5, 0.05);
  Refined r = refine_from(g, t);
  std::vector<Sample> part(r.samples.begin(), r.samples.begin() + static_cast<long>(g.size()) + 5);
  std::vector<double> tried;
  for (const Sample& s : part) tried.push_back(s.displacement_m);
  std::vector<double> first = next_displacements(part, tried, t);
  std::mt19937 shuffle(7);
  std::shuffle(part.begin(), part.end(), shuffle);
  std::shuffle(tried.begin(), tried.end(), shuffle);
  EXPECT_EQ(next_displacements(part, tried, t), first);
  EXPECT_TRUE(std::is_sorted(first.begin(), first.end()));
}

TEST(Refinement, FailedDisplacementsAreNotProposedAgain) {
  Tolerances t;
  std::vector<double> g = grid(-0.2, 0.2, 0.05);
  std::vector<Sample> samples;
  for (double d : g) samples.push_back(sample_at(d));
  std::vector<double> first = next_displacements(samples, g, t);
  ASSERT_FALSE(first.empty());
  std::vector<double> tried = g;
  tried.push_back(first.front());  // simulated, but failed: no sample
  std::vector<double> again = next_displacements(samples, tried, t);
  EXPECT_EQ(std::count(again.begin(), again.end(), first.front()), 0);
  EXPECT_EQ(again.size(), first.size() - 1);
}

TEST(Refinement, AGridThatAlwaysStandsHasNothingToRefine) {
  std::vector<Sample> samples;
  for (double d : grid(-0.04, 0.04, 0.02)) samples.push_back(sample_at(d));
  Assessment a = assess(samples);
  EXPECT_DOUBLE_EQ(a.forward.standing.value_m, 0.04);
  EXPECT_TRUE(std::isinf(a.forward.standing.upper_m));
  EXPECT_TRUE(std::isnan(a.forward.fall.value_m));
  EXPECT_DOUBLE_EQ(a.overall_m, 0.08);
  EXPECT_EQ(a.error_estimate_m, 0.0);
  EXPECT_TRUE(converged(a, {}));
  EXPECT_TRUE(next_displacements(samples, {}, {}).empty());
}

TEST(Refinement, NoStandingSampleNextToZeroLeavesTheStandingMarginUnknown) {
  std::vector<Sample> samples{sample_at(0.15), sample_at(0.2)};
  Assessment a = assess(samples);
  EXPECT_TRUE(std::isnan(a.forward.standing.value_m));
  EXPECT_DOUBLE_EQ(a.forward.fall.value_m, 0.15);
  EXPECT_TRUE(std::isnan(a.forward.fall.lower_m));  // nothing sampled below it
  EXPECT_TRUE(std::isnan(a.backward.fall.value_m));
}

TEST(Refinement, BadSamplesAreRefused) {
  std::vector<Sample> twice{sample_at(0.1), sample_at(0.1)};
  EXPECT_THROW(assess(twice), std::invalid_argument);
  std::vector<Sample> infinite{sample_at(0.1), {INFINITY, 1.0, 2.0, false}};
  EXPECT_THROW(assess(infinite), std::invalid_argument);
  EXPECT_TRUE(std::isnan(assess({}).overall_m));
}

TEST(Refinement, TheLatticeRoundsToMicrometres) {
  EXPECT_DOUBLE_EQ(on_lattice(0.0987654321), 0.098765);
  EXPECT_DOUBLE_EQ(on_lattice(-0.0000004), 0.0);
}

}  // namespace
}  // namespace stancesweep::refine
