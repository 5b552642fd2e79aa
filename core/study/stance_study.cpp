// The real study behind core/study/study.h: the imported model on the stance
// rig, the standing equilibrium, the static optimisation of each level
// (core/optimize) and the perturbation simulation of each task (core/simulate).
// docs/running.md ("The stance physics") says what is built once, per level
// and per task.
#include <algorithm>
#include <chrono>
#include <map>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/control/delay.h"
#include "core/rig/posture.h"
#include "core/stiffness/quasi_static_muscle.h"
#include "core/study/stance_study.h"

namespace stancesweep::study {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::vector<int> coordinates_named(const model::Model& model, const std::vector<std::string>& names, const std::string& what) {
  std::vector<int> out;
  for (const std::string& n : names) {
    std::optional<int> c = model.find_coordinate(n);
    if (!c) throw InputError({model.source_file, 0, n}, fmt::format("the stance physics needs this {} coordinate", what));
    out.push_back(*c);
  }
  return out;
}

simulate::StanceModelSettings stance_settings(const VariantSettings& v, const model::Model& model,
                                              MuscleModel muscle_model, const std::vector<double>& posture) {
  simulate::StanceModelSettings s;
  s.rig = v.rig;
  s.anatomy = rig::Anatomy{};  // gait2354's names; the specification has no anatomy section
  s.muscles.kind = muscle_model.entry().kind;
  s.muscles.compliant_tendon = v.compliant_tendon;
  s.muscles.activation_dynamics = v.activation_dynamics;
  s.muscles.feedback = v.feedback;
  s.perturbation_duration_s = v.perturbation_duration_s;
  s.posture = posture;
  // Locked: those no muscle spans, the model's own and the study's
  // ([model] locked_coordinates), in index order.
  s.locked_coordinates = model::coordinates_no_muscle_spans(model);
  for (std::size_t c = 0; c < model.coordinates.size(); ++c) {
    const std::string& name = model.coordinates[c].name;
    const auto& study = v.posture.locked_coordinates;
    if (model.coordinates[c].locked || std::find(study.begin(), study.end(), name) != study.end())
      s.locked_coordinates.push_back(int(c));
  }
  std::sort(s.locked_coordinates.begin(), s.locked_coordinates.end());
  s.locked_coordinates.erase(std::unique(s.locked_coordinates.begin(), s.locked_coordinates.end()), s.locked_coordinates.end());
  return s;
}

simulate::IntegrationSettings integration_settings_of(const VariantSettings& v) {
  simulate::IntegrationSettings s = v.integration;
  // Steps shorter than the delay keep every delayed value an interpolation (core/control/delay.h).
  if (v.feedback.kind != control::ControlKind::None) s.max_step_s = control::max_step_for_delay(s.max_step_s, v.feedback.delay_s);
  return s;
}

std::vector<std::string> target_joint_coordinates(const rig::Anatomy& a, const std::string& joint) {
  if (joint == "knee") return a.knee_coordinates;
  if (joint == "hip") return a.hip_flexion;
  if (joint == "ankle") return a.ankle_flexion;
  if (joint == "lumbar") return {a.lumbar_extension};
  throw std::invalid_argument("unknown target joint " + joint);
}

// The mean over the coordinates of one joint (both legs); NaN where any is undefined.
struct JointMeans {
  double srs = 0.0, hill = 0.0;
};
JointMeans joint_means(const std::vector<optimize::AchievedStiffness>& achieved, const std::vector<int>& coordinates) {
  JointMeans out;
  int found = 0;
  for (const optimize::AchievedStiffness& a : achieved)
    for (int c : coordinates)
      if (a.coordinate == c) {
        out.srs += a.srs_Nm_per_rad;
        out.hill += a.hill_Nm_per_rad;
        ++found;
      }
  if (found == 0) return {std::nan(""), std::nan("")};
  out.srs /= found;
  out.hill /= found;
  return out;
}

}  // namespace

