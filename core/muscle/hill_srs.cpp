#include "core/muscle/hill_srs.h"

#include <algorithm>
#include <cmath>

namespace stancesweep::muscle {

ShortRangeStiffness short_range_from_hill(const ThelenParameters& p, const ThelenState& hill, double path_length_m,
                                          double gamma, double dissipation_s_per_m) {
  ShortRangeStiffness s;
  s.reference_length_m = path_length_m;
  s.initial_force_N = hill.tendon_force_N;
  s.initial_active_force_N = hill.active_fiber_force_N * std::cos(hill.pennation_rad);
  s.initial_activation = hill.activation;
  s.stiffness_N_per_m = srs_fiber_stiffness_N_per_m(hill.active_fiber_force_N, p.optimal_fiber_length, gamma);
  s.range_m = kShortRangeLimit * p.optimal_fiber_length;
  s.hand_over_m = kShortRangeHandOver * p.optimal_fiber_length;
  s.dissipation_s_per_m = dissipation_s_per_m;
  return s;
}

CurvePoint short_range_weight(const ShortRangeStiffness& s, double path_length_m) {
  const double stretch = path_length_m - s.reference_length_m;
  const double x = (std::abs(stretch) - s.range_m) / s.hand_over_m;
  if (!(x > 0.0)) return {1.0, 0.0};
  if (x >= 1.0) return {0.0, 0.0};
  // 1 - (3x^2 - 2x^3): value and slope continuous at both ends.
  const double dx_dl = (stretch < 0.0 ? -1.0 : 1.0) / s.hand_over_m;
  return {1.0 - x * x * (3.0 - 2.0 * x), -6.0 * x * (1.0 - x) * dx_dl};
}

double short_range_tension_N(const ShortRangeStiffness& s, double activation, double path_length_m,
                             double lengthening_speed_m_per_s) {
  // Attached cross-bridges scale with activation: the active force and the
  // stiffness in proportion, the passive part not at all.
  const double r = activation / s.initial_activation;
  const double stretch = path_length_m - s.reference_length_m;
  const double elastic = s.initial_force_N + (r - 1.0) * s.initial_active_force_N + r * s.stiffness_N_per_m * stretch;
  // Like the srs spring, neither the force nor its damping factor may push.
  return std::max(0.0, elastic) * std::max(0.0, 1.0 + s.dissipation_s_per_m * lengthening_speed_m_per_s);
}

double hill_srs_tension_N(const ShortRangeStiffness& s, double activation, double path_length_m,
                          double lengthening_speed_m_per_s, double hill_tension_N) {
  const double w = short_range_weight(s, path_length_m).value;
  if (w == 0.0) return hill_tension_N;
  const double spring = short_range_tension_N(s, activation, path_length_m, lengthening_speed_m_per_s);
  return w == 1.0 ? spring : w * spring + (1.0 - w) * hill_tension_N;
}

}  // namespace stancesweep::muscle
