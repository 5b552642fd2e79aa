#pragma once
// The posture optimisation of method.md 2.2: the knee stays at its given angle;
// hip flexion, adduction and rotation (both legs alike) are chosen to minimise
// the sum of squared joint torques the model needs to stand (the generalized
// forces of gravity, contact, bushings and limits at every balanced
// coordinate), subject to what the standing equilibrium guarantees at every
// trial posture: the root carries no net force or tipping moment (pelvis
// residual zero, so the centre of pressure is under the COM), the COM is over
// the BOS centroid (the lean at the ankles), and the feet are flat (ankle and
// subtalar angles). The pelvis tilt, list and height follow from those.
// docs/optimisation.md, "Posture optimisation".
#include <string>
#include <vector>

#include "core/optimize/standing_equilibrium.h"
#include "core/simulate/stance_model.h"

namespace stancesweep::optimize {

struct PostureOptions {
  // With com_over_bos_centroid and the lean and foot roll coordinates set.
  EquilibriumOptions equilibrium;
  // Root residual of every trial's equilibrium (N or N m): near the optimum the
  // equilibrium's Newton method stalls at about 1e-10 N, the default tolerance,
  // on some trials; 1e-9 N is 1.3e-12 of gait2354's weight.
  double equilibrium_tolerance = 1e-9;
  // The chosen angles: each group moves by one common change (a joint's
  // coordinate in both legs).
  std::vector<std::vector<int>> groups;
  // Relative decrease of the objective below which the search stops (method.md
  // 2.2: 1e-14), and its iteration limit.
  double tolerance = 1e-14;
  int max_iterations = 100;
};

struct PostureOptimisation {
  bool converged = false;
  std::string message;
  int iterations = 0;
  StandingEquilibrium equilibrium;        // at the optimum: q is the optimised posture
  std::vector<double> changes_rad;        // per group, optimum minus nominal
  double objective_Nm2 = 0.0;             // sum of squared joint torques at the optimum
  double nominal_objective_Nm2 = 0.0;     // the same with the nominal hip angles
  std::vector<int> torque_coordinates;    // the balanced coordinates whose torques are summed
  std::vector<double> torques_Nm;         // their torques at the optimum
};

// Starts from `nominal_q` (its knee angle is kept). Every trial posture is a
// solved standing equilibrium; a trial whose equilibrium fails is rejected.
PostureOptimisation optimise_posture(const simulate::StanceModel& model, const std::vector<double>& nominal_q,
                                     const PostureOptions& options);

}  // namespace stancesweep::optimize
