#pragma once
// Stores for the report tests, written through the real results::Store: a
// study of the bundled gait2354 (its muscles, coordinates, file hash and a
// real specification's provenance and plan) with synthetic but realistic
// results, each a smooth function of the configuration and displacement:
// - time-to-fall falls with |D| as a sigmoid around a critical displacement
//   that grows with target knee stiffness and is larger for srs than hill, so
//   S(D) is a plateau of 1 with sigmoid flanks and overall stability rises with
//   stiffness, as method.md 8 expects;
// - knee-crossing muscles co-activate with the target, others stay low;
// - achieved knee stiffness equals the target, hip and ankle rise with it;
// - trajectories: the platform's quintic step, a hexagonal BOS riding on it,
//   the COM drifting out of it at the time-to-fall.
#include <cstddef>
#include <string>
#include <vector>

#include "results/store.h"

namespace stancesweep::test {

struct ReportStudyShape {
  std::vector<double> knee_targets_Nm_per_rad{150, 300, 450, 600, 750, 900};  // plus the base level
  std::string displacements = "{start = -0.3, stop = 0.3, step = 0.05}";      // a TOML axis
  bool keep_trajectories = true;
  std::string model_file;  // empty: the bundled models/gait2354.osim
  // The store keeps the muscle groups (core's rule at the nominal posture), as
  // `run` writes them; false: a store of before, whose report poses the model.
  bool store_muscle_groups = true;
};

struct SyntheticStudy {
  std::string store_path;
  results::StudyDefinition definition;
  std::vector<results::LevelResult> levels;  // one per level, in definition order
  std::vector<results::TaskResult> tasks;    // one per task, in definition order
};

// The study's specification (written to `folder`/study.toml), definition and
// every result; nothing is stored yet.
SyntheticStudy make_synthetic_study(const std::string& folder, const ReportStudyShape& shape = {});

// `folder`/study.h5 with every level and task committed.
SyntheticStudy write_complete_store(const std::string& folder, const ReportStudyShape& shape = {});

// A sweep stopped part-way: the highest level is still pending, so are its
// tasks and every task after the first 40 % in plan order; two committed tasks
// failed.
SyntheticStudy write_partial_store(const std::string& folder, const ReportStudyShape& shape = {});

std::string bundled_model();                        // <source>/models/gait2354.osim
std::string shell_quoted(const std::string& text);  // for a shell command line

}  // namespace stancesweep::test
