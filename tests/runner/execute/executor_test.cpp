// Execution of a session with the dry physics into a real store.
#include "runner/execute/executor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <mutex>

#include "runner/execute/study_definition.h"
#include "runner/spec/spec_reader.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"
#include "runner/study_settings.h"

namespace stancesweep::test {
namespace {

using execute::Stages;

// A study on disk: specification, plan, dry physics and a new store.
struct Sweep {
  spec::SweepSpec spec;
  plan::Plan plan;
  std::unique_ptr<const study::Study> physics;
  std::string store_file;

  explicit Sweep(const std::string& name, const DryStudy& study = {}) {
    std::string dir = temp_dir(name);
    spec = spec::read_spec_file(write_dry_spec(dir, "study.toml", study));
    plan = plan::make_plan(spec);
    physics = runner::compile_dry_study(spec, plan);
    store_file = dir + "/store.h5";
    results::Store::create(store_file, execute::make_study_definition(spec, plan, physics->layout(), "test")).close();
  }
  results::Store open() const { return results::Store::open(store_file, results::Store::Access::ReadWrite); }
};

execute::SessionSummary run(const Sweep& sweep, results::Store& store, std::atomic<bool>& cancel, execute::ProgressReporter* progress = nullptr,
                            Stages stages = Stages::OptimisationAndSimulation, bool retry_failed = false) {
  execute::Work work = execute::pending_work(sweep.plan, store, retry_failed, stages);
  execute::ExecuteOptions options;
  options.threads = 2;
  // Frequent commits, so a cancel raised from the progress report comes early.
  options.commit.max_delay = std::chrono::milliseconds(20);
  return execute::execute(*sweep.physics, sweep.plan, work, store, options, cancel, progress);
}

// What a task must hold: the dry physics run directly on the committed level.
study::TaskOutcome expected_outcome(const Sweep& sweep, const results::Store& store, const plan::Task& task) {
  const plan::Config& config = sweep.plan.configs[task.config];
  study::LevelOutcome level = execute::to_level_outcome(store.level(sweep.plan.levels[config.level].level_id).result);
  std::atomic<bool> no{false};
  return sweep.physics->simulate(config, level, task.displacement_m, no);
}

// Raises `cancel` once the store holds `after_tasks` committed tasks.
class CancelAfter final : public execute::ProgressReporter {
 public:
  CancelAfter(std::atomic<bool>& cancel, std::size_t after_tasks) : cancel_(cancel), after_tasks_(after_tasks) {}
  void update(const execute::ProgressSnapshot& s) override {
    if (s.tasks.done + s.tasks.failed >= after_tasks_) cancel_.store(true);
  }
  void finish(const execute::ProgressSnapshot& s, std::string_view outcome) override {
    final_snapshot = s;
    final_outcome = outcome;
  }
  execute::ProgressSnapshot final_snapshot;
  std::string final_outcome;

