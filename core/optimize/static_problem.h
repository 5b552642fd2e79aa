#pragma once
// The static optimisation as a nonlinear program, independent of any model
// (method.md 5): muscle activations a_i in [lower_i, upper_i],
//
//   minimise   sum_{i free} a_i^p  +  w sum_j x_j^2  +  sum_soft w_j row_j   (x: reserve actuators)
//   subject to row_j(a) + x_j = target_j,
//              row_j(a) = sum_i c_ji F_i(a_i) + sum_i s_ji K_i(a_i) + constant_j,
//
// with F_i the muscle's quasi-static tendon force at its fixed path length and
// K_i its musculotendon stiffness (core/stiffness/quasi_static_muscle.h). An
// equilibrium row has c = moment arms, s = 0, constant = the other forces'
// generalized force; a stiffness row has c = -dr/dq, s = r^2 (method.md 4).
// Exact first derivatives come from the muscle kernel's d/da; the Hessian of
// the Lagrangian is diagonal (rows separable in the muscles), its entries from
// differences of the exact slopes. Ipopt 3.11 with MUMPS is not thread safe: solves
// are serialised by a process-wide mutex (docs/optimisation.md).
#include <string>
#include <vector>

#include "core/muscle/thelen2003.h"
#include "core/stiffness/joint_stiffness.h"