StancePhysics::StancePhysics(const VariantSettings& variant, const model::Model& model, const std::vector<MuscleModel>& muscle_models)
    : compliant_tendon_(variant.compliant_tendon),
      srs_gamma_(variant.srs_gamma),
      srs_dissipation_s_per_m_(variant.srs_dissipation_s_per_m),
      duration_s_(variant.perturbation_duration_s),
      keep_trajectories_(variant.integration.record_trajectory),
      integration_(integration_settings_of(variant)) {
  const std::vector<double> nominal = rig::initial_posture(model, variant.posture.preset, variant.posture.overrides_deg_or_m);
  specified_q_ = nominal;

  build_models(variant, model, muscle_models, nominal, {});

  // The optimised posture is always a standing equilibrium with the COM over the
  // BOS centroid (method.md 2.2), whatever solve_equilibrium and com_over_bos say.
  if (variant.posture.solve_equilibrium || variant.posture.optimise_posture) {
    optimize::EquilibriumOptions options;
    if (variant.posture.com_over_bos_centroid || variant.posture.optimise_posture) {
      // Lean at the ankles until the COM is over the BOS centroid; the subtalar
      // joints below them keep the feet flat (docs/optimisation.md).
      const model::Model& stance = reference_->system().model();
      options.com_over_bos_centroid = true;
      options.lean_coordinates = coordinates_named(stance, reference_->settings().anatomy.ankle_flexion, "ankle flexion");
      options.foot_roll_coordinates = optimize::foot_roll_coordinates(stance, options.lean_coordinates);
    }
    if (variant.posture.optimise_posture) {
      // method.md 2.2: the angles the standing constraints leave free (hip flexion
      // and adduction) chosen to minimise the joint torques; the knee as given; hip
      // rotation keeps the feet's toe-out (docs/optimisation.md).
      const model::Model& stance = reference_->system().model();
      const rig::Anatomy& anatomy = reference_->settings().anatomy;
      optimize::PostureOptions posture;
      posture.equilibrium = options;
      posture.groups.push_back(coordinates_named(stance, anatomy.hip_flexion, "hip flexion"));
      posture.groups.push_back(coordinates_named(stance, anatomy.hip_adduction, "hip adduction"));
      posture.foot_yaw_coordinates = coordinates_named(stance, anatomy.hip_rotation, "hip rotation");
      // Usable as the study's posture only where the muscles hold it: the base level solves there.
      const optimize::OptimisationSettings base_settings = level_settings(variant.coactivation).optimisation;
      posture.holdable = [&](const std::vector<double>& q, std::string& why) {
        const optimize::LevelSolution base = optimize::optimise_level(stance, optimize::stance_posture(*reference_, q),
                                                                      std::vector<optimize::StiffnessTarget>{}, base_settings);
        why = base.ok ? "" : (base.message.empty() ? base.status : base.message);
        return base.ok;
      };
      posture_optimisation_ = optimize::optimise_posture(*reference_, nominal, posture);
      if (!posture_optimisation_->converged)
        throw InputError({variant.source_file, 0, "model.optimise_posture"}, posture_optimisation_->message);
      equilibrium_ = posture_optimisation_->equilibrium;
    } else {
      equilibrium_ = optimize::solve_standing_equilibrium(*reference_, nominal, options);
    }
    if (!equilibrium_.converged)
      throw InputError({variant.source_file, 0, "model.posture"},
                       fmt::format("the model cannot stand on the platform in this posture: {}", equilibrium_.message));
  } else {
    equilibrium_.converged = true;
    equilibrium_.message = "not solved ([model] solve_equilibrium = false)";
    equilibrium_.q = nominal;
  }

  const model::Model& stance = reference_->system().model();
  const rig::Anatomy& anatomy = reference_->settings().anatomy;
  joint_coordinates_ = {coordinates_named(stance, anatomy.hip_flexion, "hip flexion"),
                        coordinates_named(stance, anatomy.knee_coordinates, "knee"),
                        coordinates_named(stance, anatomy.ankle_flexion, "ankle flexion"),
                        coordinates_named(stance, {anatomy.lumbar_extension}, "lumbar extension")};
  posture_ = optimize::stance_posture(*reference_, equilibrium_.q);
  level_settings_ = level_settings(variant.coactivation);
  // Locked coordinates are held where the standing posture put them (the lean
  // moves the subtalar joints); joint actuators and reserves need their torque
  // in the simulation. Rebuilt only when either applies, so the models of a study
  // without them are the ones the equilibrium was solved on.
  const std::vector<int> actuated = optimize::joint_actuator_coordinates(posture_, level_settings_.optimisation);
  bool moved = false;
  for (int c : reference_->settings().locked_coordinates) moved = moved || equilibrium_.q[c] != nominal[c];
  if (moved || !actuated.empty()) {
    build_models(variant, model, muscle_models, nominal, {equilibrium_.q, actuated});
    posture_ = optimize::stance_posture(*reference_, equilibrium_.q);
  }
  layout_ = layout_for(variant.perturbation_duration_s);
  // On the imported model, not the stance model, whose locked coordinates have no mobility to take a moment arm about.
  grouping_ = {muscle_groups(model, equilibrium_.q), equilibrium_.q};
}

