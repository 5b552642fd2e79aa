#pragma once
// The stability index of one perturbation (method.md 6). The overall stability
// of a configuration, the area under S(D), is computed where the results of all
// displacements meet: results/overall.h.
#include <cmath>

namespace stancesweep::simulate {

inline constexpr double kStableHorizon_s = 2.0;  // S = 1 from T = 2 s on

// S = 0 for T <= 0, 1 - exp(-T^2) for 0 < T < 2, 1 for T >= 2 (T in seconds). Inline: the
// refinement (core/refine, plain arithmetic) integrates it between samples.
inline double stability_index(double time_to_fall_s) {
  if (!(time_to_fall_s > 0.0)) return 0.0;
  if (time_to_fall_s >= kStableHorizon_s) return 1.0;
  return -std::expm1(-time_to_fall_s * time_to_fall_s);  // 1 - exp(-T^2) without cancellation for small T
}

}  // namespace stancesweep::simulate
