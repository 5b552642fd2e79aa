#include "core/optimize/static_problem.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <optional>

#include "core/stiffness/quasi_static_muscle.h"

namespace stancesweep::optimize {

namespace {

// The muscle kernel at one activation: force and the chosen stiffness, with slopes.
struct MuscleAt {
  double force = 0, force_slope = 0, stiffness = 0, stiffness_slope = 0;
  std::string failure;
};

MuscleAt muscle_at(const StaticProblem& p, const ProblemMuscle& m, double a) {
  const stiffness::QuasiStaticMuscle q =
      stiffness::quasi_static_muscle(*m.parameters, a, m.path_length_m, p.tendon, p.srs_gamma);
  MuscleAt out;
  if (!q.equilibrium.converged()) out.failure = fmt::format("{}: {}", m.name, q.equilibrium.message);
  out.force = q.tendon_force_N.value;
  out.force_slope = q.tendon_force_N.slope;
  const muscle::CurvePoint& k =
      p.stiffness == stiffness::MuscleStiffness::Srs ? q.srs_musculotendon_stiffness_N_per_m : q.hill_stiffness_N_per_m;
  out.stiffness = k.value;
  out.stiffness_slope = k.slope;
  return out;
}

bool has_stiffness(const ProblemRow& r) { return !r.stiffness_coefficients.empty(); }

bool any_stiffness_row(const StaticProblem& p) {
  return std::any_of(p.rows.begin(), p.rows.end(), [](const ProblemRow& r) { return has_stiffness(r); });
}

// d2F_i/da_i^2 and d2K_i/da_i^2 of one muscle: central differences of the
// exact slopes over +-1e-4, inside [lo, hi] (one-sided at its ends: a bound or
// a kink, so never across a kink when [lo, hi] is a smooth piece). The step
// trades the slopes' solver noise (~1e-9 relative) against truncation; Newton
// steps need no more.
struct MuscleCurvature {
  double force = 0, stiffness = 0;
};
MuscleCurvature muscle_curvature(const StaticProblem& p, const ProblemMuscle& m, double a, double lo, double hi,
                                 bool need_stiffness) {
  const double h = 1e-4, from = std::max(lo, a - h), to = std::min(hi, a + h);
  if (!(to > from)) return {};
  const MuscleAt below = muscle_at(p, m, from), above = muscle_at(p, m, to);
  return {(above.force_slope - below.force_slope) / (to - from),
          need_stiffness ? (above.stiffness_slope - below.stiffness_slope) / (to - from) : 0.0};
}

struct Curvature {
  std::vector<double> force, stiffness;
};
Curvature curvature(const StaticProblem& p, const std::vector<double>& a) {
  const bool need_stiffness = any_stiffness_row(p);
  Curvature c{std::vector<double>(p.muscles.size(), 0.0), std::vector<double>(p.muscles.size(), 0.0)};
  for (std::size_t i = 0; i < p.muscles.size(); ++i) {
    const ProblemMuscle& m = p.muscles[i];
    if (!m.free) continue;
    const MuscleCurvature k = muscle_curvature(p, m, a[i], m.lower, m.upper, need_stiffness);
    c.force[i] = k.force;
    c.stiffness[i] = k.stiffness;
  }
  return c;
}

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded: return "solved";
    case Solved_To_Acceptable_Level: return "solved to an acceptable level";
    case Infeasible_Problem_Detected: return "infeasible";
    case Search_Direction_Becomes_Too_Small: return "search direction too small";
    case Diverging_Iterates: return "diverging iterates";
    case User_Requested_Stop: return "stopped";
    case Feasible_Point_Found: return "feasible point found";
    case Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
    case Restoration_Failed: return "restoration failed";
    case Error_In_Step_Computation: return "error in step computation";
    case Maximum_CpuTime_Exceeded: return "maximum time exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
    case Invalid_Problem_Definition: return "invalid problem definition";
    case Invalid_Option: return "invalid option";
    case Invalid_Number_Detected: return "invalid number detected";
    default: return "internal error";
  }
}

// Variables: the free muscles' activations, then one reserve per row that has
// one. Constraints: the hard rows.
class Program : public Ipopt::TNLP {
 public:
  // Starts from `start` (one activation per muscle) and `start_reserves` (one per row).
  Program(const StaticProblem& p, std::vector<double> start, std::vector<double> start_reserves)
      : p_(p), start_(std::move(start)), start_reserves_(std::move(start_reserves)) {
    for (std::size_t i = 0; i < p.muscles.size(); ++i)
      if (p.muscles[i].free) free_.push_back(int(i));
    reserve_of_.assign(p.rows.size(), -1);
    int next = int(free_.size());
    for (std::size_t j = 0; j < p.rows.size(); ++j) {
      if (p.rows[j].soft) continue;
      hard_.push_back(int(j));
      if (p.rows[j].reserve) reserve_of_[j] = next++;
    }
    n_ = next;
    activations_.resize(p.muscles.size());
    for (std::size_t i = 0; i < p.muscles.size(); ++i) activations_[i] = p.muscles[i].activation;
  }

