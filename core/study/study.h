#pragma once
// The compiled study: the boundary between the runner (plan, threads, store)
// and the science. compile() builds everything a plan needs once (the stance
// models, equilibrium and posture of every variant); the result is immutable
// (const only), so any thread may optimise a level or simulate a task on it.
// The runner sees only this interface, so it can be exercised with a trivial
// study (compile_dry) in tests and benchmarks.
#include <atomic>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/optimize/level_metrics.h"
#include "core/simulate/task_metrics.h"
#include "core/simulate/trajectory.h"
#include "core/model/model.h"
#include "core/study/muscle_groups.h"
#include "core/study/plan_types.h"

namespace stancesweep::study {

struct StudySettings;  // settings.h

// Result of one static optimisation (one co-activation level): its metrics and how it went.
struct LevelOutcome : optimize::LevelMetrics {
  bool ok = false;                    // converged (possibly to the nearest feasible stiffness)
  std::string status;                 // Ipopt's status, e.g. "Solve_Succeeded"
  std::string solver_path;            // optimize::LevelSolution::solver_path
  std::string error;                  // empty unless !ok
  std::vector<double> activations;    // one per muscle, layout order
  std::vector<double> muscle_forces_N;  // tendon force at the posture, one per muscle
  optimize::LevelDetail detail;         // per muscle and per coordinate; empty when not known
  double wall_time_s = 0.0;
};

// Result of one perturbation simulation: its metrics and how it went.
// The flexor/extensor groups of a level's variant (muscle_groups.h) and the
// posture they were found at.
struct MuscleGrouping {
  std::vector<MuscleGroup> groups;  // empty when the study cannot tell
  std::vector<double> posture_q;    // one per model coordinate (rad or m)
};

struct TaskOutcome : simulate::TaskMetrics {
  bool ok = false;            // false: the task failed (error says why); the sweep goes on
  std::string error;
  double wall_time_s = 0.0;
  long integrator_steps = 0;
  simulate::Trajectory trajectory;  // empty when the specification keeps none
};

// The posture a configuration's simulations start from, beside the one the
// specification gives (method.md 2.2's table with its overrides), both in model
// coordinate order (rad or m).
struct StandingPosture {
  std::vector<double> specified_q;
  std::vector<double> q;
  std::vector<std::string> units;  // per coordinate: "rad" or "m"
  bool optimised = false;  // chosen by the posture optimisation ([model] optimise_posture)
  // Sum of squared joint torques of standing (N^2 m^2) at the specified
  // posture (with the lean at the ankles) and at q; NaN unless optimised.
  double objective_specified_Nm2 = std::numeric_limits<double>::quiet_NaN();
  double objective_Nm2 = std::numeric_limits<double>::quiet_NaN();
  std::string note;  // which angles were chosen and which kept as given
};

class Study {
 public:
  virtual ~Study() = default;
  // muscle_names lists every muscle, in the order of LevelOutcome::activations,
  // whether or not muscle_forces are recorded.
  virtual const simulate::TrajectoryLayout& layout() const = 0;
  // Both may be called from many threads at once; they share nothing mutable.
  virtual LevelOutcome optimise(const Level& level) const = 0;
  // A task: `config` at `displacement_m` from its level's outcome; returns soon after `should_stop` is raised.
  virtual TaskOutcome simulate(const Config& config, const LevelOutcome& level, double displacement_m,
                               const std::atomic<bool>& should_stop) const = 0;

  // The muscle groups at the standing posture of the level's variant: the
  // posture its optimisation and every simulation start from. Stored with the
  // study, so the report reads them instead of posing the model.
  // std::invalid_argument for a level the study was not compiled for.
  virtual MuscleGrouping muscle_grouping(const std::string& level_id) const = 0;

  // What the physics built and ran, so tests can prove the sharing of the plan's
  // stages: one compiled variant per plan variant (shared by every thread and
  // every task of it), one optimisation per level asked for.
  virtual std::size_t variants_compiled() const = 0;
  // The configuration's standing posture; nullopt when the study has none (the dry study).
  virtual std::optional<StandingPosture> posture(const std::string& config_id) const {
    (void)config_id;
    return std::nullopt;
  }
  std::size_t optimisations_run() const { return optimisations_.load(); }

 protected:
  // Implementations count each optimise() call here.
  void count_optimisation() const { optimisations_.fetch_add(1, std::memory_order_relaxed); }

 private:
  mutable std::atomic<std::size_t> optimisations_{0};
};

// The real study (core/): stance models, static optimisation, forward simulation.
// Throws InputError when the model cannot stand in a variant's posture.
std::unique_ptr<const Study> compile(const StudySettings& settings, const model::Model& model);

// Deterministic, nearly free stand-in: outcomes are functions of the inputs' ids
// only. For runner tests and the scheduling benchmark.
// Settings from the environment (docs/running.md): STANCESWEEP_DRY_LEVEL_COST_US and
// STANCESWEEP_DRY_TASK_COST_US (wall-clock cost of each call, default 0),
// STANCESWEEP_DRY_FAIL_LEVELS (comma-separated level ids that fail) and
// STANCESWEEP_DRY_FAIL_DISPLACEMENTS (comma-separated displacements in m whose tasks fail),
// STANCESWEEP_DRY_PROFILE=margins (times to fall from the closed form of core/study/dry_profile.h).
std::unique_ptr<const Study> compile_dry(const StudySettings& settings, const model::Model& model);

}  // namespace stancesweep::study
