// Sweeps with [perturbation] refine on the dry physics' closed-form S(D)
// (STANCESWEEP_DRY_PROFILE=margins, core/study/dry_profile.h): the stored margins
// and refined overall stability equal the exact values within the tolerances;
// thread count, kill -9 + resume and extension leave the tables as one run's.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/common/input_error.h"
#include "core/refine/displacement_refinement.h"
#include "results/overall.h"
#include "results/store.h"
#include "core/study/dry_profile.h"
#include "runner/spec/spec_reader.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

namespace profile = study::dry_profile;
const DryStudy kStudy{{300, 600}, {-0.2, -0.15, -0.1, -0.05, 0.0, 0.05, 0.1, 0.15, 0.2}, "[output]\ntrajectories = true\n"};
constexpr double kMarginTolerance_m = 1e-3, kOsTolerance_m = 1e-4;  // the defaults refine = true takes

struct Sweep {
  std::string dir, spec, store;
};

Sweep make_sweep(const std::string& name, const DryStudy& study = kStudy) {
  Sweep s{temp_dir(name), "", ""};
  s.spec = write_dry_spec(s.dir, "study.toml", study);
  s.store = s.dir + "/store.h5";
  return s;
}

CommandResult run(const Sweep& s, const std::string& extra = "--set perturbation.refine=true") {
  return run_stancesweep(fmt::format("run '{}' -o '{}' --dry-physics {}", s.spec, s.store, extra));
}

results::Store read(const std::string& store) { return results::Store::open(store, results::Store::Access::ReadOnly); }

std::string tables_of(const std::string& store) {
  results::Store s = read(store);
  return result_csv(s, "tasks") + result_csv(s, "overall");
}

// The dry physics' stand-in fall modes (docs/running.md) reach the store for
// grid and refinement tasks alike: standing within the standing margin, "ankle"
// after the move, "ankle-hip" during it, by the heel when D > 0 and the toe otherwise.
TEST(RefinedSweep, FallModesOfTheDryPhysicsAreStoredForEveryTask) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}});
  Sweep s = make_sweep("refine-fall-modes");
  CommandResult r = run(s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  results::Store store = read(s.store);
  std::size_t modes_seen[3] = {0, 0, 0};
  for (const results::TaskRecord& t : store.tasks()) {
    const double d = t.definition.displacement_m;
    SCOPED_TRACE(fmt::format("{} at {} m", t.definition.config_id, d));
    const profile::Fall f = profile::outcome(d, 2.0);
    const results::TaskResult& m = t.result;
    if (!f.fell) {
      EXPECT_EQ(m.fall_mode, "standing");
      EXPECT_EQ(m.fall_side, "");
      EXPECT_TRUE(std::isnan(m.fall_platform_m));
      ++modes_seen[0];
      continue;
    }
    EXPECT_EQ(m.fall_mode, f.time_to_fall_s <= 0 ? "ankle-hip" : "ankle");
    EXPECT_EQ(m.fall_side, d > 0 ? "heel" : "toe");
    EXPECT_EQ(m.fall_platform_m, d);
    ++modes_seen[f.time_to_fall_s <= 0 ? 2 : 1];
    // No body: no per-coordinate values, NaN in every coordinate of the store.
    ASSERT_FALSE(m.coordinate_excursion.empty());
    for (double x : m.coordinate_excursion) EXPECT_TRUE(std::isnan(x));
  }
  for (std::size_t seen : modes_seen) EXPECT_GT(seen, 0u);
}

