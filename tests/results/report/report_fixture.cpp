#include "tests/results/report/report_fixture.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "core/model/osim_reader.h"
#include "core/rig/posture.h"
#include "core/study/muscle_groups.h"
#include "runner/plan/plan.h"
#include "runner/spec/sha256.h"
#include "runner/spec/spec_reader.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {

namespace {

constexpr double kEndTime_s = 2.0;                      // [simulation] t_end_s default
constexpr double kPerturbation_s = 0.25;                // [perturbation] duration_s default
constexpr double kOutputStep_s = 0.01;                  // 100 Hz, [simulation] output_rate_Hz default
constexpr int kMaxSamples = 227;                        // -0.25 .. 2.0 s at 100 Hz, plus the fall instant
constexpr double kBaseKneeStiffness_Nm_per_rad = 55.0;  // what the minimum-activation level achieves
constexpr double kCommittedFraction = 0.4;              // of the tasks, in plan order, in a partial store

// The base of support: a hexagon around both feet, (x, z) in metres from the platform's origin.
constexpr double kBos_m[6][2] = {{-0.09, -0.13}, {-0.09, 0.13}, {0.05, 0.16}, {0.17, 0.10}, {0.17, -0.10}, {0.05, -0.16}};
constexpr double kBosRear_m = -0.09, kBosFront_m = 0.17, kComStart_m = 0.035;

std::string spec_text(const ReportStudyShape& shape, const std::string& model) {
  return fmt::format(
      "[model]\nfile = \"{}\"\n\n[coactivation]\nlevels_Nm_per_rad = [{}]\n\n[perturbation]\ndisplacements_m = {}\n\n"
      "[output]\ntrajectories = {}\n",
      model, fmt::join(shape.knee_targets_Nm_per_rad, ", "), shape.displacements, shape.keep_trajectories);
}

results::StudyDefinition definition_of(const spec::SweepSpec& spec, const model::Model& model, bool keep_trajectories) {
  plan::Plan plan = plan::make_plan(spec);
  results::StudyDefinition study;
  study.provenance = {spec.source_file,
                      spec.source_text,
                      spec.effective_toml,
                      spec.sha256,
                      spec.overrides,
                      spec.model.resolved_file,
                      spec::sha256_hex_of_file(spec.model.resolved_file),
                      "0.1.0"};
  for (const plan::Level& l : plan.levels) study.levels.push_back({l.level_id, l.is_base, l.target_Nm_per_rad, l.is_base ? "" : "knee"});
  for (const plan::Config& c : plan.configs)
    study.configs.push_back({c.config_id, spec::to_string(c.muscle_model), plan.levels[c.level].level_id});
  for (const plan::Task& t : plan.tasks) study.tasks.push_back({t.task_id, plan.configs[t.config].config_id, t.displacement_m});
  for (const model::Muscle& m : model.muscles) study.muscle_names.push_back(m.name);
  study.keep_trajectories = keep_trajectories;
  for (const model::Coordinate& c : model.coordinates) study.trajectory_layout.coordinate_names.push_back(c.name);
  study.trajectory_layout.max_bos_vertices = 6;
  study.trajectory_layout.max_samples = kMaxSamples;
  return study;
}

const results::ConfigDefinition& config_of(const results::StudyDefinition& study, const std::string& config_id) {
  return *std::find_if(study.configs.begin(), study.configs.end(),
                       [&](const results::ConfigDefinition& c) { return c.config_id == config_id; });
}

const results::LevelDefinition& level_of(const results::StudyDefinition& study, const std::string& level_id) {
  return *std::find_if(study.levels.begin(), study.levels.end(), [&](const results::LevelDefinition& l) { return l.level_id == level_id; });
}

double knee_stiffness_of(const results::LevelDefinition& level) {
  return level.is_base ? kBaseKneeStiffness_Nm_per_rad : level.target_stiffness_Nm_per_rad;
}

// Knee-crossing muscles take up the co-activation; the rest hold the posture alone.
double coactivation_gain(const std::string& muscle) {
  for (const auto& [prefix, gain] : {std::pair{"vas_", 0.5}, std::pair{"bifemsh", 0.55}, std::pair{"bifemlh", 0.35},
                                     std::pair{"semi", 0.35}, std::pair{"rect_fem", 0.25}, std::pair{"med_gas", 0.3}})
    if (muscle.rfind(prefix, 0) == 0) return gain;
  return 0.01;
}

results::LevelResult level_result(const results::LevelDefinition& level, const model::Model& model) {
  double knee = knee_stiffness_of(level);
  results::LevelResult r;
  r.level_id = level.level_id;
  r.ok = true;
  r.opt_status = "Solve_Succeeded";
  r.iterations = 20 + static_cast<std::int64_t>(knee / 50.0);
  r.hip_stiffness_srs = 40.0 + 0.35 * knee;
  r.knee_stiffness_srs = knee;
  r.ankle_stiffness_srs = 120.0 + 0.5 * knee;
  r.hip_stiffness_hill = 0.15 * r.hip_stiffness_srs;
  r.knee_stiffness_hill = 0.15 * knee;
  r.ankle_stiffness_hill = 0.15 * r.ankle_stiffness_srs;
  for (std::size_t m = 0; m < model.muscles.size(); ++m) {
    double resting = 0.01 + 0.004 * static_cast<double>((m * 37) % 11);
    double a = std::min(1.0, resting + coactivation_gain(model.muscles[m].name) * knee / 1000.0);
    r.activations.push_back(a);
    r.tendon_forces_N.push_back(a * model.muscles[m].thelen.max_isometric_force);
  }
  r.max_activation = *std::max_element(r.activations.begin(), r.activations.end());
  r.objective = 0.0;
  for (double a : r.activations) r.objective += a * a;
  r.max_constraint_violation = 1e-10;
  r.wall_time_s = 1.5;
  return r;
}

double time_to_fall_s(const std::string& muscle_model, double knee_Nm_per_rad, double displacement_m) {
  double critical_m = 0.09 + 1.6e-4 * knee_Nm_per_rad + (muscle_model == "srs" ? 0.05 : 0.0);
  if (displacement_m < 0) critical_m *= 0.8;  // backward perturbations topple sooner
  return -0.2 + 2.5 / (1.0 + std::exp((std::abs(displacement_m) - critical_m) / 0.02));
}

double stability_index(double t_s) {
  return t_s <= 0 ? 0.0 : t_s >= kEndTime_s ? 1.0 : 1.0 - std::exp(-t_s * t_s);
}

double platform_m(double t_s, double displacement_m) {
  if (t_s >= 0) return displacement_m;
  double u = (t_s + kPerturbation_s) / kPerturbation_s;
  return displacement_m * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

// The COM ahead of the BOS centre, relative to the platform: a fall drifts it
// linearly onto the edge it crosses at the time-to-fall; a stand settles.
double com_over_platform_m(double t_s, double displacement_m, bool fell, double fall_s) {
  if (!fell) return kComStart_m - 0.2 * displacement_m * std::exp(-3.0 * (t_s + kPerturbation_s));
  double edge_m = displacement_m >= 0 ? kBosRear_m : kBosFront_m;
  return kComStart_m + (edge_m - kComStart_m) * (t_s + kPerturbation_s) / (fall_s + kPerturbation_s);
}

simulate::Trajectory trajectory_of(const results::StudyDefinition& study, double displacement_m, bool fell, double fall_s) {
  simulate::Trajectory t;
  double end_s = fell ? fall_s : kEndTime_s;
  for (int k = 0; - kPerturbation_s + k * kOutputStep_s < end_s - 1e-12; ++k) t.time_s.push_back(-kPerturbation_s + k * kOutputStep_s);
  t.time_s.push_back(end_s);
  t.samples = t.time_s.size();
  std::size_t coordinates = study.trajectory_layout.coordinate_names.size();
  t.q.assign(t.samples * coordinates, 0.0);
  t.u.assign(t.samples * coordinates, 0.0);
  t.com_velocity_m_per_s.assign(t.samples * 3, 0.0);
  for (double time : t.time_s) {
    double p = platform_m(time, displacement_m);
    t.platform_m.push_back(p);
    t.com_m.insert(t.com_m.end(), {p + com_over_platform_m(time, displacement_m, fell, fall_s), 0.95, 0.004 * std::sin(4.0 * time)});
    for (const auto& vertex : kBos_m) t.bos_m.insert(t.bos_m.end(), {p + vertex[0], vertex[1]});
    t.bos_vertices.push_back(6);
    t.contact_force_N.insert(t.contact_force_N.end(), {0.0, 735.0, 0.0});
    t.cop_m.insert(t.cop_m.end(), {p + 0.04, 0.0, 0.0});
  }
  return t;
}

results::TaskResult task_result(const results::StudyDefinition& study, const results::TaskDefinition& task) {
  const results::ConfigDefinition& config = config_of(study, task.config_id);
  const results::LevelDefinition& level = level_of(study, config.level_id);
  double fall_s = time_to_fall_s(config.muscle_model, knee_stiffness_of(level), task.displacement_m);
  results::TaskResult r;
  r.task_id = task.task_id;
  r.ok = true;
  r.fell = fall_s < kEndTime_s;
  r.time_to_fall_s = r.fell ? fall_s : kEndTime_s;
  r.stability_index = stability_index(r.time_to_fall_s);
  r.wall_time_s = 3.0;
  r.integrator_steps = 4000;
  if (study.keep_trajectories) r.trajectory = trajectory_of(study, task.displacement_m, r.fell, r.time_to_fall_s);
  return r;
}

void make_failed(results::TaskResult& r) {
  results::TaskResult failed;
  failed.task_id = r.task_id;
  failed.error = "integrator failed: step size below the minimum at t = 0.41 s";
  failed.wall_time_s = 12.0;
  failed.integrator_steps = 900;
  r = std::move(failed);
}

}  // namespace

std::string bundled_model() {
  return source_path("models/gait2354.osim");
}

std::string shell_quoted(const std::string& text) {
  return "'" + text + "'";
}

SyntheticStudy make_synthetic_study(const std::string& folder, const ReportStudyShape& shape) {
  std::string model_file = shape.model_file.empty() ? bundled_model() : shape.model_file;
  std::string spec_file = folder + "/study.toml";
  write_text(spec_file, spec_text(shape, model_file));
  spec::SweepSpec spec = spec::read_spec_file(spec_file);
  model::Model model = model::read_osim_file(model_file);
  SyntheticStudy s{folder + "/study.h5", definition_of(spec, model, shape.keep_trajectories), {}, {}};
  if (shape.store_muscle_groups) {
    // Every level at the nominal posture, as the dry study stores them.
    std::vector<double> posture = rig::initial_posture(model, spec.model.posture, spec.model.posture_overrides);
    std::vector<study::MuscleGroup> groups = study::muscle_groups(model, posture);
    results::MuscleGroupsDefinition& g = s.definition.muscle_groups;
    for (const study::MuscleGroup& group : groups) g.group_names.push_back(group.key());
    g.min_moment_arm_m = study::kMinGroupMomentArm_m;
    for (const results::LevelDefinition& l : s.definition.levels) {
      g.level_ids.push_back(l.level_id);
      for (const study::MuscleGroup& group : groups)
        for (const std::string& muscle : s.definition.muscle_names)
          g.membership.push_back(std::find(group.muscles.begin(), group.muscles.end(), muscle) != group.muscles.end() ? 1 : 0);
      // The posture is stored per coordinate of the definition (this one names none).
      if (s.definition.coordinate_names.size() == posture.size()) g.posture_q.insert(g.posture_q.end(), posture.begin(), posture.end());
    }
  }
  for (const results::LevelDefinition& l : s.definition.levels) s.levels.push_back(level_result(l, model));
  for (const results::TaskDefinition& t : s.definition.tasks) s.tasks.push_back(task_result(s.definition, t));
  return s;
}

SyntheticStudy write_complete_store(const std::string& folder, const ReportStudyShape& shape) {
  SyntheticStudy s = make_synthetic_study(folder, shape);
  results::Store store = results::Store::create(s.store_path, s.definition);
  store.commit_levels(s.levels);
  store.commit_tasks(s.tasks);
  return s;
}

SyntheticStudy write_partial_store(const std::string& folder, const ReportStudyShape& shape) {
  SyntheticStudy s = make_synthetic_study(folder, shape);
  results::Store store = results::Store::create(s.store_path, s.definition);
  const std::string highest = s.definition.levels.back().level_id;
  std::vector<results::LevelResult> levels(s.levels.begin(), s.levels.end() - 1);
  store.commit_levels(levels);
  std::vector<results::TaskResult> tasks;
  std::size_t committed = static_cast<std::size_t>(kCommittedFraction * static_cast<double>(s.tasks.size()));
  for (std::size_t i = 0; i < committed; ++i)
    if (config_of(s.definition, s.definition.tasks[i].config_id).level_id != highest) tasks.push_back(s.tasks[i]);
  make_failed(tasks.at(3));
  make_failed(tasks.at(7));
  store.commit_tasks(tasks);
  return s;
}

}  // namespace stancesweep::test
