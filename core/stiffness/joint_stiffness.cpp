#include "core/stiffness/joint_stiffness.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace stancesweep::stiffness {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_one_activation_per_path(const std::vector<path::MusclePath>& paths,
                                     const std::vector<double>& activations) {
  if (activations.size() != paths.size())
    throw std::invalid_argument(fmt::format("joint stiffness: {} activations given for {} muscle paths",
                                            activations.size(), paths.size()));
}

const muscle::ThelenParameters& parameters(const multibody::ModelSystem& system, const path::MusclePath& path) {
  return system.model().muscles[path.muscle()].thelen;
}

JointStiffness start(const multibody::ModelSystem& system, const std::vector<path::MusclePath>& paths,
                     const SimTK::State& state, const PathsAroundCoordinate& around) {
  JointStiffness result;
  result.coordinate = around.coordinate;
  result.switches = conditional_switches(system, paths, state, around);
  result.muscles.reserve(paths.size());
  return result;
}

void record_failure(JointStiffness& result, const multibody::ModelSystem& system, int muscle,
                    const std::string& why) {
  result.failures.push_back(fmt::format("muscle {}: {}", system.model().muscles[muscle].name, why));
}

// The total, or NaN when some muscle's share means nothing.
void finish(JointStiffness& result) {
  for (const ConditionalSwitch& sw : result.switches) {
    result.muscles[sw.path].moment_arm_derivative_m_per_rad = kNaN;
    result.muscles[sw.path].contribution_Nm_per_rad = kNaN;
  }
  double sum = 0.0;
  for (const MuscleContribution& c : result.muscles) sum += c.contribution_Nm_per_rad;
  result.stiffness_Nm_per_rad = result.defined() ? sum : kNaN;
}

double force_term_N(const QuasiStaticMuscle& m, ForceTerm term) {
  if (term == ForceTerm::TendonForce) return m.tendon_force_N.value;
  return m.state().active_fiber_force_N * std::cos(m.state().pennation_rad);
}

double musculotendon_stiffness_N_per_m(const QuasiStaticMuscle& m, MuscleStiffness choice) {
  return choice == MuscleStiffness::Hill ? m.hill_stiffness_N_per_m.value
                                         : m.srs_musculotendon_stiffness_N_per_m.value;
}

struct Tension {
  double force_N = 0.0;
  std::string failure;  // empty when the element found its equilibrium
};

// A muscle as the numerical method holds it while the coordinate moves: activation
// fixed; a Hill muscle re-equilibrates at every length, an SRS fibre spring keeps the
// stiffness and resting length it got from the Hill muscle at the initial length.
class HeldMuscle {
 public:
  HeldMuscle(const muscle::ThelenParameters& p, double activation, double initial_length_m,
             const JointStiffnessOptions& options)
      : p_(p), activation_(activation), tendon_(options.tendon),
        initial_(quasi_static_state(p, activation, initial_length_m, options.tendon)) {
    if (options.muscle_stiffness == MuscleStiffness::Hill) return;
    const double k_fiber = muscle::srs_fiber_stiffness_N_per_m(initial_.state.active_fiber_force_N,
                                                               p.optimal_fiber_length, options.srs_gamma);
    // A clamped fibre has no SRS stiffness: its force stays what it was.
    if (!(k_fiber > 0.0)) {
      kind_ = Kind::ConstantForce;
    } else if (options.tendon == TendonMode::Compliant) {
      kind_ = Kind::SrsSeries;
      series_ = muscle::srs_tendon_series(p, k_fiber, initial_length_m, initial_.state.tendon_force_N);
    } else {
      kind_ = Kind::SrsSpring;
      spring_ = muscle::srs_spring_from_hill(p, initial_.state, initial_length_m, options.srs_gamma);
    }
  }

  const QuasiStaticState& initial() const { return initial_; }

  Tension at(double length_m) const {
    switch (kind_) {
      case Kind::Hill: {
        const QuasiStaticState q = quasi_static_state(p_, activation_, length_m, tendon_);
        return {q.state.tendon_force_N, q.converged() ? "" : q.message};
      }
      case Kind::SrsSeries: {
        const muscle::SeriesEquilibrium e = muscle::srs_tendon_series_equilibrium(series_, length_m);
        if (e.converged) return {e.force_N, ""};
        return {e.force_N, fmt::format("the SRS fibre and tendon do not balance at path length {} m (residual {} N)",
                                       length_m, e.residual_N)};
      }
      case Kind::SrsSpring: return {muscle::srs_tension_N(spring_, length_m, 0.0), ""};
      case Kind::ConstantForce: break;
    }
    return {initial_.state.tendon_force_N, ""};
  }