TEST(RefinedSweep, MarginsAndRefinedOverallStabilityMatchTheClosedForm) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}});
  Sweep s = make_sweep("refine-closed-form");
  CommandResult r = run(s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  results::Store store = read(s.store);
  double exact = profile::exact_overall(-0.2, 0.2, 2.0);
  std::vector<double> grid_s;
  for (double d : kStudy.displacements_m) {
    profile::Fall f = profile::outcome(d, 2.0);
    grid_s.push_back(!f.fell ? 1.0 : f.time_to_fall_s <= 0 ? 0.0 : 1.0 - std::exp(-f.time_to_fall_s * f.time_to_fall_s));
  }
  results::OverallStability grid = results::overall_stability(kStudy.displacements_m, grid_s);
  std::size_t nonzero = 0;
  for (double x : grid_s) nonzero += x > 0 ? 1 : 0;
  ASSERT_EQ(store.overall().size(), 6u);
  for (const results::OverallRecord& o : store.overall()) {
    SCOPED_TRACE(o.config_id);
    // Each margin is a sampled end of a bracket at most the tolerance wide around the exact one.
    EXPECT_NEAR(o.margins.standing_forward_m, profile::kForward.standing_margin_m, kMarginTolerance_m);
    EXPECT_LE(o.margins.standing_forward_m, profile::kForward.standing_margin_m);
    EXPECT_NEAR(o.margins.standing_backward_m, profile::kBackward.standing_margin_m, kMarginTolerance_m);
    EXPECT_NEAR(o.margins.fall_forward_m, profile::kForward.fall_margin_m, kMarginTolerance_m);
    EXPECT_GE(o.margins.fall_forward_m, profile::kForward.fall_margin_m);
    EXPECT_NEAR(o.margins.fall_backward_m, profile::kBackward.fall_margin_m, kMarginTolerance_m);
    // The brackets' other ends: the exact margin lies inside, within the tolerance of both ends.
    EXPECT_GE(o.margins.standing_forward_upper_m, profile::kForward.standing_margin_m);
    EXPECT_LE(o.margins.standing_forward_upper_m - o.margins.standing_forward_m, kMarginTolerance_m);
    EXPECT_GE(o.margins.standing_backward_upper_m, profile::kBackward.standing_margin_m);
    EXPECT_LE(o.margins.standing_backward_upper_m - o.margins.standing_backward_m, kMarginTolerance_m);
    EXPECT_LE(o.margins.fall_forward_lower_m, profile::kForward.fall_margin_m);
    EXPECT_LE(o.margins.fall_forward_m - o.margins.fall_forward_lower_m, kMarginTolerance_m);
    EXPECT_LE(o.margins.fall_backward_lower_m, profile::kBackward.fall_margin_m);
    EXPECT_LE(o.margins.fall_backward_m - o.margins.fall_backward_lower_m, kMarginTolerance_m);
    EXPECT_NEAR(o.refined_m, exact, kOsTolerance_m);
    EXPECT_LE(o.refined_error_m, kOsTolerance_m);
    EXPECT_GE(o.refined_error_m, 0.0);
    // The grid OS is the trapezoid over the user's grid alone, bit for bit.
    EXPECT_EQ(o.stability.area_m, grid.area_m);
    EXPECT_EQ(o.nonzero_grid_points, static_cast<std::int64_t>(nonzero));
    EXPECT_GT(o.refinement_simulations, 0);
  }
  std::size_t refined = 0;
  for (const results::TaskRecord& t : store.tasks()) refined += t.definition.refined ? 1 : 0;
  EXPECT_EQ(store.tasks().size(), 6 * kStudy.displacements_m.size() + refined);
  EXPECT_EQ(static_cast<std::int64_t>(refined), 6 * store.overall().front().refinement_simulations);
  EXPECT_EQ(store.task_counts().done, store.task_counts().total);
  EXPECT_TRUE(store.health_problems().empty());
}

TEST(RefinedSweep, WithoutRefinementTheGridResultsAreUnchanged) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}});
  Sweep on = make_sweep("refine-on"), off = make_sweep("refine-off");
  ASSERT_EQ(run(on).exit_code, 0);
  ASSERT_EQ(run(off, "").exit_code, 0);
  results::Store a = read(on.store), b = read(off.store);
  for (std::size_t i = 0; i < a.overall().size(); ++i) {
    EXPECT_EQ(a.overall()[i].stability.area_m, b.overall()[i].stability.area_m);
    EXPECT_EQ(a.overall()[i].stability.forward_m, b.overall()[i].stability.forward_m);
    EXPECT_EQ(b.overall()[i].refinement_simulations, 0);
    // Off, the refined value is the refinement's rule over the grid alone (bit for bit) and the
    // margins are those the grid brackets.
    std::vector<refine::Sample> grid;
    for (const results::TaskRecord& t : b.tasks())
      if (t.definition.config_id == b.overall()[i].config_id)
        grid.push_back({t.definition.displacement_m, t.result.stability_index, t.result.time_to_fall_s, t.result.fell});
    EXPECT_EQ(b.overall()[i].refined_m, refine::assess(grid).overall_m);
    EXPECT_DOUBLE_EQ(b.overall()[i].margins.standing_forward_m, 0.05);
  }
}

TEST(RefinedSweep, OneAndTwoThreadsStoreEqualTables) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}, {"STANCESWEEP_DRY_TASK_COST_US", "300"}});
  Sweep one = make_sweep("refine-threads-1"), two = make_sweep("refine-threads-2");
  ASSERT_EQ(run(one, "--set perturbation.refine=true --threads 1").exit_code, 0);
  ASSERT_EQ(run(two, "--set perturbation.refine=true --threads 2").exit_code, 0);
  EXPECT_EQ(tables_of(one.store), tables_of(two.store));
}

