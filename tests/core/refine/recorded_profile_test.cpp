// The refinement rule on real physics: replayed on recorded S(D) profiles of
// gait2354 (tests/data/gait2354_refinement_profiles.csv: the thesis protocol's
// base and k900 levels of both muscle models, every millimetre of |D| <= 0.14 m
// plus the grid and the points a refinement asked for when it was recorded; how
// it was made is in docs/performance.md, "Refinement of the displacement axis"),
// the refined overall stability lies within the tolerance it promises of the
// profile's integral, and both margins of both directions are bracketed to 1 mm.
// Also the profile itself: its answers, its integral and its reader's errors.
#include "core/refine/recorded_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/simulate/stability.h"
#include "tests/support/test_paths.h"

namespace stancesweep::refine {
namespace {

std::map<std::string, RecordedProfile> gait2354_profiles() {
  const std::string file = test::source_path("tests/data/gait2354_refinement_profiles.csv");
  std::ifstream in(file);
  return read_recorded_profiles(in, file);
}

std::vector<double> thesis_grid() {
  std::vector<double> g;
  for (int k = -10; k <= 10; ++k) g.push_back(on_lattice(0.05 * k));
  return g;
}

TEST(RecordedProfile, Gait2354RefinedOverallStabilityIsWithinItsToleranceOfTheProfile) {
  std::map<std::string, RecordedProfile> profiles = gait2354_profiles();
  ASSERT_EQ(profiles.size(), 4u);
  const Tolerances t;  // 1 mm margins, 1e-4 m overall stability
  std::size_t added = 0;
  for (const auto& [config, profile] : profiles) {
    SCOPED_TRACE(config);
    Replay r = replay(profile, thesis_grid(), t);
    const Assessment& a = r.assessment;
    EXPECT_TRUE(converged(a, t));
    EXPECT_LT(r.rounds, 100);
    // The promise: the estimate within the tolerance, and the true error too. The profile's own
    // integral carries the interpolation between recorded millimetres (T linear in D): next to
    // the refined points it is exact, elsewhere its error is of order w^2 |T''| max|S'| / 12 per
    // millimetre, below 1e-6 m over the whole range.
    EXPECT_LE(a.error_estimate_m, t.os_m);
    EXPECT_NEAR(a.overall_m, profile.overall(-0.5, 0.5), t.os_m);
    for (const DirectionMargins* m : {&a.forward, &a.backward}) {
      EXPECT_LE(m->standing.width_m(), t.margin_m);
      EXPECT_LE(m->fall.width_m(), t.margin_m);
    }
    // The brackets' ends have the outcomes that define them (a sampled |D| that stands and the
    // first beyond it that falls; the first |D| that falls during the move and the one before).
    for (double sign : {1.0, -1.0}) {
      const DirectionMargins& m = sign > 0 ? a.forward : a.backward;
      EXPECT_EQ(outcome_of(profile.at(sign * m.standing.lower_m).sample), Outcome::Stands);
      EXPECT_NE(outcome_of(profile.at(sign * m.standing.upper_m).sample), Outcome::Stands);
      EXPECT_EQ(outcome_of(profile.at(sign * m.fall.upper_m).sample), Outcome::FallsDuringMove);
      EXPECT_NE(outcome_of(profile.at(sign * m.fall.lower_m).sample), Outcome::FallsDuringMove);
    }
    added += r.added;
    RecordProperty(config + "_added", static_cast<int>(r.added));
  }
  // What the rule costs on these four (docs/performance.md: 181; 215 with T linear in D or ln |D|,
  // which recorded the refinement points of the profile); a rule that asks for more is a
  // regression to look at.
  EXPECT_LE(added, 200u);
}

RecordedTask task(double d, double time_s, bool fell, double wall_s = 1.0) {
  double s = fell ? simulate::stability_index(time_s) : 1.0;
  return {{d, s, time_s, fell}, wall_s};
}

TEST(RecordedProfile, AnswersInterpolateBetweenFallsAndSwitchHalfwayBetweenOutcomes) {
  // Stands at 0, falls after the move at 0.1 (T = 1 s) and 0.2 (T = 0.5 s), during it at 0.3.
  RecordedProfile p({task(0.3, -0.01, true, 0.5), task(0.0, 2.0, false, 2.0), task(0.2, 0.5, true), task(0.1, 1.0, true)});
  EXPECT_DOUBLE_EQ(p.at(0.1).sample.time_to_fall_s, 1.0);
  EXPECT_DOUBLE_EQ(p.at(0.15).sample.time_to_fall_s, 0.75);
  EXPECT_DOUBLE_EQ(p.at(0.15).sample.stability_index, simulate::stability_index(0.75));
  EXPECT_DOUBLE_EQ(p.at(0.15).wall_time_s, 1.0);
  EXPECT_FALSE(p.at(0.04).sample.fell);             // nearer the standing 0
  EXPECT_DOUBLE_EQ(p.at(0.06).sample.time_to_fall_s, 1.0);  // nearer the fall at 0.1
  EXPECT_EQ(outcome_of(p.at(0.26).sample), Outcome::FallsDuringMove);
  EXPECT_DOUBLE_EQ(p.at(0.26).wall_time_s, 0.7);
  EXPECT_THROW(p.at(0.31), std::out_of_range);
  // The integral: 0.05 of S = 1, then S(1 s) up to 0.1, the falls' integral of S(T(D)) with T
  // linear (by a 20,000-cell midpoint sum here, its error below 1e-10 m), S(0.5 s) up to 0.25.
  double falls = 0.0;
  for (int i = 0; i < 20000; ++i) falls += simulate::stability_index(1.0 - 0.5 * (i + 0.5) / 20000) * 0.1 / 20000;
  double expected = 0.05 + 0.05 * simulate::stability_index(1.0) + falls + 0.05 * simulate::stability_index(0.5);
  EXPECT_NEAR(p.overall(0.0, 0.3), expected, 1e-10);
  // Part of the range: from a point between two recorded ones.
  EXPECT_NEAR(p.overall(0.02, 0.06), 0.03 + 0.01 * simulate::stability_index(1.0), 1e-12);
}

TEST(RecordedProfile, TheReaderNamesTheLineAndWhatWasExpected) {
  auto read = [](const std::string& text) {
    std::istringstream in(text);
    return read_recorded_profiles(in, "p.csv");
  };
  auto message_of = [&](const std::string& text) {
    try {
      read(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string header = "config_id,displacement,status,time_to_fall,stability_index,fell,sim_wall_time\n";
  EXPECT_EQ(message_of("config_id,displacement\n"), "p.csv:1: no column time_to_fall in the header (expected the columns of `stancesweep query --table tasks --format csv`)");
  EXPECT_EQ(message_of(header + "a,0.1,done,x,0,true,1\n"), "p.csv:2: time_to_fall 'x' is not a number");
  EXPECT_EQ(message_of(header + "a,0.1,done,1,0.6,yes,1\n"), "p.csv:2: fell 'yes' is not true or false");
  EXPECT_EQ(message_of(header + "a,0.1,done\n"), "p.csv:2: expected 7 fields, found 3");
  EXPECT_EQ(message_of(header + "a,0.1,done,1,0.6,true,1\n"), "p.csv:2: configuration a has fewer than two done tasks");
  EXPECT_EQ(message_of(""), "p.csv:0: no header line");
  // Two queries one after another, a repeated displacement, a quoted id, a pending row.
  std::map<std::string, RecordedProfile> two =
      read(header + "\"a\",0,done,2,1,false,1\na,0.1,done,1,0.63,true,1\n" + header + "a,0.1,done,1,0.63,true,1\na,0.2,pending,0,0,false,0\n");
  ASSERT_EQ(two.size(), 1u);
  EXPECT_DOUBLE_EQ(two.at("a").to_m(), 0.1);
}

}  // namespace
}  // namespace stancesweep::refine
