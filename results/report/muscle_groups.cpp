#include "results/report/muscle_groups.h"

#include <fmt/format.h>

namespace stancesweep::results::report {

namespace {

std::vector<MuscleGroup> groups_at(const StudyDefinition& study, std::size_t level) {
  const MuscleGroupsDefinition& g = study.muscle_groups;
  std::vector<MuscleGroup> groups;
  for (std::size_t k = 0; k < g.group_names.size(); ++k) {
    // Stored as joint_action ("knee_extensors"); the joint is what precedes the last '_'.
    const std::string& name = g.group_names[k];
    std::size_t cut = name.rfind('_');
    MuscleGroup group{cut == std::string::npos ? name : name.substr(0, cut), cut == std::string::npos ? "" : name.substr(cut + 1), {}};
    group.muscles = g.members(level, k, study.muscle_names);
    groups.push_back(std::move(group));
  }
  return groups;
}

bool same(const std::vector<MuscleGroup>& a, const std::vector<MuscleGroup>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].key() != b[i].key() || a[i].muscles != b[i].muscles) return false;
  return true;
}

}  // namespace

std::optional<MuscleGroupsInfo> stored_muscle_groups(const StudyDefinition& study) {
  const MuscleGroupsDefinition& g = study.muscle_groups;
  if (g.empty() || g.level_ids.empty()) return std::nullopt;
  MuscleGroupsInfo info;
  info.source = "store";
  info.groups = groups_at(study, 0);
  info.model_file = study.provenance.model_file;
  info.posture = "at the standing equilibrium the sweep started every optimisation and simulation from (muscle_groups/posture)";
  for (std::size_t level = 1; level < g.level_ids.size(); ++level)
    if (!same(groups_at(study, level), info.groups)) {
      info.warning = fmt::format(
          "the groups differ between levels (their variants stand in different postures): shown are those of level {}; the store's "
          "muscle_groups holds every level's",
          g.level_ids.front());
      break;
    }
  return info;
}

}  // namespace stancesweep::results::report