void StancePhysics::build_models(const VariantSettings& variant, const model::Model& model,
                                 const std::vector<MuscleModel>& muscle_models, const std::vector<double>& nominal,
                                 const HeldCoordinates& held) {
  auto settings = [&](MuscleModel m) {
    simulate::StanceModelSettings s = stance_settings(variant, model, m, nominal);
    s.locked_q = held.locked_q;
    s.actuated_coordinates = held.actuated;
    return s;
  };
  models_ = {};
  for (MuscleModel m : muscle_models) models_[m.index] = std::make_unique<simulate::StanceModel>(model, settings(m));
  // The first of the registry the plan uses; a plan without configurations still has a layout.
  auto first = std::find_if(models_.begin(), models_.end(), [](const auto& m) { return m != nullptr; });
  if (first == models_.end()) {
    first = models_.begin();
    *first = std::make_unique<simulate::StanceModel>(model, settings(kMuscleModels.front()));
  }
  reference_ = first->get();
}

StandingPosture StancePhysics::standing_posture() const {
  StandingPosture p;
  p.specified_q = specified_q_;
  p.q = equilibrium_.q;
  for (const model::Coordinate& c : reference_->system().model().coordinates)
    p.units.push_back(c.motion == model::MotionType::Rotational ? "rad" : "m");
  if (posture_optimisation_) {
    const optimize::PostureOptimisation& po = *posture_optimisation_;
    p.optimised = true;
    p.objective_specified_Nm2 = po.nominal_objective_Nm2;
    p.objective_Nm2 = po.objective_Nm2;
    p.note = fmt::format("{} iterations; chosen: hip flexion{}", po.iterations, po.free_groups > 1 ? ", hip adduction" : "");
    if (!po.note.empty()) p.note += "; " + po.note;
  }
  return p;
}

ResolvedLevel StancePhysics::level_settings(const CoactivationSettings& coactivation) const {
  const model::Model& stance = reference_->system().model();
  const rig::Anatomy& anatomy = reference_->settings().anatomy;
  optimize::OptimisationSettings optimisation = coactivation.optimisation;
  optimisation.actuated_coordinates = coordinates_named(stance, coactivation.actuated_coordinates, "actuated");
  for (const auto& [name, penalty] : coactivation.reserves)
    optimisation.reserve_penalties[coordinates_named(stance, {name}, "reserve").front()] = penalty;
  return {optimisation,
          coordinates_named(stance, target_joint_coordinates(anatomy, coactivation.target_joint), "target joint")};
}

simulate::TrajectoryLayout StancePhysics::layout_for(double duration_s) const {
  return simulate::trajectory_layout(*reference_, integration_, -duration_s);
}

const simulate::StanceModel* StancePhysics::stance_model(MuscleModel muscle_model) const {
  return models_.at(muscle_model.index).get();
}

const simulate::StanceModel& StancePhysics::required_model(MuscleModel muscle_model) const {
  const simulate::StanceModel* m = stance_model(muscle_model);
  if (!m) throw std::invalid_argument(fmt::format("the plan has no {} configuration: its stance model was not built", to_string(muscle_model)));
  return *m;
}

LevelOutcome StancePhysics::optimise(const Level& level) const { return optimise(level, level_settings_); }

