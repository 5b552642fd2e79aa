#include "runner/execute/simulation_json.h"

#include "runner/spec/sweep_spec.h"

namespace stancesweep::execute {

namespace {

using json = nlohmann::ordered_json;

json stiffness_json(double hip, double knee, double ankle) { return {{"hip", hip}, {"knee", knee}, {"ankle", ankle}}; }

json per_muscle(const std::vector<std::string>& names, const std::vector<double>& values) {
  json out = json::object();
  for (std::size_t m = 0; m < names.size() && m < values.size(); ++m) out[names[m]] = values[m];
  return out;
}

json level_json(const runner::LevelOutcome& l, const simulate::TrajectoryLayout& layout) {
  return {{"ok", l.ok},
          {"status", l.status},
          {"error", l.error},
          {"iterations", l.iterations},
          {"objective", l.objective},
          {"max_constraint_violation", l.max_constraint_violation},
          {"max_activation", l.max_activation},
          {"achieved_stiffness_srs_Nm_per_rad", stiffness_json(l.hip_stiffness_srs, l.knee_stiffness_srs, l.ankle_stiffness_srs)},
          {"achieved_stiffness_hill_Nm_per_rad", stiffness_json(l.hip_stiffness_hill, l.knee_stiffness_hill, l.ankle_stiffness_hill)},
          {"activations", per_muscle(layout.muscle_names, l.activations)},
          {"tendon_forces_N", per_muscle(layout.muscle_names, l.muscle_forces_N)},
          {"wall_time_s", l.wall_time_s}};
}

template <typename T>
json rows(const std::vector<T>& values, std::size_t samples) {
  json out = json::array();
  if (samples == 0) return out;
  std::size_t width = values.size() / samples;
  for (std::size_t i = 0; i < samples; ++i)
    out.push_back(width == 1 ? json(values[i]) : json(std::vector<T>(values.begin() + i * width, values.begin() + (i + 1) * width)));
  return out;
}

json trajectory_json(const simulate::Trajectory& t, const simulate::TrajectoryLayout& layout) {
  std::size_t n = t.samples;
  json out = {{"samples", n},
              {"coordinate_names", layout.coordinate_names},
              {"time_s", t.time_s},
              {"q", rows(t.q, n)},
              {"u", rows(t.u, n)},
              {"com_m", rows(t.com_m, n)},
              {"com_velocity_m_per_s", rows(t.com_velocity_m_per_s, n)},
              {"platform_m", t.platform_m},
              {"bos_vertices", t.bos_vertices},
              {"bos_m", rows(t.bos_m, n)},
              {"contact_force_N", rows(t.contact_force_N, n)},
              {"cop_m", rows(t.cop_m, n)}};
  if (!t.muscle_force_N.empty()) {
    out["muscle_names"] = layout.muscle_names;
    out["muscle_force_N"] = rows(t.muscle_force_N, n);
  }
  return out;
}

// A failed simulation has no outcome: null, as the store leaves it unset.
json outcome_or_null(bool ok, auto value) { return ok ? json(value) : json(nullptr); }

json task_json(const runner::TaskOutcome& t, const simulate::TrajectoryLayout& layout) {
  return {{"ok", t.ok},
          {"error", t.error},
          {"time_to_fall_s", outcome_or_null(t.ok, t.time_to_fall_s)},
          {"fell", outcome_or_null(t.ok, t.fell)},
          {"stability_index", outcome_or_null(t.ok, t.stability_index)},
          {"wall_time_s", t.wall_time_s},
          {"integrator_steps", t.integrator_steps},
          {"trajectory", trajectory_json(t.trajectory, layout)}};
}

}  // namespace

json simulation_json(const plan::Plan& plan, const plan::Config& config, double displacement_m, const simulate::TrajectoryLayout& layout,
                     const runner::LevelOutcome& level, const runner::TaskOutcome* task) {
  // The 63-bit id as text: JSON readers that hold numbers as doubles would round it.
  json out = {{"task_id", std::to_string(plan::task_id_for(config.config_id, displacement_m))},
              {"config_id", config.config_id},
              {"muscle_model", spec::to_string(config.muscle_model)},
              {"level_id", plan.levels[config.level].level_id},
              {"displacement_m", displacement_m},
              {"level", level_json(level, layout)},
              {"task", task ? task_json(*task, layout) : json(nullptr)}};
  return out;
}

}  // namespace stancesweep::execute
