#pragma once
// The stability index of one perturbation (method.md 6). The overall stability
// of a configuration, the area under S(D), is computed where the results of all
// displacements meet: results/overall.h.
namespace stancesweep::simulate {

inline constexpr double kStableHorizon_s = 2.0;  // S = 1 from T = 2 s on

// S = 0 for T <= 0, 1 - exp(-T^2) for 0 < T < 2, 1 for T >= 2 (T in seconds).
double stability_index(double time_to_fall_s);

}  // namespace stancesweep::simulate