  StaticSolution result;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = Ipopt::Index(hard_.size());
    nnz_jac = 0;
    for (int j : hard_) nnz_jac += Ipopt::Index(free_.size()) + (reserve_of_[j] >= 0 ? 1 : 0);
    nnz_h = n_;  // diagonal
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (std::size_t k = 0; k < free_.size(); ++k) {
      x_l[k] = p_.muscles[free_[k]].lower;
      x_u[k] = p_.muscles[free_[k]].upper;
    }
    for (int k = int(free_.size()); k < n_; ++k) {
      x_l[k] = -1e19;  // Ipopt's "no bound"
      x_u[k] = 1e19;
    }
    for (std::size_t c = 0; c < hard_.size(); ++c) g_l[c] = g_u[c] = p_.rows[hard_[c]].target;
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const ProblemMuscle& m = p_.muscles[free_[k]];
      x[k] = std::clamp(start_[free_[k]], m.lower, m.upper);
    }
    for (std::size_t j = 0; j < p_.rows.size(); ++j)
      if (reserve_of_[j] >= 0) x[reserve_of_[j]] = start_reserves_[j];
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    if (!update(x, new_x)) return false;
    f = p_.activation_weight * objective(p_, activations_, nullptr) + soft_terms(nullptr);
    for (int j : hard_)
      if (reserve_of_[j] >= 0) f += reserve_penalty_of(p_, std::size_t(j)) * x[reserve_of_[j]] * x[reserve_of_[j]];
    return true;
  }

  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number* g) override {
    if (!update(x, new_x)) return false;
    std::vector<double> grad;
    objective(p_, activations_, &grad);
    std::vector<double> soft(p_.muscles.size(), 0.0);
    soft_terms(&soft);
    for (std::size_t k = 0; k < free_.size(); ++k) g[k] = p_.activation_weight * grad[free_[k]] + soft[free_[k]];
    for (int k = int(free_.size()); k < n_; ++k) g[k] = 0.0;
    for (int j : hard_)
      if (reserve_of_[j] >= 0) g[reserve_of_[j]] = 2.0 * reserve_penalty_of(p_, std::size_t(j)) * x[reserve_of_[j]];
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Number* g) override {
    if (!update(x, new_x)) return false;
    for (std::size_t c = 0; c < hard_.size(); ++c) {
      const int j = hard_[c];
      g[c] = eval_.row_value[j] + (reserve_of_[j] >= 0 ? x[reserve_of_[j]] : 0.0);
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    Ipopt::Index e = 0;
    if (values == nullptr) {
      for (std::size_t c = 0; c < hard_.size(); ++c) {
        for (std::size_t k = 0; k < free_.size(); ++k, ++e) {
          rows[e] = Ipopt::Index(c);
          cols[e] = Ipopt::Index(k);
        }
        if (reserve_of_[hard_[c]] >= 0) {
          rows[e] = Ipopt::Index(c);
          cols[e++] = reserve_of_[hard_[c]];
        }
      }
      return true;
    }
    if (!update(x, new_x)) return false;
    for (int j : hard_) {
      for (int i : free_) values[e++] = eval_.row_gradient[j][i];
      if (reserve_of_[j] >= 0) values[e++] = 1.0;
    }
    return true;
  }

  // Hessian of sigma f + sum lambda_j g_j (lower triangle). The rows are
  // separable in the muscles, so it is diagonal: the objective's curvature and
  // each row's d2F_i/da_i^2 and d2K_i/da_i^2 (central differences of the exact
  // slopes). Soft rows are linear in the rows, so they add their own curvature.
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    const std::size_t nf = free_.size();
    if (values == nullptr) {
      for (int k = 0; k < n_; ++k) rows[k] = cols[k] = k;
      return true;
    }
    if (!update(x, new_x)) return false;
    if (!curvature_valid_) {
      curvature_ = curvature(p_, activations_);
      curvature_valid_ = true;
    }
    auto row_curvature = [&](int j, int i) {
      const ProblemRow& r = p_.rows[j];
      return r.force_coefficients[i] * curvature_.force[i] +
             (has_stiffness(r) ? r.stiffness_coefficients[i] * curvature_.stiffness[i] : 0.0);
    };
    for (std::size_t k = 0; k < nf; ++k) {
      const int i = free_[k];
      double v = sigma * p_.activation_weight * p_.exponent * (p_.exponent - 1.0) *
                 (p_.exponent == 2.0 ? 1.0 : std::pow(activations_[i], p_.exponent - 2.0));
      for (std::size_t c = 0; c < hard_.size(); ++c) v += lambda[c] * row_curvature(hard_[c], i);
      for (std::size_t j = 0; j < p_.rows.size(); ++j)
        if (p_.rows[j].soft) v += sigma * p_.rows[j].soft_weight * row_curvature(int(j), i);
      values[k] = v;
    }
    for (int j : hard_)
      if (reserve_of_[j] >= 0) values[reserve_of_[j]] = sigma * 2.0 * reserve_penalty_of(p_, std::size_t(j));
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    update(x, true);
    result.activations = activations_;
    result.reserves.assign(p_.rows.size(), 0.0);
    result.multipliers.assign(p_.rows.size(), 0.0);
    for (std::size_t j = 0; j < p_.rows.size(); ++j)
      if (reserve_of_[j] >= 0) result.reserves[j] = x[reserve_of_[j]];
    for (std::size_t c = 0; c < hard_.size(); ++c) result.multipliers[hard_[c]] = lambda[c];
  }

 private:
  // Muscle forces at x, once per new point.
  bool update(const Ipopt::Number* x, bool new_x) {
    if (!new_x && valid_) return ok_;
    for (std::size_t k = 0; k < free_.size(); ++k) activations_[free_[k]] = x[k];
    try {
      eval_ = evaluate(p_, activations_);
      ok_ = eval_.failures.empty();
      for (double v : eval_.row_value) ok_ = ok_ && std::isfinite(v);
    } catch (const std::exception&) {
      ok_ = false;
    }
    valid_ = true;
    curvature_valid_ = false;
    return ok_;
  }

  // Soft rows: sum weight * row and its gradient by muscle.
  double soft_terms(std::vector<double>* gradient) const {
    double f = 0;
    for (std::size_t j = 0; j < p_.rows.size(); ++j) {
      const ProblemRow& r = p_.rows[j];
      if (!r.soft) continue;
      f += r.soft_weight * eval_.row_value[j];
      if (gradient)
        for (std::size_t i = 0; i < p_.muscles.size(); ++i) (*gradient)[i] += r.soft_weight * eval_.row_gradient[j][i];
    }
    return f;
  }

  const StaticProblem& p_;
  std::vector<double> start_, start_reserves_;
  std::vector<int> free_, hard_, reserve_of_;
  int n_ = 0;
  std::vector<double> activations_;
  ProblemEvaluation eval_;
  Curvature curvature_;
  bool valid_ = false, ok_ = false, curvature_valid_ = false;
};

