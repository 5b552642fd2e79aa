#pragma once
// Short-range stiffness on the Hill muscle (De Groote, Allen and Ting 2017): a
// stiff spring carries the muscle's force over a short range of stretch from
// its length at the start, then hands over to the Hill (Thelen 2003) force,
// which runs underneath throughout. Pure functions; docs/muscle-models.md gives
// the law and every choice made in it. Units SI; tensions positive when pulling.
#include "core/muscle/srs.h"
#include "core/muscle/thelen2003.h"

namespace stancesweep::muscle {

// The short range: path stretch, either way, over which the spring acts, as a
// fraction of the optimal fibre length.
inline constexpr double kShortRangeLimit = 0.01;
// The hand-over: the width beyond the limit over which the spring's tension
// blends smoothly into the Hill force, as a fraction of the optimal fibre length.
inline constexpr double kShortRangeHandOver = 0.005;

// One muscle's short-range spring, set from its Hill state at the start.
struct ShortRangeStiffness {
  double reference_length_m = 0.0;       // path length at the start
  double initial_force_N = 0.0;          // the Hill tendon force there
  double initial_active_force_N = 0.0;   // its active part along the tendon: a f_AL f_V F_max cos(phi)
  double initial_activation = 1.0;       // the (clamped) activation there
  double stiffness_N_per_m = 0.0;        // k = gamma f_M / l_M_opt at that activation (as the srs spring)
  double range_m = 0.0;                  // kShortRangeLimit l_M_opt
  double hand_over_m = 0.0;              // kShortRangeHandOver l_M_opt
  double dissipation_s_per_m = 0.0;      // tension times (1 + d dl/dt), as the srs spring
};

// The spring of a Hill muscle at `path_length_m` in state `hill` (its force
// and active force there), with the srs model's gamma and dissipation.
ShortRangeStiffness short_range_from_hill(const ThelenParameters& p, const ThelenState& hill, double path_length_m,
                                          double gamma = kDefaultSrsGamma, double dissipation_s_per_m = 0.0);

// How much of the tension is the spring's: 1 within the range (|stretch| <=
// range_m), 0 beyond range_m + hand_over_m, a C1 smoothstep between.
// slope = d weight / d path length (1/m).
CurvePoint short_range_weight(const ShortRangeStiffness& s, double path_length_m);

// The spring's tension at an activation (clamped, like the Hill muscle's):
// (F_0 + (r - 1) A_0 + r k stretch)(1 + d dl/dt), r = a / a_0, floored at zero.
// With the activation of the start (r = 1): F_0 + k stretch.
double short_range_tension_N(const ShortRangeStiffness& s, double activation, double path_length_m,
                             double lengthening_speed_m_per_s);

// The muscle's tension: w spring + (1 - w) Hill, w = short_range_weight.
double hill_srs_tension_N(const ShortRangeStiffness& s, double activation, double path_length_m,
                          double lengthening_speed_m_per_s, double hill_tension_N);

}  // namespace stancesweep::muscle
