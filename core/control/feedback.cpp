#include "core/control/feedback.h"

#include <algorithm>

namespace stancesweep::control {

double stretch_reflex_excitation(const FeedbackSettings& s, double a0, double stretch, double rate) {
  const double u = a0 + s.length_gain * std::max(stretch, 0.0) + s.velocity_gain * std::max(rate, 0.0);
  return std::clamp(u, 0.0, 1.0);
}

}  // namespace stancesweep::control