 private:
  std::atomic<bool>& cancel_;
  std::size_t after_tasks_;
};

TEST(Execute, RunsEveryLevelAndTaskAndCommitsTheirOutcomes) {
  Sweep sweep("execute-all");
  results::Store store = sweep.open();
  std::atomic<bool> cancel{false};
  CancelAfter never(cancel, 1u << 30);
  execute::SessionSummary summary = run(sweep, store, cancel, &never);
  EXPECT_FALSE(summary.interrupted);
  EXPECT_EQ(summary.committed.levels, 3u);
  EXPECT_EQ(summary.committed.tasks, 30u);
  EXPECT_EQ(store.level_counts().done, 3u);
  EXPECT_EQ(store.task_counts().done, 30u);
  for (const plan::Task& task : sweep.plan.tasks) {
    results::TaskRecord record = store.task(task.task_id);
    study::TaskOutcome expected = expected_outcome(sweep, store, task);
    EXPECT_EQ(record.state.commit_count, 1);
    EXPECT_EQ(record.result.time_to_fall_s, expected.time_to_fall_s) << task.task_id;
    EXPECT_EQ(record.result.integrator_steps, expected.integrator_steps) << task.task_id;
    EXPECT_EQ(record.result.fell, expected.fell);
  }
  EXPECT_EQ(never.final_outcome, "finished");
  EXPECT_EQ(never.final_snapshot.session_tasks_committed, 30u);
  EXPECT_EQ(never.final_snapshot.tasks.done, 30u);
}

TEST(Execute, AFailedLevelFailsItsTasksWithTheReason) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_FAIL_LEVELS", "k600"}});
  Sweep sweep("execute-failed-level");
  results::Store store = sweep.open();
  std::atomic<bool> cancel{false};
  run(sweep, store, cancel);
  EXPECT_EQ(store.level("k600").state.status, results::RowStatus::Failed);
  EXPECT_EQ(store.task_counts().failed, 10u);  // hill-k600 and srs-k600, 5 displacements each
  for (const plan::Task& task : sweep.plan.tasks) {
    results::TaskRecord record = store.task(task.task_id);
    bool of_failed_level = sweep.plan.levels[sweep.plan.configs[task.config].level].level_id == "k600";
    EXPECT_EQ(record.state.status, of_failed_level ? results::RowStatus::Failed : results::RowStatus::Done);
    if (of_failed_level) {
      EXPECT_NE(record.result.error.find("level k600 failed"), std::string::npos) << record.result.error;
    }
  }
}

TEST(Execute, OptimisationOnlyLeavesTheTasksPendingForALaterSession) {
  Sweep sweep("execute-optimise-only");
  results::Store store = sweep.open();
  std::atomic<bool> cancel{false};
  execute::SessionSummary optimised = run(sweep, store, cancel, nullptr, Stages::OptimisationOnly);
  EXPECT_EQ(optimised.committed.levels, 3u);
  EXPECT_EQ(optimised.committed.tasks, 0u);
  EXPECT_EQ(store.task_counts().pending, 30u);
  execute::SessionSummary simulated = run(sweep, store, cancel);
  EXPECT_EQ(simulated.committed.levels, 0u);  // solved levels are read back, not solved again
  EXPECT_EQ(simulated.committed.tasks, 30u);
  EXPECT_EQ(store.level("base").state.commit_count, 1);
}

TEST(Execute, CancellingCommitsWhatFinishedAndAResumedSessionDoesTheRest) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_TASK_COST_US", "20000"}});
  Sweep sweep("execute-cancel", {{300, 600, 900}, {-0.2, -0.1, 0.0, 0.1, 0.2, 0.3}, "[output]\ntrajectories = false\n"});
  std::string reference;
  {
    Sweep uninterrupted("execute-cancel-reference", {{300, 600, 900}, {-0.2, -0.1, 0.0, 0.1, 0.2, 0.3}, "[output]\ntrajectories = false\n"});
    results::Store store = uninterrupted.open();
    std::atomic<bool> cancel{false};
    run(uninterrupted, store, cancel);
    reference = result_csv(store, "tasks");
  }
  results::Store store = sweep.open();
  std::atomic<bool> cancel{false};
  CancelAfter cancel_early(cancel, 10);
  execute::SessionSummary first = run(sweep, store, cancel, &cancel_early);
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(cancel_early.final_outcome, "interrupted");
  results::StageCounts after_cancel = store.task_counts();
  EXPECT_GE(after_cancel.done, 10u);
  EXPECT_GT(after_cancel.pending, 0u);
  EXPECT_EQ(after_cancel.done, first.committed.tasks);

  cancel.store(false);
  execute::SessionSummary second = run(sweep, store, cancel);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.committed.tasks, after_cancel.pending);
  EXPECT_EQ(result_csv(store, "tasks"), reference);
  for (const plan::Task& task : sweep.plan.tasks) EXPECT_EQ(store.task(task.task_id).state.commit_count, 1);
}

TEST(Execute, ACancelledSessionStartsNothing) {
  Sweep sweep("execute-cancelled");
  results::Store store = sweep.open();
  std::atomic<bool> cancel{true};
  execute::SessionSummary summary = run(sweep, store, cancel);
  EXPECT_TRUE(summary.interrupted);
  EXPECT_EQ(summary.committed.levels + summary.committed.tasks, 0u);
  EXPECT_EQ(store.task_counts().pending, 30u);
}

