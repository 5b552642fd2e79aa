#pragma once
// The short-range-stiffness (SRS) spring muscle of method.md 3.2 and its stiffness in
// series with the tendon (method.md 4), as pure functions. The SRS spring is a path
// spring along the muscle's path, initialised from the Hill (Thelen) muscle with the
// same activation in the same posture. Units SI; tensions are positive when pulling.
#include "core/muscle/thelen2003.h"

namespace stancesweep::muscle {

// gamma of k_M = gamma f_M / l_M_opt (dimensionless), method.md 3.2.
inline constexpr double kDefaultSrsGamma = 23.4;

// k_M = gamma * f_M / l_M_opt with f_M the *active* fibre force along the fibre (N).
double srs_fiber_stiffness_N_per_m(double active_fiber_force_N, double optimal_fiber_length_m,
                                   double gamma = kDefaultSrsGamma);

struct SrsSpring {
  double stiffness_N_per_m = 0.0;
  double resting_length_m = 0.0;
  double dissipation_s_per_m = 0.0;  // OpenSim PathSpring's d: tension times (1 + d * speed)
};

// The spring that carries force_N at path_length_m: resting length l_0 = l - f / k_M.
// Throws std::invalid_argument unless the stiffness is positive and finite.
SrsSpring srs_spring(double stiffness_N_per_m, double path_length_m, double force_N, double dissipation_s_per_m = 0.0);

// method.md 3.2: k_M from the Hill muscle's active fibre force, f its tendon force.
SrsSpring srs_spring_from_hill(const ThelenParameters& p, const ThelenState& hill, double path_length_m,
                               double gamma = kDefaultSrsGamma, double dissipation_s_per_m = 0.0);

// max(0, k_M (l - l_0)) (1 + d dl/dt), floored at zero: the spring never pushes.
double srs_tension_N(const SrsSpring& spring, double path_length_m, double lengthening_speed_m_per_s);

// method.md 4: k_MT = k_M k_T / (k_M + k_T) with k_M from the Hill muscle's active
// fibre force (no pennation correction) and k_T its tendon stiffness.
double srs_musculotendon_stiffness_N_per_m(const ThelenParameters& p, const ThelenState& hill,
                                           double gamma = kDefaultSrsGamma);

// A linear SRS fibre spring in series with the Thelen tendon curve, both acting along
// the path (the fibre spring's length is path length - tendon length: no pennation),
// so that d force / d path length is exactly k_M k_T / (k_M + k_T). Used to check the
// analytical muscle stiffness numerically.
struct SrsTendonSeries {
  ThelenParameters tendon;  // only the tendon curve's parameters matter
  double fiber_stiffness_N_per_m = 0.0;
  double fiber_resting_length_m = 0.0;  // of the fibre spring, along the path
};

// Rest length chosen so that the pair carries initial_force_N at initial_path_length_m:
// the tendon then has the length at which its curve gives that force.
// Throws std::invalid_argument unless the fibre stiffness is positive and finite.
SrsTendonSeries srs_tendon_series(const ThelenParameters& p, double fiber_stiffness_N_per_m,
                                  double initial_path_length_m, double initial_force_N);

struct SeriesEquilibrium {
  double force_N = 0.0;
  double tendon_length_m = 0.0;
  double fiber_length_m = 0.0;     // fibre spring length along the path
  double stiffness_N_per_m = 0.0;  // d force / d path length (taut fibre in series with tendon)
  double residual_N = 0.0;         // tendon force minus fibre spring force
  bool converged = false;          // |residual| <= 1e-9 N
};

// The force both elements carry at a path length (1-D solve on the tendon length).
SeriesEquilibrium srs_tendon_series_equilibrium(const SrsTendonSeries& series, double path_length_m);

}  // namespace stancesweep::muscle
