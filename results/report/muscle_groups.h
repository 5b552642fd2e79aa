#pragma once
// The flexor/extensor muscle groups as the report shows them. The compiled
// study finds them at the posture the sweep used (core/study/muscle_groups.h)
// and the store keeps them (/muscle_groups), so the report only reads them;
// for a store written before that, the caller hands them in (docs/report.md).
#include <optional>
#include <string>
#include <vector>

#include "results/store_types.h"

namespace stancesweep::results::report {

struct MuscleGroup {
  std::string joint;                 // "hip", "knee", "ankle"
  std::string action;                // "flexors" or "extensors"
  std::vector<std::string> muscles;  // model order

  std::string key() const { return joint + "_" + action; }  // "knee_extensors"
};

// What the report knows about the groups: the groups, or why there are none.
struct MuscleGroupsInfo {
  std::vector<MuscleGroup> groups;
  std::string source;       // "store" (muscle_groups) or "model" (posed by the caller, for an older store)
  std::string model_file;   // the model they come from
  std::string posture;      // the posture they were found at, as the page says it
  std::string unavailable;  // non-empty: why there are no groups (model not found ...)
  std::string warning;      // e.g. the model file is not the one the study ran
};

// The groups the store holds: those of its first level, with a warning when
// another level's differ (a variant standing in another posture). nullopt
// when the store holds none.
std::optional<MuscleGroupsInfo> stored_muscle_groups(const StudyDefinition& study);

}  // namespace stancesweep::results::report
