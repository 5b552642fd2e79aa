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
  double reserve_penalty = 1e3;   // w, per (N m)^2
};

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
  int max_iterations = 1000;
  std::string mu_strategy = "adaptive";  // Ipopt mu_strategy
  double start_activation = 0.1;         // every free muscle's starting point (clamped to its bounds)
  bool polish = true;  // when Ipopt stops short, project its last iterate onto the rows
  std::string derivative_test;  // Ipopt derivative_test ("first-order", "second-order"), printed; for tests
};

struct StaticSolution {
  bool converged = false;
  std::string status;       // Ipopt's return status, in words
  int iterations = 0;
  double objective = 0.0;   // sum a^p over free muscles (reserve and soft terms excluded)
  std::vector<double> activations;  // every muscle
  std::vector<double> reserves;     // one per row (zero for rows without one)
  std::vector<double> row_value;    // row_j at the solution, reserves included
  std::vector<double> forces_N;     // every muscle's tendon force at the solution
  double max_violation = 0.0;       // largest |row_j + x_j - target_j| over hard rows
  double wall_time_s = 0.0;
  std::vector<std::string> failures;
  // Ipopt stopped short (see status) and its last iterate was projected onto
  // the rows: feasible to the tolerance, optimal only to where Ipopt stopped.
  bool polished = false;
};

StaticSolution solve(const StaticProblem& problem, const SolverOptions& options = {});

// Gauss-Newton minimum-norm steps of the muscles strictly inside their bounds
// until every hard row (reserve rows excluded) is within `tolerance` of its
// target; false if that fails within 50 steps.
bool project_onto_rows(const StaticProblem& problem, std::vector<double>& activations, double tolerance);

}  // namespace stancesweep::optimize
