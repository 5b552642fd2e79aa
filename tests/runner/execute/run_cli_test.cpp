// run, optimize, resume and simulate through the stancesweep binary, with the dry physics.
#include <gtest/gtest.h>

#include <cstdlib>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "results/store.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

struct CliSweep {
  std::string dir, spec, store;
};

CliSweep make_sweep(const std::string& name, const DryStudy& study = {}) {
  std::string dir = temp_dir(name);
  return {dir, write_dry_spec(dir, "study.toml", study), dir + "/store.h5"};
}

CommandResult run(const CliSweep& s, const std::string& extra = "") {
  return run_stancesweep("run '" + s.spec + "' -o '" + s.store + "' --dry-physics --threads 2 " + extra);
}

CommandResult resume(const CliSweep& s, const std::string& extra = "") {
  return run_stancesweep("resume '" + s.store + "' --dry-physics --threads 2 " + extra);
}

results::Store read(const std::string& store) { return results::Store::open(store, results::Store::Access::ReadOnly); }

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.front() == '{') lines.push_back(nlohmann::json::parse(line));
  return lines;
}

nlohmann::json summary_of(const CommandResult& r) {
  std::vector<nlohmann::json> lines = json_lines(r.err);
  EXPECT_FALSE(lines.empty()) << r.err;
  return lines.empty() ? nlohmann::json() : lines.back();
}

std::map<std::int64_t, std::int64_t> commit_counts(const std::string& store) {
  std::map<std::int64_t, std::int64_t> counts;
  for (const results::TaskRecord& t : read(store).tasks()) counts[t.definition.task_id] = t.state.commit_count;
  return counts;
}

struct Tables {
  std::string levels, tasks, overall;
  bool operator==(const Tables&) const = default;
};
Tables tables_of(const std::string& store) {
  results::Store s = read(store);
  return {result_csv(s, "levels"), result_csv(s, "tasks"), result_csv(s, "overall")};
}

TEST(RunCommand, CreatesTheStoreRunsEverythingAndReportsJsonProgress) {
  CliSweep s = make_sweep("cli-run");
  CommandResult r = run(s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  results::Store store = read(s.store);
  EXPECT_EQ(store.level_counts().done, 3u);
  EXPECT_EQ(store.task_counts().done, 30u);
  EXPECT_EQ(store.definition().provenance.spec_file, s.spec);
  // stderr holds only JSON lines, the last a summary.
  std::vector<nlohmann::json> lines = json_lines(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), static_cast<long>(lines.size()));
  nlohmann::json summary = lines.back();
  EXPECT_EQ(summary["event"], "summary");
  EXPECT_EQ(summary["outcome"], "finished");
  EXPECT_EQ(summary["tasks"]["done"], 30);
  EXPECT_EQ(summary["session_tasks"]["committed"], 30);
  EXPECT_TRUE(summary.contains("tasks_per_s"));
}

TEST(RunCommand, RefusesAnExistingStore) {
  CliSweep s = make_sweep("cli-existing");
  ASSERT_EQ(run(s).exit_code, 0);
  std::string before = read_text(s.store);
  CommandResult again = run(s);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("already exists"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("stancesweep resume"), std::string::npos) << again.err;
  EXPECT_EQ(read_text(s.store), before);
}

