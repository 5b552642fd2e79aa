#pragma once
// The real study behind core/study/study.h (compile), declared here so that
// tests can look at what it builds: the stance models, the standing
// equilibrium, the static posture and a task's initial state.
//
// StancePhysics is one variant of a study, built once (constructor): one
// StanceModel per muscle model of the plan, the standing equilibrium and the
// optimiser's StaticPosture at it. Immutable afterwards; optimise() and
// simulate() may run on many threads at once, each simulation with its own
// SimTK::State. compile() builds one per plan variant (StanceStudy in
// stance_study.cpp) and gives each level its optimisation settings and each
// configuration its perturbation duration (a State input: no new model).
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/simbody.h"
#include "core/optimize/posture_optimisation.h"
#include "core/optimize/standing_equilibrium.h"
#include "core/optimize/static_optimization.h"
#include "core/simulate/perturbation.h"
#include "core/simulate/stance_model.h"
#include "core/study/settings.h"
#include "core/study/study.h"

namespace stancesweep::study {

// A level's coactivation settings resolved on the variant's model.
struct ResolvedLevel {
  optimize::OptimisationSettings optimisation;
  std::vector<int> target_coordinates;  // the target joint's coordinates, both legs
};

class StancePhysics final : public Study {
 public:
  StancePhysics(const VariantSettings& settings, const model::Model& model, const std::vector<MuscleModel>& muscle_models);

  const simulate::TrajectoryLayout& layout() const override { return layout_; }
  // With the variant's own [coactivation] settings and [perturbation] duration.
  LevelOutcome optimise(const Level& level) const override;
  TaskOutcome simulate(const Config& config, const LevelOutcome& level, double displacement_m,
                       const std::atomic<bool>& should_stop) const override;
  std::size_t variants_compiled() const override { return 1; }
  // At posture_q(), whatever the level (one variant, one posture).
  MuscleGrouping muscle_grouping(const std::string&) const override { return grouping_; }

  // A level's coactivation settings with their coordinates found on the model.
  ResolvedLevel level_settings(const CoactivationSettings& coactivation) const;
  LevelOutcome optimise(const Level& level, const ResolvedLevel& settings) const;
  TaskOutcome simulate(const Config& config, const LevelOutcome& level, double displacement_m, double duration_s,
                       const std::atomic<bool>& should_stop) const;
  // The trajectory layout of a perturbation of `duration_s`.
  simulate::TrajectoryLayout layout_for(double duration_s) const;

  // The stance model of a muscle model; nullptr when the plan does not use it.
  const simulate::StanceModel* stance_model(MuscleModel muscle_model) const;
  // The model the equilibrium, the posture and the layout come from: the first of
  // the registry's the plan uses (neither depends on the muscles).
  const simulate::StanceModel& reference_model() const { return *reference_; }
  // The solved standing equilibrium (converged = true and q = the posture when
  // the posture's solve_equilibrium is false).
  const optimize::StandingEquilibrium& equilibrium() const { return equilibrium_; }
  // The posture optimisation (optimise_posture = true); nullopt otherwise.
  const std::optional<optimize::PostureOptimisation>& posture_optimisation() const { return posture_optimisation_; }
  // Model coordinates (rad or m) of the optimisation and of every initial state.
  const std::vector<double>& posture_q() const { return equilibrium_.q; }
  // The standing posture beside the specified one (every configuration of this variant).
  StandingPosture standing_posture() const;
  std::optional<StandingPosture> posture(const std::string&) const override { return standing_posture(); }
  const optimize::StaticPosture& static_posture() const { return posture_; }
  const optimize::OptimisationSettings& optimisation_settings() const { return level_settings_.optimisation; }
  const simulate::IntegrationSettings& integration_settings() const { return integration_; }

  // A task's initial conditions and state. Hill: fibres in equilibrium at the
  // posture; SRS: springs carrying the Hill force of the optimiser's tendon mode.
  // Throw on bad input (simulate() turns that into a failed outcome).
  simulate::InitialConditions initial_conditions(MuscleModel muscle_model, const std::vector<double>& activations) const;
  SimTK::State initial_state(MuscleModel muscle_model, const std::vector<double>& activations,
                             double displacement_m) const;
  SimTK::State initial_state(MuscleModel muscle_model, const std::vector<double>& activations, double displacement_m,
                             double duration_s) const;

  // An optimiser's solution as the runner sees it (optimise() without Ipopt):
  // ok also for an infeasible target solved to its nearest achievable value.
  LevelOutcome level_outcome(const optimize::LevelSolution& solution) const;

 private:
  const simulate::StanceModel& required_model(MuscleModel muscle_model) const;
  // What the stance models hold besides the muscles: locked coordinates at
  // locked_q (empty: the nominal posture), joint actuators at `actuated`.
  struct HeldCoordinates {
    std::vector<double> locked_q;
    std::vector<int> actuated;
  };
  void build_models(const VariantSettings& settings, const model::Model& model, const std::vector<MuscleModel>& muscle_models,
                    const std::vector<double>& nominal, const HeldCoordinates& held);

  bool compliant_tendon_ = true;
  double srs_gamma_ = 0.0;
  double srs_dissipation_s_per_m_ = 0.0;
  double duration_s_ = 0.0;  // the variant's perturbation duration
  bool keep_trajectories_ = true;
  std::array<std::unique_ptr<simulate::StanceModel>, kMuscleModelTable.size()> models_;  // indexed by MuscleModel::index
  const simulate::StanceModel* reference_ = nullptr;
  optimize::StandingEquilibrium equilibrium_;
  std::optional<optimize::PostureOptimisation> posture_optimisation_;
  std::vector<double> specified_q_;  // the specification's posture, before the equilibrium
  optimize::StaticPosture posture_;
  ResolvedLevel level_settings_;                    // the variant's own
  std::array<std::vector<int>, 4> joint_coordinates_;  // hip, knee, ankle flexion, lumbar extension: the reported stiffness
  simulate::IntegrationSettings integration_;
  simulate::TrajectoryLayout layout_;
  MuscleGrouping grouping_;  // at posture_q()
};

}  // namespace stancesweep::study
