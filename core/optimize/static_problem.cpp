#include "core/optimize/static_problem.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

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

// d2F_i/da_i^2 and d2K_i/da_i^2 of the free muscles: central differences of
// the exact slopes over +-1e-4 (one-sided at a bound). The step trades the
// slopes' solver noise (~1e-9 relative) against truncation; Newton steps need
// no more.
struct Curvature {
  std::vector<double> force, stiffness;
};
Curvature curvature(const StaticProblem& p, const std::vector<double>& a) {
  const bool need_stiffness = any_stiffness_row(p);
  Curvature c{std::vector<double>(p.muscles.size(), 0.0), std::vector<double>(p.muscles.size(), 0.0)};
  for (std::size_t i = 0; i < p.muscles.size(); ++i) {
    const ProblemMuscle& m = p.muscles[i];
    if (!m.free) continue;
    const double h = 1e-4, lo = std::max(m.lower, a[i] - h), hi = std::min(m.upper, a[i] + h);
    if (!(hi > lo)) continue;
    const MuscleAt below = muscle_at(p, m, lo), above = muscle_at(p, m, hi);
    c.force[i] = (above.force_slope - below.force_slope) / (hi - lo);
    if (need_stiffness) c.stiffness[i] = (above.stiffness_slope - below.stiffness_slope) / (hi - lo);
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
  Program(const StaticProblem& p, double start) : p_(p), start_(start) {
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
      x[k] = std::clamp(start_, m.lower, m.upper);
    }
    for (int k = int(free_.size()); k < n_; ++k) x[k] = 0.0;
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    if (!update(x, new_x)) return false;
    f = p_.activation_weight * objective(p_, activations_, nullptr) + soft_terms(nullptr);
    for (int j : hard_)
      if (reserve_of_[j] >= 0) f += p_.reserve_penalty * x[reserve_of_[j]] * x[reserve_of_[j]];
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
      if (reserve_of_[j] >= 0) g[reserve_of_[j]] = 2.0 * p_.reserve_penalty * x[reserve_of_[j]];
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
    for (int k = int(nf); k < n_; ++k) values[k] = sigma * 2.0 * p_.reserve_penalty;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    update(x, true);
    result.activations = activations_;
    result.reserves.assign(p_.rows.size(), 0.0);
    for (std::size_t j = 0; j < p_.rows.size(); ++j)
      if (reserve_of_[j] >= 0) result.reserves[j] = x[reserve_of_[j]];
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
  double start_;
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

StaticSolution solve(const StaticProblem& problem, const SolverOptions& options) {
  for (const ProblemRow& r : problem.rows)
    if (r.force_coefficients.size() != problem.muscles.size() ||
        (has_stiffness(r) && r.stiffness_coefficients.size() != problem.muscles.size()))
      throw std::invalid_argument(fmt::format("row {}: coefficient count differs from the muscle count", r.name));
  const auto start = std::chrono::steady_clock::now();
  Ipopt::SmartPtr<Program> program = new Program(problem, options.start_activation);
  Ipopt::ApplicationReturnStatus status;
  int iterations = 0;
  {
    std::lock_guard<std::mutex> lock(ipopt_mutex());
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", options.tolerance);
    app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
    app->Options()->SetIntegerValue("max_iter", options.max_iterations);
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
  out.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  out.iterations = iterations;
  if (out.activations.empty()) {  // Ipopt stopped before a solution existed
    out.converged = false;
    out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }
  // Ipopt may stop short of its tolerances where a muscle's force has a kink
  // (the tendon's toe-to-linear transition: C1, not C2). Its last iterate is
  // then near optimal but not quite feasible: project it onto the rows.
  if (!out.converged && options.polish) {
    std::vector<double> polished = out.activations;
    try {
      if (project_onto_rows(problem, polished, 0.1 * options.constraint_tolerance)) {
        out.activations = polished;
        out.polished = true;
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
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace stancesweep::optimize