TEST(RunCommand, FailedTasksGiveExitCodeOneAndTheirErrors) {
  CliSweep s = make_sweep("cli-failures");
  ScopedEnvironment env({{"STANCESWEEP_DRY_FAIL_DISPLACEMENTS", "0.1"}, {"STANCESWEEP_DRY_FAIL_LEVELS", "k600"}});
  CommandResult r = run(s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  results::Store store = read(s.store);
  EXPECT_EQ(store.level_counts().failed, 1u);
  // k600's 10 tasks, and the 0.1 m tasks of the other 4 configurations.
  EXPECT_EQ(store.task_counts().failed, 14u);
  EXPECT_EQ(summary_of(r)["tasks"]["failed"], 14);
}

TEST(RunCommand, BadArgumentsAreExitCodeTwo) {
  CliSweep s = make_sweep("cli-bad-arguments");
  EXPECT_EQ(run(s, "--threads 0").exit_code, 2);
  EXPECT_EQ(run_stancesweep("run '" + s.dir + "/missing.toml' -o '" + s.store + "' --dry-physics").exit_code, 2);
  EXPECT_EQ(run(s, "--set simulation.t_end_s=-1").exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(s.store));
}

// A sweep long enough to interrupt: 56 tasks of 40 ms on 2 threads, about 1.1 s.
const DryStudy kLongerStudy{{300, 600, 900}, {-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3}, "[output]\ntrajectories = true\n"};

TEST(RunCommand, SigintStopsCleanlyWithExitCodeThreeAndResumeFinishes) {
  CliSweep reference = make_sweep("cli-sigint-reference", kLongerStudy);
  ASSERT_EQ(run(reference).exit_code, 0);
  CliSweep s = make_sweep("cli-sigint", kLongerStudy);
  {
    ScopedEnvironment env({{"STANCESWEEP_DRY_TASK_COST_US", "40000"}});
    Background process = start_stancesweep({"run", s.spec, "-o", s.store, "--dry-physics", "--threads", "2"}, s.dir);
    ASSERT_TRUE(eventually([&] { return std::filesystem::exists(s.store) && read(s.store).task_counts().done > 0; }, 30.0));
    ::kill(process.pid, SIGINT);
    EXPECT_EQ(wait_for_exit(process), 3);
    EXPECT_EQ(summary_of({3, "", read_text(process.err_file)})["outcome"], "interrupted");
  }
  {
    results::Store store = read(s.store);
    EXPECT_TRUE(store.health_problems().empty());
    EXPECT_GT(store.task_counts().done, 0u);
    EXPECT_GT(store.task_counts().pending, 0u);
  }
  CommandResult resumed = resume(s);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(tables_of(s.store), tables_of(reference.store));
  for (auto [id, count] : commit_counts(s.store)) EXPECT_EQ(count, 1) << id;
}

TEST(RunCommand, ASecondSignalEndsTheProcessAtOnce) {
  CliSweep s = make_sweep("cli-second-signal");
  ScopedEnvironment env({{"STANCESWEEP_DRY_LEVEL_COST_US", "5000000"}});
  Background process = start_stancesweep({"run", s.spec, "-o", s.store, "--dry-physics", "--threads", "2"}, s.dir);
  ASSERT_TRUE(eventually([&] { return std::filesystem::exists(s.store); }, 30.0));
  // The first signal waits for the optimisation in flight (5 s); the second does not.
  ::kill(process.pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto second = std::chrono::steady_clock::now();
  ::kill(process.pid, SIGINT);
  EXPECT_EQ(wait_for_exit(process), 3);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - second).count(), 2.0);
  EXPECT_TRUE(read(s.store).health_problems().empty());
}

TEST(ResumeCommand, RefusesAChangedSpecificationAndLeavesTheStoreAlone) {
  CliSweep s = make_sweep("cli-changed-spec");
  ASSERT_EQ(run_stancesweep("optimize '" + s.spec + "' -o '" + s.store + "' --dry-physics").exit_code, 0);
  std::string before = read_text(s.store);
  std::string changed = s.dir + "/changed.toml";
  write_text(changed, read_text(s.spec) + "[simulation]\nt_end_s = 3.0\n");
  CommandResult r = resume(s, "--spec '" + changed + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation.t_end_s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("may only add"), std::string::npos) << r.err;
  std::string fewer = write_dry_spec(s.dir, "fewer.toml", {{300, 600}, {-0.2, 0.0, 0.2}});
  CommandResult dropped = resume(s, "--spec '" + fewer + "'");
  EXPECT_EQ(dropped.exit_code, 2);
  EXPECT_NE(dropped.err.find("drops -0.1 m, 0.1 m"), std::string::npos) << dropped.err;
  EXPECT_EQ(read_text(s.store), before);
}

