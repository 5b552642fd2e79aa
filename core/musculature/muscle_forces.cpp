#include "core/musculature/muscle_forces.h"

#include <stdexcept>

#include "core/control/delay.h"

namespace stancesweep::musculature {

using namespace SimTK;

namespace {
using Springs = std::vector<muscle::SrsSpring>;
using ShortRange = std::vector<muscle::ShortRangeStiffness>;
constexpr double kSwayMomentArm_m = 1e-3;  // below it a muscle does not act about the ankle

void check_size(std::size_t given, int expected, const char* what) {
  if (int(given) != expected)
    throw std::invalid_argument(std::string("MuscleForces: ") + what + " needs one value per muscle");
}
}  // namespace

MuscleForces::MuscleForces(const multibody::ModelSystem& system, MuscleForceSettings settings, ComSignal com_signal)
    : system_(system),
      settings_(settings),
      paths_(path::compile_paths(system)),
      subsystem_(const_cast<multibody::ModelSystem&>(system).forces().getMySubsystemIndex()),
      com_signal_(std::move(com_signal)) {
  if (has_reflex()) {
    SimTK::Subsystem& forces = const_cast<multibody::ModelSystem&>(system).forces();
    const Measure_<Vector> signals = control::state_signal(
        forces, 2 * muscle_count(), Stage::Velocity, [this](const State& s, Vector& out) { fiber_signals(s, out); });
    delayed_signals_ = control::delayed(forces, signals, settings_.feedback.delay_s);
  }
  if (has_com_feedback()) {
    if (!com_signal_) throw std::invalid_argument("MuscleForces: COM feedback needs the COM signal");
    SimTK::Subsystem& forces = const_cast<multibody::ModelSystem&>(system).forces();
    // Accelerations are known once the matter subsystem (realized before this
    // one) has its accelerations; the delayed copy needs only the history.
    const Measure_<Vector> signal =
        control::state_signal(forces, 3, Stage::Acceleration, [this](const State& s, Vector& out) {
          const Vec3 x = com_signal_(s, 2);
          for (int i = 0; i < 3; ++i) out[i] = x[i];
        });
    delayed_com_ = control::delayed(forces, signal, settings_.feedback.delay_s);
  }
}

void MuscleForces::realizeTopology(State& state) const {
  const int n = muscle_count();
  Vector defaults(n);
  for (int m = 0; m < n; ++m) defaults[m] = system_.model().muscles[m].thelen.default_activation;
  // Inputs change only between simulations; changing them invalidates Dynamics.
  activations_ = state.allocateDiscreteVariable(subsystem_, Stage::Dynamics, new Value<Vector>(defaults));
  springs_ = state.allocateDiscreteVariable(subsystem_, Stage::Dynamics, new Value<Springs>(Springs(n)));
  if (settings_.kind == MuscleKind::HillSrs)
    short_range_ = state.allocateDiscreteVariable(subsystem_, Stage::Dynamics, new Value<ShortRange>(ShortRange(n)));
  if (has_fiber_states()) {
    Vector fibers(n);
    for (int m = 0; m < n; ++m) fibers[m] = system_.model().muscles[m].thelen.default_fiber_length;
    fibers_ = state.allocateZ(subsystem_, fibers);
  }
  if (has_activation_states()) activation_states_ = state.allocateZ(subsystem_, defaults);
  if (has_reflex())
    reflex_reference_ = state.allocateDiscreteVariable(subsystem_, Stage::Dynamics, new Value<Vector>(Vector(2 * n, 0.0)));
  // COM feedback: the initial forward position, then each muscle's sway group.
  if (has_com_feedback())
    reflex_reference_ = state.allocateDiscreteVariable(subsystem_, Stage::Dynamics, new Value<Vector>(Vector(1 + n, 0.0)));
}

void MuscleForces::fiber_signals(const State& state, Vector& out) const {
  const int n = muscle_count();
  // Without the feedback: the signal is also evaluated while the delay's own
  // history is being started, and no excitation is needed for lengths and rates.
  const Inputs in = inputs(state, false);
  const multibody::BodySnapshot bodies(system_.matter(), state, true);
  path::WrappedPath g;
  for (int m = 0; m < n; ++m) {
    paths_[m].geometry_into(state, bodies, g);
    const MuscleOutput o = compute(state, in, bodies, m, g, nullptr, nullptr);
    const double l_opt = system_.model().muscles[m].thelen.optimal_fiber_length;
    out[m] = o.hill.fiber_length_m / l_opt;
    out[n + m] = o.hill.fiber_velocity_m_per_s / l_opt;
  }
}

void MuscleForces::set_reflex_reference(State& state) const {
  if (has_com_feedback()) {
    const int n = muscle_count();
    Vector reference(1 + n, 0.0);
    // Only the position: the standing state is at rest, so the velocity and
    // acceleration it departs from are zero.
    reference[0] = com_signal_(state, 0)[0];
    // A muscle opposes forward sway if it plantarflexes (negative moment arm
    // about the ankles' dorsiflexion), backward sway if it dorsiflexes; moment
    // arms under 1 mm are no membership (it does not span the ankle).
    for (int m = 0; m < n; ++m) {
      const path::WrappedPath g = paths_[m].geometry(state);
      const Vector r = paths_[m].moment_arms(state, g);
      double arm = 0.0;
      for (int c : settings_.sway_coordinates) arm += r[system_.u_index(state, c)];
      reference[1 + m] = arm < -kSwayMomentArm_m ? 1.0 : arm > kSwayMomentArm_m ? -1.0 : 0.0;
    }
    Value<Vector>::updDowncast(state.updDiscreteVariable(subsystem_, reflex_reference_)).upd() = reference;
    return;
  }
  if (!has_reflex()) return;
  Vector signals(2 * muscle_count());
  fiber_signals(state, signals);
  Value<Vector>::updDowncast(state.updDiscreteVariable(subsystem_, reflex_reference_)).upd() = signals;
}

double MuscleForces::excitation(const Inputs& in, int m) const {
  const double set = (*in.held_activations)[m];
  if (in.delayed_com) {
    // An empty history (the evaluation that starts it) means the initial
    // signal, that is no departure and no feedback.
    if (in.delayed_com->size() == 0) return set;
    const Vector& d = *in.delayed_com;
    return control::com_feedback_excitation(settings_.feedback, control::SwayGroup(int((*in.reference)[1 + m])), set,
                                            d[0] - (*in.reference)[0], d[1], d[2]);
  }
  if (!in.delayed) return set;
  const int rate = muscle_count() + m;
  return control::stretch_reflex_excitation(settings_.feedback, set, (*in.delayed)[m] - (*in.reference)[m],
                                            (*in.delayed)[rate] - (*in.reference)[rate]);
}

double MuscleForces::excitation(const State& state, int muscle) const { return excitation(inputs(state), muscle); }

control::SwayGroup MuscleForces::sway_group(const State& state, int muscle) const {
  if (!has_com_feedback()) return control::SwayGroup::None;
  const Vector& r = Value<Vector>::downcast(state.getDiscreteVariable(subsystem_, reflex_reference_)).get();
  return control::SwayGroup(int(r[1 + muscle]));
}

void MuscleForces::set_activations(State& state, const std::vector<double>& activations) const {
  check_size(activations.size(), muscle_count(), "set_activations");
  Vector& a = Value<Vector>::updDowncast(state.updDiscreteVariable(subsystem_, activations_)).upd();
  for (int m = 0; m < muscle_count(); ++m) a[m] = activations[m];
  if (has_activation_states())
    for (int m = 0; m < muscle_count(); ++m) state.updZ(subsystem_)[activation_states_ + m] = activations[m];
}

std::vector<double> MuscleForces::activations(const State& state) const {
  std::vector<double> out;
  for (int m = 0; m < muscle_count(); ++m)
    out.push_back(has_activation_states() ? state.getZ(subsystem_)[activation_states_ + m] : held_activation(state, m));
  return out;
}

double MuscleForces::held_activation(const State& state, int muscle) const {
  return Value<Vector>::downcast(state.getDiscreteVariable(subsystem_, activations_)).get()[muscle];
}

void MuscleForces::set_fiber_lengths(State& state, const std::vector<double>& fiber_lengths_m) const {
  if (!has_fiber_states()) throw std::logic_error("MuscleForces: only compliant Hill muscles have fibre states");
  check_size(fiber_lengths_m.size(), muscle_count(), "set_fiber_lengths");
  for (int m = 0; m < muscle_count(); ++m) state.updZ(subsystem_)[fibers_ + m] = fiber_lengths_m[m];
}

void MuscleForces::set_srs_springs(State& state, const std::vector<muscle::SrsSpring>& springs) const {
  check_size(springs.size(), muscle_count(), "set_srs_springs");
  Value<Springs>::updDowncast(state.updDiscreteVariable(subsystem_, springs_)).upd() = springs;
}

void MuscleForces::set_short_range(State& state, const std::vector<muscle::ShortRangeStiffness>& springs) const {
  if (settings_.kind != MuscleKind::HillSrs)
    throw std::logic_error("MuscleForces: only Hill muscles with short-range stiffness have short-range springs");
  check_size(springs.size(), muscle_count(), "set_short_range");
  Value<ShortRange>::updDowncast(state.updDiscreteVariable(subsystem_, short_range_)).upd() = springs;
}

MuscleForces::Inputs MuscleForces::inputs(const State& state, bool with_feedback) const {
  Inputs in{&Value<Vector>::downcast(state.getDiscreteVariable(subsystem_, activations_)).get(),
            &Value<Springs>::downcast(state.getDiscreteVariable(subsystem_, springs_)).get(),
            settings_.kind == MuscleKind::HillSrs
                ? &Value<ShortRange>::downcast(state.getDiscreteVariable(subsystem_, short_range_)).get()
                : nullptr,
            has_fiber_states() || has_activation_states() ? &state.getZ(subsystem_) : nullptr};
  if (with_feedback && has_reflex()) {
    in.delayed = &delayed_signals_.getValue(state);
    in.reference = &Value<Vector>::downcast(state.getDiscreteVariable(subsystem_, reflex_reference_)).get();
  }
  if (with_feedback && has_com_feedback()) {
    in.delayed_com = &delayed_com_.getValue(state);
    in.reference = &Value<Vector>::downcast(state.getDiscreteVariable(subsystem_, reflex_reference_)).get();
  }
  return in;
}

MuscleOutput MuscleForces::compute(const State& state, const Inputs& in, const multibody::BodySnapshot& bodies, int m,
                                   const path::WrappedPath& g, double* fiber_rate, double* activation_rate) const {
  MuscleOutput out;
  out.length_m = g.length_m;
  out.lengthening_speed_m_per_s = paths_[m].lengthening_speed(state, bodies, g);
  const model::Muscle& muscle = system_.model().muscles[m];
  if (settings_.kind == MuscleKind::Srs) {
    out.tension_N = muscle::srs_tension_N((*in.springs)[m], out.length_m, out.lengthening_speed_m_per_s);
    return out;
  }
  const double a = has_activation_states() ? (*in.z)[activation_states_ + m] : (*in.held_activations)[m];
  if (activation_rate) *activation_rate = muscle::activation_rate_per_s(muscle.thelen, a, excitation(in, m));
  out.hill = has_fiber_states() ? muscle::compliant_tendon_state(muscle.thelen, a, out.length_m,
                                                                 out.lengthening_speed_m_per_s, (*in.z)[fibers_ + m])
                                : muscle::rigid_tendon_state(muscle.thelen, a, out.length_m, out.lengthening_speed_m_per_s);
  if (fiber_rate) *fiber_rate = out.hill.fiber_velocity_m_per_s;
  out.tension_N = out.hill.tendon_force_N;
  if (in.short_range) {
    // The Hill muscle runs underneath (its states as above); the spring carries
    // the tension over the short range and hands it over beyond.
    const muscle::HillSrsForce f = muscle::hill_srs_force(muscle.thelen, (*in.short_range)[m], out.hill.activation,
                                                          out.length_m, out.lengthening_speed_m_per_s, out.hill.tendon_force_N);
    out.short_range_weight = f.weight;
    out.tension_N = f.tension_N;
  }
  return out;
}

MuscleOutput MuscleForces::output(const State& state, int muscle) const {
  const multibody::BodySnapshot bodies(system_.matter(), state, true);
  path::WrappedPath g;
  paths_[muscle].geometry_into(state, bodies, g);
  return compute(state, inputs(state), bodies, muscle, g, nullptr, nullptr);
}

void MuscleForces::calcForce(const State& state, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&,
                             Vector& mobility_forces) const {
  const Inputs in = inputs(state);
  const multibody::BodySnapshot bodies(system_.matter(), state, true);
  Vector* zdot = in.z ? &state.updZDot(subsystem_) : nullptr;
  path::WrappedPath g;  // reused by every muscle
  g.vertices.reserve(16);
  for (int m = 0; m < muscle_count(); ++m) {
    double* fiber_rate = has_fiber_states() ? &(*zdot)[fibers_ + m] : nullptr;
    double* activation_rate = has_activation_states() ? &(*zdot)[activation_states_ + m] : nullptr;
    if (!system_.model().muscles[m].applies_force) {
      if (fiber_rate) *fiber_rate = 0.0;
      if (activation_rate) *activation_rate = 0.0;
      continue;
    }
    paths_[m].geometry_into(state, bodies, g);
    const MuscleOutput out = compute(state, in, bodies, m, g, fiber_rate, activation_rate);
    paths_[m].apply_tension(state, bodies, g, out.tension_N, body_forces, mobility_forces);
  }
}

const MuscleForces* add_muscles(multibody::ModelSystem& system, MuscleForceSettings settings, ComSignal com_signal) {
  auto* muscles = new MuscleForces(system, settings, std::move(com_signal));
  return system.forces().add(muscles);  // the force subsystem owns it
}

}  // namespace stancesweep::musculature