TEST(RefinedSweep, KilledAndResumedSweepsStoreTheUninterruptedTables) {
  Sweep reference = make_sweep("refine-kill-reference");
  {
    ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}});
    ASSERT_EQ(run(reference).exit_code, 0);
  }
  // Kills in the grid round, in the refinement rounds (before, during and after an extension).
  for (int kill_after_ms : {150, 600, 1200, 2000}) {
    SCOPED_TRACE(kill_after_ms);
    Sweep s = make_sweep(fmt::format("refine-kill-{}", kill_after_ms));
    {
      ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}, {"STANCESWEEP_DRY_TASK_COST_US", "20000"}});
      Background process = start_stancesweep(
          {"run", s.spec, "-o", s.store, "--dry-physics", "--threads", "2", "--set", "perturbation.refine=true"}, s.dir);
      ASSERT_TRUE(eventually([&] { return std::filesystem::exists(s.store); }, 30.0));
      std::this_thread::sleep_for(std::chrono::milliseconds(kill_after_ms));
      ::kill(process.pid, SIGKILL);
      wait_for_exit(process);
    }
    ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}});
    CommandResult resumed = run_stancesweep(fmt::format("resume '{}' --dry-physics", s.store));
    EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_EQ(tables_of(s.store), tables_of(reference.store));
  }
}

TEST(RefinedSweep, ExtendingTheGridKeepsTheRefinementAndMeetsTheTolerances) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_PROFILE", "margins"}});
  DryStudy narrow = kStudy;
  narrow.displacements_m = {-0.2, -0.1, 0.0, 0.1, 0.2};
  Sweep s = make_sweep("refine-extend", narrow);
  ASSERT_EQ(run(s).exit_code, 0);
  std::string wider = write_dry_spec(s.dir, "wider.toml", kStudy);
  CommandResult r = run_stancesweep(fmt::format("resume '{}' --dry-physics --spec '{}'", s.store, wider));
  // The extension's specification has refine off unless it says so: the stored study's setting must stay.
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("perturbation.refine"), std::string::npos) << r.err;
  std::string wider_refined = s.dir + "/wider-refined.toml";
  {
    std::string text = read_text(wider);
    std::size_t at = text.find("[perturbation]\n") + std::string("[perturbation]\n").size();
    text.insert(at, "refine = true\n");
    std::ofstream(wider_refined) << text;
  }
  r = run_stancesweep(fmt::format("resume '{}' --dry-physics --spec '{}'", s.store, wider_refined));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  results::Store store = read(s.store);
  for (const results::OverallRecord& o : store.overall()) {
    EXPECT_NEAR(o.margins.fall_forward_m, profile::kForward.fall_margin_m, kMarginTolerance_m);
    EXPECT_NEAR(o.refined_m, profile::exact_overall(-0.2, 0.2, 2.0), kOsTolerance_m);
  }
}

TEST(RefinedSweep, ShardsAndMpiRefuseRefinement) {
  Sweep s = make_sweep("refine-shard");
  CommandResult r = run(s, "--set perturbation.refine=true --shard 0/2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("perturbation.refine"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(s.store));
}

TEST(RefineSetting, TrueOrATableOfTolerances) {
  std::string model = source_path("models/gait2354.osim");
  auto spec_with = [&](const std::string& refine) {
    return spec::read_spec_text(fmt::format("[model]\nfile = \"{}\"\n[coactivation]\nlevels_Nm_per_rad = [300]\n[perturbation]\n"
                                            "displacements_m = [0.0, 0.1]\n{}\n",
                                            model, refine),
                                "study.toml");
  };
  EXPECT_FALSE(spec_with("").perturbation.refine.enabled);
  spec::RefineSettings on = spec_with("refine = true").perturbation.refine;
  EXPECT_TRUE(on.enabled);
  EXPECT_EQ(on.margin_tolerance_m, 1e-3);
  EXPECT_EQ(on.os_tolerance_m, 1e-4);
  spec::RefineSettings table = spec_with("refine = {margin_tolerance_m = 0.002, os_tolerance_m = 5e-5}").perturbation.refine;
  EXPECT_TRUE(table.enabled);
  EXPECT_EQ(table.margin_tolerance_m, 0.002);
  EXPECT_EQ(table.os_tolerance_m, 5e-5);
  // Off, the canonical form has no refine key, so studies from before it keep their SHA-256.
  EXPECT_EQ(spec_with("refine = false").effective_toml.find("margin_tolerance_m"), std::string::npos);
  EXPECT_NE(spec_with("refine = true").effective_toml.find("margin_tolerance_m"), std::string::npos);
  for (const char* bad : {"refine = 3", "refine = {margin_tolerance_m = 0}", "refine = {os_tolerance_m = -1}", "refine = {bogus = 1}"}) {
    SCOPED_TRACE(bad);
    try {
      spec_with(bad);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("perturbation.refine"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace stancesweep::test
