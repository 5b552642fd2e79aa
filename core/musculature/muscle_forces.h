#pragma once
// The model's muscles as one Simbody force element: every muscle's tension
// along its path, either Thelen 2003 Hill-type muscles (compliant tendon: fibre
// length is a continuous state; or rigid tendon), short-range-stiffness (SRS)
// path springs (method.md 3), or Hill muscles whose tension is a short-range
// spring's over the first stretch (core/muscle/hill_srs.h).
//
// Per-simulation inputs live in the State, so one system serves every task:
// activations (discrete variable, or continuous states when activation dynamics
// are on), fibre lengths (continuous states), SRS springs and short-range
// springs (discrete variables).
// The element itself holds nothing mutable once the topology is realized.
#include <functional>
#include <vector>

#include "core/common/simbody.h"
#include "core/control/feedback.h"
#include "core/muscle/hill_srs.h"
#include "core/muscle/srs.h"
#include "core/muscle/thelen2003.h"
#include "core/multibody/model_system.h"
#include "core/musculature/muscle_kind.h"
#include "core/path/geometry_path.h"

namespace stancesweep::musculature {

struct MuscleForceSettings {
  MuscleKind kind = MuscleKind::Hill;
  // "Hill" in what follows: both Hill-based kinds (Hill, HillSrs).
  bool compliant_tendon = true;      // Hill only: false = rigid tendon
  bool activation_dynamics = false;  // Hill only: false = activations held at their set values
  // Hill only: delayed feedback on the set activations. When on, activation
  // dynamics are on too: the set activations plus the feedback are excitations.
  control::FeedbackSettings feedback;
  // COM feedback: the model coordinates (the ankles' flexion) whose moment arms
  // at the initial state put each muscle in a sway group (docs/feedback.md).
  std::vector<int> sway_coordinates;
};

// COM feedback's sensed signal: the COM's forward position (m), velocity (m/s)
// and acceleration (m/s^2) relative to the BOS, the first `order` + 1 of them
// (the rest zero) at a state realized to Position, Velocity or Acceleration
// for order 0, 1, 2. The stance model provides it (the BOS is the rig's).
using ComSignal = std::function<SimTK::Vec3(const SimTK::State&, int order)>;

// What one muscle does at a state (realized to Velocity).
struct MuscleOutput {
  double length_m = 0.0;
  double lengthening_speed_m_per_s = 0.0;
  double tension_N = 0.0;
  muscle::ThelenState hill;  // Hill muscles only (with short-range stiffness: the Hill muscle underneath)
  double short_range_weight = 0.0;  // HillSrs only: the short-range spring's share of the tension
};

class MuscleForces : public SimTK::Force::Custom::Implementation {
 public:
  // `com_signal` is needed with COM feedback only.
  MuscleForces(const multibody::ModelSystem& system, MuscleForceSettings settings, ComSignal com_signal = {});

  const MuscleForceSettings& settings() const { return settings_; }
  const std::vector<path::MusclePath>& paths() const { return paths_; }
  int muscle_count() const { return int(paths_.size()); }

  // Activations in model muscle order: the held activations, or with activation
  // dynamics both the excitations and the initial activations.
  void set_activations(SimTK::State& state, const std::vector<double>& activations) const;
  std::vector<double> activations(const SimTK::State& state) const;
  // Compliant Hill muscles: fibre lengths (m).
  void set_fiber_lengths(SimTK::State& state, const std::vector<double>& fiber_lengths_m) const;
  // SRS muscles: the springs (stiffness, resting length, dissipation).
  void set_srs_springs(SimTK::State& state, const std::vector<muscle::SrsSpring>& springs) const;
  // HillSrs muscles: the short-range springs, set from the Hill state at the start.
  void set_short_range(SimTK::State& state, const std::vector<muscle::ShortRangeStiffness>& springs) const;

  MuscleOutput output(const SimTK::State& state, int muscle) const;

