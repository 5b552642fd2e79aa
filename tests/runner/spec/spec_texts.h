#pragma once
// Specification texts the spec tests share: the smallest valid one, and one that
// sets every key; and how they read them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/common/input_error.h"
#include "runner/spec/spec_reader.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {

inline const std::string kSpecName = "/studies/spec.toml";  // display name only; no file is read

inline spec::SweepSpec read(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return spec::read_spec_text(text, kSpecName, overrides);
}

// The error reading `text` gives; a test failure when it reads.
inline InputError read_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    read(text, overrides);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "the specification was accepted:\n" << text;
  return InputError({}, "");
}

inline std::string reference_model_file() { return reference_model("gait2354_simbody.osim"); }

inline std::string minimal_spec_text() {
  return "[model]\n"
         "file = \"" + reference_model_file() + "\"\n"
         "\n"
         "[perturbation]\n"
         "displacements_m = [-0.1, 0.0, 0.1]\n";
}

// Every key of docs/specification.md, each away from its default wherever the
// rules allow (profile has one value; muscle_forces needs trajectories), axes sorted.
inline std::string full_spec_text() {
  return R"([model]
file = ")" + reference_model_file() + R"("
posture = "model-default"
solve_equilibrium = false
com_over_bos = "none"
optimise_posture = true

[model.posture_overrides]
knee_angle_r = -20.0
pelvis_ty = 0.95

[rig.platform]
size_m = 1.5
thickness_m = 0.05

[rig.contact]
stiffness = 2.0e7
dissipation = 1.0
static_friction = 0.8
dynamic_friction = 0.7
viscous_friction = 0.5
transition_velocity = 0.2

[[rig.contact.spheres]]
name = "heel_r"
body = "calcn_r"
location_m = [0.01, -0.01, 0.0]
radius_m = 0.03

[[rig.contact.spheres]]
name = "toe_r"
body = "toes_r"
location_m = [0.05, -0.01, 0.01]
radius_m = 0.015

[rig.bushings.knee]
enabled = false
rotational_stiffness_Nm_per_rad = [1.0, 2.0, 3.0]
rotational_damping_Nms_per_rad = [0.1, 0.2, 0.3]
translational_stiffness_N_per_m = [100.0, 200.0, 300.0]
translational_damping_Ns_per_m = [1.0, 2.0, 3.0]

[rig.bushings.back]
enabled = false
rotational_stiffness_Nm_per_rad = [40.0, 40.0, 5.0]
rotational_damping_Nms_per_rad = [2.0, 2.0, 0.5]
translational_stiffness_N_per_m = [10.0, 20.0, 30.0]
translational_damping_Ns_per_m = [0.5, 0.5, 0.5]

[rig.limits.knee]
enabled = false
upper_limit_deg = 0.0
lower_limit_deg = -100.0
upper_stiffness_Nm_per_deg = 30.0
lower_stiffness_Nm_per_deg = 15.0
damping_Nms_per_deg = 0.5
transition_deg = 5.0

[rig.limits.lumbar]
enabled = false
upper_limit_deg = 20.0
lower_limit_deg = -30.0
upper_stiffness_Nm_per_deg = 25.0
lower_stiffness_Nm_per_deg = 25.0
damping_Nms_per_deg = 0.3
transition_deg = 8.0

[muscles]
models = ["srs", "hill"]
tendon = "rigid"
srs_gamma = 20.0
srs_dissipation = 0.1
activation_dynamics = true

[coactivation]
target_joint = "ankle"
levels_Nm_per_rad = [100.5, 400.0]
include_base = false
activation_exponent = 3.0
min_activation = 0.02
stiffness_estimate = "hill"
reserve_actuators = true
reserve_penalty = 10.0
tolerance = 1.0e-8
max_iterations = 500

[perturbation]
displacements_m = [-0.1, 0.1]
duration_s = 0.3
profile = "quintic"

[simulation]
t_end_s = 3.0
integrator = "cpodes"
accuracy = 1.0e-7
max_step_s = 0.02
output_rate_Hz = 200.0
wall_clock_limit_s = 60.0

[output]
trajectories = false
muscle_forces = false
)";
}

}  // namespace stancesweep::test
