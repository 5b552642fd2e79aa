#include "core/optimize/posture_optimisation.h"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "core/optimize/static_optimization.h"

namespace stancesweep::optimize {

namespace {

struct Trial {
  StandingEquilibrium equilibrium;
  Eigen::VectorXd torques;  // per torque coordinate
  double objective = 0.0;
};

}  // namespace

PostureOptimisation optimise_posture(const simulate::StanceModel& model, const std::vector<double>& nominal_q,
                                     const PostureOptions& options) {
  PostureOptimisation out;
  const multibody::ModelSystem& ms = model.system();
  out.torque_coordinates = balanced_coordinates(ms.model());
  const int n = int(options.groups.size());
  const SimTK::State& state = ms.default_state();
  EquilibriumOptions equilibrium = options.equilibrium;
  equilibrium.tolerance = options.equilibrium_tolerance;

  // The posture with the groups changed by x, feet turned back flat (as in the
  // nominal posture, where the rig rests every sphere on the platform), then its
  // standing equilibrium with the COM over the BOS centroid.
  std::string failure;  // why the last rejected trial was rejected
  auto trial_at = [&](const Eigen::VectorXd& x) -> std::optional<Trial> {
    std::vector<double> q = nominal_q;
    for (int g = 0; g < n; ++g)
      for (int c : options.groups[g]) q[c] += x[g];
    Trial t;
    try {
      q = lean_at_ankles(model, q, 0.0, equilibrium, &nominal_q);
      t.equilibrium = solve_standing_equilibrium(model, q, equilibrium);
    } catch (const std::runtime_error& e) {  // feet that cannot be turned flat
      failure = e.what();
      return std::nullopt;
    }
    if (!t.equilibrium.converged) {
      failure = t.equilibrium.message;
      return std::nullopt;
    }
    const SimTK::Vector f = non_muscle_forces(model, t.equilibrium.q);
    t.torques.resize(Eigen::Index(out.torque_coordinates.size()));
    for (std::size_t k = 0; k < out.torque_coordinates.size(); ++k)
      t.torques[Eigen::Index(k)] = f[ms.u_index(state, out.torque_coordinates[k])];
    t.objective = t.torques.squaredNorm();
    return t;
  };

  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::optional<Trial> current = trial_at(x);
  if (!current) {
    out.message = "posture optimisation: the nominal posture has no standing equilibrium: " + failure;
    return out;
  }
  out.nominal_objective_Nm2 = current->objective;
  // Levenberg-Marquardt on the torques (a least-squares problem in a few
  // angles): Jacobian by central differences over solved equilibria.
  double damping = 1e-3;
  const double h = 1e-6;  // rad: the equilibria are solved to 1e-10 N m, so differences hold ~1e-4 N m/rad
  for (out.iterations = 0; out.iterations < options.max_iterations; ++out.iterations) {
    Eigen::MatrixXd J(current->torques.size(), n);
    bool differentiable = true;
    for (int g = 0; g < n && differentiable; ++g) {
      Eigen::VectorXd plus = x, minus = x;
      plus[g] += h;
      minus[g] -= h;
      const std::optional<Trial> a = trial_at(plus), b = trial_at(minus);
      if (!a || !b) differentiable = false;
      else J.col(g) = (a->torques - b->torques) / (2 * h);
    }
    if (!differentiable) {
      out.message = "posture optimisation: no standing equilibrium next to the current posture: " + failure;
      break;
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd gradient = J.transpose() * current->torques;
    bool improved = false;
    double decrease = 0.0;
    for (int attempt = 0; attempt < 30 && !improved; ++attempt) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += damping * (JtJ.diagonal().array() + 1e-12).matrix();
      const Eigen::VectorXd step = A.ldlt().solve(-gradient);
      const std::optional<Trial> next = trial_at(x + step);
      if (next && next->objective < current->objective) {
        decrease = step.norm() < 1e-10 ? 0.0 : (current->objective - next->objective) / current->objective;
        x += step;
        current = next;
        damping = std::max(damping / 10.0, 1e-12);
        improved = true;
      } else {
        damping *= 10.0;
      }
    }
    if (!improved || decrease <= options.tolerance) {
      // No step (or only one below 1e-10 rad) lowers the objective by more than
      // the tolerance: a local minimum, to the equilibria's own accuracy.
      out.converged = true;
      break;
    }
  }
  if (!out.converged && out.message.empty())
    out.message = fmt::format("posture optimisation: not converged after {} iterations", out.iterations);
  out.equilibrium = current->equilibrium;
  out.objective_Nm2 = current->objective;
  out.changes_rad.assign(x.data(), x.data() + n);
  out.torques_Nm.assign(current->torques.data(), current->torques.data() + current->torques.size());
  return out;
}

}  // namespace stancesweep::optimize