  // With a stretch reflex: records each fibre's normalised length and rate at
  // `state` (realized to Velocity) as the baseline the reflex responds to
  // departures from (the rate's is the fibre equilibrium's numerical residual,
  // the state being at rest); call it on the initial state. With COM feedback:
  // records the COM's initial position relative to the BOS and each muscle's
  // sway group (from its moment arms at `state`). Does nothing without feedback.
  void set_reflex_reference(SimTK::State& state) const;
  // A muscle's excitation at a state (realized to Time): the held value, or
  // with feedback the set activation plus the delayed feedback, clamped.
  double excitation(const SimTK::State& state, int muscle) const;
  bool has_feedback() const { return has_reflex() || has_com_feedback(); }
  // The activation set in the state (the optimised one; with feedback the
  // baseline the excitation departs from).
  double held_activation(const SimTK::State& state, int muscle) const;
  // COM feedback: each muscle's sway group, as recorded by set_reflex_reference.
  control::SwayGroup sway_group(const SimTK::State& state, int muscle) const;

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
  void realizeTopology(SimTK::State& state) const override;

 private:
  // The State's inputs, read once per evaluation.
  struct Inputs {
    const SimTK::Vector* held_activations;        // set activations (excitations with activation dynamics)
    const std::vector<muscle::SrsSpring>* springs;
    const std::vector<muscle::ShortRangeStiffness>* short_range;
    const SimTK::Vector* z;                       // this element's continuous states, or null
    const SimTK::Vector* delayed = nullptr;       // stretch reflex: the delayed fibre signals
    const SimTK::Vector* reference = nullptr;     // the signals' baseline (set_reflex_reference)
    const SimTK::Vector* delayed_com = nullptr;   // COM feedback: the delayed COM signal (empty before its history starts)
  };
  Inputs inputs(const SimTK::State& state, bool with_feedback = true) const;
  // Tension and, for states with derivatives, the fibre and activation rates.
  MuscleOutput compute(const SimTK::State& state, const Inputs& in, const multibody::BodySnapshot& bodies, int muscle,
                       const path::WrappedPath& g, double* fiber_rate, double* activation_rate) const;
  double excitation(const Inputs& in, int muscle) const;
  // The reflex's sensed signals: normalised fibre lengths, then their rates (1/s).
  void fiber_signals(const SimTK::State& state, SimTK::Vector& out) const;
  bool hill_based() const { return settings_.kind == MuscleKind::Hill || settings_.kind == MuscleKind::HillSrs; }
  bool has_fiber_states() const { return hill_based() && settings_.compliant_tendon; }
  bool has_reflex() const { return hill_based() && settings_.feedback.kind == control::ControlKind::StretchReflex; }
  bool has_com_feedback() const { return hill_based() && settings_.feedback.kind == control::ControlKind::ComFeedback; }
  bool has_activation_states() const {
    return hill_based() && (settings_.activation_dynamics || settings_.feedback.on());
  }

  const multibody::ModelSystem& system_;
  MuscleForceSettings settings_;
  std::vector<path::MusclePath> paths_;
  SimTK::SubsystemIndex subsystem_;
  // Assigned once while the topology is realized, before any simulation starts.
  mutable SimTK::ZIndex fibers_, activation_states_;
  mutable SimTK::DiscreteVariableIndex activations_, springs_, short_range_, reflex_reference_;
  SimTK::Measure_<SimTK::Vector>::Delay delayed_signals_;  // stretch reflex only
  ComSignal com_signal_;                                    // COM feedback only
  SimTK::Measure_<SimTK::Vector>::Delay delayed_com_;       // COM feedback only
};

// Adds the muscles to a ModelSystem whose topology is not realized yet; the
// force subsystem owns the element, the returned pointer stays valid with it.
const MuscleForces* add_muscles(multibody::ModelSystem& system, MuscleForceSettings settings, ComSignal com_signal = {});

}  // namespace stancesweep::musculature
