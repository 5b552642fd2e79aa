#include "results/report/study_view.h"

#include <algorithm>

#include "results/write_lock.h"

namespace stancesweep::results::report {

bool is_done(const CommitState& state) {
  return state.status == RowStatus::Done;
}

StudyView read_study_view(const Store& store) {
  StudyView v;
  v.store_path = store.path();
  v.definition = store.definition();
  v.metadata = store.metadata();
  v.levels = store.levels();
  v.tasks = store.tasks();
  v.overall = store.overall();
  v.level_counts = store.level_counts();
  v.task_counts = store.task_counts();
  v.health_problems = store.health_problems();
  v.writer_active = has_active_writer(store.path());
  v.overall_table = store.table("overall");
  v.levels_table = store.table("levels");
  return v;
}

std::vector<std::string> StudyView::muscle_models() const {
  std::vector<std::string> models;
  for (const ConfigDefinition& c : definition.configs)
    if (std::find(models.begin(), models.end(), c.muscle_model) == models.end()) models.push_back(c.muscle_model);
  return models;
}

std::vector<const LevelRecord*> StudyView::target_levels() const {
  std::vector<const LevelRecord*> out;
  for (const LevelRecord& l : levels)
    if (!l.definition.is_base) out.push_back(&l);
  std::sort(out.begin(), out.end(), [](const LevelRecord* a, const LevelRecord* b) {
    return a->definition.target_stiffness_Nm_per_rad < b->definition.target_stiffness_Nm_per_rad;
  });
  return out;
}

const LevelRecord* StudyView::base_level() const {
  for (const LevelRecord& l : levels)
    if (l.definition.is_base) return &l;
  return nullptr;
}

const LevelRecord* StudyView::level(const std::string& level_id) const {
  for (const LevelRecord& l : levels)
    if (l.definition.level_id == level_id) return &l;
  return nullptr;
}

const ConfigDefinition* StudyView::config(const std::string& muscle_model, const std::string& level_id) const {
  for (const ConfigDefinition& c : definition.configs)
    if (c.muscle_model == muscle_model && c.level_id == level_id) return &c;
  return nullptr;
}

const OverallRecord* StudyView::overall_of(const std::string& config_id) const {
  for (const OverallRecord& o : overall)
    if (o.config_id == config_id) return &o;
  return nullptr;
}

std::vector<const TaskRecord*> StudyView::tasks_of(const std::string& config_id) const {
  std::vector<const TaskRecord*> out;
  for (const TaskRecord& t : tasks)
    if (t.definition.config_id == config_id) out.push_back(&t);
  std::sort(out.begin(), out.end(),
            [](const TaskRecord* a, const TaskRecord* b) { return a->definition.displacement_m < b->definition.displacement_m; });
  return out;
}

}  // namespace stancesweep::results::report
