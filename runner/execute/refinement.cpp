#include "runner/execute/refinement.h"

#include <unordered_map>

#include "core/refine/displacement_refinement.h"

namespace stancesweep::execute {

plan::Plan with_stored_refinement(const plan::Plan& grid, const results::StudyDefinition& in_store) {
  std::vector<plan::RefinementPoint> points;
  for (const results::TaskDefinition& t : in_store.tasks) {
    if (!t.refined) continue;
    if (const plan::Config* config = plan::find_config(grid, t.config_id))
      points.push_back({static_cast<std::size_t>(config - grid.configs.data()), t.displacement_m});
  }
  return plan::with_refinement_points(grid, points);
}

std::vector<plan::RefinementPoint> next_refinement_round(const plan::Plan& plan, const results::Store& store,
                                                         const spec::RefineSettings& settings) {
  if (!settings.enabled) return {};
  std::unordered_map<std::int64_t, results::TaskRecord> records;
  for (results::TaskRecord& r : store.tasks()) records.emplace(r.definition.task_id, std::move(r));
  const refine::Tolerances tolerances{settings.margin_tolerance_m, settings.os_tolerance_m};
  std::vector<plan::RefinementPoint> points;
  for (std::size_t config = 0; config < plan.configs.size(); ++config) {
    std::vector<refine::Sample> samples;
    std::vector<double> tried;
    bool finished = true;
    for (const plan::Task& task : plan::tasks_of(plan, config)) {
      const results::TaskRecord& r = records.at(task.task_id);
      if (r.state.status == results::RowStatus::Pending) finished = false;
      tried.push_back(task.displacement_m);
      if (r.state.status == results::RowStatus::Done)
        samples.push_back({task.displacement_m, r.result.stability_index, r.result.time_to_fall_s, r.result.fell});
    }
    if (!finished) continue;
    for (double d : refine::next_displacements(samples, tried, tolerances)) points.push_back({config, d});
  }
  return points;
}

}  // namespace stancesweep::execute
