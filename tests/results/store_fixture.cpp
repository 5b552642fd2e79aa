#include "tests/results/store_fixture.h"

#include <fmt/format.h>

#include <bit>
#include <cmath>

namespace stancesweep::test {

std::int64_t task_id_for(const std::string& config_id, double displacement_m) {
  // FNV-1a over the id and the displacement's shortest decimal form.
  std::uint64_t hash = 1469598103934665603ull;
  for (char c : fmt::format("{}|{}", config_id, displacement_m)) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return static_cast<std::int64_t>(hash >> 1);
}

results::StudyDefinition make_study(const StudyShape& shape) {
  results::StudyDefinition study;
  study.provenance = {"study.toml", "# a study\n[perturbation]\n", "[perturbation]\ndisplacements = [0.1]\n",
                      "5f2b7c1e9d", {"simulation.t_end=1.5", "output.muscle_forces=true"}, "models/gait2354.osim",
                      "a1b2c3d4", "0.1.0-test"};
  study.muscle_names = {"soleus_r", "gasmed_r", "vasti_r"};
  study.levels.push_back({"base", true, results::kNotANumber, ""});
  for (double k : shape.knee_targets_Nm_per_rad) study.levels.push_back({fmt::format("k{}", k), false, k, "knee"});
  for (const char* model : {"hill", "srs"})
    for (const results::LevelDefinition& level : study.levels) {
      std::string config = fmt::format("{}-{}", model, level.level_id);
      study.configs.push_back({config, model, level.level_id});
      for (double d : shape.displacements_m) study.tasks.push_back({task_id_for(config, d), config, d});
    }
  study.coordinate_names = {"knee_angle_r", "pelvis_tx", "lumbar_extension"};
  study.keep_trajectories = shape.keep_trajectories;
  study.trajectory_layout = {{"knee_angle_r", "pelvis_tx"}, study.muscle_names, 4, shape.max_samples, true};
  // Knee groups at each level's posture: gasmed flexes, vasti extend; the posture is the level's row number.
  study.muscle_groups.group_names = {"knee_flexors", "knee_extensors"};
  study.muscle_groups.min_moment_arm_m = 1e-3;
  for (std::size_t l = 0; l < study.levels.size(); ++l) {
    study.muscle_groups.level_ids.push_back(study.levels[l].level_id);
    study.muscle_groups.membership.insert(study.muscle_groups.membership.end(), {0, 1, 0, 0, 0, 1});
    study.muscle_groups.posture_q.insert(study.muscle_groups.posture_q.end(), {-0.28, 0.01 * double(l), 0.0});
  }
  return study;
}

namespace {

// A value in [0, 1) drawn from an id, so results differ from task to task.
double fraction(std::int64_t id, int salt) {
  std::uint64_t x = static_cast<std::uint64_t>(id) * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(salt) * 0xBF58476D1CE4E5B9ull;
  x ^= x >> 31;
  return static_cast<double>(x % 1000003) / 1000003.0;
}

simulate::Trajectory trajectory_for(const results::StudyDefinition& study, std::int64_t id) {
  const simulate::TrajectoryLayout& layout = study.trajectory_layout;
  simulate::Trajectory t;
  t.samples = 1 + static_cast<std::size_t>(fraction(id, 9) * layout.max_samples);
  std::size_t n = t.samples, c = layout.coordinate_names.size(), v = static_cast<std::size_t>(layout.max_bos_vertices);
  auto fill = [&](std::vector<double>& values, std::size_t count, int salt) {
    for (std::size_t i = 0; i < count; ++i) values.push_back(fraction(id, salt + static_cast<int>(i)) - 0.5);
  };
  fill(t.time_s, n, 10);
  fill(t.q, n * c, 20);
  fill(t.u, n * c, 40);
  fill(t.com_m, n * 3, 60);
  fill(t.com_velocity_m_per_s, n * 3, 80);
  fill(t.platform_m, n, 100);
  fill(t.bos_m, n * v * 2, 120);
  for (std::size_t i = 0; i < n; ++i) t.bos_vertices.push_back(static_cast<int>(i % (v + 1)));
  fill(t.contact_force_N, n * 3, 200);
  fill(t.cop_m, n * 3, 220);
  fill(t.muscle_force_N, n * layout.muscle_names.size(), 240);
  return t;
}

}  // namespace

results::TaskResult result_for(const results::StudyDefinition& study, const results::TaskDefinition& task) {
  results::TaskResult r;
  r.task_id = task.task_id;
  r.ok = fraction(task.task_id, 1) > 0.1;  // about one task in ten fails
  r.error = r.ok ? "" : fmt::format("integrator failed at t = {} s", fraction(task.task_id, 2));
  r.time_to_fall_s = r.ok ? 2.5 * fraction(task.task_id, 3) - 0.25 : results::kNotANumber;
  r.stability_index = r.ok ? fraction(task.task_id, 4) : results::kNotANumber;
  r.fell = fraction(task.task_id, 5) > 0.5;
  r.wall_time_s = 10.0 * fraction(task.task_id, 6);
  r.integrator_steps = static_cast<std::int64_t>(1e5 * fraction(task.task_id, 7));
  if (r.ok) {
    r.fall_mode = !r.fell ? "standing" : fraction(task.task_id, 8) > 0.5 ? "knee-hip" : "lumbar";
    r.fall_coordinate = study.coordinate_names[task.task_id % 3 < 0 ? 0 : std::size_t(task.task_id % 3)];
    r.fall_coordinate_excursion = fraction(task.task_id, 9) - 0.5;
    r.fall_side = r.fell ? (fraction(task.task_id, 10) > 0.5 ? "heel" : "toe") : "";
    r.fall_platform_m = r.fell ? task.displacement_m * fraction(task.task_id, 11) : results::kNotANumber;
    r.feedback_onset_s = fraction(task.task_id, 12) > 0.3 ? 0.05 + 0.2 * fraction(task.task_id, 13) : results::kNotANumber;
    r.peak_excitation = fraction(task.task_id, 14);
    for (std::size_t c = 0; c < study.coordinate_names.size(); ++c) {
      r.coordinate_excursion.push_back(fraction(task.task_id, 20 + int(c)) - 0.5);
      r.coordinate_excursion_time_s.push_back(2.0 * fraction(task.task_id, 30 + int(c)) - 0.25);
    }
  }
  if (study.keep_trajectories) r.trajectory = trajectory_for(study, task.task_id);
  return r;
}

results::LevelResult result_for(const results::StudyDefinition& study, const results::LevelDefinition& level) {
  std::int64_t id = task_id_for(level.level_id, 0.0);
  results::LevelResult r;
  r.level_id = level.level_id;
  r.ok = level.level_id != "k300";  // one level fails to converge
  r.opt_status = r.ok ? "Solve_Succeeded" : "Infeasible_Problem_Detected";
  r.error = r.ok ? "" : "the stiffness target is out of reach";
  r.iterations = 10 + static_cast<std::int64_t>(100 * fraction(id, 1));
  r.objective = fraction(id, 2);
  r.max_constraint_violation = 1e-9 * fraction(id, 3);
  r.max_activation = fraction(id, 4);
  r.hip_stiffness_srs = 100 * fraction(id, 5);
  r.knee_stiffness_srs = 100 * fraction(id, 6);
  r.ankle_stiffness_srs = 100 * fraction(id, 7);
  r.hip_stiffness_hill = 10 * fraction(id, 8);
  r.knee_stiffness_hill = 10 * fraction(id, 9);
  r.ankle_stiffness_hill = 10 * fraction(id, 10);
  for (std::size_t m = 0; m < study.muscle_names.size(); ++m) {
    r.activations.push_back(fraction(id, 20 + static_cast<int>(m)));
    r.tendon_forces_N.push_back(1000 * fraction(id, 40 + static_cast<int>(m)));
    r.detail.normalised_tendon_force.push_back(fraction(id, 60 + static_cast<int>(m)));
    r.detail.muscle_position.push_back(double((m + static_cast<std::size_t>(4 * fraction(id, 90))) % 4));
  }
  for (std::size_t c = 0; c < study.coordinate_names.size(); ++c) {
    r.detail.equilibrium_price.push_back(c == 1 ? NAN : 1e-3 * fraction(id, 70 + static_cast<int>(c)));  // pelvis_tx: the root, no row
    r.detail.stiffness_price.push_back(c == 0 && !level.is_base ? 1e-2 * fraction(id, 80) : NAN);
  }
  r.wall_time_s = fraction(id, 11);
  return r;
}

std::vector<results::TaskResult> results_for_tasks(const results::StudyDefinition& study) {
  std::vector<results::TaskResult> out;
  for (const results::TaskDefinition& task : study.tasks) out.push_back(result_for(study, task));
  return out;
}

std::vector<results::LevelResult> results_for_levels(const results::StudyDefinition& study) {
  std::vector<results::LevelResult> out;
  for (const results::LevelDefinition& level : study.levels) out.push_back(result_for(study, level));
  return out;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

}  // namespace stancesweep::test
