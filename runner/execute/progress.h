#pragma once
// Progress of a session, as a live line on a terminal or one JSON object per
// line otherwise (docs/running.md lists the fields). Counts are the store's,
// so "done" means committed.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "results/store_types.h"

namespace stancesweep::execute {

struct ProgressSnapshot {
  double elapsed_s = 0.0;                // since the session started
  results::StageCounts levels, tasks;    // the whole store's counts
  std::size_t session_tasks_planned = 0;    // tasks this session runs (or fails)
  std::size_t session_tasks_committed = 0;  // of which committed so far
  double tasks_per_s = 0.0;                 // session_tasks_committed / elapsed_s
  std::optional<double> eta_s;              // remaining session tasks at that rate; unknown before the first commit
};

ProgressSnapshot make_snapshot(double elapsed_s, const results::StageCounts& levels, const results::StageCounts& tasks,
                               std::size_t session_tasks_planned, std::size_t session_tasks_committed);

// {"event":"progress",...}; `outcome` ("finished", "interrupted") is added for the final summary.
std::string progress_json(const ProgressSnapshot& snapshot, std::string_view event, std::string_view outcome = {});
// "levels 3/9 (1 failed) | tasks 120/1000 (2 failed) | 35.2 tasks/s | ETA 25 s"
std::string progress_text(const ProgressSnapshot& snapshot);

class ProgressReporter {
 public:
  virtual ~ProgressReporter() = default;
  // May be called often; implementations decide how often to print.
  virtual void update(const ProgressSnapshot& snapshot) = 0;
  // The final summary line; outcome "finished" or "interrupted".
  virtual void finish(const ProgressSnapshot& snapshot, std::string_view outcome) = 0;
};

// A live line when `out` is a terminal, JSON lines otherwise.
std::unique_ptr<ProgressReporter> make_progress_reporter(std::FILE* out);

}  // namespace stancesweep::execute