std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

// One Ipopt run from a start (one activation per muscle, one reserve per row).
// `exact_bounds`: no relaxation of the variable bounds, so that no iterate
// leaves a smooth piece whose ends are bounds.
StaticSolution run_ipopt(const StaticProblem& problem, const SolverOptions& options, int max_iterations,
                         const std::vector<double>& start, const std::vector<double>& start_reserves,
                         bool exact_bounds) {
  Ipopt::SmartPtr<Program> program = new Program(problem, start, start_reserves);
  Ipopt::ApplicationReturnStatus status;
  int iterations = 0;
  {
    std::lock_guard<std::mutex> lock(ipopt_mutex());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", options.tolerance);
    app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
    app->Options()->SetIntegerValue("max_iter", max_iterations);
    if (exact_bounds) app->Options()->SetNumericValue("bound_relax_factor", 0.0);
    if (!options.derivative_test.empty()) app->Options()->SetStringValue("derivative_test", options.derivative_test);
    if (!options.derivative_test.empty()) app->Options()->SetIntegerValue("print_level", 4);
    // The muscles' equilibrium is solved iteratively, so forces and slopes are
    // exact only to ~1e-9 relative: the dual infeasibility cannot reach 1e-10.
    // Constraints are held tight; optimality to what the derivatives allow.
    app->Options()->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
    app->Options()->SetNumericValue("acceptable_constr_viol_tol", options.constraint_tolerance);
    app->Options()->SetIntegerValue("acceptable_iter", 5);
    // Many muscles rest at their lower bound with a vanishing multiplier
    // (degenerate complementarity): the monotone barrier update needs hundreds
    // of iterations there, the adaptive one tens.
    app->Options()->SetStringValue("mu_strategy", options.mu_strategy);
    status = app->Initialize();
    if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(program));
    if (Ipopt::IsValid(app->Statistics())) iterations = app->Statistics()->IterationCount();
  }
  StaticSolution out = std::move(program->result);
  out.status = status_name(status);
  out.converged = (status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level) &&
                  !out.activations.empty();
  out.iterations = iterations;
  return out;
}

// ------------------------------------------------------------ smooth pieces

// Each free muscle's piece ends: lower, its kinks, upper (a fixed muscle: its activation).
std::vector<std::vector<double>> piece_ends(const StaticProblem& p) {
  std::vector<std::vector<double>> ends;
  for (std::size_t i = 0; i < p.muscles.size(); ++i) {
    const ProblemMuscle& m = p.muscles[i];
    if (!m.free) {
      ends.push_back({m.activation});
      continue;
    }
    std::vector<double> e{m.lower};
    for (double k : kink_activations(p, i)) e.push_back(k);
    e.push_back(m.upper);
    ends.push_back(std::move(e));
  }
  return ends;
}

constexpr double kAtEnd = 1e-9;        // activation: a muscle this close to a piece end sits there
constexpr double kOneSidedStep = 1e-9; // activation: one-sided slopes at a piece end
constexpr double kSnapToEnd = 1e-7;    // activation: Ipopt's iterate this close to an end starts there

