#include "core/muscle/hill_srs.h"

#include <algorithm>
#include <cmath>

namespace stancesweep::muscle {

ShortRangeStiffness short_range_from_hill(const ThelenParameters& p, const ThelenState& hill, double path_length_m,
                                          bool compliant_tendon, double gamma, double dissipation_s_per_m) {
  ShortRangeStiffness s;
  s.reference_length_m = path_length_m;
  s.initial_force_N = hill.tendon_force_N;
  s.initial_active_force_N = hill.active_fiber_force_N * std::cos(hill.pennation_rad);
  s.initial_activation = hill.activation;
  s.stiffness_N_per_m = srs_fiber_stiffness_N_per_m(hill.active_fiber_force_N, p.optimal_fiber_length, gamma);
  s.compliant_tendon = compliant_tendon;
  if (compliant_tendon) {
    const double tendon_length_m =
        p.tendon_slack_length * (1.0 + tendon_strain_at_force(p, hill.tendon_force_N / p.max_isometric_force));
    s.initial_fiber_length_m = path_length_m - tendon_length_m;
  }
  s.range_m = kShortRangeLimit * p.optimal_fiber_length;
  s.hand_over_m = kShortRangeHandOver * p.optimal_fiber_length;
  s.dissipation_s_per_m = dissipation_s_per_m;
  return s;
}

CurvePoint short_range_weight(const ShortRangeStiffness& s, double fiber_stretch_m) {
  const double x = (std::abs(fiber_stretch_m) - s.range_m) / s.hand_over_m;
  if (!(x > 0.0)) return {1.0, 0.0};
  if (x >= 1.0) return {0.0, 0.0};
  // 1 - (3x^2 - 2x^3): value and slope continuous at both ends.
  const double dx_dstretch = (fiber_stretch_m < 0.0 ? -1.0 : 1.0) / s.hand_over_m;
  return {1.0 - x * x * (3.0 - 2.0 * x), -6.0 * x * (1.0 - x) * dx_dstretch};
}

ShortRangeForce short_range_force(const ThelenParameters& p, const ShortRangeStiffness& s, double activation,
                                  double path_length_m, double lengthening_speed_m_per_s) {
  // Attached cross-bridges scale with activation: the active force and the
  // stiffness in proportion, the passive part not at all.
  const double r = activation / s.initial_activation;
  const double k = r * s.stiffness_N_per_m;
  const double at_start_N = s.initial_force_N + (r - 1.0) * s.initial_active_force_N;
  const double damping = std::max(0.0, 1.0 + s.dissipation_s_per_m * lengthening_speed_m_per_s);
  ShortRangeForce out;
  if (!s.compliant_tendon) {
    out.fiber_stretch_m = path_length_m - s.reference_length_m;
    out.tension_N = std::max(0.0, at_start_N + k * out.fiber_stretch_m) * damping;
    return out;
  }
  // The fibre spring (along the path, as the srs spring) in series with the
  // tendon curve: its rest length puts at_start_N on it at the start length.
  const SrsTendonSeries series{p, k, s.initial_fiber_length_m - at_start_N / k};
  const SeriesEquilibrium eq = srs_tendon_series_equilibrium(series, path_length_m);
  out.fiber_stretch_m = eq.fiber_length_m - s.initial_fiber_length_m;
  out.tension_N = std::max(0.0, eq.force_N) * damping;
  out.converged = eq.converged;
  return out;
}

HillSrsForce hill_srs_force(const ThelenParameters& p, const ShortRangeStiffness& s, double activation,
                            double path_length_m, double lengthening_speed_m_per_s, double hill_tension_N) {
  if (!(s.stiffness_N_per_m > 0.0) || !(activation > 0.0)) return {hill_tension_N, 0.0, 0.0};
  const ShortRangeForce spring = short_range_force(p, s, activation, path_length_m, lengthening_speed_m_per_s);
  const double w = short_range_weight(s, spring.fiber_stretch_m).value;
  const double tension = w == 1.0 ? spring.tension_N : w == 0.0 ? hill_tension_N : w * spring.tension_N + (1.0 - w) * hill_tension_N;
  return {tension, w, spring.fiber_stretch_m};
}

}  // namespace stancesweep::muscle
