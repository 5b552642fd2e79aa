// `--threads 1` and `--threads 2` stores hold the same results (label concurrency).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "results/store.h"
#include "tests/runner/execute/execute_fixture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {
namespace {

std::string tables_after_run(const std::string& name, int threads) {
  std::string dir = temp_dir(name);
  std::string spec = write_dry_spec(dir, "study.toml", {{150, 300, 450}, {-0.2, -0.1, 0.0, 0.1, 0.2}, "[output]\ntrajectories = true\n"});
  CommandResult r = run_stancesweep(fmt::format("run '{}' -o '{}/store.h5' --dry-physics --threads {}", spec, dir, threads));
  EXPECT_EQ(r.exit_code, 1) << r.err;  // the failures below
  results::Store store = results::Store::open(dir + "/store.h5", results::Store::Access::ReadOnly);
  return result_csv(store, "levels") + result_csv(store, "tasks") + result_csv(store, "overall") + result_csv(store, "activations");
}

TEST(RunDeterminism, OneAndTwoThreadsStoreEqualTables) {
  ScopedEnvironment env({{"STANCESWEEP_DRY_TASK_COST_US", "500"},
                         {"STANCESWEEP_DRY_FAIL_LEVELS", "k300"},
                         {"STANCESWEEP_DRY_FAIL_DISPLACEMENTS", "0.1"}});
  std::string one = tables_after_run("determinism-cli-1", 1);
  EXPECT_EQ(tables_after_run("determinism-cli-2", 2), one);
}

}  // namespace
}  // namespace stancesweep::test