// d objective / d a_i (activation term and soft rows), from one muscle evaluation.
double objective_slope(const StaticProblem& p, std::size_t i, double a, const MuscleAt& m) {
  double g = p.activation_weight * p.exponent * std::pow(a, p.exponent - 1.0);
  for (const ProblemRow& r : p.rows)
    if (r.soft)
      g += r.soft_weight *
           (r.force_coefficients[i] * m.force_slope + (has_stiffness(r) ? r.stiffness_coefficients[i] * m.stiffness_slope : 0.0));
  return g;
}

// d row_j / d a_i from one muscle evaluation.
double row_slope(const ProblemRow& r, std::size_t i, const MuscleAt& m) {
  return r.force_coefficients[i] * m.force_slope + (has_stiffness(r) ? r.stiffness_coefficients[i] * m.stiffness_slope : 0.0);
}

// dL/da_i with L = objective + sum_hard lambda_j row_j.
double lagrangian_slope(const StaticProblem& p, std::size_t i, double a, const MuscleAt& m,
                        const std::vector<double>& lambda) {
  double g = objective_slope(p, i, a, m);
  for (std::size_t j = 0; j < p.rows.size(); ++j)
    if (!p.rows[j].soft) g += lambda[j] * row_slope(p.rows[j], i, m);
  return g;
}

// How far a muscle held at the end `e` of its pieces is from stationarity:
// positive when moving it into a neighbouring piece lowers the Lagrangian
// (below: dL/da from below must be <= 0; above: dL/da from above >= 0).
struct EndViolation {
  double below = 0.0, above = 0.0;  // violation when moving down, up
};
EndViolation end_violation(const StaticProblem& p, std::size_t i, double e, const std::vector<double>& lambda) {
  const ProblemMuscle& m = p.muscles[i];
  EndViolation v;
  if (e > m.lower + kAtEnd)
    v.below = lagrangian_slope(p, i, e, muscle_at(p, m, e - kOneSidedStep), lambda);
  if (e < m.upper - kAtEnd)
    v.above = -lagrangian_slope(p, i, e, muscle_at(p, m, std::min(m.upper, e + kOneSidedStep)), lambda);
  return v;
}

struct Point {
  std::vector<double> activations, reserves, multipliers;  // multipliers per row, Ipopt's sign
  int kinks = 0;                                           // muscles held at a kink
};

