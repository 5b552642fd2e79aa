#include "core/control/delay.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stancesweep::control {

using namespace SimTK;

namespace {

// A Measure_<Vector> computed by a function of the state at a given stage.
class SignalMeasure : public Measure_<Vector> {
 public:
  class Implementation;
  SignalMeasure(Subsystem& subsystem, Implementation* impl);
};

class SignalMeasure::Implementation : public Measure_<Vector>::Implementation {
 public:
  Implementation(int size, Stage stage, SignalFunction function)
      : Measure_<Vector>::Implementation(Vector(size, 0.0), 1), stage_(stage), function_(std::move(function)) {}

  Implementation* cloneVirtual() const override { return new Implementation(*this); }
  int getNumTimeDerivativesVirtual() const override { return 0; }
  Stage getDependsOnStageVirtual(int) const override { return stage_; }
  void calcCachedValueVirtual(const State& state, int, Vector& value) const override {
    value.resize(size());
    function_(state, value);
  }

 private:
  Stage stage_;
  SignalFunction function_;
};

// Defined once Implementation is complete (its base class must be known).
SignalMeasure::SignalMeasure(Subsystem& subsystem, Implementation* impl)
    : Measure_<Vector>(subsystem, impl, SetHandle()) {}

}  // namespace

Measure_<Vector> state_signal(Subsystem& subsystem, int size, Stage stage, SignalFunction function) {
  if (size < 0) throw std::invalid_argument("state_signal: a signal has zero or more values");
  return SignalMeasure(subsystem, new SignalMeasure::Implementation(size, stage, std::move(function)));
}

Measure_<Vector>::Delay delayed(Subsystem& subsystem, const Measure_<Vector>& source, double delay_s) {
  if (!(std::isfinite(delay_s) && delay_s > 0.0))
    throw std::invalid_argument("delayed: the delay must be a positive number of seconds, found " + std::to_string(delay_s));
  return Measure_<Vector>::Delay(subsystem, source, delay_s);
}

double max_step_for_delay(double max_step_s, double delay_s) { return std::min(max_step_s, 0.999 * delay_s); }

}  // namespace stancesweep::control
