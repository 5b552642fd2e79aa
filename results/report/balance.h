#pragma once
// The COM-and-BOS figure of one task: where the whole-body centre of mass
// projects on the platform plane, against the edges of the base of support,
// over time, from the task's stored trajectory.
#include <cstdint>
#include <optional>
#include <string>

#include "results/report/study_plots.h"

namespace stancesweep::results::report {

struct BalanceTask {
  std::optional<TaskRecord> task;  // none when no task qualifies
  std::string chosen_because;      // "chosen with --task", "the first task that fell", ...
  bool store_keeps_trajectories = false;
  simulate::Trajectory trajectory;  // samples == 0 when there is none
};

// `task_id` set: that task, which must exist and not be pending (InputError,
// key "--task", otherwise). Unset: the first task in store order that fell;
// if none fell, the first task done; if none is done, no task.
BalanceTask choose_balance_task(const Store& store, const StudyView& study, std::optional<std::int64_t> task_id);

// Two panels: anteroposterior (x) and mediolateral (z) positions vs time.
Figure balance_figure(const StudyView& study, const BalanceTask& balance);

}  // namespace stancesweep::results::report