// The primal-dual active-set Newton method on the smooth pieces. Each free
// muscle is either held at a piece end (a bound or a kink) or moves inside one
// piece; Newton's method on the KKT equations of that choice (Hessian
// diagonal, one-sided curvature inside the piece), a step cut where a moving
// muscle reaches its piece's end (it is then held there), and, once the
// equations hold, the held muscle that most wants to move into a neighbouring
// piece (end_violation) is released into it. Ends when no held muscle wants
// to move: a KKT point in the sense of check_kkt. Empty when a muscle has no
// equilibrium or Newton does not converge.
std::optional<Point> active_set_newton(const StaticProblem& p, const std::vector<std::vector<double>>& ends,
                                       Point start, const SolverOptions& options) {
  const std::size_t n = p.muscles.size();
  std::vector<int> hard, reserve_rows;
  for (std::size_t j = 0; j < p.rows.size(); ++j)
    if (!p.rows[j].soft) {
      hard.push_back(int(j));
      if (p.rows[j].reserve) reserve_rows.push_back(int(j));
    }
  std::vector<double> a = start.activations, x = start.reserves, lambda = start.multipliers;
  if (x.size() != p.rows.size()) x.assign(p.rows.size(), 0.0);
  if (lambda.size() != p.rows.size()) lambda.assign(p.rows.size(), 0.0);
  // held[i]: the index of the end muscle i is held at, or -1; piece[i]: the
  // piece [ends[k], ends[k+1]] a moving muscle is in.
  std::vector<int> held(n, -1), piece(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.muscles[i].free) continue;
    const std::vector<double>& e = ends[i];
    a[i] = std::clamp(a[i], e.front(), e.back());
    for (std::size_t k = 0; k < e.size(); ++k)
      if (std::abs(a[i] - e[k]) <= kSnapToEnd) held[i] = int(k);
    if (held[i] >= 0) {
      a[i] = e[held[i]];
      continue;
    }
    while (piece[i] + 2 < int(e.size()) && a[i] > e[piece[i] + 1]) ++piece[i];
  }
  const bool need_stiffness = any_stiffness_row(p);
  const int n_hard = int(hard.size()), n_reserve = int(reserve_rows.size());
  std::vector<int> reserve_index(p.rows.size(), -1);
  for (int r = 0; r < n_reserve; ++r) reserve_index[reserve_rows[r]] = r;
  for (int changes = 0; changes <= 4 * int(n); ) {
    bool converged = false;
    for (int iteration = 0; iteration < 40 && !converged; ++iteration) {
      std::vector<int> moving;
      for (std::size_t i = 0; i < n; ++i)
        if (p.muscles[i].free && held[i] < 0) moving.push_back(int(i));
      const ProblemEvaluation ev = evaluate(p, a);
      if (!ev.failures.empty()) return std::nullopt;
      const int nm = int(moving.size()), size = nm + n_reserve + n_hard;
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(size, size);
      Eigen::VectorXd rhs(size);
      double stationarity = 0, violation = 0;
      for (int k = 0; k < nm; ++k) {
        const std::size_t i = std::size_t(moving[k]);
        const MuscleAt m{ev.force_N[i], ev.force_slope[i], ev.stiffness_N_per_m[i], ev.stiffness_slope[i], {}};
        const double g = lagrangian_slope(p, i, a[i], m, lambda);
        const std::vector<double>& e = ends[i];
        const MuscleCurvature c = muscle_curvature(p, p.muscles[i], a[i], e[piece[i]], e[piece[i] + 1], need_stiffness);
        double h = p.activation_weight * p.exponent * (p.exponent - 1.0) * std::pow(a[i], p.exponent - 2.0);
        for (std::size_t j = 0; j < p.rows.size(); ++j) {
          const ProblemRow& r = p.rows[j];
          const double curve = r.force_coefficients[i] * c.force + (has_stiffness(r) ? r.stiffness_coefficients[i] * c.stiffness : 0.0);
          h += (r.soft ? r.soft_weight : lambda[j]) * curve;
        }
        K(k, k) = h;
        rhs[k] = -g;
        stationarity = std::max(stationarity, std::abs(g));
      }
      for (int r = 0; r < n_reserve; ++r) {
        const int j = reserve_rows[r];
        K(nm + r, nm + r) = 2.0 * reserve_penalty_of(p, std::size_t(j));
        rhs[nm + r] = -(2.0 * reserve_penalty_of(p, std::size_t(j)) * x[j] + lambda[j]);
        stationarity = std::max(stationarity, std::abs(rhs[nm + r]));
      }
      for (int c = 0; c < n_hard; ++c) {
        const int j = hard[c], row = nm + n_reserve + c;
        for (int k = 0; k < nm; ++k) K(row, k) = K(k, row) = ev.row_gradient[j][moving[k]];
        if (reserve_index[j] >= 0) K(row, nm + reserve_index[j]) = K(nm + reserve_index[j], row) = 1.0;
        rhs[row] = -(ev.row_value[j] + x[j] - p.rows[j].target);
        violation = std::max(violation, std::abs(rhs[row]));
      }
      if (!std::isfinite(violation) || !std::isfinite(stationarity)) return std::nullopt;
      // The rows' rounding floor is ~1e-11 (N m/rad on rows of ~1e3): after a
      // few steps, the constraint tolerance itself.
      const double row_tolerance = (iteration < 3 ? 0.1 : 1.0) * options.constraint_tolerance;
      if (violation <= row_tolerance && stationarity <= 0.01 * options.kkt_tolerance) {
        converged = true;
        break;
      }
      const Eigen::VectorXd step = K.fullPivLu().solve(rhs);
      if (!step.allFinite()) return std::nullopt;
      // Cut the step where a moving muscle reaches its piece's end.
      double fraction = 1.0;
      int blocking = -1, blocking_end = -1;
      for (int k = 0; k < nm; ++k) {
        const std::size_t i = std::size_t(moving[k]);
        const double lo = ends[i][piece[i]], hi = ends[i][piece[i] + 1], d = step[k];
        if (a[i] + fraction * d > hi) {
          fraction = (hi - a[i]) / d;
          blocking = int(i);
          blocking_end = piece[i] + 1;
        } else if (a[i] + fraction * d < lo) {
          fraction = (lo - a[i]) / d;
          blocking = int(i);
          blocking_end = piece[i];
        }
      }
      fraction = std::max(0.0, fraction);
      for (int k = 0; k < nm; ++k) a[moving[k]] += fraction * step[k];
      for (int r = 0; r < n_reserve; ++r) x[reserve_rows[r]] += fraction * step[nm + r];
      for (int c = 0; c < n_hard; ++c) lambda[hard[c]] += fraction * step[nm + n_reserve + c];
      if (blocking >= 0) {
        held[blocking] = blocking_end;
        a[blocking] = ends[blocking][blocking_end];
        ++changes;
        iteration = 0;
      }
    }
    if (!converged) return std::nullopt;
    // The held muscle that most wants to move, and where.
    double worst = options.kkt_tolerance;
    int release = -1, into = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.muscles[i].free || held[i] < 0) continue;
      const EndViolation v = end_violation(p, i, a[i], lambda);
      if (v.below > worst) {
        worst = v.below;
        release = int(i);
        into = held[i] - 1;
      }
      if (v.above > worst) {
        worst = v.above;
        release = int(i);
        into = held[i];
      }
    }
    if (release < 0) {
      Point out{a, x, lambda, 0};
      for (std::size_t i = 0; i < n; ++i)
        if (held[i] > 0 && held[i] + 1 < int(ends[i].size())) ++out.kinks;
      return out;
    }
    // Into the piece, just off its end so that the kernel's slopes are that piece's.
    const std::vector<double>& e = ends[release];
    piece[release] = into;
    a[release] = into < held[release] ? e[held[release]] - kOneSidedStep : e[held[release]] + kOneSidedStep;
    held[release] = -1;
    ++changes;
  }
  return std::nullopt;
}

}  // namespace