TEST(ResumeCommand, ExtendingWithDisplacementsRunsOnlyTheNewTasks) {
  CliSweep s = make_sweep("cli-extend");
  ASSERT_EQ(run(s).exit_code, 0);
  std::map<std::int64_t, std::int64_t> before = commit_counts(s.store);
  std::string old_tasks = result_csv(read(s.store), "tasks");
  DryStudy wider{{300, 600}, {-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3}};
  std::string extended = write_dry_spec(s.dir, "wider.toml", wider);
  CommandResult r = resume(s, "--spec '" + extended + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json summary = summary_of(r);
  EXPECT_EQ(summary["session_tasks"]["planned"], 12);  // 6 configurations x 2 new displacements
  EXPECT_EQ(summary["tasks"]["done"], 42);
  std::map<std::int64_t, std::int64_t> after = commit_counts(s.store);
  EXPECT_EQ(after.size(), 42u);
  for (auto [id, count] : before) EXPECT_EQ(after.at(id), 1) << id;
  results::Store store = read(s.store);
  EXPECT_EQ(store.definition().provenance.spec_file, extended);
  // The extended store holds what a fresh sweep of the wider study holds.
  CliSweep fresh = make_sweep("cli-extend-fresh", wider);
  ASSERT_EQ(run(fresh).exit_code, 0);
  EXPECT_EQ(tables_of(s.store), tables_of(fresh.store));
}

TEST(ResumeCommand, RetryFailedRerunsOnlyTheFailures) {
  CliSweep s = make_sweep("cli-retry");
  {
    ScopedEnvironment env({{"STANCESWEEP_DRY_FAIL_DISPLACEMENTS", "-0.2"}});
    ASSERT_EQ(run(s).exit_code, 1);
  }
  CommandResult plain = resume(s);
  EXPECT_EQ(plain.exit_code, 1);  // failures stay failed without --retry-failed
  EXPECT_EQ(summary_of(plain)["session_tasks"]["planned"], 0);
  CommandResult retried = resume(s, "--retry-failed");
  EXPECT_EQ(retried.exit_code, 0) << retried.err;
  EXPECT_EQ(summary_of(retried)["session_tasks"]["committed"], 6);
  results::Store store = read(s.store);
  EXPECT_EQ(store.task_counts().done, 30u);
  for (const results::TaskRecord& t : store.tasks()) EXPECT_EQ(t.state.commit_count, t.definition.displacement_m == -0.2 ? 2 : 1);
}

TEST(ResumeCommand, RefusesAStoreWhoseModelChanged) {
  std::string dir = temp_dir("cli-model-changed");
  std::filesystem::copy_file(source_path("models/gait2354.osim"), dir + "/leg.osim");
  write_text(dir + "/study.toml", "[model]\nfile = \"leg.osim\"\n[perturbation]\ndisplacements_m = [0.0, 0.1]\n");
  CliSweep s{dir, dir + "/study.toml", dir + "/store.h5"};
  ASSERT_EQ(run_stancesweep("optimize '" + s.spec + "' -o '" + s.store + "' --dry-physics").exit_code, 0);
  write_text(dir + "/leg.osim", read_text(dir + "/leg.osim") + "<!-- edited -->\n");
  CommandResult r = resume(s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("SHA-256"), std::string::npos) << r.err;
  EXPECT_EQ(read(s.store).task_counts().pending, 4u);
}

// A relative specification path was relative to the folder the sweep was started
// in; the store's absolute model path finds that folder again from anywhere.
TEST(ResumeCommand, ResumesAStoreOfARelativeSpecificationFromAnyFolder) {
  std::string dir = temp_dir("cli-relative");
  std::filesystem::create_directories(dir + "/study/models");
  std::filesystem::copy_file(source_path("models/gait2354.osim"), dir + "/study/models/leg.osim");
  write_text(dir + "/study/sweep.toml", "[model]\nfile = \"models/leg.osim\"\n[perturbation]\ndisplacements_m = [0.0]\n");
  auto in_folder = [&](const std::string& folder, const std::string& args) {
    return std::system(("cd '" + folder + "' && '" + STANCESWEEP_EXECUTABLE + "' " + args + " 2>/dev/null >/dev/null").c_str());
  };
  ASSERT_EQ(in_folder(dir, "optimize study/sweep.toml -o store.h5 --dry-physics"), 0);
  std::filesystem::create_directories(dir + "/elsewhere");
  EXPECT_EQ(in_folder(dir + "/elsewhere", "resume ../store.h5 --dry-physics"), 0);
  EXPECT_EQ(read(dir + "/store.h5").task_counts().done, 2u);
  EXPECT_EQ(in_folder(dir, "resume store.h5 --dry-physics"), 0) << "from the starting folder too";
}

TEST(ResumeCommand, RefusesASpecificationFileEditedSinceTheSweepStartedUnlessGivenAsSpec) {
  CliSweep s = make_sweep("cli-edited-spec", {{300}, {0.0, 0.1}});
  ASSERT_EQ(run_stancesweep("optimize '" + s.spec + "' -o '" + s.store + "' --dry-physics").exit_code, 0);
  const std::string original = read_text(s.spec);
  write_text(s.spec, original + "\n[simulation]\nt_end_s = 3.0\n");
  CommandResult edited = resume(s);
  EXPECT_EQ(edited.exit_code, 2);
  EXPECT_NE(edited.err.find("has changed since this sweep started"), std::string::npos) << edited.err;
  EXPECT_EQ(read(s.store).task_counts().pending, 8u) << "nothing ran";
  CommandResult as_spec = resume(s, "--spec '" + s.spec + "'");
  EXPECT_EQ(as_spec.exit_code, 2) << "--spec applies the extend rules";
  EXPECT_NE(as_spec.err.find("simulation.t_end_s"), std::string::npos) << as_spec.err;
  write_dry_spec(s.dir, "study.toml", {{300}, {0.0, 0.1, 0.2}});
  CommandResult extended = resume(s, "--spec '" + s.spec + "'");
  EXPECT_EQ(extended.exit_code, 0) << extended.err;
  EXPECT_EQ(read(s.store).task_counts().done, 12u);
  EXPECT_EQ(resume(s).exit_code, 0) << "the store's study is now the file's";
}

// A specification given by a relative path is recorded by its absolute path,
// so resume from another folder (here with an absolute model.file, which gives
// no clue to the starting folder) still finds it and refuses it once edited.
TEST(ResumeCommand, DetectsAnEditedRelativeSpecificationFileFromAnyFolder) {
  CliSweep s = make_sweep("cli-spec-relative-edited", {{300}, {0.0}});
  const std::string folder = std::filesystem::path(s.spec).parent_path().string();
  const std::string name = std::filesystem::path(s.spec).filename().string();
  ASSERT_EQ(std::system(("cd '" + folder + "' && '" + STANCESWEEP_EXECUTABLE + "' optimize '" + name +
                         "' -o store.h5 --dry-physics 2>/dev/null >/dev/null").c_str()),
            0);
  EXPECT_EQ(read(folder + "/store.h5").definition().provenance.spec_file, s.spec) << "recorded absolute";
  write_text(s.spec, read_text(s.spec) + "\n[simulation]\nt_end_s = 3.0\n");
  CommandResult elsewhere = run_stancesweep("resume '" + folder + "/store.h5' --dry-physics");
  EXPECT_EQ(elsewhere.exit_code, 2) << elsewhere.err;
  EXPECT_NE(elsewhere.err.find("has changed since this sweep started"), std::string::npos) << elsewhere.err;
  EXPECT_EQ(elsewhere.err.find("cannot be detected"), std::string::npos) << elsewhere.err;
  EXPECT_EQ(read(folder + "/store.h5").task_counts().pending, 4u) << "nothing ran";
}

TEST(RunCommand, ResumeRunsOrResumesAndIsIdempotent) {
  CliSweep s = make_sweep("cli-run-resume", {{300}, {0.0, 0.1}});
  CommandResult first = run(s, "--resume");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(read(s.store).task_counts().done, 8u);  // base and k300 x hill and srs x 2 displacements
  std::map<std::int64_t, std::int64_t> counts = commit_counts(s.store);
  CommandResult again = run(s, "--resume");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(summary_of(again)["session_tasks"]["planned"], 0);
  EXPECT_EQ(commit_counts(s.store), counts) << "nothing is run twice";
  EXPECT_EQ(run(s).exit_code, 2) << "without --resume an existing store is still refused";
  write_dry_spec(s.dir, "study.toml", {{300}, {0.0, 0.1, 0.2}});
  CommandResult wider = run(s, "--resume");
  EXPECT_EQ(wider.exit_code, 0) << wider.err;
  EXPECT_EQ(read(s.store).task_counts().done, 12u) << "a SPEC that adds displacements extends the store";
}

TEST(SimulateCommand, DashWritesTheJsonToStdout) {
  CliSweep s = make_sweep("cli-simulate-stdout", {{300}, {0.1}});
  CommandResult r = run_stancesweep("simulate '" + s.spec + "' --config srs-k300 --displacement 0.1 -o - --dry-physics --log-level error");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config_id"], "srs-k300");
  EXPECT_TRUE(j["task_id"].is_string()) << "63-bit ids are text in JSON";
  EXPECT_FALSE(std::filesystem::exists("-"));
}

TEST(OptimizeCommand, SolvesOnlyTheLevelsAndResumeRunsTheTasks) {
  CliSweep s = make_sweep("cli-optimize");
  CommandResult optimised = run_stancesweep("optimize '" + s.spec + "' -o '" + s.store + "' --dry-physics");
  ASSERT_EQ(optimised.exit_code, 0) << optimised.err;
  EXPECT_EQ(read(s.store).level_counts().done, 3u);
  EXPECT_EQ(read(s.store).task_counts().pending, 30u);
  ASSERT_EQ(resume(s).exit_code, 0);
  EXPECT_EQ(read(s.store).task_counts().done, 30u);
  CommandResult nothing_left = resume(s);
  EXPECT_EQ(nothing_left.exit_code, 0);
  EXPECT_EQ(summary_of(nothing_left)["session_tasks"]["planned"], 0);
  EXPECT_EQ(read(s.store).level("base").state.commit_count, 1);
}

TEST(SimulateCommand, WritesTheSweepsOutcomeAndTheTrajectoryAsJson) {
  CliSweep s = make_sweep("cli-simulate", {{300, 600}, {-0.1, 0.1}, "[output]\ntrajectories = true\n"});
  ASSERT_EQ(run(s).exit_code, 0);
  std::string out = s.dir + "/one.json";
  CommandResult r = run_stancesweep("simulate '" + s.spec + "' --config srs-k300 --displacement 0.1 -o '" + out + "' --dry-physics");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(read_text(out));
  EXPECT_EQ(j["config_id"], "srs-k300");
  EXPECT_EQ(j["level_id"], "k300");
  EXPECT_TRUE(j["level"]["ok"].get<bool>());
  EXPECT_EQ(j["level"]["activations"].size(), 54u);
  // The same numbers as the sweep's task.
  results::TaskRecord task = read(s.store).task(std::stoll(j["task_id"].get<std::string>()));
  EXPECT_EQ(task.definition.config_id, "srs-k300");
  EXPECT_EQ(j["task"]["time_to_fall"].get<double>(), task.result.time_to_fall_s);
  const nlohmann::json& trajectory = j["task"]["trajectory"];
  std::size_t samples = trajectory["samples"].get<std::size_t>();
  EXPECT_EQ(samples, read(s.store).trajectory(task.definition.task_id).samples);
  EXPECT_EQ(trajectory["q"].size(), samples);
  EXPECT_EQ(trajectory["q"][0].size(), 23u);
  CommandResult unknown = run_stancesweep("simulate '" + s.spec + "' --config srs-k999 --displacement 0.1 -o '" + out + "' --dry-physics");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("hill-base"), std::string::npos) << unknown.err;
}

// A failed simulation has no time to fall, no fall and no stability index:
// null, as the store leaves them unset, never a number that looks like a result.
TEST(SimulateCommand, AFailedTaskHasNullOutcomes) {
  CliSweep s = make_sweep("cli-simulate-failed", {{300}, {-0.1, 0.1}, ""});
  std::string out = s.dir + "/failed.json";
  ::setenv("STANCESWEEP_DRY_FAIL_DISPLACEMENTS", "0.1", 1);
  CommandResult r = run_stancesweep("simulate '" + s.spec + "' --config srs-k300 --displacement 0.1 -o '" + out + "' --dry-physics");
  ::unsetenv("STANCESWEEP_DRY_FAIL_DISPLACEMENTS");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  nlohmann::json task = nlohmann::json::parse(read_text(out))["task"];
  EXPECT_FALSE(task["ok"].get<bool>());
  EXPECT_FALSE(task["error"].get<std::string>().empty());
  for (const char* key : {"time_to_fall", "fell", "stability_index", "com_excursion_max_m"}) EXPECT_TRUE(task[key].is_null()) << key << ": " << task[key];
  EXPECT_TRUE(task["integrator_steps"].is_number());
}

}  // namespace
}  // namespace stancesweep::test