 private:
  enum class Kind { Hill, SrsSeries, SrsSpring, ConstantForce };
  const muscle::ThelenParameters& p_;
  double activation_;
  TendonMode tendon_;
  QuasiStaticState initial_;
  Kind kind_ = Kind::Hill;
  muscle::SrsTendonSeries series_;
  muscle::SrsSpring spring_;
};

// The first failure among the held muscle's evaluations, if any.
std::string first_failure(const HeldMuscle& held, const std::vector<Tension>& tensions) {
  if (!held.initial().converged()) return held.initial().message;
  for (const Tension& t : tensions)
    if (!t.failure.empty()) return t.failure;
  return {};
}

}  // namespace

std::string JointStiffness::warning() const {
  std::string text;
  for (const ConditionalSwitch& sw : switches) text += sw.message + "\n";
  for (const std::string& f : failures) text += f + "\n";
  if (!text.empty()) text.pop_back();
  return text;
}

JointStiffness analytical_joint_stiffness(const multibody::ModelSystem& system,
                                          const std::vector<path::MusclePath>& paths, const SimTK::State& state,
                                          int coordinate, const std::vector<double>& activations,
                                          const JointStiffnessOptions& options) {
  require_one_activation_per_path(paths, activations);
  const PathsAroundCoordinate around = sample_paths_around(system, paths, state, coordinate, options.moment_arm_step);
  JointStiffness result = start(system, paths, state, around);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const QuasiStaticMuscle m = quasi_static_muscle(parameters(system, paths[i]), activations[i],
                                                    around.at[i].length_m, options.tendon, options.srs_gamma);
    if (!m.equilibrium.converged()) record_failure(result, system, paths[i].muscle(), m.equilibrium.message);
    MuscleContribution c;
    c.muscle = paths[i].muscle();
    c.activation = m.state().activation;
    c.moment_arm_m = around.at[i].moment_arm_m;
    c.moment_arm_derivative_m_per_rad = around.moment_arm_derivative(int(i));
    c.tendon_force_N = force_term_N(m, options.force);
    c.musculotendon_stiffness_N_per_m = musculotendon_stiffness_N_per_m(m, options.muscle_stiffness);
    c.contribution_Nm_per_rad = analytical_path_contribution_Nm_per_rad(
        c.moment_arm_m, c.moment_arm_derivative_m_per_rad, c.tendon_force_N, c.musculotendon_stiffness_N_per_m);
    result.muscles.push_back(c);
  }
  finish(result);
  return result;
}

JointStiffness numerical_joint_stiffness(const multibody::ModelSystem& system,
                                         const std::vector<path::MusclePath>& paths, const SimTK::State& state,
                                         int coordinate, const std::vector<double>& activations,
                                         const JointStiffnessOptions& options) {
  require_one_activation_per_path(paths, activations);
  if (options.force != ForceTerm::TendonForce)
    throw std::invalid_argument("numerical joint stiffness: an active-only force term has no element to perturb");
  const PathsAroundCoordinate around = sample_paths_around(system, paths, state, coordinate, options.perturbation);
  JointStiffness result = start(system, paths, state, around);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const double length_m = around.at[i].length_m;
    const HeldMuscle held(parameters(system, paths[i]), activations[i], length_m, options);
    const std::vector<Tension> tensions = {held.at(around.below[i].length_m), held.at(around.above[i].length_m),
                                           held.at(length_m - options.length_step_m),
                                           held.at(length_m + options.length_step_m)};
    const std::string failure = first_failure(held, tensions);
    if (!failure.empty()) record_failure(result, system, paths[i].muscle(), failure);
    MuscleContribution c;
    c.muscle = paths[i].muscle();
    c.activation = held.initial().state.activation;
    c.moment_arm_m = around.at[i].moment_arm_m;
    c.moment_arm_derivative_m_per_rad = around.moment_arm_derivative(int(i));
    c.tendon_force_N = held.initial().state.tendon_force_N;
    c.musculotendon_stiffness_N_per_m = (tensions[3].force_N - tensions[2].force_N) / (2.0 * options.length_step_m);
    c.contribution_Nm_per_rad =
        numerical_path_contribution_Nm_per_rad(around, int(i), tensions[0].force_N, tensions[1].force_N);
    result.muscles.push_back(c);
  }
  finish(result);
  return result;
}

}  // namespace stancesweep::stiffness