ProblemEvaluation evaluate(const StaticProblem& p, const std::vector<double>& a) {
  const std::size_t n = p.muscles.size();
  if (a.size() != n) throw std::invalid_argument(fmt::format("{} activations for {} muscles", a.size(), n));
  ProblemEvaluation e;
  e.force_N.resize(n);
  e.force_slope.resize(n);
  e.stiffness_N_per_m.resize(n);
  e.stiffness_slope.resize(n);
  const bool need_stiffness = any_stiffness_row(p);
  for (std::size_t i = 0; i < n; ++i) {
    const ProblemMuscle& pm = p.muscles[i];
    const MuscleAt m = muscle_at(p, pm, a[i]);
    if (!m.failure.empty()) e.failures.push_back(m.failure);
    e.force_N[i] = m.force;
    e.force_slope[i] = pm.free ? m.force_slope : 0.0;
    e.stiffness_N_per_m[i] = need_stiffness ? m.stiffness : 0.0;
    e.stiffness_slope[i] = need_stiffness && pm.free ? m.stiffness_slope : 0.0;
  }
  for (const ProblemRow& r : p.rows) {
    double value = r.constant;
    std::vector<double> gradient(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      value += r.force_coefficients[i] * e.force_N[i];
      gradient[i] += r.force_coefficients[i] * e.force_slope[i];
      if (has_stiffness(r)) {
        value += r.stiffness_coefficients[i] * e.stiffness_N_per_m[i];
        gradient[i] += r.stiffness_coefficients[i] * e.stiffness_slope[i];
      }
    }
    e.row_value.push_back(value);
    e.row_gradient.push_back(std::move(gradient));
  }
  return e;
}

double reserve_penalty_of(const StaticProblem& p, std::size_t row) {
  return p.rows.at(row).reserve_penalty > 0.0 ? p.rows[row].reserve_penalty : p.reserve_penalty;
}

double objective(const StaticProblem& p, const std::vector<double>& a, std::vector<double>* gradient) {
  double f = 0;
  if (gradient) gradient->assign(p.muscles.size(), 0.0);
  for (std::size_t i = 0; i < p.muscles.size(); ++i) {
    if (!p.muscles[i].free) continue;
    f += std::pow(a[i], p.exponent);
    if (gradient) (*gradient)[i] = p.exponent * std::pow(a[i], p.exponent - 1.0);
  }
  return f;
}

bool project_onto_rows(const StaticProblem& p, std::vector<double>& a, double tolerance) {
  std::vector<int> hard;
  for (std::size_t j = 0; j < p.rows.size(); ++j)
    if (!p.rows[j].soft && !p.rows[j].reserve) hard.push_back(int(j));
  if (hard.empty()) return true;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const ProblemEvaluation e = evaluate(p, a);
    if (!e.failures.empty()) return false;
    Eigen::VectorXd r(hard.size());
    double worst = 0;
    for (std::size_t c = 0; c < hard.size(); ++c) {
      r[Eigen::Index(c)] = e.row_value[hard[c]] - p.rows[hard[c]].target;
      worst = std::max(worst, std::abs(r[Eigen::Index(c)]));
    }
    if (!std::isfinite(worst)) return false;
    if (worst <= tolerance) return true;
    // Muscles strictly inside their bounds move; the others stay where they are.
    std::vector<int> movable;
    for (std::size_t i = 0; i < p.muscles.size(); ++i) {
      const ProblemMuscle& m = p.muscles[i];
      if (m.free && a[i] > m.lower + 1e-9 && a[i] < m.upper - 1e-9) movable.push_back(int(i));
    }
    if (movable.size() < hard.size()) return false;
    Eigen::MatrixXd J(hard.size(), movable.size());
    for (std::size_t c = 0; c < hard.size(); ++c)
      for (std::size_t k = 0; k < movable.size(); ++k) J(Eigen::Index(c), Eigen::Index(k)) = e.row_gradient[hard[c]][movable[k]];
    // Minimum-norm Gauss-Newton step: J dx = -r.
    const Eigen::VectorXd y = (J * J.transpose()).ldlt().solve(-r);
    const Eigen::VectorXd dx = J.transpose() * y;
    if (!dx.allFinite()) return false;
    for (std::size_t k = 0; k < movable.size(); ++k) {
      const ProblemMuscle& m = p.muscles[movable[k]];
      a[movable[k]] = std::clamp(a[movable[k]] + dx[Eigen::Index(k)], m.lower, m.upper);
    }
  }
  return false;
}