LevelOutcome StancePhysics::optimise(const Level& level, const ResolvedLevel& settings) const {
  const auto start = Clock::now();
  count_optimisation();
  LevelOutcome out;
  try {
    std::vector<optimize::StiffnessTarget> targets;
    if (!level.is_base) {
      if (!(std::isfinite(level.target_Nm_per_rad) && level.target_Nm_per_rad > 0))
        throw std::invalid_argument(fmt::format("level {}: the target stiffness must be a positive number of Nm/rad, found {}",
                                                level.level_id, level.target_Nm_per_rad));
      if (level.joint_targets.empty()) targets.push_back({settings.target_coordinates, level.target_Nm_per_rad});
      for (const char* joint : optimize::kTargetJoints)
        if (auto it = level.joint_targets.find(joint); it != level.joint_targets.end())
          targets.push_back({coordinates_named(reference_->system().model(),
                                               target_joint_coordinates(reference_->settings().anatomy, joint), "target joint"),
                             it->second});
    }
    out = level_outcome(optimize::optimise_level(reference_->system().model(), posture_, targets, settings.optimisation));
  } catch (const std::exception& e) {
    out = LevelOutcome{};
    out.status = "exception";
    out.error = e.what();
  } catch (...) {
    out = LevelOutcome{};
    out.status = "exception";
    out.error = "unknown exception in the static optimisation";
  }
  out.wall_time_s = seconds_since(start);
  return out;
}

LevelOutcome StancePhysics::level_outcome(const optimize::LevelSolution& sol) const {
  LevelOutcome out;
  // physics.h: ok means converged, possibly to the nearest feasible stiffness
  // (status "infeasible target"; the achieved stiffness is the nearest value).
  const bool nearest = !sol.ok && sol.nearest_achievable_Nm_per_rad.has_value();
  out.ok = (sol.ok || nearest) && sol.activations.size() == posture_.path_length_m.size();
  out.status = sol.status;
  out.solver_path = sol.solver_path;
  if (!out.ok) {
    out.error = !sol.message.empty() ? sol.message : fmt::format("optimisation failed ({})", sol.status);
    if (sol.activations.size() != posture_.path_length_m.size() && sol.message.empty())
      out.error = fmt::format("optimisation gave {} activations for {} muscles ({})", sol.activations.size(),
                              posture_.path_length_m.size(), sol.status);
  }
  out.iterations = sol.iterations;
  out.objective = sol.objective;
  out.max_constraint_violation = sol.max_violation;
  out.kkt_residual = sol.kkt_residual;
  out.converged = sol.converged;
  out.muscles_at_bounds = sol.muscles_at_bounds;
  out.max_activation = sol.max_activation;
  const JointMeans hip = joint_means(sol.stiffness, joint_coordinates_[0]);
  const JointMeans knee = joint_means(sol.stiffness, joint_coordinates_[1]);
  const JointMeans ankle = joint_means(sol.stiffness, joint_coordinates_[2]);
  out.hip_stiffness_srs = hip.srs;
  out.knee_stiffness_srs = knee.srs;
  out.ankle_stiffness_srs = ankle.srs;
  out.hip_stiffness_hill = hip.hill;
  out.knee_stiffness_hill = knee.hill;
  out.ankle_stiffness_hill = ankle.hill;
  const JointMeans lumbar = joint_means(sol.stiffness, joint_coordinates_[3]);
  out.lumbar_stiffness_srs = lumbar.srs;
  out.lumbar_stiffness_hill = lumbar.hill;
  const model::Model& m = reference_->system().model();
  out.hip_stiffness_price = optimize::target_price(sol, m, joint_coordinates_[0]);
  out.knee_stiffness_price = optimize::target_price(sol, m, joint_coordinates_[1]);
  out.ankle_stiffness_price = optimize::target_price(sol, m, joint_coordinates_[2]);
  out.lumbar_stiffness_price = optimize::target_price(sol, m, joint_coordinates_[3]);
  out.muscles_near_toe_end = sol.muscles_near_toe_end;
  out.detail = optimize::level_detail(sol, m);
  out.activations = sol.activations;
  out.muscle_forces_N = sol.forces_N;
  return out;
}

