#pragma once
// Small studies and deterministic results for the store tests: every result is
// a function of its id alone, so a test (or a forked child) can recompute what
// a committed row must hold.
#include <cstdint>
#include <string>
#include <vector>

#include "results/store.h"

namespace stancesweep::test {

struct StudyShape {
  std::vector<double> knee_targets_Nm_per_rad{150.0, 300.0};  // plus the base level
  std::vector<double> displacements_m{-0.1, 0.0, 0.1, 0.2};
  bool keep_trajectories = true;
  int max_samples = 6;
};

// hill and srs x (base + targets) x displacements; three muscles; trajectories
// of two coordinates with muscle forces.
results::StudyDefinition make_study(const StudyShape& shape = {});

// A stable 63-bit id of (config, displacement), as the planner makes them.
std::int64_t task_id_for(const std::string& config_id, double displacement_m);

results::TaskResult result_for(const results::StudyDefinition& study, const results::TaskDefinition& task);
results::LevelResult result_for(const results::StudyDefinition& study, const results::LevelDefinition& level);
std::vector<results::TaskResult> results_for_tasks(const results::StudyDefinition& study);
std::vector<results::LevelResult> results_for_levels(const results::StudyDefinition& study);

// Bitwise equality of doubles (NaN equals NaN) for whole vectors.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b);
bool same_bits(double a, double b);

}  // namespace stancesweep::test