std::vector<double> kink_activations(const StaticProblem& p, std::size_t i) {
  const ProblemMuscle& m = p.muscles.at(i);
  std::vector<double> out;
  if (!m.free || p.tendon != stiffness::TendonMode::Compliant || !(m.upper > m.lower)) return out;
  const double toe_strain = muscle::tendon_toe(m.parameters->FmaxTendonStrain).strain;
  // Both measures rise with the activation (the fibre shortens, the tendon
  // stretches); each has at most one root, found by Illinois false position.
  const std::function<double(const muscle::ThelenState&)> measures[] = {
      [&](const muscle::ThelenState& s) { return s.tendon_strain - toe_strain; },
      [](const muscle::ThelenState& s) { return 1.0 - s.norm_fiber_length; }};
  for (const auto& measure : measures) {
    bool ok = true;
    auto f = [&](double a) {
      const stiffness::QuasiStaticState q = stiffness::quasi_static_state(*m.parameters, a, m.path_length_m, p.tendon);
      ok = ok && q.converged() && !q.state.fiber_clamped;
      return measure(q.state);
    };
    double lo = m.lower, hi = m.upper, f_lo = f(lo), f_hi = f(hi);
    if (!ok || !(f_lo < 0.0 && f_hi > 0.0)) continue;
    int side = 0;
    for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
      double x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
      if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
      const double fx = f(x);
      if (fx == 0.0) {
        lo = hi = x;
        break;
      }
      if (fx < 0.0) {
        lo = x;
        f_lo = fx;
        if (side < 0) f_hi *= 0.5;
        side = -1;
      } else {
        hi = x;
        f_hi = fx;
        if (side > 0) f_lo *= 0.5;
        side = 1;
      }
    }
    if (ok) out.push_back(0.5 * (lo + hi));
  }
  std::sort(out.begin(), out.end());
  return out;
}

KktCheck check_kkt(const StaticProblem& p, const std::vector<double>& a, const std::vector<double>& reserves,
                   const std::vector<double>& multipliers) {
  const std::size_t n = p.muscles.size();
  KktCheck out;
  out.position.assign(n, MusclePosition::Interior);
  out.multipliers = multipliers;
  if (out.multipliers.size() != p.rows.size()) out.multipliers.assign(p.rows.size(), 0.0);
  std::vector<double> x = reserves;
  if (x.size() != p.rows.size()) x.assign(p.rows.size(), 0.0);
  const ProblemEvaluation ev = evaluate(p, a);
  std::vector<int> hard, inside;
  for (std::size_t j = 0; j < p.rows.size(); ++j)
    if (!p.rows[j].soft) {
      hard.push_back(int(j));
      out.max_violation = std::max(out.max_violation, std::abs(ev.row_value[j] + x[j] - p.rows[j].target));
    }
  const std::vector<std::vector<double>> ends = piece_ends(p);
  std::vector<double> held_at(n, NAN);
  for (std::size_t i = 0; i < n; ++i) {
    const ProblemMuscle& m = p.muscles[i];
    if (!m.free) continue;
    for (std::size_t k = 0; k < ends[i].size(); ++k)
      if (std::abs(a[i] - ends[i][k]) <= kAtEnd) {
        held_at[i] = ends[i][k];
        out.position[i] = k == 0 ? MusclePosition::LowerBound
                                 : (k + 1 == ends[i].size() ? MusclePosition::UpperBound : MusclePosition::Kink);
      }
    if (std::isnan(held_at[i])) inside.push_back(int(i));
  }
  // Multipliers fitted to the moving muscles and the reserves (least squares).
  const int rows = int(inside.size()) + int(hard.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, Eigen::Index(hard.size()));
  Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
  for (std::size_t k = 0; k < inside.size(); ++k) {
    const int i = inside[k];
    const MuscleAt m{ev.force_N[i], ev.force_slope[i], ev.stiffness_N_per_m[i], ev.stiffness_slope[i], {}};
    b[Eigen::Index(k)] = -objective_slope(p, std::size_t(i), a[i], m);
    for (std::size_t c = 0; c < hard.size(); ++c) A(Eigen::Index(k), Eigen::Index(c)) = ev.row_gradient[hard[c]][i];
  }
  std::vector<int> reserve_equation;  // hard-row index c of each reserve equation
  for (std::size_t c = 0; c < hard.size(); ++c)
    if (p.rows[hard[c]].reserve) {
      const Eigen::Index r = Eigen::Index(inside.size() + reserve_equation.size());
      A(r, Eigen::Index(c)) = 1.0;
      b[r] = -2.0 * reserve_penalty_of(p, std::size_t(hard[c])) * x[hard[c]];
      reserve_equation.push_back(int(c));
    }
  const Eigen::Index used = Eigen::Index(inside.size() + reserve_equation.size());
  if (!hard.empty() && used >= Eigen::Index(hard.size())) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A.topRows(used));
    if (qr.rank() == Eigen::Index(hard.size())) {
      const Eigen::VectorXd lambda = qr.solve(b.head(used));
      for (std::size_t c = 0; c < hard.size(); ++c) out.multipliers[hard[c]] = lambda[Eigen::Index(c)];
    }
  }
  for (std::size_t k = 0; k < inside.size(); ++k) {
    const int i = inside[k];
    const MuscleAt m{ev.force_N[i], ev.force_slope[i], ev.stiffness_N_per_m[i], ev.stiffness_slope[i], {}};
    out.residual = std::max(out.residual, std::abs(lagrangian_slope(p, std::size_t(i), a[i], m, out.multipliers)));
  }
  for (int c : reserve_equation)
    out.residual = std::max(out.residual, std::abs(2.0 * reserve_penalty_of(p, std::size_t(hard[c])) * x[hard[c]] + out.multipliers[hard[c]]));
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(held_at[i])) continue;
    const EndViolation v = end_violation(p, i, held_at[i], out.multipliers);
    out.residual = std::max({out.residual, v.below, v.above});
  }
  return out;
}

