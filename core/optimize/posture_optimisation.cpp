#include "core/optimize/posture_optimisation.h"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/multibody/joint_transform.h"
#include "core/optimize/coordinate_newton.h"
#include "core/optimize/static_optimization.h"

namespace stancesweep::optimize {

namespace {

struct Trial {
  StandingEquilibrium equilibrium;
  Eigen::VectorXd torques;  // per torque coordinate
  double objective = 0.0;
};

// Each foot turned back to its orientation (pitch, roll and yaw) in `reference`
// by its leg's ankle, subtalar and hip rotation angles: Newton on the small-angle
// rotation between the two orientations (the root as in `q`, so the feet are
// where the rig rests them in the specified posture).
std::vector<double> place_feet(const model::Model& m, std::vector<double> q, const std::vector<double>& reference,
                               const std::vector<int>& ankles, const std::vector<int>& subtalars, const std::vector<int>& yaws) {
  const std::vector<SimTK::Transform> wanted = multibody::body_poses(m, reference);
  for (std::size_t leg = 0; leg < ankles.size(); ++leg) {
    const int unknown[3] = {ankles[leg], subtalars[leg], yaws[leg]};
    const int foot = m.joints[m.coordinates[subtalars[leg]].joint].child_body;
    const SimTK::Mat33 target = wanted[foot].R().asMat33();
    auto error = [&](const std::vector<double>& x) -> Eigen::Vector3d {
      const std::vector<SimTK::Transform> poses = multibody::body_poses(m, x);
      const SimTK::Mat33 e = ~target * poses[foot].R().asMat33();
      return Eigen::Vector3d(e(2, 1) - e(1, 2), e(0, 2) - e(2, 0), e(1, 0) - e(0, 1)) / 2.0;
    };
    const double off = solve_coordinates(q, unknown, 3, error);
    if (!(off <= 1e-12))
      throw std::runtime_error(fmt::format("{}, {} and {} cannot turn the foot back to its specified orientation (off by {:.3g} rad)",
                                           m.coordinates[unknown[0]].name, m.coordinates[unknown[1]].name,
                                           m.coordinates[unknown[2]].name, off));
  }
  return q;
}

}  // namespace

namespace {

PostureOptimisation search(const simulate::StanceModel& model, const std::vector<double>& nominal_q, const PostureOptions& options) {
  PostureOptimisation out;
  out.nominal_q = nominal_q;
  const multibody::ModelSystem& ms = model.system();
  out.torque_coordinates = balanced_coordinates(ms.model());
  const int n = int(options.groups.size());
  const SimTK::State& state = ms.default_state();
  EquilibriumOptions equilibrium = options.equilibrium;
  equilibrium.tolerance = options.equilibrium_tolerance;

  const bool keep_yaw = !options.foot_yaw_coordinates.empty();
  if (keep_yaw && (options.foot_yaw_coordinates.size() != equilibrium.lean_coordinates.size() ||
                   equilibrium.foot_roll_coordinates.size() != equilibrium.lean_coordinates.size()))
    throw std::invalid_argument("posture optimisation: give one foot yaw and one foot roll coordinate per lean coordinate");
  // The posture with the groups changed by x, feet turned back flat (and, with
  // foot yaw coordinates, to their toe-out) as in the nominal posture, where the
  // rig rests every sphere on the platform, then its standing equilibrium with
  // the COM over the BOS centroid.
  std::string failure;  // why the last rejected trial was rejected
  auto trial_at = [&](const Eigen::VectorXd& x) -> std::optional<Trial> {
    std::vector<double> q = nominal_q;
    for (int g = 0; g < n; ++g)
      for (int c : options.groups[g]) q[c] += x[g];
    Trial t;
    try {
      q = keep_yaw ? place_feet(ms.model(), q, nominal_q, equilibrium.lean_coordinates, equilibrium.foot_roll_coordinates,
                                options.foot_yaw_coordinates)
                   : lean_at_ankles(model, q, 0.0, equilibrium, &nominal_q);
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
  // Quasi-Newton (BFGS) on the sum of squared torques, started from the
  // Gauss-Newton curvature 2 J'J: the torques stay large at the optimum (the
  // ankles carry the lean), so Gauss-Newton alone converges only linearly there,
  // and BFGS learns the missing second-order part. Jacobian by central
  // differences over solved equilibria.
  const double h = 1e-6;  // rad: the equilibria are solved to 1e-9 N, so differences hold ~1e-4 N m/rad
  auto jacobian = [&](const Eigen::VectorXd& at, Eigen::MatrixXd& J) {
    J.resize(current->torques.size(), n);
    for (int g = 0; g < n; ++g) {
      Eigen::VectorXd plus = at, minus = at;
      plus[g] += h;
      minus[g] -= h;
      const std::optional<Trial> a = trial_at(plus), b = trial_at(minus);
      if (!a || !b) return false;
      J.col(g) = (a->torques - b->torques) / (2 * h);
    }
    return true;
  };
  Eigen::MatrixXd J;
  if (!jacobian(x, J)) {
    out.message = "posture optimisation: no standing equilibrium next to the nominal posture: " + failure;
    return out;
  }
  Eigen::VectorXd gradient = 2.0 * J.transpose() * current->torques;
  Eigen::MatrixXd B = 2.0 * J.transpose() * J;  // the curvature
  B.diagonal().array() += 1e-9 * (B.diagonal().array().abs().maxCoeff() + 1.0);
  for (out.iterations = 0; out.iterations < options.max_iterations; ++out.iterations) {
    const Eigen::VectorXd direction = B.ldlt().solve(-gradient);
    // Halve the step until the objective falls (Armijo, a tenth of the predicted decrease).
    const double slope = gradient.dot(direction);
    std::optional<Trial> next;
    Eigen::VectorXd step;
    if (slope < 0)
      for (double alpha = 1.0; alpha > 1e-6 && !next; alpha *= 0.5) {
        step = alpha * direction;
        std::optional<Trial> t = trial_at(x + step);
        if (t && t->objective <= current->objective + 1e-4 * alpha * slope) next = std::move(t);
      }
    const double decrease = next ? (current->objective - next->objective) / current->objective : 0.0;
    if (!next || decrease <= options.tolerance || step.lpNorm<Eigen::Infinity>() < 1e-10) {
      // No step lowers the objective (or only one below 1e-10 rad, or by less
      // than the tolerance): a local minimum, to the equilibria's own accuracy.
      if (next) {
        x += step;
        current = std::move(next);
      }
      out.converged = true;
      break;
    }
    x += step;
    current = std::move(next);
    const Eigen::VectorXd previous = gradient;
    if (!jacobian(x, J)) {
      out.message = "posture optimisation: no standing equilibrium next to the current posture: " + failure;
      break;
    }
    gradient = 2.0 * J.transpose() * current->torques;
    const Eigen::VectorXd y = gradient - previous;
    const double sy = step.dot(y);
    if (sy > 1e-12 * step.norm() * y.norm()) {  // keeps B positive definite
      const Eigen::VectorXd Bs = B * step;
      B += y * y.transpose() / sy - Bs * Bs.transpose() / step.dot(Bs);
    }
  }
  out.gradient_norm = gradient.norm();
  if (!out.converged && out.message.empty())
    out.message = fmt::format("posture optimisation: not converged after {} iterations", out.iterations);
  out.equilibrium = current->equilibrium;
  out.objective_Nm2 = current->objective;
  out.changes_rad.assign(x.data(), x.data() + n);
  out.torques_Nm.assign(current->torques.data(), current->torques.data() + current->torques.size());
  return out;
}

}  // namespace

PostureOptimisation optimise_posture(const simulate::StanceModel& model, const std::vector<double>& nominal_q,
                                     const PostureOptions& options) {
  PostureOptions trial = options;
  std::string dropped;  // why the last groups were kept as given
  for (;;) {
    PostureOptimisation out = search(model, nominal_q, trial);
    out.free_groups = int(trial.groups.size());
    out.note = dropped;
    if (!out.converged || !options.holdable || trial.groups.empty()) return out;
    std::string why;
    if (options.holdable(out.equilibrium.q, why)) return out;
    // The muscles cannot hold the optimum: the last group keeps its given angle.
    dropped = fmt::format("{}{} kept as given: with it free too the muscles cannot hold the optimum ({})",
                          dropped.empty() ? "" : dropped + "; ", model.system().model().coordinates[trial.groups.back().front()].name, why);
    trial.groups.pop_back();
    if (trial.groups.empty()) {
      out.converged = false;
      out.message = "posture optimisation: " + dropped;
      return out;
    }
  }
}

}  // namespace stancesweep::optimize
