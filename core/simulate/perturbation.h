#pragma once
// One perturbation simulation (method.md 6): from t = -duration the platform
// moves by D, muscles hold their activations, and the run stops when the COM's
// projection leaves the base of support (located by event localisation) or at
// t_end, standing. A blow-up is a failed outcome with the reason, never a crash.
#include <atomic>
#include <string>
#include <vector>

#include "core/muscle/hill_srs.h"
#include "core/muscle/srs.h"
#include "core/simulate/stance_model.h"
#include "core/simulate/task_metrics.h"
#include "core/simulate/trajectory.h"

namespace stancesweep::simulate {

// Per-task inputs, all placed in the State.
struct InitialConditions {
  std::vector<double> q;                       // every model coordinate (rad or m); speeds start at zero
  std::vector<double> activations;             // per muscle
  std::vector<double> fiber_lengths_m;         // compliant Hill muscles
  std::vector<muscle::SrsSpring> srs_springs;  // SRS muscles
  std::vector<double> joint_torques;           // the model's joint actuators (StanceModel::joint_torques), held constant; empty: zero
  std::vector<muscle::ShortRangeStiffness> short_range{};  // Hill muscles with short-range stiffness
};

// Hill: fibres in fibre-tendon equilibrium at the posture (zero speed); SRS:
// springs carrying the Hill muscle's force there (method.md 3.2); Hill with
// short-range stiffness: both, the short-range springs set from the Hill state
// (compliant or rigid tendon, as the model simulates it). Throws
// std::runtime_error naming the muscle if an equilibrium cannot be found.
InitialConditions initial_conditions(const StanceModel& model, const std::vector<double>& q,
                                     const std::vector<double>& activations, double srs_gamma,
                                     double srs_dissipation_s_per_m);

SimTK::State initial_state(const StanceModel& model, const InitialConditions& ic, double displacement_m);

struct IntegrationSettings {
  std::string integrator = "rk-merson";
  double accuracy = 1e-9;
  double max_step_s = 0.01;
  double t_end_s = 2.0;
  double output_rate_Hz = 100.0;
  double wall_clock_limit_s = 900.0;
  bool record_trajectory = true;
  bool record_muscle_forces = false;
};

// Integrator names the settings accept (docs/specification.md).
const std::vector<std::string>& integrator_names();

// The metrics (time_to_fall_s: fall_time_s, or t_end when standing) and how the run went.
struct PerturbationOutcome : TaskMetrics {
  bool ok = false;
  std::string error;             // why a failed run failed
  double fall_time_s = 0.0;      // simulation time of the fall (midpoint of the event window)
  double fall_time_uncertainty_s = 0.0;  // half the localisation window
  long steps = 0, attempted_steps = 0, realizations = 0;
  double wall_time_s = 0.0;
  Trajectory trajectory;
};

PerturbationOutcome simulate_perturbation(const StanceModel& model, const SimTK::State& initial,
                                          const IntegrationSettings& settings, const std::atomic<bool>& cancel);

// Trajectory shapes for a model (max_samples from the settings and start time).
TrajectoryLayout trajectory_layout(const StanceModel& model, const IntegrationSettings& settings, double t_start_s);

}  // namespace stancesweep::simulate