TEST(Execute, RetryingFailedWorkRunsItAgain) {
  Sweep sweep("execute-retry");
  {
    ScopedEnvironment env({{"STANCESWEEP_DRY_FAIL_DISPLACEMENTS", "0.1"}});
    auto failing = runner::compile_dry_study(sweep.spec, sweep.plan);
    results::Store store = sweep.open();
    std::atomic<bool> cancel{false};
    execute::Work work = execute::pending_work(sweep.plan, store, false, Stages::OptimisationAndSimulation);
    execute::execute(*failing, sweep.plan, work, store, {}, cancel, nullptr);
    EXPECT_EQ(store.task_counts().failed, 6u);
  }
  results::Store store = sweep.open();
  std::atomic<bool> cancel{false};
  EXPECT_EQ(execute::pending_work(sweep.plan, store, false, Stages::OptimisationAndSimulation).tasks_to_run(), 0u);
  execute::SessionSummary retried = run(sweep, store, cancel, nullptr, Stages::OptimisationAndSimulation, true);
  EXPECT_EQ(retried.committed.tasks, 6u);
  EXPECT_EQ(store.task_counts().done, 30u);
  for (const plan::Task& task : sweep.plan.tasks)
    EXPECT_EQ(store.task(task.task_id).state.commit_count, task.displacement_m == 0.1 ? 2 : 1);
}

// A physics that notes when optimisations end and simulations start.
class Recorder final : public study::Study {
 public:
  explicit Recorder(const study::Study& inner) : inner_(inner) {}
  const simulate::TrajectoryLayout& layout() const override { return inner_.layout(); }
  study::LevelOutcome optimise(const plan::Level& level) const override {
    study::LevelOutcome out = inner_.optimise(level);
    note("solved " + level.level_id);
    return out;
  }
  study::TaskOutcome simulate(const plan::Config& config, const study::LevelOutcome& level, double displacement_m,
                               const std::atomic<bool>& cancel) const override {
    note("simulating " + config.config_id);
    return inner_.simulate(config, level, displacement_m, cancel);
  }
  std::size_t variants_compiled() const override { return inner_.variants_compiled(); }
  study::MuscleGrouping muscle_grouping(const std::string& level_id) const override { return inner_.muscle_grouping(level_id); }
  std::vector<std::string> events() const {
    std::lock_guard lock(mutex_);
    return events_;
  }

 private:
  void note(std::string event) const {
    std::lock_guard lock(mutex_);
    events_.push_back(std::move(event));
  }
  const study::Study& inner_;
  mutable std::mutex mutex_;
  mutable std::vector<std::string> events_;
};

TEST(Execute, SimulationsOfALevelStartBeforeTheLastLevelIsSolved) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_LEVEL_COST_US", "100000"}, {"STANCESWEEP_DRY_TASK_COST_US", "1000"}});
  Sweep sweep("execute-pipeline", {{300, 600, 900}, {0.0, 0.1}, "[output]\ntrajectories = false\n"});
  Recorder recorder(*sweep.physics);
  results::Store store = sweep.open();
  std::atomic<bool> cancel{false};
  execute::Work work = execute::pending_work(sweep.plan, store, false, Stages::OptimisationAndSimulation);
  execute::ExecuteOptions options;
  options.threads = 2;
  execute::execute(recorder, sweep.plan, work, store, options, cancel, nullptr);
  std::vector<std::string> events = recorder.events();
  auto first_base_simulation = std::find(events.begin(), events.end(), "simulating hill-base");
  auto last_solved = std::find(events.begin(), events.end(), "solved k900");
  ASSERT_NE(first_base_simulation, events.end());
  ASSERT_NE(last_solved, events.end());
  EXPECT_LT(first_base_simulation, last_solved);
  EXPECT_EQ(store.task_counts().done, 16u);
}

TEST(Execute, AFailingCommitStopsTheSessionAndIsRethrown) {
  Sweep sweep("execute-commit-failure");
  results::Store read_only = results::Store::open(sweep.store_file, results::Store::Access::ReadOnly);
  std::atomic<bool> cancel{false};
  execute::Work work = execute::pending_work(sweep.plan, read_only, false, Stages::OptimisationAndSimulation);
  EXPECT_THROW(execute::execute(*sweep.physics, sweep.plan, work, read_only, {}, cancel, nullptr), std::logic_error);
  EXPECT_TRUE(cancel.load());
}

}  // namespace
}  // namespace stancesweep::test
