#pragma once
// Plain rows the store is written from and read back as. results/ knows
// nothing of the runner: the runner converts its plan and outcomes into these.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/optimize/level_metrics.h"
#include "core/simulate/task_metrics.h"
#include "core/simulate/trajectory.h"
#include "results/overall.h"

namespace stancesweep::results {

inline constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();

// ---- What the study is (written once, at creation) ----

struct LevelDefinition {
  std::string level_id;  // "base", "k150", ...
  bool is_base = false;
  double target_stiffness_Nm_per_rad = kNotANumber;  // NaN for the base level
  std::string target_joint;  // "knee", "hip", "ankle", "lumbar", several joined by "+"; empty for the base level
  // Per joint of optimize::kTargetJoints: its target, NaN where not targeted.
  std::array<double, 4> joint_targets_Nm_per_rad{kNotANumber, kNotANumber, kNotANumber, kNotANumber};
};

struct ConfigDefinition {
  std::string config_id;     // "srs-k150"
  std::string muscle_model;  // "hill", "srs" or "hill-srs" (core/study/muscle_models.h)
  std::string level_id;      // one of the levels
  // The configuration's value of each StudyDefinition::swept_keys entry, same
  // order, as the specification spells it ("1e7", "rigid"); empty without axes.
  std::vector<std::string> swept_values{};
};

struct TaskDefinition {
  std::int64_t task_id = 0;  // unique; stable across extensions of the study
  std::string config_id;     // one of the configurations
  double displacement_m = 0.0;
  bool refined = false;  // added by the refinement of the displacement axis, not on the user's grid
};

// The flexor/extensor groups of the hip, knee and ankle at each level's
// posture, as the compiled study found them (core/study/muscle_groups.h), kept
// so the report never poses the model (/muscle_groups). Empty in stores
// written before them, and when the study could not tell.
struct MuscleGroupsDefinition {
  std::vector<std::string> group_names;  // "hip_flexors", ...: joint, '_', action
  std::vector<std::string> level_ids;    // the rows, as StudyDefinition::levels
  // level_ids x group_names x StudyDefinition::muscle_names, row-major: 1 where
  // the muscle belongs to the group at that level's posture, else 0.
  std::vector<std::uint8_t> membership;
  // level_ids x StudyDefinition::coordinate_names, row-major: the posture they were found at (rad or m).
  std::vector<double> posture_q;
  double min_moment_arm_m = std::numeric_limits<double>::quiet_NaN();  // smaller counts as not acting on the joint
  bool empty() const { return group_names.empty(); }
  // The members of group `g` at level row `level`, in muscle order.
  std::vector<std::string> members(std::size_t level, std::size_t g, const std::vector<std::string>& muscle_names) const {
    std::vector<std::string> out;
    const std::size_t muscles = muscle_names.size();
    for (std::size_t m = 0; m < muscles; ++m)
      if (membership.at((level * group_names.size() + g) * muscles + m) != 0) out.push_back(muscle_names[m]);
    return out;
  }
};

struct Provenance {
  std::string spec_file;       // as given on the command line
  std::string spec_text;       // the specification file, unchanged
  std::string effective_toml;  // after overrides, canonical
  std::string spec_sha256;     // of effective_toml: the study's identity
  std::vector<std::string> overrides;  // --set section.key=VALUE, in order
  std::string model_file;
  std::string model_sha256;
  std::string tool_version;
};

// A configuration's standing posture beside the specified one (/posture), in
// the order of StudyDefinition::coordinate_names, rad or m.
struct ConfigPosture {
  std::vector<double> specified_q;
  std::vector<double> q;
  std::vector<std::string> units;  // per coordinate: "rad" or "m"
  bool optimised = false;
  double objective_specified_Nm2 = kNotANumber;  // sum of squared joint torques, NaN unless optimised
  double objective_Nm2 = kNotANumber;
  std::string note;
};

struct StudyDefinition {
  Provenance provenance;
  std::vector<LevelDefinition> levels;
  std::vector<ConfigDefinition> configs;
  std::vector<TaskDefinition> tasks;
  // The specification's swept keys ("rig.contact.stiffness"), in axis order:
  // one configs column each, named by the key. Stores written before read none.
  std::vector<std::string> swept_keys;
  std::vector<std::string> muscle_names;  // columns of /activations, in the model's order
  std::vector<std::string> coordinate_names;  // columns of /coordinate_excursions, in the model's order
  bool keep_trajectories = false;
  simulate::TrajectoryLayout trajectory_layout;  // used when keep_trajectories
  MuscleGroupsDefinition muscle_groups;  // empty: none stored
  // One per configuration (configs order), or none: /posture is written only
  // when every configuration's is known. Stores written before read none.
  std::vector<ConfigPosture> postures;
};

// ---- What the stages produce (committed in batches) ----

// One static optimisation: its metrics (one store column each, from
// optimize::level_metric_descriptors) and the rest. ok = false stores the level as failed.
struct LevelResult : optimize::LevelMetrics {
  std::string level_id;
  bool ok = false;
  std::string opt_status;  // the optimiser's status, e.g. "Solve_Succeeded"
  std::string solver_path;  // optimize::LevelSolution::solver_path
  std::string error;       // kept to 512 bytes
  std::vector<double> activations;      // one per muscle, StudyDefinition::muscle_names order
  std::vector<double> tendon_forces_N;  // one per muscle (or empty: NaN)
  // Per muscle (StudyDefinition::muscle_names) and per coordinate
  // (coordinate_names); each vector empty when not known (NaN).
  optimize::LevelDetail detail;
  double wall_time_s = kNotANumber;
};

// One perturbation simulation: its metrics (one store column each, from
// simulate::task_metric_descriptors) and the rest. ok = false stores the task as failed.
struct TaskResult : simulate::TaskMetrics {
  std::int64_t task_id = 0;
  bool ok = false;
  std::string error;  // kept to 512 bytes
  double wall_time_s = kNotANumber;
  std::int64_t integrator_steps = 0;
  simulate::Trajectory trajectory;  // samples == 0 when none (or none kept)
  // TaskMetrics::coordinate_excursion[_time_s]: one per StudyDefinition::coordinate_names, or empty (NaN).
};

// ---- What reading gives back ----

enum class RowStatus { Pending, Done, Failed };
const char* to_string(RowStatus status);

struct CommitState {
  RowStatus status = RowStatus::Pending;
  std::int64_t commit_count = 0;  // times this row's result was committed
};

struct LevelRecord {
  LevelDefinition definition;
  CommitState state;
  LevelResult result;  // meaningful unless pending
};

struct TaskRecord {
  TaskDefinition definition;
  CommitState state;
  TaskResult result;  // without the trajectory: Store::trajectory reads it
};

// Per direction, from every task of a configuration (grid and refinement; docs/method.md).
// Each margin is one end of a bracket between two sampled |D| that holds the true margin:
// [standing_*_m, standing_*_upper_m] and [fall_*_lower_m, fall_*_m].
struct StabilityMargins {
  double standing_forward_m = kNotANumber;   // largest |D| seen standing, outwards from D = 0
  double standing_backward_m = kNotANumber;
  double fall_forward_m = kNotANumber;       // smallest |D| seen falling during the move
  double fall_backward_m = kNotANumber;
  double standing_forward_upper_m = kNotANumber;  // the next sampled |D|, seen falling (+inf: none)
  double standing_backward_upper_m = kNotANumber;
  double fall_forward_lower_m = kNotANumber;      // the sampled |D| before, seen not falling during the move
  double fall_backward_lower_m = kNotANumber;
};

struct OverallRecord {
  std::string config_id;
  OverallStability stability;  // over the user's grid; NaN unless every task of the configuration is done
  StabilityMargins margins;    // NaN unless every task of the configuration is done
  double refined_m = kNotANumber;        // the refinement's rule over every task, grid and refinement
  double refined_error_m = kNotANumber;  // its estimated error
  std::int64_t refinement_simulations = 0;  // tasks the refinement added
  std::int64_t nonzero_grid_points = 0;     // grid tasks done with S > 0
};

struct StageCounts {
  std::size_t total = 0, done = 0, pending = 0, failed = 0;
};

struct StoreMetadata {
  long long format_version = 0;
  std::string tool_version;
  std::string created_utc;
  std::string updated_utc;  // empty until the first commit
};

// Store::status: provenance and counts; `problems` as Store::health_problems
// (empty when `from_summary`: a current summary means a writer finished its
// last commit, so no count or overall row is left to put right).
struct StoreStatus {
  StoreMetadata metadata;
  Provenance provenance;
  StageCounts levels, tasks;
  std::vector<std::string> problems;
  bool from_summary = false;
};

}  // namespace stancesweep::results