simulate::InitialConditions StancePhysics::initial_conditions(MuscleModel muscle_model,
                                                              const std::vector<double>& activations) const {
  const simulate::StanceModel& m = required_model(muscle_model);
  const std::size_t muscles = std::size_t(m.muscles().muscle_count());
  if (activations.size() != muscles)
    throw std::invalid_argument(fmt::format("the level has {} activations for {} muscles", activations.size(), muscles));
  for (std::size_t i = 0; i < muscles; ++i)
    if (!(activations[i] >= 0.0 && activations[i] <= 1.0))
      throw std::invalid_argument(fmt::format("activation {} of muscle {} is not in [0, 1]", activations[i],
                                              m.system().model().muscles[i].name));
  // The joint actuators hold what the muscles and the other forces leave at the posture.
  std::vector<double> torques;
  for (const optimize::JointTorque& t : optimize::joint_actuator_torques(m.system().model(), posture_, m.settings().actuated_coordinates,
                                                                         activations, level_settings_.optimisation))
    torques.push_back(t.torque_Nm);
  if (muscle_model.entry().initial_forces == InitialForces::FibreEquilibrium || compliant_tendon_) {
    // Hill: fibre-tendon equilibrium (compliant) or nothing to set (rigid). SRS:
    // springs carrying the compliant Hill force, the optimiser's default tendon mode.
    simulate::InitialConditions ic =
        simulate::initial_conditions(m, equilibrium_.q, activations, srs_gamma_, srs_dissipation_s_per_m_);
    ic.joint_torques = std::move(torques);
    return ic;
  }
  // SRS with a rigid-tendon optimisation: simulate::initial_conditions takes the
  // compliant Hill force; the optimiser (and the rigid Hill model) used the rigid
  // one. Springs carry the latter, so both muscle models start with the forces
  // of the level (method.md 5: the same activation set and the same forces).
  const multibody::ModelSystem& ms = m.system();
  simulate::InitialConditions ic{equilibrium_.q, activations, {}, {}, std::move(torques)};
  SimTK::State s = ms.default_state();
  for (std::size_t c = 0; c < equilibrium_.q.size(); ++c) ms.set_q(s, int(c), equilibrium_.q[c]);
  ms.system().realize(s, SimTK::Stage::Position);
  for (std::size_t i = 0; i < muscles; ++i) {
    const model::Muscle& muscle = ms.model().muscles[i];
    const double length = m.muscles().paths()[i].length(s);
    const stiffness::QuasiStaticState hill =
        stiffness::quasi_static_state(muscle.thelen, activations[i], length, stiffness::TendonMode::Rigid);
    ic.srs_springs.push_back(muscle::srs_spring_from_hill(muscle.thelen, hill.state, length, srs_gamma_, srs_dissipation_s_per_m_));
  }
  return ic;
}

SimTK::State StancePhysics::initial_state(MuscleModel muscle_model, const std::vector<double>& activations,
                                          double displacement_m) const {
  return initial_state(muscle_model, activations, displacement_m, duration_s_);
}

SimTK::State StancePhysics::initial_state(MuscleModel muscle_model, const std::vector<double>& activations, double displacement_m,
                                          double duration_s) const {
  if (!std::isfinite(displacement_m))
    throw std::invalid_argument(fmt::format("the displacement must be a finite number of metres, found {}", displacement_m));
  if (!(std::isfinite(duration_s) && duration_s > 0))
    throw std::invalid_argument(fmt::format("the perturbation duration must be a positive number of seconds, found {}", duration_s));
  const simulate::StanceModel& m = required_model(muscle_model);
  SimTK::State s = simulate::initial_state(m, initial_conditions(muscle_model, activations), displacement_m);
  if (duration_s == m.settings().perturbation_duration_s) return s;
  // Another duration of the same built system: the platform starts moving at -duration.
  m.rig().set_duration(s, duration_s);
  s.setTime(-duration_s);
  const SimTK::MultibodySystem& system = m.system().system();
  system.realize(s, SimTK::Stage::Time);
  system.prescribe(s);
  system.realize(s, SimTK::Stage::Velocity);
  return s;
}

TaskOutcome StancePhysics::simulate(const Config& config, const LevelOutcome& level, double displacement_m,
                                    const std::atomic<bool>& should_stop) const {
  return simulate(config, level, displacement_m, duration_s_, should_stop);
}

