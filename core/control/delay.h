#pragma once
// Exact delays of signals of the state, for delayed sensorimotor feedback.
//
// A signal is a vector function of the State (a Simbody Measure). Its delayed
// copy is Simbody's Measure::Delay: the signal's value at the end of every
// completed integrator step is kept in the State (an auto-update discrete
// variable), and the value at t - delay is interpolated between the two
// recorded steps around it. The history therefore travels with the State: a
// copied State carries it, nothing is held in the system, and the same steps
// give the same delayed values (deterministic whatever runs beside it). Before
// the first recorded instant (the start of the simulation) the signal is taken
// as constant at its initial value, so a delayed response starts exactly
// `delay` after the first change of its input.
//
// The delayed value never needs the current step's own value when every step
// is shorter than the delay (max_step_for_delay): it is then an interpolation
// between recorded steps, never an extrapolation, and depends on Time only, so
// forces may use it at any stage.
#include <functional>

#include "core/common/simbody.h"

namespace stancesweep::control {

// Writes the signal's `size` values at a state realized to the signal's stage.
using SignalFunction = std::function<void(const SimTK::State&, SimTK::Vector&)>;

// A Measure whose value is `function` of the state, valid from `stage` on
// (Position for lengths, Velocity for speeds, Acceleration for accelerations).
// The subsystem adopts it.
SimTK::Measure_<SimTK::Vector> state_signal(SimTK::Subsystem& subsystem, int size, SimTK::Stage stage,
                                            SignalFunction function);

// `source` delayed by `delay_s` (> 0); the subsystem adopts it.
SimTK::Measure_<SimTK::Vector>::Delay delayed(SimTK::Subsystem& subsystem, const SimTK::Measure_<SimTK::Vector>& source,
                                              double delay_s);

// The largest integrator step that keeps every delayed value an interpolation:
// just below the delay (a step of exactly the delay would ask for the step's
// own start, which is recorded, so the factor is only a guard against rounding).
double max_step_for_delay(double max_step_s, double delay_s);

}  // namespace stancesweep::control
