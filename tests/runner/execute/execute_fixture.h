#pragma once
// Small dry-physics studies for the execution tests: specification files in a
// temporary folder, the store's result tables as text to compare, environment
// settings of the dry physics, and the stancesweep binary run in the background.
#include <sys/types.h>

#include <chrono>
#include <initializer_list>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "results/store.h"
#include "runner/spec/sweep_spec.h"

namespace stancesweep::test {

// A specification file `dir`/`name` on the bundled gait2354 model: base + the
// given knee levels, the given displacements, without trajectories unless
// `extra_toml` says otherwise ([output] trajectories = true).
struct DryStudy {
  std::vector<double> levels_Nm_per_rad{300, 600};
  std::vector<double> displacements_m{-0.2, -0.1, 0.0, 0.1, 0.2};
  std::string extra_toml = "[output]\ntrajectories = false\n";
};
std::string write_dry_spec(const std::string& dir, const std::string& name, const DryStudy& study = {});

// The table as CSV, without the columns that differ from run to run (wall times, commit counts).
std::string result_csv(const results::Store& store, const std::string& table);

// Sets environment variables for its lifetime (the dry physics reads them when it is made).
class ScopedEnvironment {
 public:
  explicit ScopedEnvironment(std::initializer_list<std::pair<std::string, std::string>> values);
  ~ScopedEnvironment();
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

 private:
  std::vector<std::pair<std::string, std::string>> values_;
};

// build/stancesweep with `args`, in the background; stdout and stderr to files.
struct Background {
  pid_t pid = -1;
  std::string err_file;
};
Background start_stancesweep(const std::vector<std::string>& args, const std::string& dir);
// The exit code, or 128 + the signal that ended it.
int wait_for_exit(const Background& process);
// Waits until `predicate` holds, polling every 10 ms, at most `timeout_s`.
template <typename Predicate>
bool eventually(Predicate predicate, double timeout_s) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (predicate()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return predicate();
}

}  // namespace stancesweep::test