TaskOutcome StancePhysics::simulate(const Config& config, const LevelOutcome& level, double displacement_m, double duration_s,
                                    const std::atomic<bool>& should_stop) const {
  const auto start = Clock::now();
  TaskOutcome out;
  try {
    if (!level.ok) throw std::invalid_argument(fmt::format("the level failed ({}): {}", level.status, level.error));
    const simulate::StanceModel& m = required_model(config.muscle_model);
    const SimTK::State initial = initial_state(config.muscle_model, level.activations, displacement_m, duration_s);
    simulate::PerturbationOutcome p = simulate::simulate_perturbation(m, initial, integration_, should_stop);
    out.ok = p.ok;
    out.error = std::move(p.error);
    static_cast<simulate::TaskMetrics&>(out) = p;
    out.integrator_steps = p.steps;
    if (out.ok && !(std::isfinite(out.time_to_fall_s) && std::isfinite(out.stability_index))) {
      out.ok = false;
      out.error = fmt::format("non-finite outcome: time to fall {} s, stability index {}", out.time_to_fall_s, out.stability_index);
    }
    if (keep_trajectories_) out.trajectory = std::move(p.trajectory);
  } catch (const std::exception& e) {
    out.ok = false;
    out.error = e.what();
  } catch (...) {
    out.ok = false;
    out.error = "unknown exception in the simulation";
  }
  out.wall_time_s = seconds_since(start);
  return out;
}

namespace {

// A study of several variants: one StancePhysics per plan variant, each level
// optimised with its own coactivation settings on its variant, each task
// simulated with its configuration's perturbation duration.
class StanceStudy final : public Study {
 public:
  StanceStudy(const StudySettings& settings, const model::Model& model) {
    for (const VariantSettings& v : settings.variants) variants_.push_back(std::make_unique<StancePhysics>(v, model, settings.muscle_models));
    for (const auto& [id, l] : settings.levels) levels_.emplace(id, LevelPlan{l.variant, variants_.at(l.variant)->level_settings(l.coactivation)});
    layout_ = variants_.front()->layout();
    for (const auto& [id, c] : settings.configs) {
      configs_.emplace(id, c);
      // The store holds every task's trajectory in one shape: the longest of them.
      layout_.max_samples = std::max(layout_.max_samples, variants_.at(c.variant)->layout_for(c.perturbation_duration_s).max_samples);
    }
  }

  const simulate::TrajectoryLayout& layout() const override { return layout_; }
  std::size_t variants_compiled() const override { return variants_.size(); }
  std::optional<StandingPosture> posture(const std::string& config_id) const override {
    return variants_[find(configs_, config_id, "configuration").variant]->standing_posture();
  }

  LevelOutcome optimise(const Level& level) const override {
    count_optimisation();
    const LevelPlan& l = find(levels_, level.level_id, "level");
    return variants_[l.variant]->optimise(level, l.settings);
  }

  MuscleGrouping muscle_grouping(const std::string& level_id) const override {
    return variants_.at(find(levels_, level_id, "level").variant)->muscle_grouping(level_id);
  }

  TaskOutcome simulate(const Config& config, const LevelOutcome& level, double displacement_m,
                       const std::atomic<bool>& should_stop) const override {
    const ConfigSettings& c = find(configs_, config.config_id, "configuration");
    return variants_[c.variant]->simulate(config, level, displacement_m, c.perturbation_duration_s, should_stop);
  }

 private:
  struct LevelPlan {
    std::size_t variant;
    ResolvedLevel settings;
  };

  template <typename T>
  static const T& find(const std::map<std::string, T, std::less<>>& map, const std::string& id, const char* what) {
    auto it = map.find(id);
    if (it == map.end()) throw std::invalid_argument(fmt::format("the study was not compiled for {} {}", what, id));
    return it->second;
  }

  std::vector<std::unique_ptr<StancePhysics>> variants_;
  std::map<std::string, LevelPlan, std::less<>> levels_;
  std::map<std::string, ConfigSettings, std::less<>> configs_;
  simulate::TrajectoryLayout layout_;
};

}  // namespace

std::unique_ptr<const Study> compile(const StudySettings& settings, const model::Model& model) {
  if (settings.variants.empty()) throw std::invalid_argument("a study has at least one variant");
  return std::make_unique<StanceStudy>(settings, model);
}

}  // namespace stancesweep::study