namespace stancesweep::optimize {

struct ProblemMuscle {
  std::string name;
  const muscle::ThelenParameters* parameters = nullptr;  // outlives the problem
  double path_length_m = 0.0;
  bool free = true;              // optimised; otherwise held at `activation`
  double lower = 0.01, upper = 1.0;
  double activation = 0.0;       // a fixed muscle's activation
};

struct ProblemRow {
  std::string name;                      // e.g. "equilibrium knee_angle_r"
  std::vector<double> force_coefficients;      // c_ji, one per muscle
  std::vector<double> stiffness_coefficients;  // s_ji, one per muscle, or empty
  double constant = 0.0;
  double target = 0.0;
  bool reserve = false;  // a reserve actuator x_j may close the row (penalised)
  double reserve_penalty = 0.0;  // > 0: this reserve's own w; otherwise the problem's
  // In the objective instead of a constraint: + weight * row (weight < 0
  // maximises). Used to find the range a target row can reach.
  bool soft = false;
  double soft_weight = 1.0;
};

struct StaticProblem {
  std::vector<ProblemMuscle> muscles;
  std::vector<ProblemRow> rows;
  stiffness::TendonMode tendon = stiffness::TendonMode::Compliant;
  stiffness::MuscleStiffness stiffness = stiffness::MuscleStiffness::Srs;  // K_i of stiffness rows
  double srs_gamma = 23.4;
  double exponent = 2.0;          // p
  double activation_weight = 1.0; // of sum a^p in the program's objective (0: soft rows alone)
  double reserve_penalty = 1e3;   // w, per (N m)^2, of reserves without their own
};

// The penalty w of row j's reserve (its own, or the problem's).
double reserve_penalty_of(const StaticProblem& problem, std::size_t row);

// Every muscle's forces at an activation vector (one value per muscle, fixed
// muscles included), and the rows with their derivatives.
struct ProblemEvaluation {
  std::vector<double> force_N, force_slope;          // F_i, dF_i/da_i
  std::vector<double> stiffness_N_per_m, stiffness_slope;  // K_i, dK_i/da_i
  std::vector<double> row_value;                     // row_j(a), reserves not included
  std::vector<std::vector<double>> row_gradient;     // d row_j / d a_i
  std::vector<std::string> failures;                 // muscles without a fibre equilibrium
};
ProblemEvaluation evaluate(const StaticProblem& problem, const std::vector<double>& activations);

// sum_{free} a_i^p and its gradient (unweighted; no soft rows, no reserves).
double objective(const StaticProblem& problem, const std::vector<double>& activations, std::vector<double>* gradient);

struct SolverOptions {
  double tolerance = 1e-8;             // Ipopt tol (scaled optimality error)
  double acceptable_tolerance = 1e-5;  // Ipopt acceptable_tol: stop after 5 such iterations
  double constraint_tolerance = 1e-10; // Ipopt constr_viol_tol and acceptable_constr_viol_tol (N m, N m/rad)
  int max_iterations = 1000;  // per Ipopt run
  // With the active-set phase: the first Ipopt run on the whole box stops
  // after at most this many iterations (it cannot converge where muscles sit
  // at a kink; the active-set phase finishes from its iterate, so the answer
  // does not depend on where it stopped).
  int interior_point_budget = 200;
  std::string mu_strategy = "adaptive";  // Ipopt mu_strategy
  double start_activation = 0.1;         // every free muscle's starting point (clamped to its bounds)
  bool polish = true;  // when Ipopt stops short, project its last iterate onto the rows
  // Finish every solve with the active-set Newton method on the muscles' smooth
  // pieces (see solve); off: Ipopt's answer as it stands (for comparisons).
  bool active_set = true;
  // Largest KKT residual (objective units per unit activation, one-sided at
  // bounds and kinks) of a solution that counts as a verified local optimum.
  double kkt_tolerance = 1e-8;
  std::string derivative_test;  // Ipopt derivative_test ("first-order", "second-order"), printed; for tests
};

// Where a free muscle sits in the solution: strictly inside one smooth piece,
// at an activation bound, or at a kink between two pieces.
enum class MusclePosition { Interior, LowerBound, UpperBound, Kink };

// The stationarity of a point, checked with one-sided derivatives where a
// muscle sits at a bound or a kink: multipliers fitted to the muscles strictly
// inside their pieces (least squares; the given ones when those muscles do not
// determine them), then the largest violation of
//   interior:     dL/da_i = 0
//   lower bound:  dL/da_i (from above) >= 0
//   upper bound:  dL/da_i (from below) <= 0
//   kink:         dL/da_i (from below) <= 0 <= dL/da_i (from above)
// with L = objective + sum_j lambda_j row_j (Ipopt's sign), and the reserves'
// 2 w x_j + lambda_j = 0.
struct KktCheck {
  double residual = 0.0;            // largest violation (objective units per unit activation)
  double max_violation = 0.0;       // largest |row_j + x_j - target_j| over hard rows
  std::vector<double> multipliers;  // lambda_j per row (0 for soft rows)
  std::vector<MusclePosition> position;  // per muscle (Interior for fixed muscles)
};
KktCheck check_kkt(const StaticProblem& problem, const std::vector<double>& activations,
                   const std::vector<double>& reserves, const std::vector<double>& multipliers);

// The activations in (lower, upper) at which a free muscle's force or stiffness
// is not twice differentiable, at its fixed path length: where the tendon
// leaves the Thelen toe region (normalised force 0.33: the tendon stiffness's
// slope jumps) and where the fibre passes its optimal length (the passive
// force starts). Sorted; none with a rigid tendon (the fibre length does not
// depend on the activation).
std::vector<double> kink_activations(const StaticProblem& problem, std::size_t muscle);

struct StaticSolution {
  // A verified local optimum: the KKT residual within the tolerance, every hard
  // row met to the constraint tolerance, every muscle in equilibrium.
  bool converged = false;
  std::string status;       // "solved", or Ipopt's return status in words
  std::string path;         // how the solution was found (docs/optimisation.md)
  int iterations = 0;       // Ipopt iterations, every solve included
  double kkt_residual = 0.0;  // check_kkt's, NaN when not computed
  std::vector<double> multipliers;  // per row, Ipopt's sign (d objective / d target_j = -lambda_j); 0 for soft rows
  std::vector<MusclePosition> position;  // per muscle
  double objective = 0.0;   // sum a^p over free muscles (reserve and soft terms excluded)
  std::vector<double> activations;  // every muscle
  std::vector<double> reserves;     // one per row (zero for rows without one)
  std::vector<double> row_value;    // row_j at the solution, reserves included
  std::vector<double> forces_N;     // every muscle's tendon force at the solution
  double max_violation = 0.0;       // largest |row_j + x_j - target_j| over hard rows
  double wall_time_s = 0.0;
  std::vector<std::string> failures;
  // Not verified: Ipopt stopped short (see status), the active-set method did
  // not finish, and Ipopt's last iterate was projected onto the rows: feasible
  // to the tolerance, optimal only to where Ipopt stopped.
  bool polished = false;
};

StaticSolution solve(const StaticProblem& problem, const SolverOptions& options = {});

// Gauss-Newton minimum-norm steps of the muscles strictly inside their bounds
// until every hard row (reserve rows excluded) is within `tolerance` of its
// target; false if that fails within 50 steps.
bool project_onto_rows(const StaticProblem& problem, std::vector<double>& activations, double tolerance);

}  // namespace stancesweep::optimize