StaticSolution solve(const StaticProblem& problem, const SolverOptions& options) {
  for (const ProblemRow& r : problem.rows)
    if (r.force_coefficients.size() != problem.muscles.size() ||
        (has_stiffness(r) && r.stiffness_coefficients.size() != problem.muscles.size()))
      throw std::invalid_argument(fmt::format("row {}: coefficient count differs from the muscle count", r.name));
  const auto start = std::chrono::steady_clock::now();
  auto finish = [&](StaticSolution& out) {
    out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<double> a0(problem.muscles.size());
  for (std::size_t i = 0; i < a0.size(); ++i)
    a0[i] = problem.muscles[i].free ? options.start_activation : problem.muscles[i].activation;
  const std::vector<double> x0(problem.rows.size(), 0.0);
  // Phase 1: Ipopt on the whole box. Where muscles sit at a kink it cannot
  // converge (the stiffness rows are not differentiable there); its iterate is
  // then close, and the active-set phase finishes from it.
  const int budget = options.active_set ? std::min(options.max_iterations, options.interior_point_budget)
                                        : options.max_iterations;
  StaticSolution out = run_ipopt(problem, options, budget, a0, x0, false);
  const bool ipopt_converged = out.converged;
  out.path = "interior point";
  if (out.activations.empty()) {  // Ipopt stopped before a solution existed
    out.converged = false;
    out.kkt_residual = NAN;
    finish(out);
    return out;
  }
  bool verified = false;
  if (options.active_set) {
    try {
      const std::vector<std::vector<double>> ends = piece_ends(problem);
      std::optional<Point> point =
          active_set_newton(problem, ends, Point{out.activations, out.reserves, out.multipliers, 0}, options);
      if (!point) {
        // Phase 2: Ipopt on the smooth pieces that hold phase 1's iterate.
        StaticProblem pieces = problem;
        for (std::size_t i = 0; i < pieces.muscles.size(); ++i) {
          ProblemMuscle& m = pieces.muscles[i];
          if (!m.free) continue;
          std::size_t k = 0;
          while (k + 2 < ends[i].size() && out.activations[i] > ends[i][k + 1]) ++k;
          m.lower = ends[i][k];
          m.upper = ends[i][k + 1];
        }
        StaticSolution smooth = run_ipopt(pieces, options, options.max_iterations, out.activations, out.reserves, true);
        out.iterations += smooth.iterations;
        out.path += ", interior point on the smooth pieces";
        if (!smooth.activations.empty())
          point = active_set_newton(problem, ends, Point{smooth.activations, smooth.reserves, smooth.multipliers, 0},
                                    options);
      }
      if (point) {
        out.activations = point->activations;
        out.reserves = point->reserves;
        out.multipliers = point->multipliers;
        out.path += point->kinks > 0 ? fmt::format(", active-set Newton ({} muscles held at a kink)", point->kinks)
                                     : ", active-set Newton";
        verified = true;
      } else {
        out.path += ", active set failed";
      }
    } catch (const std::exception& e) {
      out.path += fmt::format(", active set failed ({})", e.what());
    }
  }
  // Ipopt may stop short of its tolerances where a muscle's force has a kink
  // (the tendon's toe-to-linear transition: C1, not C2). Unless the active-set
  // phase finished, its last iterate is projected onto the rows.
  if (!verified && !ipopt_converged && options.polish) {
    std::vector<double> polished = out.activations;
    try {
      if (project_onto_rows(problem, polished, 0.1 * options.constraint_tolerance)) {
        out.activations = polished;
        out.polished = true;
        out.path += ", projection onto the rows";
      }
    } catch (const std::exception&) {
    }
  }
  const ProblemEvaluation e = evaluate(problem, out.activations);
  out.failures = e.failures;
  out.forces_N = e.force_N;
  out.objective = objective(problem, out.activations, nullptr);
  for (std::size_t j = 0; j < problem.rows.size(); ++j) {
    out.row_value.push_back(e.row_value[j] + out.reserves[j]);
    if (!problem.rows[j].soft)
      out.max_violation = std::max(out.max_violation, std::abs(out.row_value[j] - problem.rows[j].target));
  }
  const KktCheck kkt = check_kkt(problem, out.activations, out.reserves, out.multipliers);
  out.kkt_residual = kkt.residual;
  out.multipliers = kkt.multipliers;
  out.position = kkt.position;
  const bool optimal = out.failures.empty() && kkt.residual <= options.kkt_tolerance &&
                       out.max_violation <= options.constraint_tolerance;
  out.converged = options.active_set ? optimal : ipopt_converged;
  if (options.active_set && optimal) out.status = "solved";
  finish(out);
  return out;
}

}  // namespace stancesweep::optimize
