#include "core/simulate/perturbation.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/simulate/fall_mode.h"
#include "core/simulate/stability.h"

namespace stancesweep::simulate {

using namespace SimTK;

namespace {

std::unique_ptr<Integrator> make_integrator(const std::string& name, const MultibodySystem& system) {
  if (name == "rk-merson") return std::make_unique<RungeKuttaMersonIntegrator>(system);
  if (name == "rk-feldberg") return std::make_unique<RungeKuttaFeldbergIntegrator>(system);
  if (name == "rk3") return std::make_unique<RungeKutta3Integrator>(system);
  if (name == "rk2") return std::make_unique<RungeKutta2Integrator>(system);
  if (name == "verlet") return std::make_unique<VerletIntegrator>(system);
  if (name == "semi-explicit-euler2") return std::make_unique<SemiExplicitEuler2Integrator>(system);
  if (name == "cpodes") return std::make_unique<CPodesIntegrator>(system);
  throw std::invalid_argument("unknown integrator " + name);
}

bool finite(const Vector& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Appends one sample of everything the trajectory records.
class Recorder {
 public:
  Recorder(const StanceModel& model, const TrajectoryLayout& layout, Trajectory& out)
      : model_(model), layout_(layout), out_(out) {}

  void record(const State& s) {
    const multibody::ModelSystem& ms = model_.system();
    ms.system().realize(s, Stage::Velocity);
    out_.time_s.push_back(s.getTime());
    for (std::size_t c = 0; c < ms.model().coordinates.size(); ++c) {
      out_.q.push_back(ms.q(s, int(c)));
      out_.u.push_back(ms.u(s, int(c)));
    }
    push3(out_.com_m, model_.com(s));
    push3(out_.com_velocity_m_per_s, model_.com_velocity(s));
    out_.platform_m.push_back(ms.matter().getMobilizedBody(model_.rig().platform).getOneQ(s, 0));
    record_base_of_support(s);
    record_contact(s);
    if (layout_.muscle_forces)
      for (int m = 0; m < model_.muscles().muscle_count(); ++m)
        out_.muscle_force_N.push_back(model_.muscles().output(s, m).tension_N);
    ++out_.samples;
  }

 private:
  static void push3(std::vector<double>& v, const Vec3& x) { v.insert(v.end(), {x[0], x[1], x[2]}); }

  void record_base_of_support(const State& s) {
    std::vector<Point2> hull = model_.base_of_support(s);
    out_.bos_vertices.push_back(int(hull.size()));
    for (int i = 0; i < layout_.max_bos_vertices; ++i) {
      bool used = i < int(hull.size());
      out_.bos_m.push_back(used ? hull[i][0] : std::nan(""));
      out_.bos_m.push_back(used ? hull[i][1] : std::nan(""));
    }
  }

  // Total force of the platform on the feet and its centre of pressure on the
  // platform plane (normal-force-weighted contact points).
  void record_contact(const State& s) {
    Vec3 total(0), weighted(0);
    double normal = 0.0;
    for (const forces::SphereContact& c : model_.rig().contact->contacts(s)) {
      if (!c.touching) continue;
      total += c.force_G;
      normal += c.force_G[1];
      weighted += c.force_G[1] * c.point_G;
    }
    push3(out_.contact_force_N, total);
    push3(out_.cop_m, normal > 0.0 ? weighted / normal : Vec3(std::nan("")));
  }

  const StanceModel& model_;
  const TrajectoryLayout& layout_;
  Trajectory& out_;
};

// The peak horizontal distance of the COM's projection from the BOS centroid,
// over every state the integrator reaches (each internal step, not only the
// output grid, so the metric does not depend on the output rate).
class ExcursionTracker {
 public:
  explicit ExcursionTracker(const StanceModel& model) : model_(model) {}

  void observe(const State& s) {
    model_.system().system().realize(s, Stage::Position);
    const std::vector<Point2> hull = model_.base_of_support(s);
    if (hull.empty()) return;  // no foot on the platform: no BOS to measure from
    const Vec3 com = model_.com(s);
    const Point2 centre = hull_centroid(hull);
    peak_m_ = std::max(peak_m_, std::hypot(com[0] - centre[0], com[2] - centre[1]));
  }
  double peak_m() const { return peak_m_; }

 private:
  const StanceModel& model_;
  double peak_m_ = 0.0;
};

// With delayed feedback: the response's onset (linearly interpolated between the
// step ends around the first crossing of the threshold) and its peak excitation.
class ExcitationTracker {
 public:
  ExcitationTracker(const StanceModel& model, double t_start_s)
      : model_(model), t_start_s_(t_start_s), on_(model.muscles().has_feedback()) {}

  void observe(const State& s) {
    if (!on_) return;
    model_.system().system().realize(s, Stage::Time);
    const musculature::MuscleForces& muscles = model_.muscles();
    double departure = 0.0;
    for (int m = 0; m < muscles.muscle_count(); ++m) {
      if (!model_.system().model().muscles[m].applies_force) continue;
      const double u = muscles.excitation(s, m);
      peak_ = std::max(peak_, u);
      departure = std::max(departure, std::abs(u - muscles.held_activation(s, m)));
    }
    const double t = s.getTime();
    if (std::isnan(onset_s_) && departure > kFeedbackOnsetThreshold) {
      const double f = seen_ ? (kFeedbackOnsetThreshold - last_departure_) / (departure - last_departure_) : 1.0;
      onset_s_ = (seen_ ? last_t_ + f * (t - last_t_) : t) - t_start_s_;
    }
    seen_ = true;
    last_t_ = t;
    last_departure_ = departure;
  }
  void finish(PerturbationOutcome& out) const {
    if (!on_) return;
    out.feedback_onset_s = onset_s_;
    out.peak_excitation = peak_;
  }

 private:
  const StanceModel& model_;
  double t_start_s_;
  bool on_;
  bool seen_ = false;
  double last_t_ = 0.0, last_departure_ = 0.0;
  double onset_s_ = std::numeric_limits<double>::quiet_NaN();
  double peak_ = 0.0;
};

void finish_standing(PerturbationOutcome& out, double t_end_s) {
  out.ok = true;
  out.fell = false;
  out.time_to_fall_s = t_end_s;
  out.stability_index = stability_index(t_end_s);
}

}  // namespace

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names{"rk-merson", "rk-feldberg", "rk3", "rk2", "verlet",
                                              "semi-explicit-euler2", "cpodes"};
  return names;
}

InitialConditions initial_conditions(const StanceModel& model, const std::vector<double>& q,
                                     const std::vector<double>& activations, double srs_gamma,
                                     double srs_dissipation_s_per_m) {
  const multibody::ModelSystem& ms = model.system();
  InitialConditions ic{q, activations, {}, {}, {}};
  State s = ms.default_state();
  for (std::size_t c = 0; c < q.size(); ++c) ms.set_q(s, int(c), q[c]);
  ms.system().realize(s, Stage::Position);
  const musculature::MuscleForceSettings& settings = model.muscles().settings();
  for (int m = 0; m < model.muscles().muscle_count(); ++m) {
    const model::Muscle& muscle = ms.model().muscles[m];
    const double length = model.muscles().paths()[m].length(s);
    muscle::ThelenState hill;
    const bool hill_based = settings.kind != musculature::MuscleKind::Srs;
    if (settings.kind == musculature::MuscleKind::Srs || settings.compliant_tendon) {
      muscle::FiberEquilibrium eq = muscle::solve_fiber_equilibrium(muscle.thelen, activations[m], length, 0.0);
      if (eq.status != muscle::EquilibriumStatus::Converged)
        throw std::runtime_error(fmt::format("muscle {}: no fibre-tendon equilibrium at the initial posture ({})",
                                             muscle.name, eq.message));
      hill = muscle::compliant_tendon_state(muscle.thelen, activations[m], length, 0.0, eq.fiber_length_m);
      if (hill_based) ic.fiber_lengths_m.push_back(eq.fiber_length_m);
    } else if (settings.kind == musculature::MuscleKind::HillSrs) {
      hill = muscle::rigid_tendon_state(muscle.thelen, activations[m], length, 0.0);  // the force it simulates
    }
    if (settings.kind == musculature::MuscleKind::Srs)
      ic.srs_springs.push_back(muscle::srs_spring_from_hill(muscle.thelen, hill, length, srs_gamma, srs_dissipation_s_per_m));
    if (settings.kind == musculature::MuscleKind::HillSrs)
      ic.short_range.push_back(muscle::short_range_from_hill(muscle.thelen, hill, length, settings.compliant_tendon, srs_gamma,
                                                             srs_dissipation_s_per_m));
  }
  return ic;
}

State initial_state(const StanceModel& model, const InitialConditions& ic, double displacement_m) {
  const multibody::ModelSystem& ms = model.system();
  State s = ms.default_state();
  s.setTime(-model.settings().perturbation_duration_s);
  for (std::size_t c = 0; c < ic.q.size(); ++c) {
    ms.set_q(s, int(c), ic.q[c]);
    ms.set_u(s, int(c), 0.0);
  }
  model.rig().set_displacement(s, displacement_m);
  model.muscles().set_activations(s, ic.activations);
  if (!ic.fiber_lengths_m.empty()) model.muscles().set_fiber_lengths(s, ic.fiber_lengths_m);
  if (!ic.srs_springs.empty()) model.muscles().set_srs_springs(s, ic.srs_springs);
  if (!ic.short_range.empty()) model.muscles().set_short_range(s, ic.short_range);
  if (!ic.joint_torques.empty()) {
    if (!model.joint_torques()) throw std::invalid_argument("joint torques given for a stance model without joint actuators");
    model.joint_torques()->set_torques(s, ic.joint_torques);
  }
  ms.system().realize(s, Stage::Time);
  ms.system().prescribe(s);
  ms.system().realize(s, Stage::Velocity);
  if (model.muscles().has_feedback()) {  // the stretch reflex starts from this state's fibre lengths
    model.muscles().set_reflex_reference(s);
    ms.system().realize(s, Stage::Velocity);
  }
  return s;
}

TrajectoryLayout trajectory_layout(const StanceModel& model, const IntegrationSettings& settings, double t_start_s) {
  TrajectoryLayout layout;
  for (const model::Coordinate& c : model.system().model().coordinates) layout.coordinate_names.push_back(c.name);
  for (const model::Muscle& m : model.system().model().muscles) layout.muscle_names.push_back(m.name);
  layout.max_bos_vertices = int(model.rig().contact->spheres().size());
  // Every output instant from t_start to t_end, plus the instant of the fall.
  layout.max_samples = int(std::floor((settings.t_end_s - t_start_s) * settings.output_rate_Hz + 1e-9)) + 2;
  layout.muscle_forces = settings.record_muscle_forces;
  return layout;
}

PerturbationOutcome simulate_perturbation(const StanceModel& model, const State& initial,
                                          const IntegrationSettings& settings, const std::atomic<bool>& cancel) {
  const auto started = std::chrono::steady_clock::now();
  auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  PerturbationOutcome out;
  const double t0 = initial.getTime();
  const TrajectoryLayout layout = trajectory_layout(model, settings, t0);
  Recorder recorder(model, layout, out.trajectory);
  ExcursionTracker excursion(model);
  FallModeTracker fall_mode(model);
  ExcitationTracker excitation(model, t0);
  std::unique_ptr<Integrator> integ;
  try {
    integ = make_integrator(settings.integrator, model.system().system());
    integ->setAccuracy(settings.accuracy);
    integ->setMaximumStepSize(settings.max_step_s);
    integ->setFinalTime(settings.t_end_s);
    // stepTo returns after every internal step, so the cancel flag, the clock and
    // the state are checked there too: an integration that crawls through one
    // report interval stays stoppable. The steps themselves are the same.
    integ->setReturnEveryInternalStep(true);
    integ->initialize(initial);
    excursion.observe(integ->getState());
    fall_mode.observe(integ->getState());
    excitation.observe(integ->getState());
    if (settings.record_trajectory) recorder.record(integ->getState());
    for (long k = 1;; ++k) {
      const double t_report = std::min(t0 + double(k) / settings.output_rate_Hz, settings.t_end_s);
      Integrator::SuccessfulStepStatus status;
      do {
        status = integ->stepTo(t_report, settings.t_end_s);
        excursion.observe(integ->getState());
        fall_mode.observe(integ->getState());
        excitation.observe(integ->getState());
        if (cancel.load(std::memory_order_relaxed)) throw std::runtime_error("cancelled");
        if (elapsed_s() > settings.wall_clock_limit_s)
          throw std::runtime_error(fmt::format("wall-clock limit of {} s exceeded at t = {:.4f} s",
                                               settings.wall_clock_limit_s, integ->getTime()));
        if (!finite(integ->getState().getY()))
          throw std::runtime_error(fmt::format("the state became non-finite at t = {:.6f} s", integ->getTime()));
      } while (status != Integrator::ReachedReportTime && status != Integrator::ReachedEventTrigger &&
               status != Integrator::EndOfSimulation);
      if (status == Integrator::ReachedEventTrigger) {
        const Vec2 window = integ->getEventWindow();
        out.ok = out.fell = true;
        out.fall_time_s = 0.5 * (window[0] + window[1]);
        out.fall_time_uncertainty_s = 0.5 * (window[1] - window[0]);
        out.time_to_fall_s = out.fall_time_s;
        out.stability_index = stability_index(out.time_to_fall_s);
        if (settings.record_trajectory) recorder.record(integ->getState());
        break;
      }
      if (settings.record_trajectory) recorder.record(integ->getState());
      if (status == Integrator::EndOfSimulation || t_report >= settings.t_end_s) {
        finish_standing(out, settings.t_end_s);
        break;
      }
    }
    out.com_excursion_max_m = excursion.peak_m();
    excitation.finish(out);
    fall_mode.finish(integ->getState(), out.fell, out);
  } catch (const std::exception& e) {
    out.ok = false;
    out.error = e.what();
  }
  if (integ) {
    out.steps = integ->getNumStepsTaken();
    out.attempted_steps = integ->getNumStepsAttempted();
    out.realizations = integ->getNumRealizations();
  }
  out.wall_time_s = elapsed_s();
  return out;
}

}  // namespace stancesweep::simulate
