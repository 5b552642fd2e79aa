#pragma once
// Joint stiffness of a model's muscles about one coordinate at a state (method.md 4):
// k = -d tau / d q with tau the muscles' net generalized force at q, activations, the
// other coordinates and (SRS) spring resting lengths held; positive = restoring.
// Units: N m/rad for a rotational coordinate (N/m for a translational one).
//
// - analytical: k = sum_i r_i^2 k_MT_i - sum_i (dr_i/dq) F_i, r_i from
//   MusclePath::moment_arms, dr_i/dq by a central difference of those exact moment arms;
// - numerical: central difference of sum_i F_i(l_i(q)) r_i(q) over q -+ dq, each muscle
//   re-equilibrated quasi-statically at its perturbed length (Hill), or its SRS spring
//   (fixed at its initial state from the Hill muscle) in series with the tendon.
//
// Speeds play no part (quasi-static, zero path speeds). Both functions read the system,
// the paths and the state and work on copies: safe from many threads at once.
// docs/stiffness.md states the definitions, what is held and the verification.
#include <string>
#include <vector>

#include "core/muscle/srs.h"
#include "core/stiffness/path_stiffness.h"
#include "core/stiffness/quasi_static_muscle.h"

namespace stancesweep::stiffness {

enum class MuscleStiffness {
  Hill,  // k_MT_hill: the Hill muscle's own musculotendon stiffness (OpenSim's muscle stiffness)
  Srs,   // k_MT_srs = k_M k_T / (k_M + k_T), k_M = gamma f_M / l_M_opt from the Hill muscle
};

enum class ForceTerm {
  TendonForce,       // F_i = tendon force (active and passive fibre force)
  ActiveFiberForce,  // F_i = active fibre force along the tendon only (analytical method only)
};

struct JointStiffnessOptions {
  MuscleStiffness muscle_stiffness = MuscleStiffness::Hill;
  TendonMode tendon = TendonMode::Compliant;
  ForceTerm force = ForceTerm::TendonForce;
  double srs_gamma = muscle::kDefaultSrsGamma;
  double moment_arm_step = 1e-5;  // analytical: rad (m), central difference of the moment arms
  double perturbation = 1e-6;     // numerical: dq, rad (m)
  double length_step_m = 1e-6;    // numerical: reported k_MT as the element's dF/dl over l -+ this
};

// One muscle's share. The numerical method reports the central differences it used:
// dr/dq over q -+ dq, and k_MT of the held element over l -+ length_step_m.
struct MuscleContribution {
  int muscle = -1;                                // model muscle index
  double activation = 0.0;                        // as the muscle uses it (clamped to its range)
  double moment_arm_m = 0.0;                      // r = -dl/dq
  double moment_arm_derivative_m_per_rad = 0.0;   // dr/dq (NaN at a conditional switch)
  double tendon_force_N = 0.0;                    // F of the -dr/dq F term (the Hill muscle's)
  double musculotendon_stiffness_N_per_m = 0.0;   // k_MT
  double contribution_Nm_per_rad = 0.0;           // r^2 k_MT - (dr/dq) F (NaN at a conditional switch)
};

struct JointStiffness {
  int coordinate = -1;
  double stiffness_Nm_per_rad = 0.0;  // NaN unless defined()
  std::vector<MuscleContribution> muscles;   // one per path, in the order of `paths`
  std::vector<ConditionalSwitch> switches;   // conditional points switching within the step
  std::vector<std::string> failures;         // muscles whose equilibrium failed, with the reason

  bool at_conditional_switch() const { return !switches.empty(); }
  bool defined() const { return switches.empty() && failures.empty(); }
  // Every problem, one per line; empty when defined().
  std::string warning() const;
};

// `activations` has one value per path (in the order of `paths`). Throws
// std::invalid_argument for a wrong count, and (numerical) for ForceTerm::ActiveFiberForce,
// which has no element to perturb.
JointStiffness analytical_joint_stiffness(const multibody::ModelSystem& system,
                                          const std::vector<path::MusclePath>& paths, const SimTK::State& state,
                                          int coordinate, const std::vector<double>& activations,
                                          const JointStiffnessOptions& options = {});

JointStiffness numerical_joint_stiffness(const multibody::ModelSystem& system,
                                         const std::vector<path::MusclePath>& paths, const SimTK::State& state,
                                         int coordinate, const std::vector<double>& activations,
                                         const JointStiffnessOptions& options = {});

}  // namespace stancesweep::stiffness
