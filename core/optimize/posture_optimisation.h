#pragma once
// The posture optimisation of method.md 2.2: the knee stays at its given angle;
// the angles the standing constraints leave free (groups of coordinates moved
// together, both legs alike: hip flexion and adduction) are chosen to minimise
// the sum of squared joint torques the model needs to stand (the generalized
// forces of gravity, contact, bushings and limits at every balanced
// coordinate). The constraints fix the others at every trial posture: the feet
// stand as in the specified posture (flat, and with their toe-out: the ankle,
// subtalar and, with foot_yaw_coordinates, hip rotation angles turn each foot
// back to its orientation there), the root carries no net force or tipping
// moment (pelvis residual zero, so the centre of pressure is under the COM;
// pelvis height and list), and the COM is over the BOS centroid (the lean at the
// ankles: pelvis tilt, ankle and subtalar). docs/optimisation.md, "Posture
// optimisation".
#include <functional>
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
  // One per leg, in the order of equilibrium.lean_coordinates (hip rotation):
  // solved with the ankle and subtalar so that each foot keeps its yaw (toe-out)
  // as well as its pitch and roll. Empty: the yaw is free.
  std::vector<int> foot_yaw_coordinates;
  // Whether the muscles can hold a posture (the study's base level solves
  // there; `why` says why not). When the optimum is not holdable, the last group
  // is kept at its given angle and the search repeated with the others. Empty:
  // every optimum is accepted.
  std::function<bool(const std::vector<double>& q, std::string& why)> holdable;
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
  std::vector<double> changes_rad;        // per chosen group, optimum minus nominal
  int free_groups = 0;                    // the first free_groups of PostureOptions::groups were chosen
  std::string note;                       // why the others were kept as given; empty if none was
  double objective_Nm2 = 0.0;             // sum of squared joint torques at the optimum
  double nominal_objective_Nm2 = 0.0;     // the same with the nominal hip angles
  std::vector<int> torque_coordinates;    // the balanced coordinates whose torques are summed
  std::vector<double> torques_Nm;         // their torques at the optimum
  double gradient_norm = 0.0;             // of the objective at the optimum, N^2 m^2 per rad
  std::vector<double> nominal_q;          // the specified posture it started from
};

// Starts from `nominal_q` (its knee angle is kept). Every trial posture is a
// solved standing equilibrium; a trial whose equilibrium fails is rejected.
PostureOptimisation optimise_posture(const simulate::StanceModel& model, const std::vector<double>& nominal_q,
                                     const PostureOptions& options);

}  // namespace stancesweep::optimize
